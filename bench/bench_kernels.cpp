/// @brief Google Benchmark micro benchmarks of the engine's kernels: cell list (Morton sort),
/// neighbour list, number density eq. (4), the pressure matvec (eq. (7), strictly matrix-free
/// and with cached weights), the cached operator's set-up, the gradient eq. (6), one full PCG
/// solve and one full Simulation step, each in 2D and 3D at N = 1e4, 1e5 and 1e6 particles,
/// plus a STREAM-like triad and a read benchmark for the machine's memory bandwidth
/// (docs/performance.md: how to run them, what they measured, the floor estimate).
///
/// Every case runs on the same kind of scene: a fluid block filling a tank (one wall layer and
/// two dummy layers below and at the sides, open and free at the top), particles on the
/// lattice of spacing l0, built by build_particles and Morton-sorted as the Simulation does.
///
/// items_per_second counts pair interactions: the (i, j) pairs the kernel's inner loop visits
/// (whatever it does with them); for the cell list, whose build visits no pair, particles.
/// The counter bytes_per_particle is what the engine holds per particle for that kernel:
/// registry columns + cell list + neighbour list + operator / solver vectors where used.
///
/// Extra flag, besides Google Benchmark's: --mps_threads=N caps the worker threads (default: all
/// cores). A --benchmark_min_time on the command line applies to every case, 1e6 included.
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "mps/mps.hpp"
#include "neighbors/cell_list.hpp"
#include "neighbors/neighbor_list.hpp"
#include "operators/laplacian_weight.hpp"
#include "operators/lattice_constants.hpp"
#include "parallel/loop_team.hpp"
#include "parallel/parallel.hpp"
#include "scene/particle_builder.hpp"
#include "scene/scene_domain.hpp"
#include "scheme/stages.hpp"
#include "scheme/step_context.hpp"
#include "simd/interaction_kernels.hpp"
#include "solver/incomplete_cholesky.hpp"
#include "solver/pcg.hpp"
#include "solver/pressure_operator.hpp"
#include "storage/particle_store.hpp"
#include "support/reference_operators.hpp"

