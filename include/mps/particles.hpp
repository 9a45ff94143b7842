/// @brief Read-only views of the particle columns (no copies).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mps/types.hpp"

namespace mps {

/// Views into the simulation's structure-of-arrays storage. Valid until the next call that
/// advances or changes the simulation (a step may reorder particles into Morton order; `id`
/// follows each particle through reorders).
template <int Dim>
struct ParticleView {
  std::array<std::span<const Real>, Dim> position;
  std::array<std::span<const Real>, Dim> velocity;
  std::span<const Real> pressure;
  std::span<const Real> number_density;
  std::span<const ParticleKind> kind;
  std::span<const PressureCondition> condition;
  std::span<const std::uint32_t> id;
  /// Index into Scene::moving_walls of the body a wall or dummy particle moves with; -1 for
  /// fluid particles and fixed walls.
  std::span<const std::int32_t> body;

  std::size_t size() const noexcept { return pressure.size(); }
};

/// Particle counts by kind.
struct ParticleCounts {
  std::size_t fluid = 0;
  std::size_t wall = 0;
  std::size_t dummy = 0;
  std::size_t total() const noexcept { return fluid + wall + dummy; }
};

template <int Dim>
ParticleCounts count_by_kind(const ParticleView<Dim>& particles);

/// Whether any particle is a wall or dummy particle: false under distance-field walls, which
/// have none (probes then read a wall's pressure from the fluid beside it).
inline bool has_wall_particles(std::span<const ParticleKind> kinds) noexcept {
  return std::any_of(kinds.begin(), kinds.end(),
                     [](ParticleKind kind) { return kind != ParticleKind::fluid; });
}

}  // namespace mps
