/// @brief The embedding API: advancing by a step, to a time or for a wall-clock
/// budget, progress and cancellation, observers, scene changes while running (gravity,
/// emitter, sink, moving a wall), and two simulations side by side on different threads.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "mps/mps.hpp"

namespace {

mps::Scene<2> small_dam_break() {
  mps::DamBreakParameters parameters;
  parameters.resolution = 10;  // l0 = 14.6 mm: ~200 fluid particles, fast
  return mps::dam_break_scene<2>(parameters);
}

mps::Options single_thread() {
  mps::Options options;
  options.threads = 1;
  return options;
}

std::size_t fluid_count(const mps::ParticleView<2>& view) {
  std::size_t n = 0;
  for (const auto kind : view.kind)
    n += kind == mps::ParticleKind::fluid;
  return n;
}

/// Every column of two views, compared bit for bit after ordering both by id.
bool same_bits(const mps::ParticleView<2>& a, const mps::ParticleView<2>& b) {
  if (a.size() != b.size())
    return false;
  auto by_id = [](const mps::ParticleView<2>& v) {
    std::vector<std::size_t> index(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      index[v.id[i]] = i;
    return index;
  };
  const auto ia = by_id(a), ib = by_id(b);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::size_t i = ia[k], j = ib[k];
    for (int d = 0; d < 2; ++d) {
      if (std::memcmp(&a.position[d][i], &b.position[d][j], sizeof(double)) != 0 ||
          std::memcmp(&a.velocity[d][i], &b.velocity[d][j], sizeof(double)) != 0)
        return false;
    }
    if (std::memcmp(&a.pressure[i], &b.pressure[j], sizeof(double)) != 0)
      return false;
  }
  return true;
}

/// A tank 0.3 m x 0.2 m (l0 = 1 cm) with a paddle: a moving wall 4 l0 thick standing on the
/// bottom at x = 3 l0, air behind it, water 8 cm deep in front of it; the paddle's motion
/// table is empty (it stands still until driven).
mps::Scene<2> paddle_tank() {
  mps::Scene<2> scene;
  scene.name = "paddle_tank";
  scene.l0 = 0.01;
  scene.gravity = {0.0, -9.81};
  scene.tank = {{0.0, 0.0}, {0.3, 0.2}};
  mps::MovingWall<2> paddle;
  paddle.name = "paddle";
  paddle.box = {{0.03, 0.0}, {0.07, 0.2}};
  scene.moving_walls.push_back(paddle);
  scene.fluid_blocks.push_back({{0.07, 0.0}, {0.3, 0.08}});
  return scene;
}

/// Position of every particle of moving wall 0, by id.
std::map<std::uint32_t, std::array<double, 2>> paddle_positions(const mps::ParticleView<2>& view) {
  std::map<std::uint32_t, std::array<double, 2>> positions;
  for (std::size_t i = 0; i < view.size(); ++i)
    if (view.body[i] == 0)
      positions[view.id[i]] = {view.position[0][i], view.position[1][i]};
  return positions;
}

/// Largest distance of a paddle particle from (its position in `start` + shift).
double largest_offset(const std::map<std::uint32_t, std::array<double, 2>>& start,
                      const mps::ParticleView<2>& view, const mps::Vec<2>& shift) {
  const auto now = paddle_positions(view);
  REQUIRE(now.size() == start.size());
  double largest = 0;
  for (const auto& [id, r] : start) {
    const auto& q = now.at(id);
    largest = std::max(largest, std::hypot(q[0] - r[0] - shift[0], q[1] - r[1] - shift[1]));
  }
  return largest;
}

double mean_fluid_velocity_x(const mps::ParticleView<2>& view) {
  double sum = 0;
  for (std::size_t i = 0; i < view.size(); ++i)
    if (view.kind[i] == mps::ParticleKind::fluid)
      sum += view.velocity[0][i];
  return sum / double(fluid_count(view));
}

}  // namespace

