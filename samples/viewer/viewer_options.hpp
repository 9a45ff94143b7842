/// @brief Command line of the interactive viewer.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mps::viewer {

struct ViewerOptions {
  std::string scene = "dam_break_2d";  ///< a built-in name or a scene file (.toml)
  double resolution = 20.0;            ///< L / l0 (dam break) or H / l0 (hydrostatic)
  int steps_per_frame = 1;
  int frames = 0;          ///< > 0: render this many frames, then exit (tests, screenshots)
  std::string screenshot;  ///< PNG of the last frame (with frames > 0)
  int width = 1024;
  int height = 768;
  int threads = 0;
  bool paddle = false;                 ///< add a paddle to the scene (paddle.hpp)
  std::optional<double> drive_paddle;  ///< scripted: drive the paddle at this x velocity [m/s]
  bool help = false;
};

/// Throws mps::InputError naming the flag and its value.
ViewerOptions parse_viewer_options(const std::vector<std::string>& arguments);

std::string viewer_usage();

}  // namespace mps::viewer
