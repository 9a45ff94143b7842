add_library(mps
  storage/column_registry.cpp
  neighbors/cell_list.cpp
  neighbors/neighbor_cache.cpp
  operators/lattice_constants.cpp
  scheme/stages.cpp
  solver/incomplete_cholesky.cpp
  solver/aggregation_multigrid.cpp
  scheme/free_surface.cpp
  scheme/pressure_solve.cpp
  scheme/pressure_gradient.cpp
  scheme/moving_walls.cpp
  scheme/permeable_drag.cpp
  scheme/step_guard.cpp
  scheme/wall_containment.cpp
  scheme/distance_walls.cpp
  operators/wall_weight_table.cpp
  geometry/triangle_mesh.cpp
  geometry/mesh_distance.cpp
  waves/elliptic.cpp
  waves/wave_maker.cpp
  waves/wave_probes.cpp
  scene/validation.cpp
  scene/particle_builder.cpp
  scene/builtin_scenes.cpp
  scene/memory_estimate.cpp
  probes/front_probes.cpp
  probes/field_probes.cpp
  probes/pressure_sensor.cpp
  probes/simulation_probes.cpp
  io/vtk_writer.cpp
  io/async_writer.cpp
  editing/fluid_edits.cpp
  io/scene_file_prescan.cpp
  io/scene_file_reader.cpp
  io/scene_file_load.cpp
  io/scene_file_writer.cpp
  io/builtin_scene_files.cpp
  io/probe_recorder.cpp
  options/option_table.cpp
  io/scene_file_probes.cpp
  io/checkpoint.cpp
  io/checkpoint_fingerprint.cpp
  simulation.cpp)
add_library(mps::mps ALIAS mps)
target_compile_features(mps PUBLIC cxx_std_20)
target_include_directories(mps
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mps PRIVATE TBB::tbb Eigen3::Eigen $<BUILD_INTERFACE:mps_xsimd_headers>
  tomlplusplus::tomlplusplus assimp::assimp)
# -fno-math-errno: nothing reads errno after a math call, and without it every std::sqrt of the
# pair loops keeps a branch to the library call that would set it (the same results bit for bit).
target_compile_options(mps PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno)
if(MPS_NATIVE)
  target_compile_options(mps PRIVATE -march=native)
endif()

# The engine's internal headers, for the tests and benchmarks that exercise stages directly.
add_library(mps_engine_internals INTERFACE)
add_library(mps::engine_internals ALIAS mps_engine_internals)
target_include_directories(mps_engine_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mps_engine_internals INTERFACE mps TBB::tbb Eigen3::Eigen $<BUILD_INTERFACE:mps_xsimd_headers>)

# The distributed run's parts (MPI): subdomains, migration, halos and the distributed pressure
# solve, in a library of their own so that the one-process engine neither links nor waits on MPI.
if(MPS_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(mps_distributed
    distributed/communicator.cpp
    distributed/morton_decomposition.cpp
    distributed/particle_migration.cpp
    distributed/halo.cpp
    distributed/distributed_pressure.cpp
    distributed/distributed_multigrid.cpp
    distributed/distributed_simulation.cpp
    distributed/distributed_output.cpp
    distributed/boomeramg_preconditioner.cpp)
  add_library(mps::distributed ALIAS mps_distributed)
  target_link_libraries(mps_distributed PUBLIC mps mps_engine_internals MPI::MPI_CXX)
  find_path(MPS_HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre REQUIRED)
  find_library(MPS_HYPRE_LIBRARY HYPRE REQUIRED)
  target_include_directories(mps_distributed SYSTEM PRIVATE ${MPS_HYPRE_INCLUDE_DIR})
  target_link_libraries(mps_distributed PRIVATE ${MPS_HYPRE_LIBRARY})
  target_compile_options(mps_distributed PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno)
endif()

# Installation: headers, the library and an exported CMake package, so that an outside project
# does find_package(mps CONFIG REQUIRED) and target_link_libraries(app PRIVATE mps::mps).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(mps PROPERTIES EXPORT_NAME mps)
install(TARGETS mps EXPORT mpsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/mps DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT mpsTargets NAMESPACE mps:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mps)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mpsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mpsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mps)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mpsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mpsConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mpsConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mps)
