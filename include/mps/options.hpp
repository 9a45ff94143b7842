/// @brief Numerical options of the semi-implicit MPS step, with documented defaults.
#pragma once

#include <cstddef>

namespace mps {

/// Preconditioner of the pressure PCG (docs/performance.md has the measured table).
enum class PreconditionerKind {
  /// Aggregation multigrid: the fastest at equal tolerance in 2D and 3D in our measurements
  /// (docs/performance.md, "Aggregation multigrid").
  automatic,
  jacobi,                ///< M = diag(A)
  incomplete_cholesky,   ///< IC(0) on the pattern of A (Meijerink & van der Vorst 1977): the ICCG
  aggregation_multigrid  ///< one V-cycle of unsmoothed aggregation multigrid (2^Dim per aggregate)
};

/// Cycle of the aggregation multigrid preconditioner.
enum class MultigridCycle {
  /// One coarse solve per level (the whole validation suite passes with it).
  v_cycle,
  /// Two coarse solves per level: fewer CG iterations that barely grow with N (16 against the
  /// V-cycle's 41 at 1e6 particles in 2D). Not the choice for small systems: one 2 s L/40 dam
  /// break with it threw a splash particle past the guard's CFL bound (docs/performance.md,
  /// "Why the default is the V-cycle"), and on the reference cases it is slower.
  w_cycle,
  /// The default: the V-cycle below w_cycle_from_unknowns unknowns, the W-cycle from there on.
  automatic
};

/// Unknowns from which MultigridCycle::automatic takes the W-cycle: on the lattice tank of
/// bench_kernels' BM_step the W-cycle is 1.43x faster per step at 1e6 particles in 2D and 1.23x
/// in 3D, 1.1x / even at 1e5, and slower on the 2D reference case (4,500 unknowns) and the 3D
/// one (60,000); docs/performance.md, "Why the default is the V-cycle".
inline constexpr std::size_t w_cycle_from_unknowns = 131072;

/// Whether a solve of `unknowns` unknowns runs the W-cycle under `cycle`.
constexpr bool takes_w_cycle(MultigridCycle cycle, std::size_t unknowns) noexcept {
  return cycle == MultigridCycle::w_cycle ||
         (cycle == MultigridCycle::automatic && unknowns >= w_cycle_from_unknowns);
}

/// Floating-point precision of a stored quantity.
enum class Precision {
  double_precision,  ///< 8-byte IEEE double
  single_precision   ///< 4-byte IEEE float (half the bytes per entry)
};

/// Options of the pressure solver (matrix-free preconditioned conjugate gradient).
struct SolverOptions {
  PreconditionerKind preconditioner = PreconditionerKind::automatic;
  /// Stop when ||b - A x|| <= tolerance * ||b|| (relative residual). 1e-5: the dam break's front
  /// and height and the tank's pressure move by no more than their run-to-run scatter down to
  /// 1e-4 and depart at 1e-3, and a step takes 0.64x the CG iterations of 1e-8
  /// (docs/performance.md, "CG tolerance").
  double tolerance = 1e-5;
  /// Iteration cap; a solve that reaches it reports converged = false.
  int max_iterations = 2000;
  /// Start CG from the previous step's pressure instead of zero.
  bool warm_start = true;
  /// Gather the Laplacian weights a w_ij once per solve (true), or recompute them from the
  /// positions in every operator product (false: the strictly matrix-free form, preconditioned
  /// by Jacobi since no rows are assembled). Cached products are 8-14x cheaper; matrix-free holds
  /// 2.4x (2D) to 3x (3D) fewer bytes per particle: the choice when memory is the limit
  /// (docs/performance.md, "Cached against matrix-free operator").
  bool cache_weights = true;
  /// Precision of the stored IC(0) factor (incomplete_cholesky only): single keeps the
  /// factorisation and the CG iteration in double and rounds only the factor's entries, a
  /// mixed-precision preconditioner; the solve still stops at `tolerance` in double
  /// (docs/performance.md, "Float against double").
  Precision preconditioner_precision = Precision::double_precision;
  /// Precision of the cached operator's stored pair weights (cache_weights only): single rounds
  /// each a w_ij to float (8 bytes per stored pair instead of 12) and sums the rounded weights
  /// into the diagonal; positions, the right-hand side, CG and every sum stay double. Single is
  /// the default: the dam break against Martin & Moyce and the hydrostatic tank give the same
  /// figures as with double weights (docs/performance.md, "Float operator weights").
  Precision operator_precision = Precision::single_precision;
  /// Blocks of the IC(0) ordering (incomplete_cholesky only): the unknowns are cut into this
  /// many ranges of the Morton order, the rows coupling two ranges are numbered last, and the
  /// ranges are factorised and solved in parallel (docs/performance.md, "Parallel IC(0)").
  /// 0 = automatic: 1 below 2,048 unknowns, else 2. Results depend on this number, never on the
  /// thread count.
  int preconditioner_blocks = 0;
  /// Cycle of the aggregation multigrid (aggregation_multigrid and automatic only).
  MultigridCycle multigrid_cycle = MultigridCycle::automatic;
  /// Radius [x l0] of the pairs the aggregation multigrid smooths and coarsens on: the pressure
  /// operator's pairs within it, each row keeping its sum (the longer pairs' weights move to the
  /// diagonal). CG still iterates on the whole operator, so the solution and its tolerance are
  /// unchanged; the 3 x 3 (x 3) stencil of 1.9 l0 makes each smoothing product 3-5x cheaper and
  /// took no more CG iterations than the whole operator (docs/performance.md, "Smoothing radius 1.9
  /// l0"). 0 = smooth on the whole operator; otherwise in [1.5, re_laplacian].
  double multigrid_smoothing_radius = 1.9;
};

/// How the time step is chosen.
struct TimeStepOptions {
  /// Largest time step [s]. With cfl = 0 this is the fixed step. 2e-3 s: a tank at rest and the
  /// first 0.3 s of a dam break step at dt_max; at 2e-3 s (with the density weight grown,
  /// SchemeOptions::mixed_density_reference_step) the tank's pressure and volume and the dam
  /// break's front and height stay within their scatter at 1e-3 s, at 3e-3 s the 2D front
  /// departs. With distance-field walls a tank at rest wants 1e-3 s (its floor noise 1.5-8.4 %
  /// at 2e-3 s), and a piston's wave loses 4 % of its height at 2e-3 s against 5e-4 s
  /// (docs/performance.md, "Courant number 0.2 and dt_max 2e-3 s").
  double dt_max = 2e-3;
  /// Courant number C in u_max dt / l0 <= C; 0 turns the CFL control off (fixed dt = dt_max).
  /// 0.2: at 0.3 the 2 s dam break at L/40 can throw a particle more than l0 in one step (the
  /// long-run test fails at 1.5e-3 s / 0.3), at 0.4 it does.
  double cfl = 0.2;
  /// Viscous bound dt <= viscous_number * l0^2 / nu (explicit viscosity, eq. (9)).
  double viscous_number = 0.2;
};

/// Source term of the pressure Poisson equation (13).
enum class SourceTerm {
  /// Seed eq. (13): gamma rho / dt^2 (n0 - n*) / n0 (Koshizuka & Oka 1996).
  number_density,
  /// rho / dt div u* + gamma_mixed rho / dt^2 (n0 - n*) / n0 (Tanaka & Masunaga 2010;
  /// Lee et al. 2011): the divergence keeps the pressure smooth, the small density term keeps
  /// the volume from drifting.
  mixed,
  /// Higher-order source -rho / (n0 dt) Dn/Dt (Khayyer & Gotoh 2009) with the error-compensating
  /// terms of Khayyer & Gotoh 2011 (ECS), whose coefficients follow the density error.
  higher_order
};

/// Laplacian model of the pressure Poisson equation (the viscous term keeps eq. (7)).
enum class LaplacianModel {
  /// Seed eq. (7) with lambda from eq. (8).
  standard,
  /// Khayyer & Gotoh 2010 (2D; the 3D form of Khayyer & Gotoh 2012):
  /// <lap phi>_i = 1/n0 sum (phi_j - phi_i) (w'' + (d - 3) w' / r) = 1/n0 sum (phi_j - phi_i) (5 -
  /// d) re / r^3.
  higher_order
};

/// Pressure-gradient model of the correction step (12).
enum class GradientModel {
  /// Seed eq. (6) with the neighbourhood minimum subtracted (Koshizuka & Oka 1996).
  minimum_pressure,
  /// Antisymmetric, momentum-conserving CMPS form (Khayyer & Gotoh 2008):
  /// d/n0 sum ((P_i + P_j) - (Pmin_i + Pmin_j)) r_ij / r^2 w.
  cmps
};

/// Free-surface detection.
enum class SurfaceDetection {
  /// n* < beta n0 alone (seed section 4).
  number_density,
  /// n* < beta n0 and fewer than neighbor_count_ratio N0 neighbours within re
  /// (the count criterion of Tanaka & Masunaga 2010, beta_N = 0.85).
  neighbor_count,
  /// n* < beta n0, and either few neighbours or a one-sided particle distribution: the asymmetry
  /// |sum (r_i - r_j) / r w| / n0 (Khayyer, Gotoh & Shao 2009) at least asymmetry_ratio of
  /// its value on a flat free surface of the lattice.
  distribution
};

/// How walls enter the sums of a fluid particle (docs/schemes.md, "Wall models").
enum class WallModel {
  /// The seed's: a wall layer whose pressure is solved with the fluid's and dummy layers behind
  /// it, particles on the lattice (seed section 4).
  particles,
  /// No wall or dummy particles: the wall's share of each sum from wall weight functions of the
  /// distance to the wall planes (Harada, Koshizuka & Shimazaki 2008), the wall pressure mirrored
  /// hydrostatically from the fluid particle (a Neumann condition, Mitsume et al. 2015), the
  /// collision against the wall layer. Tank boxes, box obstacles and triangle meshes (the plane
  /// through the nearest surface point).
  distance_field
};

/// Scheme choices; each has its formula and citation in docs/schemes.md. The defaults are the
/// best-measured combination of docs/validation.md on hydrostatic pressure (mean and noise)
/// and residual column height; on the dam-break surge front the Koshizuka & Oka (1996) scheme
/// is closer to the experiment (validation.md says by how much). `koshizuka_oka_1996()` is the
/// original scheme of the method, the baseline of every chart.
struct SchemeOptions {
  SourceTerm source = SourceTerm::mixed;
  /// Weight of the density-deviation part of the mixed source term (Tanaka & Masunaga 2010
  /// recommend 0.01 to 0.05).
  double mixed_density_weight = 0.01;
  /// The step [s] up to which mixed_density_weight holds; at a longer step dt the weight grows as
  /// (dt / this)^2, so that the density part's coefficient, weight rho / dt^2, stays what it is at
  /// this step (a relaxation time of this / sqrt(weight), 10 ms). The number-density error a
  /// step leaves grows as dt^2 and the weight removes that share of it each step: with the weight
  /// fixed, the tank at rest drifts 3.6x as much at 2 ms as at 1 ms and the 30-degree wedge's
  /// floor noise with distance-field walls rises from 0.7 % to 17 %; scaled, both stay as at 1 ms
  /// (docs/schemes.md). 0: the weight stays fixed at every step.
  double mixed_density_reference_step = 1e-3;
  LaplacianModel laplacian = LaplacianModel::higher_order;
  GradientModel gradient = GradientModel::minimum_pressure;
  /// Multiply the gradient by the corrective matrix C_i = (d/n0 sum w r_ij r_ij^T / r^2)^-1
  /// (Randles & Libersky 1996; Khayyer & Gotoh 2011), which makes it exact for linear fields
  /// on any particle distribution with enough neighbours.
  bool gradient_correction = true;
  /// Where the corrective matrix applies: at particles whose moment matrix (d/n0 sum w r_ij
  /// r_ij^T / r^2, the identity on the full lattice) has its smallest eigenvalue at least this;
  /// elsewhere (near the free surface, on splash) the gradient stays uncorrected. 0: wherever
  /// the matrix has a determinant of at least 0.25. 0.8: at 0 the inverse of a one-sided
  /// neighbourhood's moment (eigenvalue about 1/2) doubles the surface's gradient and the dam
  /// break's front runs 0.08 in Z ahead of the converged VOF answer at L/40, at 0.8 within 0.05;
  /// the tank's noise 0.64 % at H/40 (0.44 % at 0), 3.7 % at H/20 (0.9 %); from 0.9 the tank
  /// turns noisy (docs/schemes.md).
  double gradient_correction_min_eigenvalue = 0.8;
  /// Give dummy particles the pressure of their wall neighbours extrapolated hydrostatically,
  /// P_d = mean_j (P_j + rho g . (r_d - r_j)), and let them complete the support of the
  /// pressure gradient next to walls. Off: dummies count in number density only (K&O 1996).
  bool dummy_pressure = true;
  SurfaceDetection surface = SurfaceDetection::distribution;
  WallModel wall_model = WallModel::particles;
  double neighbor_count_ratio = 0.85;
  double asymmetry_ratio = 0.2;

