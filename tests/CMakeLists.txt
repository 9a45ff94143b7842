find_package(Catch2 2 REQUIRED)
include(${Catch2_DIR}/Catch.cmake)

# One Catch2 program; every file below adds its test cases. Test cases tagged [validation] are
# the slow runs against published data: CTest labels them "validation", the rest "unit".
add_executable(mps_tests
  test_column_registry.cpp
  test_cell_list.cpp
  test_operators.cpp
  test_pcg.cpp
  test_loop_team.cpp
  test_preconditioners.cpp
  test_scene.cpp
  test_probes.cpp
  test_pressure_sensor.cpp
  test_vtk.cpp
  test_dam_break.cpp
  test_field_probes.cpp
  test_operator_convergence.cpp
  test_scheme_variants.cpp
  test_density_weight.cpp
  test_stability_guard.cpp
  test_wall_containment.cpp
  test_distance_walls.cpp
  test_triangle_mesh.cpp
  test_mesh_walls.cpp
  test_embedding.cpp
  test_scene_file.cpp
  test_wave_maker.cpp
  test_slope.cpp
  test_waves.cpp
  test_simd.cpp
  test_number_density_stage.cpp
  test_mixed_precision.cpp
  test_float_operator.cpp
  test_dry_walls.cpp
  test_checkpoint.cpp
  test_determinism.cpp
  test_long_run.cpp
  test_input_catalogue.cpp
  test_option_table.cpp
  test_validation.cpp)
