/// @brief The aggregation multigrid of one process (solver/aggregation_multigrid.hpp) spread over
/// the ranks of a distributed run: each rank aggregates its own unknowns (aggregates never
/// cross a subdomain boundary), and the Galerkin product P^T A P keeps the couplings between
/// ranks, so every coarse level is again a matrix split across the ranks with ghost copies of
/// the coarse nodes its rows reach. The damped-Jacobi sweeps refresh those copies before each
/// residual; the coarsest level is gathered onto every rank and factorised densely there. So
/// the cycle sees the whole operator, as one process's does, and its CG iterations do not grow
/// with the rank count as those of blocks cut at the subdomains do (the rank-local
/// coarsening that Tuminaro & Tong 2000 and hypre's "local" aggregation use).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "distributed/communicator.hpp"
#include "distributed/distributed_pcg.hpp"
#include "distributed/halo.hpp"
#include "solver/aggregation_multigrid.hpp"

namespace mps::distributed {

/// One coarse level split across the ranks: rows.size() own nodes, whose rows reach own nodes
/// [0, own) and ghost copies [own, own + ghost_global.size()); the ghosts' global numbers,
/// ascending; the pattern that refreshes the copies; this rank's first global number.
struct DistributedLevel {
  multigrid_detail::Level rows;
  HaloPattern pattern;
  std::vector<std::uint64_t> ghost_global;
  std::uint64_t first_global = 0;
  std::uint64_t global_size = 0;
  std::size_t local_size() const noexcept { return rows.size() + ghost_global.size(); }
};

/// The next level's numbering from a level's rank-local aggregation (fine.aggregate over its
/// own nodes, `own_count` aggregates): the global numbers of this rank's aggregates, those of
/// the ghosts' aggregates (from their owners), the coarse ghosts and their pattern. On return
/// fine.aggregate covers the fine ghosts too, each naming its coarse ghost; `coarse` holds the
/// numbering and pattern, its rows still empty. Collective.
void number_coarse_level(const Communicator& comm, const HaloPattern& fine_pattern,
                         std::size_t fine_own, std::size_t fine_local, std::size_t own_count,
                         multigrid_detail::Level& fine, DistributedLevel& coarse);

/// The cycle below the fine level, on levels split across the ranks. Collective (every call).
class DistributedCoarseLevels {
 public:
  /// Takes level 1 (numbered and with its rows) and coarsens on until the global size is at
  /// most options.coarsest_nodes or a level is hardly coarser; the last level is gathered and
  /// factorised on every rank.
  DistributedCoarseLevels(const Communicator& comm, DistributedLevel first,
                          const AggregationMultigridOptions& options);
  /// levels()[0].rows.x ~ A_1^-1 levels()[0].rows.b: one cycle (V or W), collective.
  void solve() const;
  const multigrid_detail::Level& first() const noexcept { return levels_.front().rows; }
  std::size_t level_count() const noexcept { return levels_.size(); }
  std::uint64_t global_size(std::size_t l) const { return levels_[l].global_size; }
  /// The refreshes and bytes of the coarse levels' sweeps, and the coarsest level's gathers
  /// (as reductions), since construction.
  DistributedSolveCounts counts() const;

 private:
  void coarse_solve(std::size_t at) const;
  void cycle(std::size_t at) const;
  void refresh(std::size_t at) const;
  void solve_coarsest() const;

