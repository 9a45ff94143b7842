/// @brief The stages of one semi-implicit MPS step (seed section 3), each a named function of
/// its inputs so that a scheme variant can reorder, replace or vectorise one of them.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "mps/report.hpp"
#include "scheme/step_context.hpp"

namespace mps {

/// Time step from dt_max, the CFL bound on the fastest fluid particle and the viscous bound.
struct TimeStepChoice {
  Real dt = 0;
  TimeStepLimit limit = TimeStepLimit::fixed;
  Real max_speed = 0;
};
template <int Dim>
TimeStepChoice choose_time_step(const StepContext<Dim>& context);

/// The choice at most dt_cap (the stability guard's retry after a failed attempt), and written
/// into the step's report.
inline TimeStepChoice capped_choice(TimeStepChoice choice, Real dt_cap, StepReport& report) {
  if (choice.dt > dt_cap) {
    choice.dt = dt_cap;
    choice.limit = TimeStepLimit::guard;
  }
  report.dt = choice.dt;
  report.dt_limit = choice.limit;
  report.max_speed = choice.max_speed;
  return choice;
}

/// Eqs. (9)-(10): u* = u + dt (nu lap u + g), r* = r + dt u*, fluid particles only. Returns
/// the largest displacement.
template <int Dim>
Real explicit_forces_and_move(const StepContext<Dim>& context, Real dt);

/// Collision step (Koshizuka's textbook): fluid pairs closer than collision_distance l0 that
/// approach each other exchange momentum with restitution e. Returns {pairs, largest
/// displacement}.
struct CollisionResult {
  std::size_t pairs = 0;
  Real max_displacement = 0;
};
template <int Dim>
CollisionResult collide(const StepContext<Dim>& context, Real dt);

/// What the number-density scan of the rows hands to the later stages of the same step, at the
/// same positions and velocities (its arrays live in the StepWorkspace): the mixed source
/// term's div u* per particle for solve_pressure (empty for the other source terms), and each
/// fluid particle's pairs within re for the gradient eq. (6).
struct NumberDensityResult {
  std::span<const Real> velocity_divergence;
  ListedPairs& listed_pairs;
};

/// Eq. (4) at r*: n* of every fluid and wall particle (dummy particles count as neighbours).
/// With the mixed source term (SchemeOptions::source) the same scan of each row also sums the
/// velocity divergence of u*, d/n0 sum (u_j - u_i) . r_ij / r^2 w.
template <int Dim>
NumberDensityResult compute_number_density(const StepContext<Dim>& context);

/// Seed section 4: fluid and wall particles with n* < beta n0 are free surface (P = 0),
/// dummies carry no unknown. Returns the number of free-surface particles.
template <int Dim>
std::size_t set_pressure_conditions(const StepContext<Dim>& context);

/// Eq. (13) with relaxation and compressibility, solved by PCG, then the dummies' pressure:
/// assemble_pressure_system, solve_pressure_system and extrapolate_dummy_pressure
/// (scheme/pressure_solve.hpp). Writes the pressure column. The mixed source term reads the
/// divergence of `density`, the number-density stage's result at the same particles.
struct PressureSolveResult {
  SolverReport solver;
  std::size_t unknowns = 0;
};
template <int Dim>
PressureSolveResult solve_pressure(const StepContext<Dim>& context,
                                   const NumberDensityResult& density, Real dt);

/// Eq. (12): u += -dt/rho grad P, r += dt (-dt/rho grad P) for fluid particles, gradient
/// eq. (6), summed over `listed_pairs` where they hold a particle's pairs (then marked read:
/// the particles move), else (or with none) over the whole row. Returns the largest
/// displacement.
template <int Dim>
Real correct_with_pressure_gradient(const StepContext<Dim>& context, Real dt,
                                    ListedPairs* listed_pairs);

}  // namespace mps
