/// @brief The state behind Simulation<Dim>: its construction, the ordered stages of one attempt
/// at a step (seed section 3, Fig. 2) and the clock. The neighbour lists belong to a
/// NeighborCache, the checks after a step to a StepGuard. Internal: the public API is
/// mps/simulation.hpp; checkpoints reach the owners through SimulationAccess.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include <tbb/task_arena.h>

#include "editing/fluid_edits.hpp"
#include "editing/observer_set.hpp"
#include "mps/checkpoint.hpp"
#include "mps/simulation.hpp"
#include "neighbors/neighbor_cache.hpp"
#include "operators/lattice_constants.hpp"
#include "scene/memory_estimate.hpp"
#include "scene/particle_builder.hpp"
#include "scene/scene_domain.hpp"
#include "scene/validation.hpp"
#include "scheme/distance_walls.hpp"
#include "scheme/dry_surface_walls.hpp"
#include "scheme/moving_walls.hpp"
#include "scheme/permeable_drag.hpp"
#include "scheme/stage_timer.hpp"
#include "scheme/stages.hpp"
#include "scheme/step_guard.hpp"
#include "scheme/wall_containment.hpp"
#include "storage/particle_store.hpp"

namespace mps {

/// Simulated time and the steps taken to reach it.
struct SimulationClock {
  double time = 0;
  std::size_t step = 0;
};

template <int Dim>
struct Simulation<Dim>::Impl {
  Impl(const Scene<Dim>& scene_in, const Options& options_in)
      : scene(validated(scene_in, options_in)),
        options(options_in),
        arena(options_in.threads > 0 ? options_in.threads : tbb::task_arena::automatic),
        constants(lattice_constants<Dim>(scene.l0, options.re_number_density * scene.l0,
                                         laplacian_radius(options, Dim) * scene.l0)),
        domain(scene_domain(scene, options)),
        neighbors(cell_grid(domain), domain.cell_size, scene.l0, options),
        guard(scene, domain, options.guard),
        containment(scene, domain, options.restitution),
        walls(scene, options, options.re_number_density * scene.l0,
              laplacian_radius(options, Dim) * scene.l0, constants.lambda, constants.n0_laplacian),
        built_scene_fingerprint(scene_fingerprint(scene)) {
    arena.execute([&] { build_particles(scene, options, particles); });
    wall_motions = resolve_wall_motions(scene);
    place_walls<Dim>(particles, wall_motions, clock.time);
    arena.execute([&] { record_dry_surface_walls(); });
  }

  static const Scene<Dim>& validated(const Scene<Dim>& scene, const Options& options) {
    validate(scene, options);
    check_memory_budget(scene, options);  // before any particle is allocated
    return scene;
  }

  StepContext<Dim> context() {
    return StepContext<Dim>{particles,   neighbors.lists(), options,
                            scene.fluid, scene.gravity,     constants,
                            scene.l0,    workspace,         walls.enabled() ? &walls : nullptr};
  }

  /// The cache's dry-wall policy, recorded at construction so that a simulation restored from a
  /// checkpoint (built from the same scene) records the same: with every wall listed, the number
  /// density and free-surface test at the initial positions mark each wall that is dry and free
  /// surface. The number density and conditions are put back as they were, and the first step
  /// builds the lists afresh. Not with moving walls, whose particles change the neighbourhood
  /// of a dry wall.
  void record_dry_surface_walls() {
    if (!wall_motions.empty() || walls.enabled())
      return;
    mps::record_dry_surface_walls(neighbors, particles, [&] { return context(); });
  }

  /// One attempt at a step with dt at most dt_cap; fills `report`.
  void attempt(StepReport& report, Real dt_cap) {
    auto& seconds = report.seconds;
    StageTimer timer;
    arena.execute([&] {
      // The lists are rebuilt only when particles have moved by more than half the skin since
      // the last build (at the start, at r* after eqs. (9)-(10), after a collision): with
      // small steps one build serves several stages and steps.
      neighbors.refresh(particles, report);
      seconds.neighbors += timer.lap();
      const auto ctx = context();
      const TimeStepChoice choice = capped_choice(choose_time_step(ctx), dt_cap, report);
      explicit_forces_and_move(ctx, choice.dt);  // eqs. (9)-(10)
      apply_permeable_drag<Dim>(ctx, scene.permeable_regions, choice.dt);
      move_walls<Dim>(ctx, wall_motions, clock.time, clock.time + choice.dt);  // walls at t + dt
      seconds.explicit_forces += timer.lap();
      neighbors.refresh(particles, report);  // neighbours at r*
      seconds.neighbors += timer.lap();
      const CollisionResult collision = collide(ctx, choice.dt);
      report.collisions = collision.pairs;
      seconds.collision += timer.lap();
      neighbors.refresh(particles, report);  // a hard collision may have moved particles far
      if (walls.enabled())
        walls.evaluate(particles);  // the distance-field walls' sums at r*
      seconds.neighbors += timer.lap();
      const NumberDensityResult density = compute_number_density(ctx);  // n*, eq. (4)
      report.free_surface_particles = set_pressure_conditions(ctx);
      seconds.number_density += timer.lap();
      const PressureSolveResult pressure = solve_pressure(ctx, density, choice.dt);  // eq. (13)
      report.solver = pressure.solver;
      report.pressure_unknowns = pressure.unknowns;
      seconds.pressure_solve += timer.lap();
      correct_with_pressure_gradient(ctx, choice.dt, &density.listed_pairs);  // eq. (12)
      report.wall_crossings = containment.hold(particles);
      seconds.correction += timer.lap();
    });
  }

