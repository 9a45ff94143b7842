/// @brief What must hold for any input to the scene-file parser, shared by the libFuzzer target
/// and the unit test that replays the corpus and every crash the fuzzer ever found.
#pragma once

#include <string>
#include <string_view>
#include <variant>

#include "mps/error.hpp"
#include "mps/scene_file.hpp"

namespace mps::fuzz {

/// Any bytes either parse or throw InputError (nothing else, no crash); what parses is
/// written, read back and written again to the same text. Returns what went wrong ("" if
/// nothing).
inline std::string check_scene_file_input(std::string_view input) {
  AnySceneFile file;
  try {
    file = parse_scene_file(input, "fuzz input");
  } catch (const InputError&) {
    return "";
  }
  const std::string written = std::visit([](const auto& f) { return write_scene_file(f); }, file);
  try {
    const AnySceneFile back = parse_scene_file(written, "written");
    const std::string again = std::visit([](const auto& f) { return write_scene_file(f); }, back);
    if (again != written)
      return "written file reads back differently:\n" + written + "\n---\n" + again;
  } catch (const InputError& error) {
    return std::string("written file does not parse: ") + error.what() + "\n" + written;
  }
  return "";
}

}  // namespace mps::fuzz