namespace {

using mps::Real;

constexpr Real spacing = 0.01;  // l0 [m]; the kernels do not depend on it

int g_threads = 0;  // --mps_threads (0: all)
/// --benchmark_min_time given on the command line: it then applies to every case (the
/// per-case iteration counts and minimum times below would override it).
bool g_min_time_flag = false;

/// The particle count of a full tank whose fluid is `side` spacings along every axis, with the
/// wall + dummy layers the builder adds (layers deep on the sides and below, none on top).
template <int Dim>
std::size_t tank_particles(std::size_t side, std::size_t layers) {
  std::size_t outer = side + layers;  // up axis: layers below only
  for (int d = 0; d + 1 < Dim; ++d)
    outer *= side + 2 * layers;
  return outer;  // fluid + walls and dummies
}

/// The side whose total particle count is closest to the target.
template <int Dim>
std::size_t side_for(std::size_t target, std::size_t layers) {
  std::size_t best = 2;
  for (std::size_t side = 2; side < 20000; ++side) {
    const auto count = tank_particles<Dim>(side, layers);
    const auto distance = [&](std::size_t c) { return c > target ? c - target : target - c; };
    if (distance(count) < distance(tank_particles<Dim>(best, layers)))
      best = side;
    if (count > 2 * target)
      break;
  }
  return best;
}

template <int Dim>
mps::Scene<Dim> tank_scene(std::size_t side) {
  mps::Scene<Dim> scene;
  scene.name = "bench_tank";
  scene.l0 = spacing;
  scene.gravity[Dim - 1] = -9.81;
  mps::Box<Dim> block;
  for (int d = 0; d < Dim; ++d) {
    scene.tank.hi[d] = static_cast<Real>(side) * spacing;
    block.hi[d] = scene.tank.hi[d];
  }
  scene.fluid_blocks.push_back(block);
  scene.end_time = 1.0;
  return scene;
}

/// Everything a kernel needs, built once per (Dim, N) and shared by all benchmarks of that size.
template <int Dim>
struct Lattice {
  explicit Lattice(std::size_t target) {
    const auto layers =
        static_cast<std::size_t>(1 + mps::dummy_layer_count(options.re_number_density));
    side = side_for<Dim>(target, layers);
    scene = tank_scene<Dim>(side);
    constants = mps::lattice_constants<Dim>(spacing, options.re_number_density * spacing,
                                            mps::laplacian_radius(options, Dim) * spacing);
    mps::build_particles(scene, options, store);
    n = store.size();
    for (int d = 0; d < Dim; ++d) {
      const auto p = std::as_const(store).position(d);
      builder_order_positions[d].assign(p.begin(), p.end());
    }
    // The grid of the Simulation: tank, wall layers and room for splash above.
    const auto domain = mps::scene_domain(scene, options);
    cell_size = domain.cell_size;
    grid = mps::cell_grid(domain);

    // Morton re-sort as the Simulation's first build does, then the neighbour lists at r.
    cells.build(positions(), grid);
    store.columns().permute(cells.order());
    cells.adopt_own_order();
    const auto kind = std::as_const(store).kind();
    neighbors.build(cells, positions(), cell_size,
                    [&](std::size_t i) { return kind[i] != mps::ParticleKind::dummy; });

    // n* and the pressure conditions at rest: the top layer is free surface.
    const auto ctx = context();
    mps::compute_number_density(ctx);
    mps::set_pressure_conditions(ctx);

    // The pressure system of eq. (13) at rest (standard Laplacian, as solve_pressure).
    const auto condition = std::as_const(store).condition();
    is_unknown.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      is_unknown[i] = condition[i] == mps::PressureCondition::unknown ? 1 : 0;
      unknowns += is_unknown[i];
    }
    coefficient = Real(2 * Dim) / (constants.lambda * constants.n0_laplacian);
    const Real dt = 1e-3;
    const Real compressibility = options.compressibility * scene.fluid.density / (dt * dt);
    diagonal.assign(n, 0);
    const auto x = positions();
    const Real re_lap = mps::laplacian_radius(options, Dim) * spacing;
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_unknown[i])
        continue;
      Real weights = 0;
      neighbors.for_each_neighbor(x, i, re_lap,
                                  [&](std::uint32_t j, Real r2, const mps::Vec<Dim>&) {
                                    if (kind[j] != mps::ParticleKind::dummy)
                                      weights += mps::kernel_weight_squared(r2, re_lap);
                                  });
      diagonal[i] = coefficient * weights + compressibility;
    }
    // A manufactured right-hand side: b = A p_h with p_h hydrostatic (rho g depth) on the
    // unknowns, so that a solve from zero has a smooth, known solution.
    hydrostatic.assign(n, 0);
    const Real top = scene.tank.hi[Dim - 1];
    for (std::size_t i = 0; i < n; ++i) {
      if (is_unknown[i])
        hydrostatic[i] = scene.fluid.density * 9.81 * std::max(top - x[Dim - 1][i], Real(0));
    }
    auto p = store.pressure();
    std::copy(hydrostatic.begin(), hydrostatic.end(), p.begin());

    // Pair counts of each kernel's loops.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t row = neighbors.neighbors(i).size();
      if (kind[i] == mps::ParticleKind::fluid)
        fluid_row_pairs += row;
      if (is_unknown[i])
        unknown_row_pairs += row;
      if (kind[i] != mps::ParticleKind::dummy) {
        cells.for_each_candidate(x, i, cell_size, 0.0, [&](std::uint32_t) { ++candidates; });
      }
      if (is_unknown[i]) {
        neighbors.for_each_neighbor(x, i, re_lap, [&](std::uint32_t j, Real, const mps::Vec<Dim>&) {
          cached_pairs += is_unknown[j];
        });
      }
    }
    counts = mps::count_by_kind(std::as_const(store).view());
  }

  mps::PositionColumns<Dim> positions() const {
    mps::PositionColumns<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = store.position(d);
    return x;
  }
  mps::PositionColumns<Dim> unsorted_positions() const {
    mps::PositionColumns<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = builder_order_positions[d];
    return x;
  }
  mps::StepWorkspace workspace;
  mps::StepContext<Dim> context() {
    return mps::StepContext<Dim>{store,         neighbors, options, scene.fluid,
                                 scene.gravity, constants, spacing, workspace};
  }
  Real re_laplacian() const { return mps::laplacian_radius(options, Dim) * spacing; }
  /// The pair weight a w_ij of eq. (7) as the engine's solve_pressure uses it.
  mps::LaplacianPairWeight weight() const {
    return mps::LaplacianPairWeight{mps::LaplacianModel::standard, Dim, re_laplacian(),
                                    constants.lambda, constants.n0_laplacian};
  }
  Real re_number_density() const { return options.re_number_density * spacing; }

  // Bytes per particle of the pieces.
  double registry_bpp() const { return double(store.columns().bytes_per_particle()); }
  double cells_bpp() const { return double(cells.bytes()) / double(n); }
  double neighbors_bpp() const { return double(neighbors.bytes()) / double(n); }
  /// Cached operator: row offsets (size_t), columns (uint32) and weights (double) per pair.
  static double cached_operator_bpp(std::size_t pairs, std::size_t rows,
                                    std::size_t weight_bytes = sizeof(Real)) {
    return double(sizeof(std::size_t) * (rows + 1) +
                  (sizeof(std::uint32_t) + weight_bytes) * pairs) /
           double(rows);
  }
  /// The pressure system: is_unknown (1 byte) and diagonal.
  static double system_bpp() { return 1.0 + sizeof(Real); }

  mps::Options options;
  mps::Scene<Dim> scene;
  mps::LatticeConstants constants;
  std::size_t side = 0;
  std::size_t n = 0;
  mps::ParticleStore<Dim> store;
  std::array<std::vector<Real>, Dim> builder_order_positions;
  Real cell_size = 0;
  mps::CellGrid<Dim> grid;
  mps::CellList<Dim> cells;
  mps::NeighborList<Dim> neighbors;
  std::vector<std::uint8_t> is_unknown;
  std::vector<Real> diagonal;
  std::vector<Real> hydrostatic;
  Real coefficient = 0;
  std::size_t unknowns = 0;
  std::size_t fluid_row_pairs = 0;    // neighbour-list entries of fluid rows
  std::size_t unknown_row_pairs = 0;  // neighbour-list entries of pressure-unknown rows
  std::size_t candidates = 0;         // 3^d-cell candidates of listed (non-dummy) rows
  std::size_t cached_pairs = 0;       // unknown-unknown pairs within re_lap (cached operator)
  mps::ParticleCounts counts;
};

/// One lattice per (Dim, N), built on first use and kept for the other kernels of that size.
template <int Dim>
Lattice<Dim>& lattice(std::size_t target) {
  static std::map<std::size_t, std::unique_ptr<Lattice<Dim>>> cache;
  auto& slot = cache[target];
  if (!slot)
    slot = std::make_unique<Lattice<Dim>>(target);
  return *slot;
}

template <int Dim>
void common_counters(benchmark::State& state, const Lattice<Dim>& lat, double bytes_per_particle) {
  state.counters["particles"] = double(lat.n);
  state.counters["fluid"] = double(lat.counts.fluid);
  state.counters["bytes_per_particle"] = bytes_per_particle;
}

// --- neighbours ---------------------------------------------------------------------------

