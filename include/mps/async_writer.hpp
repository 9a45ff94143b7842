/// @brief Output off the critical path: frames are copied into a snapshot and handed to a writer
/// stage (a oneTBB flow-graph node of its own) that writes them while the next steps compute.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "mps/particles.hpp"

namespace mps {

/// Writes VTK frames (as VtkSeriesWriter) on a background flow-graph node, one at a time and
/// in order. submit() copies the particle columns (the simulation may then move on) and
/// returns at once, unless `max_pending` frames are already waiting: then it waits for one to
/// finish, so memory stays bounded. An error of a background write is rethrown by the next
/// submit() or by finish().
template <int Dim>
class AsyncFrameWriter {
 public:
  AsyncFrameWriter(std::filesystem::path directory, std::string base_name,
                   std::size_t max_pending = 2);
  ~AsyncFrameWriter();  ///< waits for pending frames (errors are dropped: call finish() to see
                        ///< them)
  AsyncFrameWriter(const AsyncFrameWriter&) = delete;
  AsyncFrameWriter& operator=(const AsyncFrameWriter&) = delete;

  void submit(double time, const ParticleView<Dim>& particles);
  /// Waits until every submitted frame is written; rethrows the first write error.
  void finish();
  std::size_t frames_written() const;
  std::filesystem::path collection_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern template class AsyncFrameWriter<2>;
extern template class AsyncFrameWriter<3>;

}  // namespace mps
