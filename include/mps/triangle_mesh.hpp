/// @brief Closed triangle meshes (a harbour, a tank with baffles, a hull): read from STL (ASCII
/// or binary) or OBJ files through assimp, or built in code, and checked to bound a solid.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mps/types.hpp"

namespace mps {

/// A surface of triangles over shared vertices, each triangle's vertices counter-clockwise seen
/// from outside the solid (its normal (b - a) x (c - a) points out).
struct TriangleMesh {
  std::vector<Vec<3>> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// Set by check_triangle_mesh when every triangle faced inward (negative enclosed volume):
  /// their orientation was reversed.
  bool reversed = false;
};

/// Makes `mesh` a valid solid's surface or throws InputError(field, value, why) naming what is
/// wrong: no triangles, a vertex index out of range, a non-finite coordinate, a degenerate
/// triangle (two equal vertices, or an area below 1e-12 of the squared bounding-box diagonal),
/// an open surface (an edge of one triangle only), a non-manifold edge (of three or more), or
/// neighbours of opposite orientation. A surface that faces inward throughout is repaired
/// (reversed, `reversed` set).
void check_triangle_mesh(TriangleMesh& mesh, const std::string& field);

/// The triangles of every mesh in an STL (ASCII or binary) or OBJ file, polygons triangulated,
/// node transforms applied, vertices at the same position merged, checked by
/// check_triangle_mesh. InputError(field, path, why) when the file cannot be read or is not a
/// closed surface.
TriangleMesh load_triangle_mesh(const std::filesystem::path& path, const std::string& field);

}  // namespace mps
