/// @brief Long-run stability where particle methods fail: a tank at rest for 10 s, the dam break
/// to 2 s at three resolutions without the stability guard firing, a block of water thrown at a
/// wall (a jet up the wall into a lid), a column sloshing in a closed box for 20 s, particles
/// trapped in the corners of a narrow slot, and a thin film running up and down a 1:10 slope:
/// none passes into a wall, the energy stays bounded, the volume does not drift. Tagged
/// [validation] (slow).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <span>
#include <utility>
#include <vector>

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
  /// Fluid the engine put back on a wall's face (StepReport::wall_crossings): zero when the
  /// particle walls held the fluid themselves, which is what these runs check.
  std::size_t wall_crossings = 0;
  /// `over_wall_top` (open tank): the engine's mark of splash that went over a wall; such a
  /// particle falling outside the tank has not passed through the wall.
  template <int Dim>
  void add(const mps::ParticleView<Dim>& view, const mps::Box<Dim>& tank, double l0,
           double lid = std::numeric_limits<double>::infinity(),
           std::span<const std::uint8_t> over_wall_top = {}) {
    constexpr int up = Dim - 1;
    const double wall_top = std::isfinite(lid) ? lid : tank.hi[up];
    for (std::size_t i = 0; i < view.size(); ++i) {
      if (view.kind[i] != mps::ParticleKind::fluid)
        continue;
      if (!over_wall_top.empty() && over_wall_top[i])
        continue;
      bool finite = true;
      for (int d = 0; d < Dim; ++d)
        finite = finite && std::isfinite(view.position[d][i]) && std::isfinite(view.velocity[d][i]);
      if (!finite) {
        ++non_finite;
        continue;
      }
      const double height = view.position[up][i];
      deepest = std::max({deepest, (tank.lo[up] - height) / l0, (height - lid) / l0});
      if (height > wall_top)
        continue;
      for (int d = 0; d < up; ++d) {
        const double x = view.position[d][i];
        deepest = std::max({deepest, (tank.lo[d] - x) / l0, (x - tank.hi[d]) / l0});
      }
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
    contained.wall_crossings += report.wall_crossings;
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
  CHECK(contained.wall_crossings == 0);
  CHECK(retries == 0);
  // Small: spurious speeds below a tenth of sqrt(g H) (ratio below 1 %).
  CHECK(max_kinetic < 1e-2 * potential_scale);
  // Bounded: no growth once settled. An instability grows exponentially; the late window may
  // hold at most 1.5 times the energy of the window before it.
  CHECK(late_kinetic < 1.5 * middle_kinetic);
  CHECK(simulation.time() >= parameters.end_time - 1e-9);
}

namespace {

/// The built-in dam break (open top) at L/resolution run to 2 s with the guard set to stop at
/// its first failed check. `walls_hold_alone`: the particle walls hold every fluid centre without
/// the wall containment stage (2D); in 3D a droplet in free flight can pass a dry wall layer
/// through the middle of a lattice square (docs/reliability.md, "Known limits"), and the
/// containment's count is printed while the test holds every centre within the wall layer.
template <int Dim>
void run_dam_break_to_two_seconds(double resolution, bool walls_hold_alone) {
  const Stopwatch clock;
  mps::DamBreakParameters parameters;
  parameters.resolution = resolution;
  parameters.end_time = 2.0;
  const auto scene = mps::dam_break_scene<Dim>(parameters);
  const double lid = std::numeric_limits<double>::infinity();  // no lid: splash flies free
  mps::Options options;
  // Stop at the first failed check instead of retrying: any firing of the guard fails the test.
  options.guard.policy = mps::GuardPolicy::stop;
  mps::Simulation<Dim> simulation(scene, options);
  const std::size_t fluid = simulation.counts().fluid;
  std::size_t retries = 0, unconverged = 0, escaped = 0;
  Containment contained;
  try {
    simulation.advance_to(parameters.end_time, [&](const mps::StepReport& report) {
      retries += std::size_t(report.retries);
      unconverged += !report.solver.converged;
      escaped += report.escaped_particles;
      contained.wall_crossings += report.wall_crossings;
      contained.add(simulation.particles(), scene.tank, scene.l0, lid,
                    std::as_const(mps::SimulationAccess::particles(simulation)).over_wall_top());
    });
  } catch (const mps::SimulationError& error) {
    FAIL(Dim << "D, L/" << resolution << ": the guard fired: " << error.what());
  }
  std::cout << "long run " << Dim << "D dam break L/" << resolution
            << " to 2 s: " << simulation.step_count() << " steps, deepest reach past a wall face "
            << contained.deepest << " l0, " << escaped << " splash particles flew over a wall, "
            << contained.wall_crossings << " centres put back on a wall face, " << clock.seconds()
            << " s wall\n";
  CHECK(retries == 0);
  CHECK(unconverged == 0);
  CHECK(contained.non_finite == 0);
  CHECK(contained.deepest < 0.5);
  if (walls_hold_alone)
    CHECK(contained.wall_crossings == 0);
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
  run_dam_break_to_two_seconds<2>(GENERATE(10.0, 20.0, 40.0), true);
}

// The 3D dam break at the 3D default (the 2.4 l0 Laplacian, docs/performance.md "Laplacian
// radius"): the surge, its impact on the far wall and the splash along the side walls. Measured
// (3cc72eb): 2,011 steps, 19 centres put back on a wall face by the containment stage (22 with
// gradient_correction_min_eigenvalue = 0, and then 32 at re_laplacian = 3.1 l0, 20 at 2.7 l0),
// deepest reach 0.500 l0.
TEST_CASE("long run: 3D dam break to 2 s at L/10 without the guard firing",
          "[validation][long_run]") {
  run_dam_break_to_two_seconds<3>(10.0, false);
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
    contained.wall_crossings += report.wall_crossings;
    contained.add(simulation.particles(), scene.tank, scene.l0, lid.lo[1]);
  });
  std::cout << "wall impact at " << speed << " m/s: " << simulation.step_count()
            << " steps, deepest reach past a wall face " << contained.deepest
            << " l0, guard retries " << retries << ", " << clock.seconds() << " s wall\n";
  CHECK(contained.non_finite == 0);
  CHECK(contained.deepest < 0.5);
  CHECK(contained.wall_crossings == 0);
  CHECK(simulation.counts().fluid == fluid);
  CHECK(simulation.time() >= 0.4 - 1e-9);
}