target_include_directories(mps_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mps_tests PRIVATE mps::mps mps::engine_internals Catch2::Catch2WithMain Eigen3::Eigen)
target_compile_options(mps_tests PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(mps_tests PRIVATE
  MPS_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MPS_SCENES_DIR="${PROJECT_SOURCE_DIR}/samples/scenes"
  MPS_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs"
  MPS_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions")

# The process test_checkpoint.cpp kills while it writes checkpoints.
add_executable(mps_checkpoint_child checkpoint_child.cpp)
target_link_libraries(mps_checkpoint_child PRIVATE mps::mps)
target_compile_options(mps_checkpoint_child PRIVATE -Wall -Wextra -Wpedantic)
add_dependencies(mps_tests mps_checkpoint_child)
target_compile_definitions(mps_tests PRIVATE
  MPS_CHECKPOINT_CHILD="$<TARGET_FILE:mps_checkpoint_child>")

# --warn NoTests: a test whose name CTest cannot pass back to Catch (a ';' in it splits the
# filter) matches nothing and would count as passed; with it, it fails.
catch_discover_tests(mps_tests TEST_SPEC "~[validation]" TEST_PREFIX "unit: "
  EXTRA_ARGS --warn NoTests PROPERTIES LABELS unit TIMEOUT 300)
catch_discover_tests(mps_tests TEST_SPEC "[validation]" TEST_PREFIX "validation: "
  EXTRA_ARGS --warn NoTests PROPERTIES LABELS validation TIMEOUT 1800)

# The installed CMake package serves an outside project (find_package + mps::mps).
add_test(NAME "unit: installed package builds an outside consumer"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set_tests_properties("unit: installed package builds an outside consumer" PROPERTIES LABELS unit TIMEOUT 300)

# The runner's .pvd, .vtu and CSV output read back by VTK's own reader (Debian python3-vtk9).
set(MPS_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with VTK and matplotlib, for the output tests")
if(TARGET mps_run)
  add_test(NAME "unit: VTK reads the runner's output"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vtk_reader/run_vtk_reader_test.sh $<TARGET_FILE:mps_run>
            ${MPS_TEST_PYTHON})
  set_tests_properties("unit: VTK reads the runner's output" PROPERTIES LABELS unit TIMEOUT 120)
endif()

# The interactive viewer under Xvfb with Mesa's software renderer: it starts, renders frames and
# its screenshot shows the particles.
if(TARGET mps_viewer)
  add_test(NAME "unit: viewer renders a dam break under Xvfb"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/run_viewer_test.sh $<TARGET_FILE:mps_viewer>
            ${MPS_TEST_PYTHON})
  set_tests_properties("unit: viewer renders a dam break under Xvfb" PROPERTIES LABELS unit TIMEOUT 120)
endif()

# The README's embedding example is the sample, line for line, and the sample runs.
add_test(NAME "unit: README embedding example is the compiled sample"
  COMMAND ${MPS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/readme/check_readme_example.py
          ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/samples/embedding/minimal.cpp)
set_tests_properties("unit: README embedding example is the compiled sample" PROPERTIES
  LABELS unit)
if(MPS_BUILD_SAMPLES)
  add_test(NAME "unit: README embedding example runs" COMMAND mps_embedding_minimal)
  set_tests_properties("unit: README embedding example runs" PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "frame 4 t = .*steps; front at 0\\.[0-9]+ m")
endif()

# The runner on a scene file: the shipped dam break runs briefly and writes its probe columns
# and frames; a file with an unknown key is an input error naming the key and the line.
if(TARGET mps_run)
  add_test(NAME "unit: runner runs a scene file"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runner/run_scene_file_test.sh $<TARGET_FILE:mps_run>
            ${PROJECT_SOURCE_DIR}/samples/scenes)
  add_test(NAME "unit: runner rejects a bad scene file with key and line"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runner/run_bad_scene_file_test.sh $<TARGET_FILE:mps_run>)
  add_test(NAME "unit: runner restarts from its checkpoint bit for bit"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runner/run_restart_test.sh $<TARGET_FILE:mps_run>)
  add_test(NAME "unit: runner list and preconditioner flags take effect and refuse bad values"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runner/run_flags_test.sh $<TARGET_FILE:mps_run>)
  set_tests_properties("unit: runner runs a scene file"
    "unit: runner rejects a bad scene file with key and line"
    "unit: runner restarts from its checkpoint bit for bit"
    "unit: runner list and preconditioner flags take effect and refuse bad values"
    PROPERTIES LABELS unit TIMEOUT 60)
endif()

# The Python module (-DMPS_BUILD_PYTHON=ON): each pytest file one test, run with the interpreter
# Debian's pybind11 and NumPy belong to, importing the package from the build tree.
if(TARGET mps_python AND TARGET mps_run)
  set(MPS_PYTHON_TEST_FILES test_options test_scenes test_simulation test_threads test_output
    test_readme)
  foreach(name IN LISTS MPS_PYTHON_TEST_FILES)
    add_test(NAME "unit: python ${name}"
      COMMAND ${MPS_TEST_PYTHON} -m pytest -q -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/python/${name}.py)
    set_tests_properties("unit: python ${name}" PROPERTIES LABELS unit TIMEOUT 300
      ENVIRONMENT "MPS_PYTHON_DIR=${PROJECT_BINARY_DIR}/python;MPS_RUN=$<TARGET_FILE:mps_run>")
  endforeach()
  add_test(NAME "unit: python package installs and imports from the prefix"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_installed_test.sh ${PROJECT_BINARY_DIR}
            ${MPS_PYTHON_INSTALL_DIR} ${MPS_TEST_PYTHON})
  set_tests_properties("unit: python package installs and imports from the prefix" PROPERTIES
    LABELS unit TIMEOUT 300)
  add_test(NAME "unit: python samples plot the front, the sweep and the wave"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_samples_test.sh ${PROJECT_BINARY_DIR}
            ${MPS_TEST_PYTHON})
  set_tests_properties("unit: python samples plot the front, the sweep and the wave" PROPERTIES
    LABELS unit TIMEOUT 300)
endif()

# The distributed parts under mpirun (-DMPS_WITH_MPI=ON).
if(MPS_WITH_MPI)
  add_subdirectory(mpi)
endif()
