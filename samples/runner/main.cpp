/// @brief mps_run: runs a built-in scene or a scene file (one run loop: scene_run.cpp), writes VTK
/// frames, the probes' CSV, checkpoints and a summary.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "../common/command_line.hpp"
#include "mps/mps.hpp"
#include "run_options.hpp"
#include "scene_run.hpp"

int main(int argc, char** argv) {
  const auto command_line =
      mps::cli::make_app("mps_run: a Moving Particle Semi-implicit simulation", "mps_run");
  CLI::App& app = *command_line;
  mps::runner::RunOptions options;
  mps::runner::add_run_flags(app, options);
  const mps::cli::OptionFlags flags(app);
  if (const auto code = mps::cli::parse(app, flags, argc, argv))
    return *code;
  return mps::cli::exit_code_of("mps_run", [&] {
    mps::runner::finish_run_flags(app, options);
    return mps::runner::run_scene(mps::runner::scene_to_run(options), options, flags);
  });
}