  /// A step the guard accepts (StepGuard::run: a failed attempt is discarded, the state before
  /// the step back, and retried or reported), the splash over the walls removed, the clock on.
  StepReport step() {
    StageTimer timer;
    saved.copy_values_from(particles.columns());
    StepReport report = guard.run(
        particles, timer, clock.step + 1, clock.time,
        [&](StepReport& attempted, Real dt_cap) { attempt(attempted, dt_cap); },
        [&] {
          particles.columns().copy_values_from(saved);
          neighbors.invalidate();
        });
    if (!guard.escaped().empty()) {
      report.escaped_particles = remove_particles<Dim>(particles, guard.escaped());
      neighbors.invalidate();
    }
    guard.mark_over_wall_top(particles);
    clock.time += report.dt;
    report.time = clock.time;
    report.step = ++clock.step;
    return report;
  }

  Scene<Dim> scene;
  Options options;
  tbb::task_arena arena;
  LatticeConstants constants;
  SceneDomain<Dim> domain;
  ParticleStore<Dim> particles;
  ColumnRegistry saved;  ///< the state before the step, for a discarded attempt
  NeighborCache<Dim> neighbors;
  StepGuard<Dim> guard;
  WallContainment<Dim> containment;
  DistanceWalls<Dim> walls;  ///< SchemeOptions::wall_model distance_field
  StepWorkspace workspace;
  std::vector<WallMotion<Dim>> wall_motions;  ///< of scene.moving_walls, waves resolved
  SimulationClock clock;
  ObserverSet<Simulation<Dim>> observers;
  /// Of the scene as the simulation was built, before any run-time edit (set_gravity): what a
  /// checkpoint names and a restore requires; the edits travel as the run-time state.
  std::uint64_t built_scene_fingerprint;
};

/// The engine-internal door to a Simulation's owners (a friend of Simulation): checkpoints
/// save and restore through it; tests that must poke particles use particles().
struct SimulationAccess {
  template <int Dim>
  static const ColumnRegistry& columns(const Simulation<Dim>& simulation) {
    return simulation.impl_->particles.columns();
  }
  template <int Dim>
  static typename NeighborCache<Dim>::SavedState neighbor_state(const Simulation<Dim>& simulation) {
    return simulation.impl_->neighbors.saved_state();
  }
  /// What the run changed of its scene: gravity (set_gravity) and the moving walls' motions
  /// (drive_wall, set_wall_motion; waves resolved into tables).
  template <int Dim>
  struct RunTimeState {
    Vec<Dim> gravity{};
    std::vector<WallMotion<Dim>> wall_motions;
  };
  template <int Dim>
  static std::uint64_t built_scene_fingerprint(const Simulation<Dim>& simulation) {
    return simulation.impl_->built_scene_fingerprint;
  }
  template <int Dim>
  static RunTimeState<Dim> run_time_state(const Simulation<Dim>& simulation) {
    return {simulation.impl_->scene.gravity, simulation.impl_->wall_motions};
  }
  /// Puts back what write_checkpoint saved: the columns, the clock, the lists' state and the
  /// run-time state.
  template <int Dim>
  static void restore(Simulation<Dim>& simulation, ColumnRegistry columns, SimulationClock clock,
                      typename NeighborCache<Dim>::SavedState lists, RunTimeState<Dim> run) {
    auto& state = *simulation.impl_;
    state.particles.columns() = std::move(columns);
    state.clock = clock;
    state.scene.gravity = run.gravity;
    state.wall_motions = std::move(run.wall_motions);
    state.arena.execute([&] { state.neighbors.restore(std::move(lists), state.particles); });
  }
  template <int Dim>
  static ParticleStore<Dim>& particles(Simulation<Dim>& simulation) {
    return simulation.impl_->particles;
  }
  template <int Dim>
  static const ParticleStore<Dim>& particles(const Simulation<Dim>& simulation) {
    return simulation.impl_->particles;
  }
  template <int Dim>
  static const NeighborList<Dim>& neighbor_lists(const Simulation<Dim>& simulation) {
    return simulation.impl_->neighbors.lists();
  }
};

}  // namespace mps
