/// @brief The neighbour lists of a simulation and when they are rebuilt: the cell grid and cell
/// list they are gathered from, the positions they describe (Verlet staleness), the Morton
/// re-sort of storage, and the list radius of each particle kind (dry walls, dummies). Nothing
/// else builds or resets lists: whoever changes the particle set calls invalidate().
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mps/options.hpp"
#include "mps/report.hpp"
#include "neighbors/cell_list.hpp"
#include "neighbors/neighbor_list.hpp"
#include "storage/particle_store.hpp"

namespace mps {

template <int Dim>
class NeighborCache {
 public:
  /// What a checkpoint writes and reads so that the restored lists are the same bits.
  struct SavedState {
    std::uint64_t builds = 0;  ///< since the last invalidate(); 0: the lists are invalid
    Real displacement = 0;     ///< the largest move found at the last refresh
    std::array<std::vector<Real>, Dim> list_positions;  ///< what the lists were built at
  };

  NeighborCache(const CellGrid<Dim>& grid, Real cell_size, Real l0, const Options& options);

  /// Rebuilds the lists unless they still cover the skin, 2 x displacement <= skin l0 (Verlet
  /// 1967), re-sorting storage into Morton order at the first build after invalidate() and every
  /// resort_interval builds. Counts into report.neighbor_builds and report.resorted.
  void refresh(ParticleStore<Dim>& particles, StepReport& report);
  /// The lists no longer describe the particles (added, removed, restored, jumped): the next
  /// refresh rebuilds them, and re-sorts storage.
  void invalidate() noexcept;
  /// Rows from `rows` on get no list at the next builds (a distributed rank's ghost copies,
  /// whose values come from their owners); all rows get theirs by default.
  void limit_lists_to(std::size_t rows) noexcept { listed_rows_ = rows; }
  /// Rows gathered at the last build (radius: the cell size, the largest radius plus the skin).
  const NeighborList<Dim>& lists() const noexcept { return lists_; }

  /// The dry-wall policy, recorded once at construction with static walls: lists every wall at
  /// the current positions (no build counted), calls set_conditions() (the stages that set the
  /// pressure conditions over lists()), and marks each wall then free surface with no fluid in
  /// the cells around it. Such a wall gets no list while it stays dry (build_lists).
  template <class SetConditions>
  void record_dry_surface_walls(const ParticleStore<Dim>& particles,
                                const SetConditions& set_conditions) {
    list_every_wall(particles);
    set_conditions();
    mark_dry_surface_walls(particles);
  }

  SavedState saved_state() const;
  /// Takes a saved state for the particles restored with it and rebuilds the lists it
  /// describes from the recorded positions (storage is already in that build's order).
  void restore(SavedState state, const ParticleStore<Dim>& particles);

 private:
  void build(ParticleStore<Dim>& particles, StepReport& report);
  void build_lists(const ParticleStore<Dim>& particles, const PositionColumns<Dim>& x);
  Real displacement_since_build(const ParticleStore<Dim>& particles) const;
  void list_every_wall(const ParticleStore<Dim>& particles);
  void mark_dry_surface_walls(const ParticleStore<Dim>& particles);
  bool is_dry_surface_wall(std::uint32_t id) const {
    return id < dry_surface_wall_by_id_.size() && dry_surface_wall_by_id_[id] != 0;
  }

  CellGrid<Dim> grid_;
  CellList<Dim> cells_;
  NeighborList<Dim> lists_;
  Real cell_size_, l0_;
  Options options_;
  bool valid_ = false;
  /// The re-sort phase: builds since the last invalidate(), re-sorting when a multiple of
  /// resort_interval.
  std::size_t builds_since_invalidation_ = 0;
  Real displacement_ = 0;
  std::array<std::vector<Real>, Dim> list_positions_;
  /// By particle id: walls seen dry and free surface at the start; empty with moving walls.
  std::vector<std::uint8_t> dry_surface_wall_by_id_;
  std::vector<std::uint8_t> fluid_cells_;                   ///< scratch of build_lists
  std::size_t listed_rows_ = static_cast<std::size_t>(-1);  ///< limit_lists_to
};

extern template class NeighborCache<2>;
extern template class NeighborCache<3>;

}  // namespace mps
