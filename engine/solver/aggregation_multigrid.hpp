/// @brief Aggregation multigrid preconditioner of the pressure matrix eq. (13): unsmoothed
/// aggregation (Braess, Computing 55, 1995; Notay, ETNA 37, 2010), the Galerkin coarse matrices
/// P^T A P, damped-Jacobi smoothing and a dense factorisation of the coarsest matrix. One V-cycle
/// (or W-cycle) per application. Its CG iterations barely grow with the unknown count (IC(0)'s grow
/// as N^0.47 on the dam-break systems: docs/performance.md).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "parallel/parallel.hpp"
#include "solver/assembled_rows.hpp"
#include "solver/pcg.hpp"

namespace mps {

struct AggregationMultigridOptions {
  /// Nodes an aggregate gathers at most: a node and its strongest free neighbours. 2^Dim halves
  /// the resolution per level (4 in 2D, 8 in 3D).
  std::size_t aggregate_size = 4;
  /// Damped-Jacobi sweeps before and after the coarse correction (the same number keeps the
  /// V-cycle symmetric).
  int smoothing_steps = 1;
  /// Jacobi damping omega of x += omega D^-1 (b - A x). Below 1 the sweep converges for any
  /// diagonally dominant A (the spectrum of D^-1 A lies in (0, 2)), which keeps M positive
  /// definite.
  double jacobi_weight = 0.95;
  /// The coarse correction is added times this factor on every level. Piecewise-constant
  /// prolongation makes the coarse problem too stiff, and an over-correction of 1.5-2
  /// compensates (Braess 1995; measured: docs/performance.md). Below 2
  /// the corrected error propagator stays an A-norm contraction, so M stays positive definite.
  double correction_scale = 1.8;
  /// Coarse solves per level: 1 is a V-cycle, 2 a W-cycle (the second solve corrects the first
  /// with its residual). With unsmoothed aggregation the V-cycle's convergence degrades with
  /// the number of levels, the W-cycle's hardly (Braess 1995, Notay 2010): on the dam-break
  /// systems CG takes 9-11 iterations from 800 to 51,000 unknowns against the V-cycle's 11-27,
  /// and the W-cycle is faster at every size (docs/performance.md). The default stays the
  /// V-cycle: with the W-cycle at the default tolerance the 2 s L/40 dam break of the validation
  /// suite threw one splash particle past the CFL bound (the guard fired at t = 0.94 s), which
  /// no V-cycle run did (docs/performance.md, "Why the default is the V-cycle").
  int cycles_per_level = 1;
  /// Coarsening stops once a level has at most this many nodes; that level is factorised.
  std::size_t coarsest_nodes = 96;
  /// At most this many levels (the fine one included).
  int max_levels = 20;
};

namespace multigrid_detail {

/// A coarse level: A_ij = -weights[k] for j = columns[k], k in [offsets[i], offsets[i + 1]), and
/// A_ii = diagonal[i]; and how its nodes gather into the next level's (aggregate[i] names node i's
/// coarse node; the members of coarse node c are members[member_offsets[c] ...]).
struct Level {
  std::vector<std::size_t> offsets;
  std::vector<std::uint32_t> columns;
  std::vector<Real> weights;
  std::vector<Real> diagonal;
  std::vector<Real> damped_inverse_diagonal;  // omega / A_ii
  std::vector<std::uint32_t> aggregate;
  std::vector<std::size_t> member_offsets;
  std::vector<std::uint32_t> members;
  // Scratch of one application: the right-hand side, the iterate, the residual, and the first
  // solve's iterate of a W-cycle.
  mutable std::vector<Real> b, x, r, first;
  std::size_t size() const noexcept { return diagonal.size(); }
  /// Bytes of every array (capacities).
  std::size_t bytes() const noexcept {
    return sizeof(std::size_t) * (offsets.capacity() + member_offsets.capacity()) +
           sizeof(std::uint32_t) *
               (columns.capacity() + aggregate.capacity() + members.capacity()) +
           sizeof(Real) *
               (weights.capacity() + diagonal.capacity() + damped_inverse_diagonal.capacity() +
                b.capacity() + x.capacity() + r.capacity() + first.capacity());
  }
};

inline constexpr std::uint32_t no_aggregate = std::numeric_limits<std::uint32_t>::max();

/// Nodes per independently aggregated range of aggregate_nodes.
inline constexpr std::size_t aggregation_block = 16384;

/// Greedy aggregation in index order (the Morton order of the particles, so aggregates are
/// compact): an unaggregated node gathers up to size - 1 of its unaggregated neighbours with the
/// largest weights (the nearest particles); a node whose neighbours are all taken joins the
/// aggregate of its strongest neighbour, one with no free neighbour forms its own. Inactive
/// nodes (not unknowns) get no aggregate. The nodes are cut into ranges of aggregation_block,
/// aggregated in parallel, each looking only at neighbours in its own range (a fixed cut, so
/// the same aggregates for any thread count), then numbered range by range. Fills aggregate,
/// members and member_offsets; returns the aggregate count.
template <class Row, class Active>
std::size_t aggregate_nodes(std::size_t n, const Row& row, const Active& active, std::size_t size,
                            Level& level) {
  auto& aggregate = level.aggregate;
  aggregate.assign(n, no_aggregate);
  const std::size_t blocks = (n + aggregation_block - 1) / aggregation_block;
  std::vector<std::uint32_t> block_count(blocks + 1, 0);  // aggregates, then their prefix sums
  std::vector<std::size_t> block_members(blocks + 1, 0);  // aggregated nodes, likewise
  parallel::for_each_task(blocks, [&](std::size_t block) {
    const std::size_t begin = block * aggregation_block;
    const std::size_t end = std::min(n, begin + aggregation_block);
    const auto inside = [&](std::uint32_t j) { return j >= begin && j < end; };
    std::vector<std::uint32_t> chosen;
    std::vector<Real> chosen_weight;
    std::vector<std::uint32_t> leftovers;
    std::uint32_t count = 0;  // numbered within the block first
    for (std::size_t i = begin; i < end; ++i) {
      if (!active(i) || aggregate[i] != no_aggregate)
        continue;
      const auto [columns, weights] = row(i);
      chosen.clear();
      chosen_weight.clear();
      bool has_neighbour = false;
      for (std::size_t k = 0; k < columns.size(); ++k) {
        const std::uint32_t j = columns[k];
        if (!inside(j))
          continue;
        has_neighbour = true;
        if (aggregate[j] != no_aggregate)
          continue;
        // Keep the size - 1 strongest in descending order (insertion into a short list).
        const Real w = weights[k];
        std::size_t at = chosen.size();
        while (at > 0 && chosen_weight[at - 1] < w)
          --at;
        if (at >= size - 1)
          continue;
        chosen.insert(chosen.begin() + static_cast<std::ptrdiff_t>(at), j);
        chosen_weight.insert(chosen_weight.begin() + static_cast<std::ptrdiff_t>(at), w);
        if (chosen.size() > size - 1) {
          chosen.pop_back();
          chosen_weight.pop_back();
        }
      }
      if (chosen.empty() && has_neighbour) {
        leftovers.push_back(static_cast<std::uint32_t>(i));
        continue;
      }
      aggregate[i] = count;
      for (const std::uint32_t j : chosen)
        aggregate[j] = count;
      ++count;
    }
    for (const std::uint32_t i : leftovers) {
      const auto [columns, weights] = row(i);
      Real best = -1;
      for (std::size_t k = 0; k < columns.size(); ++k) {
        const std::uint32_t j = columns[k];
        if (inside(j) && weights[k] > best && aggregate[j] != no_aggregate) {
          best = weights[k];
          aggregate[i] = aggregate[j];
        }
      }
      if (aggregate[i] == no_aggregate)
        aggregate[i] = count++;
    }
    block_count[block + 1] = count;
    std::size_t members = 0;
    for (std::size_t i = begin; i < end; ++i)
      members += aggregate[i] != no_aggregate;
    block_members[block + 1] = members;
  });
  for (std::size_t block = 0; block < blocks; ++block) {
    block_count[block + 1] += block_count[block];
    block_members[block + 1] += block_members[block];
  }
  const std::uint32_t count = block_count[blocks];
  // Members of every aggregate, in increasing node order. A block's aggregates hold only its
  // own nodes, so each block numbers its aggregates and lists their members on its own.
  level.member_offsets.assign(count + 1, 0);
  level.members.resize(block_members[blocks]);
  parallel::for_each_task(blocks, [&](std::size_t block) {
    const std::size_t begin = block * aggregation_block;
    const std::size_t end = std::min(n, begin + aggregation_block);
    const std::uint32_t first = block_count[block], last = block_count[block + 1];
    // next[c - first]: where the next member of aggregate c goes (this block writes only the
    // offsets [first, last) and its own range of members).
    std::vector<std::size_t> next(last - first + 1, 0);
    for (std::size_t i = begin; i < end; ++i) {
      if (aggregate[i] == no_aggregate)
        continue;
      aggregate[i] += first;
      ++next[aggregate[i] - first + 1];
    }
    next[0] = block_members[block];
    for (std::uint32_t c = first; c < last; ++c) {
      next[c - first + 1] += next[c - first];
      level.member_offsets[c] = next[c - first];
    }
    for (std::size_t i = begin; i < end; ++i) {
      if (aggregate[i] != no_aggregate)
        level.members[next[aggregate[i] - first]++] = static_cast<std::uint32_t>(i);
    }
  });
  level.member_offsets[count] = block_members[blocks];
  return count;
}

/// Coarse rows per task of galerkin_product.
inline constexpr std::size_t galerkin_chunk = 512;

/// coarse = P^T A P for the piecewise-constant P of fine.aggregate: A_IJ sums A_ij over i in I,
/// j in J. Off-diagonal entries stay non-positive, so the coarse matrix is again an M-matrix
/// given as weights. Rows in member order, columns in first-seen order; chunks of
/// galerkin_chunk coarse rows are gathered in parallel into their own buffers, then copied in
/// order: the same bits for any thread count. The coarse rows are [0, coarse_count); the
/// columns [0, column_count), column_count >= coarse_count (a distributed level's columns go
/// on to the ghost copies of other ranks' coarse nodes, which get no row).
template <class Row, class Diagonal>
void galerkin_product(const Row& row, const Diagonal& diagonal, const Level& fine,
                      std::size_t coarse_count, std::size_t column_count, Level& coarse) {
  constexpr std::uint32_t unseen = std::numeric_limits<std::uint32_t>::max();
  struct Chunk {
    std::vector<std::uint32_t> row_lengths, columns;
    std::vector<Real> weights;
  };
  const std::size_t chunks = (coarse_count + galerkin_chunk - 1) / galerkin_chunk;
  std::vector<Chunk> gathered(chunks);
  coarse.diagonal.assign(coarse_count, 0);
  // where[c]: the slot of coarse column c in the row being summed, or unseen. One array per
  // thread, filled once: each row resets the entries it set, so the next row (or chunk) finds
  // them unseen again. (One per chunk was coarse_count x chunks fills, quadratic in N.)
  std::vector<std::vector<std::uint32_t>> where_per_thread;
  const auto gather = [&](std::size_t chunk_index, std::vector<std::uint32_t>& where) {
    if (where.size() != column_count)
      where.assign(column_count, unseen);
    Chunk& chunk = gathered[chunk_index];
    const std::size_t first = chunk_index * galerkin_chunk;
    const std::size_t last = std::min(coarse_count, first + galerkin_chunk);
    std::size_t bound = 0;  // the chunk's rows hold at most its members' entries
    for (std::size_t m = fine.member_offsets[first]; m < fine.member_offsets[last]; ++m)
      bound += row(fine.members[m]).first.size();
    chunk.columns.reserve(bound);
    chunk.weights.reserve(bound);
    chunk.row_lengths.reserve(last - first);
    for (std::size_t c = first; c < last; ++c) {
      const std::size_t row_begin = chunk.columns.size();
      Real diagonal_sum = 0;
      for (std::size_t m = fine.member_offsets[c]; m < fine.member_offsets[c + 1]; ++m) {
        const std::uint32_t i = fine.members[m];
        diagonal_sum += diagonal(i);
        const auto [columns, weights] = row(i);
        for (std::size_t k = 0; k < columns.size(); ++k) {
          const std::uint32_t to = fine.aggregate[columns[k]];
          if (to == c) {
            diagonal_sum -= weights[k];
          } else if (where[to] == unseen) {
            where[to] = static_cast<std::uint32_t>(chunk.columns.size() - row_begin);
            chunk.columns.push_back(to);
            chunk.weights.push_back(weights[k]);
          } else {
            chunk.weights[row_begin + where[to]] += weights[k];
          }
        }
      }
      for (std::size_t k = row_begin; k < chunk.columns.size(); ++k)
        where[chunk.columns[k]] = unseen;
      coarse.diagonal[c] = diagonal_sum;
      chunk.row_lengths.push_back(static_cast<std::uint32_t>(chunk.columns.size() - row_begin));
    }
  };
  if (fine.members.size() < parallel::serial_threshold) {
    where_per_thread.resize(1);
    for (std::size_t t = 0; t < chunks; ++t)
      gather(t, where_per_thread[0]);
  } else {
    parallel::for_each_task_with_scratch(chunks, where_per_thread, gather);
  }
  coarse.offsets.assign(coarse_count + 1, 0);
  std::vector<std::size_t> chunk_begin(chunks + 1, 0);
  for (std::size_t t = 0; t < chunks; ++t) {
    chunk_begin[t + 1] = chunk_begin[t] + gathered[t].columns.size();
    std::size_t at = chunk_begin[t];
    for (std::size_t r = 0; r < gathered[t].row_lengths.size(); ++r) {
      at += gathered[t].row_lengths[r];
      coarse.offsets[t * galerkin_chunk + r + 1] = at;
    }
  }
  coarse.columns.resize(chunk_begin[chunks]);
  coarse.weights.resize(chunk_begin[chunks]);
  parallel::for_each_task(chunks, [&](std::size_t t) {
    std::copy(gathered[t].columns.begin(), gathered[t].columns.end(),
              coarse.columns.begin() + static_cast<std::ptrdiff_t>(chunk_begin[t]));
    std::copy(gathered[t].weights.begin(), gathered[t].weights.end(),
              coarse.weights.begin() + static_cast<std::ptrdiff_t>(chunk_begin[t]));
  });
}

/// galerkin_product with as many columns as rows (one process).
template <class Row, class Diagonal>
void galerkin_product(const Row& row, const Diagonal& diagonal, const Level& fine,
                      std::size_t coarse_count, Level& coarse) {
  galerkin_product(row, diagonal, fine, coarse_count, coarse_count, coarse);
}

/// The coarsest matrix factorised densely (Eigen's LDL^T with pivoting): x = A^-1 b.
class DenseSolver {
 public:
  DenseSolver();
  ~DenseSolver();
  DenseSolver(DenseSolver&&) noexcept;
  DenseSolver& operator=(DenseSolver&&) noexcept;
  void factorize(const Level& level);
  void solve(const Level& level) const;  // level.x = A^-1 level.b

