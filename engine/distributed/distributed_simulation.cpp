/// @brief The distributed step: the one-process stages over own rows and ghosts, with the ghost
/// refreshes, the global decisions (time step, rebuilds, the guard) and the distributed pressure
/// solve between them; migration, rebalancing and the halo at every list rebuild.
#include "distributed/distributed_simulation.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>

#include <tbb/task_arena.h>

#include "distributed/distributed_output.hpp"
#include "distributed/distributed_pressure.hpp"
#include "distributed/halo.hpp"
#include "distributed/morton_decomposition.hpp"
#include "distributed/particle_migration.hpp"
#include "editing/fluid_edits.hpp"
#include "io/checkpoint_state.hpp"
#include "mps/error.hpp"
#include "mps/probes.hpp"
#include "neighbors/neighbor_cache.hpp"
#include "operators/lattice_constants.hpp"
#include "scene/memory_estimate.hpp"
#include "scene/particle_builder.hpp"
#include "scene/scene_domain.hpp"
#include "scene/validation.hpp"
#include "scheme/dry_surface_walls.hpp"
#include "scheme/pressure_solve.hpp"
#include "scheme/stage_timer.hpp"
#include "scheme/stages.hpp"
#include "scheme/step_guard.hpp"
#include "scheme/wall_containment.hpp"
#include "storage/particle_store.hpp"

namespace mps::distributed {
namespace {

/// The one-process checks, then the features whose stages are not distributed yet.
template <int Dim>
const Scene<Dim>& checked(const Scene<Dim>& scene, const Options& options) {
  validate(scene, options);
  check_memory_budget(scene, options);
  if (!scene.moving_walls.empty()) {
    throw InputError("moving_walls", std::to_string(scene.moving_walls.size()) + " walls",
                     "a distributed run does not move walls yet");
  }
  if (!scene.permeable_regions.empty()) {
    throw InputError("permeable_regions", std::to_string(scene.permeable_regions.size()),
                     "a distributed run has no permeable drag yet");
  }
  if (options.scheme.wall_model != WallModel::particles)
    throw InputError("scheme.wall_model", "distance_field",
                     "a distributed run has particle walls only");
  if (!options.solver.cache_weights)
    throw InputError("solver.cache_weights", "false",
                     "the distributed pressure solve needs the cached rows");
  return scene;
}

/// Own rows keep their order between rebuilds; the lists never re-sort storage (the ghosts must
/// stay after the own rows): the rebuild sorts the own rows itself.
Options without_resort(Options options) {
  options.resort_interval = 0;
  return options;
}

}  // namespace

template <int Dim>
struct DistributedSimulation<Dim>::Impl {
  Impl(const Communicator& comm_in, const Scene<Dim>& scene_in, const Options& options_in)
      : comm(comm_in),
        scene(checked(scene_in, options_in)),
        caller_options(options_in),
        options(without_resort(options_in)),
        resort_interval(options_in.resort_interval),
        arena(options_in.threads > 0 ? options_in.threads : tbb::task_arena::automatic),
        constants(lattice_constants<Dim>(scene.l0, options.re_number_density * scene.l0,
                                         laplacian_radius(options, Dim) * scene.l0)),
        domain(scene_domain(scene, options)),
        grid(cell_grid(domain)),
        neighbors(grid, domain.cell_size, scene.l0, options),
        guard(scene, domain, options.guard),
        containment(scene, domain, options.restitution),
        decomposition(grid, {}) {
    static constexpr const char* axis[] = {"x", "y", "z"};
    for (int d = 0; d < Dim; ++d) {
      motion_columns.push_back(
          particles.columns().column_index(std::string("position_") + axis[d]));
      motion_columns.push_back(
          particles.columns().column_index(std::string("velocity_") + axis[d]));
    }
    density_columns = {particles.columns().column_index("number_density"),
                       particles.columns().column_index("condition")};
    pressure_columns = {particles.columns().column_index("pressure")};
    arena.execute([&] {
      // Every rank builds the scene and keeps its share, balanced by particle count at the start
      // (the first rebuild measures the rows' cost).
      build_particles(scene, options, particles);
      scene_fingerprint_as_built = mps::scene_fingerprint(scene);
      // Every rank marks every dry wall on the whole store, as one process does (by id), then
      // keeps its share.
      record_dry_surface_walls();
      take_share_of_whole_store();
    });
    saved = particles.columns();  // the same columns, for the state before each step
  }