  const Communicator& comm_;
  multigrid_detail::CycleShape shape_;
  std::vector<DistributedLevel> levels_;
  multigrid_detail::Level gathered_;  ///< the coarsest level, whole, on every rank
  multigrid_detail::DenseSolver coarsest_;
  mutable HaloExchange exchange_;
  mutable std::size_t refreshes_ = 0, gathers_ = 0;
};

/// z = M^-1 r for distributed PCG (distributed_pcg.hpp): one multigrid cycle over the whole
/// operator across the ranks. `rows` is the local operator's short-range part (AssembledRows
/// and LinearOperator over own and ghost unknowns, own rows [0, pattern.owned) complete);
/// `pattern` the unknowns' halo. Both must outlive the preconditioner. The same bits run to run
/// for a fixed rank count, for any thread count. Construction and apply() are collective.
template <class Rows>
class DistributedMultigridPreconditioner {
 public:
  DistributedMultigridPreconditioner(const Communicator& comm, const HaloPattern& pattern,
                                     const Rows& rows, const AggregationMultigridOptions& options)
      : comm_(comm),
        pattern_(pattern),
        rows_(rows),
        correction_scale_(options.correction_scale),
        smoothing_steps_(options.smoothing_steps) {
    const std::size_t own = pattern.owned;
    const std::size_t local = rows.size();
    const auto is_unknown = rows.is_unknown();
    const auto diagonal = rows.diagonal();
    damped_inverse_diagonal_.assign(own, 0);
    for (std::size_t i = 0; i < own; ++i) {
      if (is_unknown[i])
        damped_inverse_diagonal_[i] = options.jacobi_weight / diagonal[i];
    }
    z_.assign(local, 0);
    product_.assign(local, 0);
    residual_.assign(own, 0);
    const auto row = [&](std::size_t i) {
      return std::pair{rows.row_columns(i), rows.row_weights(i)};
    };
    // Ghost columns lie beyond `own`: the aggregation looks at own neighbours only.
    const std::size_t own_count = multigrid_detail::aggregate_nodes(
        own, row, [&](std::size_t i) { return is_unknown[i] != 0; }, options.aggregate_size, fine_);
    if (comm.sum(std::uint64_t{own_count}) == 0)
      return;  // no unknowns anywhere: apply() passes r through
    DistributedLevel first;
    number_coarse_level(comm, pattern, own, local, own_count, fine_, first);
    multigrid_detail::galerkin_product(
        row, [&](std::size_t i) { return diagonal[i]; }, fine_, own_count,
        own_count + first.ghost_global.size(), first.rows);
    coarse_.emplace(comm, std::move(first), options);
  }

  /// z = M^-1 r over the own entries (length pattern.owned). Collective.
  void apply(std::span<const Real> r, std::span<Real> z) const {
    const std::size_t own = pattern_.owned;
    if (!coarse_) {
      std::copy(r.begin(), r.end(), z.begin());
      return;
    }
    const std::span<Real> zl(z_);
    parallel::for_each_index(own,
                             [&](std::size_t i) { zl[i] = damped_inverse_diagonal_[i] * r[i]; });
    for (int s = 1; s < smoothing_steps_; ++s)
      fine_sweep(r);
    fine_residual(r);
    const DistributedCoarseLevels& coarse = *coarse_;
    const multigrid_detail::Level& next = coarse.first();
    parallel::TbbLoops loops;
    multigrid_detail::restrict_to_coarse(fine_, residual_, next.b, loops);
    coarse.solve();
    multigrid_detail::prolong_and_add(fine_, correction_scale_, next.x, zl.first(own), loops);
    for (int s = 1; s < smoothing_steps_; ++s)
      fine_sweep(r);
    fine_residual(r);
    parallel::for_each_index(
        own, [&](std::size_t i) { z[i] = zl[i] + damped_inverse_diagonal_[i] * residual_[i]; });
  }

  /// Levels, the fine one included.
  std::size_t levels() const noexcept { return coarse_ ? 1 + coarse_->level_count() : 1; }
  /// What the applications cost in messages: every level's refreshes and bytes, the coarsest
  /// level's gathers (as reductions).
  DistributedSolveCounts counts() const {
    DistributedSolveCounts sum = coarse_ ? coarse_->counts() : DistributedSolveCounts{};
    sum.halo_refreshes += refreshes_;
    sum.halo_bytes += exchange_.bytes_sent();
    return sum;
  }

 private:
  /// residual = r - A z on the own rows, the ghosts of z refreshed first.
  void fine_residual(std::span<const Real> r) const {
    ++refreshes_;
    exchange_.refresh(comm_, pattern_, std::span<Real>(z_));
    rows_.apply(std::span<const Real>(z_), std::span<Real>(product_));
    parallel::for_each_index(pattern_.owned,
                             [&](std::size_t i) { residual_[i] = r[i] - product_[i]; });
  }
  void fine_sweep(std::span<const Real> r) const {
    fine_residual(r);
    parallel::for_each_index(pattern_.owned, [&](std::size_t i) {
      z_[i] += damped_inverse_diagonal_[i] * residual_[i];
    });
  }

  const Communicator& comm_;
  const HaloPattern& pattern_;
  const Rows& rows_;
  Real correction_scale_;
  int smoothing_steps_;
  std::vector<Real> damped_inverse_diagonal_;
  multigrid_detail::Level fine_;  ///< only the fine level's aggregation
  std::optional<DistributedCoarseLevels> coarse_;
  mutable std::vector<Real> z_, product_, residual_;
  mutable HaloExchange exchange_;
  mutable std::size_t refreshes_ = 0;
};

}  // namespace mps::distributed
