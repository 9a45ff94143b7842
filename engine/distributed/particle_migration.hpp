/// @brief Particles that leave a subdomain move to the rank that owns them now, with every
/// column of the store's registry (so a column added later cannot be forgotten); ids travel as
/// values, so they stay unique and stable across ranks.
#pragma once

#include <cstddef>

#include "distributed/communicator.hpp"
#include "distributed/morton_decomposition.hpp"
#include "storage/particle_store.hpp"

namespace mps::distributed {

/// What a migration moved: the particles this rank sent and received.
struct MigrationCounts {
  std::size_t sent = 0, received = 0;
};

/// Sends each particle of `store` (owned particles only: no ghosts) whose position the
/// decomposition gives to another rank to that rank, and appends the particles it receives, by
/// source rank in the sender's order. Collective.
template <int Dim>
MigrationCounts migrate_particles(const Communicator& comm,
                                  const MortonDecomposition<Dim>& decomposition,
                                  ParticleStore<Dim>& store);

/// Keeps, of a store that every rank built whole (the same scene on each), the particles the
/// decomposition gives to this rank: the start of a distributed run from a scene.
template <int Dim>
void keep_owned_particles(const Communicator& comm, const MortonDecomposition<Dim>& decomposition,
                          ParticleStore<Dim>& store);

}  // namespace mps::distributed
