/// @brief Polygons of the profile plane (x, up): point-in-polygon test, for solid profiles and
/// permeable regions.
#pragma once

#include <cstddef>
#include <vector>

#include "mps/scene.hpp"

namespace mps {

/// Even-odd rule (ray casting along +x), Jordan curve theorem; the polygon's last vertex is
/// joined to its first. Points exactly on an edge may fall either side.
inline bool inside_profile(const std::vector<ProfilePoint>& polygon, double x, double up) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
    const auto& p = polygon[a];
    const auto& q = polygon[b];
    if ((p[1] > up) != (q[1] > up)) {
      const double crossing = p[0] + (up - p[1]) * (q[0] - p[0]) / (q[1] - p[1]);
      if (x < crossing)
        inside = !inside;
    }
  }
  return inside;
}

/// The profile-plane coordinates (axis 0, axis Dim - 1) of a point.
template <int Dim>
ProfilePoint profile_of(const Vec<Dim>& p) {
  return {p[0], p[Dim - 1]};
}

}  // namespace mps
