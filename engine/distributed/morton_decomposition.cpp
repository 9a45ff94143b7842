/// @brief The Morton-range decomposition and its cost-balancing bisection.
#include "distributed/morton_decomposition.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace mps::distributed {

template <int Dim>
MortonDecomposition<Dim>::MortonDecomposition(const CellGrid<Dim>& grid,
                                              std::vector<std::uint64_t> splits)
    : grid_(grid), splits_(std::move(splits)) {
  if (!std::is_sorted(splits_.begin(), splits_.end()))
    throw std::invalid_argument("MortonDecomposition: the splits must be non-decreasing");
}

template <int Dim>
int MortonDecomposition<Dim>::owner_of_key(std::uint64_t key) const {
  return static_cast<int>(std::upper_bound(splits_.begin(), splits_.end(), key) - splits_.begin());
}

template <int Dim>
MortonDecomposition<Dim> MortonDecomposition<Dim>::balanced(const Communicator& comm,
                                                            const CellGrid<Dim>& grid,
                                                            const PositionColumns<Dim>& positions,
                                                            std::span<const std::uint32_t> costs) {
  const std::size_t n = costs.size();
  // The local particles' codes in order, with the running cost below each: the cost of the
  // codes below k is one binary search.
  std::vector<std::uint64_t> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = positions[d][i];
    keys[i] = morton_code<Dim>(grid.cell_of(x));
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  std::vector<std::uint64_t> sorted_keys(n), cost_below(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    sorted_keys[k] = keys[order[k]];
    cost_below[k + 1] = cost_below[k] + costs[order[k]];
  }
  const auto local_cost_below = [&](std::uint64_t key) {
    return cost_below[static_cast<std::size_t>(
        std::lower_bound(sorted_keys.begin(), sorted_keys.end(), key) - sorted_keys.begin())];
  };
  const std::uint64_t total = comm.sum(cost_below[n]);
  const auto ranks = static_cast<std::size_t>(comm.size());
  const std::size_t split_count = ranks - 1;
  // Split s is the smallest code k with cost(codes < k) >= (s + 1) total / ranks, found in
  // [lo, hi] by bisection: every split at once, one reduction per halving.
  std::vector<std::uint64_t> lo(split_count, 0);
  std::vector<std::uint64_t> hi(split_count, morton_code<Dim>(grid.dims) + 1);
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
  return MortonDecomposition(grid, std::move(lo));
}

double cost_imbalance(const Communicator& comm, double local_cost) {
  const double total = comm.sum(local_cost);
  const double largest = comm.max(local_cost);
  return total > 0 ? largest * comm.size() / total : 1.0;
}

template class MortonDecomposition<2>;
template class MortonDecomposition<3>;

}  // namespace mps::distributed