TEST_CASE("advance_to reports its steps and reaches the end time", "[embedding]") {
  mps::Simulation<2> simulation(small_dam_break(), single_thread());
  std::size_t callbacks = 0;
  const auto result = simulation.advance_to(0.02, [&](const mps::StepReport&) { ++callbacks; });
  CHECK(result.status == mps::AdvanceStatus::reached);
  CHECK(result.steps == callbacks);
  CHECK(result.steps == simulation.step_count());
  CHECK(result.time >= 0.02 - 1e-12);
  CHECK(result.time == simulation.time());
}

TEST_CASE("a run control reports monotone progress and cancels between steps", "[embedding]") {
  mps::Simulation<2> simulation(small_dam_break(), single_thread());
  mps::RunControl control;
  std::vector<double> progress;
  control.on_progress = [&](double fraction) {
    progress.push_back(fraction);
    if (progress.size() == 3)
      control.request_cancel();  // as another thread would: honoured before the next step
  };
  const auto result = simulation.advance_to(1.0, {}, &control);
  CHECK(result.status == mps::AdvanceStatus::cancelled);
  CHECK(result.steps == 3);
  CHECK(simulation.step_count() == 3);
  REQUIRE(progress.size() == 3);
  CHECK(progress[0] > 0);
  CHECK(progress[0] < progress[1]);
  CHECK(progress[1] < progress[2]);
  CHECK(progress[2] < 1);

  control.reset();
  control.on_progress = [&](double fraction) { progress.push_back(fraction); };
  const auto rest = simulation.advance_to(simulation.time() + 0.01, {}, &control);
  CHECK(rest.status == mps::AdvanceStatus::reached);
  CHECK(progress.back() == Approx(1.0));
}

TEST_CASE("advance_for takes at least one step and starts none after its budget", "[embedding]") {
  mps::Simulation<2> simulation(small_dam_break(), single_thread());
  const auto one = simulation.advance_for(0.0);
  CHECK(one.status == mps::AdvanceStatus::budget_spent);
  CHECK(one.steps == 1);
  // With a budget of a few steps, it stops by itself with the budget spent; the last step it
  // started began before the budget ran out, so at most one step's duration past it.
  const double budget = 0.05;
  const auto frame = simulation.advance_for(budget);
  CHECK(frame.status == mps::AdvanceStatus::budget_spent);
  CHECK(frame.steps >= 1);
  CHECK(simulation.step_count() == 1 + frame.steps);
  CHECK_THROWS_AS(simulation.advance_for(std::nan("")), mps::InputError);
  CHECK_THROWS_AS(simulation.advance_for(-1.0), mps::InputError);
}

TEST_CASE("step and frame observers are called once per step and once per frame, in order",
          "[embedding]") {
  mps::Simulation<2> simulation(small_dam_break(), single_thread());
  std::size_t steps_seen = 0;
  std::vector<std::size_t> frames;
  std::vector<double> frame_times;
  const auto step_id = simulation.add_step_observer(
      [&](const mps::Simulation<2>& sim, const mps::StepReport& report) {
        ++steps_seen;
        CHECK(report.step == sim.step_count());
      });
  simulation.add_frame_observer(0.01, [&](const mps::Simulation<2>& sim, std::size_t frame) {
    frames.push_back(frame);
    frame_times.push_back(sim.time());
  });
  simulation.advance_to(0.05);
  CHECK(steps_seen == simulation.step_count());
  REQUIRE(frames.size() == 5);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    CHECK(frames[k] == k + 1);
    CHECK(frame_times[k] >= 0.01 * double(k + 1) * (1 - 1e-9));
  }
  CHECK(simulation.remove_observer(step_id));
  CHECK_FALSE(simulation.remove_observer(step_id));
  simulation.step();
  CHECK(steps_seen == simulation.step_count() - 1);
  CHECK_THROWS_AS(simulation.add_frame_observer(0.0, {}), mps::InputError);
}