  /// Of a store that holds every particle (every rank the same): this rank's share, balanced by
  /// particle count (the first rebuild measures the rows' cost), and its halo and lists.
  void take_share_of_whole_store() {
    total_particles = particles.size();
    lists_describe_rows = false;
    const std::vector<std::uint32_t> unit_costs(particles.size(), 1);
    decomposition = balanced_split(unit_costs);
    keep_owned_particles(comm, decomposition, particles);
    owned = particles.size();
    StepReport report;
    rebuild(report);
  }

  StepContext<Dim> context() {
    return StepContext<Dim>{particles, neighbors.lists(), options,   scene.fluid, scene.gravity,
                            constants, scene.l0,          workspace, nullptr};
  }

  /// As the one-process simulation: the dry walls, recorded by id, get no list while dry.
  void record_dry_surface_walls() {
    mps::record_dry_surface_walls(neighbors, particles, [&] { return context(); });
    rebuild_due = true;
  }

  /// The ghosts' columns := their owners'.
  void refresh(const std::vector<std::size_t>& columns) {
    exchange.refresh_columns(comm, halo, particles.columns(), columns);
  }

  /// Lists are rebuilt on every rank once any own particle moved half the skin (Verlet), or
  /// when the rows changed; a rebuild migrates, rebalances and refreshes the halo first.
  void refresh_lists(StepReport& report) {
    Real moved = 0;
    if (!rebuild_due) {
      for (std::size_t i = 0; i < owned; ++i) {
        Real s = 0;
        for (int d = 0; d < Dim; ++d) {
          const Real delta = particles.position(d)[i] - built_at[d][i];
          s += delta * delta;
        }
        moved = std::max(moved, s);
      }
    }
    const Real largest =
        rebuild_due ? std::numeric_limits<Real>::infinity() : std::sqrt(comm.max(moved));
    if (2 * largest <= options.neighbor_skin * scene.l0)
      return;
    rebuild(report);
  }

  void rebuild(StepReport& report) {
    // The cost of a row is its list's length (the pair loops' work) plus one.
    std::vector<std::uint32_t> costs(owned, 1);
    // Every rank's lists must describe its rows (not so before the first build, nor after a
    // restore): decided together, since the balance is collective.
    const bool measured = comm.min(lists_describe_rows ? 1.0 : 0.0) > 0;
    if (measured) {
      for (std::size_t i = 0; i < owned; ++i)
        costs[i] += static_cast<std::uint32_t>(neighbors.lists().neighbors(i).size());
    }
    particles.columns().resize(owned);  // the ghosts go; the halo is built anew
    if (measured) {
      const double cost = std::accumulate(costs.begin(), costs.end(), 0.0);
      imbalance = cost_imbalance(comm, cost);
      if (imbalance > 1 + options.distributed.rebalance_threshold) {
        decomposition = balanced_split(costs);
        ++rebalances;
      }
    }
    migrate_particles(comm, decomposition, particles);
    // Own rows into Morton order every resort_interval builds, as one process re-sorts.
    if (resort_interval > 0 && rebuilds % static_cast<std::size_t>(resort_interval) == 0)
      sort_own_rows();
    ++rebuilds;
    owned = particles.size();
    halo = append_ghosts(comm, decomposition, halo_width(), particles);
    // Only own rows need lists: every stage's result at a ghost row is overwritten by the
    // refresh that follows it.
    neighbors.limit_lists_to(owned);
    neighbors.invalidate();
    neighbors.refresh(particles, report);
    for (int d = 0; d < Dim; ++d) {
      const auto x = std::as_const(particles).position(d);
      built_at[d].assign(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(owned));
    }
    rebuild_due = false;
    lists_describe_rows = true;
  }

  /// The subdomains that balance `costs` (one per own row) in options.distributed.decomposition's
  /// order. Collective.
  MortonDecomposition<Dim> balanced_split(std::span<const std::uint32_t> costs) const {
    const DistributedDecomposition order = options.distributed.decomposition;
    if (order == DistributedDecomposition::automatic)
      return MortonDecomposition<Dim>::least_interface(comm, grid, particles.positions(), costs,
                                                       halo_width());
    // morton, x_slabs, ... follow automatic in the order of CellOrder.
    const auto cell_order = static_cast<CellOrder>(static_cast<int>(order) - 1);
    return MortonDecomposition<Dim>::balanced(comm, grid, particles.positions(), costs, cell_order);
  }

