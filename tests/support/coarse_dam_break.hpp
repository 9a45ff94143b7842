/// @brief Helpers the solver-precision tests share: the coarse 2D dam break whose surge front
/// compares two solver configurations, and a jittered lattice of particle positions.
#pragma once

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "mps/mps.hpp"

namespace mps::testing {

/// Surge front [m] of the 2D dam break at L/l0 = 10 after 0.3 s with these options; counts the
/// steps whose pressure solve did not converge into `unconverged`.
inline double front_of_coarse_dam_break(const mps::Options& options, std::size_t& unconverged) {
  mps::DamBreakParameters parameters;
  parameters.resolution = 10;
  const auto scene = mps::dam_break_scene<2>(parameters);
  mps::Simulation<2> simulation(scene, options);
  simulation.advance_to(0.3, [&](const mps::StepReport& report) {
    if (!report.solver.converged)
      ++unconverged;
  });
  mps::FrontProbeOptions where;
  where.l0 = scene.l0;
  return mps::surge_front(simulation.particles(), where);
}

/// The coarse dam break with each of two solver configurations: every solve converges, and the
/// fronts agree to a particle spacing (the bound of the preconditioner comparison in
/// test_scheme_variants.cpp): both meet the same 1e-8 relative residual in every step.
inline void check_same_coarse_front(const mps::Options& first, const mps::Options& second) {
  std::size_t unconverged_first = 0, unconverged_second = 0;
  const double front_first = front_of_coarse_dam_break(first, unconverged_first);
  const double front_second = front_of_coarse_dam_break(second, unconverged_second);
  REQUIRE(unconverged_first == 0);
  REQUIRE(unconverged_second == 0);
  const double l0 = mps::DamBreakParameters{}.column_width / 10;
  CHECK(std::abs(front_second - front_first) <= l0);
}

/// per_axis^Dim lattice points of spacing l0, each moved by a uniform jitter in [-jitter, jitter)
/// per axis (the first axis runs fastest).
template <int Dim>
std::array<std::vector<double>, Dim> jittered_lattice(int per_axis, double l0, double jitter,
                                                      std::mt19937_64& random) {
  std::uniform_real_distribution<double> offset(-jitter, jitter);
  std::array<std::vector<double>, Dim> x;
  std::array<int, Dim> cell{};
  while (true) {
    for (int d = 0; d < Dim; ++d)
      x[d].push_back(cell[d] * l0 + offset(random));
    int d = 0;
    for (; d < Dim; ++d) {
      if (++cell[d] < per_axis)
        break;
      cell[d] = 0;
    }
    if (d == Dim)
      return x;
  }
}

}  // namespace mps::testing
