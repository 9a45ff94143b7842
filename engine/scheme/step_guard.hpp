/// @brief The stability guard after a step (GuardOptions): the checks a step must pass (finite
/// state, fluid inside the domain, CFL, converged solver), the dt of a retry, and the fluid that
/// splashed over a wall's top (lost to the scene, not an instability).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mps/error.hpp"
#include "mps/options.hpp"
#include "mps/report.hpp"
#include "mps/scene.hpp"
#include "scene/scene_domain.hpp"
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
  /// Storage indices of the fluid that escaped over a wall's top, found by the last check.
  std::span<const std::uint32_t> escaped() const noexcept { return escaped_; }
  /// Fluid above the walls' top is marked (over_wall_top); back inside the tank below it,
  /// unmarked.
  void mark_over_wall_top(ParticleStore<Dim>& particles) const;
  /// The dt of the next attempt after `retries` retries of a failed one at dt: half of it with
  /// GuardPolicy::retry_half_dt while retries remain, else none.
  std::optional<Real> retry_dt(Real dt, int retries) const;
  /// The error that stops the run at a failure no retry is left for.
  static SimulationError error(const StepFailure& failure, std::size_t step, double time, Real dt,
                               int retries);

 private:
  Box<Dim> tank_;
  Vec<Dim> domain_lo_, domain_hi_;  // fluid beyond this box has left the domain
  Real l0_;
  GuardOptions guard_;
  std::vector<std::uint32_t> escaped_;
};

extern template class StepGuard<2>;
extern template class StepGuard<3>;

}  // namespace mps