/// Morton keys, parallel sort and cell ranges from positions in builder (lexicographic) order:
/// the full sort, as at the first build of a run.
template <int Dim>
void BM_cell_list_unsorted(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  mps::CellList<Dim> cells;
  const auto x = lat.unsorted_positions();
  for (auto _ : state) {
    cells.build(x, lat.grid);
    benchmark::DoNotOptimize(cells.order().data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * lat.n));
  common_counters(state, lat, lat.registry_bpp() + double(cells.bytes()) / double(lat.n));
}

/// The same build from positions already in Morton order: what every step does between
/// re-sorts (the particles have moved little since the last one).
template <int Dim>
void BM_cell_list(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  mps::CellList<Dim> cells;
  const auto x = lat.positions();
  for (auto _ : state) {
    cells.build(x, lat.grid);
    benchmark::DoNotOptimize(cells.order().data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * lat.n));
  common_counters(state, lat, lat.registry_bpp() + double(cells.bytes()) / double(lat.n));
}

/// ColumnRegistry::permute into Morton order (every column) + CellList::adopt_own_order: the
/// periodic re-sort of the storage.
template <int Dim>
void BM_morton_permute(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  mps::ParticleStore<Dim> store;
  store.columns().resize(lat.n);
  for (int d = 0; d < Dim; ++d) {
    std::copy(lat.builder_order_positions[d].begin(), lat.builder_order_positions[d].end(),
              store.position(d).begin());
  }
  mps::CellList<Dim> cells;
  cells.build(lat.unsorted_positions(), lat.grid);
  const std::vector<std::uint32_t> order(cells.order().begin(), cells.order().end());
  for (auto _ : state) {
    // Permuting by the same permutation again moves the same amount of memory each time.
    store.columns().permute(order);
    cells.adopt_own_order();
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * lat.n));
  common_counters(state, lat, lat.registry_bpp() + lat.cells_bpp());
}

/// CSR neighbour lists within the list radius (3.45 l0) of every fluid and wall particle: in 2D
/// one pass over the 3^2 cells around each particle, in 3D two passes (count, fill) over the
/// half-size cells within the radius (scene_domain's cell_reach). Items: candidates visited.
template <int Dim>
void BM_neighbor_list(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  mps::NeighborList<Dim> list;
  const auto x = lat.positions();
  const auto kind = std::as_const(lat.store).kind();
  const auto needs_list = [&](std::size_t i) { return kind[i] != mps::ParticleKind::dummy; };
  // One build before timing, so that the timed ones reuse its memory as a simulation's
  // rebuilds do (a first build's page faults cost about a quarter of it in 3D).
  list.build(lat.cells, x, lat.cell_size, needs_list);
  for (auto _ : state) {
    list.build(lat.cells, x, lat.cell_size, needs_list);
    benchmark::DoNotOptimize(list.pair_count());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 2 * lat.candidates));
  common_counters(state, lat,
                  lat.registry_bpp() + lat.cells_bpp() + double(list.bytes()) / double(lat.n));
  state.counters["pairs_per_particle"] = double(list.pair_count()) / double(lat.n);
  state.counters["candidates_per_row"] =
      double(lat.candidates) / double(lat.counts.fluid + lat.counts.wall);
}

// --- operators ----------------------------------------------------------------------------

/// Eq. (4) at every fluid and wall particle through the neighbour list (compute_number_density).
template <int Dim>
void BM_number_density(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  // Eq. (4) alone: with the (default) mixed source term the stage also sums the velocity
  // divergence in its scan (BM_density_and_divergence times both).
  mps::Options density_only = lat.options;
  density_only.scheme.source = mps::SourceTerm::number_density;
  const mps::StepContext<Dim> ctx{lat.store,         lat.neighbors, density_only, lat.scene.fluid,
                                  lat.scene.gravity, lat.constants, spacing,      lat.workspace};
  for (auto _ : state) {
    mps::compute_number_density(ctx);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(
      static_cast<std::int64_t>(state.iterations() * lat.neighbors.pair_count()));
  common_counters(state, lat, lat.registry_bpp() + lat.cells_bpp() + lat.neighbors_bpp());
}

/// The gradient eq. (6) of the (hydrostatic) pressure at every fluid particle, as the
/// correction step computes it (two passes: the neighbourhood minimum, then the sum), without
/// moving the particles.
template <int Dim>
void BM_gradient(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const auto x = lat.positions();
  const auto kind = std::as_const(lat.store).kind();
  const auto pressure = std::as_const(lat.store).pressure();
  const Real re = lat.re_number_density();
  const Real n0 = lat.constants.n0_number_density;
  std::array<std::vector<Real>, Dim> gradient;
  for (auto& g : gradient)
    g.assign(lat.n, 0);
  for (auto _ : state) {
    mps::parallel::for_each_index(lat.n, [&](std::size_t i) {
      if (kind[i] != mps::ParticleKind::fluid)
        return;
      const auto g = mps::gradient_at<Dim>(
          lat.neighbors, x, i, pressure, re, n0,
          [&](std::uint32_t j) { return kind[j] != mps::ParticleKind::dummy; });
      for (int d = 0; d < Dim; ++d)
        gradient[d][i] = g[d];
    });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 2 * lat.fluid_row_pairs));
  common_counters(state, lat,
                  lat.registry_bpp() + lat.cells_bpp() + lat.neighbors_bpp() + Dim * sizeof(Real));
}

/// y = A x, recomputing every weight from the positions (strictly matrix-free: a distance,
/// a square root and a division per pair within the neighbour list).
template <int Dim>
void BM_matvec_matrix_free(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const mps::PressureOperator<Dim, mps::NeighborList<Dim>, mps::LaplacianPairWeight> A(
      lat.neighbors, lat.positions(), lat.is_unknown, lat.diagonal, lat.re_laplacian(),
      lat.weight());
  std::vector<Real> y(lat.n);
  for (auto _ : state) {
    A.apply(lat.hydrostatic, y);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * lat.unknown_row_pairs));
  common_counters(state, lat,
                  lat.registry_bpp() + lat.cells_bpp() + lat.neighbors_bpp() + lat.system_bpp() +
                      2 * sizeof(Real));
}

