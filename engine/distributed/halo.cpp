/// @brief Building the halo (the cells within the width of each particle, and their owners) and
/// exchanging ghost values with the peers.
#include "distributed/halo.hpp"

#include "neighbors/cell_box.hpp"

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
  if (comm.size() > 1 && owned > 0) {
    // The owner of every cell of the box that holds the own particles' cells and `reach` cells
    // around them, looked up once (a key and a search each): the neighbourhoods of the
    // own cells read it (up to (2 reach + 1)^Dim cells each).
    std::array<std::int32_t, Dim> low, high;
    low.fill(std::numeric_limits<std::int32_t>::max());
    high.fill(std::numeric_limits<std::int32_t>::min());
    std::vector<std::array<std::int32_t, Dim>> cell_of_row(owned);
    for (std::size_t i = 0; i < owned; ++i) {
      cell_of_row[i] = grid.cell_of(store.position_of(i));
      for (int d = 0; d < Dim; ++d) {
        low[d] = std::min(low[d], cell_of_row[i][d]);
        high[d] = std::max(high[d], cell_of_row[i][d]);
      }
    }
    std::array<std::size_t, Dim> extent;
    std::size_t box_cells = 1;
    for (int d = 0; d < Dim; ++d) {
      low[d] = std::max(low[d] - reach, 0);
      high[d] = std::min(high[d] + reach, grid.dims[d] - 1);
      extent[d] = static_cast<std::size_t>(high[d] - low[d] + 1);
      box_cells *= extent[d];
    }
    const auto box_index = [&](const std::array<std::int32_t, Dim>& cell) {
      std::size_t index = 0;
      for (int d = 0; d < Dim; ++d)
        index = index * extent[d] + static_cast<std::size_t>(cell[d] - low[d]);
      return index;
    };
    std::vector<std::int32_t> owner(box_cells);
    visit_cell_box<Dim>(low, high, [&](const std::array<std::int32_t, Dim>& cell) {
      owner[box_index(cell)] = decomposition.owner_of_key(decomposition.key_of_cell(cell));
      return true;
    });
    // The other ranks that own a cell within `reach` cells of a cell (clamped to the grid),
    // found once per cell: the particles of a cell share them.
    std::unordered_map<std::size_t, std::vector<int>> ranks_near_cell;
    const auto ranks_near =
        [&](const std::array<std::int32_t, Dim>& centre) -> const std::vector<int>& {
      const auto [entry, inserted] = ranks_near_cell.try_emplace(box_index(centre));
      if (!inserted)
        return entry->second;
      std::vector<int>& near = entry->second;
      std::array<std::int32_t, Dim> first, last;
      for (int d = 0; d < Dim; ++d) {
        first[d] = std::max(centre[d] - reach, low[d]);
        last[d] = std::min(centre[d] + reach, high[d]);
      }
      visit_cell_box<Dim>(first, last, [&](const std::array<std::int32_t, Dim>& other) {
        const int rank_of_cell = owner[box_index(other)];
        if (rank_of_cell != comm.rank() &&
            std::find(near.begin(), near.end(), rank_of_cell) == near.end())
          near.push_back(rank_of_cell);
        return true;
      });
      return near;
    };
    // Rows in Morton order come cell by cell: the last cell's ranks serve the next row mostly.
    std::array<std::int32_t, Dim> last_cell;
    last_cell.fill(-1);
    const std::vector<int>* last_ranks = nullptr;
    for (std::size_t i = 0; i < owned; ++i) {
      if (cell_of_row[i] != last_cell) {
        last_ranks = &ranks_near(cell_of_row[i]);
        last_cell = cell_of_row[i];
      }
      for (const int rank_of_cell : *last_ranks)
        to_rank[static_cast<std::size_t>(rank_of_cell)].push_back(static_cast<std::uint32_t>(i));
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
  const Communicator::MpiScope timed(comm);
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
  // Each column's bytes and width, looked up once (per row they cost 1.5 % of a step).
  struct Column {
    std::byte* data;
    std::size_t bytes;
  };
  std::vector<Column> listed;
  listed.reserve(which.size());
  std::size_t row_bytes = 0;
  for (const std::size_t c : which) {
    listed.push_back({columns.column_bytes(c).data(), columns.value_type(c).bytes});
    row_bytes += listed.back().bytes;
  }
  exchange(
      comm, pattern, row_bytes,
      [&](std::uint32_t row, std::byte* out) {
        for (const Column& column : listed) {
          std::memcpy(out, column.data + row * column.bytes, column.bytes);
          out += column.bytes;
        }
      },
      [&](std::uint32_t row, const std::byte* in) {
        for (const Column& column : listed) {
          std::memcpy(column.data + row * column.bytes, in, column.bytes);
          in += column.bytes;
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
