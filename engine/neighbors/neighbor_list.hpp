/// @brief Per-particle neighbour lists in one flat CSR array, gathered from the cell list when
/// the particles have moved half the skin: every stage of the step then visits true neighbours only
/// (about a third of the 3^2 cell candidates in 2D, a third of the pruned half-size-cell ones
/// in 3D).
#pragma once

#include <algorithm>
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
  /// given positions (those the cell list was built at). Stages may query any radius up to
  /// `radius` minus twice the largest displacement since the build.
  template <class NeedsList>
  void build(const CellList<Dim>& cells, const PositionColumns<Dim>& positions, Real radius,
             const NeedsList& needs_list) {
    build_with_radii(cells, positions, radius,
                     [&](std::size_t i) { return needs_list(i) ? radius : Real(0); });
  }

  /// The same with a radius of each particle's own: list_radius(i) in [0, radius], 0 for no
  /// list. Particle i's list holds its neighbours within list_radius(i), in the order a list of
  /// the full radius would hold them (a subsequence of it), so that every sum over a shorter
  /// list has the bits of the same sum over the longer one. Queries of i may reach
  /// list_radius(i) minus twice the largest displacement.
  template <class ListRadius>
  void build_with_radii(const CellList<Dim>& cells, const PositionColumns<Dim>& positions,
                        Real radius, const ListRadius& list_radius);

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
  /// Entries per particle of the last build, plus one (64 before the first): the room each
  /// chunk reserves.
  std::size_t size_hint() const noexcept { return size() > 0 ? indices_.size() / size() + 1 : 64; }

  /// Appends to `row` the j != i with 0 < |x_j - x_i|^2 < radius^2 at the build positions, in
  /// candidate order, without a branch on the test: every candidate is written at the end,
  /// which moves past it only if it passes. In an irregular flow about 40 % of the candidates
  /// pass, and a branch on that mispredicts on every other one (the branching build ran 2.8x
  /// slower per candidate in the 3D dam break than on a regular lattice).
  static void append_row(const CellList<Dim>& cells, const PositionColumns<Dim>& positions,
                         std::size_t i, Real radius, std::vector<std::uint32_t>& row) {
    Vec<Dim> xi;
    for (int d = 0; d < Dim; ++d)
      xi[d] = positions[d][i];
    const Real radius2 = radius * radius;
    const auto order = cells.order();
    std::size_t size = row.size();
    cells.for_each_candidate_range(
        positions, i, radius, Real(0), [&](std::uint32_t first, std::uint32_t last) {
          row.resize(size + (last - first));
          std::uint32_t* out = row.data();
          for (std::uint32_t k = first; k < last; ++k) {
            const std::uint32_t j = order[k];
            Real r2 = 0;  // summed as visit_if_within sums it: pairs at the radius agree
            for (int d = 0; d < Dim; ++d) {
              const Real delta = positions[d][j] - xi[d];
              r2 += delta * delta;
            }
            out[size] = j;  // i itself has r2 = 0 and is overwritten
            size += static_cast<std::size_t>((r2 < radius2) & (r2 > 0));
          }
        });
    row.resize(size);
  }
  Real radius_ = 0;
  std::vector<std::size_t> offsets_;
  std::vector<std::uint32_t> indices_;
};

template <int Dim>
template <class ListRadius>
void NeighborList<Dim>::build_with_radii(const CellList<Dim>& cells,
                                         const PositionColumns<Dim>& positions, Real radius,
                                         const ListRadius& list_radius) {
  radius_ = radius;
  const std::size_t n = positions[0].size();
  const std::size_t expected = size_hint();  // of the previous build
  offsets_.assign(n + 1, 0);
  if constexpr (Dim == 2) {
    // 2D: one pass over the cell candidates. Each chunk of particles gathers its lists into a
    // buffer of its own, then the offsets are summed and the buffers copied into place: the
    // distances are computed once, not in a count pass and again in a fill pass (1.5x faster
    // at N = 1e5, docs/performance.md). 3D keeps two passes: its lists are six times longer,
    // and copying them through buffers cost as much as the second pass saved.
    constexpr std::size_t chunk = 128;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    std::vector<std::vector<std::uint32_t>> buffers(chunks);
    parallel::for_each_task(chunks, [&](std::size_t c) {
      auto& buffer = buffers[c];
      const std::size_t first = c * chunk;
      const std::size_t last = std::min(n, first + chunk);
      buffer.reserve((last - first) * expected);
      for (std::size_t i = first; i < last; ++i) {
        const Real own_radius = list_radius(i);
        if (!(own_radius > 0))
          continue;
        const std::size_t before = buffer.size();
        append_row(cells, positions, i, own_radius, buffer);
        offsets_[i + 1] = buffer.size() - before;
      }
    });
    for (std::size_t i = 0; i < n; ++i)
      offsets_[i + 1] += offsets_[i];
    indices_.resize(offsets_[n]);
    parallel::for_each_task(chunks, [&](std::size_t c) {
      std::copy(buffers[c].begin(), buffers[c].end(),
                indices_.begin() + static_cast<std::ptrdiff_t>(offsets_[c * chunk]));
    });
  } else {
    // 3D: count, then fill (the lists and their order are the same either way); each chunk
    // gathers a row into scratch memory of its own, which take(i, row) counts or copies.
    std::vector<Real> radii(n);
    parallel::for_each_index(n, [&](std::size_t i) { radii[i] = list_radius(i); });
    constexpr std::size_t chunk = 256;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    const auto for_each_row = [&](const auto& take) {
      parallel::for_each_task(chunks, [&](std::size_t c) {
        std::vector<std::uint32_t> row;
        row.reserve(4 * expected);
        for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) {
          if (!(radii[i] > 0))
            continue;
          row.clear();
          append_row(cells, positions, i, radii[i], row);
          take(i, row);
        }
      });
    };
    for_each_row([&](std::size_t i, const std::vector<std::uint32_t>& row) {
      offsets_[i + 1] = row.size();
    });
    for (std::size_t i = 0; i < n; ++i)
      offsets_[i + 1] += offsets_[i];
    indices_.resize(offsets_[n]);
    for_each_row([&](std::size_t i, const std::vector<std::uint32_t>& row) {
      std::copy(row.begin(), row.end(),
                indices_.begin() + static_cast<std::ptrdiff_t>(offsets_[i]));
    });
  }
}

}  // namespace mps
