/// @brief MeshDistance: the hierarchy, the closest point on a triangle, the pseudo-normals.
#include "geometry/mesh_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "geometry/vector3.hpp"

namespace mps {
namespace {

using geometry::cross;
using geometry::dot;
using geometry::minus;
using geometry::norm2;
using geometry::plus;
using geometry::scaled;

Vec<3> unit(const Vec<3>& v) {
  const Real length = std::sqrt(norm2(v));
  return length > 0 ? scaled(v, 1 / length) : v;
}

/// The closest feature of a triangle: a vertex (0, 1, 2), an edge (ab, bc, ca) or the face.
enum class Feature { vertex, edge, face };
struct OnTriangle {
  Vec<3> point;
  Feature feature;
  int which;  // the vertex or the edge
};

/// The point of triangle abc nearest to p, found by the Voronoi region p lies in.
OnTriangle closest_on_triangle(const Vec<3>& p, const Vec<3>& a, const Vec<3>& b, const Vec<3>& c) {
  const Vec<3> ab = minus(b, a), ac = minus(c, a), ap = minus(p, a);
  const Real d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return {a, Feature::vertex, 0};
  const Vec<3> bp = minus(p, b);
  const Real d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return {b, Feature::vertex, 1};
  const Real vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return {plus(a, scaled(ab, d1 / (d1 - d3))), Feature::edge, 0};
  const Vec<3> cp = minus(p, c);
  const Real d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return {c, Feature::vertex, 2};
  const Real vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return {plus(a, scaled(ac, d2 / (d2 - d6))), Feature::edge, 2};
  const Real va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const Real w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {plus(b, scaled(minus(c, b), w)), Feature::edge, 1};
  }
  const Real scale = 1 / (va + vb + vc);
  return {plus(a, plus(scaled(ab, vb * scale), scaled(ac, vc * scale))), Feature::face, 0};
}

/// Squared distance from p to the box [lo, hi] (0 inside).
Real box_distance2(const Vec<3>& p, const Vec<3>& lo, const Vec<3>& hi) {
  Real sum = 0;
  for (int d = 0; d < 3; ++d) {
    const Real out = std::max({lo[d] - p[d], Real(0), p[d] - hi[d]});
    sum += out * out;
  }
  return sum;
}

}  // namespace

MeshDistance::MeshDistance(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  const auto& vertices = mesh_.vertices;
  const auto& triangles = mesh_.triangles;
  face_normals_.resize(triangles.size());
  vertex_normals_.assign(vertices.size(), Vec<3>{});
  std::map<std::pair<std::uint32_t, std::uint32_t>, Vec<3>> edge_sum;
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    const auto& t = triangles[k];
    const Vec<3> normal =
        unit(cross(minus(vertices[t[1]], vertices[t[0]]), minus(vertices[t[2]], vertices[t[0]])));
    face_normals_[k] = normal;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t from = t[e], to = t[(e + 1) % 3];
      auto& sum = edge_sum[{std::min(from, to), std::max(from, to)}];
      sum = plus(sum, normal);
      // The angle of the triangle at vertex t[e], the weight of its normal there.
      const Vec<3> u = unit(minus(vertices[t[(e + 1) % 3]], vertices[t[e]]));
      const Vec<3> w = unit(minus(vertices[t[(e + 2) % 3]], vertices[t[e]]));
      const Real angle = std::acos(std::clamp(dot(u, w), Real(-1), Real(1)));
      vertex_normals_[t[e]] = plus(vertex_normals_[t[e]], scaled(normal, angle));
    }
  }
  edge_normals_.resize(triangles.size());
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    const auto& t = triangles[k];
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t from = t[e], to = t[(e + 1) % 3];
      edge_normals_[k][e] = unit(edge_sum.at({std::min(from, to), std::max(from, to)}));
    }
  }
  for (auto& normal : vertex_normals_)
    normal = unit(normal);
  order_.resize(triangles.size());
  for (std::uint32_t k = 0; k < order_.size(); ++k)
    order_[k] = k;
  nodes_.reserve(2 * triangles.size());
  build(0, static_cast<std::uint32_t>(triangles.size()));
}

