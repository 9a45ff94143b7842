/// @brief Scene-file reader: TOML (toml++) onto Scene, Options, probes and outputs. Every key is
/// checked for its type and shape; errors name the key's dotted path and its line.
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "io/scene_file_keys.hpp"
#include "io/scene_file_prescan.hpp"
#include "mps/error.hpp"
#include "mps/option_table.hpp"
#include "mps/scene_file.hpp"

namespace mps {
namespace {

using namespace scene_file;

/// "path[index]" (built by appending: GCC 12 warns falsely (-Wrestrict) on literal + string).
std::string indexed(std::string path, std::size_t index) {
  path += '[';
  path += std::to_string(index);
  path += ']';
  return path;
}

std::string member(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

/// "(scene.toml, line 12, column 5)".
std::string location(const toml::source_region& region) {
  std::string text = "(";
  if (region.path && !region.path->empty())
    text += *region.path + ", ";
  text += "line " + std::to_string(region.begin.line) + ", column " +
          std::to_string(region.begin.column) + ")";
  return text;
}

/// Appends the node as TOML-like text, on one line. (Not toml++'s own formatter: version 3.3
/// estimates line widths with log10 of |x| < 1 cast to size_t, undefined behaviour the fuzzer
/// found; tests/fuzz/regressions/crash-2797b869...)
void render_into(std::string& out, const toml::node& node) {
  constexpr std::size_t enough = 80;
  if (out.size() > enough)
    return;
  if (const auto* values = node.as_array()) {
    out += '[';
    for (std::size_t k = 0; k < values->size() && out.size() <= enough; ++k) {
      out += k ? ", " : "";
      render_into(out, (*values)[k]);
    }
    out += ']';
  } else if (const auto* table = node.as_table()) {
    out += '{';
    for (const auto& [key, value] : *table) {
      if (out.size() > enough)
        break;
      out += (out.back() == '{' ? " " : ", ") + std::string(key.str()) + " = ";
      render_into(out, value);
    }
    out += " }";
  } else if (const auto* text = node.as_string()) {
    out += '"' + text->get() + '"';
  } else if (const auto* real = node.as_floating_point()) {
    char buffer[64];
    out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, real->get()).ptr);
  } else if (const auto* whole = node.as_integer()) {
    out += std::to_string(whole->get());
  } else if (const auto* flag = node.as_boolean()) {
    out += flag->get() ? "true" : "false";
  } else {
    std::ostringstream stream;  // dates and times
    node.visit([&](const auto& value) { stream << value; });
    out += stream.str();
  }
}

/// The node as text short enough for a message, on one line.
std::string render(const toml::node& node) {
  std::string text;
  render_into(text, node);
  for (char& c : text) {
    if (c == '\n' || c == '\r')
      c = ' ';
  }
  if (text.size() > 60)
    text = text.substr(0, 57) + "...";
  return text;
}

[[noreturn]] void fail(const std::string& path, const toml::node& node, const std::string& why) {
  throw InputError(path, render(node), why + " " + location(node.source()));
}

/// fail() with "expected one of a, b, c".
[[noreturn]] void fail_not_one_of(const std::string& path, const toml::node& node,
                                  std::span<const std::string_view> names) {
  std::string allowed;
  for (const std::string_view name : names)
    allowed += (allowed.empty() ? "" : ", ") + std::string(name);
  fail(path, node, "expected one of " + allowed);
}

double number(const toml::node& node, const std::string& path) {
  if (const auto* value = node.as_floating_point())
    return value->get();
  if (const auto* value = node.as_integer())
    return static_cast<double>(value->get());
  fail(path, node, "expected a number");
}

int integer(const toml::node& node, const std::string& path) {
  const auto* value = node.as_integer();
  if (!value)
    fail(path, node, "expected an integer");
  if (value->get() < std::numeric_limits<int>::min() ||
      value->get() > std::numeric_limits<int>::max())
    fail(path, node, "integer out of range");
  return static_cast<int>(value->get());
}

bool boolean(const toml::node& node, const std::string& path) {
  const auto* value = node.as_boolean();
  if (!value)
    fail(path, node, "expected true or false");
  return value->get();
}

std::string text(const toml::node& node, const std::string& path) {
  const auto* value = node.as_string();
  if (!value)
    fail(path, node, "expected a string");
  return value->get();
}

/// The index of the node's name in `names`.
std::size_t name_index(const toml::node& node, const std::string& path,
                       std::span<const std::string_view> names) {
  const std::string name = text(node, path);
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == name)
      return k;
  }
  fail_not_one_of(path, node, names);
}

const toml::array& array(const toml::node& node, const std::string& path) {
  const auto* value = node.as_array();
  if (!value)
    fail(path, node, "expected an array");
  return *value;
}

