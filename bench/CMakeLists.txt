# Benchmarks (docs/performance.md). Not tests: only bench_smoke below runs under CTest, so that
# the micro benchmarks keep compiling and running.
find_package(benchmark REQUIRED)

# bench_kernels: Google Benchmark micro benchmarks of the engine's kernels (engine internals).
add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE mps::mps mps::engine_internals benchmark::benchmark)
target_compile_options(bench_kernels PRIVATE -Wall -Wextra -Wpedantic)

# mps_scene_bench: the reference cases end to end through the public API (the engine's
# internals only for the scene-file names of its --preconditioner flag).
add_executable(mps_scene_bench scene_benchmark.cpp)
target_link_libraries(mps_scene_bench PRIVATE mps::mps mps::engine_internals)
target_compile_options(mps_scene_bench PRIVATE -Wall -Wextra -Wpedantic)

if(MPS_NATIVE)
  target_compile_options(bench_kernels PRIVATE -march=native)
  target_compile_options(mps_scene_bench PRIVATE -march=native)
endif()

if(MPS_BUILD_TESTS)
  # The top-level enable_testing() comes after add_subdirectory(bench); enable it here too so
  # that this directory's tests are written into the CTest files.
  enable_testing()
  add_test(NAME bench_smoke
           COMMAND bench_kernels "--benchmark_filter=/2D/N:10000/" --benchmark_min_time=0.01)
  set_tests_properties(bench_smoke PROPERTIES LABELS unit TIMEOUT 300)
endif()

# Preconditioner benchmarks live in their own folder (maintained separately).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/preconditioners/CMakeLists.txt)
  add_subdirectory(preconditioners)
endif()
