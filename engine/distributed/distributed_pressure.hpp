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

/// The preconditioner a run on `ranks` ranks takes (DistributedOptions::preconditioner; automatic:
/// the multigrid across the ranks below boomeramg_from_ranks, BoomerAMG from there).
DistributedPreconditioner resolved_preconditioner(DistributedPreconditioner choice, int ranks);

/// From this many ranks `automatic` takes BoomerAMG: the multigrid's coarsest level holds at least
/// one node per rank and is factorised densely on every rank (ranks^3 / 3 flops a step: 4.5e7 at
/// 512, twice the modelled compute of a step there; docs/scaling.md, "A model of 10^8 particles").
inline constexpr int boomeramg_from_ranks = 512;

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
