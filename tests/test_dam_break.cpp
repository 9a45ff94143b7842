/// @brief Whole-method runs of the collapse of a water column (seed section 5.1; Koshizuka & Oka
/// 1996): the semi-implicit step eqs. (9)-(13) on the dam-break scene, in 2D and 3D, and the
/// surge front against Martin & Moyce (1952).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "mps/mps.hpp"
#include "neighbors/cell_list.hpp"
#include "neighbors/neighbor_list.hpp"
#include "operators/lattice_constants.hpp"
#include "scheme/stages.hpp"
#include "scheme/step_context.hpp"
#include "storage/particle_store.hpp"
#include "support/reference_data.hpp"

namespace {

constexpr double gravity = 9.81;

template <int Dim>
mps::Scene<Dim> dam_break(double resolution) {
  mps::DamBreakParameters parameters;
  parameters.resolution = resolution;
  return mps::dam_break_scene<Dim>(parameters);
}

template <int Dim>
mps::FrontProbeOptions probe_options(const mps::Scene<Dim>& scene) {
  mps::FrontProbeOptions where;
  where.l0 = scene.l0;
  where.floor = scene.tank.lo[Dim - 1];
  where.wall = scene.tank.lo[0];
  return where;
}

/// Number of fluid particles that are non-finite or outside the tank interior box (widened by
/// half a spacing; the top is open: no upper bound on the last axis).
template <int Dim>
std::size_t escaped_or_non_finite(const mps::ParticleView<Dim>& view,
                                  const mps::Scene<Dim>& scene) {
  const double slack = 0.5 * scene.l0;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.kind[i] != mps::ParticleKind::fluid)
      continue;
    bool ok = std::isfinite(view.pressure[i]);
    for (int d = 0; d < Dim; ++d) {
      const double p = view.position[d][i];
      ok = ok && std::isfinite(p) && std::isfinite(view.velocity[d][i]) &&
           p >= scene.tank.lo[d] - slack;
      if (d != Dim - 1)
        ok = ok && p <= scene.tank.hi[d] + slack;
    }
    if (!ok)
      ++bad;
  }
  return bad;
}

/// Every column of two particle views, compared bit for bit (same storage order expected).
template <int Dim>
bool same_bits(const mps::ParticleView<Dim>& a, const mps::ParticleView<Dim>& b) {
  if (a.size() != b.size())
    return false;
  auto same = [](auto x, auto y) {
    return x.size() == y.size() &&
           (x.empty() || std::memcmp(x.data(), y.data(), x.size_bytes()) == 0);
  };
  bool ok = same(a.pressure, b.pressure) && same(a.number_density, b.number_density) &&
            same(a.kind, b.kind) && same(a.condition, b.condition) && same(a.id, b.id);
  for (int d = 0; d < Dim; ++d)
    ok = ok && same(a.position[d], b.position[d]) && same(a.velocity[d], b.velocity[d]);
  return ok;
}

}  // namespace

TEST_CASE("2D dam break, L/10, 0.5 s: stable, contained, mass conserved, front advancing",
          "[unit][dam_break]") {
  const auto scene = dam_break<2>(10);
  mps::Simulation<2> simulation(scene);
  const mps::ParticleCounts initial = simulation.counts();
  REQUIRE(initial.fluid == 10 * 20);
  const auto where = probe_options(scene);
  const double L = scene.fluid_blocks.at(0).hi[0] - scene.fluid_blocks.at(0).lo[0];
  const double far_wall = scene.tank.hi[0] - scene.tank.lo[0];

  double front = mps::surge_front(simulation.particles(), where);
  CHECK(front == Approx(L).epsilon(1e-12));  // the column at rest: L from the wall
  double next_sample = 0.02;
  std::size_t steps = 0, unconverged = 0, escaped = 0, samples = 0, retreats = 0;
  bool reached_far_wall = false;
  double worst_residual = 0;
  simulation.advance_to(0.5, [&](const mps::StepReport& report) {
    ++steps;
    if (!report.solver.converged)
      ++unconverged;
    worst_residual = std::max(worst_residual, report.solver.relative_residual);
    const auto view = simulation.particles();
    escaped += escaped_or_non_finite(view, scene);
    if (report.time >= next_sample) {
      next_sample += 0.02;
      ++samples;
      const double now = mps::surge_front(view, where);
      // Until the front reaches the far wall it never moves back by more than half a spacing.
      if (!reached_far_wall && now < front - 0.5 * scene.l0) {
        ++retreats;
        UNSCOPED_INFO("front retreated at t = " << report.time << ": " << front << " -> " << now);
      }
      front = std::max(front, now);
      if (front >= far_wall - 1.5 * scene.l0)
        reached_far_wall = true;
    }
  });
  INFO(steps << " steps, worst relative residual " << worst_residual);
  CHECK(simulation.time() >= 0.5);
  CHECK(samples >= 24);
  CHECK(unconverged == 0);
  CHECK(escaped == 0);
  CHECK(retreats == 0);
  // 0.5 s is T = 0.5 sqrt(2 g / L) = 5.8: Martin & Moyce's front reaches Z = 4 (the far wall)
  // by T = 3.3.
  CHECK(reached_far_wall);
  const mps::ParticleCounts final_counts = simulation.counts();
  CHECK(final_counts.fluid == initial.fluid);
  CHECK(final_counts.wall == initial.wall);
  CHECK(final_counts.dummy == initial.dummy);
}