/// y = A x with the weights gathered once (CachedPressureOperator): a gather and a
/// multiply-add per unknown pair within re_lap.
template <int Dim>
void BM_matvec_cached(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const mps::CachedPressureOperator<Dim> A(lat.neighbors, lat.positions(), lat.is_unknown,
                                           lat.diagonal, lat.re_laplacian(), lat.weight());
  std::vector<Real> y(lat.n);
  for (auto _ : state) {
    A.apply(lat.hydrostatic, y);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * A.pair_count()));
  common_counters(state, lat,
                  lat.registry_bpp() + lat.cells_bpp() + lat.neighbors_bpp() + lat.system_bpp() +
                      Lattice<Dim>::cached_operator_bpp(A.pair_count(), lat.n) + 2 * sizeof(Real));
  state.counters["operator_pairs_per_unknown"] = double(A.pair_count()) / double(lat.unknowns);
  state.counters["unknowns"] = double(lat.unknowns);
  // Bytes the product streams from memory at the least (no reuse of x in cache assumed away):
  // offsets, columns and weights of every pair, x, y, diagonal and is_unknown per row.
  const double streamed = double(A.pair_count()) * (sizeof(std::uint32_t) + sizeof(Real)) +
                          double(lat.n) * (sizeof(std::size_t) + 3 * sizeof(Real) + 1);
  state.counters["streamed_bytes_per_s"] =
      benchmark::Counter(streamed * double(state.iterations()), benchmark::Counter::kIsRate,
                         benchmark::Counter::kIs1024);
}

/// Building the cached operator: two passes over the neighbour lists of the unknown rows.
template <int Dim>
void BM_cached_operator_setup(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const auto x = lat.positions();
  std::size_t pairs = 0;
  for (auto _ : state) {
    const mps::CachedPressureOperator<Dim> A(lat.neighbors, x, lat.is_unknown, lat.diagonal,
                                             lat.re_laplacian(), lat.weight());
    pairs = A.pair_count();
    benchmark::DoNotOptimize(pairs);
  }
  state.SetItemsProcessed(
      static_cast<std::int64_t>(state.iterations() * 2 * lat.unknown_row_pairs));
  common_counters(state, lat,
                  lat.registry_bpp() + lat.cells_bpp() + lat.neighbors_bpp() + lat.system_bpp() +
                      Lattice<Dim>::cached_operator_bpp(pairs, lat.n));
}

