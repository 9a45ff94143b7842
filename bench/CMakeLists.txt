# Benchmarks (docs/performance.md). Not tests: only bench_smoke below runs under CTest, so that
# the micro benchmarks keep compiling and running.
find_package(benchmark REQUIRED)

# bench_kernels: Google Benchmark micro benchmarks of the engine's kernels (engine internals).
add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE mps::mps mps::engine_internals benchmark::benchmark)
# The scalar reference operators it measures the fused kernels against (tests/support).
target_include_directories(bench_kernels PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(bench_kernels PRIVATE -Wall -Wextra -Wpedantic)

# mps_scene_bench: the reference cases end to end through the public API, with the runner's
# command line (samples/common).
add_executable(mps_scene_bench scene_benchmark.cpp)
target_link_libraries(mps_scene_bench PRIVATE mps_command_line mps::engine_internals)
target_compile_options(mps_scene_bench PRIVATE -Wall -Wextra -Wpedantic)

# mps_distributed_bench: the dam break across the ranks of an MPI launch (docs/scaling.md).
if(MPS_WITH_MPI)
  add_executable(mps_distributed_bench distributed_scaling.cpp)
  target_link_libraries(mps_distributed_bench PRIVATE mps::distributed)
  target_compile_options(mps_distributed_bench PRIVATE -Wall -Wextra -Wpedantic)
endif()

# mps_distance_bench: the exact signed distance to a mesh against OpenVDB's level set of it
# (docs/performance.md, "Signed distance to meshes"); with -DMPS_WITH_OPENVDB=ON.
if(MPS_WITH_OPENVDB)
  list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)
  find_package(OpenVDB REQUIRED)
  find_package(CLI11 CONFIG REQUIRED)
  add_executable(mps_distance_bench signed_distance_compare.cpp)
  target_link_libraries(mps_distance_bench PRIVATE mps::mps mps::engine_internals OpenVDB::openvdb
                                                   CLI11::CLI11)
  target_include_directories(mps_distance_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(mps_distance_bench PRIVATE -Wall -Wextra -Wpedantic)
endif()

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
  # The scene benchmark end to end on 20 steps of the 2D case (re-sorting at every build), and
  # a bad flag refused with its value.
  add_test(NAME scene_bench_smoke
           COMMAND mps_scene_bench --case 2d --threads 1 --end-time 0.004 --resort-interval 1)
  set_tests_properties(scene_bench_smoke PROPERTIES LABELS unit TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "  2d   1    5000    442     896    6338     20")
  # A traced particle: fluid id 1400 sits 1.5 l0 above the floor, 2 l0 from the floor's wall
  # layer, for the 5 steps of 1 ms.
  add_test(NAME scene_bench_traces_a_particle
           COMMAND mps_scene_bench --case 2d --threads 1 --end-time 0.001 --trace-particle 1400)
  set_tests_properties(scene_bench_traces_a_particle PROPERTIES LABELS unit TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "trace step 5 t 0.001 x 0.0625[0-9]* 0.0074[0-9]* u .* nearest_wall_l0 1.99")
  if(MPS_WITH_OPENVDB)
    # The mesh-distance comparison on a few queries: every mesh and method gives its row.
    add_test(NAME distance_bench_smoke
             COMMAND mps_distance_bench --queries 2000 --voxels-per-l0 2)
    set_tests_properties(distance_bench_smoke PROPERTIES LABELS unit TIMEOUT 120
                         PASS_REGULAR_EXPRESSION "plate 40 x 40 x 0.4 l0 +OpenVDB h = l0/2")
    add_test(NAME distance_bench_refuses_bad_flag COMMAND mps_distance_bench --queries 0)
    set_tests_properties(distance_bench_refuses_bad_flag PROPERTIES LABELS unit
                         PASS_REGULAR_EXPRESSION "--queries: Value 0 not in range 1 to 100000000")
  endif()
  add_test(NAME scene_bench_refuses_bad_flag COMMAND mps_scene_bench --resort-interval -1)
  set_tests_properties(scene_bench_refuses_bad_flag PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "--resort-interval = -1: .*resort_interval = -1: must be >= 0")
endif()

# Preconditioner benchmarks live in their own folder (maintained separately).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/preconditioners/CMakeLists.txt)
  add_subdirectory(preconditioners)
endif()
