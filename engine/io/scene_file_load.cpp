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
        const auto load = [&](SolidMesh& solid, const std::string& field) {
          const std::filesystem::path named(solid.file);
          solid.mesh =
              load_triangle_mesh(named.is_absolute() ? named : path.parent_path() / named, field);
        };
        auto& meshes = scene_file.scene.meshes;
        for (std::size_t m = 0; m < meshes.size(); ++m)
          load(meshes[m], "meshes[" + std::to_string(m) + "].file");
        auto& walls = scene_file.scene.moving_walls;
        for (std::size_t w = 0; w < walls.size(); ++w) {
          if (!walls[w].mesh.file.empty())
            load(walls[w].mesh, "moving_walls[" + std::to_string(w) + "].mesh");
        }
      },
      file);
  return file;
}

}  // namespace mps