TEST_CASE("3D dam break, L/6, a few steps: finite, counts conserved", "[unit][dam_break]") {
  const auto scene = dam_break<3>(6);
  mps::Simulation<3> simulation(scene);
  const mps::ParticleCounts initial = simulation.counts();
  REQUIRE(initial.fluid == 6 * 12 * 6);
  std::size_t unconverged = 0;
  for (int step = 0; step < 8; ++step) {
    const mps::StepReport report = simulation.step();
    CHECK(report.step == static_cast<std::size_t>(step + 1));
    CHECK(report.dt > 0);
    CHECK(report.pressure_unknowns > 0);
    if (!report.solver.converged)
      ++unconverged;
  }
  CHECK(unconverged == 0);
  CHECK(escaped_or_non_finite(simulation.particles(), scene) == 0);
  const mps::ParticleCounts final_counts = simulation.counts();
  CHECK(final_counts.fluid == initial.fluid);
  CHECK(final_counts.wall == initial.wall);
  CHECK(final_counts.dummy == initial.dummy);
  // Gravity has started the column moving downwards.
  double mean_vertical_velocity = 0;
  const auto view = simulation.particles();
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.kind[i] == mps::ParticleKind::fluid)
      mean_vertical_velocity += view.velocity[2][i];
  }
  CHECK(mean_vertical_velocity / static_cast<double>(initial.fluid) < 0);
}

TEST_CASE("dam break gives the same bits on 1 and 2 threads", "[unit][dam_break][parallel]") {
  // Resolution 10 is the coarse case; at resolution 30 the particle count (about 2700) exceeds
  // parallel::serial_threshold (2048), so that the loops really run on two threads.
  for (const double resolution : {10.0, 30.0}) {
    INFO("resolution " << resolution);
    const auto scene = dam_break<2>(resolution);
    mps::Options one_thread, two_threads;
    one_thread.threads = 1;
    two_threads.threads = 2;
    mps::Simulation<2> a(scene, one_thread), b(scene, two_threads);
    bool identical = true;
    for (int step = 0; step < 50; ++step) {
      const mps::StepReport ra = a.step(), rb = b.step();
      identical = identical && ra.dt == rb.dt && ra.solver.iterations == rb.solver.iterations &&
                  ra.solver.relative_residual == rb.solver.relative_residual &&
                  ra.collisions == rb.collisions;
    }
    CHECK(identical);
    CHECK(a.time() == b.time());
    CHECK(same_bits(a.particles(), b.particles()));
  }
}

