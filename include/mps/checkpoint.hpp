/// @brief Checkpoint and restart: the whole state of a Simulation in one versioned, checksummed
/// binary file (layout in docs/reliability.md), written atomically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "mps/error.hpp"
#include "mps/simulation.hpp"

namespace mps {

/// The format this build writes and the only one it reads.
inline constexpr std::uint32_t checkpoint_format_version = 2;

/// A checkpoint that cannot be read or does not belong to the simulation. field() names what is
/// wrong ("checkpoint.version", "checkpoint.checksum", "checkpoint.fingerprint", ...) and value()
/// what the file holds there.
class CheckpointError : public InputError {
 public:
  using InputError::InputError;
};

/// What the header of a checkpoint says (read without restoring anything).
struct CheckpointHeader {
  std::uint32_t format_version = 0;
  std::uint32_t dimension = 0;
  std::uint32_t scalar_bytes = 0;  ///< sizeof(Real): 8, IEEE-754 binary64
  std::uint64_t file_bytes = 0;
  std::uint64_t particle_count = 0;
  double time = 0;
  std::uint64_t step = 0;
  std::uint64_t scene_fingerprint = 0;    ///< of the scene it was written for
  std::uint64_t options_fingerprint = 0;  ///< of the options it was written with
};

/// FNV-1a 64 of every scene field but name, end_time and the names of moving walls and
/// permeable regions: a checkpoint restores only into a simulation of the same scene.
template <int Dim>
std::uint64_t scene_fingerprint(const Scene<Dim>& scene);
/// FNV-1a 64 of every option but threads and memory_budget_bytes (which change no bit of the
/// result).
std::uint64_t options_fingerprint(const Options& options);

/// What a restore requires of the simulation beyond the same scene.
enum class CheckpointMatch {
  /// The same options too: the run continues bit for bit as the one that wrote the file.
  scene_and_options,
  /// Any options (a smaller dt_max or another guard policy after a SimulationError, a tighter
  /// solver tolerance): the state is restored, the continuation follows the new options.
  scene_only
};

/// Writes the simulation's state to `file` atomically (the particles, the clock, the lists' state
/// and what the run changed of its scene: gravity and the moving walls' motions, so that a
/// restart continues a run that set_gravity, drive_wall or set_wall_motion edited; the scene
/// fingerprint is that of the scene as the simulation was built): into a temporary file in the same
/// folder, flushed to disk (fsync), then renamed over `file`, so that a crash or a kill at any
/// moment leaves either the previous checkpoint or the new one. Throws CheckpointError (field
/// "checkpoint file") if the folder cannot be written.
template <int Dim>
void write_checkpoint(const Simulation<Dim>& simulation, const std::filesystem::path& file);

/// Replaces the state of `simulation` (built from the same scene, and by default the same
/// options) with the one in `file`; with the same options the run then continues bit for bit as
/// the run that wrote it would have. Throws CheckpointError naming what is wrong for a missing,
/// truncated or corrupted file, another format version, dimension or scalar type, or a
/// checkpoint of another scene (or other options, unless `match` is scene_only); the simulation
/// is then unchanged.
template <int Dim>
void restore_checkpoint(Simulation<Dim>& simulation, const std::filesystem::path& file,
                        CheckpointMatch match = CheckpointMatch::scene_and_options);

/// Reads and checks (magic, version, length, checksum) the header of a checkpoint file.
CheckpointHeader read_checkpoint_header(const std::filesystem::path& file);

extern template std::uint64_t scene_fingerprint<2>(const Scene<2>&);
extern template std::uint64_t scene_fingerprint<3>(const Scene<3>&);
extern template void write_checkpoint<2>(const Simulation<2>&, const std::filesystem::path&);
extern template void write_checkpoint<3>(const Simulation<3>&, const std::filesystem::path&);
extern template void restore_checkpoint<2>(Simulation<2>&, const std::filesystem::path&,
                                           CheckpointMatch);
extern template void restore_checkpoint<3>(Simulation<3>&, const std::filesystem::path&,
                                           CheckpointMatch);

}  // namespace mps