  /// Own rows in Morton order of their cells, ties by id: the same order whatever the order
  /// the particles arrived in.
  void sort_own_rows() {
    const std::size_t n = particles.size();
    std::vector<std::uint64_t> keys(n);
    for (std::size_t i = 0; i < n; ++i)
      keys[i] = morton_code<Dim>(grid.cell_of(particles.position_of(i)));
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    const auto id = std::as_const(particles).id();
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return keys[a] != keys[b] ? keys[a] < keys[b] : id[a] < id[b];
    });
    particles.columns().permute(order);
  }

  /// The lists' radius (the largest radius plus the skin): every pair of an own row. CMPS's
  /// gradient also reads each neighbour's minimum over its own neighbours within re, so its
  /// halo reaches re further.
  Real halo_width() const {
    const bool cmps = options.scheme.gradient == GradientModel::cmps;
    return domain.cell_size + (cmps ? options.re_number_density * scene.l0 : Real(0));
  }

  template <class Count>
  std::size_t own_sum(const Count& count) const {
    std::uint64_t local = 0;
    for (std::size_t i = 0; i < owned; ++i)
      local += count(i);
    return static_cast<std::size_t>(comm.sum(local));
  }

  void attempt(StepReport& report, Real dt_cap) {
    auto& seconds = report.seconds;
    StageTimer timer;
    // Each stage's lap, and the same less its time in MPI into `busy`.
    double in_mpi = comm.seconds_in_mpi();
    const auto lap = [&](double StageTimes::*stage) {
      const double seconds_of_stage = timer.lap();
      const double now_in_mpi = comm.seconds_in_mpi();
      busy.*stage += seconds_of_stage - (now_in_mpi - in_mpi);
      in_mpi = now_in_mpi;
      return seconds_of_stage;
    };
    arena.execute([&] {
      refresh_lists(report);
      seconds.neighbors += lap(&StageTimes::neighbors);
      TimeStepChoice choice = choose_time_step(context());
      // The whole run's step: the smallest rank's, with that rank's reason.
      const Real dt = comm.min(choice.dt);
      const int chooser = static_cast<int>(comm.min(choice.dt == dt ? comm.rank() : comm.size()));
      long long limit = static_cast<long long>(choice.limit);
      comm.broadcast(limit, chooser);
      choice.limit = static_cast<TimeStepLimit>(limit);
      choice.dt = dt;
      choice.max_speed = comm.max(choice.max_speed);
      choice = capped_choice(choice, dt_cap, report);
      explicit_forces_and_move(context(), choice.dt);  // eqs. (9)-(10)
      refresh(motion_columns);
      seconds.explicit_forces += lap(&StageTimes::explicit_forces);
      refresh_lists(report);  // neighbours at r*
      seconds.neighbors += lap(&StageTimes::neighbors);
      collide(context(), choice.dt);
      refresh(motion_columns);
      report.collisions = own_sum([&](std::size_t i) { return workspace.counts[i]; });
      seconds.collision += lap(&StageTimes::collision);
      refresh_lists(report);
      seconds.neighbors += lap(&StageTimes::neighbors);
      const auto ctx = context();
      const NumberDensityResult density = compute_number_density(ctx);  // n*, eq. (4)
      set_pressure_conditions(ctx);
      refresh(density_columns);
      report.free_surface_particles = own_sum([&](std::size_t i) {
        return particles.condition()[i] == PressureCondition::free_surface ? 1u : 0u;
      });
      seconds.number_density += lap(&StageTimes::number_density);
      PressureSystem& system = workspace.pressure_system;
      assemble_pressure_system(ctx, density, choice.dt, system);  // eq. (13)
      const DistributedPressureResult pressure =
          solve_distributed_pressure(comm, halo, ctx, system);
      extrapolate_dummy_pressure(ctx);
      refresh(pressure_columns);
      report.solver = pressure.solver;
      cg_totals.iterations += static_cast<std::size_t>(pressure.solver.iterations);
      cg_totals.halo_refreshes += pressure.counts.halo_refreshes;
      cg_totals.reductions += pressure.counts.reductions;
      cg_totals.halo_bytes += pressure.counts.halo_bytes;
      report.pressure_unknowns =
          static_cast<std::size_t>(comm.sum(std::uint64_t{pressure.owned_unknowns}));
      seconds.pressure_solve += lap(&StageTimes::pressure_solve);
      correct_with_pressure_gradient(ctx, choice.dt, &density.listed_pairs);  // eq. (12)
      // Containment: the own rows it put back are counted, the ghosts take their owners'.
      std::array<std::vector<Real>, Dim> before;
      for (int d = 0; d < Dim; ++d)
        before[d].assign(particles.position(d).begin(),
                         particles.position(d).begin() + static_cast<std::ptrdiff_t>(owned));
      containment.hold(particles);
      report.wall_crossings = own_sum([&](std::size_t i) {
        bool moved = false;
        for (int d = 0; d < Dim; ++d)
          moved = moved || particles.position(d)[i] != before[d][i];
        return moved ? 1u : 0u;
      });
      refresh(motion_columns);
      seconds.correction += lap(&StageTimes::correction);
    });
  }

  /// The guard's verdict of the whole run: the first failing rank's failure, on every rank.
  std::optional<StepFailure> agree(std::optional<StepFailure> local) const {
    const int first = static_cast<int>(comm.min(local ? comm.rank() : comm.size()));
    if (first == comm.size())
      return std::nullopt;
    StepFailure failure = local.value_or(StepFailure{});
    comm.broadcast(failure.check, first);
    comm.broadcast(failure.what, first);
    comm.broadcast(failure.particle_id, first);
    return failure;
  }

  StepReport step() {
    StageTimer timer;
    saved.copy_values_from(particles.columns());
    const std::size_t saved_owned = owned;
    StepReport report = guard.run(
        particles, timer, clock_step + 1, time,
        [&](StepReport& attempted, Real dt_cap) { attempt(attempted, dt_cap); },
        [&] {
          particles.columns().copy_values_from(saved);
          owned = saved_owned;
          rebuild_due = true;  // a rebuild inside the attempt changed the rows
          lists_describe_rows = false;
        },
        [&](std::optional<StepFailure> failure) { return agree(failure); });
    // Splash over a wall's top: own rows removed (their ghosts go at the next rebuild).
    std::vector<std::uint32_t> escaped;
    for (const std::uint32_t row : guard.escaped()) {
      if (row < owned)
        escaped.push_back(row);
    }
    const std::uint64_t escaped_total = comm.sum(std::uint64_t{escaped.size()});
    if (escaped_total > 0) {
      particles.columns().resize(owned);
      remove_particles<Dim>(particles, escaped);
      owned = particles.size();
      rebuild_due = true;
      lists_describe_rows = false;
      report.escaped_particles = static_cast<std::size_t>(escaped_total);
      total_particles -= static_cast<std::size_t>(escaped_total);
    }
    guard.mark_over_wall_top(particles);
    time += report.dt;
    report.time = time;
    report.step = ++clock_step;
    return report;
  }

  const Communicator& comm;
  Scene<Dim> scene;
  Options caller_options;  ///< as given: what a checkpoint's options fingerprint is of
  Options options;
  int resort_interval;       ///< the caller's: the own rows' re-sort
  std::size_t rebuilds = 0;  ///< list builds since the start
  tbb::task_arena arena;
  LatticeConstants constants;
  SceneDomain<Dim> domain;
  CellGrid<Dim> grid;
  ParticleStore<Dim> particles;  ///< own rows [0, owned), then ghosts
  ColumnRegistry saved;
  NeighborCache<Dim> neighbors;
  StepGuard<Dim> guard;
  WallContainment<Dim> containment;
  StepWorkspace workspace;
  MortonDecomposition<Dim> decomposition;
  HaloPattern halo;
  HaloExchange exchange;
  std::vector<std::size_t> motion_columns, density_columns, pressure_columns;
  std::array<std::vector<Real>, Dim> built_at;  ///< own rows' positions at the last build
  std::size_t owned = 0;
  std::size_t total_particles = 0;
  std::uint64_t scene_fingerprint_as_built = 0;
  bool rebuild_due = true;
  bool lists_describe_rows = false;  ///< the lists were built over the store's current rows
  double imbalance = 1.0;
  std::size_t rebalances = 0;
  struct {
    std::size_t iterations = 0, halo_refreshes = 0, reductions = 0, halo_bytes = 0;
  } cg_totals;      ///< of the pressure solves since the start
  StageTimes busy;  ///< the stages' times less their time in MPI, since the start
  double time = 0;
  std::size_t clock_step = 0;
};

