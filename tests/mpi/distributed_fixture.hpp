/// @brief A real scene's state, the same on every rank, and what the distributed tests build
/// from it: the scene's domain and cell grid, the particles after some steps of a one-process
/// run, and the local store of a rank (its own particles, then ghosts) with lists over it.
#pragma once

#include <memory>
#include <vector>

#include "distributed/communicator.hpp"
#include "distributed/halo.hpp"
#include "distributed/morton_decomposition.hpp"
#include "distributed/particle_migration.hpp"
#include "mps/mps.hpp"
#include "neighbors/neighbor_cache.hpp"
#include "scene/scene_domain.hpp"
#include "scheme/stages.hpp"
#include "simulation_impl.hpp"

namespace mps::testing {

/// The dam break at L / l0 = resolution after `steps` one-process steps (every rank runs the
/// same deterministic run): the particles, the step size and the domain of the scene.
template <int Dim>
struct SteppedScene {
  SteppedScene(double resolution, int steps, Options run_options = {}) : options(run_options) {
    DamBreakParameters parameters;
    parameters.resolution = resolution;
    scene = dam_break_scene<Dim>(parameters);
    Simulation<Dim> simulation(scene, options);
    for (int s = 0; s < steps; ++s)
      dt = simulation.step().dt;
    particles = SimulationAccess::particles(simulation);
    constants = simulation.constants();
    domain = scene_domain(scene, options);
    row_of_id.resize(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
      row_of_id[particles.id()[i]] = i;
  }
  CellGrid<Dim> grid() const { return cell_grid(domain); }

  Options options;
  Scene<Dim> scene;
  ParticleStore<Dim> particles;
  LatticeConstants constants;
  SceneDomain<Dim> domain;
  /// The row of each id in `particles` (storage is in Morton order, not in id order).
  std::vector<std::size_t> row_of_id;
  double dt = 0;
};

/// A store with neighbour lists over all of its rows at their current positions, built in
/// row order (no Morton re-sort, so that own rows stay first), and the stages' context over it.
template <int Dim>
struct ListedStore {
  ListedStore(const SteppedScene<Dim>& stepped, ParticleStore<Dim> store)
      : scene(stepped),
        particles(std::move(store)),
        options(unsorted(stepped.options)),
        cache(stepped.grid(), stepped.domain.cell_size, stepped.scene.l0, options) {
    StepReport report;
    cache.refresh(particles, report);
  }
  StepContext<Dim> context() {
    return StepContext<Dim>{particles,         cache.lists(),       options,
                            scene.scene.fluid, scene.scene.gravity, scene.constants,
                            scene.scene.l0,    workspace,           nullptr};
  }
  static Options unsorted(Options options) {
    options.resort_interval = 0;
    return options;
  }

  const SteppedScene<Dim>& scene;
  ParticleStore<Dim> particles;
  Options options;
  NeighborCache<Dim> cache;
  StepWorkspace workspace;
};

/// Whether `value` holds on every rank (each rank's verdict reduced: all ranks agree).
inline bool on_every_rank(const distributed::Communicator& comm, bool value) {
  return comm.sum(std::uint64_t{value ? 0u : 1u}) == 0;
}

}  // namespace mps::testing
