/// @brief Uniform cell list whose cells are ordered along a Morton curve. Particles are sorted by
/// the Morton code of their cell; a cell is an offset range into that order (flat CSR, no
/// per-particle or per-cell vectors).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "mps/types.hpp"

namespace mps {

/// Positions as one span per axis (structure of arrays).
template <int Dim>
using PositionColumns = std::array<std::span<const Real>, Dim>;

/// A uniform grid of cubic cells covering [origin, origin + dims * cell_size]. Points outside
/// are clamped into the border cells: clamping is monotone and 1-Lipschitz, so two points
/// within one cell size still land in the same or adjacent cells and no pair is lost.
template <int Dim>
struct CellGrid {
  Vec<Dim> origin{};
  Real cell_size = 1.0;
  std::array<std::int32_t, Dim> dims{};

  /// Grid over the box [lo, hi] with the given cell size.
  static CellGrid covering(const Vec<Dim>& lo, const Vec<Dim>& hi, Real cell_size);

  std::array<std::int32_t, Dim> cell_of(const Vec<Dim>& point) const {
    std::array<std::int32_t, Dim> cell;
    for (int d = 0; d < Dim; ++d) {
      const Real scaled = std::floor((point[d] - origin[d]) / cell_size);
      const Real clamped = std::fmin(std::fmax(scaled, Real(0)), Real(dims[d] - 1));
      cell[d] = std::isnan(scaled) ? 0 : static_cast<std::int32_t>(clamped);
    }
    return cell;
  }
  std::size_t cell_count() const {
    std::size_t count = 1;
    for (int d = 0; d < Dim; ++d)
      count *= static_cast<std::size_t>(dims[d]);
    return count;
  }
  std::size_t linear(const std::array<std::int32_t, Dim>& cell) const {
    std::size_t index = 0;
    for (int d = Dim - 1; d >= 0; --d)
      index = index * dims[d] + cell[d];
    return index;
  }
  std::array<std::int32_t, Dim> unlinear(std::size_t index) const {
    std::array<std::int32_t, Dim> cell;
    for (int d = 0; d < Dim; ++d) {
      cell[d] = static_cast<std::int32_t>(index % dims[d]);
      index /= dims[d];
    }
    return cell;
  }
};

/// The neighbour filter shared by CellList and NeighborList: calls f(j, r2, x_j - x_i) if
/// 0 < |x_j - x_i|^2 < radius2 at the given positions.
template <int Dim, class F>
inline void visit_if_within(const PositionColumns<Dim>& positions, const Vec<Dim>& xi,
                            std::uint32_t j, Real radius2, const F& f) {
  Vec<Dim> delta;
  Real r2 = 0;
  for (int d = 0; d < Dim; ++d) {
    delta[d] = positions[d][j] - xi[d];
    r2 += delta[d] * delta[d];
  }
  if (r2 < radius2 && r2 > 0)
    f(j, r2, delta);
}

template <int Dim>
class CellList {
 public:
  /// Bins the points into the grid and sorts them by the Morton code of their cell (ties by
  /// index, so the order is deterministic). The grid's cell size must be at least the largest
  /// radius queried, plus twice any displacement since the build.
  void build(const PositionColumns<Dim>& positions, const CellGrid<Dim>& grid);

  /// After the particle store was permuted by order() (new = old[order[k]]), the particles
  /// are in cell order: the ranges stay, the order becomes the identity.
  void adopt_own_order();

  const CellGrid<Dim>& grid() const noexcept { return grid_; }
  /// Particle indices grouped by cell, cells in Morton order.
  std::span<const std::uint32_t> order() const noexcept { return order_; }
  std::size_t size() const noexcept { return order_.size(); }
  /// Bytes held by the cell list.
  std::size_t bytes() const;

  /// Calls f(j) for every particle j != i in the 3^Dim cells around the cell i was binned in.
  template <class F>
  void for_each_candidate(std::size_t i, const F& f) const {
    for_each_adjacent_cell(i, [&](std::size_t c) {
      for (std::uint32_t k = cell_begin_[c], end = cell_end_[c]; k < end; ++k) {
        const std::uint32_t j = order_[k];
        if (j != i)
          f(j);
      }
      return true;
    });
  }

  /// One flag per linear cell: 1 where the cell holds a particle j with marked(j).
  template <class Marked>
  std::vector<std::uint8_t> cells_holding(const Marked& marked) const {
    std::vector<std::uint8_t> flags(cell_begin_.size(), 0);
    for (std::size_t j = 0; j < particle_cell_.size(); ++j)
      if (marked(j))
        flags[particle_cell_[j]] = 1;
    return flags;
  }

  /// Whether one of the 3^Dim cells around particle i's cell is flagged (cells_holding): if
  /// not, no marked particle lies within one cell size of i at the positions of the build.
  bool near_flagged_cell(std::size_t i, std::span<const std::uint8_t> flags) const {
    bool found = false;
    for_each_adjacent_cell(i, [&](std::size_t c) {
      found = flags[c] != 0;
      return !found;
    });
    return found;
  }

  /// Calls visit(c) for the linear index c of every cell in the 3^Dim block around particle i's
  /// cell (clipped at the grid's border) while visit returns true.
  template <class Visit>
  void for_each_adjacent_cell(std::size_t i, const Visit& visit) const {
    const auto centre = grid_.unlinear(particle_cell_[i]);
    std::array<std::int32_t, Dim> lo, hi;
    for (int d = 0; d < Dim; ++d) {
      lo[d] = centre[d] > 0 ? centre[d] - 1 : 0;
      hi[d] = centre[d] + 1 < grid_.dims[d] ? centre[d] + 1 : grid_.dims[d] - 1;
    }
    std::array<std::int32_t, Dim> cell = lo;
    while (true) {
      if (!visit(grid_.linear(cell)))
        return;
      int d = 0;
      for (; d < Dim; ++d) {
        if (++cell[d] <= hi[d])
          break;
        cell[d] = lo[d];
      }
      if (d == Dim)
        break;
    }
  }

  /// Calls f(j, r2, delta) for every j != i with 0 < |x_j - x_i|^2 < radius^2 (current
  /// positions; delta = x_j - x_i). A particle at exactly the same place is no neighbour: no
  /// interaction model can give it a direction, and w(0) = 0 in eq. (4).
  template <class F>
  void for_each_neighbor(const PositionColumns<Dim>& positions, std::size_t i, Real radius,
                         const F& f) const {
    const Real radius2 = radius * radius;
    Vec<Dim> xi;
    for (int d = 0; d < Dim; ++d)
      xi[d] = positions[d][i];
    for_each_candidate(
        i, [&](std::uint32_t j) { visit_if_within<Dim>(positions, xi, j, radius2, f); });
  }

 private:
  CellGrid<Dim> grid_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> particle_cell_;  // linear cell of each particle at build time
  std::vector<std::uint32_t> cell_begin_;     // per linear cell: range into order_
  std::vector<std::uint32_t> cell_end_;
};

extern template class CellList<2>;
extern template class CellList<3>;
extern template struct CellGrid<2>;
extern template struct CellGrid<3>;

}  // namespace mps
