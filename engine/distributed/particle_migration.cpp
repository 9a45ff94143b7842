/// @brief Migration of particles between subdomains, every registry column packed row by row.
#include "distributed/particle_migration.hpp"

#include <vector>

namespace mps::distributed {
namespace {

template <int Dim>
std::vector<int> owners(const MortonDecomposition<Dim>& decomposition,
                        const ParticleStore<Dim>& store) {
  std::vector<int> owner(store.size());
  for (std::size_t i = 0; i < store.size(); ++i)
    owner[i] = decomposition.owner_of(store.position_of(i));
  return owner;
}

}  // namespace

template <int Dim>
MigrationCounts migrate_particles(const Communicator& comm,
                                  const MortonDecomposition<Dim>& decomposition,
                                  ParticleStore<Dim>& store) {
  const std::vector<int> owner = owners(decomposition, store);
  const auto ranks = static_cast<std::size_t>(comm.size());
  std::vector<std::vector<std::uint32_t>> leaving(ranks);
  std::vector<std::uint8_t> stays(store.size(), 1);
  MigrationCounts counts;
  for (std::size_t i = 0; i < store.size(); ++i) {
    if (owner[i] != comm.rank()) {
      leaving[static_cast<std::size_t>(owner[i])].push_back(static_cast<std::uint32_t>(i));
      stays[i] = 0;
      ++counts.sent;
    }
  }
  std::vector<std::vector<std::byte>> messages(ranks);
  for (std::size_t r = 0; r < ranks; ++r)
    store.columns().pack_rows(leaving[r], messages[r]);
  if (counts.sent > 0)
    store.columns().keep_rows(stays);
  const std::vector<std::vector<std::byte>> arrived = comm.all_to_all(messages);
  const std::size_t before = store.size();
  for (const auto& message : arrived)
    store.columns().append_rows(message);
  counts.received = store.size() - before;
  return counts;
}

template <int Dim>
void keep_owned_particles(const Communicator& comm, const MortonDecomposition<Dim>& decomposition,
                          ParticleStore<Dim>& store) {
  const std::vector<int> owner = owners(decomposition, store);
  std::vector<std::uint8_t> mine(store.size());
  for (std::size_t i = 0; i < store.size(); ++i)
    mine[i] = owner[i] == comm.rank() ? 1 : 0;
  store.columns().keep_rows(mine);
}

template MigrationCounts migrate_particles<2>(const Communicator&, const MortonDecomposition<2>&,
                                              ParticleStore<2>&);
template MigrationCounts migrate_particles<3>(const Communicator&, const MortonDecomposition<3>&,
                                              ParticleStore<3>&);
template void keep_owned_particles<2>(const Communicator&, const MortonDecomposition<2>&,
                                      ParticleStore<2>&);
template void keep_owned_particles<3>(const Communicator&, const MortonDecomposition<3>&,
                                      ParticleStore<3>&);

}  // namespace mps::distributed