TEST_CASE("set_gravity changes the acceleration of the fluid from the next step", "[embedding]") {
  // A tank at rest; gravity turned to point along +x: the water accelerates to +x.
  mps::HydrostaticParameters tank;
  tank.resolution = 10;
  mps::Simulation<2> simulation(mps::hydrostatic_scene<2>(tank), single_thread());
  simulation.set_gravity({9.81, -9.81});
  simulation.advance_to(0.02);
  const auto view = simulation.particles();
  double mean_u = 0;
  for (std::size_t i = 0; i < view.size(); ++i)
    if (view.kind[i] == mps::ParticleKind::fluid)
      mean_u += view.velocity[0][i];
  mean_u /= double(fluid_count(view));
  // Free acceleration would give 9.81 * 0.02 = 0.196 m/s; the walls hold the water back, so
  // less, but clearly along +x (at rest it is zero to rounding).
  CHECK(mean_u > 0.01);
  CHECK_THROWS_AS(simulation.set_gravity({std::nan(""), 0}), mps::InputError);
}

TEST_CASE("an emitter adds fluid on the lattice without overlap, a sink removes it",
          "[embedding]") {
  const auto scene = small_dam_break();
  mps::Simulation<2> simulation(scene, single_thread());
  const double l0 = scene.l0;
  const std::size_t before = fluid_count(simulation.particles());
  // Into empty space at the right of the tank: 4 x 3 lattice points.
  const mps::Box<2> empty{{3.0 * 0.146, 0.0}, {3.0 * 0.146 + 4 * l0, 3 * l0}};
  const std::size_t added = simulation.add_fluid(empty, {-0.5, 0.0});
  CHECK(added == 12);
  auto view = simulation.particles();
  CHECK(fluid_count(view) == before + 12);
  std::set<std::uint32_t> ids(view.id.begin(), view.id.end());
  CHECK(ids.size() == view.size());  // ids stay unique
  // Into the water column: every lattice point is taken, nothing is added.
  const mps::Box<2> full{{0.0, 0.0}, {0.146, 0.146}};
  CHECK(simulation.add_fluid(full) == 0);
  // No two particles closer than the collision distance.
  view = simulation.particles();
  double closest = 1e9;
  for (std::size_t i = 0; i < view.size(); ++i)
    for (std::size_t j = i + 1; j < view.size(); ++j)
      closest = std::min(closest, std::hypot(view.position[0][i] - view.position[0][j],
                                             view.position[1][i] - view.position[1][j]));
  CHECK(closest >= 0.99 * l0);
  simulation.advance_to(0.02);  // the new particles take part in the step
  CHECK(fluid_count(simulation.particles()) == before + 12);

  // The sink takes every fluid particle whose centre is in the box, nothing else.
  const mps::Box<2> sink{{0.0, 0.0}, {0.146, 0.1}};
  view = simulation.particles();
  std::size_t inside = 0;
  for (std::size_t i = 0; i < view.size(); ++i)
    inside += view.kind[i] == mps::ParticleKind::fluid && view.position[0][i] <= 0.146 &&
              view.position[0][i] >= 0 && view.position[1][i] >= 0 && view.position[1][i] <= 0.1;
  const std::size_t total = view.size();
  CHECK(simulation.remove_fluid(sink) == inside);
  CHECK(simulation.particles().size() == total - inside);
  simulation.advance_to(0.04);
  CHECK(fluid_count(simulation.particles()) == before + 12 - inside);
}

TEST_CASE("emitter and sink refuse bad boxes, naming the field", "[embedding]") {
  mps::Simulation<2> simulation(small_dam_break(), single_thread());
  try {
    simulation.add_fluid({{-1.0, 0.0}, {0.1, 0.1}});
    FAIL("expected InputError");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "add_fluid.region[0]");
  }
  try {
    simulation.add_fluid({{0.0, 0.0}, {0.1, 0.1}}, {0.0, std::nan("")});
    FAIL("expected InputError");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "add_fluid.velocity[1]");
  }
  try {
    simulation.remove_fluid({{0.2, 0.0}, {0.1, 0.1}});
    FAIL("expected InputError");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "remove_fluid.sink.hi[0]");
  }
}

