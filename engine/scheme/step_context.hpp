/// @brief What every stage of a step reads: the particles, the cell list and the constants.
#pragma once

#include <utility>
#include <vector>

#include "mps/options.hpp"
#include "mps/scene.hpp"
#include "mps/simulation.hpp"
#include "neighbors/neighbor_list.hpp"
#include "scheme/listed_pairs.hpp"
#include "solver/incomplete_cholesky.hpp"
#include "solver/pressure_operator.hpp"
#include "storage/particle_store.hpp"

namespace mps {

/// Memory a stage keeps from one step to the next (never state: contents are rebuilt each
/// step, only the allocations are reused). Owned by the Simulation.
struct StepWorkspace {
  CachedOperatorStorage<double> pressure_operator;
  CachedOperatorStorage<float> pressure_operator_single;  ///< SolverOptions::operator_precision
  IncompleteCholeskyPreconditioner incomplete_cholesky;
  UnknownNumbering unknowns;  ///< the pressure system's unknowns, numbered for CG
  /// div u* at r* per particle (the divergence model d/n0 sum (u_j - u_i) . r_ij / r^2 w), left
  /// by compute_number_density for the mixed source term (empty for the other source terms).
  std::vector<Real> velocity_divergence;
  /// The fluid particles' pairs within re_number_density at r*, for the gradient eq. (6).
  ListedPairs listed_pairs;
};

/// Passed into each stage (never fetched from a global): a stage is a function of its inputs.
template <int Dim>
struct StepContext {
  ParticleStore<Dim>& particles;
  /// Neighbour lists gathered at r* (radius: the largest effective radius plus the skin).
  const NeighborList<Dim>& neighbors;
  const Options& options;
  const Material& fluid;
  const Vec<Dim>& gravity;
  const LatticeConstants& constants;
  Real l0;
  StepWorkspace& workspace;

  PositionColumns<Dim> positions() const {
    PositionColumns<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = std::as_const(particles).position(d);
    return x;
  }
  Real re_number_density() const { return options.re_number_density * l0; }
  Real re_laplacian() const { return options.re_laplacian * l0; }
};

}  // namespace mps
