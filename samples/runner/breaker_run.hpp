/// @brief The runner's breaking-wave scenes: uniform and permeable 1:10 slopes.
#pragma once

#include "../common/command_line.hpp"
#include "run_options.hpp"

namespace mps::runner {

/// Runs uniform_slope_2d or permeable_slope_2d; writes VTK frames, waves.csv (a row per probe
/// interval) and summary.csv; prints the summary. Returns the exit code.
int run_breaker(const RunOptions& run_options, const cli::OptionFlags& flags);

}  // namespace mps::runner