 private:
  struct Factor;
  std::unique_ptr<Factor> factor_;
};

/// How the cycle below the fine level runs.
struct CycleShape {
  int smoothing_steps;
  Real correction_scale;
  int cycles_per_level;
};

/// Everything below the fine level: levels[at].x ~ A_at^-1 levels[at].b by cycles_per_level
/// cycles (each from the residual of the last), each one smoothing, the same solve one level
/// down, smoothing; exact on the coarsest level. On `loops` (parallel::TbbLoops or a
/// parallel::LoopTeam, the two instantiated), as the two transfers below.
template <class Loops>
void coarse_solve(std::span<const Level> levels, const DenseSolver& coarsest, std::size_t at,
                  const CycleShape& shape, Loops& loops);

/// Fills damped_inverse_diagonal and sizes the scratch vectors of a coarse level (`first` only
/// for a W-cycle).
void prepare_level(Level& level, const AggregationMultigridOptions& options);

/// coarse_b[c] = sum of residual over the members of aggregate c of `fine`.
template <class Loops>
void restrict_to_coarse(const Level& fine, std::span<const Real> residual, std::span<Real> coarse_b,
                        Loops& loops);

/// x[i] += scale coarse_x[aggregate of i], for every node of `fine` in an aggregate.
template <class Loops>
void prolong_and_add(const Level& fine, Real scale, std::span<const Real> coarse_x,
                     std::span<Real> x, Loops& loops);

/// level.r = level.b - A level.x over the level's rows (level.x may hold more entries than the
/// level has rows: a distributed level's ghost copies, which its columns reach).
template <class Loops>
void residual(const Level& level, Loops& loops);

/// level.x += omega D^-1 (level.b - A level.x) over the level's rows.
template <class Loops>
void sweep(const Level& level, Loops& loops);

}  // namespace multigrid_detail

/// Whether an operator's residual r = b - A x runs on `loops`.
template <class Op, class Loops>
concept ResidualOn = requires(const Op& a, std::span<const Real> x, std::span<Real> y,
                              Loops& loops) {
  a.residual(x, x, y, loops);
};
/// Loops on which the fine level Op runs (its residual).
template <class Loops, class Op>
concept FineLevelLoops = ResidualOn<Op, Loops>;

/// M^-1 r = one multigrid cycle for A z = r from z = 0: on each level `smoothing_steps`
/// damped-Jacobi sweeps, the residual restricted to the next level (sums over aggregates), the
/// next level solved by `cycles_per_level` cycles (a V-cycle by default), the coarse correction
/// prolonged back (piecewise constant), the same sweeps again; the coarsest level is solved
/// exactly. Pre- and post-smoothing are the same symmetric sweeps, so M is symmetric, and
/// positive definite (the damped Jacobi sweeps converge in the A-norm and the exact coarse
/// correction is an A-orthogonal projection). Non-unknown entries pass through (z_i = r_i).
/// The fine level is the operator itself (its apply() and rows); the operator must outlive the
/// preconditioner. Setup is serial and deterministic; the sweeps, restrictions and products run
/// in parallel with the same bits for any thread count. apply() uses scratch vectors: not for
/// concurrent calls on one object.
template <class Op>
requires AssembledRows<Op> && LinearOperator<Op>
class AggregationMultigridPreconditioner {
 public:
  explicit AggregationMultigridPreconditioner(const Op& a,
                                              const AggregationMultigridOptions& options = {})
      : a_(a), shape_{options.smoothing_steps, options.correction_scale, options.cycles_per_level} {
    const auto reject = [](const char* field, double value, const char* expected) {
      throw std::invalid_argument(std::string("AggregationMultigridPreconditioner: ") + field +
                                  " = " + std::to_string(value) + ", expected " + expected);
    };
    if (options.aggregate_size < 2)
      reject("aggregate_size", static_cast<double>(options.aggregate_size), "at least 2");
    if (options.smoothing_steps < 1)
      reject("smoothing_steps", options.smoothing_steps, "at least 1");
    if (!(options.jacobi_weight > 0 && options.jacobi_weight < 1))
      reject("jacobi_weight", options.jacobi_weight, "a value in (0, 1)");
    if (!(options.correction_scale > 0 && options.correction_scale < 2))
      reject("correction_scale", options.correction_scale, "a value in (0, 2)");
    if (options.cycles_per_level < 1 || options.cycles_per_level > 2)
      reject("cycles_per_level", options.cycles_per_level, "1 (V-cycle) or 2 (W-cycle)");
    const std::size_t n = a.size();
    const auto is_unknown = a.is_unknown();
    const auto diagonal = a.diagonal();
    damped_inverse_diagonal_.assign(n, 0);
    parallel::for_each_index(n, [&](std::size_t i) {
      if (is_unknown[i])
        damped_inverse_diagonal_[i] = options.jacobi_weight / diagonal[i];
    });
    residual_.assign(n, 0);
    // Level 0 is the operator; levels_[0] holds only its aggregation into levels_[1].
    levels_.emplace_back();
    const auto fine_row = [&](std::size_t i) {
      return std::pair{a.row_columns(i), a.row_weights(i)};
    };
    std::size_t count = multigrid_detail::aggregate_nodes(
        n, fine_row, [&](std::size_t i) { return is_unknown[i] != 0; }, options.aggregate_size,
        levels_[0]);
    if (count == 0) {  // no unknowns: apply() passes everything through
      levels_.clear();
      return;
    }
    levels_.emplace_back();
    multigrid_detail::galerkin_product(
        fine_row, [&](std::size_t i) { return diagonal[i]; }, levels_[0], count, levels_[1]);
    multigrid_detail::prepare_level(levels_[1], options);
    while (levels_.back().size() > options.coarsest_nodes &&
           static_cast<int>(levels_.size()) < options.max_levels) {
      auto& fine = levels_.back();
      const auto row = [&](std::size_t i) {
        const std::size_t begin = fine.offsets[i], end = fine.offsets[i + 1];
        return std::pair{std::span<const std::uint32_t>(fine.columns.data() + begin, end - begin),
                         std::span<const Real>(fine.weights.data() + begin, end - begin)};
      };
      count = multigrid_detail::aggregate_nodes(
          fine.size(), row, [](std::size_t) { return true; }, options.aggregate_size, fine);
      if (count * 10 > fine.size() * 9)
        break;  // hardly coarser: factorise this level
      multigrid_detail::Level coarse;
      multigrid_detail::galerkin_product(
          row, [&](std::size_t i) { return fine.diagonal[i]; }, fine, count, coarse);
      multigrid_detail::prepare_level(coarse, options);
      levels_.push_back(std::move(coarse));
    }
    levels_.back().aggregate.clear();
    coarsest_.factorize(levels_.back());
  }

