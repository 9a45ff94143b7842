/// @brief The stability guard (GuardOptions): a step that violates the CFL bound or whose
/// pressure solve fails is discarded; the guard retries it with half the dt, or stops with a
/// SimulationError that names the check, the particle and the time, keeping the last good state.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "mps/mps.hpp"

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
