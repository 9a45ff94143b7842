/// @brief Exact signed distance to a closed triangle mesh: the nearest triangle through a
/// bounding-volume hierarchy, the closest point on it by the Voronoi regions of its vertices,
/// edges and face (Ericson 2005, Real-Time Collision Detection, sec. 5.1.5), and the sign from
/// the angle-weighted pseudo-normal of the closest feature (Baerentzen & Aanaes 2005, IEEE TVCG
/// 11, 243-253), which is right for any point of a closed, consistently oriented surface.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mps/triangle_mesh.hpp"

namespace mps {

class MeshDistance {
 public:
  /// `mesh` as check_triangle_mesh leaves it (closed, manifold, facing out).
  explicit MeshDistance(TriangleMesh mesh);

  /// The surface point nearest to p, the distance to it (negative inside the solid) and the
  /// closest feature's outward pseudo-normal (unit length).
  struct Closest {
    Real distance = 0;
    Vec<3> point{};
    Vec<3> normal{};
  };
  Closest closest(const Vec<3>& p) const;
  Real signed_distance(const Vec<3>& p) const { return closest(p).distance; }

  const TriangleMesh& mesh() const noexcept { return mesh_; }
  /// The mesh's bounding box.
  Vec<3> lo() const noexcept { return nodes_.front().lo; }
  Vec<3> hi() const noexcept { return nodes_.front().hi; }
  /// Bytes held: the mesh, the hierarchy and the normals.
  std::size_t memory_bytes() const noexcept {
    return mesh_.vertices.size() * sizeof(Vec<3>) +
           mesh_.triangles.size() * sizeof(mesh_.triangles[0]) +
           order_.size() * sizeof(std::uint32_t) + nodes_.size() * sizeof(Node) +
           face_normals_.size() * sizeof(Vec<3>) + edge_normals_.size() * sizeof(edge_normals_[0]) +
           vertex_normals_.size() * sizeof(Vec<3>);
  }

 private:
  /// A box around triangles order_[first, first + count) (a leaf) or around its two children.
  struct Node {
    Vec<3> lo{}, hi{};
    std::uint32_t first = 0, count = 0;  // count > 0: a leaf
    std::uint32_t left = 0, right = 0;
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count);

  TriangleMesh mesh_;
  std::vector<std::uint32_t> order_;  ///< triangle indices, grouped by leaf
  std::vector<Node> nodes_;
  std::vector<Vec<3>> face_normals_;                 ///< per triangle, unit
  std::vector<std::array<Vec<3>, 3>> edge_normals_;  ///< per triangle, edges ab, bc, ca
  std::vector<Vec<3>> vertex_normals_;               ///< per vertex, angle-weighted
};

}  // namespace mps
