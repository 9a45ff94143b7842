/// @brief The one place that names oneTBB's loops: parallel for, deterministic sums, maxima.
/// Below a size threshold every call runs serially on the calling thread.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace mps::parallel {

/// Loops shorter than this run serially: spawning tasks costs more than it saves.
inline constexpr std::size_t serial_threshold = 2048;
/// Fixed block length of the deterministic reductions (independent of the thread count).
inline constexpr std::size_t reduction_block = 1024;
/// Grain of parallel loops over particles.
inline constexpr std::size_t loop_grain = 512;

/// tbb::parallel_for over [0, count) in pieces of at least `grain`, split adaptively (pieces
/// balance by stealing). An earlier version split loops of up to 16,384 indices statically, one
/// piece per thread; once CG ran on a LoopTeam that no longer paid, and it lost whenever one core
/// ran slower than the other (docs/performance.md, "Machine").
template <class Piece>
void run_pieces(std::size_t count, std::size_t grain, const Piece& piece) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain),
                    [&](const tbb::blocked_range<std::size_t>& part) {
                      for (std::size_t k = part.begin(); k != part.end(); ++k)
                        piece(k);
                    });
}

/// Calls body(i) for every i in [0, n), in parallel from `parallel_from` indices on, in pieces
/// of at least `grain` (for loops whose every index is much more work than a vector update,
/// such as the rows of a coarse multigrid level).
template <class Body>
void for_each_index(std::size_t n, std::size_t parallel_from, std::size_t grain, const Body& body) {
  if (n < parallel_from) {
    for (std::size_t i = 0; i < n; ++i)
      body(i);
    return;
  }
  run_pieces(n, grain, body);
}

/// Calls body(i) for every i in [0, n), in parallel above the threshold.
template <class Body>
void for_each_index(std::size_t n, const Body& body) {
  for_each_index(n, serial_threshold, loop_grain, body);
}

/// Calls task(t) for every t in [0, count), one task each (for a few coarse, independent pieces
/// of work such as the blocks of a block preconditioner); serial for a single task. The tasks
/// balance by stealing.
template <class Task>
void for_each_task(std::size_t count, const Task& task) {
  if (count <= 1) {
    for (std::size_t t = 0; t < count; ++t)
      task(t);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t t = range.begin(); t != range.end(); ++t)
                        task(t);
                    });
}

/// Calls task(t, scratch[s]) for every t in [0, count), one task each, where s identifies the
/// thread that runs the task (a slot of the current task arena): each thread works in its own
/// scratch, which the caller keeps between calls so that its memory is reused. `scratch` grows
/// to the arena's thread count; a task must not start parallel work of its own.
template <class Scratch, class Task>
void for_each_task_with_scratch(std::size_t count, std::vector<Scratch>& scratch,
                                const Task& task) {
  const auto slots = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
  if (scratch.size() < slots)
    scratch.resize(slots);
  if (count <= 1) {
    for (std::size_t t = 0; t < count; ++t)
      task(t, scratch[0]);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      const int slot = tbb::this_task_arena::current_thread_index();
                      Scratch& mine = scratch[slot >= 0 ? static_cast<std::size_t>(slot) : 0];
                      for (std::size_t t = range.begin(); t != range.end(); ++t)
                        task(t, mine);
                    });
}

/// Calls block(b) for the fixed reduction blocks b of [0, n): in parallel when n is above the
/// threshold (the blocks, not the elements, are the tasks).
template <class Block>
void for_each_reduction_block(std::size_t n, const Block& block) {
  const std::size_t blocks = (n + reduction_block - 1) / reduction_block;
  if (n < serial_threshold) {
    for (std::size_t b = 0; b < blocks; ++b)
      block(b);
    return;
  }
  run_pieces(blocks, 1, block);
}

/// Sum of term(i) over [0, n) with a result that does not depend on the thread count: fixed
/// blocks are summed serially, then the block sums are added in block order (as OpenVDB's
/// DeterministicDotProductOp). for_blocks(block) runs block(b) once for every fixed block b of
/// [0, n), serially or in parallel, in any order (deterministic_sum below, LoopTeam's): the
/// same bits however the blocks are run.
template <class Term, class ForBlocks>
double deterministic_sum_over(std::size_t n, const Term& term, const ForBlocks& for_blocks) {
  const std::size_t blocks = (n + reduction_block - 1) / reduction_block;
  std::vector<double> partial(blocks, 0.0);
  for_blocks([&](std::size_t b) {
    const std::size_t end = std::min(n, (b + 1) * reduction_block);
    double sum = 0.0;
    for (std::size_t i = b * reduction_block; i < end; ++i)
      sum += term(i);
    partial[b] = sum;
  });
  double total = 0.0;
  for (double value : partial)
    total += value;
  return total;
}

/// The same with the blocks run by for_each_reduction_block.
template <class Term>
double deterministic_sum(std::size_t n, const Term& term) {
  return deterministic_sum_over(n, term,
                                [&](const auto& block) { for_each_reduction_block(n, block); });
}

/// Largest value of term(i) over [0, n) (lowest if n = 0). Order-independent, hence
/// deterministic.
template <class T, class Term>
T maximum(std::size_t n, T lowest, const Term& term) {
  const std::size_t blocks = (n + reduction_block - 1) / reduction_block;
  std::vector<T> partial(blocks, lowest);
  for_each_reduction_block(n, [&](std::size_t b) {
    const std::size_t end = std::min(n, (b + 1) * reduction_block);
    T best = lowest;
    for (std::size_t i = b * reduction_block; i < end; ++i)
      best = std::max(best, term(i));
    partial[b] = best;
  });
  T best = lowest;
  for (const T& value : partial)
    best = std::max(best, value);
  return best;
}

/// The loops above as an object: what a solver's loops run on outside a parallel::LoopTeam
/// (loop_team.hpp), which offers the same three calls.
struct TbbLoops {
  template <class Body>
  void for_each_index(std::size_t n, const Body& body) const {
    parallel::for_each_index(n, body);
  }
  template <class Body>
  void for_each_index(std::size_t n, std::size_t parallel_from, std::size_t grain,
                      const Body& body) const {
    parallel::for_each_index(n, parallel_from, grain, body);
  }
  template <class Term>
  double deterministic_sum(std::size_t n, const Term& term) const {
    return parallel::deterministic_sum(n, term);
  }
};

}  // namespace mps::parallel
