// Moving walls, the piston wave maker in a simulation, permeable drag, and the two breaking-wave
// scenes of the seed (sections 5.2 and 5.3).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "mps/error.hpp"
#include "mps/field_probes.hpp"
#include "mps/probes.hpp"
#include "mps/simulation.hpp"
#include "mps/wave_maker.hpp"
#include "mps/wave_probes.hpp"
#include "scheme/permeable_drag.hpp"

namespace {

/// Water beside a moving wall at the left of a small tank.
mps::Scene<2> tank_with_moving_wall(const mps::PrescribedMotion<2>& motion) {
  mps::Scene<2> scene;
  scene.l0 = 0.01;
  scene.gravity = {0.0, -9.81};
  scene.tank.hi = {0.40, 0.20};
  mps::MovingWall<2> wall;
  wall.box.hi = {0.03, 0.20};
  wall.motion = motion;
  scene.moving_walls.push_back(wall);
  scene.fluid_blocks.push_back(mps::Box<2>{{0.03, 0.0}, {0.40, 0.10}});
  return scene;
}

std::map<std::uint32_t, std::array<double, 2>> body_positions(const mps::ParticleView<2>& view) {
  std::map<std::uint32_t, std::array<double, 2>> positions;
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.body[i] >= 0)
      positions[view.id[i]] = {view.position[0][i], view.position[1][i]};
  }
  return positions;
}

}  // namespace

TEST_CASE("Moving-wall particles follow their tabulated motion", "[waves]") {
  mps::PrescribedMotion<2> motion;
  motion.time = {0.0, 0.01, 1.0};
  motion.displacement = {{0.0, 0.0}, {0.0, 0.0}, {0.099, 0.0}};
  motion.velocity = {{0.0, 0.0}, {0.1, 0.0}, {0.1, 0.0}};
  mps::Simulation<2> simulation(tank_with_moving_wall(motion));
  const auto start = body_positions(simulation.particles());
  // Three layers of 20 rows: the piston box 3 l0 by 20 l0 (wall and dummy particles).
  REQUIRE(start.size() == 60);
  for (std::size_t i = 0; i < simulation.particles().size(); ++i) {
    if (simulation.particles().kind[i] == mps::ParticleKind::fluid)
      CHECK(simulation.particles().body[i] == -1);
  }
  simulation.advance_to(0.05);
  const auto view = simulation.particles();
  const auto expected = mps::motion_at<2>(motion, simulation.time());
  CHECK(expected.displacement[0] > 0.003);
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.body[i] < 0)
      continue;
    const auto& p0 = start.at(view.id[i]);
    CHECK(view.position[0][i] - p0[0] == Approx(expected.displacement[0]).margin(1e-12));
    CHECK(view.position[1][i] == Approx(p0[1]).margin(1e-12));
    CHECK(view.velocity[0][i] == Approx(0.1).margin(1e-12));
  }
  // The water in front is pushed: no fluid particle behind the wall's face.
  const double face = 0.03 + expected.displacement[0];
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.kind[i] == mps::ParticleKind::fluid)
      CHECK(view.position[0][i] > face);
  }
}

TEST_CASE("Moving-wall input is validated", "[waves]") {
  mps::PrescribedMotion<2> motion;
  motion.time = {0.0, 0.0};
  motion.displacement = {{0.0, 0.0}, {0.0, 0.0}};
  motion.velocity = {{0.0, 0.0}, {0.0, 0.0}};
  try {
    mps::Simulation<2> simulation(tank_with_moving_wall(motion));
    FAIL("no InputError");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "scene.moving_walls[0].motion.time[1]");
  }
  motion.time = {0.0, 1.0};
  auto scene = tank_with_moving_wall(motion);
  scene.moving_walls[0].wave = mps::PistonWave{};
  CHECK_THROWS_AS(mps::Simulation<2>(scene), mps::InputError);
  scene = tank_with_moving_wall({});
  scene.fluid_blocks[0].lo[0] = 0.0;  // overlaps the wall
  CHECK_THROWS_AS(mps::Simulation<2>(scene), mps::InputError);
}