  /// z = M^-1 r.
  void apply(std::span<const Real> r, std::span<Real> z) const {
    parallel::TbbLoops loops;
    run_cycle(
        r, z, [](Real, Real) {}, loops);
  }

  /// z = M^-1 r and r . z, the dot product summed in the pass that writes z (the same bits as
  /// dot(r, z) after apply: the same blocks, summed in the same order); on `loops`
  /// (parallel::TbbLoops or a parallel::LoopTeam). Offered only where the fine operator's
  /// residual runs on `loops` too: on a LoopTeam a product on oneTBB's loops would
  /// find the team's helpers busy spinning and run alone (so CG then stays on oneTBB's loops,
  /// runs_on_loop_team).
  template <FineLevelLoops<Op> Loops>
  Real apply_and_dot(std::span<const Real> r, std::span<Real> z, Loops& loops) const {
    return run_cycle(r, z, std::multiplies<Real>(), loops);
  }
  Real apply_and_dot(std::span<const Real> r, std::span<Real> z) const {
    parallel::TbbLoops loops;
    return run_cycle(r, z, std::multiplies<Real>(), loops);
  }

  /// Levels, the fine one included (0 without unknowns).
  std::size_t levels() const noexcept { return levels_.size(); }
  /// Nodes of level l (level 0: the operator's size).
  std::size_t level_size(std::size_t l) const { return l == 0 ? a_.size() : levels_[l].size(); }
  /// Bytes the preconditioner holds beyond the operator (the fine level's scratch and
  /// aggregation, every coarse level, the dense coarsest factor).
  std::size_t bytes() const noexcept {
    std::size_t sum = sizeof(Real) * (damped_inverse_diagonal_.capacity() + residual_.capacity());
    for (const auto& level : levels_)
      sum += level.bytes();
    if (!levels_.empty())
      sum += sizeof(Real) * levels_.back().size() * levels_.back().size();
    return sum;
  }
  /// Stored off-diagonal entries of all coarse levels.
  std::size_t coarse_nonzeros() const noexcept {
    std::size_t sum = 0;
    for (std::size_t l = 1; l < levels_.size(); ++l)
      sum += levels_[l].columns.size();
    return sum;
  }