/// The node as a T: a number, true or false, a string, an enumerator's name, a point or
/// vector (an array of exactly N numbers) or an array of those.
template <class T>
T value_as(const toml::node& node, const std::string& path) {
  if constexpr (std::is_same_v<T, double>) {
    return number(node, path);
  } else if constexpr (std::is_same_v<T, bool>) {
    return boolean(node, path);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return text(node, path);
  } else if constexpr (std::is_enum_v<T>) {
    return static_cast<T>(name_index(node, path, names_of(T{})));
  } else {
    const auto& values = array(node, path);
    T result{};
    if constexpr (requires { std::tuple_size<T>::value; }) {
      if (values.size() != result.size())
        fail(path, node,
             "expected an array of " + std::to_string(result.size()) + " numbers, got " +
                 std::to_string(values.size()) + " elements");
      for (std::size_t k = 0; k < result.size(); ++k)
        result[k] = number(values[k], indexed(path, k));
    } else {
      for (std::size_t k = 0; k < values.size(); ++k)
        result.push_back(value_as<typename T::value_type>(values[k], indexed(path, k)));
    }
    return result;
  }
}

/// One table of the file: hands out its keys and, at the end, rejects any it did not read.
class Fields {
 public:
  Fields(const toml::node& node, std::string path) : path_(std::move(path)) {
    table_ = node.as_table();
    if (!table_)
      fail(path_.empty() ? "(document)" : path_, node, "expected a table");
  }
  Fields(const Fields&) = delete;
  Fields& operator=(const Fields&) = delete;

  std::string path_of(std::string_view key) const { return member(path_, key); }

  /// The node under `key`, or null if the key is absent; either way the key counts as known.
  const toml::node* take(std::string_view key) {
    known_.emplace_back(key);
    return table_->get(key);
  }

  const toml::node& require(std::string_view key) {
    const toml::node* node = take(key);
    if (!node)
      throw InputError(path_of(key), "(missing)", "is required " + location(table_->source()));
    return *node;
  }

  /// Reads every key of `target` (Keys<T>), in order: a required one must be present, an
  /// absent one keeps its default.
  template <class T>
  void read_keys(T& target) {
    for_each_key<T>([&](const auto& key) {
      const toml::node* node = key.required ? &require(key.name) : take(key.name);
      if (!node)
        return;
      auto& value = key.of(target);
      value = value_as<std::remove_cvref_t<decltype(value)>>(*node, path_of(key.name));
      if (key.check && !key.check(value).empty())
        fail(path_of(key.name), *node, std::string(key.check(value)));
    });
  }

  /// Unknown keys are errors: a misspelt key would otherwise silently keep its default.
  void reject_unknown() const {
    for (const auto& [key, node] : *table_) {
      bool known = false;
      for (const auto& name : known_)
        known = known || name == key.str();
      if (!known)
        throw InputError(path_of(key.str()), render(node), "unknown key " + location(key.source()));
    }
  }

 private:
  const toml::table* table_ = nullptr;
  std::string path_;
  std::vector<std::string> known_;
};

/// Calls read(element, path) for each table of an array of tables ([[obstacles]] ...).
template <class Read>
void each_table(Fields& fields, std::string_view key, Read&& read) {
  const toml::node* node = fields.take(key);
  if (!node)
    return;
  const std::string path = fields.path_of(key);
  const auto& elements = array(*node, path);
  for (std::size_t k = 0; k < elements.size(); ++k) {
    Fields element(elements[k], indexed(path, k));
    read(element);
    element.reject_unknown();
  }
}

/// Calls read(fields) on the sub-table `key` if present.
template <class Read>
void sub_table(Fields& fields, std::string_view key, Read&& read) {
  if (const toml::node* node = fields.take(key)) {
    Fields table(*node, fields.path_of(key));
    read(table);
    table.reject_unknown();
  }
}

/// The sub-table `key` into `target` if present.
template <class T>
void read_table(Fields& fields, std::string_view key, T& target) {
  sub_table(fields, key, [&](Fields& table) { table.read_keys(target); });
}

/// Each table of the array of tables `key` into an element of `targets`.
template <class T>
void read_tables(Fields& fields, std::string_view key, std::vector<T>& targets) {
  each_table(fields, key, [&](Fields& table) { table.read_keys(targets.emplace_back()); });
}

template <int Dim>
void read_motion(Fields& fields, PrescribedMotion<Dim>& motion) {
  fields.read_keys(motion);
  auto one_per_time = [&](std::string_view key, std::size_t size) {
    if (size != motion.time.size())
      fail(fields.path_of(key), *fields.take(key),
           "needs one entry per time (" + std::to_string(motion.time.size()) + "), got " +
               std::to_string(size));
  };
  one_per_time("displacement", motion.displacement.size());
  one_per_time("velocity", motion.velocity.size());
}

template <int Dim>
void read_moving_wall(Fields& fields, MovingWall<Dim>& wall) {
  fields.read_keys(wall);
  sub_table(fields, "motion", [&](Fields& motion) { read_motion<Dim>(motion, wall.motion); });
  sub_table(fields, "wave", [&](Fields& wave) { wave.read_keys(wall.wave.emplace()); });
  if (wall.wave && !wall.motion.time.empty())
    fail(fields.path_of("wave"), *fields.take("wave"),
         "a moving wall follows a motion table or a wave, not both");
}