TEST_CASE("Verlet lists: rebuilt only past half the skin, the same flow as lists rebuilt always",
          "[unit][dam_break][neighbors]") {
  // With skin 0 every stage that follows a move rebuilds the lists (at the start of a step, at
  // r*, after the collision); with the default skin they are reused while 2 max |x - x_build| <=
  // skin l0 (Verlet 1967), so the stages visit the same pairs and the flow may differ only by
  // the order of the sums (rounding). A list kept too long would miss pairs and move particles
  // by far more than that. Both solves stop at a relative residual of 1e-8: a solve that ends
  // an iteration earlier in one run than in the other (its residual rounded to the other side
  // of the tolerance) then moves the flow by less than the bound below, as rounding does.
  const auto scene = dam_break<2>(20);
  mps::Options always, reuse;
  always.solver.tolerance = reuse.solver.tolerance = 1e-8;
  always.neighbor_skin = 0;
  REQUIRE(reuse.neighbor_skin > 0);
  mps::Simulation<2> a(scene, always), b(scene, reuse);
  std::size_t builds_always = 0, builds_reuse = 0;
  const int steps = 80;
  for (int step = 0; step < steps; ++step) {
    builds_always += a.step().neighbor_builds;
    builds_reuse += b.step().neighbor_builds;
  }
  INFO("builds: " << builds_always << " always, " << builds_reuse << " with skin "
                  << reuse.neighbor_skin);
  CHECK(builds_always >= std::size_t(2 * steps));
  CHECK(builds_reuse < std::size_t(steps));
  // The CFL step follows the largest speed, so the clocks may differ by rounding too.
  INFO("clocks differ by " << std::abs(a.time() - b.time()) << " s");
  CHECK(std::abs(a.time() - b.time()) <= 1e-9 * a.time());
  const auto pa = a.particles(), pb = b.particles();
  REQUIRE(pa.size() == pb.size());
  double worst = 0;
  // Storage order differs (re-sorts follow builds): match particles by id.
  std::vector<std::size_t> where(pb.size());
  for (std::size_t i = 0; i < pb.size(); ++i)
    where[pb.id[i]] = i;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const std::size_t j = where[pa.id[i]];
    for (int d = 0; d < 2; ++d)
      worst = std::max(worst, std::abs(pa.position[d][i] - pb.position[d][j]));
  }
  INFO("largest position difference " << worst << " m (l0 = " << scene.l0 << " m)");
  CHECK(worst <= 1e-9);
}

TEST_CASE("collision step: approaching pairs keep momentum, rebound with e, counted once",
          "[unit][scheme]") {
  // Two fluid particles 0.3 l0 apart (closer than collision_distance = 0.5 l0) closing in, a
  // third far away and a fourth (wall) 0.4 l0 from a fifth fluid particle moving towards it.
  const double l0 = 0.01, dt = 1e-4;
  mps::ParticleStore<2> store;
  store.append({0.0, 0.0}, mps::ParticleKind::fluid);
  store.append({0.3 * l0, 0.0}, mps::ParticleKind::fluid);
  store.append({0.1, 0.1}, mps::ParticleKind::fluid);
  store.append({0.2, 0.0}, mps::ParticleKind::wall);
  store.append({0.2 - 0.4 * l0, 0.0}, mps::ParticleKind::fluid);
  store.velocity(0)[0] = 1.0;
  store.velocity(0)[1] = -0.5;
  store.velocity(1)[1] = 0.25;  // transverse motion must not change
  store.velocity(0)[4] = 2.0;   // towards the wall at x = 0.2
  const auto before = [&] {
    std::vector<double> v;
    for (std::size_t i = 0; i < store.size(); ++i)
      v.push_back(store.velocity(0)[i]);
    return v;
  }();
  mps::Options options;
  const mps::Material water;
  const mps::Vec<2> gravity{0, -9.81};
  const auto constants = mps::lattice_constants<2>(l0, 2.1 * l0, 3.1 * l0);
  mps::PositionColumns<2> x{std::as_const(store).position(0), std::as_const(store).position(1)};
  mps::CellList<2> cells;
  cells.build(x, mps::CellGrid<2>::covering({-0.05, -0.05}, {0.25, 0.15}, 3.3 * l0));
  mps::NeighborList<2> neighbors;
  neighbors.build(cells, x, 3.3 * l0, [](std::size_t) { return true; });
  mps::StepWorkspace workspace;
  const mps::StepContext<2> context{store,   neighbors, options, water,
                                    gravity, constants, l0,      workspace};
  const mps::CollisionResult result = mps::collide(context, dt);

  const double e = options.restitution;
  // Pair (0, 1): equal masses, relative normal velocity -1 -> +e (they separate), momentum kept.
  CHECK(store.velocity(0)[0] + store.velocity(0)[1] == Approx(before[0] + before[1]));
  CHECK(store.velocity(0)[1] - store.velocity(0)[0] == Approx(e * (before[0] - before[1])));
  CHECK(store.velocity(1)[0] == Approx(0.0).margin(1e-15));
  CHECK(store.velocity(1)[1] == Approx(0.25));
  // Particle 2 is alone; the wall keeps its zero velocity; particle 4 rebounds off the wall
  // (which counts as a partner of velocity 0) with half the exchange of two fluid particles.
  CHECK(store.velocity(0)[2] == 0.0);
  CHECK(store.velocity(0)[3] == 0.0);
  CHECK(store.velocity(0)[4] == Approx(2.0 - (1 + e) * 0.5 * 2.0));
  // Positions follow the velocity change over dt.
  CHECK(store.position(0)[0] ==
        Approx(0.0 + (store.velocity(0)[0] - before[0]) * dt).margin(1e-18));
  CHECK(result.max_displacement == Approx((1 + e) * 0.5 * 2.0 * dt));
  // Two colliding pairs: (0, 1) and (4, wall). StepReport::collisions documents "particle pairs
  // corrected by the collision step".
  CHECK(result.pairs == 2);
}

