cmake_minimum_required(VERSION 3.25)
project(mps VERSION 0.1.0 LANGUAGES CXX)

option(MPS_BUILD_TESTS "Build the Catch2 test suite" ON)
option(MPS_BUILD_SAMPLES "Build the sample programs (the command-line runner)" ON)
option(MPS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MPS_NATIVE "Compile for the host CPU (-march=native)" OFF)
option(MPS_BUILD_FUZZERS "Build the libFuzzer targets (clang only; scripts/fuzz.sh)" OFF)
option(MPS_BUILD_VIEWER "Build the interactive viewer sample (GLFW, OpenGL, Dear ImGui)" OFF)
option(MPS_BUILD_PYTHON "Build the Python module mps (pybind11, NumPy)" OFF)
option(MPS_WITH_MPI "Build the distributed (MPI) subdomains, halos and pressure solve (OpenMPI)" OFF)
option(MPS_WITH_OPENVDB "Build mps_distance_bench: the exact mesh distance against OpenVDB's level set" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(xsimd REQUIRED)
# Scene files (TOML); Debian libtomlplusplus-dev ships a CMake package.
find_package(tomlplusplus REQUIRED)
# Triangle meshes (STL, OBJ): Debian libassimp-dev.
find_package(assimp REQUIRED)
# Debian's xsimd 8 target names a library "xtl" that the header-only use does not need: take
# only its include directories.
get_target_property(MPS_XSIMD_INCLUDE_DIRS xsimd INTERFACE_INCLUDE_DIRECTORIES)
add_library(mps_xsimd_headers INTERFACE)
target_include_directories(mps_xsimd_headers SYSTEM INTERFACE ${MPS_XSIMD_INCLUDE_DIRS})

if(MPS_BUILD_PYTHON)
  # The module links the static engine into a shared object. No semantic interposition: the
  # engine's calls stay direct and inlinable as in a non-PIC build.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

add_subdirectory(engine)

if(MPS_BUILD_SAMPLES OR MPS_BUILD_BENCHMARKS)
  add_subdirectory(samples/common)
endif()
if(MPS_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
if(MPS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(MPS_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(MPS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MPS_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
