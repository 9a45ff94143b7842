/// @brief parallel::LoopTeam: the loops of a CG solve on a team of spinning threads. Every index
/// once, the bits of parallel::deterministic_sum, no deadlock when a helper never arrives, and
/// exceptions reaching the caller.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <vector>

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "parallel/loop_team.hpp"
#include "parallel/parallel.hpp"

namespace {

/// A term whose sum depends on the order of the additions.
double term(std::size_t i) {
  return 1.0 / (1.0 + static_cast<double>(i % 977)) + 1e-3 * i;
}

}  // namespace

TEST_CASE("LoopTeam visits every index once and sums with parallel::deterministic_sum's bits",
          "[parallel]") {
  for (const int threads : {1, 2, 3}) {
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{2047},
                                std::size_t{2048}, std::size_t{6338}, std::size_t{100003}}) {
      INFO(threads << " threads, n = " << n);
      std::vector<std::atomic<int>> visits(n);
      std::vector<std::atomic<int>> coarse_visits(n);
      double team_sum = 0, reference_sum = 0;
      tbb::task_arena(threads).execute([&] {
        reference_sum = mps::parallel::deterministic_sum(n, term);
        mps::parallel::LoopTeam::run([&](mps::parallel::LoopTeam& team) {
          // Many loops in one region, as in CG: stale claims must not leak into the next.
          for (int repeat = 0; repeat < 50; ++repeat)
            team.for_each_index(n, [&](std::size_t i) { visits[i].fetch_add(1); });
          team.for_each_index(n, 512, 128, [&](std::size_t i) { coarse_visits[i].fetch_add(1); });
          team_sum = team.deterministic_sum(n, term);
        });
      });
      bool every_index_fifty_times = true, every_index_once = true;
      for (std::size_t i = 0; i < n; ++i) {
        every_index_fifty_times = every_index_fifty_times && visits[i].load() == 50;
        every_index_once = every_index_once && coarse_visits[i].load() == 1;
      }
      CHECK(every_index_fifty_times);
      CHECK(every_index_once);
      CHECK(std::memcmp(&team_sum, &reference_sum, sizeof(double)) == 0);
    }
  }
}

TEST_CASE("LoopTeam finishes its region alone when the other thread is busy elsewhere",
          "[parallel]") {
  // The arena's second thread is held by a task that waits for the region's end: the helper
  // task cannot start, and the leader must do every chunk itself (a team that waited for its
  // members would hang here). Where the process has no worker thread at all (a one-CPU
  // affinity mask), neither task starts before the region ends, which tests the same.
  const std::size_t n = 50000;
  std::vector<int> visits(n, 0);
  double sum = 0;
  std::atomic<bool> busy_started{false}, region_done{false};
  tbb::task_arena(2).execute([&] {
    tbb::task_group busy;
    busy.run([&] {
      busy_started = true;
      while (!region_done.load())
        std::this_thread::yield();
    });
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!busy_started.load() && std::chrono::steady_clock::now() < give_up)
      std::this_thread::yield();
    mps::parallel::LoopTeam::run([&](mps::parallel::LoopTeam& team) {
      team.for_each_index(n, [&](std::size_t i) { visits[i] += 1; });
      sum = team.deterministic_sum(n, term);
    });
    region_done = true;
    busy.wait();
  });
  CHECK(std::count(visits.begin(), visits.end(), 1) == static_cast<std::ptrdiff_t>(n));
  const double reference = mps::parallel::deterministic_sum(n, term);
  CHECK(std::memcmp(&sum, &reference, sizeof(double)) == 0);
}

TEST_CASE("LoopTeam: an exception in the region reaches the caller and the team is released",
          "[parallel]") {
  tbb::task_arena(2).execute([&] {
    std::vector<int> visits(10000, 0);
    CHECK_THROWS_AS(mps::parallel::LoopTeam::run([&](mps::parallel::LoopTeam& team) {
                      team.for_each_index(visits.size(), [&](std::size_t i) { visits[i] = 1; });
                      throw std::runtime_error("region failed");
                    }),
                    std::runtime_error);
    CHECK(std::count(visits.begin(), visits.end(), 1) == 10000);
    // The helpers left: a second region runs as usual.
    double sum = 0;
    mps::parallel::LoopTeam::run(
        [&](mps::parallel::LoopTeam& team) { sum = team.deterministic_sum(10000, term); });
    const double reference = mps::parallel::deterministic_sum(10000, term);
    CHECK(std::memcmp(&sum, &reference, sizeof(double)) == 0);
  });
}
