/// @brief The pressure Poisson equation (13) on a subdomain: the system assembled by the
/// engine's own stage over the local store (own rows complete, ghost rows ignored), solved by
/// distributed PCG with a rank-local block preconditioner (each rank's own block of A, as the
/// multigrid or the incomplete Cholesky factor of one process would see it) or Jacobi.
#pragma once

#include "distributed/communicator.hpp"
#include "distributed/distributed_pcg.hpp"
#include "distributed/halo.hpp"
#include "scheme/step_context.hpp"

namespace mps::distributed {

struct DistributedPressureResult {
  SolverReport solver;
  DistributedSolveCounts counts;
  std::size_t owned_unknowns = 0;  ///< this rank's
  std::size_t ghost_unknowns = 0;  ///< copies of other ranks' unknowns this rank's rows read
};

/// Whether a run on `ranks` ranks preconditions with BoomerAMG (DistributedOptions::preconditioner;
/// automatic: from 8 ranks).
bool uses_boomeramg(DistributedPreconditioner choice, int ranks);

/// Solves the system assemble_pressure_system left in `system` (cached weights: its unknowns
/// are numbered in row order, so the own rows [0, halo.owned) come first) and writes the
/// pressure column of own and ghost rows. `halo` is the particles' pattern; the ghost rows'
/// conditions must be their owners'. The preconditioner: DistributedOptions::preconditioner,
/// BoomerAMG across the ranks or SolverOptions::preconditioner (automatic: aggregation
/// multigrid) on this rank's block. Collective.
template <int Dim>
DistributedPressureResult solve_distributed_pressure(const Communicator& comm,
                                                     const HaloPattern& halo,
                                                     const StepContext<Dim>& context,
                                                     PressureSystem& system);

extern template DistributedPressureResult solve_distributed_pressure<2>(const Communicator&,
                                                                        const HaloPattern&,
                                                                        const StepContext<2>&,
                                                                        PressureSystem&);
extern template DistributedPressureResult solve_distributed_pressure<3>(const Communicator&,
                                                                        const HaloPattern&,
                                                                        const StepContext<3>&,
                                                                        PressureSystem&);

}  // namespace mps::distributed
