/// @brief The state behind Simulation<Dim> and the guarded step that advances it (seed
/// section 3, Fig. 2). Internal: the public API is mps/simulation.hpp; engine parts that must
/// read or restore the whole state (checkpoints) reach it through SimulationAccess.
#pragma once

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "editing/fluid_edits.hpp"
#include "editing/observer_set.hpp"
#include "mps/error.hpp"
#include "mps/simulation.hpp"
#include "neighbors/cell_list.hpp"
#include "neighbors/neighbor_list.hpp"
#include "operators/lattice_constants.hpp"
#include "parallel/parallel.hpp"
#include "scene/memory_estimate.hpp"
#include "scene/particle_builder.hpp"
#include "scene/scene_domain.hpp"
#include "scene/validation.hpp"
#include "scheme/moving_walls.hpp"
#include "scheme/permeable_drag.hpp"
#include "scheme/stages.hpp"
#include "storage/particle_store.hpp"

namespace mps {

/// Seconds since the last lap.
class StageTimer {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return seconds;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

template <int Dim>
struct Simulation<Dim>::Impl {
  Impl(const Scene<Dim>& scene_in, const Options& options_in)
      : scene(scene_in),
        options(options_in),
        arena(options_in.threads > 0 ? options_in.threads : tbb::task_arena::automatic) {
    validate(scene, options);
    check_memory_budget(scene, options);  // before any particle is allocated
    constants = lattice_constants<Dim>(scene.l0, options.re_number_density * scene.l0,
                                       options.re_laplacian * scene.l0);
    arena.execute([&] { build_particles(scene, options, particles); });
    const SceneDomain<Dim> domain = scene_domain(scene, options);
    cell_size = domain.cell_size;
    domain_lo = domain.lo;
    domain_hi = domain.hi;
    grid = cell_grid(domain);
    wall_motions = resolve_wall_motions(scene);
    place_walls<Dim>(particles, wall_motions, time);
    arena.execute([&] { record_dry_surface_walls(); });
  }

  StepContext<Dim> context() {
    return StepContext<Dim>{particles,     neighbors, options,  scene.fluid,
                            scene.gravity, constants, scene.l0, workspace};
  }

  /// Builds the cell list at the current positions, re-sorting storage into Morton order
  /// every resort_interval builds.
  void rebuild_cells(StepReport& report) {
    PositionColumns<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = std::as_const(particles).position(d);
    cells.build(x, grid);
    ++builds;
    ++report.neighbor_builds;
    displacement_since_build = 0;
    if (options.resort_interval > 0 && (builds - 1) % options.resort_interval == 0) {
      particles.columns().permute(cells.order());
      cells.adopt_own_order();
      for (int d = 0; d < Dim; ++d)
        x[d] = std::as_const(particles).position(d);
      report.resorted = true;
    }
    for (int d = 0; d < Dim; ++d)
      list_positions[d].assign(x[d].begin(), x[d].end());
    build_neighbor_lists(x);
  }

  /// Neighbour lists from the cell list and the positions it was built at. A dry wall (no
  /// fluid in the cells within the list radius around it) that was seen dry and free surface at the
  /// start (record_dry_surface_walls) gets no list: until the next build no fluid comes within the
  /// list radius, less twice the displacement, of it, so its list would feed only its own
  /// number density, free-surface test and pressure row; with static walls those see the same
  /// walls and dummies whenever it is dry, so it is free surface again (P = 0) and its list
  /// changes nothing. Its n* reads 0 instead. In the 3D reference case most of the tank is dry.
  void build_neighbor_lists(const PositionColumns<Dim>& x) {
    const auto kind = std::as_const(particles).kind();
    const auto id = std::as_const(particles).id();
    // Dummies need lists only when they take a pressure from their wall neighbours, and then
    // only within re_number_density (their pressure and the gradient's neighbourhood minimum,
    // eq. (6)) plus the skin: about a third of the full list in 3D, with the same bits. A dry
    // dummy (no fluid within the list radius) gets none: until the next build no fluid comes
    // within re_number_density of it, so no gradient reads its pressure, which reads 0 instead.
    const Real dummy_radius =
        options.scheme.dummy_pressure
            ? std::min(cell_size, (options.re_number_density + options.neighbor_skin) * scene.l0)
            : Real(0);
    const bool needs_fluid_cells = !dry_surface_wall_by_id.empty() || dummy_radius > 0;
    const std::vector<std::uint8_t> fluid_cells =
        needs_fluid_cells ? fluid_cells_of_build() : std::vector<std::uint8_t>{};
    // 2D: each row holds first its neighbours within re_number_density + skin, and the number
    // density, gradient, divergence and collision stages visit only that prefix
    // (NeighborList::NearPrefix): 1.08x on the 2D reference case. Not in 3D, where the split
    // build and the Laplacian stages' reading of the reordered rows cost more than the short
    // stages saved (323 s against 288 s on the 3D reference case; docs/performance.md).
    const Real near_query_radius = options.re_number_density * scene.l0;
    const Real near_list_radius = (options.re_number_density + options.neighbor_skin) * scene.l0;
    const typename NeighborList<Dim>::NearPrefix near =
        Dim == 2 && near_list_radius < cell_size
            ? typename NeighborList<Dim>::NearPrefix{near_list_radius, near_query_radius}
            : typename NeighborList<Dim>::NearPrefix{};
    neighbors.build_with_radii(
        cells, x, cell_size,
        [&](std::size_t i) {
          switch (kind[i]) {
            case ParticleKind::fluid:
              return cell_size;
            case ParticleKind::wall:
              return !is_dry_surface_wall(id[i]) || cells.near_flagged_cell(i, fluid_cells)
                         ? cell_size
                         : Real(0);
            case ParticleKind::dummy:
              return dummy_radius > 0 && cells.near_flagged_cell(i, fluid_cells) ? dummy_radius
                                                                                 : Real(0);
          }
          return cell_size;
        },
        near);
  }

