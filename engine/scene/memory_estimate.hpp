/// @brief Memory a scene will need, estimated from counts of lattice points before any particle
/// is built, and the check against Options::memory_budget_bytes.
#pragma once

#include "mps/options.hpp"
#include "mps/scene.hpp"

namespace mps {

struct MemoryEstimate {
  double particles = 0;           ///< lattice points of fluid, wall and dummy particles (bound)
  double bytes_per_particle = 0;  ///< state, neighbour lists, pressure operator, solver vectors
  double bytes() const { return particles * bytes_per_particle; }
};

/// Counts (in floating point: absurd scenes must not overflow) the tank's wall and dummy shell,
/// the fluid blocks' lattice points and the obstacles' and moving walls' points, and multiplies
/// by the bytes one particle needs: its columns twice (state and the guard's saved copy), the
/// positions the lists were built at, the neighbour list (4 bytes per lattice neighbour within
/// the cell size), the cached pressure operator and IC(0) factor (12 and 6 bytes per neighbour
/// within re_laplacian), the cell list's sort keys and the stages' scratch vectors.
template <int Dim>
MemoryEstimate estimate_memory(const Scene<Dim>& scene, const Options& options);

/// Throws InputError (field options.memory_budget_bytes) with the estimate when the scene needs
/// more than the budget. Called before any particle is allocated; the scene is validated.
template <int Dim>
void check_memory_budget(const Scene<Dim>& scene, const Options& options);

}  // namespace mps
