/// @brief load_scene_file: a scene file from disk, with the triangle meshes it names (the
/// parser, scene_file_reader.cpp, reads text only).
#include <fstream>
#include <sstream>
#include <string>
#include <variant>

#include "mps/error.hpp"
#include "mps/scene_file.hpp"
#include "mps/triangle_mesh.hpp"

namespace mps {

AnySceneFile load_scene_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError("scene file", path.string(), "could not be opened");
  std::ostringstream text;
  text << in.rdbuf();
  AnySceneFile file = parse_scene_file(text.str(), path.string());
  // Each mesh from its file, named relative to the scene file's folder.
  std::visit(
      [&](auto& scene_file) {
        auto& meshes = scene_file.scene.meshes;
        for (std::size_t m = 0; m < meshes.size(); ++m) {
          const std::filesystem::path named(meshes[m].file);
          const auto mesh_path = named.is_absolute() ? named : path.parent_path() / named;
          meshes[m].mesh = load_triangle_mesh(mesh_path, "meshes[" + std::to_string(m) + "].file");
        }
      },
      file);
  return file;
}

}  // namespace mps