template <int Dim>
DistributedSimulation<Dim>::DistributedSimulation(const Communicator& comm, const Scene<Dim>& scene,
                                                  const Options& options)
    : impl_(std::make_unique<Impl>(comm, scene, options)) {}

template <int Dim>
DistributedSimulation<Dim>::~DistributedSimulation() = default;

template <int Dim>
StepReport DistributedSimulation<Dim>::step() {
  return impl_->step();
}

template <int Dim>
void DistributedSimulation<Dim>::write_checkpoint(const std::filesystem::path& file) const {
  const Impl& state = *impl_;
  const ParticleStore<Dim> gathered = gather_particles(*this);
  // The file is rank 0's to write; every rank learns whether it could.
  std::string failure;
  if (state.comm.rank() == 0) {
    try {
      write_checkpoint_state(CheckpointState<Dim>{gathered.columns(),
                                                  SimulationClock{state.time, state.clock_step},
                                                  state.scene_fingerprint_as_built,
                                                  options_fingerprint(state.caller_options),
                                                  {},
                                                  {state.scene.gravity, {}}},
                             file);
    } catch (const CheckpointError& error) {
      failure = error.what();
    }
  }
  state.comm.broadcast(failure, 0);
  if (!failure.empty())
    throw CheckpointError("checkpoint file", file.string(), failure);
}

