/// @brief The distributed pressure solve: the local operator over own and ghost unknowns, the
/// own block for the preconditioner, and distributed PCG.
#include "distributed/distributed_pressure.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "distributed/boomeramg_preconditioner.hpp"
#include "distributed/distributed_multigrid.hpp"
#include "scheme/pressure_solve.hpp"
#include "solver/aggregation_multigrid.hpp"
#include "solver/incomplete_cholesky.hpp"
#include "solver/pcg.hpp"

namespace mps::distributed {
namespace {

/// z = M^-1 r on the own entries by a preconditioner of the own block.
template <class Pre>
struct OwnBlock {
  const Pre& preconditioner;
  void apply(std::span<const Real> r, std::span<Real> z) const { preconditioner.apply(r, z); }
};

}  // namespace

DistributedPreconditioner resolved_preconditioner(DistributedPreconditioner choice, int ranks) {
  if (choice != DistributedPreconditioner::automatic)
    return choice;
  return ranks >= boomeramg_from_ranks ? DistributedPreconditioner::boomeramg
                                       : DistributedPreconditioner::multigrid;
}

template <int Dim>
DistributedPressureResult solve_distributed_pressure(const Communicator& comm,
                                                     const HaloPattern& halo,
                                                     const StepContext<Dim>& context,
                                                     PressureSystem& system) {
  const SolverOptions& solver = context.options.solver;
  if (!solver.cache_weights)
    throw std::invalid_argument("solve_distributed_pressure: needs solver.cache_weights = true");
  const UnknownNumbering& unknowns = system.unknowns;
  const std::size_t m = unknowns.size();
  const std::size_t owned =
      static_cast<std::size_t>(std::lower_bound(unknowns.particle.begin(), unknowns.particle.end(),
                                                static_cast<std::uint32_t>(halo.owned)) -
                               unknowns.particle.begin());
  DistributedPressureResult result;
  result.owned_unknowns = owned;
  result.ghost_unknowns = m - owned;
  const HaloPattern pattern = restrict_pattern(comm, halo, unknowns.column, owned);

  PreconditionerKind choice = solver.preconditioner;
  if (choice == PreconditionerKind::automatic)
    choice = PreconditionerKind::aggregation_multigrid;
  const Real strong_radius = choice == PreconditionerKind::aggregation_multigrid
                                 ? solver.multigrid_smoothing_radius * context.l0
                                 : Real(0);
  // The local rows over own and ghost unknowns (CG's products), and the own block: the same rows
  // with the columns of ghost unknowns dropped, the diagonal whole (the preconditioner's). With
  // no ghost unknowns (one rank) the two are one operator. Both keep their arrays in the
  // workspace from one step to the next.
  auto& workspace = context.workspace;
  const bool has_ghost_unknowns = comm.sum(std::uint64_t{m - owned}) > 0;
  // BoomerAMG coarsens the short-range pairs as the multigrid does (multigrid_smoothing_radius:
  // 2.4x faster setup than the whole rows in 3D, at 12 iterations instead of 6).
  const DistributedPreconditioner across_ranks =
      resolved_preconditioner(context.options.distributed.preconditioner, comm.size());
  const bool amg = across_ranks == DistributedPreconditioner::boomeramg;
  // The multigrid across the ranks likewise, on the whole local rows' short-range pairs.
  const bool across = across_ranks == DistributedPreconditioner::multigrid;
  const Real amg_radius = solver.multigrid_smoothing_radius * context.l0;
  CachedPressureOperator<Dim, Real> local =
      gather_pressure_operator<Dim, Real>(context, system,
                                          amg || across        ? amg_radius
                                          : has_ghost_unknowns ? Real(0)
                                                               : strong_radius,
                                          std::move(workspace.pressure_operator));
  UnknownNumbering own_numbering;
  std::vector<Real> own_diagonal;
  std::optional<CachedPressureOperator<Dim, Real>> separate_block;
  if (has_ghost_unknowns && !amg && !across) {
    own_numbering.particle.assign(unknowns.particle.begin(),
                                  unknowns.particle.begin() + static_cast<std::ptrdiff_t>(owned));
    own_numbering.column = unknowns.column;
    for (auto& column : own_numbering.column) {
      if (column != UnknownNumbering::none && column >= owned)
        column = UnknownNumbering::none;
    }
    own_diagonal.assign(owned, 0);
    const auto kind = std::as_const(context.particles).kind();
    separate_block.emplace(
        context.neighbors, context.positions(), own_numbering, std::span<Real>(own_diagonal),
        context.re_laplacian(), pressure_pair_weight(context),
        [kind](std::uint32_t j) { return !is_dummy(kind[j]); }, system.shift,
        std::move(workspace.pressure_operator_own_block), strong_radius);
  }
  const CachedPressureOperator<Dim, Real>& own_block = separate_block ? *separate_block : local;
  const std::span<const Real> block_diagonal =
      separate_block ? std::span<const Real>(own_diagonal) : system.unknown_diagonal;

  const std::span<const Real> b(system.unknown_source);
  const std::span<Real> p(system.unknown_solution);
  const auto multigrid_options = [&] {
    AggregationMultigridOptions multigrid;
    multigrid.aggregate_size = std::size_t{1} << Dim;
    multigrid.cycles_per_level =
        takes_w_cycle(solver.multigrid_cycle,
                      static_cast<std::size_t>(comm.sum(std::uint64_t{owned})))
            ? 2
            : 1;
    return multigrid;
  };
  // The preconditioners that couple the ranks read the local rows' short-range part.
  const auto on_short_range_rows = [&](const auto& solve) {
    if (local.has_strong_part())
      solve(local.strong_part());
    else
      solve(local);
  };
  if (across) {
    on_short_range_rows([&](const auto& rows) {
      const DistributedMultigridPreconditioner preconditioner(comm, pattern, rows,
                                                              multigrid_options());
      result.solver = distributed_conjugate_gradient(comm, pattern, local, preconditioner, b, p,
                                                     solver, &result.counts);
      const DistributedSolveCounts cycles = preconditioner.counts();
      result.counts.halo_refreshes += cycles.halo_refreshes;
      result.counts.reductions += cycles.reductions;
      result.counts.halo_bytes += cycles.halo_bytes;
    });
  } else if (amg) {
    on_short_range_rows([&](const auto& rows) {
      const BoomerAmgPreconditioner preconditioner(comm, pattern, rows);
      result.solver = distributed_conjugate_gradient(comm, pattern, local, preconditioner, b, p,
                                                     solver, &result.counts);
    });
  } else
    switch (choice) {
      case PreconditionerKind::incomplete_cholesky: {
        IncompleteCholeskyOptions ic;
        ic.single_precision_factor = solver.preconditioner_precision == Precision::single_precision;
        ic.blocks = static_cast<std::size_t>(solver.preconditioner_blocks);
        IncompleteCholeskyPreconditioner factor;
        factor.factorize(own_block, ic);
        result.solver = distributed_conjugate_gradient(
            comm, pattern, local, OwnBlock<decltype(factor)>{factor}, b, p, solver, &result.counts);
        break;
      }
      case PreconditionerKind::aggregation_multigrid: {
        const AggregationMultigridOptions multigrid = multigrid_options();
        const auto solve_with = [&](const auto& rows) {
          const AggregationMultigridPreconditioner preconditioner(rows, multigrid);
          return distributed_conjugate_gradient(comm, pattern, local,
                                                OwnBlock<decltype(preconditioner)>{preconditioner},
                                                b, p, solver, &result.counts);
        };
        result.solver = own_block.has_strong_part() ? solve_with(own_block.strong_part())
                                                    : solve_with(own_block);
        break;
      }
      default: {
        const JacobiPreconditioner jacobi{block_diagonal};
        result.solver = distributed_conjugate_gradient(comm, pattern, local,
                                                       OwnBlock<JacobiPreconditioner>{jacobi}, b, p,
                                                       solver, &result.counts);
        break;
      }
    }
  workspace.pressure_operator = local.release_storage();
  if (separate_block)
    workspace.pressure_operator_own_block = separate_block->release_storage();
  // The pressure column: the solution at the unknowns (own and ghost), 0 elsewhere.
  const bool clamp = context.options.clamp_negative_pressure;
  auto pressure = context.particles.pressure();
  for (std::size_t i = 0; i < pressure.size(); ++i) {
    const std::uint32_t u = unknowns.column[i];
    pressure[i] = u == UnknownNumbering::none ? Real(0) : (clamp ? std::max(p[u], Real(0)) : p[u]);
  }
  return result;
}

template DistributedPressureResult solve_distributed_pressure<2>(const Communicator&,
                                                                 const HaloPattern&,
                                                                 const StepContext<2>&,
                                                                 PressureSystem&);
template DistributedPressureResult solve_distributed_pressure<3>(const Communicator&,
                                                                 const HaloPattern&,
                                                                 const StepContext<3>&,
                                                                 PressureSystem&);

}  // namespace mps::distributed
