/// @brief The stages of the semi-implicit MPS step, eqs. (9)-(13).
#include "scheme/stages.hpp"

#include <algorithm>
#include <cmath>

#include "operators/particle_operators.hpp"
#include "parallel/parallel.hpp"
#include "solver/pcg.hpp"
#include "solver/pressure_operator.hpp"

namespace mps {
namespace {

bool is_fluid(ParticleKind kind) { return kind == ParticleKind::fluid; }
bool is_dummy(ParticleKind kind) { return kind == ParticleKind::dummy; }

template <int Dim>
Real length(const Vec<Dim>& v) {
  Real s = 0;
  for (int d = 0; d < Dim; ++d) s += v[d] * v[d];
  return std::sqrt(s);
}

}  // namespace

template <int Dim>
TimeStepChoice choose_time_step(const StepContext<Dim>& context) {
  const auto& store = std::as_const(context.particles);
  const auto kind = store.kind();
  TimeStepChoice choice;
  choice.max_speed = parallel::maximum(store.size(), Real(0), [&](std::size_t i) {
    if (!is_fluid(kind[i])) return Real(0);
    Real s = 0;
    for (int d = 0; d < Dim; ++d) s += store.velocity(d)[i] * store.velocity(d)[i];
    return std::sqrt(s);
  });
  const auto& step = context.options.time_step;
  choice.dt = step.dt_max;
  choice.limit = step.cfl > 0 ? TimeStepLimit::maximum : TimeStepLimit::fixed;
  if (step.cfl > 0 && choice.max_speed > 0) {
    const Real dt_cfl = step.cfl * context.l0 / choice.max_speed;
    if (dt_cfl < choice.dt) {
      choice.dt = dt_cfl;
      choice.limit = TimeStepLimit::cfl;
    }
  }
  if (context.fluid.viscosity > 0) {
    const Real dt_viscous = step.viscous_number * context.l0 * context.l0 / context.fluid.viscosity;
    if (dt_viscous < choice.dt) {
      choice.dt = dt_viscous;
      choice.limit = TimeStepLimit::viscous;
    }
  }
  return choice;
}

template <int Dim>
Real explicit_forces_and_move(const StepContext<Dim>& context, Real dt) {
  auto& store = context.particles;
  const auto x = context.positions();
  const auto kind = std::as_const(store).kind();
  const std::size_t n = store.size();
  const Real re = context.re_laplacian();
  const Real nu = context.fluid.viscosity;
  const auto& constants = context.constants;
  // Eq. (9): viscosity from the Laplacian eq. (7) of each velocity component (walls and
  // dummies take part with their own velocity), then gravity.
  std::array<std::vector<Real>, Dim> acceleration;
  for (auto& a : acceleration) a.assign(n, 0);
  parallel::for_each_index(n, [&](std::size_t i) {
    if (!is_fluid(kind[i])) return;
    for (int d = 0; d < Dim; ++d) {
      const Real viscous =
          nu > 0 ? nu * laplacian_at<Dim>(context.neighbors, x, i, std::as_const(store).velocity(d), re,
                                          constants.lambda, constants.n0_laplacian,
                                          [](std::uint32_t) { return true; })
                 : Real(0);
      acceleration[d][i] = viscous + context.gravity[d];
    }
  });
  // Eq. (10): move with the temporary velocity.
  return parallel::maximum(n, Real(0), [&](std::size_t i) {
    if (!is_fluid(kind[i])) return Real(0);
    Vec<Dim> step{};
    for (int d = 0; d < Dim; ++d) {
      store.velocity(d)[i] += dt * acceleration[d][i];
      step[d] = dt * store.velocity(d)[i];
      store.position(d)[i] += step[d];
    }
    return length<Dim>(step);
  });
}

template <int Dim>
CollisionResult collide(const StepContext<Dim>& context, Real dt) {
  auto& store = context.particles;
  const auto x = context.positions();
  const auto kind = std::as_const(store).kind();
  const std::size_t n = store.size();
  const Real distance = context.options.collision_distance * context.l0;
  const Real restitution = context.options.restitution;
  // Read old velocities, write new ones (Jacobi update: the result does not depend on the
  // order in which particles are visited, hence not on threads). Equal masses: every particle
  // carries the same mass, so the exchange is (1 + e) / 2 of the approach velocity.
  std::array<std::vector<Real>, Dim> velocity_after;
  for (int d = 0; d < Dim; ++d) {
    const auto v = std::as_const(store).velocity(d);
    velocity_after[d].assign(v.begin(), v.end());
  }
  std::vector<std::uint32_t> pairs(n, 0);
  parallel::for_each_index(n, [&](std::size_t i) {
    if (!is_fluid(kind[i])) return;
    context.neighbors.for_each_neighbor(x, i, distance, [&](std::uint32_t j, Real r2,
                                                        const Vec<Dim>& delta) {
      if (is_dummy(kind[j]) || r2 <= 0) return;
      Real approach = 0;  // (v_i - v_j) . (r_j - r_i) > 0 when closing in
      for (int d = 0; d < Dim; ++d) {
        approach += (store.velocity(d)[i] - store.velocity(d)[j]) * delta[d];
      }
      if (approach <= 0) return;
      const Real impulse = approach * (1 + restitution) * Real(0.5) / r2;
      for (int d = 0; d < Dim; ++d) velocity_after[d][i] -= impulse * delta[d];
      ++pairs[i];
    });
  });
  CollisionResult result;
  result.max_displacement = parallel::maximum(n, Real(0), [&](std::size_t i) {
    if (!is_fluid(kind[i]) || pairs[i] == 0) return Real(0);
    Vec<Dim> step{};
    for (int d = 0; d < Dim; ++d) {
      step[d] = (velocity_after[d][i] - store.velocity(d)[i]) * dt;
      store.position(d)[i] += step[d];
      store.velocity(d)[i] = velocity_after[d][i];
    }
    return length<Dim>(step);
  });
  for (auto count : pairs) result.pairs += count;
  return result;
}

template <int Dim>
void compute_number_density(const StepContext<Dim>& context) {
  auto& store = context.particles;
  const auto x = context.positions();
  const auto kind = std::as_const(store).kind();
  auto number_density = store.number_density();
  const Real re = context.re_number_density();
  parallel::for_each_index(store.size(), [&](std::size_t i) {
    number_density[i] = is_dummy(kind[i]) ? Real(0)
                                          : number_density_at<Dim>(context.neighbors, x, i, re,
                                                                   [](std::uint32_t) { return true; });
  });
}

template <int Dim>
std::size_t set_pressure_conditions(const StepContext<Dim>& context) {
  auto& store = context.particles;
  const auto kind = std::as_const(store).kind();
  const auto number_density = std::as_const(store).number_density();
  auto condition = store.condition();
  const Real threshold = context.options.beta * context.constants.n0_number_density;
  std::vector<std::uint8_t> surface(store.size(), 0);
  parallel::for_each_index(store.size(), [&](std::size_t i) {
    if (is_dummy(kind[i])) {
      condition[i] = PressureCondition::not_solved;
    } else if (number_density[i] < threshold) {
      condition[i] = PressureCondition::free_surface;
      surface[i] = 1;
    } else {
      condition[i] = PressureCondition::unknown;
    }
  });
  std::size_t count = 0;
  for (auto flag : surface) count += flag;
  return count;
}

template <int Dim>
PressureSolveResult solve_pressure(const StepContext<Dim>& context, Real dt) {
  auto& store = context.particles;
  const auto x = context.positions();
  const auto kind = std::as_const(store).kind();
  const auto condition = std::as_const(store).condition();
  const auto number_density = std::as_const(store).number_density();
  auto pressure = store.pressure();
  const std::size_t n = store.size();
  const Real re = context.re_laplacian();
  const auto& constants = context.constants;
  const Real rho = context.fluid.density;
  const Real coefficient = Real(2 * Dim) / (constants.lambda * constants.n0_laplacian);
  const Real compressibility = context.options.compressibility * rho / (dt * dt);
  const Real n0 = constants.n0_number_density;

  std::vector<std::uint8_t> is_unknown(n);
  std::vector<Real> diagonal(n, 0), source(n, 0), solution(n, 0);
  parallel::for_each_index(n, [&](std::size_t i) {
    is_unknown[i] = condition[i] == PressureCondition::unknown ? 1 : 0;
  });
  parallel::for_each_index(n, [&](std::size_t i) {
    if (!is_unknown[i]) return;
    // Diagonal: every fluid or wall neighbour, unknown or free surface (P = 0 moves nothing to
    // the right-hand side); dummies carry no pressure.
    Real weights = 0;
    context.neighbors.for_each_neighbor(x, i, re, [&](std::uint32_t j, Real r2, const Vec<Dim>&) {
      if (!is_dummy(kind[j])) weights += kernel_weight_squared(r2, re);
    });
    diagonal[i] = coefficient * weights + compressibility;
    // Eq. (13), negated so that A is positive definite, with relaxation gamma.
    source[i] = context.options.relaxation * rho / (dt * dt) * (number_density[i] - n0) / n0;
    solution[i] = context.options.solver.warm_start ? pressure[i] : Real(0);
  });
  const JacobiPreconditioner M(diagonal);
  PressureSolveResult result;
  if (context.options.solver.cache_weights) {
    const CachedPressureOperator<Dim> A(context.neighbors, x, is_unknown, diagonal, re, coefficient);
    result.solver = conjugate_gradient(A, M, std::span<const Real>(source),
                                       std::span<Real>(solution), context.options.solver);
  } else {
    const PressureOperator<Dim, NeighborList<Dim>> A(context.neighbors, x, is_unknown, diagonal, re,
                                                     coefficient);
    result.solver = conjugate_gradient(A, M, std::span<const Real>(source),
                                       std::span<Real>(solution), context.options.solver);
  }
  const bool clamp = context.options.clamp_negative_pressure;
  parallel::for_each_index(n, [&](std::size_t i) {
    pressure[i] = is_unknown[i] ? (clamp ? std::max(solution[i], Real(0)) : solution[i]) : Real(0);
  });
  for (auto flag : is_unknown) result.unknowns += flag;
  return result;
}

template <int Dim>
Real correct_with_pressure_gradient(const StepContext<Dim>& context, Real dt) {
  auto& store = context.particles;
  const auto x = context.positions();
  const auto kind = std::as_const(store).kind();
  const auto pressure = std::as_const(store).pressure();
  const std::size_t n = store.size();
  const Real re = context.re_number_density();
  const Real rho = context.fluid.density;
  std::array<std::vector<Real>, Dim> velocity_change;
  for (auto& dv : velocity_change) dv.assign(n, 0);
  parallel::for_each_index(n, [&](std::size_t i) {
    if (!is_fluid(kind[i])) return;
    const Vec<Dim> gradient =
        gradient_at<Dim>(context.neighbors, x, i, pressure, re, context.constants.n0_number_density,
                         [&](std::uint32_t j) { return !is_dummy(kind[j]); });
    for (int d = 0; d < Dim; ++d) velocity_change[d][i] = -dt / rho * gradient[d];
  });
  return parallel::maximum(n, Real(0), [&](std::size_t i) {
    if (!is_fluid(kind[i])) return Real(0);
    Vec<Dim> step{};
    for (int d = 0; d < Dim; ++d) {
      store.velocity(d)[i] += velocity_change[d][i];
      step[d] = dt * velocity_change[d][i];
      store.position(d)[i] += step[d];
    }
    return length<Dim>(step);
  });
}

#define MPS_INSTANTIATE_STAGES(D)                                                        \
  template TimeStepChoice choose_time_step<D>(const StepContext<D>&);                    \
  template Real explicit_forces_and_move<D>(const StepContext<D>&, Real);                \
  template CollisionResult collide<D>(const StepContext<D>&, Real);                      \
  template void compute_number_density<D>(const StepContext<D>&);                        \
  template std::size_t set_pressure_conditions<D>(const StepContext<D>&);                \
  template PressureSolveResult solve_pressure<D>(const StepContext<D>&, Real);           \
  template Real correct_with_pressure_gradient<D>(const StepContext<D>&, Real);
MPS_INSTANTIATE_STAGES(2)
MPS_INSTANTIATE_STAGES(3)
#undef MPS_INSTANTIATE_STAGES

}  // namespace mps