/// One option's node as its declared type (the range is checked by validate()).
OptionValue option_value(const OptionDeclaration& option, const toml::node& node,
                         const std::string& path) {
  switch (option.type) {
    case OptionType::real:
      return number(node, path);
    case OptionType::integer: {
      const auto* value = node.as_integer();
      if (!value)
        fail(path, node, "expected an integer");
      if (!option.storable.contains(static_cast<double>(value->get())))
        fail(path, node, "integer out of range");
      return value->get();
    }
    case OptionType::boolean:
      return boolean(node, path);
    case OptionType::choice:
      return static_cast<std::int64_t>(name_index(node, path, option.choices));
  }
  fail(path, node, "unknown option type");
}

/// [options] and its sub-tables, key by key from the option table; [options.scheme] may name a
/// `base` preset, which the other keys then modify.
void read_options(Fields& fields, Options& options) {
  std::vector<std::pair<std::string_view, std::unique_ptr<Fields>>> sections;
  const auto section_fields = [&](std::string_view section) -> Fields* {
    if (section.empty())
      return &fields;
    for (auto& [name, table] : sections) {
      if (name == section)
        return table.get();
    }
    const toml::node* node = fields.take(section);
    sections.emplace_back(
        section, node ? std::make_unique<Fields>(*node, fields.path_of(section)) : nullptr);
    return sections.back().second.get();
  };
  if (Fields* scheme = section_fields("scheme")) {
    if (const toml::node* base = scheme->take("base")) {
      const std::string path = scheme->path_of("base");
      const std::string name = text(*base, path);
      const auto presets = scheme_preset_names();
      if (std::find(presets.begin(), presets.end(), name) == presets.end())
        fail_not_one_of(path, *base, presets);
      options.scheme = scheme_preset(name, path);
    }
  }
  for (const OptionDeclaration& option : option_declarations()) {
    Fields* table = section_fields(option.section());
    if (!table)
      continue;
    if (const toml::node* node = table->take(option.name()))
      option.put(options, option_value(option, *node, table->path_of(option.name())));
  }
  for (const auto& [name, table] : sections) {
    if (table)
      table->reject_unknown();
  }
}

/// A [[probes]] entry: the kind whose `types` hold its `type`, then that kind's keys.
template <int Dim>
Probe<Dim> read_probe(Fields& fields) {
  const toml::node& type_node = fields.require("type");
  const std::string type = text(type_node, fields.path_of("type"));
  std::optional<Probe<Dim>> probe;
  std::vector<std::string_view> types;
  for_each_alternative(std::type_identity<Probe<Dim>>{}, [&]<class Kind>(std::type_identity<Kind>) {
    for (std::size_t k = 0; k < Keys<Kind>::types.size(); ++k) {
      types.push_back(Keys<Kind>::types[k]);
      if (Keys<Kind>::types[k] != type)
        continue;
      Kind kind;
      if constexpr (requires { kind.quantity; }) {  // the type names the quantity and the probe
        kind.name = type;
        kind.quantity = static_cast<decltype(kind.quantity)>(k);
      }
      fields.read_keys(kind);
      probe = std::move(kind);
    }
  });
  if (!probe)
    fail_not_one_of(fields.path_of("type"), type_node, types);
  return *std::move(probe);
}

template <int Dim>
SceneFile<Dim> read_scene_file(Fields& root) {
  SceneFile<Dim> file;
  Scene<Dim>& scene = file.scene;
  root.read_keys(file);
  read_table(root, "material", scene.fluid);
  {
    Fields tank(root.require("tank"), "tank");
    tank.read_keys(scene.tank);
    tank.reject_unknown();
  }
  read_tables(root, "obstacles", scene.obstacles);
  read_tables(root, "solids", scene.solids);
  read_tables(root, "meshes", scene.meshes);
  each_table(root, "moving_walls",
             [&](Fields& wall) { read_moving_wall<Dim>(wall, scene.moving_walls.emplace_back()); });
  read_tables(root, "permeable_regions", scene.permeable_regions);
  read_tables(root, "fluid_blocks", scene.fluid_blocks);
  sub_table(root, "options", [&](Fields& options) { read_options(options, file.options); });
  each_table(root, "probes", [&](Fields& probe) { file.probes.push_back(read_probe<Dim>(probe)); });
  read_table(root, "output", file.output);
  return file;
}

}  // namespace

AnySceneFile parse_scene_file(std::string_view document, std::string_view source_name) {
  reject_unsafe_characters(document, source_name);
  toml::table table;
  try {
    table = toml::parse(document, source_name);
  } catch (const toml::parse_error& error) {
    throw InputError(
        "scene file", std::string(source_name),
        "TOML syntax error: " + std::string(error.description()) + " " + location(error.source()));
  }
  Fields root(table, "");
  const toml::node& dimension_node = root.require("dimension");
  const int dimension = integer(dimension_node, "dimension");
  AnySceneFile file;
  if (dimension == 2) {
    file = read_scene_file<2>(root);
  } else if (dimension == 3) {
    file = read_scene_file<3>(root);
  } else {
    fail("dimension", dimension_node, "must be 2 or 3");
  }
  root.reject_unknown();
  return file;
}

}  // namespace mps