/// One full Jacobi-PCG solve (relative residual 1e-8) from zero of A p = A p_h, p_h hydrostatic,
/// with the cached operator (the engine's default). Pairs: one product per iteration and one
/// for the initial residual.
template <int Dim>
void BM_pcg(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const mps::CachedPressureOperator<Dim> A(lat.neighbors, lat.positions(), lat.is_unknown,
                                           lat.diagonal, lat.re_laplacian(), lat.weight());
  const mps::JacobiPreconditioner M(lat.diagonal);
  std::vector<Real> b(lat.n), x(lat.n);
  A.apply(lat.hydrostatic, b);
  mps::SolverOptions options = lat.options.solver;
  std::int64_t iterations = 0;
  mps::SolverReport report;
  for (auto _ : state) {
    std::fill(x.begin(), x.end(), Real(0));
    report = mps::conjugate_gradient(A, M, std::span<const Real>(b), std::span<Real>(x), options);
    iterations += report.iterations;
  }
  state.SetItemsProcessed(
      static_cast<std::int64_t>((iterations + state.iterations()) * std::int64_t(A.pair_count())));
  common_counters(state, lat,
                  lat.registry_bpp() + lat.cells_bpp() + lat.neighbors_bpp() + lat.system_bpp() +
                      Lattice<Dim>::cached_operator_bpp(A.pair_count(), lat.n) +
                      6 * sizeof(Real));  // b, x and the CG vectors r, z, p, q
  state.counters["cg_iterations"] = double(report.iterations);
  state.counters["converged"] = report.converged ? 1 : 0;
  state.counters["seconds_per_cg_iteration"] = benchmark::Counter(
      double(iterations), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// --- whole step ---------------------------------------------------------------------------

/// One Simulation::step of the full tank (settling under gravity from rest; CFL-driven dt,
/// default options), after one untimed warm-up step (the first solve starts from zero pressure,
/// later ones from the previous step's).
/// Pairs are estimated from the lattice: the 2 x candidates of each neighbour build, the
/// Dim + 3 passes over fluid rows (viscosity per axis, collision, gradient twice), number
/// density, 3 passes over unknown rows (diagonal, cached set-up) and one cached product per
/// CG iteration (+1). OperatorPrecision: of the cached operator's stored weights
/// (SolverOptions::operator_precision: the default single in BM_step, double in
/// BM_step_double_operator).
template <int Dim, mps::Precision OperatorPrecision = mps::SolverOptions{}.operator_precision>
void BM_step(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  mps::Options options;
  options.threads = g_threads;
  options.solver.operator_precision = OperatorPrecision;
  constexpr std::size_t weight_bytes =
      OperatorPrecision == mps::Precision::single_precision ? sizeof(float) : sizeof(Real);
  mps::Simulation<Dim> simulation(lat.scene, options);
  simulation.step();
  const double cached_pairs = double(lat.cached_pairs);
  double pairs = 0;
  double cg_iterations = 0;
  mps::StageTimes stages;
  for (auto _ : state) {
    const mps::StepReport report = simulation.step();
    pairs += double(report.neighbor_builds) * 2 * double(lat.candidates) +
             double(Dim + 3) * double(lat.fluid_row_pairs) + double(lat.neighbors.pair_count()) +
             3 * double(lat.unknown_row_pairs) + (report.solver.iterations + 1) * cached_pairs;
    cg_iterations += report.solver.iterations;
    stages.neighbors += report.seconds.neighbors;
    stages.explicit_forces += report.seconds.explicit_forces;
    stages.collision += report.seconds.collision;
    stages.number_density += report.seconds.number_density;
    stages.pressure_solve += report.seconds.pressure_solve;
    stages.correction += report.seconds.correction;
    stages.checks += report.seconds.checks;
  }
  const double steps = double(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(pairs));
  // Held during the solve: the registry and its saved copy, cell and neighbour lists, the
  // cached operator, is_unknown, diagonal, source, solution and the CG vectors r, z, p, q.
  common_counters(state, lat,
                  2 * lat.registry_bpp() + lat.cells_bpp() + lat.neighbors_bpp() +
                      lat.system_bpp() +
                      Lattice<Dim>::cached_operator_bpp(lat.cached_pairs, lat.n, weight_bytes) +
                      6 * sizeof(Real));
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(double(lat.n) * steps, benchmark::Counter::kIsRate);
  state.counters["cg_iterations"] = cg_iterations / steps;
  // Shares of the step's own stage clocks (StepReport::seconds).
  const double total = std::max(stages.total(), 1e-300);
  state.counters["share_neighbors"] = stages.neighbors / total;
  state.counters["share_pressure_solve"] = stages.pressure_solve / total;
}

// --- memory bandwidth ---------------------------------------------------------------------

/// STREAM triad a = b + s c over three arrays of 2^24 doubles (128 MiB each, far beyond the
/// caches) on range(0) threads; bytes counted as STREAM does (24 per element: two reads, one
/// write; the write-allocate read of a is not counted).
void BM_triad(benchmark::State& state) {
  const std::size_t n = std::size_t(1) << 24;
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  std::vector<double> a, b, c;
  arena.execute([&] {
    a.resize(n);
    b.resize(n);
    c.resize(n);
    mps::parallel::for_each_index(n, [&](std::size_t i) {
      a[i] = 0;
      b[i] = 1.0 + double(i % 7);
      c[i] = 2.0;
    });
  });
  const double s = 3.0;
  for (auto _ : state) {
    arena.execute([&] {
      mps::parallel::for_each_index(n / 1024, [&](std::size_t block) {
        double* __restrict pa = a.data() + block * 1024;
        const double* __restrict pb = b.data() + block * 1024;
        const double* __restrict pc = c.data() + block * 1024;
        for (std::size_t i = 0; i < 1024; ++i)
          pa[i] = pb[i] + s * pc[i];
      });
    });
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * 3 * sizeof(double) * n));
  state.counters["threads"] = double(state.range(0));
}

/// Read bandwidth: the sum of one array of 2^25 doubles (256 MiB) on range(0) threads, 8 bytes
/// per element. The cached matvec is read-dominated (one write per row, 12 read bytes per
/// pair), so this is its roofline rather than the triad's mix of reads and writes.
void BM_read(benchmark::State& state) {
  const std::size_t n = std::size_t(1) << 25;
  const std::size_t blocks = n / 4096;
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  std::vector<double> a, partial(blocks);
  arena.execute([&] {
    a.resize(n);
    mps::parallel::for_each_index(n, [&](std::size_t i) { a[i] = 1.0 + double(i % 5); });
  });
  for (auto _ : state) {
    arena.execute([&] {
      mps::parallel::for_each_index(blocks, [&](std::size_t block) {
        const double* __restrict pa = a.data() + block * 4096;
        double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
        for (std::size_t i = 0; i < 4096; i += 4) {
          s0 += pa[i];
          s1 += pa[i + 1];
          s2 += pa[i + 2];
          s3 += pa[i + 3];
        }
        partial[block] = (s0 + s1) + (s2 + s3);
      });
    });
    benchmark::DoNotOptimize(partial.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * sizeof(double) * n));
  state.counters["threads"] = double(state.range(0));
}

/// One round of the pattern of a small CG solve: range(0) passes of serial work on one thread
/// (each pass 2,000 multiply-adds, a fraction of a microsecond; a coarse level, a set-up step)
/// and then one loop over 6,400 doubles, the size of the 2D reference case, whose work is a
/// microsecond or two. Loops (range(1)): 0 the loop serial too (the baseline), 1
/// parallel::for_each_index on oneTBB, 2 a LoopTeam's. The difference to the baseline is what
/// a join costs after serial work of that length (docs/performance.md, "The 2D target").
void BM_join_after_serial(benchmark::State& state) {
  const auto passes = static_cast<int>(state.range(0));
  const auto loops = state.range(1);
  std::vector<double> serial(2000, 1.0), vector(6400, 1.0);
  const auto serial_part = [&] {
    for (int pass = 0; pass < passes; ++pass)
      for (double& value : serial)
        value = value * 1.0000001 + 1e-9;
    benchmark::DoNotOptimize(serial.data());
  };
  const auto body = [&](std::size_t i) { vector[i] = vector[i] * 1.0000001 + 1e-9; };
  const auto rounds = [&](const auto& loop) {
    for (auto _ : state) {
      serial_part();
      loop();
      benchmark::ClobberMemory();
    }
  };
  tbb::task_arena arena(std::max(1, g_threads > 0 ? g_threads : 2));
  arena.execute([&] {
    if (loops == 0) {
      rounds([&] {
        for (std::size_t i = 0; i < vector.size(); ++i)
          body(i);
      });
    } else if (loops == 1) {
      rounds([&] { mps::parallel::for_each_index(vector.size(), body); });
    } else {
      mps::parallel::LoopTeam::run([&](mps::parallel::LoopTeam& team) {
        rounds([&] { team.for_each_index(vector.size(), body); });
      });
    }
  });
  state.counters["threads"] = double(arena.max_concurrency());
}

// --- SIMD against width 1 -------------------------------------------------------------------
// The kernels of simd/interaction_kernels.hpp at batch width W = 1 (the scalar path) and at the
// native width of the compile target, registered next to each other so that one run measures
// both under the same load.

/// Eq. (4) at every fluid and wall particle: number_density_row<W>.
template <int Dim, std::size_t W>
void BM_simd_number_density(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const auto x = lat.positions();
  const auto kind = std::as_const(lat.store).kind();
  const Real re = lat.re_number_density();
  std::vector<Real> n(lat.n);
  for (auto _ : state) {
    mps::parallel::for_each_index(lat.n, [&](std::size_t i) {
      n[i] = kind[i] == mps::ParticleKind::dummy
                 ? Real(0)
                 : mps::simd::number_density_row<W, Dim>(x, i, lat.neighbors.neighbors(i), re);
    });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(
      static_cast<std::int64_t>(state.iterations() * lat.neighbors.pair_count()));
  state.counters["width"] = double(W);
}

/// Times row(i) at every fluid particle of `lat`, in parallel, with the fluid rows' pairs as
/// the items (the SIMD kernels of the fluid-only stages).
template <std::size_t W, class Lattice, class Row>
void time_fluid_rows(benchmark::State& state, const Lattice& lat, const Row& row) {
  const auto kind = std::as_const(lat.store).kind();
  for (auto _ : state) {
    mps::parallel::for_each_index(lat.n, [&](std::size_t i) {
      if (kind[i] == mps::ParticleKind::fluid)
        row(i);
    });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * lat.fluid_row_pairs));
  state.counters["width"] = double(W);
}

/// The pressure gradient eq. (6) with P_min subtracted and the corrective matrix's moment at
/// every fluid particle, as the correction stage sums them: gradient_sums_row<W> over the part
/// of each row within re (dummies excluded; the field: the hydrostatic pressure).
template <int Dim, std::size_t W>
void BM_simd_gradient(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const auto x = lat.positions();
  const auto kind = std::as_const(lat.store).kind();
  const auto pressure = std::as_const(lat.store).pressure();
  const Real re = lat.re_number_density();
  const auto counts = [&](std::uint32_t j) { return kind[j] != mps::ParticleKind::dummy; };
  const Real n0 = lat.constants.n0_number_density;
  std::array<std::vector<Real>, Dim> gradient;
  for (auto& g : gradient)
    g.assign(lat.n, 0);
  time_fluid_rows<W>(state, lat, [&](std::size_t i) {
    const auto g = mps::simd::gradient_sums_row<W, Dim, true>(
                       x, pressure.data(), i, lat.neighbors.neighbors_within(i, re), re, counts)
                       .gradient(n0);
    for (int d = 0; d < Dim; ++d)
      gradient[d][i] = g[d];
  });
}

/// A velocity field for the divergence kernels: the hydrostatic pressure in every component.
template <int Dim>
std::array<std::span<const Real>, Dim> hydrostatic_velocity(const Lattice<Dim>& lat) {
  std::array<std::span<const Real>, Dim> u;
  for (auto& component : u)
    component = std::as_const(lat.store).pressure();
  return u;
}

/// The velocity divergence of the mixed source term at every fluid particle, as the pressure
/// stage sums it: velocity_divergence_sum_row<W> over the part of each row within re (dummies
/// excluded; the field: the hydrostatic pressure in every component).
template <int Dim, std::size_t W>
void BM_simd_divergence(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const auto x = lat.positions();
  const auto kind = std::as_const(lat.store).kind();
  const Real re = lat.re_number_density();
  const auto u = hydrostatic_velocity(lat);
  const auto counts = [&](std::uint32_t j) { return kind[j] != mps::ParticleKind::dummy; };
  std::vector<Real> divergence(lat.n, 0);
  time_fluid_rows<W>(state, lat, [&](std::size_t i) {
    divergence[i] = mps::simd::velocity_divergence_sum_row<W, Dim>(
        x, u, i, lat.neighbors.neighbors_within(i, re), re, counts);
  });
}

/// Eq. (4) and the mixed source term's velocity divergence at every fluid particle at the
/// engine's widths: in two scans of each row (number_density_row, then
/// velocity_divergence_sum_row; Passes = 2) or in the one scan compute_number_density makes
/// (number_density_and_divergence_row; Passes = 1). Side by side, the ratio is what the shared
/// scan saves.
template <int Dim, int Passes>
void BM_density_and_divergence(benchmark::State& state) {
  constexpr std::size_t density_width = mps::simd::number_density_width<Dim>;
  constexpr std::size_t width = mps::simd::engine_width;
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const auto x = lat.positions();
  const auto kind = std::as_const(lat.store).kind();
  const Real re = lat.re_number_density();
  const auto u = hydrostatic_velocity(lat);
  const auto counts = [&](std::uint32_t j) { return kind[j] != mps::ParticleKind::dummy; };
  std::vector<Real> density(lat.n, 0), divergence(lat.n, 0);
  time_fluid_rows<width>(state, lat, [&](std::size_t i) {
    const auto row = lat.neighbors.neighbors_within(i, re);
    if constexpr (Passes == 2) {
      density[i] = mps::simd::number_density_row<density_width, Dim>(x, i, row, re);
      divergence[i] = mps::simd::velocity_divergence_sum_row<width, Dim>(x, u, i, row, re, counts);
    } else {
      const auto sums =
          mps::simd::number_density_and_divergence_row<density_width, width, Dim, true>(
              x, u, i, row, re, counts);
      density[i] = sums.number_density;
      divergence[i] = sums.divergence_sum;
    }
  });
  state.counters["passes"] = double(Passes);
}

/// The viscous Laplacian eq. (7) of all Dim velocity components in one pass at every fluid
/// particle: vector_laplacian_sum_row<W> (the field: the hydrostatic pressure in every component).
template <int Dim, std::size_t W>
void BM_simd_viscous(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const auto x = lat.positions();
  const auto kind = std::as_const(lat.store).kind();
  const Real re = lat.re_laplacian();
  mps::PositionColumns<Dim> phi;
  for (int d = 0; d < Dim; ++d)
    phi[d] = lat.hydrostatic;
  std::array<std::vector<Real>, Dim> out;
  for (auto& o : out)
    o.assign(lat.n, 0);
  time_fluid_rows<W>(state, lat, [&](std::size_t i) {
    const auto sum =
        mps::simd::vector_laplacian_sum_row<W, Dim>(x, phi, i, lat.neighbors.neighbors(i), re);
    for (int d = 0; d < Dim; ++d)
      out[d][i] = sum[d];
  });
}

/// The cached Laplacian matvec y = A x on compressed rows with weights stored as Weight (double,
/// or float: 8 bytes per pair instead of 12); x, y and the sums stay double.
template <int Dim, std::size_t W, class Weight>
void BM_simd_matvec(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const mps::CachedPressureOperator<Dim> A(lat.neighbors, lat.positions(), lat.is_unknown,
                                           lat.diagonal, lat.re_laplacian(), lat.weight());
  std::vector<std::size_t> offsets(lat.n + 1, 0);
  std::vector<std::uint32_t> columns;
  std::vector<Weight> weights;
  for (std::size_t i = 0; i < lat.n; ++i) {
    const auto c = A.row_columns(i);
    const auto w = A.row_weights(i);
    columns.insert(columns.end(), c.begin(), c.end());
    for (const Real value : w)
      weights.push_back(static_cast<Weight>(value));
    offsets[i + 1] = columns.size();
  }
  std::vector<Real> y(lat.n);
  const Real* x = lat.hydrostatic.data();
  for (auto _ : state) {
    mps::parallel::for_each_index(lat.n, [&](std::size_t i) {
      const std::size_t begin = offsets[i];
      const Real off = mps::simd::row_dot<W>(weights.data() + begin, columns.data() + begin,
                                             offsets[i + 1] - begin, x);
      y[i] = lat.is_unknown[i] ? lat.diagonal[i] * x[i] - off : Real(0);
    });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * A.pair_count()));
  state.counters["width"] = double(W);
  state.counters["weight_bytes"] = double(sizeof(Weight));
}

