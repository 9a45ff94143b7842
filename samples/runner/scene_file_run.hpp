/// @brief The runner on a scene file (docs/scene-format.md, "Running a scene file").
#pragma once

#include "../common/command_line.hpp"
#include "run_options.hpp"

namespace mps::runner {

/// Loads the scene file `run_options.scene` and runs it: the file's options with the
/// command-line flags on top, its output folder, frame interval and end time unless --output,
/// --output-interval or --end-time are given. Writes VTK frames and probes.csv (the fixed step
/// columns, then probe_columns() of the file's probes, a row per step); prints the summary.
/// --resolution, --l0 and --solid-layer are refused (the file fixes the lattice and the
/// solids). Throws InputError for a bad file or flag. Returns the exit code.
int run_scene_file(const RunOptions& run_options, const cli::OptionFlags& flags);

}  // namespace mps::runner
