/// @brief The stability guard (GuardOptions): a step that violates the CFL bound or whose
/// pressure solve fails is discarded; the guard retries it with half the dt, or stops with a
/// SimulationError that names the check, the particle and the time, keeping the last good state.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "mps/mps.hpp"
#include "simulation_impl.hpp"

namespace {

/// The coarse dam break with a fixed step far above the CFL bound: after a few steps the
/// falling water moves more than one spacing per step.
mps::Options oversized_steps(mps::GuardPolicy policy) {
  mps::Options options;
  options.time_step.cfl = 0;
  options.time_step.dt_max = 0.02;
  options.guard.policy = policy;
  return options;
}

mps::Scene<2> coarse_dam_break() {
  mps::DamBreakParameters parameters;
  parameters.resolution = 10;
  return mps::dam_break_scene<2>(parameters);
}

}  // namespace

TEST_CASE("guard, stop policy: a CFL violation throws, names the check and keeps the state",
          "[unit][guard]") {
  mps::Simulation<2> simulation(coarse_dam_break(), oversized_steps(mps::GuardPolicy::stop));
  bool thrown = false;
  for (int step = 0; step < 50 && !thrown; ++step) {
    const std::vector<double> y_before(simulation.particles().position[1].begin(),
                                       simulation.particles().position[1].end());
    const double time_before = simulation.time();
    try {
      simulation.step();
    } catch (const mps::SimulationError& error) {
      thrown = true;
      INFO(error.what());
      CHECK(error.check() == "cfl");
      CHECK(error.particle_id() >= 0);
      CHECK(error.time() == time_before);
      CHECK(simulation.time() == time_before);
      const auto y_after = simulation.particles().position[1];
      CHECK(std::equal(y_before.begin(), y_before.end(), y_after.begin(), y_after.end()));
    }
  }
  CHECK(thrown);
}

TEST_CASE("guard, retry policy: halving dt gets past the same CFL violation", "[unit][guard]") {
  // Fixed steps of about 0.02 s, far above the CFL step; six halvings reach below it. With
  // the default max_courant of 1 l0 per step, accepted steps could still carry a particle into
  // a wall layer, and a later domain check then fails whatever the dt (it did for some of these
  // dt_max, by chance): half a spacing per accepted step and an end before the surge hits the
  // far wall (T = 2.9, t = 0.25 s) keep this test about the retry, not about wall impacts
  // (tests/test_long_run.cpp).
  const double dt_max = GENERATE(0.019, 0.02, 0.0201, 0.021);
  auto options = oversized_steps(mps::GuardPolicy::retry_half_dt);
  options.time_step.dt_max = dt_max;
  options.guard.max_retries = 6;
  options.guard.max_courant = 0.5;  // accepted steps move at most half a spacing
  mps::Simulation<2> simulation(coarse_dam_break(), options);
  int retried_steps = 0;
  bool guard_limited = false;
  simulation.advance_to(0.2, [&](const mps::StepReport& report) {
    retried_steps += report.retries > 0;
    guard_limited = guard_limited || report.dt_limit == mps::TimeStepLimit::guard;
  });
  CHECK(retried_steps > 0);
  CHECK(guard_limited);
  CHECK(simulation.time() >= 0.2 - 1e-9);
  CHECK(simulation.counts().fluid == 200);
}

TEST_CASE("guard: a pressure solve that does not converge stops the run when checked",
          "[unit][guard]") {
  mps::Options options;
  options.solver.max_iterations = 1;
  options.solver.preconditioner = mps::PreconditionerKind::jacobi;
  options.guard.policy = mps::GuardPolicy::stop;
  mps::Simulation<2> simulation(coarse_dam_break(), options);
  try {
    simulation.step();
    FAIL("a one-iteration PCG cannot reach 1e-8 here");
  } catch (const mps::SimulationError& error) {
    CHECK(error.check() == "solver");
    CHECK(simulation.step_count() == 0);
  }
  options.guard.check_solver = false;  // then the run goes on and reports it
  mps::Simulation<2> unchecked(coarse_dam_break(), options);
  const auto report = unchecked.step();
  CHECK_FALSE(report.solver.converged);
  CHECK(unchecked.step_count() == 1);
}

TEST_CASE("guard: splash that flies over a wall is removed and counted, not an error",
          "[unit][guard]") {
  // The top-right fluid particle of the coarse column thrown up and to the right (3, 5) m/s:
  // ballistic, it is above the right wall (3L = 0.44 m high) at about 0.9 m when it reaches it
  // (t = 0.15 s) and leaves the domain sideways above it.
  mps::Simulation<2> simulation(coarse_dam_break());
  auto& particles = mps::SimulationAccess::particles(simulation);
  std::size_t top = 0;
  double best = -1e9;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double score = particles.position(1)[i] + particles.position(0)[i];
    if (particles.kind()[i] == mps::ParticleKind::fluid && score > best) {
      best = score;
      top = i;
    }
  }
  const std::uint32_t thrown_id = particles.id()[top];
  particles.velocity(0)[top] = 3.0;
  particles.velocity(1)[top] = 5.0;
  const std::size_t fluid = simulation.counts().fluid;
  std::size_t escaped = 0;
  simulation.advance_to(
      0.4, [&](const mps::StepReport& report) { escaped += report.escaped_particles; });
  CHECK(escaped == 1);
  CHECK(simulation.counts().fluid == fluid - 1);
  const auto ids = simulation.particles().id;
  CHECK(std::find(ids.begin(), ids.end(), thrown_id) == ids.end());
}

TEST_CASE("guard: a particle below the floor is a domain failure", "[unit][guard]") {
  mps::Options options;
  options.guard.policy = mps::GuardPolicy::stop;
  mps::Simulation<2> simulation(coarse_dam_break(), options);
  auto& particles = mps::SimulationAccess::particles(simulation);
  std::size_t fluid_index = 0;
  while (particles.kind()[fluid_index] != mps::ParticleKind::fluid)
    ++fluid_index;
  particles.position(1)[fluid_index] = -1.0;  // far below the floor's wall layers
  try {
    simulation.step();
    FAIL("expected a domain failure");
  } catch (const mps::SimulationError& error) {
    CHECK(error.check() == "domain");
    CHECK(error.particle_id() == particles.id()[fluid_index]);
  }
}
