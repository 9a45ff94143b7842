/// @brief Basic value types shared by the whole public API: scalars, vectors, particle kinds.
#pragma once

#include <array>
#include <cstdint>

namespace mps {

/// Floating-point type of all particle state.
using Real = double;

/// A point or vector in Dim dimensions (Dim = 2 or 3; the last axis points up, against gravity).
template <int Dim>
using Vec = std::array<Real, Dim>;

/// What a particle is. Fluid particles move; wall particles take part in the pressure solve
/// (seed section 4); dummy particles only complete the number density of the wall layer.
enum class ParticleKind : std::uint8_t { fluid = 0, wall = 1, dummy = 2 };

/// Boundary condition a particle received in the current step's pressure solve.
enum class PressureCondition : std::uint8_t {
  unknown = 0,       ///< interior fluid or wall particle: pressure solved by eq. (13)
  free_surface = 1,  ///< n* < beta n0: P = 0 (seed section 4)
  not_solved = 2     ///< dummy particle: no pressure unknown
};

}  // namespace mps
