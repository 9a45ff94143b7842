# The distributed tests: one Catch2 program run under mpirun on 1, 2 and 4 ranks
# (--oversubscribe: more ranks than this machine's cores, for correctness, not speed).
add_executable(mps_mpi_tests mpi_main.cpp test_subdomains.cpp test_distributed_pressure.cpp
  test_distributed_run.cpp test_distributed_checkpoint.cpp)
target_include_directories(mps_mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mps_mpi_tests PRIVATE mps::distributed Catch2::Catch2 TBB::tbb Eigen3::Eigen)
target_compile_options(mps_mpi_tests PRIVATE -Wall -Wextra -Wpedantic)
foreach(ranks 1 2 4)
  set(name "unit: distributed parts on ${ranks} ranks")
  add_test(NAME "${name}"
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe
            $<TARGET_FILE:mps_mpi_tests> --warn NoTests)
  # OpenMPI refuses root unless told (CI's containers run as root); one thread per rank.
  set_tests_properties("${name}" PROPERTIES LABELS unit TIMEOUT 600 PROCESSORS ${ranks}
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()

# The runner under mpirun against the runner alone (probes, .pvtu frames read by VTK, bad input).
if(TARGET mps_run)
  set(name "unit: mps_run on 2 ranks gives the one-process run")
  add_test(NAME "${name}"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runner/run_distributed_runner_test.sh
            $<TARGET_FILE:mps_run> ${MPIEXEC_EXECUTABLE} ${MPS_TEST_PYTHON})
  set_tests_properties("${name}" PROPERTIES LABELS unit TIMEOUT 300 PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
