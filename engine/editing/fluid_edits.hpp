/// @brief Changing the fluid of a running simulation: an emitter adds fluid particles on the
/// scene's lattice, a sink removes the fluid particles inside a box.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "mps/scene.hpp"
#include "storage/particle_store.hpp"

namespace mps {

/// Adds a fluid particle at every lattice point of the scene (tank.lo + (k + 1/2) l0) inside
/// `region` that is at least `min_distance` from every existing particle, moving at `velocity`.
/// New ids continue after the largest id in use. Throws InputError for a region that is not
/// finite, not well formed or not inside the tank, or a non-finite velocity. Returns the count.
template <int Dim>
std::size_t add_fluid_particles(ParticleStore<Dim>& particles, const Scene<Dim>& scene,
                                const Box<Dim>& region, const Vec<Dim>& velocity,
                                Real min_distance);

/// Removes every fluid particle whose centre lies in `sink` (walls and dummies stay); the
/// others keep their order and ids. Throws InputError for a box that is not finite or not well
/// formed. Returns the count removed.
template <int Dim>
std::size_t remove_fluid_particles(ParticleStore<Dim>& particles, const Box<Dim>& sink);

/// Removes the particles at the given indices (strictly increasing); the others keep their
/// order and ids. Returns the count removed.
template <int Dim>
std::size_t remove_particles(ParticleStore<Dim>& particles, std::span<const std::uint32_t> indices);

}  // namespace mps
