/// @brief mps.Options: the engine's Options through the option table
/// (include/mps/option_table.hpp), so that Python sees exactly the keys, types, ranges and errors
/// of scene files and `--set`. `options.solver.tolerance`, `options["solver.tolerance"]`,
/// `options.to_dict()` and `Options(dict)` all go through the table's declarations; a value is set
/// as the text a scene file would hold, so a bad one raises the same InputError.
#include <pybind11/stl.h>

#include <string>
#include <string_view>
#include <vector>

#include "bindings.hpp"
#include "mps/error.hpp"
#include "mps/option_table.hpp"
#include "mps/options.hpp"

namespace mps::python {

namespace {

py::object to_python(const OptionDeclaration& option, const OptionValue& value) {
  switch (option.type) {
    case OptionType::real:
      return py::float_(std::get<double>(value));
    case OptionType::integer:
      return py::int_(std::get<std::int64_t>(value));
    case OptionType::boolean:
      return py::bool_(std::get<bool>(value));
    case OptionType::choice:
      return py::str(std::string(option.choices[std::size_t(std::get<std::int64_t>(value))]));
  }
  return py::none();
}

/// The value as the text a scene file holds: bool -> true/false, int -> digits, float -> the
/// shortest round-trip repr, str -> itself. Anything else is refused naming the field.
std::string to_text(const OptionDeclaration& option, py::handle value) {
  if (PyBool_Check(value.ptr()))
    return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value))
    return value.cast<std::string>();
  if (py::isinstance<py::float_>(value))  // NumPy's floats too (their repr may name the type)
    return py::repr(py::float_(value.cast<double>())).cast<std::string>();
  if (PyIndex_Check(value.ptr()))  // int, and NumPy's integers
    return py::repr(py::int_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
  throw InputError(option.field(), py::repr(value).cast<std::string>(),
                   "expected a number, a bool or a name");
}

const OptionDeclaration& declaration(std::string_view key) {
  const OptionDeclaration* option = find_option(key);
  if (!option)
    throw py::key_error("no option '" + std::string(key) + "' (mps.Options.keys() lists them)");
  return *option;
}

void set_value(Options& options, const std::string& key, py::handle value) {
  const OptionDeclaration* option = find_option(key);
  if (!option)
    throw InputError("options." + key, py::repr(value).cast<std::string>(),
                     "no such option (mps.Options.keys() lists them)");
  set_option(options, key, to_text(*option, value));
}

bool is_section(std::string_view prefix) {
  for (const OptionDeclaration& option : option_declarations()) {
    if (option.key.size() > prefix.size() && option.key.starts_with(prefix) &&
        option.key[prefix.size()] == '.')
      return true;
  }
  return false;
}

/// The names directly below `prefix` ("" for the top level): keys and sections.
std::vector<std::string> names_below(const std::string& prefix) {
  std::vector<std::string> names;
  for (const OptionDeclaration& option : option_declarations()) {
    std::string_view key = option.key;
    if (!prefix.empty()) {
      if (!key.starts_with(prefix + "."))
        continue;
      key.remove_prefix(prefix.size() + 1);
    }
    std::string name(key.substr(0, key.find('.')));
    if (names.empty() || names.back() != name)
      names.push_back(std::move(name));
  }
  return names;
}

/// `options.solver`: attribute access to the keys of one section of an Options object.
struct OptionSection {
  py::object options;  // the mps.Options it reads and writes
  std::string prefix;  // "solver"
};

std::string joined(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

py::object get_attribute(py::object options, const std::string& prefix, const std::string& name) {
  const std::string key = joined(prefix, name);
  if (const OptionDeclaration* option = find_option(key))
    return to_python(*option, option->get(options.cast<const Options&>()));
  if (is_section(key))
    return py::cast(OptionSection{std::move(options), key});
  throw py::attribute_error("mps.Options has no option or section '" + key + "'");
}

void set_attribute(py::object options, const std::string& prefix, const std::string& name,
                   py::handle value) {
  const std::string key = joined(prefix, name);
  if (!find_option(key))
    throw py::attribute_error("mps.Options has no option '" + key +
                              "' (sections are set key by key)");
  set_value(options.cast<Options&>(), key, value);
}

py::dict to_dict(const Options& options) {
  py::dict values;
  for (const OptionDeclaration& option : option_declarations())
    values[py::str(std::string(option.key))] = to_python(option, option.get(options));
  return values;
}

void update(Options& options, const py::dict& values) {
  for (const auto& [key, value] : values)
    set_value(options, py::str(key).cast<std::string>(), value);
}

py::dict describe(const OptionDeclaration& option) {
  static const char* const type_names[] = {"real", "integer", "boolean", "choice"};
  py::dict entry;
  entry["key"] = std::string(option.key);
  entry["type"] = type_names[int(option.type)];
  entry["unit"] = std::string(option.unit);
  entry["doc"] = std::string(option.doc);
  entry["default"] = to_python(option, option.get(Options{}));
  if (option.type == OptionType::real || option.type == OptionType::integer)
    entry["range"] = option.range.text();
  if (option.type == OptionType::choice) {
    py::list choices;
    for (const std::string_view name : option.choices)
      choices.append(std::string(name));
    entry["choices"] = choices;
  }
  entry["flag"] = option.flag.empty() ? std::string() : "--" + std::string(option.flag);
  entry["changes_results"] = option.fingerprinted;
  return entry;
}

}  // namespace

void bind_options(py::module_& module) {
  py::class_<OptionSection>(module, "OptionSection",
                            "One section of an mps.Options (options.solver, options.scheme, ...): "
                            "attribute access to its keys.")
      .def("__getattr__",
           [](const OptionSection& self, const std::string& name) {
             return get_attribute(self.options, self.prefix, name);
           })
      .def("__setattr__",
           [](OptionSection& self, const std::string& name, py::handle value) {
             set_attribute(self.options, self.prefix, name, value);
           })
      .def("__dir__", [](const OptionSection& self) { return names_below(self.prefix); })
      .def("__repr__", [](const OptionSection& self) {
        py::dict values;
        for (const std::string& name : names_below(self.prefix))
          values[py::str(name)] = get_attribute(self.options, self.prefix, name);
        return "<mps options." + self.prefix + " " + py::repr(values).cast<std::string>() + ">";
      });

  py::class_<Options>(module, "Options",
                      "The numerical options, one declaration each in the option table: "
                      "options.beta, options.solver.tolerance, options['solver.tolerance'], "
                      "options.to_dict() and Options(dict). Values are checked as a scene file's "
                      "are (InputError naming options.KEY).")
      .def(py::init([](const py::object& values, const std::string& scheme) {
             Options options;
             options.scheme = scheme_preset(scheme, "scheme");
             if (!values.is_none())
               update(options, values.cast<py::dict>());
             return options;
           }),
           py::arg("values") = py::none(), py::arg("scheme") = "default",
           "Options from the scheme preset ('default' or 'koshizuka_oka_1996'), then `values` "
           "(a dict of dotted keys, as to_dict() gives).")
      .def("__getattr__",
           [](py::object self, const std::string& name) { return get_attribute(self, "", name); })
      .def("__setattr__", [](py::object self, const std::string& name,
                             py::handle value) { set_attribute(self, "", name, value); })
      .def("__getitem__",
           [](const Options& self, const std::string& key) {
             const OptionDeclaration& option = declaration(key);
             return to_python(option, option.get(self));
           })
      .def("__setitem__", [](Options& self, const std::string& key,
                             py::handle value) { set_value(self, key, value); })
      .def("__contains__",
           [](const Options&, const std::string& key) { return find_option(key) != nullptr; })
      .def("__dir__", [](const Options&) { return names_below(""); })
      .def("__eq__",
           [](const Options& a, const Options& b) { return to_dict(a).equal(to_dict(b)); })
      .def("__copy__", [](const Options& self) { return self; })
      .def("__deepcopy__", [](const Options& self, py::dict) { return self; })
      .def(
          "copy", [](const Options& self) { return self; }, "An independent copy.")
      .def("to_dict", &to_dict, "Every option by dotted key, in table order.")
      .def("update", &update, py::arg("values"), "Sets each dotted key of the dict.")
      .def_static(
          "keys",
          [] {
            std::vector<std::string> keys;
            for (const OptionDeclaration& option : option_declarations())
              keys.emplace_back(option.key);
            return keys;
          },
          "Every dotted key of the option table.")
      .def_static(
          "describe", [](const std::string& key) { return describe(declaration(key)); },
          py::arg("key"),
          "The declaration of one key: type, unit, doc, default, range or choices, flag.")
      .def_static("scheme_presets",
                  [] {
                    std::vector<std::string> names;
                    for (const std::string_view name : scheme_preset_names())
                      names.emplace_back(name);
                    return names;
                  })
      .def("__repr__", [](const Options& self) {
        return "mps.Options(" + py::repr(to_dict(self)).cast<std::string>() + ")";
      });
}

}  // namespace mps::python