TEST_CASE("pressure correction eq. (12) stays finite with two coincident particles",
          "[unit][scheme]") {
  // A 9 x 9 block of fluid on the lattice with a linear pressure field, plus one extra fluid
  // particle placed exactly on the centre one. w(0) = 0 (eq. (3)) makes the coincident particle
  // invisible to eqs. (4) and (7); the gradient eq. (6) must not turn it into 0/0 either.
  const double l0 = 0.01, dt = 1e-4;
  mps::ParticleStore<2> store;
  for (int j = 0; j < 9; ++j) {
    for (int i = 0; i < 9; ++i)
      store.append({i * l0, j * l0}, mps::ParticleKind::fluid);
  }
  const std::size_t centre = 4 * 9 + 4;
  store.append(store.position_of(centre), mps::ParticleKind::fluid);
  for (std::size_t i = 0; i < store.size(); ++i)
    store.pressure()[i] = 1000.0 + 5e4 * store.position(0)[i];
  mps::Options options;
  const mps::Material water;
  const mps::Vec<2> gravity{0, -9.81};
  const auto constants = mps::lattice_constants<2>(l0, 2.1 * l0, 3.1 * l0);
  mps::PositionColumns<2> x{std::as_const(store).position(0), std::as_const(store).position(1)};
  mps::CellList<2> cells;
  cells.build(x, mps::CellGrid<2>::covering({0.0, 0.0}, {0.08, 0.08}, 3.3 * l0));
  mps::NeighborList<2> neighbors;
  neighbors.build(cells, x, 3.3 * l0, [](std::size_t) { return true; });
  mps::StepWorkspace workspace;
  const mps::StepContext<2> context{store,   neighbors, options, water,
                                    gravity, constants, l0,      workspace};
  mps::correct_with_pressure_gradient(context, dt, nullptr);
  std::size_t non_finite = 0;
  for (std::size_t i = 0; i < store.size(); ++i) {
    for (int d = 0; d < 2; ++d) {
      if (!std::isfinite(store.velocity(d)[i]) || !std::isfinite(store.position(d)[i]))
        ++non_finite;
    }
  }
  CHECK(non_finite == 0);
  // Where the coincident pair is ignored the centre particle sees the exact gradient of the
  // linear field (full lattice support): du = -dt / rho * 5e4 along x.
  CHECK(store.velocity(0)[centre] == Approx(-dt / water.density * 5e4).epsilon(1e-8));
  CHECK(store.velocity(1)[centre] == Approx(0.0).margin(1e-12));
}