namespace {

/// Deepest reach of a fluid particle centre into the solid boxes, in l0 past their faces
/// (negative: every centre stays outside; a centre more than 0.5 l0 inside has passed into the
/// wall layer).
double deepest_into_boxes(const mps::ParticleView<2>& view, const std::vector<mps::Box<2>>& boxes,
                          double l0) {
  double deepest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.kind[i] != mps::ParticleKind::fluid)
      continue;
    const double x = view.position[0][i], y = view.position[1][i];
    for (const auto& box : boxes) {
      const double inside = std::min({x - box.lo[0], box.hi[0] - x, y - box.lo[1], box.hi[1] - y});
      deepest = std::max(deepest, inside / l0);
    }
  }
  return deepest;
}

}  // namespace

// A closed box sloshes for 20 s: the column collapses, hits the far wall, climbs to the lid and
// sloshes back and forth many times. What particle methods lose here over long runs: particles
// through a wall, energy that grows instead of decaying, volume that drifts.
TEST_CASE(
    "long run: a water column sloshing in a closed box for 20 s stays in, loses energy, "
    "keeps its volume",
    "[validation][long_run]") {
  const Stopwatch clock;
  // Box 1.0 m x 0.6 m inside, a lid obstacle on top; a column 0.3 m wide and 0.4 m high at the
  // left wall; l0 = 2 cm (300 fluid particles).
  mps::Scene<2> scene;
  scene.name = "closed_box_slosh";
  scene.l0 = 0.02;
  scene.gravity = {0.0, -gravity};
  scene.tank = {{0.0, 0.0}, {1.0, 0.7}};
  const mps::Box<2> lid{{0.0, 0.6}, {1.0, 0.7}};
  scene.obstacles.push_back(lid);
  scene.fluid_blocks.push_back({{0.0, 0.0}, {0.3, 0.4}});
  scene.end_time = 20.0;
  mps::Simulation<2> simulation(scene);
  const std::size_t fluid = simulation.counts().fluid;
  const auto energy = [&] {
    const auto e = mps::fluid_energies(simulation);
    return e.kinetic + e.potential;
  };
  // Energy over the potential energy the column can release (its centre falls from 0.2 m to
  // about 0.06 m, the depth of the water at rest over the whole floor is 0.12 m).
  const double start = energy();
  const double releasable = scene.fluid.density * gravity * 0.3 * 0.4 * (0.2 - 0.06);
  double highest = -std::numeric_limits<double>::infinity(), late_highest = highest;
  double highest_time = 0, drift_max = 0;
  std::size_t retries = 0;
  Containment contained;
  simulation.advance_to(scene.end_time, [&](const mps::StepReport& report) {
    retries += std::size_t(report.retries);
    contained.wall_crossings += report.wall_crossings;
    contained.add(simulation.particles(), scene.tank, scene.l0, lid.lo[1]);
    const double gain = (energy() - start) / releasable;
    if (gain > highest) {
      highest = gain;
      highest_time = report.time;
    }
    if (report.time >= 15)
      late_highest = std::max(late_highest, gain);
    drift_max = std::max(drift_max, std::abs(mps::volume_drift(simulation)));
  });
  std::cout << "closed-box slosh 20 s: " << simulation.step_count() << " steps, largest energy "
            << "gain " << 100 * highest << " % of the releasable energy at t = " << highest_time
            << " s (15-20 s: " << 100 * late_highest << " %), largest |volume drift| "
            << 100 * drift_max << " %, deepest reach past a wall face " << contained.deepest
            << " l0, guard retries " << retries << ", " << clock.seconds() << " s wall\n";
  CHECK(simulation.counts().fluid == fluid);
  CHECK(contained.non_finite == 0);
  CHECK(contained.deepest < 0.5);
  CHECK(contained.wall_crossings == 0);
  // Bounded: the sloshing has lost most of the releasable energy in the last 5 s. The total
  // energy rises above its start once, during the collapse, before the surge reaches the far
  // wall (measured: by 5.6 % of the releasable energy at t = 0.16 s, default scheme), work a
  // physical collapse does not do; in the dam break the corrected gradient where the
  // neighbourhood is one-sided does it (docs/schemes.md). The bound keeps it from growing.
  CHECK(highest < 0.1);
  CHECK(late_highest < -0.5);
  CHECK(drift_max < 0.03);
  CHECK(simulation.time() >= scene.end_time - 1e-9);
}

