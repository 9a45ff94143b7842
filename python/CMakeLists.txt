# The Python package `mps`: python/mps/__init__.py and the compiled module mps._core (pybind11),
# built into <build>/python/mps (importable with PYTHONPATH=<build>/python) and installed by
# `cmake --install` into <prefix>/lib/python3.X/site-packages/mps.
# The interpreter Debian's pybind11, NumPy and pytest belong to (a python3 earlier on PATH may be
# another build of the same version without them).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(mps_python MODULE NO_EXTRAS
  src/module.cpp
  src/errors.cpp
  src/options.cpp
  src/scenes.cpp
  src/simulation.cpp)
target_link_libraries(mps_python PRIVATE mps::mps)
target_compile_options(mps_python PRIVATE -Wall -Wextra -Wpedantic)
set(MPS_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/mps)
# NO_EXTRAS: no link-time optimisation of the module (the engine is a compiled library; LTO would
# only lengthen the link); symbols hidden as pybind11 recommends.
set_target_properties(mps_python PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${MPS_PYTHON_PACKAGE_DIR})
# The pure-Python part beside the module, so that the build tree is an importable package.
add_custom_command(TARGET mps_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/mps/__init__.py
          ${MPS_PYTHON_PACKAGE_DIR}/__init__.py)

set(MPS_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
  CACHE STRING "Where cmake --install puts the package mps, relative to the prefix")
install(TARGETS mps_python LIBRARY DESTINATION ${MPS_PYTHON_INSTALL_DIR}/mps)
install(FILES mps/__init__.py DESTINATION ${MPS_PYTHON_INSTALL_DIR}/mps)
