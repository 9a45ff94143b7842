/// @brief libFuzzer target of the scene-file parser (scripts/fuzz.sh builds and runs it).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "scene_file_property.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string failure =
      mps::fuzz::check_scene_file_input({reinterpret_cast<const char*>(data), size});
  if (!failure.empty()) {
    std::fprintf(stderr, "%s\n", failure.c_str());
    std::abort();  // libFuzzer saves the input as a crash
  }
  return 0;
}
