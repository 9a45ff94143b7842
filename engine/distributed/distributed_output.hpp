/// @brief What a distributed run hands to the world: VTK frames written by every rank (its own
/// particles, one .vtu piece each) and collected by rank 0 into one .pvtu per frame and one
/// .pvd, and the particles gathered on rank 0 for what needs them whole (the probes).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "distributed/distributed_simulation.hpp"
#include "mps/vtk_writer.hpp"
#include "storage/particle_store.hpp"

namespace mps::distributed {

/// Every rank's own particles, all columns, in id order on `root` (an empty store elsewhere).
/// Collective; O(particles) bytes to the root: for probes and small runs, not for every step of
/// a large one.
template <int Dim>
ParticleStore<Dim> gather_particles(const DistributedSimulation<Dim>& simulation, int root = 0);

/// Frames <dir>/<base>_<k>_<rank>.vtu (each rank its own particles), <dir>/<base>_<k>.pvtu and
/// <dir>/<base>.pvd (rank 0), rewritten after every frame like VtkSeriesWriter's.
class DistributedFrameWriter {
 public:
  DistributedFrameWriter(const Communicator& comm, std::filesystem::path directory,
                         std::string base_name);
  /// Collective.
  template <int Dim>
  void write_frame(double time, const DistributedSimulation<Dim>& simulation);
  std::size_t frames() const noexcept { return frames_; }
  std::filesystem::path collection_path() const;

 private:
  const Communicator& comm_;
  std::filesystem::path directory_;
  std::string base_name_;
  std::unique_ptr<VtkSeriesWriter> collection_;  ///< rank 0's
  std::size_t frames_ = 0;
};

}  // namespace mps::distributed
