/// @brief The Morton-range decomposition and its cost-balancing bisection.
#include "distributed/morton_decomposition.hpp"

#include "neighbors/cell_box.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace mps::distributed {

namespace {

constexpr int slab_shift = 42;

}  // namespace

template <int Dim>
MortonDecomposition<Dim>::MortonDecomposition(const CellGrid<Dim>& grid,
                                              std::vector<std::uint64_t> splits, CellOrder order)
    : grid_(grid), splits_(std::move(splits)), order_(order) {
  if (!std::is_sorted(splits_.begin(), splits_.end()))
    throw std::invalid_argument("MortonDecomposition: the splits must be non-decreasing");
  const int axis = static_cast<int>(order) - static_cast<int>(CellOrder::slabs_along_x);
  if (axis >= Dim)
    throw std::invalid_argument("MortonDecomposition: slabs along axis " + std::to_string(axis) +
                                " in " + std::to_string(Dim) + "D");
}

template <int Dim>
std::uint64_t MortonDecomposition<Dim>::key(CellOrder order,
                                            const std::array<std::int32_t, Dim>& cell) {
  const std::uint64_t code = morton_code<Dim>(cell);
  if (order == CellOrder::morton)
    return code;
  const auto axis = static_cast<std::size_t>(static_cast<int>(order) -
                                             static_cast<int>(CellOrder::slabs_along_x));
  return (static_cast<std::uint64_t>(cell[axis]) << slab_shift) |
         (code & ((std::uint64_t{1} << slab_shift) - 1));
}

template <int Dim>
std::uint64_t MortonDecomposition<Dim>::key_bound(CellOrder order, const CellGrid<Dim>& grid) {
  if (order == CellOrder::morton)
    return morton_code<Dim>(grid.dims) + 1;
  const auto axis = static_cast<std::size_t>(static_cast<int>(order) -
                                             static_cast<int>(CellOrder::slabs_along_x));
  return static_cast<std::uint64_t>(grid.dims[axis] + 1) << slab_shift;
}

template <int Dim>
int MortonDecomposition<Dim>::owner_of_key(std::uint64_t key) const {
  return static_cast<int>(std::upper_bound(splits_.begin(), splits_.end(), key) - splits_.begin());
}

template <int Dim>
MortonDecomposition<Dim> MortonDecomposition<Dim>::balanced(const Communicator& comm,
                                                            const CellGrid<Dim>& grid,
                                                            const PositionColumns<Dim>& positions,
                                                            std::span<const std::uint32_t> costs,
                                                            CellOrder order) {
  const std::size_t n = costs.size();
  // The local particles' codes in order, with the running cost below each: the cost of the
  // codes below k is one binary search.
  std::vector<std::uint64_t> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = positions[d][i];
    keys[i] = key(order, grid.cell_of(x));
  }
  std::vector<std::uint32_t> by_key(n);
  std::iota(by_key.begin(), by_key.end(), 0u);
  std::sort(by_key.begin(), by_key.end(),
            [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  std::vector<std::uint64_t> sorted_keys(n), cost_below(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    sorted_keys[k] = keys[by_key[k]];
    cost_below[k + 1] = cost_below[k] + costs[by_key[k]];
  }
  const auto local_cost_below = [&](std::uint64_t below_key) {
    return cost_below[static_cast<std::size_t>(
        std::lower_bound(sorted_keys.begin(), sorted_keys.end(), below_key) - sorted_keys.begin())];
  };
  const std::uint64_t total = comm.sum(cost_below[n]);
  const auto ranks = static_cast<std::size_t>(comm.size());
  const std::size_t split_count = ranks - 1;
  // Split s is the smallest code k with cost(codes < k) >= (s + 1) total / ranks, found in
  // [lo, hi] by bisection: every split at once, one reduction per halving.
  std::vector<std::uint64_t> lo(split_count, 0);
  std::vector<std::uint64_t> hi(split_count, key_bound(order, grid));
  std::vector<std::uint64_t> below(split_count);
  while (true) {
    bool open = false;
    for (std::size_t s = 0; s < split_count; ++s)
      open = open || lo[s] < hi[s];
    if (!open)
      break;
    for (std::size_t s = 0; s < split_count; ++s)
      below[s] = local_cost_below(lo[s] + (hi[s] - lo[s]) / 2);
    const std::vector<std::uint64_t> global = comm.sum(std::span<const std::uint64_t>(below));
    for (std::size_t s = 0; s < split_count; ++s) {
      if (lo[s] >= hi[s])
        continue;
      const std::uint64_t mid = lo[s] + (hi[s] - lo[s]) / 2;
      // cost(< mid) * ranks >= (s + 1) * total, in integers.
      if (global[s] * ranks >= (s + 1) * total)
        hi[s] = mid;
      else
        lo[s] = mid + 1;
    }
  }
  return MortonDecomposition(grid, std::move(lo), order);
}

template <int Dim>
std::uint64_t MortonDecomposition<Dim>::particles_at_boundary(const Communicator& comm,
                                                              const PositionColumns<Dim>& positions,
                                                              std::size_t n, Real width) const {
  const auto reach = static_cast<std::int32_t>(std::ceil(width / grid_.cell_size));
  // Whether a cell has a cell of another rank within reach, found once per cell.
  std::unordered_map<std::size_t, bool> at_boundary;
  const auto on_boundary = [&](const std::array<std::int32_t, Dim>& cell) {
    const auto [entry, inserted] = at_boundary.try_emplace(grid_.linear(cell), false);
    if (!inserted)
      return entry->second;
    const int owner = owner_of_key(key_of_cell(cell));
    std::array<std::int32_t, Dim> first, last;
    for (int d = 0; d < Dim; ++d) {
      first[d] = std::max(cell[d] - reach, 0);
      last[d] = std::min(cell[d] + reach, grid_.dims[d] - 1);
    }
    entry->second =
        !visit_cell_box<Dim>(first, last, [&](const std::array<std::int32_t, Dim>& other) {
          return owner_of_key(key_of_cell(other)) == owner;
        });
    return entry->second;
  };
  std::uint64_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = positions[d][i];
    count += on_boundary(grid_.cell_of(x)) ? 1 : 0;
  }
  return comm.sum(count);
}

template <int Dim>
MortonDecomposition<Dim> MortonDecomposition<Dim>::least_interface(
    const Communicator& comm, const CellGrid<Dim>& grid, const PositionColumns<Dim>& positions,
    std::span<const std::uint32_t> costs, Real width) {
  std::vector<CellOrder> orders{CellOrder::morton, CellOrder::slabs_along_x,
                                CellOrder::slabs_along_y};
  if (Dim == 3)
    orders.push_back(CellOrder::slabs_along_z);
  std::optional<MortonDecomposition> best;
  std::uint64_t fewest = 0;
  for (const CellOrder order : orders) {
    MortonDecomposition candidate = balanced(comm, grid, positions, costs, order);
    const std::uint64_t boundary =
        candidate.particles_at_boundary(comm, positions, costs.size(), width);
    if (!best || boundary < fewest) {
      best.emplace(std::move(candidate));
      fewest = boundary;
    }
  }
  return std::move(*best);
}

double cost_imbalance(const Communicator& comm, double local_cost) {
  const double total = comm.sum(local_cost);
  const double largest = comm.max(local_cost);
  return total > 0 ? largest * comm.size() / total : 1.0;
}

template class MortonDecomposition<2>;
template class MortonDecomposition<3>;

}  // namespace mps::distributed
