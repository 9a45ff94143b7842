/// @brief Subdomains as contiguous ranges of an order of a cell grid's cells, the Morton order or
/// slabs along one axis (the cells ordered by that coordinate, Morton within a slab): rank r
/// owns the cells whose key k has splits[r - 1] <= k < splits[r]. The splits balance a cost per
/// particle (measured: a particle's row length, its share of the step's time) by a bisection on
/// the keys that needs one reduction per bit and never gathers the particles (Warren & Salmon
/// 1993 hashed oct-tree; the space-filling-curve partition of LAMMPS-style and SPH codes); of the
/// orders, the one whose balanced split leaves the fewest particles at a subdomain boundary is
/// taken (least_interface).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "distributed/communicator.hpp"
#include "neighbors/cell_list.hpp"
#include "neighbors/morton.hpp"

namespace mps::distributed {

/// The order of the cells whose ranges are the subdomains: the Morton order, or slabs along the
/// axis slabs_along_x + a.
enum class CellOrder { morton, slabs_along_x, slabs_along_y, slabs_along_z };

template <int Dim>
class MortonDecomposition {
 public:
  /// One range per rank: splits.size() == ranks - 1, non-decreasing.
  MortonDecomposition(const CellGrid<Dim>& grid, std::vector<std::uint64_t> splits,
                      CellOrder order = CellOrder::morton);

  /// The splits that give each of the communicator's ranks an equal share (as near as whole
  /// cells allow) of the total cost in `order`: each rank passes its own particles' positions
  /// and costs.
  static MortonDecomposition balanced(const Communicator& comm, const CellGrid<Dim>& grid,
                                      const PositionColumns<Dim>& positions,
                                      std::span<const std::uint32_t> costs,
                                      CellOrder order = CellOrder::morton);

  /// Of the Morton order and the slabs along each axis, the balanced split with the fewest
  /// particles that have a cell of another rank within `width` (the particles that become
  /// ghosts; ties go to the earlier order). A cut across the whole domain at a plane gives
  /// each rank a like mix of the scene (floor, walls, surface) where a Morton range's staircase
  /// may not, and every stage's time then balances, not only their sum (docs/scaling.md).
  static MortonDecomposition least_interface(const Communicator& comm, const CellGrid<Dim>& grid,
                                             const PositionColumns<Dim>& positions,
                                             std::span<const std::uint32_t> costs, Real width);

  std::uint64_t key_of(const Vec<Dim>& position) const {
    return key_of_cell(grid_.cell_of(position));
  }
  std::uint64_t key_of_cell(const std::array<std::int32_t, Dim>& cell) const {
    return key(order_, cell);
  }
  CellOrder order() const noexcept { return order_; }

  /// How many of the n particles at `positions` have a cell of another rank within `width`,
  /// summed over the ranks (what least_interface minimises). Collective.
  std::uint64_t particles_at_boundary(const Communicator& comm,
                                      const PositionColumns<Dim>& positions, std::size_t n,
                                      Real width) const;
  /// The rank that owns a Morton code (a cell), a position.
  int owner_of_key(std::uint64_t key) const;
  int owner_of(const Vec<Dim>& position) const { return owner_of_key(key_of(position)); }

  int ranks() const noexcept { return static_cast<int>(splits_.size()) + 1; }
  const CellGrid<Dim>& grid() const noexcept { return grid_; }
  std::span<const std::uint64_t> splits() const noexcept { return splits_; }

  /// A cell's key in `order`: its Morton code, or its coordinate along the slabs' axis above
  /// the low 42 bits of its Morton code (whole for up to 2^14 cells per axis in 3D, 2^21 in 2D).
  static std::uint64_t key(CellOrder order, const std::array<std::int32_t, Dim>& cell);
  /// A key above every cell's of the grid.
  static std::uint64_t key_bound(CellOrder order, const CellGrid<Dim>& grid);

 private:
  CellGrid<Dim> grid_;
  std::vector<std::uint64_t> splits_;
  CellOrder order_ = CellOrder::morton;
};

/// The slowest rank's cost over the mean (1: perfect balance); a rebalance is due when it
/// exceeds 1 + a set fraction.
double cost_imbalance(const Communicator& comm, double local_cost);

extern template class MortonDecomposition<2>;
extern template class MortonDecomposition<3>;

}  // namespace mps::distributed
