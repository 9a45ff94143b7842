/// @brief The vocabulary of scene files, shared by the reader and the writer: every key of
/// their tables declared once (name, the member it fills, whether it is required, else the
/// member's initializer is its default, and its check), and the names of the enumerations
/// (the options' keys and names live in the option table, mps/option_table.hpp).
#pragma once

#include <array>
#include <cmath>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

#include "mps/scene.hpp"
#include "mps/scene_file.hpp"

namespace mps::scene_file {

/// The names of an enumeration a key takes, in enumerator order (a value's index is its
/// enumerator).
constexpr std::array<std::string_view, 2> names_of(PistonWave::Theory) {
  return {"cnoidal", "solitary"};
}

template <class Value, class Struct>
Struct owner_of(Value Struct::*);

inline constexpr bool required = true;

/// One key of a table: the member reached from the table's struct through `First` and `Rest`
/// (a fold of .*: probe.face.normal).
template <auto First, auto... Rest>
struct Key {
  using Owner = decltype(owner_of(First));
  using Value = std::remove_cvref_t<decltype(((std::declval<Owner&>().*First).*....*Rest))>;

  std::string_view name;
  bool required = false;
  /// The rule a read value breaks ("must be >= 0 and finite"), or empty.
  std::string_view (*check)(const Value&) = nullptr;