  /// Cells of the current cell list that hold fluid.
  std::vector<std::uint8_t> fluid_cells_of_build() const {
    const auto kind = particles.kind();
    return cells.cells_holding([&](std::size_t j) { return kind[j] == ParticleKind::fluid; });
  }

  bool is_dry_surface_wall(std::uint32_t id) const {
    return id < dry_surface_wall_by_id.size() && dry_surface_wall_by_id[id] != 0;
  }

  /// At construction, so that a simulation restored from a checkpoint (built from the same
  /// scene) records the same: with every wall listed, the number density and free-surface test
  /// at the initial positions mark each wall that is dry (no fluid in the cells around it) and
  /// free surface. The number density and conditions it computes are put back as they were, and
  /// the first step builds the lists afresh. Not with moving walls, whose particles change the
  /// neighbourhood of a dry wall.
  void record_dry_surface_walls() {
    if (!wall_motions.empty())
      return;
    const PositionColumns<Dim> x = context().positions();
    cells.build(x, grid);
    build_neighbor_lists(x);  // every wall listed: nothing is recorded yet
    const std::vector<Real> number_density(particles.number_density().begin(),
                                           particles.number_density().end());
    const std::vector<PressureCondition> conditions(particles.condition().begin(),
                                                    particles.condition().end());
    const auto ctx = context();
    compute_number_density(ctx);
    set_pressure_conditions(ctx);
    const auto kind = std::as_const(particles).kind();
    const auto id = std::as_const(particles).id();
    const auto condition = std::as_const(particles).condition();
    const std::vector<std::uint8_t> fluid_cells = fluid_cells_of_build();
    std::uint32_t largest = 0;
    for (const auto value : id)
      largest = std::max(largest, value);
    dry_surface_wall_by_id.assign(std::size_t{largest} + 1, 0);
    for (std::size_t i = 0; i < particles.size(); ++i) {
      if (kind[i] == ParticleKind::wall && condition[i] == PressureCondition::free_surface &&
          !cells.near_flagged_cell(i, fluid_cells))
        dry_surface_wall_by_id[id[i]] = 1;
    }
    std::copy(number_density.begin(), number_density.end(), particles.number_density().begin());
    std::copy(conditions.begin(), conditions.end(), particles.condition().begin());
  }

  /// Rebuilds the cell and neighbour lists exactly as the last rebuild_cells made them, from the
  /// positions it recorded (after a restart: the next step then runs bit for bit as it would
  /// have). Storage is already in the order that build left it, so no re-sort happens here.
  void rebuild_lists_from_recorded_positions() {
    PositionColumns<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = std::span<const Real>(list_positions[d]);
    cells.build(x, grid);
    build_neighbor_lists(x);
  }