/// One IC(0)-PCG solve from zero to 1e-8 (as BM_pcg, with the engine's 2D preconditioner), the
/// factor stored in double or rounded to float (SolverOptions::preconditioner_precision); the
/// factorisation is timed too, as every step pays it.
template <int Dim, bool SingleFactor>
void BM_pcg_ic(benchmark::State& state) {
  auto& lat = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
  const mps::CachedPressureOperator<Dim> A(lat.neighbors, lat.positions(), lat.is_unknown,
                                           lat.diagonal, lat.re_laplacian(), lat.weight());
  std::vector<Real> b(lat.n), x(lat.n), exact(lat.n);
  A.apply(lat.hydrostatic, b);
  const mps::SolverOptions options = lat.options.solver;
  mps::IncompleteCholeskyOptions ic;
  ic.single_precision_factor = SingleFactor;
  mps::IncompleteCholeskyPreconditioner M;
  std::int64_t iterations = 0;
  mps::SolverReport report;
  for (auto _ : state) {
    M.factorize(A, ic);
    std::fill(x.begin(), x.end(), Real(0));
    report = mps::conjugate_gradient(A, M, std::span<const Real>(b), std::span<Real>(x), options);
    iterations += report.iterations;
  }
  // Error against the manufactured solution, relative to its largest value.
  Real error = 0, scale = 0;
  for (std::size_t i = 0; i < lat.n; ++i) {
    error = std::max(error, std::abs(x[i] - lat.hydrostatic[i]));
    scale = std::max(scale, std::abs(lat.hydrostatic[i]));
  }
  state.SetItemsProcessed(
      static_cast<std::int64_t>((iterations + state.iterations()) * std::int64_t(A.pair_count())));
  state.counters["cg_iterations"] = double(report.iterations);
  state.counters["converged"] = report.converged ? 1 : 0;
  state.counters["relative_residual"] = report.relative_residual;
  state.counters["max_error_over_max_p"] = error / scale;
}

