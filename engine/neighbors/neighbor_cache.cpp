/// @brief NeighborCache: Verlet staleness, the Morton re-sort and the list radius per kind.
#include "neighbors/neighbor_cache.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "parallel/parallel.hpp"

namespace mps {
template <int Dim>
NeighborCache<Dim>::NeighborCache(const CellGrid<Dim>& grid, Real cell_size, Real l0,
                                  const Options& options)
    : grid_(grid), cell_size_(cell_size), l0_(l0), options_(options) {}

template <int Dim>
void NeighborCache<Dim>::refresh(ParticleStore<Dim>& particles, StepReport& report) {
  displacement_ = displacement_since_build(particles);
  if (!valid_ || !(2 * displacement_ <= options_.neighbor_skin * l0_))
    build(particles, report);
}

template <int Dim>
void NeighborCache<Dim>::invalidate() noexcept {
  valid_ = false;
  builds_since_invalidation_ = 0;
}

/// Largest distance a particle has moved since the lists were built: the lists stay exact for
/// every query radius up to their radius minus twice this. Measured from the recorded positions,
/// so every mover (explicit step, walls, drag, collisions, correction, edits) counts.
template <int Dim>
Real NeighborCache<Dim>::displacement_since_build(const ParticleStore<Dim>& particles) const {
  if (list_positions_[0].size() != particles.size())
    return std::numeric_limits<Real>::infinity();
  return parallel::maximum(particles.size(), Real(0), [&](std::size_t i) {
    Real s = 0;
    for (int d = 0; d < Dim; ++d) {
      const Real delta = particles.position(d)[i] - list_positions_[d][i];
      s += delta * delta;
    }
    return std::sqrt(s);
  });
}

template <int Dim>
void NeighborCache<Dim>::build(ParticleStore<Dim>& particles, StepReport& report) {
  PositionColumns<Dim> x = std::as_const(particles).positions();
  cells_.build(x, grid_);
  const bool resort =
      options_.resort_interval > 0 && builds_since_invalidation_ % options_.resort_interval == 0;
  ++builds_since_invalidation_;
  valid_ = true;
  ++report.neighbor_builds;
  displacement_ = 0;
  if (resort) {
    particles.columns().permute(cells_.order());
    cells_.adopt_own_order();
    x = std::as_const(particles).positions();
    report.resorted = true;
  }
  for (int d = 0; d < Dim; ++d)
    list_positions_[d].assign(x[d].begin(), x[d].end());
  build_lists(particles, x);
}

/// Rows from the cell list and the positions it was built at, a radius per particle kind. A dry
/// wall (no fluid in the cells within the list radius around it) that was seen dry and free
/// surface at the start gets no list: until the next build no fluid comes within the list
/// radius, less twice the displacement, of it, so its list would feed only its own number
/// density, free-surface test and pressure row; with static walls those see the same walls and
/// dummies whenever it is dry, so it is free surface again (P = 0) and its list changes nothing.
/// Its n* reads 0 instead. In the 3D reference case most of the tank is dry.
template <int Dim>
void NeighborCache<Dim>::build_lists(const ParticleStore<Dim>& particles,
                                     const PositionColumns<Dim>& x) {
  const auto kind = particles.kind();
  const auto id = particles.id();
  // Dummies need lists only when they take a pressure from their wall neighbours, and then
  // only within re_number_density (their pressure and the gradient's neighbourhood minimum,
  // eq. (6)) plus the skin: about a third of the full list in 3D, with the same bits. A dry
  // dummy (no fluid within the list radius) gets none: until the next build no fluid comes
  // within re_number_density of it, so no gradient reads its pressure, which reads 0 instead.
  const Real dummy_radius =
      options_.scheme.dummy_pressure
          ? std::min(cell_size_, (options_.re_number_density + options_.neighbor_skin) * l0_)
          : Real(0);
  if (!dry_surface_wall_by_id_.empty() || dummy_radius > 0)
    cells_.cells_holding([&](std::size_t j) { return kind[j] == ParticleKind::fluid; },
                         fluid_cells_);
  // 2D: each row holds first its neighbours within re_number_density + skin, and the number
  // density, gradient, divergence and collision stages visit only that prefix
  // (NeighborList::NearPrefix): 1.08x on the 2D reference case. Not in 3D, where the split
  // build and the Laplacian stages' reading of the reordered rows cost more than the short
  // stages saved (323 s against 288 s on the 3D reference case; docs/performance.md).
  const Real near_query_radius = options_.re_number_density * l0_;
  const Real near_list_radius = (options_.re_number_density + options_.neighbor_skin) * l0_;
  const typename NeighborList<Dim>::NearPrefix near =
      Dim == 2 && near_list_radius < cell_size_
          ? typename NeighborList<Dim>::NearPrefix{near_list_radius, near_query_radius}
          : typename NeighborList<Dim>::NearPrefix{};
  lists_.build_with_radii(
      cells_, x, cell_size_,
      [&](std::size_t i) {
        if (i >= listed_rows_)
          return Real(0);
        switch (kind[i]) {
          case ParticleKind::fluid:
            return cell_size_;
          case ParticleKind::wall:
            return !is_dry_surface_wall(id[i]) || cells_.near_flagged_cell(i, fluid_cells_)
                       ? cell_size_
                       : Real(0);
          case ParticleKind::dummy:
            return dummy_radius > 0 && cells_.near_flagged_cell(i, fluid_cells_) ? dummy_radius
                                                                                 : Real(0);
        }
        return cell_size_;
      },
      near);
}

template <int Dim>
void NeighborCache<Dim>::list_every_wall(const ParticleStore<Dim>& particles) {
  const PositionColumns<Dim> x = particles.positions();
  cells_.build(x, grid_);
  build_lists(particles, x);  // every wall listed: nothing is recorded yet
}

template <int Dim>
void NeighborCache<Dim>::mark_dry_surface_walls(const ParticleStore<Dim>& particles) {
  const auto kind = particles.kind();
  const auto id = particles.id();
  const auto condition = particles.condition();
  cells_.cells_holding([&](std::size_t j) { return kind[j] == ParticleKind::fluid; }, fluid_cells_);
  std::uint32_t largest = 0;
  for (const auto value : id)
    largest = std::max(largest, value);
  dry_surface_wall_by_id_.assign(std::size_t{largest} + 1, 0);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (kind[i] == ParticleKind::wall && condition[i] == PressureCondition::free_surface &&
        !cells_.near_flagged_cell(i, fluid_cells_))
      dry_surface_wall_by_id_[id[i]] = 1;
  }
}

template <int Dim>
typename NeighborCache<Dim>::SavedState NeighborCache<Dim>::saved_state() const {
  return SavedState{builds_since_invalidation_, displacement_, list_positions_};
}

template <int Dim>
void NeighborCache<Dim>::restore(SavedState state, const ParticleStore<Dim>& particles) {
  builds_since_invalidation_ = state.builds;
  valid_ = state.builds > 0;
  displacement_ = state.displacement;
  list_positions_ = std::move(state.list_positions);
  if (!valid_)
    return;
  PositionColumns<Dim> x;
  for (int d = 0; d < Dim; ++d)
    x[d] = std::span<const Real>(list_positions_[d]);
  cells_.build(x, grid_);
  build_lists(particles, x);
}

template class NeighborCache<2>;
template class NeighborCache<3>;

}  // namespace mps
