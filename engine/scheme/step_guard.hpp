/// @brief The stability guard of a step (GuardOptions): the checks an attempt must pass (finite
/// state, fluid inside the domain, CFL, converged solver), the retries at half the dt, and the
/// fluid that splashed over a wall's top (lost to the scene, not an instability).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mps/error.hpp"
#include "mps/options.hpp"
#include "mps/report.hpp"
#include "mps/scene.hpp"
#include "scene/scene_domain.hpp"
#include "scheme/stage_timer.hpp"
#include "storage/particle_store.hpp"

namespace mps {

/// A failed check of the guard: which, at which fluid particle id (-1: none), and why.
struct StepFailure {
  std::string check;
  long long particle_id = -1;
  std::string what;
};

template <int Dim>
class StepGuard {
 public:
  StepGuard(const Scene<Dim>& scene, const SceneDomain<Dim>& domain, const GuardOptions& guard);

  /// The first failed check after a step of length dt; none if all pass. Notes the fluid that
  /// flew out of the domain sideways above the tank's walls (escaped()).
  std::optional<StepFailure> check(const ParticleStore<Dim>& particles, const SolverReport& solver,
                                   Real dt);
  /// One step: attempt(report, dt_cap) until the checks pass. A failed attempt is undone by
  /// discard() and retried at half its dt (GuardPolicy::retry_half_dt, max_retries), else the
  /// run stops with SimulationError; `step` and `time` name it. The checks' seconds go to
  /// report.seconds.checks, from `timer`'s laps.
  template <class Attempt, class Discard>
  StepReport run(const ParticleStore<Dim>& particles, StageTimer& timer, std::size_t step,
                 double time, const Attempt& attempt, const Discard& discard) {
    return run(particles, timer, step, time, attempt, discard,
               [](std::optional<StepFailure> failure) { return failure; });
  }
  /// The same where the verdict on an attempt is agreed beyond this store: agree(this store's
  /// failure) returns the failure that holds for the whole run (a distributed run's ranks
  /// retry or stop together).
  template <class Attempt, class Discard, class Agree>
  StepReport run(const ParticleStore<Dim>& particles, StageTimer& timer, std::size_t step,
                 double time, const Attempt& attempt, const Discard& discard, const Agree& agree) {
    Real dt_cap = std::numeric_limits<Real>::infinity();
    for (int retries = 0;; ++retries) {
      StepReport report;
      report.seconds.checks += timer.lap();
      attempt(report, dt_cap);
      timer.lap();
      const std::optional<StepFailure> failure = agree(check(particles, report.solver, report.dt));
      report.seconds.checks += timer.lap();
      if (!failure) {
        report.retries = retries;
        return report;
      }
      discard();
      const std::optional<Real> retry = retry_dt(report.dt, retries);
      if (!retry)
        throw error(*failure, step, time, report.dt, retries);
      dt_cap = *retry;
    }
  }
  /// Storage indices of the fluid that escaped over a wall's top, found by the last check.
  std::span<const std::uint32_t> escaped() const noexcept { return escaped_; }
  /// Fluid above the walls' top is marked (over_wall_top); back inside the tank below it,
  /// unmarked.
  void mark_over_wall_top(ParticleStore<Dim>& particles) const;

 private:
  /// The dt of the next attempt after `retries` retries of a failed one at dt, or none.
  std::optional<Real> retry_dt(Real dt, int retries) const;
  static SimulationError error(const StepFailure& failure, std::size_t step, double time, Real dt,
                               int retries);

  Box<Dim> tank_;
  Vec<Dim> domain_lo_, domain_hi_;  // fluid beyond this box has left the domain
  Real l0_;
  GuardOptions guard_;
  std::vector<std::uint32_t> escaped_;
};

extern template class StepGuard<2>;
extern template class StepGuard<3>;

}  // namespace mps
