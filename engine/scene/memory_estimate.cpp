/// @brief Memory estimate of a scene from counts of lattice points (no particle is built).
#include "scene/memory_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mps/error.hpp"
#include "scene/particle_builder.hpp"
#include "storage/particle_store.hpp"

namespace mps {
namespace {

/// Lattice points k with lo <= tank.lo + (k + 1/2) l0 <= hi along one axis, k in [0, cells).
double points_between(double lo, double hi, double tank_lo, double l0, double cells) {
  const double first = std::max(0.0, std::ceil((lo - tank_lo) / l0 - 0.5));
  const double last = std::min(cells - 1, std::floor((hi - tank_lo) / l0 - 0.5));
  return std::max(0.0, last - first + 1);
}

template <int Dim>
double points_in_box(const Box<Dim>& box, const Scene<Dim>& scene, const Vec<Dim>& cells) {
  double count = 1;
  for (int d = 0; d < Dim; ++d)
    count *= points_between(box.lo[d], box.hi[d], scene.tank.lo[d], scene.l0, cells[d]);
  return count;
}

/// Neighbours of one point of the full lattice within `radius` l0 (the point itself excluded).
template <int Dim>
double lattice_neighbors(double radius) {
  const int reach = static_cast<int>(std::floor(radius));
  std::array<int, 3> k{};
  double count = 0;
  const auto visit = [&](auto&& self, int axis) -> void {
    if (axis == Dim) {
      double r2 = 0;
      for (int d = 0; d < Dim; ++d)
        r2 += double(k[d]) * k[d];
      if (r2 > 0 && r2 <= radius * radius)
        ++count;
      return;
    }
    for (k[axis] = -reach; k[axis] <= reach; ++k[axis])
      self(self, axis + 1);
  };
  visit(visit, 0);
  return count;
}

}  // namespace

template <int Dim>
MemoryEstimate estimate_memory(const Scene<Dim>& scene, const Options& options) {
  constexpr int up = Dim - 1;
  const double layers = 1 + dummy_layer_count(options.re_number_density);
  Vec<Dim> cells{};
  double interior = 1, with_shell = 1;
  for (int d = 0; d < Dim; ++d) {
    cells[d] = std::max(1.0, std::round((scene.tank.hi[d] - scene.tank.lo[d]) / scene.l0));
    interior *= cells[d];
    with_shell *= cells[d] + (d == up ? 1 : 2) * layers;  // the top is open
  }
  // Distance-field walls build no particles for the tank, the obstacles and the meshes.
  const bool particle_walls = options.scheme.wall_model == WallModel::particles;
  MemoryEstimate estimate;
  estimate.particles = particle_walls ? with_shell - interior : 0;
  for (const auto& block : scene.fluid_blocks)
    estimate.particles += points_in_box<Dim>(block, scene, cells);
  for (const auto& obstacle : scene.obstacles)
    estimate.particles += particle_walls ? points_in_box<Dim>(obstacle, scene, cells) : 0;
  for (const auto& wall : scene.moving_walls)
    estimate.particles += points_in_box<Dim>(wall.box, scene, cells);
  for (const SolidMesh& solid : scene.meshes) {  // at most every point of its bounding box
    if (!particle_walls)
      break;
    Box<Dim> bounds;
    for (int d = 0; d < Dim; ++d) {
      bounds.lo[d] = bounds.hi[d] = solid.mesh.vertices.empty() ? 0 : solid.mesh.vertices[0][d];
      for (const auto& v : solid.mesh.vertices) {
        bounds.lo[d] = std::min(bounds.lo[d], v[d]);
        bounds.hi[d] = std::max(bounds.hi[d], v[d]);
      }
    }
    estimate.particles += points_in_box<Dim>(bounds, scene, cells);
  }

  const double list_neighbors = lattice_neighbors<Dim>(
      std::max(options.re_number_density, laplacian_radius(options, Dim)) + options.neighbor_skin);
  const double laplacian_neighbors = lattice_neighbors<Dim>(laplacian_radius(options, Dim));
  const double column_bytes = double(ParticleStore<Dim>().columns().bytes_per_particle());
  const double real = sizeof(Real);
  estimate.bytes_per_particle = 2 * column_bytes                // state and the guard's saved copy
                                + Dim * real                    // positions the lists were built at
                                + 4 * list_neighbors + 8        // CSR neighbour list
                                + 12 * laplacian_neighbors + 8  // cached operator (weight, index)
                                + 6 * laplacian_neighbors + 16  // IC(0): half the pairs
                                + 16 + 4                        // cell list: sort keys, order
                                + (8 + 2 * Dim) * real;         // solver and stage scratch
  return estimate;
}

template <int Dim>
void check_memory_budget(const Scene<Dim>& scene, const Options& options) {
  const MemoryEstimate estimate = estimate_memory(scene, options);
  if (estimate.bytes() <= double(options.memory_budget_bytes))
    return;
  std::ostringstream why;
  why.precision(3);
  why << "the scene needs an estimated " << estimate.bytes() / double(1u << 30) << " GiB ("
      << estimate.particles << " particles x " << estimate.bytes_per_particle
      << " bytes), more than the budget; raise options.memory_budget_bytes or coarsen l0";
  throw InputError("options.memory_budget_bytes", std::to_string(options.memory_budget_bytes),
                   why.str());
}

template MemoryEstimate estimate_memory<2>(const Scene<2>&, const Options&);
template MemoryEstimate estimate_memory<3>(const Scene<3>&, const Options&);
template void check_memory_budget<2>(const Scene<2>&, const Options&);
template void check_memory_budget<3>(const Scene<3>&, const Options&);

}  // namespace mps
