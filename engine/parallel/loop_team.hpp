/// @brief A team of the arena's threads for a region of many short parallel loops (a CG solve):
/// between loops the helpers spin on the team instead of going back to oneTBB, so that a loop
/// costs a publication and a wait rather than a task spawn, steal and join, and no worker falls
/// asleep between the loops (docs/performance.md, "The 2D target"). The loops have the contracts,
/// and the reductions the bits, of parallel.hpp's.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "parallel/parallel.hpp"

namespace mps::parallel {

/// Runs a region on the calling thread (the leader) while the arena's other threads join it as
/// helpers. Each loop is cut into fixed chunks, and each member owns a contiguous range of them
/// (the same rows from loop to loop, so that their data stay in that core's cache); a member
/// done with its own range takes chunks left in the others'. The leader waits only for chunks
/// that were taken, so a helper that never arrives (its thread busy elsewhere, say writing a
/// frame) costs nothing but its share of the work: the region cannot deadlock. Loop bodies must
/// not throw nor start parallel work.
class LoopTeam {
 public:
  /// region(team) with the team's loops; returns when the region has and every helper left.
  template <class Region>
  static void run(const Region& region) {
    const auto members =
        static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
    LoopTeam team(members);
    tbb::task_group group;
    for (std::size_t member = 1; member < members; ++member)
      group.run([&team, member] { team.help(member); });
    try {
      region(team);
    } catch (...) {
      team.finish();
      group.wait();
      throw;
    }
    team.finish();
    group.wait();
  }

  /// body(i) for every i in [0, n), as parallel::for_each_index.
  template <class Body>
  void for_each_index(std::size_t n, const Body& body) {
    for_each_index(n, serial_threshold, loop_grain, body);
  }
  template <class Body>
  void for_each_index(std::size_t n, std::size_t parallel_from, std::size_t grain,
                      const Body& body) {
    if (n < parallel_from) {
      for (std::size_t i = 0; i < n; ++i)
        body(i);
      return;
    }
    const auto chunk = [&](std::size_t c) {
      const std::size_t end = std::min(n, (c + 1) * grain);
      for (std::size_t i = c * grain; i < end; ++i)
        body(i);
    };
    dispatch((n + grain - 1) / grain, chunk);
  }

  /// As parallel::deterministic_sum, with the same blocks summed in the same order (the same
  /// bits): a chunk is a block.
  template <class Term>
  double deterministic_sum(std::size_t n, const Term& term) {
    return deterministic_sum_over(n, term, [&](const auto& block) {
      const std::size_t blocks = (n + reduction_block - 1) / reduction_block;
      if (n < serial_threshold) {
        for (std::size_t b = 0; b < blocks; ++b)
          block(b);
      } else {
        dispatch(blocks, block);
      }
    });
  }

 private:
  using ChunkFunction = void (*)(const void* body, std::size_t chunk);
  /// A loop as published to the helpers. Atomics, released and acquired: a late helper may
  /// read a slot while the leader refills it for a later loop, and then sees that loop's
  /// generation in every range, so its claim fails.
  struct Phase {
    std::atomic<ChunkFunction> function{nullptr};
    std::atomic<const void*> body{nullptr};
    std::atomic<std::size_t> chunks{0};
  };
  /// The next chunk of a member's range, with the loop's generation in the high half: a claim
  /// is a compare-and-swap of the pair, so no claim can land in a later loop. One cache line
  /// each: a member spins on its own.
  struct alignas(64) Range {
    std::atomic<std::uint64_t> next{0};
  };
  static constexpr std::uint64_t finished = std::numeric_limits<std::uint64_t>::max();

  explicit LoopTeam(std::size_t members) : ranges_(members) {}

  /// A wait that spins on the core for a while, then yields it on every round: on a machine
  /// with more runnable threads than cores (two test programs at once, say) a spinning member
  /// must not keep the one it waits for off the core.
  class Backoff {
   public:
    void wait() noexcept {
      if (spins_ < spins_before_yield) {
        ++spins_;
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
      } else {
        std::this_thread::yield();
      }
    }
    void reset() noexcept {
      spins_ = 0;
    }

   private:
    static constexpr int spins_before_yield = 2048;
    int spins_ = 0;
  };

  std::size_t range_end(std::size_t member, std::size_t chunks) const noexcept {
    return (member + 1) * chunks / ranges_.size();
  }

  /// Runs chunks of `member`'s range of the loop of `generation` while any are left; returns
  /// how many ran.
  std::size_t run_range(std::size_t member, std::uint64_t generation) {
    const Phase& phase = phases_[generation & 1];
    const ChunkFunction function = phase.function.load(std::memory_order_acquire);
    const void* body = phase.body.load(std::memory_order_acquire);
    const std::size_t end = range_end(member, phase.chunks.load(std::memory_order_acquire));
    std::atomic<std::uint64_t>& next = ranges_[member].next;
    std::uint64_t claim = next.load(std::memory_order_acquire);
    std::size_t ran = 0;
    while (claim != finished && claim >> 32 == generation && (claim & 0xffffffffu) < end) {
      if (next.compare_exchange_weak(claim, claim + 1, std::memory_order_acq_rel,
                                     std::memory_order_acquire)) {
        function(body, claim & 0xffffffffu);
        ++ran;
        claim = next.load(std::memory_order_acquire);
      }
    }
    return ran;
  }

  /// `member`'s part in the loop of `generation`: its own range, then what is left in the
  /// others'; counts what it ran as done.
  void take_part(std::size_t member, std::uint64_t generation) {
    std::size_t ran = 0;
    for (std::size_t k = 0; k < ranges_.size(); ++k)
      ran += run_range((member + k) % ranges_.size(), generation);
    if (ran > 0)
      done_.fetch_add(ran, std::memory_order_release);
  }

  /// Publishes a loop of `chunks` chunks, works on it and waits until every chunk is done.
  template <class Chunk>
  void dispatch(std::size_t chunks, const Chunk& chunk) {
    const std::uint64_t generation = ++generation_;
    Phase& phase = phases_[generation & 1];
    phase.function.store(
        [](const void* body, std::size_t c) { (*static_cast<const Chunk*>(body))(c); },
        std::memory_order_release);
    phase.body.store(&chunk, std::memory_order_release);
    phase.chunks.store(chunks, std::memory_order_release);
    done_.store(0, std::memory_order_relaxed);
    for (std::size_t member = 0; member < ranges_.size(); ++member) {
      const std::size_t begin = member == 0 ? 0 : range_end(member - 1, chunks);
      ranges_[member].next.store(generation << 32 | begin, std::memory_order_release);
    }
    take_part(0, generation);
    Backoff backoff;
    while (done_.load(std::memory_order_acquire) < chunks)
      backoff.wait();
  }

  /// A helper's life: take part in every loop published until the region ends.
  void help(std::size_t member) {
    std::uint64_t seen = 0;
    Backoff backoff;
    for (;;) {
      const std::uint64_t claim = ranges_[member].next.load(std::memory_order_acquire);
      if (claim == finished)
        return;
      const std::uint64_t generation = claim >> 32;
      if (generation == seen) {
        backoff.wait();
        continue;
      }
      seen = generation;
      take_part(member, generation);
      backoff.reset();
    }
  }

  void finish() {
    for (auto& range : ranges_)
      range.next.store(finished, std::memory_order_release);
  }

  Phase phases_[2];
  std::vector<Range> ranges_;
  alignas(64) std::atomic<std::size_t> done_{0};  // chunks of the current loop run to the end
  std::uint64_t generation_ = 0;                  // the leader's
};

}  // namespace mps::parallel
