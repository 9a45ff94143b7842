/// @brief Long-run stability where particle methods fail: a tank at rest for 10 s, the dam break
/// to 2 s at three resolutions without the stability guard firing, and a block of water thrown
/// at a wall without any particle passing into it. Tagged [validation] (slow).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>

#include "mps/mps.hpp"
#include "simulation_impl.hpp"

namespace {

constexpr double gravity = 9.81;

/// Wall-clock seconds of a test, printed so that the cost of the validation label is known.
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// Fluid particles that are non-finite or outside the tank interior (the walls' inner faces;
/// the top is open, so only a bound far above is checked: one tank height of splash room).
template <int Dim>
std::size_t fluid_outside(const mps::ParticleView<Dim>& view, const mps::Box<Dim>& tank) {
  std::size_t outside = 0;
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.kind[i] != mps::ParticleKind::fluid)
      continue;
    bool in = true;
    for (int d = 0; d < Dim; ++d) {
      const double x = view.position[d][i];
      const double hi = d == Dim - 1 ? 2 * tank.hi[d] - tank.lo[d] : tank.hi[d];
      in = in && std::isfinite(x) && std::isfinite(view.velocity[d][i]) && x >= tank.lo[d] &&
           x <= hi;
    }
    outside += !in;
  }
  return outside;
}

}  // namespace

TEST_CASE("long run: hydrostatic tank, H/l0 = 20, 10 s: nothing lost, finite, energy bounded",
          "[validation][long_run]") {
  const Stopwatch clock;
  mps::HydrostaticParameters parameters;
  parameters.resolution = 20;
  parameters.end_time = 10.0;
  const auto scene = mps::hydrostatic_scene<2>(parameters);
  mps::Simulation<2> simulation(scene);
  const std::size_t fluid = simulation.counts().fluid;
  const double H = parameters.depth, W = scene.tank.hi[0] - scene.tank.lo[0];
  // Potential energy of the column over its floor, rho g W H^2 / 2 [J/m]: the scale of what a
  // spurious flow could draw on. Water at rest keeps a tiny fraction of it as the particles
  // settle; 0.1 % is the bound of the 5 s hydrostatic validation (test_validation.cpp).
  const double potential_scale = scene.fluid.density * gravity * W * H * H / 2;
  double max_kinetic = 0, late_kinetic = 0;
  std::size_t outside = 0, retries = 0;
  simulation.advance_to(parameters.end_time, [&](const mps::StepReport& report) {
    const auto view = simulation.particles();
    const double kinetic =
        mps::fluid_energies(view, scene.fluid.density, scene.l0, scene.gravity).kinetic;
    max_kinetic = std::max(max_kinetic, kinetic);
    if (report.time > parameters.end_time - 1)
      late_kinetic = std::max(late_kinetic, kinetic);
    outside = std::max(outside, fluid_outside(view, scene.tank));
    retries += std::size_t(report.retries);
  });
  std::cout << "long run hydrostatic H/l0 = 20, 10 s: " << simulation.step_count()
            << " steps, max kinetic " << 100 * max_kinetic / potential_scale
            << " % of rho g W H^2 / 2, last second " << 100 * late_kinetic / potential_scale
            << " %, guard retries " << retries << ", " << clock.seconds() << " s wall\n";
  CHECK(simulation.counts().fluid == fluid);
  CHECK(outside == 0);
  CHECK(max_kinetic < 1e-3 * potential_scale);
  // No slow blow-up: the last second holds no more energy than the bound either.
  CHECK(late_kinetic < 1e-3 * potential_scale);
  CHECK(simulation.time() >= parameters.end_time - 1e-9);
}

