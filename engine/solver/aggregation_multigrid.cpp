/// @brief The coarse levels of AggregationMultigridPreconditioner: sweeps, transfers and the
/// dense coarsest solve.
#include "solver/aggregation_multigrid.hpp"

#include <Eigen/Dense>

#include "simd/interaction_kernels.hpp"

namespace mps::multigrid_detail {

struct DenseSolver::Factor {
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
};

DenseSolver::DenseSolver() = default;
DenseSolver::~DenseSolver() = default;
DenseSolver::DenseSolver(DenseSolver&&) noexcept = default;
DenseSolver& DenseSolver::operator=(DenseSolver&&) noexcept = default;

void DenseSolver::factorize(const Level& level) {
  const auto n = static_cast<Eigen::Index>(level.size());
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    dense(i, i) = level.diagonal[static_cast<std::size_t>(i)];
    for (std::size_t k = level.offsets[static_cast<std::size_t>(i)];
         k < level.offsets[static_cast<std::size_t>(i) + 1]; ++k) {
      dense(i, level.columns[k]) = -level.weights[k];
    }
  }
  if (!factor_)
    factor_ = std::make_unique<Factor>();
  factor_->ldlt.compute(dense);
  if (factor_->ldlt.info() != Eigen::Success)
    throw std::runtime_error("AggregationMultigridPreconditioner: coarsest factorisation failed");
}

void DenseSolver::solve(const Level& level) const {
  const auto n = static_cast<Eigen::Index>(level.size());
  const Eigen::Map<const Eigen::VectorXd> b(level.b.data(), n);
  Eigen::Map<Eigen::VectorXd> x(level.x.data(), n);
  x = factor_->ldlt.solve(b);
}

void prepare_level(Level& level, const AggregationMultigridOptions& options) {
  const std::size_t n = level.size();
  level.damped_inverse_diagonal.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    level.damped_inverse_diagonal[i] = options.jacobi_weight / level.diagonal[i];
  level.b.assign(n, 0);
  level.x.assign(n, 0);
  level.r.assign(n, 0);
  if (options.cycles_per_level > 1)
    level.first.assign(n, 0);
}

template <class Loops>
void restrict_to_coarse(const Level& fine, std::span<const Real> residual, std::span<Real> coarse_b,
                        Loops& loops) {
  loops.for_each_index(coarse_b.size(), [&](std::size_t c) {
    Real sum = 0;
    for (std::size_t m = fine.member_offsets[c]; m < fine.member_offsets[c + 1]; ++m)
      sum += residual[fine.members[m]];
    coarse_b[c] = sum;
  });
}

template <class Loops>
void prolong_and_add(const Level& fine, Real scale, std::span<const Real> coarse_x,
                     std::span<Real> x, Loops& loops) {
  loops.for_each_index(x.size(), [&](std::size_t i) {
    if (fine.aggregate[i] != no_aggregate)
      x[i] += scale * coarse_x[fine.aggregate[i]];
  });
}

namespace {

/// Coarse loops run in parallel from this many rows, in pieces of coarse_grain. Their rows hold
/// tens of entries, yet below the vectors' threshold a join of the threads still costs more
/// than it saves: from 512 rows the 2D reference case ran 2-4 % slower (docs/performance.md,
/// "Tried and not kept").
constexpr std::size_t coarse_parallel_from = 2048;
constexpr std::size_t coarse_grain = 128;

template <class Loops, class Body>
void for_each_row(const Level& level, Loops& loops, const Body& body) {
  loops.for_each_index(level.size(), coarse_parallel_from, coarse_grain, body);
}

}  // namespace

// The off-diagonal sum in SIMD batches.
template <class Loops>
void residual(const Level& level, Loops& loops) {
  for_each_row(level, loops, [&](std::size_t i) {
    const std::size_t begin = level.offsets[i];
    const Real off_diagonal = simd::row_dot<simd::engine_width>(
        level.weights.data() + begin, level.columns.data() + begin, level.offsets[i + 1] - begin,
        level.x.data());
    level.r[i] = level.b[i] - (level.diagonal[i] * level.x[i] - off_diagonal);
  });
}

template <class Loops>
void sweep(const Level& level, Loops& loops) {
  residual(level, loops);
  for_each_row(level, loops,
               [&](std::size_t i) { level.x[i] += level.damped_inverse_diagonal[i] * level.r[i]; });
}

namespace {

/// One cycle on level `at` (not the coarsest): level.x ~ A^-1 level.b from x = 0.
template <class Loops>
void cycle(std::span<const Level> levels, const DenseSolver& coarsest, std::size_t at,
           const CycleShape& shape, Loops& loops) {
  const Level& level = levels[at];
  const int smoothing_steps = shape.smoothing_steps;
  const Real correction_scale = shape.correction_scale;
  const std::size_t n = level.size();
  loops.for_each_index(
      n, [&](std::size_t i) { level.x[i] = level.damped_inverse_diagonal[i] * level.b[i]; });
  for (int s = 1; s < smoothing_steps; ++s)
    sweep(level, loops);
  residual(level, loops);
  const Level& coarse = levels[at + 1];
  restrict_to_coarse(level, level.r, coarse.b, loops);
  coarse_solve(levels, coarsest, at + 1, shape, loops);
  prolong_and_add(level, correction_scale, coarse.x, level.x, loops);
  for (int s = 0; s < smoothing_steps; ++s)
    sweep(level, loops);
}

}  // namespace

template <class Loops>
void coarse_solve(std::span<const Level> levels, const DenseSolver& coarsest, std::size_t at,
                  const CycleShape& shape, Loops& loops) {
  const Level& level = levels[at];
  if (at + 1 == levels.size()) {
    coarsest.solve(level);
    return;
  }
  cycle(levels, coarsest, at, shape, loops);
  for (int again = 1; again < shape.cycles_per_level; ++again) {
    // x = x_first + cycle(b - A x_first); the right-hand side is not needed afterwards.
    residual(level, loops);
    level.first.swap(level.x);
    level.b.swap(level.r);
    cycle(levels, coarsest, at, shape, loops);
    loops.for_each_index(level.size(), [&](std::size_t i) { level.x[i] += level.first[i]; });
  }
}

template void coarse_solve(std::span<const Level>, const DenseSolver&, std::size_t,
                           const CycleShape&, parallel::TbbLoops&);
template void coarse_solve(std::span<const Level>, const DenseSolver&, std::size_t,
                           const CycleShape&, parallel::LoopTeam&);
template void restrict_to_coarse(const Level&, std::span<const Real>, std::span<Real>,
                                 parallel::TbbLoops&);
template void restrict_to_coarse(const Level&, std::span<const Real>, std::span<Real>,
                                 parallel::LoopTeam&);
template void prolong_and_add(const Level&, Real, std::span<const Real>, std::span<Real>,
                              parallel::TbbLoops&);
template void prolong_and_add(const Level&, Real, std::span<const Real>, std::span<Real>,
                              parallel::LoopTeam&);
template void residual(const Level&, parallel::TbbLoops&);
template void residual(const Level&, parallel::LoopTeam&);
template void sweep(const Level&, parallel::TbbLoops&);
template void sweep(const Level&, parallel::LoopTeam&);

}  // namespace mps::multigrid_detail
