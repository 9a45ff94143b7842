/// @brief Parsing of the viewer's command line.
#include "viewer_options.hpp"

#include <cmath>
#include <cstdlib>

#include "mps/error.hpp"

namespace mps::viewer {
namespace {

double number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    throw InputError(flag, text, "is not a number");
  return value;
}

int whole(const std::string& flag, const std::string& text, int minimum) {
  const double value = number(flag, text);
  if (value != static_cast<int>(value) || value < minimum)
    throw InputError(flag, text, "must be a whole number >= " + std::to_string(minimum));
  return static_cast<int>(value);
}

}  // namespace

std::string viewer_usage() {
  return "usage: mps_viewer [options]\n"
         "  --scene NAME|FILE.toml  built-in scene (dam_break_2d, dam_break_3d, hydrostatic_2d,\n"
         "                          hydrostatic_3d) or a scene file (docs/scene-format.md)\n"
         "  --resolution R          L / l0 of a built-in scene (default 20)\n"
         "  --steps-per-frame N     simulation steps between two frames (default 1)\n"
         "  --threads N             worker threads (default: all)\n"
         "  --size WxH              window size in pixels (default 1024x768)\n"
         "  --frames N              render N frames, then exit (0: until the window closes)\n"
         "  --screenshot FILE.png   with --frames: save the last frame\n"
         "  --paddle                add a paddle at 3/4 of the tank's width (drag it with the\n"
         "                          left mouse button outside the panel)\n"
         "  --drive-paddle VX       with --frames: drive the scene's first moving wall at VX m/s\n"
         "                          along x instead of the mouse; prints where it went\n"
         "keys: space pause/run, s single step, r reset; the panel has the same controls\n";
}

ViewerOptions parse_viewer_options(const std::vector<std::string>& arguments) {
  ViewerOptions options;
  for (std::size_t k = 0; k < arguments.size(); ++k) {
    const std::string& flag = arguments[k];
    auto value = [&]() -> const std::string& {
      if (k + 1 >= arguments.size())
        throw InputError(flag, "(missing)", "needs a value");
      return arguments[++k];
    };
    if (flag == "--help" || flag == "-h") {
      options.help = true;
    } else if (flag == "--scene") {
      options.scene = value();
    } else if (flag == "--resolution") {
      options.resolution = number(flag, value());
    } else if (flag == "--steps-per-frame") {
      options.steps_per_frame = whole(flag, value(), 0);
    } else if (flag == "--threads") {
      options.threads = whole(flag, value(), 0);
    } else if (flag == "--frames") {
      options.frames = whole(flag, value(), 0);
    } else if (flag == "--paddle") {
      options.paddle = true;
    } else if (flag == "--drive-paddle") {
      const std::string text = value();
      options.drive_paddle = number(flag, text);
      if (!std::isfinite(*options.drive_paddle))
        throw InputError(flag, text, "must be a finite velocity in m/s");
    } else if (flag == "--screenshot") {
      options.screenshot = value();
    } else if (flag == "--size") {
      const std::string text = value();
      const auto x = text.find('x');
      if (x == std::string::npos)
        throw InputError(flag, text, "expected WIDTHxHEIGHT");
      options.width = whole(flag, text.substr(0, x), 64);
      options.height = whole(flag, text.substr(x + 1), 64);
    } else {
      throw InputError("command line", flag, "unknown option (see --help)");
    }
  }
  if (!options.screenshot.empty() && options.frames == 0)
    throw InputError("--screenshot", options.screenshot, "needs --frames N");
  if (options.drive_paddle && options.frames == 0)
    throw InputError("--drive-paddle", std::to_string(*options.drive_paddle), "needs --frames N");
  return options;
}

}  // namespace mps::viewer
