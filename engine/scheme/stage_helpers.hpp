/// @brief Small helpers shared by the stage implementations.
#pragma once

#include <cmath>

#include "mps/types.hpp"

namespace mps {

inline bool is_fluid(ParticleKind kind) {
  return kind == ParticleKind::fluid;
}
inline bool is_dummy(ParticleKind kind) {
  return kind == ParticleKind::dummy;
}

template <int Dim>
Real length(const Vec<Dim>& v) {
  Real s = 0;
  for (int d = 0; d < Dim; ++d)
    s += v[d] * v[d];
  return std::sqrt(s);
}

}  // namespace mps