template <int Dim>
void DistributedSimulation<Dim>::restore_checkpoint(const std::filesystem::path& file,
                                                    CheckpointMatch match) {
  Impl& state = *impl_;
  ColumnRegistry layout = state.particles.columns();
  layout.resize(0);
  CheckpointRead<Dim> read = read_checkpoint_state<Dim>(
      file, CheckpointExpectation{layout, state.scene_fingerprint_as_built,
                                  options_fingerprint(state.caller_options), match, 0});
  state.arena.execute([&] {
    state.particles.columns() = std::move(read.columns);
    state.scene.gravity = read.run.gravity;
    state.take_share_of_whole_store();
  });
  state.saved = state.particles.columns();
  state.time = read.clock.time;
  state.clock_step = read.clock.step;
}

template <int Dim>
double DistributedSimulation<Dim>::time() const noexcept {
  return impl_->time;
}

template <int Dim>
std::size_t DistributedSimulation<Dim>::step_count() const noexcept {
  return impl_->clock_step;
}

template <int Dim>
ParticleView<Dim> DistributedSimulation<Dim>::own_particles() const {
  ParticleView<Dim> view = std::as_const(impl_->particles).view();
  const std::size_t n = impl_->owned;
  for (int d = 0; d < Dim; ++d) {
    view.position[d] = view.position[d].first(n);
    view.velocity[d] = view.velocity[d].first(n);
  }
  view.pressure = view.pressure.first(n);
  view.number_density = view.number_density.first(n);
  view.kind = view.kind.first(n);
  view.condition = view.condition.first(n);
  view.id = view.id.first(n);
  view.body = view.body.first(n);
  return view;
}

template <int Dim>
const ParticleStore<Dim>& DistributedSimulation<Dim>::store() const noexcept {
  return impl_->particles;
}

template <int Dim>
SubdomainCounts DistributedSimulation<Dim>::counts() const {
  const Impl& state = *impl_;
  SubdomainCounts counts;
  counts.owned = state.owned;
  counts.ghosts = state.particles.size() - state.owned;
  counts.total = state.total_particles;
  counts.imbalance = state.imbalance;
  counts.rebalances = state.rebalances;
  counts.halo_messages = state.exchange.messages_sent();
  counts.halo_bytes = state.exchange.bytes_sent();
  counts.cg_iterations = state.cg_totals.iterations;
  counts.cg_halo_refreshes = state.cg_totals.halo_refreshes;
  counts.cg_reductions = state.cg_totals.reductions;
  counts.cg_halo_bytes = state.cg_totals.halo_bytes;
  counts.busy = state.busy;
  return counts;
}

