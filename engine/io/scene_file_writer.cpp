/// @brief Scene-file writer: every key of a SceneFile as TOML, numbers in their shortest form
/// that reads back to the same double (std::to_chars).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "io/scene_file_keys.hpp"
#include "mps/error.hpp"
#include "mps/option_table.hpp"
#include "mps/scene_file.hpp"

namespace mps {
namespace {

using namespace scene_file;

std::string number(double value) {
  if (std::isnan(value))
    return "nan";
  if (std::isinf(value))
    return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  // A TOML float needs a fraction or an exponent; "1" would read back as an integer.
  if (text.find_first_of(".e") == std::string::npos)
    text += ".0";
  return text;
}

std::string toml_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte < 0x20 || byte == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", byte);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// A value as TOML: a number, true or false, a whole number, a string, an enumerator's name,
/// or an array of those (a point, a vector, a column of numbers or points).
template <class T>
std::string toml_value(const T& member) {
  if constexpr (std::is_same_v<T, double>) {
    return number(member);
  } else if constexpr (std::is_same_v<T, bool>) {
    return member ? "true" : "false";
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(member);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return toml_string(member);
  } else if constexpr (std::is_enum_v<T>) {
    return toml_string(names_of(member)[static_cast<std::size_t>(member)]);
  } else {
    std::string out = "[";
    for (std::size_t k = 0; k < member.size(); ++k)
      out += (k ? ", " : "") + toml_value(member[k]);
    return out + "]";
  }
}

/// Lines of `key = value`.
class Writer {
 public:
  void header(std::string_view name) { out_ << "\n[" << name << "]\n"; }
  void array_header(std::string_view name) { out_ << "\n[[" << name << "]]\n"; }
  void line(std::string_view key, const std::string& value) {
    out_ << key << " = " << value << '\n';
  }
  /// Every key of `values` (Keys<T>), in order.
  template <class T>
  void keys(const T& values) {
    for_each_key<T>([&](const auto& key) { line(key.name, toml_value(key.of(values))); });
  }
  /// [name] and the keys of `values`.
  template <class T>
  void table(std::string_view name, const T& values) {
    header(name);
    keys(values);
  }
  /// [[name]] and its keys for each of `entries`.
  template <class T>
  void tables(std::string_view name, const std::vector<T>& entries) {
    for (const T& values : entries) {
      array_header(name);
      keys(values);
    }
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

/// [options] and its sub-tables from the option table, in its order.
void write_options(Writer& w, const Options& o) {
  std::string_view section = "-";
  for (const OptionDeclaration& option : option_declarations()) {
    if (option.section() != section) {
      section = option.section();
      w.header(section.empty() ? std::string("options") : "options." + std::string(section));
    }
    const OptionValue value = option.get(o);
    if (option.type == OptionType::choice)
      w.line(option.name(), toml_string(format_option_value(option, value)));
    else
      w.line(option.name(), std::visit([](auto held) { return toml_value(held); }, value));
  }
}

}  // namespace

template <int Dim>
std::string write_scene_file(const SceneFile<Dim>& file) {
  const Scene<Dim>& scene = file.scene;
  Writer w;
  w.line("dimension", std::to_string(Dim));
  w.keys(file);
  w.table("material", scene.fluid);
  w.table("tank", scene.tank);
  w.tables("obstacles", scene.obstacles);
  w.tables("solids", scene.solids);
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    if (scene.meshes[m].file.empty()) {
      throw InputError("scene.meshes[" + std::to_string(m) + "].file", "\"\"",
                       "a mesh built in code names no file a scene file could read");
    }
  }
  w.tables("meshes", scene.meshes);
  for (std::size_t m = 0; m < scene.moving_walls.size(); ++m) {
    const SolidMesh& body = scene.moving_walls[m].mesh;
    if (body.file.empty() && !body.mesh.triangles.empty()) {
      throw InputError("scene.moving_walls[" + std::to_string(m) + "].mesh", "\"\"",
                       "a mesh built in code names no file a scene file could read");
    }
  }
  for (const auto& wall : scene.moving_walls) {
    w.array_header("moving_walls");
    w.keys(wall);
    if (!wall.motion.time.empty() || !wall.wave)
      w.table("moving_walls.motion", wall.motion);
    if (wall.wave)
      w.table("moving_walls.wave", *wall.wave);
  }
  w.tables("permeable_regions", scene.permeable_regions);
  w.tables("fluid_blocks", scene.fluid_blocks);
  write_options(w, file.options);
  for (const auto& probe : file.probes) {
    w.array_header("probes");
    std::visit(
        [&](const auto& kind) {
          w.line("type", toml_string(type_of(kind)));
          w.keys(kind);
        },
        probe);
  }
  w.table("output", file.output);
  return w.str();
}

template std::string write_scene_file<2>(const SceneFile<2>&);
template std::string write_scene_file<3>(const SceneFile<3>&);

}  // namespace mps