void register_simd() {
  constexpr std::size_t native = mps::simd::native_width<Real>;
  struct SimdCase {
    std::string name;
    void (*kernel)(benchmark::State&);
  };
  const SimdCase cases[] = {
      {"BM_simd_number_density/2D/W:1", BM_simd_number_density<2, 1>},
      {"BM_simd_number_density/2D/W:native", BM_simd_number_density<2, native>},
      {"BM_simd_number_density/3D/W:1", BM_simd_number_density<3, 1>},
      {"BM_simd_number_density/3D/W:native", BM_simd_number_density<3, native>},
      {"BM_simd_gradient/2D/W:1", BM_simd_gradient<2, 1>},
      {"BM_simd_gradient/2D/W:native", BM_simd_gradient<2, native>},
      {"BM_simd_gradient/3D/W:1", BM_simd_gradient<3, 1>},
      {"BM_simd_gradient/3D/W:native", BM_simd_gradient<3, native>},
      {"BM_simd_divergence/2D/W:1", BM_simd_divergence<2, 1>},
      {"BM_simd_divergence/2D/W:native", BM_simd_divergence<2, native>},
      {"BM_simd_divergence/3D/W:1", BM_simd_divergence<3, 1>},
      {"BM_simd_divergence/3D/W:native", BM_simd_divergence<3, native>},
      {"BM_density_and_divergence/2D/passes:2", BM_density_and_divergence<2, 2>},
      {"BM_density_and_divergence/2D/passes:1", BM_density_and_divergence<2, 1>},
      {"BM_density_and_divergence/3D/passes:2", BM_density_and_divergence<3, 2>},
      {"BM_density_and_divergence/3D/passes:1", BM_density_and_divergence<3, 1>},
      {"BM_simd_viscous/2D/W:1", BM_simd_viscous<2, 1>},
      {"BM_simd_viscous/2D/W:native", BM_simd_viscous<2, native>},
      {"BM_simd_viscous/3D/W:1", BM_simd_viscous<3, 1>},
      {"BM_simd_viscous/3D/W:native", BM_simd_viscous<3, native>},
      {"BM_simd_matvec/2D/double/W:1", BM_simd_matvec<2, 1, double>},
      {"BM_simd_matvec/2D/double/W:native", BM_simd_matvec<2, native, double>},
      {"BM_simd_matvec/2D/float/W:1", BM_simd_matvec<2, 1, float>},
      {"BM_simd_matvec/2D/float/W:native", BM_simd_matvec<2, native, float>},
      {"BM_simd_matvec/3D/double/W:1", BM_simd_matvec<3, 1, double>},
      {"BM_simd_matvec/3D/double/W:native", BM_simd_matvec<3, native, double>},
      {"BM_simd_matvec/3D/float/W:1", BM_simd_matvec<3, 1, float>},
      {"BM_simd_matvec/3D/float/W:native", BM_simd_matvec<3, native, float>},
      {"BM_pcg_ic/2D/factor:double", BM_pcg_ic<2, false>},
      {"BM_pcg_ic/2D/factor:float", BM_pcg_ic<2, true>},
  };
  for (std::int64_t n : {10000, 100000, 1000000}) {
    for (const auto& c : cases) {
      auto* b = benchmark::RegisterBenchmark(c.name.c_str(), c.kernel);
      b->Arg(n)->ArgName("N")->UseRealTime()->Unit(benchmark::kMillisecond);
      if (!g_min_time_flag)
        b->MinTime(n == 1000000 ? 1.0 : 0.3);
    }
  }
}