template <int Dim>
const Scene<Dim>& DistributedSimulation<Dim>::scene() const noexcept {
  return impl_->scene;
}

template <int Dim>
const LatticeConstants& DistributedSimulation<Dim>::constants() const noexcept {
  return impl_->constants;
}

template <int Dim>
const Options& DistributedSimulation<Dim>::options() const noexcept {
  return impl_->caller_options;  // as given (the stages' copy never re-sorts storage)
}

template <int Dim>
const Communicator& DistributedSimulation<Dim>::communicator() const noexcept {
  return impl_->comm;
}

namespace {

/// The fluid of every rank within `band` of a line (axis `across` at `origin`), gathered on
/// every rank: what the front and height walk along (a slab: a small share of the particles).
template <int Dim>
ParticleStore<Dim> gather_band(const DistributedSimulation<Dim>& simulation, int across,
                               double origin, double band) {
  const ParticleView<Dim> own = simulation.own_particles();
  std::vector<std::uint64_t> packed;  // positions as bits, Dim per particle
  for (std::size_t i = 0; i < own.size(); ++i) {
    const double offset = own.position[across][i] - origin;
    if (own.kind[i] != ParticleKind::fluid || !(offset >= 0 && offset < band))
      continue;
    for (int d = 0; d < Dim; ++d)
      packed.push_back(std::bit_cast<std::uint64_t>(own.position[d][i]));
  }
  const std::vector<std::uint64_t> all = simulation.communicator().all_gather_varying(packed);
  ParticleStore<Dim> band_particles;
  for (std::size_t k = 0; k + Dim <= all.size(); k += Dim) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = std::bit_cast<double>(all[k + static_cast<std::size_t>(d)]);
    band_particles.append(x, ParticleKind::fluid);
  }
  return band_particles;
}

template <int Dim>
FrontProbeOptions front_options(const DistributedSimulation<Dim>& simulation) {
  const Scene<Dim>& scene = simulation.scene();
  return FrontProbeOptions{scene.l0, scene.tank.lo[Dim - 1], scene.tank.lo[0], FrontRule{}};
}

}  // namespace

template <int Dim>
double distributed_surge_front(const DistributedSimulation<Dim>& simulation) {
  const FrontProbeOptions where = front_options(simulation);
  const auto band = gather_band(simulation, Dim - 1, where.floor, where.rule.band * where.l0);
  return surge_front(band.view(), where);
}

template <int Dim>
double distributed_column_height(const DistributedSimulation<Dim>& simulation) {
  const FrontProbeOptions where = front_options(simulation);
  const auto band = gather_band(simulation, 0, where.wall, where.rule.band * where.l0);
  return column_height(band.view(), where);
}

template <int Dim>
Energies distributed_energies(const DistributedSimulation<Dim>& simulation) {
  const Scene<Dim>& scene = simulation.scene();
  const Energies own =
      fluid_energies(simulation.own_particles(), scene.fluid.density, scene.l0, scene.gravity);
  const std::vector<double> local{own.kinetic, own.potential};
  const std::vector<double> total = simulation.communicator().sum(std::span<const double>(local));
  return Energies{total[0], total[1]};
}

template <int Dim>
std::size_t distributed_fluid_count(const DistributedSimulation<Dim>& simulation) {
  const ParticleView<Dim> own = simulation.own_particles();
  std::uint64_t fluid = 0;
  for (std::size_t i = 0; i < own.size(); ++i)
    fluid += own.kind[i] == ParticleKind::fluid ? 1 : 0;
  return static_cast<std::size_t>(simulation.communicator().sum(fluid));
}

template class DistributedSimulation<2>;
template class DistributedSimulation<3>;
template double distributed_surge_front<2>(const DistributedSimulation<2>&);
template double distributed_surge_front<3>(const DistributedSimulation<3>&);
template double distributed_column_height<2>(const DistributedSimulation<2>&);
template double distributed_column_height<3>(const DistributedSimulation<3>&);
template Energies distributed_energies<2>(const DistributedSimulation<2>&);
template Energies distributed_energies<3>(const DistributedSimulation<3>&);
template std::size_t distributed_fluid_count<2>(const DistributedSimulation<2>&);
template std::size_t distributed_fluid_count<3>(const DistributedSimulation<3>&);

}  // namespace mps::distributed
