/// @brief The neighbour cache's dry-wall policy recorded for a store at its initial positions:
/// with every wall listed, the number density and the free-surface test mark each wall that is
/// dry and free surface (NeighborCache::record_dry_surface_walls); the number density and the
/// conditions are then put back as they were. The one-process simulation and a distributed
/// rank record it the same way (by particle id: it survives re-sorts and migrations).
#pragma once

#include <algorithm>
#include <vector>

#include "neighbors/neighbor_cache.hpp"
#include "scheme/stages.hpp"

namespace mps {

/// `context()` gives the stages' context over `particles` and the cache's lists.
template <int Dim, class MakeContext>
void record_dry_surface_walls(NeighborCache<Dim>& neighbors, ParticleStore<Dim>& particles,
                              const MakeContext& context) {
  const std::vector<Real> number_density(particles.number_density().begin(),
                                         particles.number_density().end());
  const std::vector<PressureCondition> conditions(particles.condition().begin(),
                                                  particles.condition().end());
  neighbors.record_dry_surface_walls(particles, [&] {
    const auto ctx = context();
    compute_number_density(ctx);
    set_pressure_conditions(ctx);
  });
  std::copy(number_density.begin(), number_density.end(), particles.number_density().begin());
  std::copy(conditions.begin(), conditions.end(), particles.condition().begin());
}

}  // namespace mps
