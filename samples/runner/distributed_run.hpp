/// @brief The runner's run loop across the ranks of an MPI launch (mpirun -np N mps_run ...):
/// the same scene files and flags as run_scene, every rank stepping its subdomain.
#pragma once

#include "../common/command_line.hpp"
#include "distributed/communicator.hpp"
#include "mps/scene_file.hpp"
#include "run_options.hpp"

namespace mps::runner {

/// Runs `file` across `comm`'s ranks: VTK pieces per rank collected into a .pvtu per frame and
/// one .pvd; probes.csv, summary.csv and the printed summary from rank 0 (the probes read the
/// particles gathered on rank 0); checkpoints in the one-process format (written from rank 0,
/// restored on any rank count). Collective; returns the exit code.
int run_scene_distributed(const distributed::Communicator& comm, const AnySceneFile& file,
                          const RunOptions& run_options, const cli::OptionFlags& flags);

}  // namespace mps::runner
