/// @brief Command line of the interactive viewer (CLI11; the numerical options come from the
/// option table through mps::cli::OptionFlags).
#pragma once

#include <optional>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace mps::viewer {

struct ViewerOptions {
  std::string scene = "dam_break_2d";  ///< a built-in name or a scene file (.toml)
  double resolution = 20.0;            ///< L / l0 (dam break) or H / l0 (hydrostatic)
  int steps_per_frame = 1;
  int frames = 0;          ///< > 0: render this many frames, then exit (tests, screenshots)
  std::string screenshot;  ///< PNG of the last frame (with frames > 0)
  std::string size = "1024x768";
  int width = 1024;
  int height = 768;
  bool paddle = false;                 ///< add a paddle to the scene (paddle.hpp)
  std::optional<double> drive_paddle;  ///< scripted: drive the paddle at this x velocity [m/s]
};

/// Declares the viewer's flags on `app`, bound to `options`.
void add_viewer_flags(CLI::App& app, ViewerOptions& options);

/// After parsing: checks the values that depend on one another (InputError naming the flag).
void finish_viewer_flags(ViewerOptions& options);

}  // namespace mps::viewer
