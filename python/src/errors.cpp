/// @brief The engine's exceptions as Python exceptions that keep their fields: InputError (a
/// ValueError) with `field` and `value`, CheckpointError (an InputError), SimulationError (a
/// RuntimeError) with `check`, `particle` (the stable id, -1 for none) and `time`.
#include <exception>
#include <initializer_list>
#include <utility>

#include "bindings.hpp"
#include "mps/checkpoint.hpp"
#include "mps/error.hpp"

namespace mps::python {

namespace {

using Attribute = std::pair<const char*, py::object>;

/// Raises the module's exception class `name` with `message` and the attributes. The class is
/// looked up in the module at each raise (no process-wide handle to keep).
void raise(const char* name, const char* message, std::initializer_list<Attribute> attributes) {
  const py::object type = py::module_::import("mps._core").attr(name);
  const py::object error = type(message);
  for (const auto& [key, value] : attributes)
    error.attr(key) = value;
  PyErr_SetObject(type.ptr(), error.ptr());
}

py::object new_exception(py::module_& module, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("mps.") + name;
  py::object type = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr));
  if (!type)
    throw py::error_already_set();
  module.add_object(name, type);
  return type;
}

}  // namespace

void bind_errors(py::module_& module) {
  const py::object input_error = new_exception(
      module, "InputError", PyExc_ValueError,
      "Bad input: `field` names the offending field (e.g. 'options.solver.tolerance') "
      "and `value` the value it had.");
  new_exception(
      module, "CheckpointError", input_error.ptr(),
      "A checkpoint that cannot be read or does not belong to the simulation: `field` "
      "names what is wrong ('checkpoint.fingerprint', ...), `value` what the file holds.");
  new_exception(module, "SimulationError", PyExc_RuntimeError,
                "A simulation that can no longer continue: `check` ('non_finite', 'cfl', 'domain', "
                "'solver'), `particle` (stable id, -1 for none), `time` [s]. The simulation keeps "
                "its last good state.");
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error)
        std::rethrow_exception(error);
    } catch (const CheckpointError& e) {
      raise("CheckpointError", e.what(),
            {{"field", py::str(e.field())}, {"value", py::str(e.value())}});
    } catch (const InputError& e) {
      raise("InputError", e.what(), {{"field", py::str(e.field())}, {"value", py::str(e.value())}});
    } catch (const SimulationError& e) {
      raise("SimulationError", e.what(),
            {{"check", py::str(e.check())},
             {"particle", py::int_(e.particle_id())},
             {"time", py::float_(e.time())}});
    }
  });
}

}  // namespace mps::python
