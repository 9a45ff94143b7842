/// @brief The runner's own flags over CLI11.
#include "run_options.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <utility>

#include "mps/error.hpp"

namespace mps::runner {

void add_run_flags(CLI::App& app, RunOptions& run) {
  app.description(
      "Runs a built-in scene or a scene file (docs/scene-format.md), writes VTK frames and CSV "
      "probes, and ends with a summary.\nScenes: dam_break_2d (default), dam_break_3d "
      "(--resolution = L / l0), hydrostatic_2d, hydrostatic_3d (--resolution = H / l0), "
      "uniform_slope_2d, permeable_slope_2d (--l0, default 0.01 m; waves.csv and summary.csv: "
      "gauge, run-up, breaking point; docs/waves.md), or FILE.toml (its scene, options, probes, "
      "output folder, frame interval and end time; the flags override them; a file fixes l0, so "
      "--resolution, --l0 and --solid-layer are refused for it; probes.csv: t, dt, "
      "cg_iterations, cg_converged, cg_residual, then one column per probe).");
  app.add_option("scene", run.scene, "a built-in scene or FILE.toml (same as --scene)");
  app.add_option("--scene", run.scene, "a built-in scene or FILE.toml");
  app.add_option("--resolution", run.resolution,
                 "column width (or depth) over particle spacing, L / l0 (default 20)");
  app.add_option("--l0", run.l0, "particle spacing [m] (L / l0 must be a whole number)");
  app.add_option("--end-time", run.end_time,
                 "simulated time [s] (default: the scene's or the file's end_time)");
  app.add_option("--output", run.output,
                 "output folder (default out, or the file's output.folder)");
  app.add_option("--output-interval", run.output_interval,
                 "simulated seconds between VTK frames (default 0.02, or the file's "
                 "output.frame_interval; 0: none)");
  app.add_flag("--solid-layer", run.solid_layer,
               "permeable_slope_2d: the layer made solid (the impermeable reference)");
  app.add_flag("--quiet", run.quiet, "no progress line");
  app.add_option("--checkpoint-interval", run.checkpoint_interval,
                 "write OUTPUT/checkpoint.mpsckpt every S simulated seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--restart", run.restart,
                 "start from this checkpoint (of the same scene and options): the run continues "
                 "bit for bit as the one that wrote it");
}

void finish_run_flags(const CLI::App& app, RunOptions& run) {
  for (const CLI::Option* option : app.get_options()) {
    if (option->count() > 0)
      run.given.insert(option->get_name());
  }
  if (app.count("scene") > 0)
    run.given.insert("--scene");
  if (run.output_interval < 0) {
    throw InputError("--output-interval", std::to_string(run.output_interval),
                     "must not be negative");
  }
}

AnySceneFile scene_to_run(const RunOptions& run) {
  const std::string& scene = run.scene;
  if (scene.size() > 5 && scene.compare(scene.size() - 5, 5, ".toml") == 0) {
    // A file fixes the lattice and the solids: these are refused rather than silently ignored.
    const std::pair<const char*, std::string> lattice_flags[] = {
        {"--resolution", std::to_string(run.resolution)},
        {"--l0", std::to_string(run.l0)},
        {"--solid-layer", "on"}};
    for (const auto& [flag, value] : lattice_flags) {
      if (run.is_given(flag))
        throw InputError(flag, value,
                         "does not apply to a scene file (" + scene +
                             " fixes l0 and the solids: edit the file instead)");
    }
    return load_scene_file(scene);
  }
  BuiltinSceneSize size;
  size.resolution = run.resolution;
  size.l0 = run.l0;
  size.solid_layer = run.solid_layer;
  try {
    return builtin_scene_file(scene, size);
  } catch (const InputError& error) {
    if (error.field() == "scene")
      throw InputError("--scene", scene, std::string(error.what()) + ", or a .toml scene file");
    throw;
  }
}

}  // namespace mps::runner
