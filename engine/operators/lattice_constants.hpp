/// @brief n0 and lambda of a full lattice (eq. (4) and eq. (8) by discrete sums).
#pragma once

#include "mps/simulation.hpp"

namespace mps {

/// Sum of w(|k| l0) over every lattice point k != 0 of a square/cubic lattice: n0, eq. (4).
template <int Dim>
Real lattice_number_density(Real l0, Real re);

/// lambda = sum w r^2 / sum w over the same lattice: eq. (8) with the integrals replaced by
/// the lattice sums, which makes the Laplacian eq. (7) exact for quadratic fields there.
template <int Dim>
Real lattice_lambda(Real l0, Real re);

/// All three constants for the given radii (in units of l0).
template <int Dim>
LatticeConstants lattice_constants(Real l0, Real re_number_density, Real re_laplacian);

}  // namespace mps
