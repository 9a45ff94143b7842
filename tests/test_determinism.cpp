/// @brief Determinism: the same scene gives the same bits in every particle column with one and
/// with two threads, and from run to run (loops write per-particle results only; sums use the
/// fixed blocks of parallel::deterministic_sum; the cell list sorts by (code, index)).
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "mps/mps.hpp"
#include "parallel/parallel.hpp"
#include "simulation_impl.hpp"

namespace {

/// The dam break at L/40: about 4300 particles, above the serial threshold of the parallel
/// loops, so that two threads really split the work.
mps::Scene<2> dam_break_l40() {
  mps::DamBreakParameters parameters;
  parameters.resolution = 40;
  return mps::dam_break_scene<2>(parameters);
}

struct Run {
  mps::ColumnRegistry columns;
  double time = 0;
  std::vector<int> iterations;  // PCG iterations of every step
};

Run run(int threads, int steps) {
  mps::Options options;
  options.threads = threads;
  mps::Simulation<2> simulation(dam_break_l40(), options);
  Run result;
  for (int s = 0; s < steps; ++s)
    result.iterations.push_back(simulation.step().solver.iterations);
  result.columns = mps::SimulationAccess::columns(simulation);
  result.time = simulation.time();
  return result;
}

/// Names of the columns whose bytes differ (empty: identical bits).
std::vector<std::string> differing_columns(const Run& a, const Run& b) {
  std::vector<std::string> differing;
  REQUIRE(a.columns.column_count() == b.columns.column_count());
  REQUIRE(a.columns.size() == b.columns.size());
  for (std::size_t c = 0; c < a.columns.column_count(); ++c) {
    const auto x = a.columns.column_bytes(c);
    const auto y = b.columns.column_bytes(c);
    if (x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size()) != 0)
      differing.push_back(a.columns.column_name(c));
  }
  return differing;
}

}  // namespace

TEST_CASE(
    "determinism: a 300-step dam break gives the same bits with 1 and 2 threads and "
    "from run to run",
    "[validation][determinism]") {
  constexpr int steps = 300;
  const Run one = run(1, steps);
  REQUIRE(one.columns.size() > mps::parallel::serial_threshold);
  const Run two = run(2, steps);
  const Run again = run(2, steps);
  CHECK(one.time > 0.1);  // the collapse is well under way: the surge runs along the floor

  CHECK(differing_columns(one, two).empty());
  CHECK(differing_columns(two, again).empty());
  CHECK(std::memcmp(&one.time, &two.time, sizeof(double)) == 0);
  CHECK(one.iterations == two.iterations);
  CHECK(two.iterations == again.iterations);
}