// --- registration -------------------------------------------------------------------------

using Kernel = void (*)(benchmark::State&);

struct Case {
  const char* name;
  Kernel kernel2;
  Kernel kernel3;
  /// Fixed iteration counts for 1e6 particles (2D, 3D); 0: let the library choose.
  int iterations_1e6_2d;
  int iterations_1e6_3d;
};

void register_all() {
  const Case cases[] = {
      {"BM_cell_list_unsorted", BM_cell_list_unsorted<2>, BM_cell_list_unsorted<3>, 5, 3},
      {"BM_cell_list", BM_cell_list<2>, BM_cell_list<3>, 5, 3},
      {"BM_morton_permute", BM_morton_permute<2>, BM_morton_permute<3>, 5, 3},
      {"BM_neighbor_list", BM_neighbor_list<2>, BM_neighbor_list<3>, 3, 1},
      {"BM_number_density", BM_number_density<2>, BM_number_density<3>, 5, 2},
      {"BM_matvec_matrix_free", BM_matvec_matrix_free<2>, BM_matvec_matrix_free<3>, 5, 2},
      {"BM_matvec_cached", BM_matvec_cached<2>, BM_matvec_cached<3>, 10, 3},
      {"BM_cached_operator_setup", BM_cached_operator_setup<2>, BM_cached_operator_setup<3>, 3, 1},
      {"BM_gradient", BM_gradient<2>, BM_gradient<3>, 5, 2},
      {"BM_pcg", BM_pcg<2>, BM_pcg<3>, 1, 1},
      {"BM_step", BM_step<2>, BM_step<3>, 1, 1},
      {"BM_step_double_operator", BM_step<2, mps::Precision::double_precision>,
       BM_step<3, mps::Precision::double_precision>, 1, 1},
  };
  for (const auto& c : cases) {
    for (int dim : {2, 3}) {
      const std::string base = std::string(c.name) + (dim == 2 ? "/2D" : "/3D");
      for (std::int64_t n : {10000, 100000, 1000000}) {
        auto* b = benchmark::RegisterBenchmark(base.c_str(), dim == 2 ? c.kernel2 : c.kernel3);
        b->Arg(n)->ArgName("N")->UseRealTime()->Unit(benchmark::kMillisecond);
        const int fixed = dim == 2 ? c.iterations_1e6_2d : c.iterations_1e6_3d;
        if (g_min_time_flag)
          continue;
        if (n == 1000000 && fixed > 0) {
          b->Iterations(fixed);
        } else {
          b->MinTime(0.3);
        }
      }
    }
  }
  benchmark::RegisterBenchmark("BM_triad", BM_triad)
      ->Arg(1)
      ->Arg(2)
      ->ArgName("threads")
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  for (const std::int64_t passes : {0, 5, 20, 50, 200, 1000}) {
    for (const std::int64_t loops : {0, 1, 2}) {
      benchmark::RegisterBenchmark("BM_join_after_serial", BM_join_after_serial)
          ->Args({passes, loops})
          ->ArgNames({"serial_passes", "loops"})
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::RegisterBenchmark("BM_read", BM_read)
      ->Arg(1)
      ->Arg(2)
      ->ArgName("threads")
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  // Our own flag first: --mps_threads=N.
  std::vector<char*> args;
  for (int k = 0; k < argc; ++k) {
    if (std::strncmp(argv[k], "--mps_threads=", 14) == 0) {
      g_threads = std::atoi(argv[k] + 14);
    } else {
      if (std::strncmp(argv[k], "--benchmark_min_time", 20) == 0)
        g_min_time_flag = true;
      args.push_back(argv[k]);
    }
  }
  int count = static_cast<int>(args.size());
  std::optional<tbb::global_control> limit;
  if (g_threads > 0)
    limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(g_threads));
  register_all();
  register_simd();
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data()))
    return 1;
  benchmark::AddCustomContext(
      "mps_threads",
      std::to_string(g_threads > 0 ? g_threads : tbb::this_task_arena::max_concurrency()));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
