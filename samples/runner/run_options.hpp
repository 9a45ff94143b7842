/// @brief The runner's own command-line flags (scene, resolution, output, ...); the numerical
/// options come from the option table through mps::cli::OptionFlags.
#pragma once

#include <filesystem>
#include <set>
#include <string>

#include "mps/scene_file.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace mps::runner {

struct RunOptions {
  /// A built-in name, or a scene file (a path ending in .toml: scene_file_run.hpp).
  std::string scene = "dam_break_2d";
  double resolution = 20.0;       ///< L / l0 of the dam break
  double l0 = 0.0;                ///< if > 0, overrides resolution (L / l0 must be whole)
  double end_time = -1.0;         ///< < 0: the scene's own end time
  double output_interval = 0.02;  ///< simulated seconds between frames (0: no VTK frames)
  std::string output = "out";
  bool solid_layer = false;  ///< permeable_slope_2d: make the layer solid (the reference case)
  bool quiet = false;
  double checkpoint_interval = 0.0;  ///< simulated seconds between checkpoints (0: none)
  std::string restart;               ///< a checkpoint to start from (empty: the scene's start)
  /// The flags given on the command line ("--output", ...): a scene file's own values hold
  /// unless the flag overrides them.
  std::set<std::string> given;

  bool is_given(const std::string& flag) const { return given.count(flag) > 0; }
};

/// Declares the runner's flags on `app`, bound to `run`.
void add_run_flags(CLI::App& app, RunOptions& run);

/// After parsing: records which flags were given and checks the values (InputError naming the
/// flag and the value).
void finish_run_flags(const CLI::App& app, RunOptions& run);

/// What the flags make of a scene file's end time, output folder and frame interval: the flag
/// where it was given, else the file's own.
struct RunTargets {
  double end_time = 0;
  std::filesystem::path folder;
  double frame_interval = 0;
};
template <int Dim>
RunTargets run_targets(const SceneFile<Dim>& file, const RunOptions& run) {
  return RunTargets{
      run.is_given("--end-time") ? run.end_time : file.scene.end_time,
      std::filesystem::path(run.is_given("--output") ? run.output : file.output.folder),
      run.is_given("--output-interval") ? run.output_interval : file.output.frame_interval};
}

/// The scene file to run: FILE.toml read (--resolution, --l0 and --solid-layer are refused: the
/// file fixes the lattice), or the built-in scene of that name at the size the flags give.
AnySceneFile scene_to_run(const RunOptions& run);

}  // namespace mps::runner
