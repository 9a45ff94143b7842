/// @brief The MPS kernel w(r), eq. (3).
#pragma once

#include <cmath>

#include "mps/types.hpp"

namespace mps {

/// w(r) = re / r - 1 for 0 < r < re, else 0 (eq. (3); r = 0 is excluded: j != i in eq. (4)).
inline Real kernel_weight(Real r, Real re) {
  return (r > 0 && r < re) ? re / r - Real(1) : Real(0);
}

/// The same kernel from the squared distance, as the neighbour loops have it.
inline Real kernel_weight_squared(Real r2, Real re) {
  return kernel_weight(std::sqrt(r2), re);
}

}  // namespace mps
