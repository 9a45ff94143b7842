# libFuzzer target of the scene-file parser: clang only (scripts/fuzz.sh configures a separate
# build folder with clang++). toml++ is compiled in header-only mode so that the parser itself
# is instrumented, and only the scene-file sources are built, not the engine.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MPS_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
get_target_property(MPS_TOML_INCLUDE_DIRS tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
add_executable(fuzz_scene_file
  fuzz_scene_file.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/scene_file_prescan.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/scene_file_reader.cpp
  ${PROJECT_SOURCE_DIR}/engine/io/scene_file_writer.cpp
  ${PROJECT_SOURCE_DIR}/engine/options/option_table.cpp)
target_compile_features(fuzz_scene_file PRIVATE cxx_std_20)
target_include_directories(fuzz_scene_file PRIVATE ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/engine ${MPS_TOML_INCLUDE_DIRS})
target_compile_definitions(fuzz_scene_file PRIVATE TOML_HEADER_ONLY=1)
set(MPS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_compile_options(fuzz_scene_file PRIVATE ${MPS_FUZZ_FLAGS} -g -Wall -Wextra -Wpedantic)
target_link_options(fuzz_scene_file PRIVATE ${MPS_FUZZ_FLAGS})
