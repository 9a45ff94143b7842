/// @brief StepGuard: the checks after a step, the retry at half the dt, splash over the walls.
#include "scheme/step_guard.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "parallel/parallel.hpp"

namespace mps {

template <int Dim>
StepGuard<Dim>::StepGuard(const Scene<Dim>& scene, const SceneDomain<Dim>& domain,
                          const GuardOptions& guard)
    : tank_(scene.tank),
      domain_lo_(domain.lo),
      domain_hi_(domain.hi),
      l0_(scene.l0),
      guard_(guard) {}

template <int Dim>
std::optional<StepFailure> StepGuard<Dim>::check(const ParticleStore<Dim>& particles,
                                                 const SolverReport& solver, Real dt) {
  escaped_.clear();
  const auto kind = particles.kind();
  const auto id = particles.id();
  constexpr int up = Dim - 1;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (kind[i] != ParticleKind::fluid)
      continue;
    bool inside = true;
    for (int d = 0; d < Dim; ++d) {
      const Real x = particles.position(d)[i];
      if (!std::isfinite(x) || !std::isfinite(particles.velocity(d)[i]) ||
          !std::isfinite(particles.pressure()[i])) {
        return StepFailure{"non_finite", id[i], "non-finite position, velocity or pressure"};
      }
      // The tank's top is open: splash above it is in free flight (the cell grid clamps it
      // into its top cells, still exact), so only the sides and the floor bound the domain.
      const bool above_open_top = d == up && x > domain_hi_[d];
      inside = inside && x >= domain_lo_[d] && (x <= domain_hi_[d] || above_open_top);
    }
    if (!inside) {
      // Beyond a side, and above the walls' top now or since it last was inside the tank:
      // it went over a wall, not through it.
      if (particles.position(up)[i] > tank_.hi[up] || particles.over_wall_top()[i]) {
        escaped_.push_back(static_cast<std::uint32_t>(i));
        continue;
      }
      return StepFailure{"domain", id[i], "left the domain through a side or the floor"};
    }
  }
  // CFL: the fastest fluid particle after the step may move at most max_courant l0 per dt.
  long long fastest = -1;
  Real speed = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (kind[i] != ParticleKind::fluid)
      continue;
    Real s2 = 0;
    for (int d = 0; d < Dim; ++d)
      s2 += particles.velocity(d)[i] * particles.velocity(d)[i];
    if (std::sqrt(s2) > speed) {
      speed = std::sqrt(s2);
      fastest = id[i];
    }
  }
  if (speed * dt > guard_.max_courant * l0_) {
    std::ostringstream out;
    out << "CFL violated: speed " << speed << " m/s moves " << speed * dt / l0_
        << " l0 in one step (limit " << guard_.max_courant << ")";
    return StepFailure{"cfl", fastest, out.str()};
  }
  if (guard_.check_solver && !solver.converged) {
    std::ostringstream out;
    out << "pressure solve did not converge (" << solver.iterations
        << " iterations, relative residual " << solver.relative_residual << ")";
    return StepFailure{"solver", -1, out.str()};
  }
  return std::nullopt;
}

template <int Dim>
void StepGuard<Dim>::mark_over_wall_top(ParticleStore<Dim>& particles) const {
  constexpr int up = Dim - 1;
  const auto kind = std::as_const(particles).kind();
  auto mark = particles.over_wall_top();
  parallel::for_each_index(particles.size(), [&](std::size_t i) {
    if (kind[i] != ParticleKind::fluid)
      return;
    const Real height = std::as_const(particles).position(up)[i];
    bool inside_tank = height <= tank_.hi[up];
    for (int d = 0; d < up; ++d) {
      const Real x = std::as_const(particles).position(d)[i];
      inside_tank = inside_tank && x >= tank_.lo[d] && x <= tank_.hi[d];
    }
    if (height > tank_.hi[up])
      mark[i] = 1;
    else if (inside_tank)
      mark[i] = 0;
  });
}

template <int Dim>
std::optional<Real> StepGuard<Dim>::retry_dt(Real dt, int retries) const {
  if (guard_.policy == GuardPolicy::retry_half_dt && retries < guard_.max_retries)
    return dt / 2;
  return std::nullopt;
}

template <int Dim>
SimulationError StepGuard<Dim>::error(const StepFailure& failure, std::size_t step, double time,
                                      Real dt, int retries) {
  std::ostringstream out;
  out << "step " << step << " at t = " << time << " s, dt = " << dt << " s: check '"
      << failure.check << "' failed";
  if (failure.particle_id >= 0)
    out << " at fluid particle id " << failure.particle_id;
  out << ": " << failure.what << " (after " << retries << " retries); the last good state is kept";
  return SimulationError(out.str(), failure.check, failure.particle_id, time);
}

template class StepGuard<2>;
template class StepGuard<3>;

}  // namespace mps
