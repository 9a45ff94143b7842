/// @brief The pieces of the Python module `mps._core`, one file each: errors, options, scenes,
/// simulations. module.cpp calls the binders in this order (each uses the types of the ones
/// before it).
#pragma once

#include <pybind11/pybind11.h>

#include <variant>

#include "mps/scene_file.hpp"

namespace mps::python {

namespace py = pybind11;

/// A scene file of either dimension as Python holds it (mps.Scene).
struct SceneHandle {
  AnySceneFile file;
  int dimension() const noexcept { return file.index() == 0 ? 2 : 3; }
};

/// mps.InputError (ValueError), mps.CheckpointError (InputError), mps.SimulationError
/// (RuntimeError), with the C++ exceptions' fields as attributes.
void bind_errors(py::module_& module);
/// mps.Options over the option table: attribute access by section, item access by dotted key,
/// dict round trip.
void bind_options(py::module_& module);
/// mps.Scene (a scene file of either dimension) and the functions that make one.
void bind_scenes(py::module_& module);
/// mps.Simulation, mps.RunControl, mps.StepReport, the particle views and checkpoints.
void bind_simulation(py::module_& module);

}  // namespace mps::python