TEST_CASE("two simulations side by side on two threads give the bits of each alone",
          "[embedding]") {
  const auto scene = small_dam_break();
  mps::HydrostaticParameters tank;
  tank.resolution = 10;
  const auto other_scene = mps::hydrostatic_scene<2>(tank);
  mps::Simulation<2> alone_a(scene, single_thread());
  mps::Simulation<2> alone_b(other_scene, single_thread());
  alone_a.advance_to(0.05);
  alone_b.advance_to(0.05);

  mps::Simulation<2> a(scene, single_thread());
  mps::Simulation<2> b(other_scene, single_thread());
  std::thread first([&] { a.advance_to(0.05); });
  std::thread second([&] { b.advance_to(0.05); });
  first.join();
  second.join();
  CHECK(same_bits(a.particles(), alone_a.particles()));
  CHECK(same_bits(b.particles(), alone_b.particles()));
}

TEST_CASE("a driven paddle moves rigidly at its velocity and pushes the water along +x",
          "[embedding]") {
  const auto scene = paddle_tank();
  mps::Simulation<2> still(scene, single_thread());
  mps::Simulation<2> driven(scene, single_thread());
  REQUIRE(driven.moving_wall_count() == 1);
  const auto start = paddle_positions(driven.particles());
  REQUIRE(start.size() == 4 * 20);  // 4 x 20 lattice points in the paddle's box

  const double speed = 0.2;  // [m/s]
  driven.drive_wall(0, {speed, 0.0});
  CHECK(driven.wall_velocity(0)[0] == speed);
  const double duration = 0.1;  // the paddle moves 2 cm = 2 l0
  driven.advance_to(duration);
  still.advance_to(duration);
  const double elapsed = driven.time();
  // Every paddle particle moved by speed * elapsed (to rounding of the sums of steps), so the
  // paddle kept its shape, and moves at the paddle's velocity.
  CHECK(largest_offset(start, driven.particles(), {speed * elapsed, 0.0}) < 1e-12);
  CHECK(std::abs(driven.wall_displacement(0)[0] - speed * elapsed) < 1e-12);
  CHECK(driven.wall_displacement(0)[1] == 0.0);
  const auto view = driven.particles();
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.body[i] == 0) {
      CHECK(view.velocity[0][i] == speed);
      CHECK(view.velocity[1][i] == 0.0);
    }
  }
  CHECK(largest_offset(start, still.particles(), {0.0, 0.0}) == 0.0);  // never driven

  // Linear long-wave theory of a piston started at speed U in depth h: a front runs into the
  // still water at c = sqrt(g h), the water behind it moves at U. After t (c t < L, the
  // water's length) the mean velocity of the water is U c t / L. The coarse lattice and
  // the start from rest lose some of it: ask for half.
  const double h = 0.08, length = 0.23, g = 9.81;
  const double c = std::sqrt(g * h);
  REQUIRE(c * elapsed < length);
  const double long_wave_mean = speed * c * elapsed / length;
  const double pushed = mean_fluid_velocity_x(driven.particles());
  const double resting = mean_fluid_velocity_x(still.particles());
  CHECK(pushed > 0.5 * long_wave_mean);
  CHECK(std::abs(resting) < 0.1 * long_wave_mean);

  // Released: the paddle stops where it is.
  const auto held = driven.wall_displacement(0);
  driven.drive_wall(0, {0.0, 0.0});
  driven.advance_to(duration + 0.02);
  CHECK(driven.wall_displacement(0)[0] == held[0]);
  CHECK(largest_offset(start, driven.particles(), held) < 1e-12);
}

