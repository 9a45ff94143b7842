/// @brief What a checkpoint file holds, apart from the simulation that writes or reads it: the
/// one-process Simulation (write_checkpoint, restore_checkpoint) and a distributed run (its
/// particles gathered on one rank) write and read the same files through these two.
#pragma once

#include <cstdint>
#include <filesystem>

#include "mps/checkpoint.hpp"
#include "simulation_impl.hpp"

namespace mps {

/// The state a checkpoint is written from (held by reference: nothing is copied).
template <int Dim>
struct CheckpointState {
  const ColumnRegistry& columns;  ///< every particle, every column
  SimulationClock clock;
  std::uint64_t scene_fingerprint = 0;            ///< of the scene as it was built
  std::uint64_t options_fingerprint = 0;          ///< of the options it runs with
  typename NeighborCache<Dim>::SavedState lists;  ///< builds 0 and no positions: rebuild them
  SimulationAccess::RunTimeState<Dim> run;
};

/// Writes `state` to `file` atomically (write_checkpoint's layout and guarantees).
template <int Dim>
void write_checkpoint_state(const CheckpointState<Dim>& state, const std::filesystem::path& file);

/// What a reader requires of a checkpoint (CheckpointError names the field that differs).
struct CheckpointExpectation {
  const ColumnRegistry& layout;  ///< the columns, by name and value type (its values unused)
  std::uint64_t scene_fingerprint = 0;
  std::uint64_t options_fingerprint = 0;
  CheckpointMatch match = CheckpointMatch::scene_and_options;
  std::size_t moving_walls = 0;
};

/// A checkpoint's contents, every field checked against `expected`.
template <int Dim>
struct CheckpointRead {
  ColumnRegistry columns;
  SimulationClock clock;
  typename NeighborCache<Dim>::SavedState lists;
  SimulationAccess::RunTimeState<Dim> run;
};
template <int Dim>
CheckpointRead<Dim> read_checkpoint_state(const std::filesystem::path& file,
                                          const CheckpointExpectation& expected);

}  // namespace mps
