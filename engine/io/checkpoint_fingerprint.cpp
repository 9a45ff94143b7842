/// @brief The fingerprint a checkpoint carries of its scene and options: FNV-1a 64 over every
/// field that changes the dynamics, so that a checkpoint of another scene is refused.
#include <cstring>
#include <string>
#include <type_traits>
#include <variant>

#include "io/fnv1a.hpp"
#include "mps/checkpoint.hpp"
#include "mps/option_table.hpp"

namespace mps {
namespace {

// A field added to one of these structs must be added to the fingerprint below (or named in
// the comment of scene_fingerprint as left out on purpose), and the size here updated. Options
// are fingerprinted from their table (mps/option_table.hpp), which guards their sizes.
static_assert(sizeof(Material) == 16, "Material changed: update the fingerprint");
static_assert(sizeof(PistonWave) == 40, "PistonWave changed: update the fingerprint");

/// Feeds values field by field (never whole structs: padding bytes are indeterminate).
class Fingerprint {
 public:
  template <class T>
  requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void add(T value) {
    // Integers and enums widened to 64 bits and doubles by their bit pattern: the same value
    // gives the same bytes whatever its declared type.
    if constexpr (std::is_floating_point_v<T>) {
      const double wide = static_cast<double>(value);
      hash_.add(std::as_bytes(std::span<const double, 1>(&wide, 1)));
    } else {
      const auto wide = static_cast<std::int64_t>(value);
      hash_.add(std::as_bytes(std::span<const std::int64_t, 1>(&wide, 1)));
    }
  }
  template <std::size_t N>
  void add(const std::array<double, N>& values) {
    for (const double v : values)
      add(v);
  }
  template <int Dim>
  void add(const Box<Dim>& box) {
    add(box.lo);
    add(box.hi);
  }
  /// A sequence: its length first, so that [a][b] and [a, b] differ.
  template <class T>
  void add(const std::vector<T>& values) {
    add(values.size());
    for (const T& v : values)
      add(v);
  }
  void add(const SolidProfile& solid) { add(solid.vertices); }
  void add(const TriangleMesh& mesh) {
    add(mesh.vertices);
    for (const auto& triangle : mesh.triangles) {
      for (std::uint32_t index : triangle)
        add(std::uint64_t{index});
    }
  }
  template <int Dim>
  void add(const MovingWall<Dim>& wall) {
    add(wall.box);
    if (!wall.mesh.mesh.triangles.empty())
      add(wall.mesh.mesh);  // (a box body keeps the fingerprint it had)
    add(wall.motion.time);
    add(wall.motion.displacement);
    add(wall.motion.velocity);
    add(wall.wave.has_value());
    if (wall.wave) {
      add(wall.wave->theory);
      add(wall.wave->height);
      add(wall.wave->period);
      add(wall.wave->depth);
      add(wall.wave->start_time);
    }
  }
  void add(const PermeableRegion& region) {
    add(region.region);
    add(region.porosity);
    add(region.grain_diameter);
    add(region.linear_coefficient);
    add(region.quadratic_coefficient);
  }

  std::uint64_t value() const { return hash_.value(); }

 private:
  Fnv1a64 hash_;
};

}  // namespace

// Left out: scene.name, scene.end_time (a run may be continued past its planned end),
// moving_walls[].name, permeable_regions[].name, and the options the table marks as not
// fingerprinted (threads: results do not depend on it, tests/test_determinism.cpp; the memory
// budget).
template <int Dim>
std::uint64_t scene_fingerprint(const Scene<Dim>& scene) {
  Fingerprint f;
  f.add(std::uint64_t{Dim});
  f.add(scene.l0);
  f.add(scene.fluid.density);
  f.add(scene.fluid.viscosity);
  f.add(scene.gravity);
  f.add(scene.tank);
  f.add(scene.obstacles);
  f.add(scene.solids);
  if (!scene.meshes.empty())
    f.add(scene.meshes.size());  // (a scene without meshes keeps the fingerprint it had)
  for (const SolidMesh& solid : scene.meshes)
    f.add(solid.mesh);
  f.add(scene.moving_walls);
  f.add(scene.permeable_regions);
  f.add(scene.fluid_blocks);
  return f.value();
}

std::uint64_t options_fingerprint(const Options& options) {
  Fingerprint f;
  for (const OptionDeclaration& option : option_declarations()) {
    if (option.fingerprinted)
      std::visit([&](auto value) { f.add(value); }, option.get(options));
  }
  return f.value();
}

template std::uint64_t scene_fingerprint<2>(const Scene<2>&);
template std::uint64_t scene_fingerprint<3>(const Scene<3>&);

}  // namespace mps
