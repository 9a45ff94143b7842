/// @brief mps.Scene: a scene file of either dimension (include/mps/scene_file.hpp) as one Python
/// type: a built-in scene by name, a .toml file, TOML text, or built field by field. The fields
/// every scene has (spacing, fluid, gravity, tank, obstacle boxes, fluid blocks, end time, the
/// options and the output settings) are attributes; the rest (moving walls, slopes, meshes,
/// probes) come from scene-file text, and to_toml() writes the whole file back.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "mps/error.hpp"
#include "mps/scene_file.hpp"

namespace mps::python {

namespace {

template <class Function>
decltype(auto) visit(SceneHandle& scene, Function&& function) {
  return std::visit(std::forward<Function>(function), scene.file);
}
template <class Function>
decltype(auto) visit(const SceneHandle& scene, Function&& function) {
  return std::visit(std::forward<Function>(function), scene.file);
}

template <int Dim>
Vec<Dim> to_vec(py::handle value, const std::string& field) {
  const auto text = [&] { return py::repr(value).cast<std::string>(); };
  if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value))
    throw InputError(field, text(), "expected " + std::to_string(Dim) + " numbers");
  const auto items = value.cast<py::sequence>();
  if (items.size() != std::size_t(Dim))
    throw InputError(field, text(), "expected " + std::to_string(Dim) + " numbers");
  Vec<Dim> vector{};
  for (int d = 0; d < Dim; ++d) {
    try {
      vector[d] = items[d].cast<double>();
    } catch (const py::cast_error&) {
      throw InputError(field, text(), "expected " + std::to_string(Dim) + " numbers");
    }
  }
  return vector;
}

template <int Dim>
py::tuple from_vec(const Vec<Dim>& vector) {
  py::tuple tuple(Dim);
  for (int d = 0; d < Dim; ++d)
    tuple[d] = vector[d];
  return tuple;
}

template <int Dim>
Box<Dim> to_box(py::handle value, const std::string& field) {
  if (!py::isinstance<py::sequence>(value) || py::len(value) != 2)
    throw InputError(field, py::repr(value).cast<std::string>(), "expected (lo, hi)");
  const auto corners = value.cast<py::sequence>();
  return Box<Dim>{to_vec<Dim>(corners[0], field + ".lo"), to_vec<Dim>(corners[1], field + ".hi")};
}

template <int Dim>
py::tuple from_box(const Box<Dim>& box) {
  return py::make_tuple(from_vec<Dim>(box.lo), from_vec<Dim>(box.hi));
}

template <int Dim>
std::vector<Box<Dim>> to_boxes(py::handle value, const std::string& field) {
  std::vector<Box<Dim>> boxes;
  if (!py::isinstance<py::sequence>(value))
    throw InputError(field, py::repr(value).cast<std::string>(), "expected a list of (lo, hi)");
  std::size_t index = 0;
  for (const py::handle box : value.cast<py::sequence>())
    boxes.push_back(to_box<Dim>(box, field + "[" + std::to_string(index++) + "]"));
  return boxes;
}

template <int Dim>
py::list from_boxes(const std::vector<Box<Dim>>& boxes) {
  py::list list;
  for (const Box<Dim>& box : boxes)
    list.append(from_box<Dim>(box));
  return list;
}

double number(py::handle value, const std::string& field) {
  try {
    return value.cast<double>();
  } catch (const py::cast_error&) {
    throw InputError(field, py::repr(value).cast<std::string>(), "expected a number");
  }
}

/// A scene field as Python sees it, and back (InputError naming `field` for a bad value).
py::object to_python(double value) {
  return py::float_(value);
}
py::object to_python(const std::string& value) {
  return py::str(value);
}
template <std::size_t Dim>  // Vec<Dim> is std::array<Real, Dim>: its size deduces as std::size_t
py::object to_python(const std::array<Real, Dim>& value) {
  return from_vec<int(Dim)>(value);
}
template <int Dim>
py::object to_python(const Box<Dim>& value) {
  return from_box<Dim>(value);
}
template <int Dim>
py::object to_python(const std::vector<Box<Dim>>& value) {
  return from_boxes<Dim>(value);
}
void assign(double& target, py::handle value, const std::string& field) {
  target = number(value, field);
}
void assign(std::string& target, py::handle value, const std::string&) {
  target = py::str(value).cast<std::string>();
}
template <std::size_t Dim>
void assign(std::array<Real, Dim>& target, py::handle value, const std::string& field) {
  target = to_vec<int(Dim)>(value, field);
}
template <int Dim>
void assign(Box<Dim>& target, py::handle value, const std::string& field) {
  target = to_box<Dim>(value, field);
}
template <int Dim>
void assign(std::vector<Box<Dim>>& target, py::handle value, const std::string& field) {
  target = to_boxes<Dim>(value, field);
}

/// A read-write property over the member that `member(file)` names in a scene file of either
/// dimension (a generic lambda returning a reference); `field` names it in errors.
template <class Member>
void field_property(py::class_<SceneHandle>& type, const char* name, const char* field,
                    Member member, const char* doc) {
  type.def_property(
      name,
      [member](const SceneHandle& self) {
        return visit(self, [&](const auto& file) { return to_python(member(file)); });
      },
      [member, field](SceneHandle& self, py::handle value) {
        visit(self, [&](auto& file) { assign(member(file), value, field); });
      },
      doc);
}

}  // namespace

