/// @brief The explicit stages of the semi-implicit MPS step: time step, eqs. (9)-(10), collision,
/// number density eq. (4).
#include "scheme/stages.hpp"
#include "scheme/stage_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "parallel/parallel.hpp"
#include "simd/interaction_kernels.hpp"

namespace mps {
template <int Dim>
TimeStepChoice choose_time_step(const StepContext<Dim>& context) {
  const auto& store = std::as_const(context.particles);
  const auto kind = store.kind();
  TimeStepChoice choice;
  choice.max_speed = parallel::maximum(store.size(), Real(0), [&](std::size_t i) {
    if (!is_fluid(kind[i]))
      return Real(0);
    Real s = 0;
    for (int d = 0; d < Dim; ++d)
      s += store.velocity(d)[i] * store.velocity(d)[i];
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
  auto& acceleration = context.workspace.per_axis;
  for (int d = 0; d < Dim; ++d)
    acceleration[d].assign(n, 0);
  PositionColumns<Dim> velocity;
  for (int d = 0; d < Dim; ++d)
    velocity[d] = std::as_const(store).velocity(d);
  const Real laplacian_factor = Real(2 * Dim) / (constants.lambda * constants.n0_laplacian);
  parallel::for_each_index(n, [&](std::size_t i) {
    if (!is_fluid(kind[i]))
      return;
    // All components in one pass over the list (simd/interaction_kernels.hpp).
    const auto sum = nu > 0 ? simd::vector_laplacian_sum_row<simd::engine_width, Dim>(
                                  x, velocity, i, context.neighbors.neighbors(i), re)
                            : std::array<Real, Dim>{};
    for (int d = 0; d < Dim; ++d)
      acceleration[d][i] = nu * (laplacian_factor * sum[d]) + context.gravity[d];
    // Distance-field walls: the virtual wall particles at rest, sum_w (0 - u_i) w.
    if (nu > 0 && context.walls) {
      const Vec<Dim> p = context.position(i);
      if (context.walls->near(p)) {
        const Real viscous = context.walls->sums_at(p).viscous;
        for (int d = 0; d < Dim; ++d)
          acceleration[d][i] -= nu * (laplacian_factor * viscous) * velocity[d][i];
      }
    }
  });
  // Eq. (10): move with the temporary velocity.
  return move_particles<Dim>(
      store, [&](std::size_t i) { return is_fluid(kind[i]); },
      [&](std::size_t i, int d) {
        store.velocity(d)[i] += dt * acceleration[d][i];
        return dt * store.velocity(d)[i];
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
  auto& velocity_after = context.workspace.per_axis;
  for (int d = 0; d < Dim; ++d) {
    const auto v = std::as_const(store).velocity(d);
    velocity_after[d].assign(v.begin(), v.end());
  }
  auto& pairs = context.workspace.counts;  // pairs counted once each
  pairs.assign(n, 0);
  auto& corrected = context.workspace.flags;  // particles whose velocity changed
  corrected.assign(n, 0);
  // Particle i closing in on a partner at delta = r_j - r_i (|delta|^2 = r2) at `approach` =
  // (v_i - v_j) . delta: its share of the exchange. Returns whether they were closing in.
  const auto exchange = [&](std::size_t i, Real approach, const Vec<Dim>& delta, Real r2) {
    if (approach <= 0)
      return false;
    const Real impulse = approach * (1 + restitution) * Real(0.5) / r2;
    for (int d = 0; d < Dim; ++d)
      velocity_after[d][i] -= impulse * delta[d];
    corrected[i] = 1;
    return true;
  };
  parallel::for_each_index(n, [&](std::size_t i) {
    if (!is_fluid(kind[i]))
      return;
    context.neighbors.for_each_neighbor(
        x, i, distance, [&](std::uint32_t j, Real r2, const Vec<Dim>& delta) {
          if (is_dummy(kind[j]))
            return;
          Real approach = 0;  // (v_i - v_j) . (r_j - r_i) > 0 when closing in
          for (int d = 0; d < Dim; ++d) {
            approach += (store.velocity(d)[i] - store.velocity(d)[j]) * delta[d];
          }
          if (exchange(i, approach, delta, r2) && (!is_fluid(kind[j]) || i < j))
            ++pairs[i];  // a fluid pair is visited from both sides
        });
    // Distance-field walls: the same exchange with the wall layer's nearest point, at rest.
    if (context.walls) {
      context.walls->for_each_contact(context.position(i), distance, [&](const Vec<Dim>& delta) {
        Real approach = 0, r2 = 0;
        for (int d = 0; d < Dim; ++d) {
          approach += store.velocity(d)[i] * delta[d];
          r2 += delta[d] * delta[d];
        }
        if (exchange(i, approach, delta, r2))
          ++pairs[i];
      });
    }
  });
  CollisionResult result;
  result.max_displacement = move_particles<Dim>(
      store, [&](std::size_t i) { return is_fluid(kind[i]) && corrected[i]; },
      [&](std::size_t i, int d) {
        const Real step = (velocity_after[d][i] - store.velocity(d)[i]) * dt;
        store.velocity(d)[i] = velocity_after[d][i];
        return step;
      });
  for (auto count : pairs)
    result.pairs += count;
  return result;
}

template <int Dim>
NumberDensityResult compute_number_density(const StepContext<Dim>& context) {
  auto& store = context.particles;
  const auto x = context.positions();
  const auto kind = std::as_const(store).kind();
  auto number_density = store.number_density();
  const Real re = context.re_number_density();
  const std::size_t n = store.size();
  // The mixed source term's divergence of u* at r* from the same scan of each row (fluid and
  // wall neighbours; dummies are behind the wall and carry no flow).
  const bool mixed = context.options.scheme.source == SourceTerm::mixed;
  auto& divergence = context.workspace.velocity_divergence;
  if (mixed)
    divergence.resize(n);
  else
    divergence.clear();
  std::array<std::span<const Real>, Dim> u;
  for (int d = 0; d < Dim; ++d)
    u[d] = std::as_const(store).velocity(d);
  const Real scale = Real(Dim) / context.constants.n0_number_density;
  // The fluid particles' pairs within re, listed for the gradient at these positions.
  ListedPairs& listed = context.workspace.listed_pairs;
  listed.assign_slots(n, ListedPairs::capacity_for<Dim>,
                      [&](std::size_t i) { return is_fluid(kind[i]); });
  const auto not_dummy = [&](std::uint32_t j) { return !is_dummy(kind[j]); };
  const auto row_sums = [&](std::size_t i, auto with_divergence) {
    const std::uint32_t slot = listed.slot[i];
    const auto sums =
        simd::number_density_and_divergence_row<simd::number_density_width<Dim>, simd::engine_width,
                                                Dim, with_divergence.value>(
            x, u, i, context.neighbors.neighbors_within(i, re), re, not_dummy,
            slot == ListedPairs::no_slot ? std::span<std::uint16_t>{} : listed.room(slot));
    if (slot != ListedPairs::no_slot) {
      listed.count[slot] = sums.listed == simd::listing_overflow
                               ? ListedPairs::unlisted
                               : static_cast<std::uint16_t>(sums.listed);
    }
    return sums;
  };
  parallel::for_each_index(n, [&](std::size_t i) {
    if (is_dummy(kind[i])) {
      number_density[i] = 0;
      if (mixed)
        divergence[i] = 0;
      return;
    }
    if (mixed) {
      const auto sums = row_sums(i, std::true_type{});
      number_density[i] = sums.number_density;
      divergence[i] = scale * sums.divergence_sum;
    } else {
      number_density[i] = row_sums(i, std::false_type{}).number_density;
    }
    // Distance-field walls: the wall's share of eq. (4), and of the divergence with the wall
    // at rest, sum_w (0 - u_i) . r_iw / r^2 w.
    if (const WallSums<Dim>* wall = context.wall_sums(i)) {
      number_density[i] += wall->number_density;
      if (mixed) {
        Real projection = 0;
        for (int d = 0; d < Dim; ++d)
          projection += u[d][i] * wall->gradient[d];
        divergence[i] -= scale * projection;
      }
    }
  });
  listed.valid = true;
  return NumberDensityResult{divergence, listed};
}

template TimeStepChoice choose_time_step<2>(const StepContext<2>&);
template TimeStepChoice choose_time_step<3>(const StepContext<3>&);
template Real explicit_forces_and_move<2>(const StepContext<2>&, Real);
template Real explicit_forces_and_move<3>(const StepContext<3>&, Real);
template CollisionResult collide<2>(const StepContext<2>&, Real);
template CollisionResult collide<3>(const StepContext<3>&, Real);
template NumberDensityResult compute_number_density<2>(const StepContext<2>&);
template NumberDensityResult compute_number_density<3>(const StepContext<3>&);

}  // namespace mps
