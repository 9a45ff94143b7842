/// @brief Numerical options of the semi-implicit MPS step, with documented defaults.
#pragma once

#include <cstddef>

namespace mps {

/// Options of the pressure solver (matrix-free preconditioned conjugate gradient).
struct SolverOptions {
  /// Stop when ||b - A x|| <= tolerance * ||b|| (relative residual).
  double tolerance = 1e-8;
  /// Iteration cap; a solve that reaches it reports converged = false.
  int max_iterations = 2000;
  /// Start CG from the previous step's pressure instead of zero.
  bool warm_start = true;
  /// Gather the Laplacian weights a w_ij once per solve (true), or recompute them from the
  /// positions in every operator product (false: the strictly matrix-free form).
  bool cache_weights = true;
};

/// How the time step is chosen.
struct TimeStepOptions {
  /// Largest time step [s]. With cfl = 0 this is the fixed step.
  double dt_max = 1e-3;
  /// Courant number C in u_max dt / l0 <= C; 0 turns the CFL control off (fixed dt = dt_max).
  double cfl = 0.2;
  /// Viscous bound dt <= viscous_number * l0^2 / nu (explicit viscosity, eq. (9)).
  double viscous_number = 0.2;
};

/// Everything numerical about the step. Ratios are in units of the particle spacing l0.
struct Options {
  /// Effective radius of number density eq. (4) and gradient eq. (6): seed section 2.2.
  double re_number_density = 2.1;
  /// Effective radius of the Laplacian eq. (7). The seed quotes 4.0 l0 (Koshizuka & Oka 1996);
  /// we default to 3.1 l0, the value of Koshizuka's textbook code: in 3D the neighbour count
  /// grows with re^3, and 3.1 l0 already gives a smooth pressure field (see docs/design.md).
  double re_laplacian = 3.1;
  /// Free surface where n* < beta n0 (seed section 4, Koshizuka & Oka 1996: beta = 0.97).
  double beta = 0.97;
  /// Relaxation factor gamma on the source term of eq. (13): b = gamma rho/dt^2 (n0 - n*)/n0.
  /// 0.2 as in Koshizuka's textbook code; 1 is the unrelaxed seed equation.
  double relaxation = 0.2;
  /// Compressibility alpha [1/Pa] added to the diagonal as alpha rho / dt^2 (Ikeda et al.
  /// 2001 style weak compressibility): keeps a closed tank's matrix non-singular. 0.45e-9 /Pa
  /// as in the textbook code, of the order of water's 4.5e-10 /Pa.
  double compressibility = 0.45e-9;
  /// Negative pressures from the solve are set to zero (textbook practice: no tension).
  bool clamp_negative_pressure = true;
  /// Particles closer than this (x l0) undergo the collision step (textbook: 0.5 l0).
  double collision_distance = 0.5;
  /// Coefficient of restitution of the collision step (textbook: 0.2).
  double restitution = 0.2;
  /// Extra cell size beyond the largest radius (x l0) so that a cell list built at one set of
  /// positions stays valid while particles move less than half of it.
  double neighbor_skin = 0.2;
  /// Re-sort particle storage into Morton order every this many cell-list builds (0: never).
  int resort_interval = 10;
  /// Worker threads for this simulation (0: all available).
  int threads = 0;
  SolverOptions solver;
  TimeStepOptions time_step;
};

}  // namespace mps
