/// @brief The stages of one semi-implicit MPS step (seed section 3), each a named function of
/// its inputs so that a scheme variant can reorder, replace or vectorise one of them.
#pragma once

#include <cstddef>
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

/// Eq. (4) at r*: n* of every fluid and wall particle (dummy particles count as neighbours).
/// With the mixed source term (SchemeOptions::source) the same scan of each row also sums the
/// velocity divergence of u* that solve_pressure reads (StepWorkspace::velocity_divergence).
template <int Dim>
void compute_number_density(const StepContext<Dim>& context);

/// Seed section 4: fluid and wall particles with n* < beta n0 are free surface (P = 0),
/// dummies carry no unknown. Returns the number of free-surface particles.
template <int Dim>
std::size_t set_pressure_conditions(const StepContext<Dim>& context);

/// Eq. (13) with relaxation and compressibility, solved by matrix-free PCG. The free-surface
/// rows and columns are eliminated (P = 0 there), so the system stays symmetric positive
/// definite. Writes the pressure column. The mixed source term reads the velocity divergence
/// that compute_number_density left at the same positions and velocities (std::logic_error
/// if there is none for these particles).
struct PressureSolveResult {
  SolverReport solver;
  std::size_t unknowns = 0;
};
template <int Dim>
PressureSolveResult solve_pressure(const StepContext<Dim>& context, Real dt);

/// Eq. (12): u += -dt/rho grad P, r += dt (-dt/rho grad P) for fluid particles, gradient
/// eq. (6). Returns the largest displacement.
template <int Dim>
Real correct_with_pressure_gradient(const StepContext<Dim>& context, Real dt);

}  // namespace mps
