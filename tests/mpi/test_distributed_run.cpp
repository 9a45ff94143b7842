/// @brief The dam break stepped across the ranks against the one-process run: the same
/// particle count and, step by step, the same surge front, column height and energies within
/// what the solver's tolerance leaves (the two runs differ only in the order of their sums).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "distributed/distributed_simulation.hpp"
#include "distributed_fixture.hpp"

namespace {

using mps::distributed::Communicator;
using mps::testing::on_every_rank;

struct SeriesGap {
  double front = 0, height = 0, kinetic = 0, potential = 0;
  std::size_t rebalances = 0;
};

template <int Dim>
SeriesGap compare_runs(double resolution, int steps, mps::Options options = {}) {
  const Communicator comm;
  // The bounds of check_gap hold for solves stopped at 1e-8: the preconditioner across the
  // ranks is not one process's, so the two solutions differ by what the tolerance leaves.
  options.solver.tolerance = 1e-8;
  mps::DamBreakParameters parameters;
  parameters.resolution = resolution;
  const auto scene = mps::dam_break_scene<Dim>(parameters);
  options.threads = 1;
  mps::Simulation<Dim> one(scene, options);
  mps::distributed::DistributedSimulation<Dim> split(comm, scene, options);
  REQUIRE(split.counts().total == one.particles().size());
  SeriesGap gap;
  const mps::FrontRule rule;
  for (int s = 0; s < steps; ++s) {
    const auto serial = one.step();
    const auto distributed = split.step();
    REQUIRE(distributed.dt == Approx(serial.dt).epsilon(1e-6));
    const double front = mps::surge_front(one, rule);
    const double height = mps::column_height(one, rule);
    const auto energies = mps::fluid_energies(one);
    gap.front =
        std::max(gap.front, std::abs(mps::distributed::distributed_surge_front(split) - front));
    gap.height =
        std::max(gap.height, std::abs(mps::distributed::distributed_column_height(split) - height));
    const auto split_energies = mps::distributed::distributed_energies(split);
    gap.kinetic = std::max(gap.kinetic, std::abs(split_energies.kinetic - energies.kinetic) /
                                            std::max(energies.kinetic, 1e-12));
    gap.potential =
        std::max(gap.potential, std::abs(split_energies.potential - energies.potential) /
                                    std::abs(energies.potential));
  }
  CHECK(mps::distributed::distributed_fluid_count(split) == one.counts().fluid);
  const auto counts = split.counts();
  if (comm.rank() == 0) {
    std::printf(
        "%dD dam break L/%g, %d steps, %d ranks: front gap %.3g m, height gap %.3g m, "
        "kinetic %.3g, potential %.3g (relative); rank 0 owns %zu, %zu ghosts, "
        "imbalance %.3f, %zu rebalances\n",
        Dim, resolution, steps, comm.size(), gap.front, gap.height, gap.kinetic, gap.potential,
        counts.owned, counts.ghosts, counts.imbalance, counts.rebalances);
  }
  gap.rebalances = counts.rebalances;
  return gap;
}

}  // namespace

/// A ghost that is missing or stale moves the front by a spacing (L / 20) and the energies by
/// percents; the order of the sums alone, with PCG stopped at a relative residual of 1e-8,
/// leaves the runs within 1e-8 of each other over these steps (docs/scaling.md). The bound:
/// 1e-6 of the column's width L = 0.146 m on the probes, 1e-6 relative on the energies.
void check_gap(const SeriesGap& gap) {
  constexpr double column_width = 0.146;
  CHECK(gap.front <= 1e-6 * column_width);
  CHECK(gap.height <= 1e-6 * column_width);
  CHECK(gap.kinetic <= 1e-6);
  CHECK(gap.potential <= 1e-6);
}

TEST_CASE("the 2D dam break across ranks follows the one-process run", "[distributed]") {
  check_gap(compare_runs<2>(20, 200));
}

TEST_CASE("the 3D dam break across ranks follows the one-process run", "[distributed]") {
  check_gap(compare_runs<3>(8, 80));
}

TEST_CASE("the 2D dam break rebalanced as it runs follows the one-process run", "[distributed]") {
  // Subdomains chosen anew whenever the slowest rank's cost is 1 % above the mean: migrations
  // of whole regions between the ranks, mid-run.
  mps::Options options;
  options.distributed.rebalance_threshold = 0.01;
  const SeriesGap gap = compare_runs<2>(20, 200, options);
  check_gap(gap);
  if (Communicator().size() > 1)
    CHECK(gap.rebalances > 0);
}

TEST_CASE("a distributed run repeats bit for bit on the same ranks, on any thread count",
          "[distributed]") {
  const Communicator comm;
  mps::DamBreakParameters parameters;
  parameters.resolution = 60;  // 11,000 particles: every rank's loops run on both threads
  const auto scene = mps::dam_break_scene<2>(parameters);
  mps::Options options;
  options.threads = 1;
  options.distributed.rebalance_threshold = 0.01;  // migrations too
  mps::Options two_threads = options;
  two_threads.threads = 2;
  mps::distributed::DistributedSimulation<2> first(comm, scene, options);
  mps::distributed::DistributedSimulation<2> second(comm, scene, two_threads);
  for (int s = 0; s < 60; ++s) {
    first.step();
    second.step();
  }
  const auto a = first.own_particles();
  const auto b = second.own_particles();
  bool same = a.size() == b.size();
  for (std::size_t i = 0; same && i < a.size(); ++i) {
    same = a.id[i] == b.id[i] && a.pressure[i] == b.pressure[i];
    for (int d = 0; d < 2; ++d)
      same = same && a.position[d][i] == b.position[d][i] && a.velocity[d][i] == b.velocity[d][i];
  }
  CHECK(on_every_rank(comm, same));
  CHECK(first.time() == second.time());
}