  /// Largest distance a particle has moved since the lists were built: the lists stay exact for
  /// every query radius up to their radius minus twice this (Verlet 1967). Measured from the
  /// recorded positions, so every mover (explicit step, walls, drag, collisions, correction,
  /// edits) counts.
  Real displacement_since_lists() const {
    if (list_positions[0].size() != particles.size())
      return std::numeric_limits<Real>::infinity();
    return parallel::maximum(particles.size(), Real(0), [&](std::size_t i) {
      Real s = 0;
      for (int d = 0; d < Dim; ++d) {
        const Real delta = std::as_const(particles).position(d)[i] - list_positions[d][i];
        s += delta * delta;
      }
      return std::sqrt(s);
    });
  }

  /// Rebuilds the lists unless they still cover the skin: 2 x displacement <= skin l0.
  void rebuild_cells_if_stale(StepReport& report) {
    displacement_since_build = displacement_since_lists();
    if (builds == 0 || !(2 * displacement_since_build <= options.neighbor_skin * scene.l0))
      rebuild_cells(report);
  }

  /// A failed check of the stability guard.
  struct Failure {
    std::string check;
    long long particle_id = -1;
    std::string what;
  };

  /// The first failed check of the guard after a step of length dt; empty if all pass.
  /// Fills `escaped` with the fluid particles that flew out of the domain sideways above the
  /// tank's walls (splash over the top of a wall: lost to the scene, not an instability).
  std::optional<Failure> check_step(const SolverReport& solver, Real dt,
                                    std::vector<std::uint32_t>& escaped) const {
    escaped.clear();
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
          return Failure{"non_finite", id[i], "non-finite position, velocity or pressure"};
        }
        // The tank's top is open: splash above it is in free flight (the cell grid clamps it
        // into its top cells, still exact), so only the sides and the floor bound the domain.
        const bool above_open_top = d == up && x > domain_hi[d];
        inside = inside && x >= domain_lo[d] && (x <= domain_hi[d] || above_open_top);
      }
      if (!inside) {
        // Beyond a side, and above the walls' top now or since it last was inside the tank:
        // it went over a wall, not through it.
        if (particles.position(up)[i] > scene.tank.hi[up] || particles.over_wall_top()[i]) {
          escaped.push_back(static_cast<std::uint32_t>(i));
          continue;
        }
        return Failure{"domain", id[i], "left the domain through a side or the floor"};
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
    if (speed * dt > options.guard.max_courant * scene.l0) {
      std::ostringstream out;
      out << "CFL violated: speed " << speed << " m/s moves " << speed * dt / scene.l0
          << " l0 in one step (limit " << options.guard.max_courant << ")";
      return Failure{"cfl", fastest, out.str()};
    }
    if (options.guard.check_solver && !solver.converged) {
      std::ostringstream out;
      out << "pressure solve did not converge (" << solver.iterations
          << " iterations, relative residual " << solver.relative_residual << ")";
      return Failure{"solver", -1, out.str()};
    }
    return std::nullopt;
  }

  /// One attempt at a step with dt at most dt_cap; fills `report`.
  void attempt(StepReport& report, Real dt_cap) {
    auto& seconds = report.seconds;
    StageTimer timer;
    arena.execute([&] {
      // The lists are rebuilt only when particles have moved by more than half the skin since
      // the last build (at the start, at r* after eqs. (9)-(10), after a collision): with
      // small steps one build serves several stages and steps.
      rebuild_cells_if_stale(report);
      seconds.neighbors += timer.lap();
      const auto ctx = context();
      TimeStepChoice choice = choose_time_step(ctx);
      if (choice.dt > dt_cap) {
        choice.dt = dt_cap;
        choice.limit = TimeStepLimit::guard;
      }
      report.dt = choice.dt;
      report.dt_limit = choice.limit;
      report.max_speed = choice.max_speed;
      explicit_forces_and_move(ctx, choice.dt);  // eqs. (9)-(10)
      apply_permeable_drag<Dim>(ctx, scene.permeable_regions, choice.dt);
      move_walls<Dim>(ctx, wall_motions, time, time + choice.dt);  // walls at t + dt
      seconds.explicit_forces += timer.lap();
      rebuild_cells_if_stale(report);  // neighbours at r*
      seconds.neighbors += timer.lap();
      const CollisionResult collision = collide(ctx, choice.dt);
      report.collisions = collision.pairs;
      seconds.collision += timer.lap();
      rebuild_cells_if_stale(report);  // a hard collision may have moved particles far
      seconds.neighbors += timer.lap();
      compute_number_density(ctx);  // n*, eq. (4)
      report.free_surface_particles = set_pressure_conditions(ctx);
      seconds.number_density += timer.lap();
      const PressureSolveResult pressure = solve_pressure(ctx, choice.dt);  // eq. (13)
      report.solver = pressure.solver;
      report.pressure_unknowns = pressure.unknowns;
      seconds.pressure_solve += timer.lap();
      correct_with_pressure_gradient(ctx, choice.dt);  // eq. (12)
      seconds.correction += timer.lap();
    });
  }

