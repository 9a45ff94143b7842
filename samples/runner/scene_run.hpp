/// @brief The runner's one run loop, over a scene file: a built-in scene's
/// (mps::builtin_scene_file()) or one read from FILE.toml.
#pragma once

#include "../common/command_line.hpp"
#include "mps/scene_file.hpp"
#include "run_options.hpp"

namespace mps::runner {

/// Runs `file` with the command line on top: the file's options under the option flags; its
/// output folder, frame interval and end time unless --output, --output-interval or --end-time
/// are given; from the checkpoint --restart names, if any. Writes VTK frames, probes.csv (t, dt,
/// cg_iterations, cg_converged, cg_residual, then the probes' columns; a row at the start and
/// then every step, or every output.probe_interval), a checkpoint every --checkpoint-interval,
/// and summary.csv (key,value: particles, steps, wall time, the probes' record figures); prints
/// the summary. Throws InputError for a bad flag. Returns the exit code.
int run_scene(const AnySceneFile& file, const RunOptions& run_options,
              const cli::OptionFlags& flags);

}  // namespace mps::runner