TEST_CASE("a step that turns the state non-finite throws and keeps the last good state",
          "[unit][dam_break]") {
  // Simulation::step: "Throws SimulationError if the state turns non-finite; the particles then
  // keep the last good state." A fixed 1 s step under a gravity of -1.7e308 m/s^2 overflows the
  // velocities within two steps.
  auto scene = dam_break<2>(6);
  scene.gravity[1] = -1.7e308;
  mps::Options options;
  options.time_step.cfl = 0;
  options.time_step.dt_max = 1.0;
  mps::Simulation<2> simulation(scene, options);
  bool thrown = false;
  for (int attempt = 0; attempt < 5 && !thrown; ++attempt) {
    // A deep copy of the state before the step.
    const auto view = simulation.particles();
    std::vector<std::vector<double>> saved;
    for (int d = 0; d < 2; ++d) {
      saved.emplace_back(view.position[d].begin(), view.position[d].end());
      saved.emplace_back(view.velocity[d].begin(), view.velocity[d].end());
    }
    const std::vector<std::uint32_t> saved_id(view.id.begin(), view.id.end());
    const double time_before = simulation.time();
    const std::size_t steps_before = simulation.step_count();
    try {
      simulation.step();
    } catch (const mps::SimulationError& error) {
      thrown = true;
      INFO(error.what());
      const auto after = simulation.particles();
      bool same = std::equal(saved_id.begin(), saved_id.end(), after.id.begin(), after.id.end());
      for (int d = 0; d < 2; ++d) {
        same = same && std::equal(saved[2 * d].begin(), saved[2 * d].end(),
                                  after.position[d].begin(), after.position[d].end());
        same = same && std::equal(saved[2 * d + 1].begin(), saved[2 * d + 1].end(),
                                  after.velocity[d].begin(), after.velocity[d].end());
      }
      CHECK(same);
      CHECK(simulation.time() == time_before);
      CHECK(simulation.step_count() == steps_before);
      // The stability guard names the check that caught it: the extreme gravity throws the
      // fluid out of the domain (or overflows it) within the step, whatever dt it retries with.
      CHECK((error.check() == "non_finite" || error.check() == "domain"));
      CHECK(std::string(error.what()).find("check '" + error.check() + "'") != std::string::npos);
    }
  }
  CHECK(thrown);
}

TEST_CASE("2D dam break surge front against Martin & Moyce (1952), L/20",
          "[validation][dam_break]") {
  // Martin & Moyce's column of width a = L and height 2L (n^2 = 2): front Z = x / L against
  // T = t sqrt(2 g / L). L = 0.146 m as in Koshizuka & Oka (1996).
  const auto reference = mps::testing::read_reference(
      std::string(MPS_REFERENCE_DIR) + "/martin_moyce_1952_n2_2.csv", "front");
  REQUIRE(reference.size() >= 10);
  const auto scene = dam_break<2>(20);
  const double L = scene.fluid_blocks.at(0).hi[0] - scene.fluid_blocks.at(0).lo[0];
  REQUIRE(L == Approx(0.146));
  const double time_scale = std::sqrt(2 * gravity / L);  // T = t * time_scale
  const auto where = probe_options(scene);
  mps::Simulation<2> simulation(scene);
  std::vector<std::pair<double, double>> simulated = {
      {0.0, mps::surge_front(simulation.particles(), where) / L}};
  std::size_t unconverged = 0;
  simulation.advance_to(2.6 / time_scale, [&](const mps::StepReport& report) {
    if (!report.solver.converged)
      ++unconverged;
    simulated.emplace_back(report.time * time_scale,
                           mps::surge_front(simulation.particles(), where) / L);
  });
  CHECK(unconverged == 0);

  // The experiment's gate took time to lift, so its surge lags a simulation whose column is
  // released instantly at t = 0: published comparisons shift the simulated T by +0.175 (see the
  // csv header). The simulated curve is therefore read at T_sim = T - 0.175.
  constexpr double gate_shift = 0.175;
  for (const double T : {1.0, 1.5, 2.0, 2.5}) {
    const double measured = mps::testing::interpolate(reference, T);
    const double shifted = mps::testing::interpolate(simulated, T - gate_shift);
    const double unshifted = mps::testing::interpolate(simulated, T);
    const double error = std::abs(shifted - measured) / measured;
    const double unshifted_error = std::abs(unshifted - measured) / measured;
    // Logged, not asserted: the figure without the gate shift.
    std::cout << "Martin & Moyce front at T = " << T << ": measured Z = " << measured
              << ", simulated Z(T - " << gate_shift << ") = " << shifted << " (error "
              << 100 * error << " %), unshifted Z(T) = " << unshifted << " (error "
              << 100 * unshifted_error << " %)\n";
    INFO("T = " << T << ": measured " << measured << ", simulated (shifted) " << shifted
                << ", unshifted " << unshifted << " (unshifted error " << 100 * unshifted_error
                << " %)");
    CHECK(error <= 0.15);
  }
}
