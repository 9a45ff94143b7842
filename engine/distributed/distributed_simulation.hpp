/// @brief A simulation split across the ranks of a communicator (spatial domain decomposition):
/// each rank steps its own particles with ghost copies of its neighbours' (halo.hpp), through
/// the one-process engine's own stages (scheme/stages.hpp), refreshing the ghosts after every
/// stage that changes what a neighbour reads; the time step, the list rebuilds, the guard's
/// verdict and the pressure solve are global. A run on one rank takes the one-process path's
/// stages on the same particles: its results differ from Simulation's only by the order of
/// sums.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include "distributed/communicator.hpp"
#include "mps/checkpoint.hpp"
#include "mps/field_probes.hpp"
#include "mps/options.hpp"
#include "mps/particles.hpp"
#include "mps/report.hpp"
#include "mps/scene.hpp"
#include "mps/simulation.hpp"

namespace mps {
template <int Dim>
class ParticleStore;
}  // namespace mps

namespace mps::distributed {

/// Where the load stands: the particles each rank owns and the ghosts it holds, summed.
struct SubdomainCounts {
  std::size_t owned = 0, ghosts = 0;  ///< this rank's
  std::size_t total = 0;              ///< particles of the whole run
  double imbalance = 1.0;             ///< the slowest rank's cost over the mean (1: even)
  std::size_t rebalances = 0;         ///< decompositions chosen anew since the start
  std::size_t halo_messages = 0, halo_bytes = 0;  ///< this rank's, sent since the start
  /// Of the pressure solves since the start: CG iterations, the halo refreshes and the global
  /// reductions they took, and the bytes their refreshes sent from this rank.
  std::size_t cg_iterations = 0, cg_halo_refreshes = 0, cg_reductions = 0, cg_halo_bytes = 0;
  /// This rank's stage times since the start less the time it spent in MPI within each
  /// (Communicator::seconds_in_mpi: messages and waits): the work the split gave it.
  StageTimes busy;
};

template <int Dim>
class DistributedSimulation {
 public:
  /// Every rank passes the same scene and options; each builds the scene's particles and keeps
  /// its share. Bad input throws InputError on every rank alike (the one-process checks).
  /// Scenes with moving walls, permeable regions or distance-field walls are refused
  /// (InputError naming the field): their stages are not yet distributed.
  DistributedSimulation(const Communicator& comm, const Scene<Dim>& scene, const Options& options);
  ~DistributedSimulation();
  DistributedSimulation(const DistributedSimulation&) = delete;
  DistributedSimulation& operator=(const DistributedSimulation&) = delete;

  /// One step of the whole run (collective): the report's counts are global.
  StepReport step();

  /// Writes the whole run's state to `file` in the one-process checkpoint format
  /// (mps/checkpoint.hpp): the particles gathered on rank 0 in id order, which writes the file.
  /// A Simulation or a distributed run on any rank count restores it. Collective.
  void write_checkpoint(const std::filesystem::path& file) const;
  /// Puts back a checkpoint of this scene written by a run on any rank count (or by one
  /// process): every rank reads the file and keeps its share; the lists are rebuilt. Throws
  /// CheckpointError as restore_checkpoint does, on every rank. Collective.
  void restore_checkpoint(const std::filesystem::path& file,
                          CheckpointMatch match = CheckpointMatch::scene_and_options);

  double time() const noexcept;
  std::size_t step_count() const noexcept;
  /// This rank's own particles (rows [0, owned) of its store: no ghosts).
  ParticleView<Dim> own_particles() const;
  /// This rank's whole store: own rows [0, counts().owned), then the ghosts.
  const ParticleStore<Dim>& store() const noexcept;
  SubdomainCounts counts() const;
  const Scene<Dim>& scene() const noexcept;
  /// The lattice's constants (n0, lambda), as Simulation::constants().
  const LatticeConstants& constants() const noexcept;
  const Options& options() const noexcept;
  const Communicator& communicator() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Global probes of a distributed run (collective): the one-process probes over each rank's own
/// particles, reduced.
template <int Dim>
double distributed_surge_front(const DistributedSimulation<Dim>& simulation);
template <int Dim>
double distributed_column_height(const DistributedSimulation<Dim>& simulation);
/// The fluid's kinetic and potential energy (fluid_energies over every rank's own particles).
template <int Dim>
Energies distributed_energies(const DistributedSimulation<Dim>& simulation);
/// Fluid particles of the whole run.
template <int Dim>
std::size_t distributed_fluid_count(const DistributedSimulation<Dim>& simulation);

extern template class DistributedSimulation<2>;
extern template class DistributedSimulation<3>;

}  // namespace mps::distributed
