/// @brief Triangle meshes: checks that they bound a solid, and reading them through assimp.
#include "mps/triangle_mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "geometry/vector3.hpp"
#include "mps/error.hpp"

namespace mps {
namespace {

std::string point_text(const Vec<3>& p) {
  std::ostringstream out;
  out << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return out.str();
}

/// Six times the volume the surface encloses (divergence theorem: sum of a . (b x c)).
double six_volume(const TriangleMesh& mesh) {
  double sum = 0;
  for (const auto& t : mesh.triangles) {
    sum += geometry::dot(mesh.vertices[t[0]],
                         geometry::cross(mesh.vertices[t[1]], mesh.vertices[t[2]]));
  }
  return sum;
}

}  // namespace

void check_triangle_mesh(TriangleMesh& mesh, const std::string& field) {
  if (mesh.triangles.empty())
    throw InputError(field, "0 triangles", "a mesh needs triangles");
  Vec<3> lo{}, hi{};
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    for (int d = 0; d < 3; ++d) {
      if (!std::isfinite(mesh.vertices[v][d]))
        throw InputError(field, "vertex " + std::to_string(v), "non-finite coordinate");
      lo[d] = v == 0 ? mesh.vertices[v][d] : std::min(lo[d], mesh.vertices[v][d]);
      hi[d] = v == 0 ? mesh.vertices[v][d] : std::max(hi[d], mesh.vertices[v][d]);
    }
  }
  const double diagonal2 = geometry::dot(geometry::minus(hi, lo), geometry::minus(hi, lo));
  // Each undirected edge: the triangles that use it and in which direction (+1: low to high).
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<int>> edges;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& t = mesh.triangles[k];
    const std::string name = "triangle " + std::to_string(k);
    for (std::uint32_t index : t) {
      if (index >= mesh.vertices.size())
        throw InputError(field, name, "vertex index " + std::to_string(index) + " out of range");
    }
    const Vec<3>& a = mesh.vertices[t[0]];
    const double area2 = geometry::norm2(geometry::cross(geometry::minus(mesh.vertices[t[1]], a),
                                                         geometry::minus(mesh.vertices[t[2]], a)));
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] || area2 <= 4e-24 * diagonal2 * diagonal2)
      throw InputError(field, name + " at " + point_text(a), "degenerate triangle (no area)");
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t from = t[e], to = t[(e + 1) % 3];
      edges[{std::min(from, to), std::max(from, to)}].push_back(from < to ? 1 : -1);
    }
  }
  for (const auto& [edge, uses] : edges) {
    const std::string where = "edge " + point_text(mesh.vertices[edge.first]) + " - " +
                              point_text(mesh.vertices[edge.second]);
    if (uses.size() == 1)
      throw InputError(field, where, "open surface: the edge belongs to one triangle only");
    if (uses.size() > 2) {
      throw InputError(
          field, where,
          "non-manifold: the edge belongs to " + std::to_string(uses.size()) + " triangles");
    }
    if (uses[0] == uses[1])
      throw InputError(field, where, "neighbouring triangles of opposite orientation");
  }
  if (six_volume(mesh) < 0) {
    for (auto& t : mesh.triangles)
      std::swap(t[1], t[2]);
    mesh.reversed = true;
  }
}

TriangleMesh load_triangle_mesh(const std::filesystem::path& path, const std::string& field) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode) {
    throw InputError(field, path.string(),
                     std::string("cannot read the mesh: ") + importer.GetErrorString());
  }
  TriangleMesh mesh;
  std::map<Vec<3>, std::uint32_t> index_of;  // vertices at one position are one vertex
  auto vertex = [&](const aiVector3D& p) {
    const Vec<3> point{p.x, p.y, p.z};
    const auto [it, inserted] =
        index_of.try_emplace(point, static_cast<std::uint32_t>(mesh.vertices.size()));
    if (inserted)
      mesh.vertices.push_back(point);
    return it->second;
  };
  // Every node's meshes, under the product of the transforms from the root down to it.
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> nodes{{scene->mRootNode, aiMatrix4x4()}};
  while (!nodes.empty()) {
    const auto [node, parent] = nodes.back();
    nodes.pop_back();
    const aiMatrix4x4 transform = parent * node->mTransformation;
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* part = scene->mMeshes[node->mMeshes[m]];
      for (unsigned f = 0; f < part->mNumFaces; ++f) {
        const aiFace& face = part->mFaces[f];
        if (face.mNumIndices != 3)
          continue;  // points and lines of an OBJ file bound nothing
        std::array<std::uint32_t, 3> triangle{};
        for (int c = 0; c < 3; ++c)
          triangle[c] = vertex(transform * part->mVertices[face.mIndices[c]]);
        mesh.triangles.push_back(triangle);
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c)
      nodes.emplace_back(node->mChildren[c], transform);
  }
  check_triangle_mesh(mesh, field + " (" + path.string() + ")");
  return mesh;
}

}  // namespace mps
