add_executable(mps_run runner/main.cpp runner/run_options.cpp runner/scene_run.cpp)
target_link_libraries(mps_run PRIVATE mps_command_line)
# Under mpirun, the run split across the ranks (-DMPS_WITH_MPI=ON).
if(MPS_WITH_MPI)
  target_sources(mps_run PRIVATE runner/distributed_run.cpp)
  target_link_libraries(mps_run PRIVATE mps::distributed)
  target_compile_definitions(mps_run PRIVATE MPS_WITH_MPI=1)
endif()
target_compile_options(mps_run PRIVATE -Wall -Wextra -Wpedantic)

add_executable(mps_embedding_minimal embedding/minimal.cpp)
target_link_libraries(mps_embedding_minimal PRIVATE mps::mps)
target_compile_options(mps_embedding_minimal PRIVATE -Wall -Wextra -Wpedantic)

if(MPS_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