// Particles trapped in a corner: the surge runs into a slot 2 l0 wide between a block on the
// floor and the right wall, and fills it; the particles in its bottom corners are squeezed
// between three walls by the flow above.
TEST_CASE("long run: particles trapped in a narrow slot's corners stay out of its walls",
          "[validation][long_run]") {
  const Stopwatch clock;
  mps::Scene<2> scene;
  scene.name = "corner_trap";
  scene.l0 = 0.01;
  scene.gravity = {0.0, -gravity};
  scene.tank = {{0.0, 0.0}, {0.6, 0.6}};
  // A block leaving a slot 2 l0 wide and 10 l0 deep at the right wall; a lid keeps the jet up
  // the wall in the box.
  const mps::Box<2> block{{0.4, 0.0}, {0.58, 0.1}}, lid{{0.0, 0.5}, {0.6, 0.6}};
  scene.obstacles = {block, lid};
  scene.fluid_blocks.push_back({{0.0, 0.0}, {0.15, 0.3}});
  scene.end_time = 3.0;
  mps::Simulation<2> simulation(scene);
  const std::size_t fluid = simulation.counts().fluid;
  Containment contained;
  double into_block = -std::numeric_limits<double>::infinity();
  std::size_t in_slot_max = 0, retries = 0;
  simulation.advance_to(scene.end_time, [&](const mps::StepReport& report) {
    retries += std::size_t(report.retries);
    const auto view = simulation.particles();
    contained.wall_crossings += report.wall_crossings;
    contained.add(view, scene.tank, scene.l0, lid.lo[1]);
    into_block = std::max(into_block, deepest_into_boxes(view, {block}, scene.l0));
    std::size_t in_slot = 0;
    for (std::size_t i = 0; i < view.size(); ++i)
      in_slot += view.kind[i] == mps::ParticleKind::fluid && view.position[0][i] > block.hi[0] &&
                 view.position[1][i] < block.hi[1];
    in_slot_max = std::max(in_slot_max, in_slot);
  });
  std::cout << "corner trap 3 s: " << simulation.step_count() << " steps, up to " << in_slot_max
            << " particles in the slot, deepest reach past a wall face " << contained.deepest
            << " l0, into the block " << into_block << " l0, guard retries " << retries << ", "
            << clock.seconds() << " s wall\n";
  CHECK(in_slot_max >= 10);  // the slot fills: particles are trapped in its corners
  CHECK(simulation.counts().fluid == fluid);
  CHECK(contained.non_finite == 0);
  CHECK(contained.deepest < 0.5);
  CHECK(contained.wall_crossings == 0);
  CHECK(into_block < 0.5);
  CHECK(simulation.time() >= scene.end_time - 1e-9);
}

