/// @brief Saves the current OpenGL framebuffer as a PNG.
#pragma once

#include <string>

namespace mps::viewer {

/// Reads the back buffer (width x height pixels, RGB) and writes it top row first; throws
/// mps::InputError if the file cannot be written.
void save_screenshot(const std::string& path, int width, int height);

}  // namespace mps::viewer