 private:
  /// z = M^-1 r; the last pass, which writes every z_i, also sums term(r_i, z_i) over i (in
  /// deterministic_sum's blocks) unless term returns nothing.
  template <class Term, class Loops>
  Real run_cycle(std::span<const Real> r, std::span<Real> z, const Term& term, Loops& loops) const {
    const std::size_t n = a_.size();
    const auto is_unknown = a_.is_unknown();
    // The last pass: z_i = last(i) for every i.
    const auto finish = [&](const auto& last) -> Real {
      if constexpr (std::is_void_v<std::invoke_result_t<Term, Real, Real>>) {
        loops.for_each_index(n, [&](std::size_t i) { z[i] = last(i); });
        return 0;
      } else {
        return loops.deterministic_sum(n, [&](std::size_t i) {
          z[i] = last(i);
          return term(r[i], z[i]);
        });
      }
    };
    if (levels_.empty())
      return finish([&](std::size_t i) { return is_unknown[i] ? Real(0) : r[i]; });
    const std::span<Real> residual(residual_);
    // Pre-smoothing from z = 0: the first sweep is z = omega D^-1 r.
    loops.for_each_index(n, [&](std::size_t i) { z[i] = damped_inverse_diagonal_[i] * r[i]; });
    for (int sweep = 1; sweep < shape_.smoothing_steps; ++sweep)
      fine_sweep(r, z, loops);
    fine_residual(r, z, loops);
    const auto& coarse = levels_[1];
    multigrid_detail::restrict_to_coarse(levels_[0], residual, coarse.b, loops);
    multigrid_detail::coarse_solve(levels_, coarsest_, 1, shape_, loops);
    multigrid_detail::prolong_and_add(levels_[0], shape_.correction_scale, coarse.x, z, loops);
    for (int sweep = 1; sweep < shape_.smoothing_steps; ++sweep)
      fine_sweep(r, z, loops);
    // The last sweep, and the pass-through of the non-unknowns, in one loop.
    fine_residual(r, z, loops);
    return finish([&](std::size_t i) {
      return is_unknown[i] ? z[i] + damped_inverse_diagonal_[i] * residual[i] : r[i];
    });
  }

  /// residual = r - A z (in the operator's own pass where it offers one).
  template <class Loops>
  void fine_residual(std::span<const Real> r, std::span<const Real> z, Loops& loops) const {
    const std::span<Real> residual(residual_);
    if constexpr (ResidualOn<Op, Loops>) {
      a_.residual(r, z, residual, loops);
    } else {
      a_.apply(z, residual);
      loops.for_each_index(a_.size(), [&](std::size_t i) { residual[i] = r[i] - residual[i]; });
    }
  }
  /// z += omega D^-1 (r - A z).
  template <class Loops>
  void fine_sweep(std::span<const Real> r, std::span<Real> z, Loops& loops) const {
    fine_residual(r, z, loops);
    loops.for_each_index(
        a_.size(), [&](std::size_t i) { z[i] += damped_inverse_diagonal_[i] * residual_[i]; });
  }

  const Op& a_;
  multigrid_detail::CycleShape shape_;
  std::vector<Real> damped_inverse_diagonal_;
  mutable std::vector<Real> residual_;
  std::vector<multigrid_detail::Level> levels_;
  multigrid_detail::DenseSolver coarsest_;
};

}  // namespace mps