void bind_scenes(py::module_& module) {
  py::class_<SceneHandle> type(
      module, "Scene",
      "A whole run in one object (a scene file): the scene, its options, probes and output "
      "settings. mps.builtin_scene(name), mps.load_scene(path), mps.parse_scene(text) or "
      "mps.Scene(dimension) and its attributes.");
  type.def(py::init([](int dimension) {
             if (dimension == 2)
               return SceneHandle{SceneFile<2>{}};
             if (dimension == 3)
               return SceneHandle{SceneFile<3>{}};
             throw InputError("dimension", std::to_string(dimension), "must be 2 or 3");
           }),
           py::arg("dimension"),
           "An empty scene of that dimension (default options, no probes): set l0, tank, "
           "fluid_blocks and gravity before building a Simulation.");
  type.def_property_readonly("dimension", &SceneHandle::dimension);
  field_property(
      type, "name", "scene.name", [](auto& file) -> auto& { return file.scene.name; },
      "name of the scene");
  field_property(
      type, "l0", "scene.l0", [](auto& file) -> auto& { return file.scene.l0; },
      "particle spacing [m]");
  field_property(
      type, "end_time", "scene.end_time", [](auto& file) -> auto& { return file.scene.end_time; },
      "default simulated time [s]");
  field_property(
      type, "density", "scene.fluid.density",
      [](auto& file) -> auto& { return file.scene.fluid.density; }, "fluid density rho [kg/m^3]");
  field_property(
      type, "viscosity", "scene.fluid.viscosity",
      [](auto& file) -> auto& { return file.scene.fluid.viscosity; },
      "kinematic viscosity nu [m^2/s]");
  field_property(
      type, "gravity", "scene.gravity", [](auto& file) -> auto& { return file.scene.gravity; },
      "gravity [m/s^2], the last axis up");
  field_property(
      type, "tank", "scene.tank", [](auto& file) -> auto& { return file.scene.tank; },
      "interior of the container (lo, hi); its top is open");
  field_property(
      type, "fluid_blocks", "scene.fluid_blocks",
      [](auto& file) -> auto& { return file.scene.fluid_blocks; },
      "boxes (lo, hi) filled with fluid on the lattice");
  field_property(
      type, "obstacles", "scene.obstacles",
      [](auto& file) -> auto& { return file.scene.obstacles; },
      "solid boxes (lo, hi) inside the tank");
  field_property(
      type, "output_folder", "output.folder",
      [](auto& file) -> auto& { return file.output.folder; }, "the scene file's output folder");
  field_property(
      type, "frame_interval", "output.frame_interval",
      [](auto& file) -> auto& { return file.output.frame_interval; },
      "simulated seconds between VTK frames (0: none)");
  type.def_property(
      "options",
      [](const SceneHandle& self) {
        return visit(self, [](const auto& file) { return py::cast(file.options); });
      },
      [](SceneHandle& self, const Options& options) {
        visit(self, [&](auto& file) { file.options = options; });
      },
      "the scene file's options (a copy: assign it back after changing it)");
  type.def_property_readonly(
      "probe_columns",
      [](const SceneHandle& self) {
        return visit(self, [](const auto& file) { return probe_columns(file.probes); });
      },
      "the columns Simulation.probes() returns, in order");
  type.def(
      "to_toml",
      [](const SceneHandle& self) {
        return visit(self, [](const auto& file) { return write_scene_file(file); });
      },
      "The scene file's text, every key written (parse_scene reads it back bit for bit).");
  type.def("copy", [](const SceneHandle& self) { return self; });
  type.def("__copy__", [](const SceneHandle& self) { return self; });
  type.def("__deepcopy__", [](const SceneHandle& self, py::dict) { return self; });
  type.def("__repr__", [](const SceneHandle& self) {
    return visit(self, [&](const auto& file) {
      return "<mps.Scene '" + file.scene.name + "' " + std::to_string(self.dimension()) +
             "D l0=" + py::repr(py::float_(file.scene.l0)).cast<std::string>() + ">";
    });
  });

  module.def(
      "builtin_scene_names", [] { return builtin_scene_names(); }, "Names of the built-in scenes.");
  module.def(
      "builtin_scene",
      [](const std::string& name, double resolution, double l0, bool solid_layer) {
        return SceneHandle{builtin_scene_file(name, BuiltinSceneSize{resolution, l0, solid_layer})};
      },
      py::arg("name"), py::arg("resolution") = 20.0, py::arg("l0") = 0.0,
      py::arg("solid_layer") = false,
      "A built-in scene as the scene file that runs it: `resolution` = L / l0 of a dam break "
      "(H / l0 of a tank), or `l0` [m] instead.");
  module.def(
      "load_scene",
      [](const std::filesystem::path& path) { return SceneHandle{load_scene_file(path)}; },
      py::arg("path"), "Reads a .toml scene file (meshes relative to its folder).");
  module.def(
      "parse_scene",
      [](const std::string& text, const std::string& source_name) {
        return SceneHandle{parse_scene_file(text, source_name)};
      },
      py::arg("text"), py::arg("source_name") = "scene", "A scene file from its text.");
}

}  // namespace mps::python