  /// The scheme of Koshizuka & Oka (1996), the seed's: number-density source, eq. (7), eq. (6)
  /// with the minimum, n* < beta n0.
  static SchemeOptions koshizuka_oka_1996() {
    SchemeOptions scheme;
    scheme.source = SourceTerm::number_density;
    scheme.laplacian = LaplacianModel::standard;
    scheme.gradient = GradientModel::minimum_pressure;
    scheme.gradient_correction = false;
    scheme.dummy_pressure = false;
    scheme.surface = SurfaceDetection::number_density;
    return scheme;
  }
};

/// What the stability guard does when a step fails one of its checks.
enum class GuardPolicy {
  retry_half_dt,  ///< restore the state before the step and retry it with half the dt
  stop            ///< restore the state before the step and throw SimulationError
};

/// The stability guard: after every step, checks for non-finite values, fluid particles that
/// moved more than max_courant l0 in the step (CFL violation) or left the domain, and (if
/// check_solver) a pressure solve that did not converge.
struct GuardOptions {
  GuardPolicy policy = GuardPolicy::retry_half_dt;
  /// Retries of one step before the guard stops with SimulationError.
  int max_retries = 4;
  double max_courant = 1.0;
  bool check_solver = true;
};

/// Preconditioner of a distributed run's pressure PCG (docs/scaling.md has the measured table).
enum class DistributedPreconditioner {
  /// multigrid below 512 ranks, boomeramg from 512. The blocks' iterations grow with the ranks
  /// (3D dam break, 30 steps: 11.2, 20.2, 33.5, 43.2 on 1, 2, 4, 8 ranks), the multigrid's less
  /// (11.2, 12.3, 14.5, 13.6) and BoomerAMG's hardly (11.4-11.9), but BoomerAMG's set-up
  /// every step makes its step 1.8x the multigrid's on 2 ranks; the multigrid's coarsest level,
  /// dense on every rank, holds a node per rank (docs/scaling.md).
  automatic,
  /// solver.preconditioner on each rank's own block of A (nothing couples the ranks).
  rank_blocks,
  /// hypre's BoomerAMG over the whole operator's short-range pairs (solver.
  /// multigrid_smoothing_radius), one V-cycle: its coarse levels couple the ranks.
  boomeramg,
  /// The engine's aggregation multigrid over the whole operator's short-range pairs: each rank
  /// aggregates its own unknowns, the Galerkin levels keep the couplings between ranks, the
  /// coarsest level is gathered onto every rank.
  multigrid
};

/// The order of the neighbour grid's cells whose cost-balanced ranges are a distributed run's
/// subdomains (docs/scaling.md).
enum class DistributedDecomposition {
  /// Of the four below, the one whose balanced split leaves the fewest particles within the
  /// halo width of another rank's cell, chosen anew at every rebalance.
  automatic,
  morton,   ///< the Morton order (a range's boundary is a staircase of cells)
  x_slabs,  ///< slabs along x: the cells by their x coordinate, Morton within a slab
  y_slabs,
  z_slabs
};

/// How a distributed run (mpirun -np N, docs/scaling.md) splits and solves; a run on one process
/// does not read these.
struct DistributedOptions {
  DistributedPreconditioner preconditioner = DistributedPreconditioner::automatic;
  DistributedDecomposition decomposition = DistributedDecomposition::automatic;
  /// The subdomains are chosen anew at a list rebuild once the slowest rank's cost exceeds the
  /// mean by this fraction (cost: a particle's list length plus one).
  double rebalance_threshold = 0.1;
};

/// Everything numerical about the step. Ratios are in units of the particle spacing l0.
struct Options {
  /// Effective radius of number density eq. (4) and gradient eq. (6): seed section 2.2.
  double re_number_density = 2.1;
  /// Effective radius of the Laplacian eq. (7); 0 = automatic, the dimension's radius
  /// (automatic_re_laplacian: 3.1 l0 in 2D, 2.4 l0 in 3D). laplacian_radius() resolves it.
  double re_laplacian = 0.0;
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
  /// positions stays valid while particles move less than half of it: the lists are rebuilt
  /// only then. 0.5: a step at the Courant bound moves a particle up to cfl l0 = 0.2 l0, so a
  /// skin below 2 cfl = 0.4 rebuilds the lists at every such step and one above lets each serve
  /// two (3D reference case 434 -> 230 builds, 1.16x faster than 0.35; 0.7 builds 220 and is
  /// slower; docs/performance.md, "Verlet lists and the skin"). Above cfl = 0.25 raise it too.
  double neighbor_skin = 0.5;
  /// Re-sort particle storage into Morton order every this many cell-list builds (0: never).
  int resort_interval = 10;
  /// Worker threads for this simulation (0: all available).
  int threads = 0;
  /// Largest memory [bytes] the particle state may need, estimated from the scene's lattice
  /// before any particle is built (engine/scene/memory_estimate.hpp); a larger scene is refused
  /// with InputError. A fixed 8 GiB by default, so that a scene accepted on one machine is
  /// accepted on every other; raise it for bigger runs.
  std::size_t memory_budget_bytes = std::size_t{8} << 30;
  SolverOptions solver;
  TimeStepOptions time_step;
  SchemeOptions scheme;
  GuardOptions guard;
  DistributedOptions distributed;
};

/// The radius [x l0] that Options::re_laplacian = 0 (automatic) takes in `dimension` dimensions.
/// 2D: 3.1 l0, the value of Koshizuka's textbook code (the seed quotes 4.0 l0, Koshizuka & Oka
/// 1996); the shorter radii gain at most 9 % on the 2D reference case. 3D: 2.4 l0, where the
/// dam-break front and height, the tank's bottom pressure and its noise are those of 3.1 l0 or
/// better and the 3D reference case runs 1.24x faster (docs/performance.md, "Laplacian radius").
constexpr double automatic_re_laplacian(int dimension) noexcept {
  return dimension == 3 ? 2.4 : 3.1;
}

/// The Laplacian radius [x l0] a `dimension`-dimensional scene runs with under `options`.
constexpr double laplacian_radius(const Options& options, int dimension) noexcept {
  return options.re_laplacian > 0 ? options.re_laplacian : automatic_re_laplacian(dimension);
}

}  // namespace mps
