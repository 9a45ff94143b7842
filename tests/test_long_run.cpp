/// @brief Long-run stability where particle methods fail: a tank at rest for 10 s, the dam break
/// to 2 s at three resolutions without the stability guard firing, and a block of water thrown
/// at a wall without any particle passing into it. Tagged [validation] (slow).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <span>
#include <utility>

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

/// Where the fluid went: particles with a non-finite position or velocity, and the deepest
/// reach of a fluid particle centre past an inner wall face, in l0 (negative: every centre
/// stays inside). The wall particles stand half a spacing behind each face, so a centre more
/// than 0.5 l0 past a face has passed into the wall layer. `lid`: height of a ceiling face, if
/// any; without one the top is open and the side walls end at the tank's top (a splash over
/// them has not passed through them).
struct Containment {
  std::size_t non_finite = 0;
  double deepest = -std::numeric_limits<double>::infinity();
  /// `over_wall_top` (open tank): the engine's mark of splash that went over a wall; such a
  /// particle falling outside the tank has not passed through the wall.
  void add(const mps::ParticleView<2>& view, const mps::Box<2>& tank, double l0,
           double lid = std::numeric_limits<double>::infinity(),
           std::span<const std::uint8_t> over_wall_top = {}) {
    const double wall_top = std::isfinite(lid) ? lid : tank.hi[1];
    for (std::size_t i = 0; i < view.size(); ++i) {
      if (view.kind[i] != mps::ParticleKind::fluid)
        continue;
      if (!over_wall_top.empty() && over_wall_top[i])
        continue;
      const double x = view.position[0][i], y = view.position[1][i];
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(view.velocity[0][i]) ||
          !std::isfinite(view.velocity[1][i])) {
        ++non_finite;
        continue;
      }
      deepest = std::max({deepest, (tank.lo[1] - y) / l0, (y - lid) / l0});
      if (y <= wall_top)
        deepest = std::max({deepest, (tank.lo[0] - x) / l0, (x - tank.hi[0]) / l0});
    }
  }
};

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
  // Water at rest has no kinetic energy; what the scheme's pressure noise gives the particles
  // is measured against the potential energy of the column over its floor, rho g W H^2 / 2
  // [J/m]. Their ratio is <u^2> / (g H): the mean square spurious speed over the square of the
  // gravity-wave speed sqrt(g H).
  const double potential_scale = scene.fluid.density * gravity * W * H * H / 2;
  // Maxima over the run, and over two windows after the first 2.5 s of settling.
  double max_kinetic = 0, middle_kinetic = 0, late_kinetic = 0;
  std::size_t retries = 0;
  Containment contained;
  simulation.advance_to(parameters.end_time, [&](const mps::StepReport& report) {
    const auto view = simulation.particles();
    const double kinetic =
        mps::fluid_energies(view, scene.fluid.density, scene.l0, scene.gravity).kinetic;
    max_kinetic = std::max(max_kinetic, kinetic);
    if (report.time >= 2.5 && report.time < 6.25)
      middle_kinetic = std::max(middle_kinetic, kinetic);
    if (report.time >= 6.25)
      late_kinetic = std::max(late_kinetic, kinetic);
    contained.add(view, scene.tank, scene.l0);
    retries += std::size_t(report.retries);
  });
  std::cout << "long run hydrostatic H/l0 = 20, 10 s: " << simulation.step_count()
            << " steps, max kinetic " << 100 * max_kinetic / potential_scale
            << " % of rho g W H^2 / 2 (2.5-6.25 s: " << 100 * middle_kinetic / potential_scale
            << " %, 6.25-10 s: " << 100 * late_kinetic / potential_scale
            << " %), deepest reach past a wall face " << contained.deepest << " l0, guard retries "
            << retries << ", " << clock.seconds() << " s wall\n";
  CHECK(simulation.counts().fluid == fluid);
  CHECK(contained.non_finite == 0);
  CHECK(contained.deepest < 0.5);
  CHECK(retries == 0);
  // Small: spurious speeds below a tenth of sqrt(g H) (ratio below 1 %).
  CHECK(max_kinetic < 1e-2 * potential_scale);
  // Bounded: no growth once settled. An instability grows exponentially; the late window may
  // hold at most 1.5 times the energy of the window before it.
  CHECK(late_kinetic < 1.5 * middle_kinetic);
  CHECK(simulation.time() >= parameters.end_time - 1e-9);
}