TEST_CASE("A piston wave maker moves as Goring's stroke says", "[waves]") {
  auto scene = tank_with_moving_wall({});
  scene.moving_walls[0].wave =
      mps::PistonWave{mps::PistonWave::Theory::solitary, 0.03, 0.0, 0.10, -0.6};
  mps::Simulation<2> simulation(scene);
  const auto stroke = mps::piston_motion<2>(*scene.moving_walls[0].wave, 9.81, 1e-4);
  // The wave started before t = 0: the piston starts displaced by D(0) from its box.
  const double at_start = mps::motion_at<2>(stroke, 0.0).displacement[0];
  CHECK(at_start > 0.001);
  const auto start = body_positions(simulation.particles());
  double leftmost = 1.0;
  for (const auto& [id, p] : start)
    leftmost = std::min(leftmost, p[0]);
  CHECK(leftmost == Approx(0.005 + at_start).epsilon(1e-3));
  simulation.advance_to(0.3);
  const double expected = mps::motion_at<2>(stroke, simulation.time()).displacement[0] - at_start;
  CHECK(expected > 0.01);
  const auto view = simulation.particles();
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.body[i] >= 0)
      CHECK(view.position[0][i] - start.at(view.id[i])[0] == Approx(expected).epsilon(1e-3));
  }
}

TEST_CASE("Darcy-Forchheimer drag: Ergun's coefficients applied only inside the layer", "[waves]") {
  mps::PermeableRegion region;
  region.porosity = 0.4;
  region.grain_diameter = 0.02;
  // Ergun 1952: -dp/dx = 150 mu (1-e)^2 U / (e^3 D^2) + 1.75 rho (1-e) U^2 / (e^3 D), U = e u,
  // per unit mass of pore water: a = 150 nu 0.36 / (0.16 * 4e-4), b = 1.75 * 0.6 / (0.4 * 0.02).
  const auto drag = mps::drag_coefficients(region, 1e-6);
  CHECK(drag.linear == Approx(0.84375));
  CHECK(drag.quadratic == Approx(131.25));
  // A dam break whose column lies outside a layer on the right: until the surge reaches the
  // layer the run is the same bit for bit; then the layer slows the surge.
  mps::DamBreakParameters parameters;
  parameters.resolution = 10;
  auto scene = mps::dam_break_scene<2>(parameters);
  const double L = parameters.column_width;
  auto porous = scene;
  mps::PermeableRegion layer = region;
  layer.region.vertices = {{2 * L, 0.0}, {4 * L, 0.0}, {4 * L, 3 * L}, {2 * L, 3 * L}};
  porous.permeable_regions.push_back(layer);
  mps::Simulation<2> plain(scene), with_layer(porous);
  plain.advance_to(0.05);
  with_layer.advance_to(0.05);
  const auto a = plain.particles(), b = with_layer.particles();
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    REQUIRE(a.position[0][i] == b.position[0][i]);
  plain.advance_to(0.4);
  with_layer.advance_to(0.4);
  mps::FrontProbeOptions probe;
  probe.l0 = scene.l0;
  const double front_plain = mps::surge_front(plain.particles(), probe);
  const double front_porous = mps::surge_front(with_layer.particles(), probe);
  CHECK(front_plain > 2.5 * L);
  CHECK(front_porous < front_plain - 0.2 * L);
}

TEST_CASE("The breaking-wave scenes have the seed's particle counts", "[waves]") {
  const mps::Simulation<2> uniform(mps::uniform_slope_scene());
  // Seed section 5.2: 3,200 particles of 1.0 cm.
  CHECK(uniform.counts().fluid == Approx(3200).epsilon(0.02));
  const mps::Simulation<2> permeable(mps::permeable_slope_scene());
  // Seed section 5.3: 7,500 particles in all (open water and pore water).
  CHECK(permeable.counts().fluid == Approx(7500).epsilon(0.03));
  const auto& region = permeable.scene().permeable_regions.at(0);
  std::size_t pore_water = 0;
  const auto view = permeable.particles();
  for (std::size_t i = 0; i < view.size(); ++i) {
    const double x = view.position[0][i], z = view.position[1][i];
    if (view.kind[i] == mps::ParticleKind::fluid && x > region.region.vertices[3][0] &&
        z < 0.1 * (x - region.region.vertices[0][0]) - 0.01)
      ++pore_water;
  }
  CHECK(pore_water > 800);
  for (const auto& name : {"uniform_slope_2d", "permeable_slope_2d"}) {
    const auto names = mps::builtin_scene_names();
    CHECK(std::find(names.begin(), names.end(), name) != names.end());
  }
}