std::uint32_t MeshDistance::build(std::uint32_t first, std::uint32_t count) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.lo.fill(std::numeric_limits<Real>::infinity());
  node.hi.fill(-std::numeric_limits<Real>::infinity());
  Vec<3> centre_lo = node.lo, centre_hi = node.hi;
  auto centre = [&](std::uint32_t k) {
    const auto& t = mesh_.triangles[k];
    return scaled(plus(mesh_.vertices[t[0]], plus(mesh_.vertices[t[1]], mesh_.vertices[t[2]])),
                  Real(1) / 3);
  };
  for (std::uint32_t k = first; k < first + count; ++k) {
    for (std::uint32_t v : mesh_.triangles[order_[k]]) {
      for (int d = 0; d < 3; ++d) {
        node.lo[d] = std::min(node.lo[d], mesh_.vertices[v][d]);
        node.hi[d] = std::max(node.hi[d], mesh_.vertices[v][d]);
      }
    }
    const Vec<3> c = centre(order_[k]);
    for (int d = 0; d < 3; ++d) {
      centre_lo[d] = std::min(centre_lo[d], c[d]);
      centre_hi[d] = std::max(centre_hi[d], c[d]);
    }
  }
  constexpr std::uint32_t leaf_size = 4;
  if (count <= leaf_size) {
    node.first = first;
    node.count = count;
    nodes_[index] = node;
    return index;
  }
  // Split at the median centre along the axis where the centres spread most.
  int axis = 0;
  for (int d = 1; d < 3; ++d) {
    if (centre_hi[d] - centre_lo[d] > centre_hi[axis] - centre_lo[axis])
      axis = d;
  }
  const std::uint32_t half = count / 2;
  std::nth_element(
      order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
      [&](std::uint32_t i, std::uint32_t j) { return centre(i)[axis] < centre(j)[axis]; });
  node.left = build(first, half);
  node.right = build(first + half, count - half);
  nodes_[index] = node;
  return index;
}

MeshDistance::Closest MeshDistance::closest(const Vec<3>& p) const {
  Real best2 = std::numeric_limits<Real>::infinity();
  OnTriangle best{};
  std::uint32_t best_triangle = 0;
  // Depth-first, nearer child first; a balanced tree of 2^32 triangles is 31 levels deep, and
  // the stack never holds more than one node per level plus one.
  std::array<std::uint32_t, 64> stack{};
  std::size_t size = 1;
  while (size > 0) {
    const Node& node = nodes_[stack[--size]];
    if (box_distance2(p, node.lo, node.hi) >= best2)
      continue;
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const auto& t = mesh_.triangles[order_[k]];
        const OnTriangle on = closest_on_triangle(p, mesh_.vertices[t[0]], mesh_.vertices[t[1]],
                                                  mesh_.vertices[t[2]]);
        const Real d2 = norm2(minus(p, on.point));
        if (d2 < best2) {
          best2 = d2;
          best = on;
          best_triangle = order_[k];
        }
      }
      continue;
    }
    // The nearer child last, so that it is searched first.
    const Real left2 = box_distance2(p, nodes_[node.left].lo, nodes_[node.left].hi);
    const Real right2 = box_distance2(p, nodes_[node.right].lo, nodes_[node.right].hi);
    stack[size++] = left2 < right2 ? node.right : node.left;
    stack[size++] = left2 < right2 ? node.left : node.right;
  }
  Vec<3> normal;
  switch (best.feature) {
    case Feature::vertex:
      normal = vertex_normals_[mesh_.triangles[best_triangle][best.which]];
      break;
    case Feature::edge:
      normal = edge_normals_[best_triangle][best.which];
      break;
    case Feature::face:
      normal = face_normals_[best_triangle];
      break;
  }
  const Real distance = std::sqrt(best2);
  return {dot(minus(p, best.point), normal) < 0 ? -distance : distance, best.point, normal};
}

}  // namespace mps