namespace {

/// The built-in 2D dam break (open top) at L/resolution run to 2 s with the guard set to stop
/// at its first failed check.
void run_dam_break_to_two_seconds(double resolution) {
  const Stopwatch clock;
  mps::DamBreakParameters parameters;
  parameters.resolution = resolution;
  parameters.end_time = 2.0;
  const auto scene = mps::dam_break_scene<2>(parameters);
  const double lid = std::numeric_limits<double>::infinity();  // no lid: splash flies free
  mps::Options options;
  // Stop at the first failed check instead of retrying: any firing of the guard fails the test.
  options.guard.policy = mps::GuardPolicy::stop;
  mps::Simulation<2> simulation(scene, options);
  const std::size_t fluid = simulation.counts().fluid;
  std::size_t retries = 0, unconverged = 0, escaped = 0;
  Containment contained;
  try {
    simulation.advance_to(parameters.end_time, [&](const mps::StepReport& report) {
      retries += std::size_t(report.retries);
      unconverged += !report.solver.converged;
      escaped += report.escaped_particles;
      contained.add(simulation.particles(), scene.tank, scene.l0, lid,
                    std::as_const(mps::SimulationAccess::particles(simulation)).over_wall_top());
    });
  } catch (const mps::SimulationError& error) {
    FAIL("L/" << resolution << ": the guard fired: " << error.what());
  }
  std::cout << "long run dam break L/" << resolution << " to 2 s: " << simulation.step_count()
            << " steps, deepest reach past a wall face " << contained.deepest << " l0, " << escaped
            << " splash particles flew over a wall, " << clock.seconds() << " s wall\n";
  CHECK(retries == 0);
  CHECK(unconverged == 0);
  CHECK(contained.non_finite == 0);
  CHECK(contained.deepest < 0.5);
  // Splash thrown over the 3L walls of the open tank leaves the scene (the jet up the right
  // wall reaches about twice its height): counted, and a small part of the water.
  CHECK(simulation.counts().fluid + escaped == fluid);
  CHECK(escaped <= fluid / 100);
  CHECK(simulation.time() >= parameters.end_time - 1e-9);
}

}  // namespace

// The built-in scene (open top) at three resolutions. Splash thrown up the right wall at
// t = 0.26 s flies above the tank in free fall; the guard's domain has no upper bound over the
// open top (it once had, and stopped these runs at t = 0.50 s with a `domain` failure).
TEST_CASE("long run: 2D dam break to 2 s at L/10 L/20 and L/40 without the guard firing",
          "[validation][long_run]") {
  run_dam_break_to_two_seconds(GENERATE(10.0, 20.0, 40.0));
}

TEST_CASE("long run: a block of water thrown at a wall at several m/s does not pass into it",
          "[validation][long_run]") {
  const double speed = GENERATE(3.0, 6.0, 10.0);
  const Stopwatch clock;
  // A closed box 1 m wide and 0.8 m high inside (a lid obstacle under the open top keeps the
  // splash in), l0 = 1 cm; a 0.2 m square block of water, its left face 0.2 m from the left
  // wall, thrown at `speed` against that wall with a uniform initial velocity. The jet it sends
  // up the wall hits the lid at more than twice the impact speed.
  mps::Scene<2> scene;
  scene.name = "wall_impact";
  scene.l0 = 0.01;
  scene.gravity = {0.0, -gravity};
  scene.tank.lo = {0.0, 0.0};
  scene.tank.hi = {1.0, 1.0};
  mps::Box<2> lid;
  lid.lo = {0.0, 0.8};
  lid.hi = {1.0, 1.0};
  scene.obstacles.push_back(lid);
  mps::Box<2> block;
  block.lo = {0.2, 0.1};
  block.hi = {0.4, 0.3};
  scene.fluid_blocks.push_back(block);
  mps::Simulation<2> simulation(scene);
  auto& particles = mps::SimulationAccess::particles(simulation);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind()[i] == mps::ParticleKind::fluid)
      particles.velocity(0)[i] = -speed;
  }
  const std::size_t fluid = simulation.counts().fluid;
  // Deepest reach past the faces of the walls, the floor and the lid.
  Containment contained;
  std::size_t retries = 0;
  // The block reaches the wall after 0.2 m / speed; 0.4 s covers the impact, the jet up the
  // wall, its impact on the lid and its fall back.
  simulation.advance_to(0.4, [&](const mps::StepReport& report) {
    retries += std::size_t(report.retries);
    contained.add(simulation.particles(), scene.tank, scene.l0, lid.lo[1]);
  });
  std::cout << "wall impact at " << speed << " m/s: " << simulation.step_count()
            << " steps, deepest reach past a wall face " << contained.deepest
            << " l0, guard retries " << retries << ", " << clock.seconds() << " s wall\n";
  CHECK(contained.non_finite == 0);
  CHECK(contained.deepest < 0.5);
  CHECK(simulation.counts().fluid == fluid);
  CHECK(simulation.time() >= 0.4 - 1e-9);
}