TEST_CASE("long run: 2D dam break to 2 s at L/10, L/20, L/40 without the guard firing",
          "[validation][long_run]") {
  const double resolution = GENERATE(10.0, 20.0, 40.0);
  const Stopwatch clock;
  mps::DamBreakParameters parameters;
  parameters.resolution = resolution;
  parameters.end_time = 2.0;
  const auto scene = mps::dam_break_scene<2>(parameters);
  mps::Options options;
  // Stop at the first failed check instead of retrying: any firing of the guard fails the test.
  options.guard.policy = mps::GuardPolicy::stop;
  mps::Simulation<2> simulation(scene, options);
  const std::size_t fluid = simulation.counts().fluid;
  std::size_t retries = 0, unconverged = 0, outside = 0;
  try {
    simulation.advance_to(parameters.end_time, [&](const mps::StepReport& report) {
      retries += std::size_t(report.retries);
      unconverged += !report.solver.converged;
      outside = std::max(outside, fluid_outside(simulation.particles(), scene.tank));
    });
  } catch (const mps::SimulationError& error) {
    FAIL("L/" << resolution << ": the guard fired: " << error.what());
  }
  std::cout << "long run dam break L/" << resolution << " to 2 s: " << simulation.step_count()
            << " steps, " << clock.seconds() << " s wall\n";
  CHECK(retries == 0);
  CHECK(unconverged == 0);
  CHECK(outside == 0);
  CHECK(simulation.counts().fluid == fluid);
  CHECK(simulation.time() >= parameters.end_time - 1e-9);
}

TEST_CASE("long run: a block of water thrown at a wall at several m/s does not pass into it",
          "[validation][long_run]") {
  const double speed = GENERATE(3.0, 6.0);
  const Stopwatch clock;
  // A 0.2 m square block, l0 = 1 cm, its left face 0.2 m from the left wall of a 1 m square
  // tank, thrown at `speed` against that wall with a uniform initial velocity.
  mps::Scene<2> scene;
  scene.name = "wall_impact";
  scene.l0 = 0.01;
  scene.gravity = {0.0, -gravity};
  scene.tank.lo = {0.0, 0.0};
  scene.tank.hi = {1.0, 1.0};
  mps::Box<2> block;
  block.lo = {0.2, 0.1};
  block.hi = {0.4, 0.3};
  scene.fluid_blocks.push_back(block);
  mps::Simulation<2> simulation(scene);
  auto& particles = mps::SimulationAccess::state(simulation).particles;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind()[i] == mps::ParticleKind::fluid)
      particles.velocity(0)[i] = -speed;
  }
  const std::size_t fluid = simulation.counts().fluid;
  // Closest approach of any fluid particle centre to the wall's inner face x = 0 and to the
  // floor y = 0 (each wall particle stands for the cell [-l0, 0] behind the face).
  double nearest_wall = std::numeric_limits<double>::infinity();
  double nearest_floor = nearest_wall;
  std::size_t outside = 0;
  // The block reaches the wall after 0.2 m / speed and splashes up it; 0.4 s covers the
  // impact, the jet up the wall and its fall back.
  simulation.advance_to(0.4, [&](const mps::StepReport&) {
    const auto view = simulation.particles();
    for (std::size_t i = 0; i < view.size(); ++i) {
      if (view.kind[i] != mps::ParticleKind::fluid)
        continue;
      nearest_wall = std::min(nearest_wall, view.position[0][i] - scene.tank.lo[0]);
      nearest_floor = std::min(nearest_floor, view.position[1][i] - scene.tank.lo[1]);
    }
    outside = std::max(outside, fluid_outside(view, scene.tank));
  });
  std::cout << "wall impact at " << speed << " m/s: " << simulation.step_count()
            << " steps, nearest approach to the wall face " << nearest_wall / scene.l0
            << " l0, to the floor " << nearest_floor / scene.l0 << " l0, " << clock.seconds()
            << " s wall\n";
  CHECK(outside == 0);
  CHECK(nearest_wall > 0);
  CHECK(nearest_floor > 0);
  CHECK(simulation.counts().fluid == fluid);
}
