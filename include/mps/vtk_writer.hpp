/// @brief VTK XML output: one .vtu (binary appended) per frame and a .pvd collection.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mps/particles.hpp"

namespace mps {

/// Writes frames <dir>/<base>_<k>.vtu and keeps <dir>/<base>.pvd listing them, rewritten after
/// every frame so that a series cut short is still readable. Throws InputError if the folder
/// cannot be created or written.
class VtkSeriesWriter {
 public:
  VtkSeriesWriter(std::filesystem::path directory, std::string base_name);

  template <int Dim>
  void write_frame(double time, const ParticleView<Dim>& particles);

  /// Lists a frame written by someone else (a .pvtu of a distributed run's pieces) in the
  /// collection, as write_frame does its own.
  void record_frame(double time, std::string file);

  std::size_t frames() const noexcept { return frames_.size(); }
  std::filesystem::path collection_path() const;

 private:
  void write_collection() const;
  std::filesystem::path directory_;
  std::string base_name_;
  std::vector<std::pair<double, std::string>> frames_;
};

/// One .vtu file of the particles (positions padded to 3 components in 2D).
template <int Dim>
void write_vtu(const std::filesystem::path& file, const ParticleView<Dim>& particles);

/// One .pvtu file that gathers `pieces` (.vtu files of write_vtu, named relative to the .pvtu's
/// folder) into one data set: ParaView opens a distributed run's frame as one file.
void write_pvtu(const std::filesystem::path& file, const std::vector<std::string>& pieces);

}  // namespace mps
