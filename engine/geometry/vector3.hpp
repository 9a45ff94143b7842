/// @brief The few operations on 3D points that the mesh geometry needs.
#pragma once

#include "mps/types.hpp"

namespace mps::geometry {

inline Vec<3> minus(const Vec<3>& a, const Vec<3>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Vec<3> plus(const Vec<3>& a, const Vec<3>& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
inline Vec<3> scaled(const Vec<3>& a, Real s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
inline Real dot(const Vec<3>& a, const Vec<3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline Vec<3> cross(const Vec<3>& a, const Vec<3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Real norm2(const Vec<3>& a) {
  return dot(a, a);
}

}  // namespace mps::geometry
