/// @brief Building the halo (the cells within the width of each particle, and their owners) and
/// exchanging ghost values with the peers.
#include "distributed/halo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace mps::distributed {
namespace {

constexpr int halo_tag = 23;

void check(int code, const char* call) {
  if (code != MPI_SUCCESS)
    throw std::runtime_error(std::string("halo exchange: ") + call + " failed");
}

}  // namespace

std::size_t HaloPattern::ghost_count() const {
  std::size_t count = 0;
  for (const auto& rows : receive)
    count += rows.size();
  return count;
}

std::size_t HaloPattern::sent_rows() const {
  std::size_t count = 0;
  for (const auto& rows : send)
    count += rows.size();
  return count;
}

template <int Dim>
HaloPattern append_ghosts(const Communicator& comm, const MortonDecomposition<Dim>& decomposition,
                          Real width, ParticleStore<Dim>& store) {
  const CellGrid<Dim>& grid = decomposition.grid();
  const auto reach = static_cast<std::int32_t>(std::ceil(width / grid.cell_size));
  const auto ranks = static_cast<std::size_t>(comm.size());
  const std::size_t owned = store.size();
  std::vector<std::vector<std::uint32_t>> to_rank(ranks);
  // The other ranks that own a cell within `reach` cells of a cell (clamped to the grid),
  // found once per cell: the particles of a cell share them.
  std::unordered_map<std::size_t, std::vector<int>> ranks_near_cell;
  const auto ranks_near =
      [&](const std::array<std::int32_t, Dim>& cell) -> const std::vector<int>& {
    const auto [entry, inserted] = ranks_near_cell.try_emplace(grid.linear(cell));
    if (!inserted)
      return entry->second;
    std::vector<int>& near = entry->second;
    std::array<std::int32_t, Dim> offset;
    offset.fill(-reach);
    while (true) {
      std::array<std::int32_t, Dim> other = cell;
      bool inside = true;
      for (int d = 0; d < Dim; ++d) {
        other[d] += offset[d];
        inside = inside && other[d] >= 0 && other[d] < grid.dims[d];
      }
      if (inside) {
        const int owner = decomposition.owner_of_key(decomposition.key_of_cell(other));
        if (owner != comm.rank() && std::find(near.begin(), near.end(), owner) == near.end())
          near.push_back(owner);
      }
      int d = 0;
      while (d < Dim && ++offset[d] > reach)
        offset[d++] = -reach;
      if (d == Dim)
        break;
    }
    return near;
  };
  if (comm.size() > 1) {
    for (std::size_t i = 0; i < owned; ++i) {
      for (const int owner : ranks_near(grid.cell_of(store.position_of(i))))
        to_rank[static_cast<std::size_t>(owner)].push_back(static_cast<std::uint32_t>(i));
    }
  }
  std::vector<std::vector<std::byte>> messages(ranks);
  for (std::size_t r = 0; r < ranks; ++r)
    store.columns().pack_rows(to_rank[r], messages[r]);
  const std::vector<std::vector<std::byte>> arrived = comm.all_to_all(messages);
  HaloPattern pattern;
  pattern.owned = owned;
  for (std::size_t r = 0; r < ranks; ++r) {
    const std::size_t first = store.columns().append_rows(arrived[r]);
    if (to_rank[r].empty() && store.size() == first)
      continue;
    pattern.peers.push_back(static_cast<int>(r));
    pattern.send.push_back(std::move(to_rank[r]));
    std::vector<std::uint32_t> rows(store.size() - first);
    for (std::size_t k = 0; k < rows.size(); ++k)
      rows[k] = static_cast<std::uint32_t>(first + k);
    pattern.receive.push_back(std::move(rows));
  }
  return pattern;
}

void HaloExchange::post_and_wait(const Communicator& comm, const HaloPattern& pattern) {
  const std::size_t peers = pattern.peers.size();
  std::vector<MPI_Request> requests;
  requests.reserve(2 * peers);
  for (std::size_t p = 0; p < peers; ++p) {
    if (incoming_[p].empty())
      continue;
    requests.emplace_back();
    check(MPI_Irecv(incoming_[p].data(), static_cast<int>(incoming_[p].size()), MPI_BYTE,
                    pattern.peers[p], halo_tag, comm.handle(), &requests.back()),
          "MPI_Irecv");
  }
  for (std::size_t p = 0; p < peers; ++p) {
    if (outgoing_[p].empty())
      continue;
    requests.emplace_back();
    check(MPI_Isend(outgoing_[p].data(), static_cast<int>(outgoing_[p].size()), MPI_BYTE,
                    pattern.peers[p], halo_tag, comm.handle(), &requests.back()),
          "MPI_Isend");
    ++messages_;
    bytes_ += outgoing_[p].size();
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE),
        "MPI_Waitall");
}

void HaloExchange::refresh_columns(const Communicator& comm, const HaloPattern& pattern,
                                   ColumnRegistry& columns, std::span<const std::size_t> which) {
  std::size_t row_bytes = 0;
  for (const std::size_t c : which)
    row_bytes += columns.value_type(c).bytes;
  exchange(
      comm, pattern, row_bytes,
      [&](std::uint32_t row, std::byte* out) {
        for (const std::size_t c : which) {
          const std::size_t bytes = columns.value_type(c).bytes;
          std::memcpy(out, columns.column_bytes(c).data() + row * bytes, bytes);
          out += bytes;
        }
      },
      [&](std::uint32_t row, const std::byte* in) {
        for (const std::size_t c : which) {
          const std::size_t bytes = columns.value_type(c).bytes;
          std::memcpy(columns.column_bytes(c).data() + row * bytes, in, bytes);
          in += bytes;
        }
      });
}

HaloPattern restrict_pattern(const Communicator& comm, const HaloPattern& pattern,
                             std::span<const std::uint32_t> index_of, std::size_t owned_members) {
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  // The owners' membership, at their ghosts.
  std::vector<std::uint8_t> owner_says(index_of.size(), 0);
  for (std::size_t i = 0; i < index_of.size(); ++i)
    owner_says[i] = index_of[i] != none ? 1 : 0;
  HaloExchange exchange;
  exchange.refresh(comm, pattern, std::span<std::uint8_t>(owner_says));
  HaloPattern restricted;
  restricted.owned = owned_members;
  for (std::size_t p = 0; p < pattern.peers.size(); ++p) {
    std::vector<std::uint32_t> send, receive;
    for (const std::uint32_t row : pattern.send[p]) {
      if (index_of[row] != none)
        send.push_back(index_of[row]);
    }
    for (const std::uint32_t row : pattern.receive[p]) {
      if ((index_of[row] != none) != (owner_says[row] != 0)) {
        throw std::logic_error("restrict_pattern: ghost row " + std::to_string(row) +
                               (owner_says[row] ? " is not" : " is") +
                               " a member where its owner (rank " +
                               std::to_string(pattern.peers[p]) + ") says otherwise");
      }
      if (owner_says[row])
        receive.push_back(index_of[row]);
    }
    restricted.peers.push_back(pattern.peers[p]);
    restricted.send.push_back(std::move(send));
    restricted.receive.push_back(std::move(receive));
  }
  return restricted;
}

template HaloPattern append_ghosts<2>(const Communicator&, const MortonDecomposition<2>&, Real,
                                      ParticleStore<2>&);
template HaloPattern append_ghosts<3>(const Communicator&, const MortonDecomposition<3>&, Real,
                                      ParticleStore<3>&);

}  // namespace mps::distributed
