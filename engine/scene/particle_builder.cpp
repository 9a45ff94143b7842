/// @brief Lattice particle generation for tanks, obstacles and fluid blocks.
#include "scene/particle_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "mps/error.hpp"

namespace mps {
namespace {

using Index = std::array<long, 3>;

template <int Dim>
Vec<Dim> centre_of(const Scene<Dim>& scene, const Index& k) {
  Vec<Dim> p;
  for (int d = 0; d < Dim; ++d)
    p[d] = scene.tank.lo[d] + (Real(k[d]) + Real(0.5)) * scene.l0;
  return p;
}

template <int Dim>
bool inside(const Box<Dim>& box, const Vec<Dim>& p) {
  for (int d = 0; d < Dim; ++d) {
    if (p[d] < box.lo[d] || p[d] > box.hi[d])
      return false;
  }
  return true;
}

/// Calls f(k) for every lattice index in [lo, hi] (inclusive), axis 0 fastest.
template <int Dim, class F>
void for_each_index(const Index& lo, const Index& hi, const F& f) {
  Index k = lo;
  while (true) {
    f(k);
    int d = 0;
    for (; d < Dim; ++d) {
      if (++k[d] <= hi[d])
        break;
      k[d] = lo[d];
    }
    if (d == Dim)
      return;
  }
}

}  // namespace

int dummy_layer_count(double re_number_density_ratio) {
  return static_cast<int>(std::ceil(re_number_density_ratio - 1e-9)) - 1;
}

template <int Dim>
void build_particles(const Scene<Dim>& scene, const Options& options,
                     ParticleStore<Dim>& particles) {
  const Real l0 = scene.l0;
  Index cells{0, 0, 0};
  for (int d = 0; d < Dim; ++d) {
    const Real count = (scene.tank.hi[d] - scene.tank.lo[d]) / l0;
    cells[d] = std::lround(count);
    if (std::abs(count - Real(cells[d])) > 1e-6 * std::max(count, Real(1))) {
      throw InputError("scene.tank.hi[" + std::to_string(d) + "]", std::to_string(scene.tank.hi[d]),
                       "tank extent must be a whole number of particle spacings l0");
    }
  }
  const long layers = 1 + dummy_layer_count(options.re_number_density);
  constexpr int up = Dim - 1;

  // Tank: lattice points outside the interior, up to `layers` deep on the sides and below;
  // depth 1 is the wall layer, deeper ones are dummies. The top stays open.
  Index lo{0, 0, 0}, hi{0, 0, 0};
  for (int d = 0; d < Dim; ++d) {
    lo[d] = -layers;
    hi[d] = d == up ? cells[d] - 1 : cells[d] - 1 + layers;
  }
  for_each_index<Dim>(lo, hi, [&](const Index& k) {
    long depth = 0;
    for (int d = 0; d < Dim; ++d) {
      if (k[d] < 0)
        depth = std::max(depth, -k[d]);
      if (k[d] >= cells[d])
        depth = std::max(depth, k[d] - cells[d] + 1);
    }
    if (depth == 0)
      return;
    particles.append(centre_of(scene, k), depth == 1 ? ParticleKind::wall : ParticleKind::dummy);
  });

  // Obstacles: interior lattice points inside the box; depth below its surface decides the
  // kind, points deeper than `layers` are left out (they would change nothing).
  Index interior_lo{0, 0, 0}, interior_hi{0, 0, 0};
  for (int d = 0; d < Dim; ++d)
    interior_hi[d] = cells[d] - 1;
  for (const auto& obstacle : scene.obstacles) {
    for_each_index<Dim>(interior_lo, interior_hi, [&](const Index& k) {
      const Vec<Dim> p = centre_of(scene, k);
      if (!inside<Dim>(obstacle, p))
        return;
      long depth = layers + 1;
      for (int d = 0; d < Dim; ++d) {
        const long from_lo = static_cast<long>(std::floor((p[d] - obstacle.lo[d]) / l0)) + 1;
        const long from_hi = static_cast<long>(std::floor((obstacle.hi[d] - p[d]) / l0)) + 1;
        depth = std::min({depth, from_lo, from_hi});
      }
      if (depth > layers)
        return;
      particles.append(p, depth == 1 ? ParticleKind::wall : ParticleKind::dummy);
    });
  }

  // Fluid: interior lattice points inside a block.
  std::size_t fluid = 0;
  for_each_index<Dim>(interior_lo, interior_hi, [&](const Index& k) {
    const Vec<Dim> p = centre_of(scene, k);
    const bool in_block = std::any_of(scene.fluid_blocks.begin(), scene.fluid_blocks.end(),
                                      [&](const Box<Dim>& block) { return inside<Dim>(block, p); });
    if (!in_block)
      return;
    for (std::size_t b = 0; b < scene.obstacles.size(); ++b) {
      if (inside<Dim>(scene.obstacles[b], p)) {
        throw InputError("scene.obstacles[" + std::to_string(b) + "]", "overlaps a fluid block",
                         "fluid and walls may not share space");
      }
    }
    particles.append(p, ParticleKind::fluid);
    ++fluid;
  });
  if (fluid == 0) {
    throw InputError("scene.fluid_blocks", std::to_string(scene.fluid_blocks.size()) + " blocks",
                     "no fluid particle centre lies inside any block: blocks thinner than l0?");
  }
}

template void build_particles<2>(const Scene<2>&, const Options&, ParticleStore<2>&);
template void build_particles<3>(const Scene<3>&, const Options&, ParticleStore<3>&);

}  // namespace mps