TEST_CASE("set_wall_motion replaces the paddle's table with absolute times", "[embedding]") {
  mps::Simulation<2> simulation(paddle_tank(), single_thread());
  const auto start = paddle_positions(simulation.particles());
  simulation.advance_to(0.01);
  // From now on: 5 mm along +x in 50 ms at 0.1 m/s, then at rest (PrescribedMotion).
  const double t0 = simulation.time();
  mps::PrescribedMotion<2> table;
  table.time = {t0, t0 + 0.05};
  table.displacement = {{0.0, 0.0}, {0.005, 0.0}};
  table.velocity = {{0.1, 0.0}, {0.1, 0.0}};
  simulation.set_wall_motion(0, table);
  simulation.advance_to(t0 + 0.025);
  const double halfway = 0.1 * (simulation.time() - t0);
  CHECK(std::abs(simulation.wall_displacement(0)[0] - halfway) < 1e-12);
  CHECK(simulation.wall_velocity(0)[0] == Approx(0.1));
  CHECK(largest_offset(start, simulation.particles(), {halfway, 0.0}) < 1e-12);
  simulation.advance_to(t0 + 0.08);
  CHECK(simulation.wall_displacement(0)[0] == 0.005);
  CHECK(simulation.wall_velocity(0)[0] == 0.0);
  CHECK(largest_offset(start, simulation.particles(), {0.005, 0.0}) < 1e-12);

  // A table that does not start where the paddle is: it goes there at once. An empty table
  // means no motion: the paddle is back in its box.
  simulation.set_wall_motion(0, {});
  CHECK(simulation.wall_displacement(0)[0] == 0.0);
  CHECK(largest_offset(start, simulation.particles(), {0.0, 0.0}) < 1e-12);
  simulation.advance_to(t0 + 0.1);  // and the step goes on from there
  CHECK(largest_offset(start, simulation.particles(), {0.0, 0.0}) < 1e-12);
}

TEST_CASE("moving a wall refuses a bad index, velocity or table, naming the field", "[embedding]") {
  mps::Simulation<2> simulation(paddle_tank(), single_thread());
  auto field_of = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const mps::InputError& error) {
      return error.field() + " = " + error.value();
    }
    return "no error";
  };
  CHECK(field_of([&] { simulation.drive_wall(1, {0.1, 0.0}); }) == "drive_wall.wall = 1");
  CHECK(field_of([&] {
          simulation.drive_wall(0, {0.1, std::nan("")});
        }) == "drive_wall.velocity[1] = nan");
  CHECK(field_of([&] {
          simulation.drive_wall(0, {INFINITY, 0.0});
        }) == "drive_wall.velocity[0] = inf");
  CHECK(field_of([&] { simulation.wall_displacement(3); }) == "wall_displacement.wall = 3");
  CHECK(field_of([&] { simulation.wall_velocity(1); }) == "wall_velocity.wall = 1");
  CHECK(field_of([&] { simulation.set_wall_motion(2, {}); }) == "set_wall_motion.wall = 2");
  mps::PrescribedMotion<2> backwards;
  backwards.time = {0.1, 0.05};
  backwards.displacement = {{0.0, 0.0}, {0.01, 0.0}};
  backwards.velocity = {{0.0, 0.0}, {0.0, 0.0}};
  CHECK(field_of([&] { simulation.set_wall_motion(0, backwards); }) ==
        "set_wall_motion.motion.time[1] = 0.050000000000000003");
  mps::PrescribedMotion<2> ragged = backwards;
  ragged.time = {0.0, 0.1};
  ragged.velocity.pop_back();
  CHECK(field_of([&] { simulation.set_wall_motion(0, ragged); }) ==
        "set_wall_motion.motion.displacement = 2 rows");
  // A scene without moving walls has none to move.
  mps::Simulation<2> dam_break(small_dam_break(), single_thread());
  CHECK(dam_break.moving_wall_count() == 0);
  CHECK(field_of([&] { dam_break.drive_wall(0, {0.1, 0.0}); }) == "drive_wall.wall = 0");
  // Nothing moved after the refusals.
  CHECK(simulation.wall_displacement(0)[0] == 0.0);
  CHECK(simulation.wall_velocity(0)[0] == 0.0);
}
