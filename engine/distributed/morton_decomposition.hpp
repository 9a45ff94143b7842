/// @brief Subdomains as contiguous ranges of the Morton order of a cell grid: rank r owns the
/// cells whose Morton code k has splits[r - 1] <= k < splits[r]. The splits balance a cost per
/// particle (measured: a particle's row length, its share of the step's time) by a bisection on
/// the codes that needs one reduction per bit and never gathers the particles (Warren & Salmon
/// 1993 hashed oct-tree; the space-filling-curve partition of LAMMPS-style and SPH codes).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "distributed/communicator.hpp"
#include "neighbors/cell_list.hpp"
#include "neighbors/morton.hpp"

namespace mps::distributed {

template <int Dim>
class MortonDecomposition {
 public:
  /// One range per rank: splits.size() == ranks - 1, non-decreasing.
  MortonDecomposition(const CellGrid<Dim>& grid, std::vector<std::uint64_t> splits);

  /// The splits that give each of the communicator's ranks an equal share (as near as whole
  /// cells allow) of the total cost: each rank passes its own particles' positions and costs.
  static MortonDecomposition balanced(const Communicator& comm, const CellGrid<Dim>& grid,
                                      const PositionColumns<Dim>& positions,
                                      std::span<const std::uint32_t> costs);

  std::uint64_t key_of(const Vec<Dim>& position) const {
    return morton_code<Dim>(grid_.cell_of(position));
  }
  std::uint64_t key_of_cell(const std::array<std::int32_t, Dim>& cell) const {
    return morton_code<Dim>(cell);
  }
  /// The rank that owns a Morton code (a cell), a position.
  int owner_of_key(std::uint64_t key) const;
  int owner_of(const Vec<Dim>& position) const { return owner_of_key(key_of(position)); }

  int ranks() const noexcept { return static_cast<int>(splits_.size()) + 1; }
  const CellGrid<Dim>& grid() const noexcept { return grid_; }
  std::span<const std::uint64_t> splits() const noexcept { return splits_; }

 private:
  CellGrid<Dim> grid_;
  std::vector<std::uint64_t> splits_;
};

/// The slowest rank's cost over the mean (1: perfect balance); a rebalance is due when it
/// exceeds 1 + a set fraction.
double cost_imbalance(const Communicator& comm, double local_cost);

extern template class MortonDecomposition<2>;
extern template class MortonDecomposition<3>;

}  // namespace mps::distributed