// Thin films on a slope: the uniform-slope scene's wave breaks, runs up the 1:10 slope as a sheet
// one or two particles thick, and falls back down it (backwash) while the next water runs up.
// The staircase of the slope is where such films leak into walls.
TEST_CASE("long run: run-up and backwash of a thin film on the 1:10 slope stay above it",
          "[validation][long_run]") {
  const Stopwatch clock;
  mps::SlopeWaveParameters parameters;
  parameters.l0 = 0.02;
  parameters.end_time = 6.0;  // breaking near 2.1 s, run-up, backwash by 4-6 s
  const auto scene = mps::uniform_slope_scene(parameters);
  mps::SlopeProfile slope;
  slope.toe = mps::slope_toe(parameters);
  slope.slope = parameters.slope;
  slope.floor = scene.tank.lo[1];
  slope.still_water_level = scene.tank.lo[1] + parameters.depth;
  mps::Simulation<2> simulation(scene);
  const std::size_t fluid = simulation.counts().fluid;
  const double l0 = parameters.l0;
  // The staircase's wall particles sit at lattice points under the bed line, their centres at
  // most l0 below it; a fluid centre more than 1.5 l0 below the line has passed half a spacing
  // into the wall layer.
  double deepest_below_bed = -std::numeric_limits<double>::infinity();
  double highest_run_up = -std::numeric_limits<double>::infinity();
  std::size_t retries = 0, escaped = 0, film_samples = 0;
  Containment contained;
  simulation.advance_to(parameters.end_time, [&](const mps::StepReport& report) {
    retries += std::size_t(report.retries);
    escaped += report.escaped_particles;
    const auto view = simulation.particles();
    contained.wall_crossings += report.wall_crossings;
    contained.add(view, scene.tank, l0, std::numeric_limits<double>::infinity(),
                  std::as_const(mps::SimulationAccess::particles(simulation)).over_wall_top());
    for (std::size_t i = 0; i < view.size(); ++i) {
      if (view.kind[i] != mps::ParticleKind::fluid)
        continue;
      const double x = view.position[0][i], above = view.position[1][i] - slope.bed(x);
      if (x > slope.toe) {
        deepest_below_bed = std::max(deepest_below_bed, -above / l0);
        // A film: fluid over the slope above the still water, within 2 l0 of the bed.
        if (view.position[1][i] > slope.still_water_level && above < 2 * l0)
          ++film_samples;
      }
    }
    highest_run_up = std::max(highest_run_up, mps::run_up(view, slope, slope.toe, l0));
  });
  std::cout << "slope film 6 s: " << simulation.step_count() << " steps, deepest centre "
            << deepest_below_bed << " l0 below the bed line, run-up " << highest_run_up
            << " m above the still water, " << film_samples
            << " film particle-steps, deepest reach past a wall face " << contained.deepest
            << " l0, " << escaped << " escaped, guard retries " << retries << ", "
            << clock.seconds() << " s wall\n";
  CHECK(film_samples > 1000);  // a film did run up the slope
  CHECK(deepest_below_bed < 1.5);
  CHECK(contained.non_finite == 0);
  CHECK(contained.deepest < 0.5);
  CHECK(contained.wall_crossings == 0);
  CHECK(simulation.counts().fluid + escaped == fluid);
  CHECK(simulation.time() >= parameters.end_time - 1e-9);
}
