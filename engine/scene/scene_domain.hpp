/// @brief The box a simulation's cell grid covers: the tank, its wall layers and room for splash.
#pragma once

#include <algorithm>

#include "mps/options.hpp"
#include "mps/scene.hpp"
#include "neighbors/cell_list.hpp"
#include "scene/particle_builder.hpp"

namespace mps {

template <int Dim>
struct SceneDomain {
  Vec<Dim> lo{};
  Vec<Dim> hi{};
  Real cell_size = 0;  ///< the largest effective radius plus the neighbour skin
  /// Cells of the grid per cell_size (CellGrid::covering_radius): the neighbour-list build then
  /// scans the cells within cell_size of each particle, not the whole 3^Dim block.
  std::int32_t cell_reach = Dim == 3 ? 2 : 1;
};

/// The cell grid of a domain: cells cell_size / cell_reach wide.
template <int Dim>
CellGrid<Dim> cell_grid(const SceneDomain<Dim>& domain) {
  return CellGrid<Dim>::covering_radius(domain.lo, domain.hi, domain.cell_size, domain.cell_reach);
}

/// The tank widened by its wall and dummy layers plus one spacing, and one tank height of room
/// above; particles beyond it are clamped into the border cells of the grid (still exact).
template <int Dim>
SceneDomain<Dim> scene_domain(const Scene<Dim>& scene, const Options& options) {
  SceneDomain<Dim> domain;
  const Real margin = Real(1 + dummy_layer_count(options.re_number_density) + 1) * scene.l0;
  for (int d = 0; d < Dim; ++d) {
    domain.lo[d] = scene.tank.lo[d] - margin;
    domain.hi[d] = scene.tank.hi[d] + margin;
  }
  domain.hi[Dim - 1] += scene.tank.hi[Dim - 1] - scene.tank.lo[Dim - 1];
  domain.cell_size = (std::max(options.re_number_density, laplacian_radius(options, Dim)) +
                      options.neighbor_skin) *
                     scene.l0;
  return domain;
}

}  // namespace mps