namespace {

/// Runs a slope scene to end_time and samples the breaker probes every 0.01 s.
mps::BreakerSummary run_breaker(const mps::Scene<2>& scene, const mps::SlopeWaveParameters& p,
                                double end_time, const mps::Options& options = {},
                                std::vector<mps::BreakerSample>* samples = nullptr) {
  mps::Simulation<2> simulation(scene, options);
  mps::BreakerProbes where;
  where.l0 = scene.l0;
  where.slope.toe = mps::slope_toe(p);
  where.slope.slope = p.slope;
  where.slope.still_water_level = p.depth;
  where.gauge = where.slope.toe - 0.1;
  where.x_end = scene.tank.hi[0];
  std::vector<mps::BreakerSample> record;
  double next = 0;
  simulation.advance_to(end_time, [&](const mps::StepReport& report) {
    if (report.time < next)
      return;
    next += 0.01;
    record.push_back(mps::sample_breaker(simulation.particles(), report.time, where));
  });
  CHECK(simulation.counts().fluid == mps::Simulation<2>(scene, options).counts().fluid);  // no loss
  if (samples != nullptr)
    *samples = record;
  return mps::summarize_breaker(record);
}

}  // namespace

TEST_CASE("Uniform slope: the wave at the flat-bed gauge has the target height",
          "[validation][waves]") {
  // Seed section 5.2 at full resolution (l0 = 1 cm), until the crest has passed the gauge
  // 10 cm before the toe (about t = 1.0 s): the single cnoidal wave of H = 9.0 cm, within 10%
  // The wave has not broken yet, so the summary's height is the crest's.
  const mps::SlopeWaveParameters p;
  const auto summary = run_breaker(mps::uniform_slope_scene(p), p, 1.3);
  CHECK_FALSE(summary.broke);
  CHECK(summary.wave_height == Approx(p.wave_height).epsilon(0.10));
}

TEST_CASE("Smooth slope: beside distance-field walls the piston makes the target wave",
          "[validation][waves]") {
  // The flume of the test above with distance-field walls: the tank and the slope are wall
  // planes, the piston (a moving wall) stays particles. Until the crest has passed the gauge the
  // crest's height there is within 10 % of H = 9.0 cm (measured 0.0896 m). The gauge record is
  // read directly: on the smooth slope a particle at the still shoreline may hop and pass for a
  // jet before the wave gets there (docs/waves.md, "Smooth slope against the staircase").
  const mps::SlopeWaveParameters p;
  mps::Options options;
  options.scheme.wall_model = mps::WallModel::distance_field;
  std::vector<mps::BreakerSample> record;
  run_breaker(mps::uniform_slope_scene(p), p, 1.3, options, &record);
  double crest = 0;
  for (const mps::BreakerSample& sample : record)
    crest = std::max(crest, sample.gauge_elevation);
  CHECK(crest == Approx(p.wave_height).epsilon(0.10));
}

TEST_CASE("Permeable slope: run-up and secondary jet and bore front smaller than on a solid one",
          "[validation][waves]") {
  // Seed section 5.3: on the permeable slope the secondary jet is weaker and the wave front
  // smaller than on the impermeable one; the entrained water in the layer takes the bore's
  // energy. Compared with the same slope surface made solid (same wave, same depth), at the
  // seed's l0 = 1 cm (docs/waves.md, section 7). At 2 cm (4.5 spacings of wave height) the solid
  // slope's crest is on the edge of overturning: it breaks with the solver stopped at 1e-8 and
  // not at 1e-5, while at 1 cm both tolerances break it within 0.05 s and 9 cm.
  mps::PermeableSlopeParameters permeable;
  mps::PermeableSlopeParameters solid = permeable;
  solid.layer.solid = true;
  const double end = 3.6;
  const auto with_layer = run_breaker(mps::permeable_slope_scene(permeable), permeable.wave, end);
  const auto reference = run_breaker(mps::permeable_slope_scene(solid), solid.wave, end);
  CAPTURE(with_layer.run_up, reference.run_up, with_layer.secondary_jet, reference.secondary_jet,
          with_layer.bore_front, reference.bore_front);
  REQUIRE(with_layer.broke);
  REQUIRE(reference.broke);
  CHECK(with_layer.run_up < reference.run_up);
  CHECK(with_layer.secondary_jet < reference.secondary_jet);
  CHECK(with_layer.bore_front < reference.bore_front);
}
