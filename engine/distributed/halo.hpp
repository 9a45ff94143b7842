/// @brief Ghost copies of the particles that another rank's particles interact with: a halo
/// pattern (which rows go to which rank, which rows the copies are) and the exchange that
/// refreshes the copies from their owners. Rows [0, owned) of a store are the rank's own
/// particles; rows [owned, size) are ghosts, grouped by the rank that owns them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "distributed/communicator.hpp"
#include "distributed/morton_decomposition.hpp"
#include "storage/particle_store.hpp"

namespace mps::distributed {

struct HaloPattern {
  std::size_t owned = 0;
  std::vector<int> peers;                           ///< ranks exchanged with, ascending
  std::vector<std::vector<std::uint32_t>> send;     ///< by peer: own rows that peer copies
  std::vector<std::vector<std::uint32_t>> receive;  ///< by peer: the rows of its copies, in its
                                                    ///< send order
  std::size_t ghost_count() const;
  std::size_t sent_rows() const;
};

/// Appends to `store` (rows [0, size) all owned) a copy of every particle of another rank that
/// lies within `width` of a cell of this rank, and returns the pattern that refreshes them.
/// A particle is sent where any cell within `width` of its own belongs to another rank, so an
/// owned particle finds every neighbour closer than `width` in its store (width: the largest
/// interaction radius plus the lists' skin). Collective.
template <int Dim>
HaloPattern append_ghosts(const Communicator& comm, const MortonDecomposition<Dim>& decomposition,
                          Real width, ParticleStore<Dim>& store);

/// Refreshes ghost values from their owners: one round of non-blocking messages with each peer.
/// Keeps its buffers from one call to the next, and counts what it sends.
class HaloExchange {
 public:
  /// values[row] of every ghost row := its owner's value. Collective over the peers.
  template <class T>
  void refresh(const Communicator& comm, const HaloPattern& pattern, std::span<T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    exchange(
        comm, pattern, sizeof(T),
        [&](std::uint32_t row, std::byte* out) { std::memcpy(out, &values[row], sizeof(T)); },
        [&](std::uint32_t row, const std::byte* in) { std::memcpy(&values[row], in, sizeof(T)); });
  }
  /// Every listed registry column of the ghost rows at once (one message per peer).
  void refresh_columns(const Communicator& comm, const HaloPattern& pattern,
                       ColumnRegistry& columns, std::span<const std::size_t> which);

  std::size_t messages_sent() const noexcept { return messages_; }
  std::size_t bytes_sent() const noexcept { return bytes_; }

 private:
  template <class Pack, class Unpack>
  void exchange(const Communicator& comm, const HaloPattern& pattern, std::size_t row_bytes,
                const Pack& pack, const Unpack& unpack);
  void post_and_wait(const Communicator& comm, const HaloPattern& pattern);

  std::vector<std::vector<std::byte>> outgoing_, incoming_;
  std::size_t messages_ = 0, bytes_ = 0;
};

template <class Pack, class Unpack>
void HaloExchange::exchange(const Communicator& comm, const HaloPattern& pattern,
                            std::size_t row_bytes, const Pack& pack, const Unpack& unpack) {
  const std::size_t peers = pattern.peers.size();
  outgoing_.resize(peers);
  incoming_.resize(peers);
  for (std::size_t p = 0; p < peers; ++p) {
    outgoing_[p].resize(pattern.send[p].size() * row_bytes);
    incoming_[p].resize(pattern.receive[p].size() * row_bytes);
    std::byte* out = outgoing_[p].data();
    for (const std::uint32_t row : pattern.send[p]) {
      pack(row, out);
      out += row_bytes;
    }
  }
  post_and_wait(comm, pattern);
  for (std::size_t p = 0; p < peers; ++p) {
    const std::byte* in = incoming_[p].data();
    for (const std::uint32_t row : pattern.receive[p]) {
      unpack(row, in);
      in += row_bytes;
    }
  }
}

/// The pattern on a subset of rows (the pressure unknowns): `index_of[row]` is a row's index
/// in the subset or UINT32_MAX, own rows first (indices [0, owned_members)). The owners'
/// membership travels to their ghosts, and a ghost whose own membership differs from its
/// owner's is a logic error (the ghosts' conditions must be refreshed first). Collective.
HaloPattern restrict_pattern(const Communicator& comm, const HaloPattern& pattern,
                             std::span<const std::uint32_t> index_of, std::size_t owned_members);

extern template HaloPattern append_ghosts<2>(const Communicator&, const MortonDecomposition<2>&,
                                             Real, ParticleStore<2>&);
extern template HaloPattern append_ghosts<3>(const Communicator&, const MortonDecomposition<3>&,
                                             Real, ParticleStore<3>&);

}  // namespace mps::distributed
