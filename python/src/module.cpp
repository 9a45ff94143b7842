/// @brief The compiled part of the Python package `mps` (python/mps/__init__.py re-exports it).
#include <pybind11/pybind11.h>

#include "bindings.hpp"

PYBIND11_MODULE(_core, module) {
  module.doc() = "mps: Moving Particle Semi-implicit fluid engine (the C++ library, bound)";
  mps::python::bind_errors(module);
  mps::python::bind_options(module);
  mps::python::bind_scenes(module);
  mps::python::bind_simulation(module);
}