  /// Fluid above the walls' top is marked; back inside the tank below it, unmarked.
  void mark_over_wall_top() {
    constexpr int up = Dim - 1;
    const auto kind = std::as_const(particles).kind();
    auto mark = particles.over_wall_top();
    parallel::for_each_index(particles.size(), [&](std::size_t i) {
      if (kind[i] != ParticleKind::fluid)
        return;
      const Real height = std::as_const(particles).position(up)[i];
      bool inside_tank = height <= scene.tank.hi[up];
      for (int d = 0; d < up; ++d) {
        const Real x = std::as_const(particles).position(d)[i];
        inside_tank = inside_tank && x >= scene.tank.lo[d] && x <= scene.tank.hi[d];
      }
      if (height > scene.tank.hi[up])
        mark[i] = 1;
      else if (inside_tank)
        mark[i] = 0;
    });
  }

  /// A step guarded by check_step: a failed attempt is discarded (the state before the step
  /// comes back) and retried with half the dt, or reported, as GuardOptions say.
  StepReport step() {
    StageTimer timer;
    saved.copy_values_from(particles.columns());
    Real dt_cap = std::numeric_limits<Real>::infinity();
    for (int retries = 0;; ++retries) {
      StepReport report;
      report.seconds.checks += timer.lap();
      attempt(report, dt_cap);
      timer.lap();
      const auto failure = check_step(report.solver, report.dt, escaped);
      report.seconds.checks += timer.lap();
      if (!failure) {
        report.retries = retries;
        if (!escaped.empty()) {
          report.escaped_particles = remove_particles<Dim>(particles, escaped);
          builds = 0;  // the lists describe the particle set before the removal
        }
        mark_over_wall_top();
        time += report.dt;
        report.time = time;
        report.step = ++step_index;
        return report;
      }
      particles.columns().copy_values_from(saved);
      builds = 0;  // the cell list describes the discarded state
      if (options.guard.policy == GuardPolicy::retry_half_dt &&
          retries < options.guard.max_retries) {
        dt_cap = report.dt / 2;
        continue;
      }
      std::ostringstream out;
      out << "step " << step_index + 1 << " at t = " << time << " s, dt = " << report.dt
          << " s: check '" << failure->check << "' failed";
      if (failure->particle_id >= 0)
        out << " at fluid particle id " << failure->particle_id;
      out << ": " << failure->what << " (after " << retries
          << " retries); the last good state is kept";
      throw SimulationError(out.str(), failure->check, failure->particle_id, time);
    }
  }

  Scene<Dim> scene;
  Options options;
  tbb::task_arena arena;
  LatticeConstants constants;
  ParticleStore<Dim> particles;
  ColumnRegistry saved;
  CellGrid<Dim> grid;
  CellList<Dim> cells;
  NeighborList<Dim> neighbors;
  StepWorkspace workspace;
  std::vector<WallMotion<Dim>> wall_motions;  ///< of scene.moving_walls, waves resolved
  Real cell_size = 0;
  Vec<Dim> domain_lo{}, domain_hi{};  // fluid beyond this box has left the domain
  /// Positions at the last rebuild_cells (after any re-sort): what the lists describe.
  std::array<std::vector<Real>, Dim> list_positions;
  Real displacement_since_build = 0;
  std::size_t builds = 0;
  /// By particle id: walls seen dry and free surface at the start (build_neighbor_lists gives
  /// them no list while they stay dry); empty with moving walls.
  std::vector<std::uint8_t> dry_surface_wall_by_id;
  std::size_t step_index = 0;
  double time = 0;
  std::vector<std::uint32_t> escaped;  ///< scratch of check_step
  ObserverSet<Simulation<Dim>> observers;
};

/// The one door from engine code to a Simulation's state (a friend of Simulation).
struct SimulationAccess {
  template <int Dim>
  static typename Simulation<Dim>::Impl& state(Simulation<Dim>& simulation) {
    return *simulation.impl_;
  }
  template <int Dim>
  static const typename Simulation<Dim>::Impl& state(const Simulation<Dim>& simulation) {
    return *simulation.impl_;
  }
};

}  // namespace mps
