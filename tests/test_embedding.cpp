/// @brief The embedding API (issue 7): advancing by a step, to a time or for a wall-clock
/// budget, progress and cancellation, observers, scene changes while running (gravity,
/// emitter, sink), and two simulations side by side on different threads.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <set>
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
