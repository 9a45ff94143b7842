/// @brief Per-particle neighbour lists in one flat CSR array, gathered once per step from the
/// cell list: every stage of the step then visits true neighbours only (about a third of the
/// 3^d cell candidates in 2D, a sixth in 3D).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "neighbors/cell_list.hpp"
#include "parallel/parallel.hpp"

namespace mps {

template <int Dim>
class NeighborList {
 public:
  /// Lists, for every particle with needs_list(i), the j != i with |x_j - x_i| < radius at the
  /// given positions. Stages may query any radius up to `radius` minus twice the largest
  /// displacement since the build.
  template <class NeedsList>
  void build(const CellList<Dim>& cells, const PositionColumns<Dim>& positions, Real radius,
             const NeedsList& needs_list);

  Real radius() const noexcept { return radius_; }
  std::size_t size() const noexcept { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t pair_count() const noexcept { return indices_.size(); }
  std::span<const std::uint32_t> neighbors(std::size_t i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  std::size_t bytes() const {
    return sizeof(std::uint32_t) * indices_.capacity() + sizeof(std::size_t) * offsets_.capacity();
  }

  /// Same contract as CellList::for_each_neighbor: f(j, r2, x_j - x_i) for 0 < |x_j - x_i| <
  /// radius at the current positions.
  template <class F>
  void for_each_neighbor(const PositionColumns<Dim>& positions, std::size_t i, Real radius,
                         const F& f) const {
    const Real radius2 = radius * radius;
    Vec<Dim> xi;
    for (int d = 0; d < Dim; ++d)
      xi[d] = positions[d][i];
    for (const std::uint32_t j : neighbors(i))
      visit_if_within<Dim>(positions, xi, j, radius2, f);
  }

 private:
  Real radius_ = 0;
  std::vector<std::size_t> offsets_;
  std::vector<std::uint32_t> indices_;
};

template <int Dim>
template <class NeedsList>
void NeighborList<Dim>::build(const CellList<Dim>& cells, const PositionColumns<Dim>& positions,
                              Real radius, const NeedsList& needs_list) {
  radius_ = radius;
  const std::size_t n = positions[0].size();
  offsets_.assign(n + 1, 0);
  parallel::for_each_index(n, [&](std::size_t i) {
    if (!needs_list(i))
      return;
    std::size_t count = 0;
    cells.for_each_neighbor(positions, i, radius,
                            [&](std::uint32_t, Real, const Vec<Dim>&) { ++count; });
    offsets_[i + 1] = count;
  });
  for (std::size_t i = 0; i < n; ++i)
    offsets_[i + 1] += offsets_[i];
  indices_.resize(offsets_[n]);
  parallel::for_each_index(n, [&](std::size_t i) {
    if (!needs_list(i))
      return;
    std::size_t k = offsets_[i];
    cells.for_each_neighbor(positions, i, radius,
                            [&](std::uint32_t j, Real, const Vec<Dim>&) { indices_[k++] = j; });
  });
}

}  // namespace mps