  template <class Struct>
  static auto& of(Struct& table) {
    return ((table.*First).*....*Rest);
  }
};

inline std::string_view non_negative_finite(const double& value) {
  return value >= 0 && std::isfinite(value) ? "" : "must be >= 0 and finite";
}

template <int Dim>
std::string_view unit_vector(const Vec<Dim>& vector) {
  double length2 = 0;
  for (const double component : vector)
    length2 += component * component;
  return std::abs(std::sqrt(length2) - 1) < 1e-6
             ? ""
             : "must be a unit vector (from the fluid into the wall)";
}

/// Keys<T>::all: the keys of a table that fills a T, in the order they are read and written.
/// A probe's Keys also hold its `types`: the names its `type` key takes, one per quantity in
/// enumerator order where it has several (the type then names the probe unless `name` is
/// given).
template <class T>
struct Keys;

template <int Dim>
struct Keys<SceneFile<Dim>> {
  using F = SceneFile<Dim>;
  using S = Scene<Dim>;
  static constexpr auto all =
      std::tuple{Key<&F::scene, &S::name>{"name"}, Key<&F::scene, &S::l0>{"l0", required},
                 Key<&F::scene, &S::end_time>{"end_time"}, Key<&F::scene, &S::gravity>{"gravity"}};
};

template <>
struct Keys<Material> {
  static constexpr auto all =
      std::tuple{Key<&Material::density>{"density"}, Key<&Material::viscosity>{"viscosity"}};
};

template <int Dim>
struct Keys<Box<Dim>> {
  static constexpr auto all =
      std::tuple{Key<&Box<Dim>::lo>{"lo", required}, Key<&Box<Dim>::hi>{"hi", required}};
};

template <>
struct Keys<SolidProfile> {
  static constexpr auto all = std::tuple{Key<&SolidProfile::vertices>{"vertices", required}};
};

/// The mesh itself is read from `file` by load_scene_file, not by the parser.
template <>
struct Keys<SolidMesh> {
  static constexpr auto all = std::tuple{Key<&SolidMesh::file>{"file", required}};
};

/// Its [moving_walls.motion] and [moving_walls.wave] sub-tables are read and written apart.
template <int Dim>
struct Keys<MovingWall<Dim>> {
  using W = MovingWall<Dim>;
  static constexpr auto all = std::tuple{
      Key<&W::name>{"name"}, Key<&W::box, &Box<Dim>::lo>{"lo", required},
      Key<&W::box, &Box<Dim>::hi>{"hi", required}, Key<&W::mesh, &SolidMesh::file>{"mesh"}};
};

template <int Dim>
struct Keys<PrescribedMotion<Dim>> {
  using M = PrescribedMotion<Dim>;
  static constexpr auto all =
      std::tuple{Key<&M::time>{"time", required}, Key<&M::displacement>{"displacement", required},
                 Key<&M::velocity>{"velocity", required}};
};

template <>
struct Keys<PistonWave> {
  using W = PistonWave;
  static constexpr auto all =
      std::tuple{Key<&W::theory>{"theory"}, Key<&W::height>{"height"}, Key<&W::period>{"period"},
                 Key<&W::depth>{"depth"}, Key<&W::start_time>{"start_time"}};
};

template <>
struct Keys<PermeableRegion> {
  using R = PermeableRegion;
  static constexpr auto all =
      std::tuple{Key<&R::name>{"name"},
                 Key<&R::region, &SolidProfile::vertices>{"vertices", required},
                 Key<&R::porosity>{"porosity"},
                 Key<&R::grain_diameter>{"grain_diameter"},
                 Key<&R::linear_coefficient>{"linear_coefficient"},
                 Key<&R::quadratic_coefficient>{"quadratic_coefficient"}};
};

template <>
struct Keys<OutputSettings> {
  using O = OutputSettings;
  static constexpr auto all =
      std::tuple{Key<&O::folder>{"folder"}, Key<&O::frame_interval>{"frame_interval"},
                 Key<&O::probe_interval>{"probe_interval"}};
};

template <>
struct Keys<WaterLevelProbe> {
  using P = WaterLevelProbe;
  static constexpr std::array<std::string_view, 1> types{"water_level"};
  static constexpr auto all = std::tuple{Key<&P::name>{"name"}, Key<&P::x>{"x", required}};
};

template <int Dim>
struct Keys<PressureProbe<Dim>> {
  using P = PressureProbe<Dim>;
  static constexpr std::array<std::string_view, 1> types{"pressure"};
  static constexpr auto all =
      std::tuple{Key<&P::name>{"name"}, Key<&P::point>{"point", required},
                 Key<&P::radius>{"radius"}, Key<&P::wall_only>{"wall_only"}};
};

template <int Dim>
struct Keys<PressureSensorProbe<Dim>> {
  using P = PressureSensorProbe<Dim>;
  using F = SensorFace<Dim>;
  static constexpr std::array<std::string_view, 1> types{"pressure_sensor"};
  static constexpr auto all =
      std::tuple{Key<&P::name>{"name"},
                 Key<&P::face, &F::center>{"center", required},
                 Key<&P::face, &F::normal>{"normal", required, unit_vector<Dim>},
                 Key<&P::face, &F::diameter>{"diameter", required, non_negative_finite},
                 Key<&P::sampling_rate>{.name = "sampling_rate", .check = non_negative_finite},
                 Key<&P::plateau>{"plateau"}};
};

template <int Dim>
struct Keys<WallForceProbe<Dim>> {
  using P = WallForceProbe<Dim>;
  static constexpr std::array<std::string_view, 1> types{"wall_force"};
  static constexpr auto all = std::tuple{
      Key<&P::name>{"name"}, Key<&P::region, &Box<Dim>::lo>{"lo", required},
      Key<&P::region, &Box<Dim>::hi>{"hi", required}, Key<&P::normal>{"normal", required}};
};

template <>
struct Keys<FrontProbe> {
  using P = FrontProbe;
  static constexpr std::array<std::string_view, 2> types{"surge_front", "column_height"};
  static constexpr auto all =
      std::tuple{Key<&P::name>{"name"}, Key<&P::rule, &FrontRule::band>{"band"},
                 Key<&P::rule, &FrontRule::max_gap>{"max_gap"}};
};

template <>
struct Keys<FluidProbe> {
  static constexpr std::array<std::string_view, 2> types{"energies", "volume_drift"};
  static constexpr auto all = std::tuple{Key<&FluidProbe::name>{"name"}};
};

template <>
struct Keys<BreakerProbe> {
  using P = BreakerProbe;
  static constexpr std::array<std::string_view, 1> types{"breaker"};
  static constexpr auto all = std::tuple{
      Key<&P::name>{"name"}, Key<&P::toe>{"toe", required}, Key<&P::slope>{"slope"},
      Key<&P::still_water_level>{"still_water_level", required}, Key<&P::gauge>{"gauge", required}};
};

/// Calls visit(key) for each key of a T, in order.
template <class T, class Visit>
void for_each_key(Visit&& visit) {
  std::apply([&](const auto&... keys) { (visit(keys), ...); }, Keys<T>::all);
}

/// Calls visit(std::type_identity<P>{}) for each alternative P of a variant, in order.
template <class... P, class Visit>
void for_each_alternative(std::type_identity<std::variant<P...>>, Visit&& visit) {
  (visit(std::type_identity<P>{}), ...);
}

/// The value of a probe's `type` key.
template <class P>
std::string_view type_of(const P& probe) {
  if constexpr (requires { probe.quantity; })
    return Keys<P>::types[static_cast<std::size_t>(probe.quantity)];
  else
    return Keys<P>::types[0];
}

}  // namespace mps::scene_file
