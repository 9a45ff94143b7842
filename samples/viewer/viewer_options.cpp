/// @brief The viewer's flags over CLI11.
#include "viewer_options.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

#include "mps/error.hpp"

namespace mps::viewer {

void add_viewer_flags(CLI::App& app, ViewerOptions& options) {
  app.description(
      "Runs a scene live in a window. Keys: space pause/run, s single step, r reset; the panel "
      "has the same controls.");
  app.add_option("--scene", options.scene,
                 "built-in scene (dam_break_2d, dam_break_3d, hydrostatic_2d, hydrostatic_3d, "
                 "uniform_slope_2d, permeable_slope_2d) or a scene file FILE.toml "
                 "(docs/scene-format.md)");
  app.add_option("--resolution", options.resolution,
                 "L / l0 of a dam break, H / l0 of a hydrostatic tank (default 20)");
  app.add_option("--steps-per-frame", options.steps_per_frame,
                 "simulation steps between two frames (default 1)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--size", options.size, "window size in pixels, WIDTHxHEIGHT (default 1024x768)");
  app.add_option("--frames", options.frames,
                 "render N frames, then exit (0: until the window closes)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--screenshot", options.screenshot, "with --frames: save the last frame (PNG)");
  app.add_flag("--paddle", options.paddle,
               "add a paddle at 3/4 of the tank's width (drag it with the left mouse button "
               "outside the panel)");
  app.add_option("--drive-paddle", options.drive_paddle,
                 "with --frames: drive the scene's first moving wall at VX m/s along x instead of "
                 "the mouse; prints where it went");
}

void finish_viewer_flags(ViewerOptions& options) {
  const auto x = options.size.find('x');
  const auto whole = [&](const std::string& text) {
    std::size_t end = 0;
    int value = 0;
    try {
      value = std::stoi(text, &end);
    } catch (const std::exception&) {
      end = std::string::npos;
    }
    if (end != text.size() || value < 64)
      throw InputError("--size", options.size, "expected WIDTHxHEIGHT, each at least 64");
    return value;
  };
  if (x == std::string::npos)
    throw InputError("--size", options.size, "expected WIDTHxHEIGHT");
  options.width = whole(options.size.substr(0, x));
  options.height = whole(options.size.substr(x + 1));
  if (options.drive_paddle && !std::isfinite(*options.drive_paddle)) {
    throw InputError("--drive-paddle", std::to_string(*options.drive_paddle),
                     "must be a finite velocity in m/s");
  }
  if (!options.screenshot.empty() && options.frames == 0)
    throw InputError("--screenshot", options.screenshot, "needs --frames N");
  if (options.drive_paddle && options.frames == 0)
    throw InputError("--drive-paddle", std::to_string(*options.drive_paddle), "needs --frames N");
}

}  // namespace mps::viewer
