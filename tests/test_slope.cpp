// Sloped walls: the lattice staircase of wall and dummy particles under a 1:10 slope gives the
// fluid resting on it (and the wall particles facing it) the full number density n0.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "mps/simulation.hpp"
#include "operators/kernel.hpp"

namespace {

/// Still water 0.2 m deep over a flat bed and a slope of `slope` rising to the tank top.
mps::Scene<2> still_water_on_slope(double slope) {
  mps::Scene<2> scene;
  scene.l0 = 0.01;
  scene.gravity = {0.0, -9.81};
  scene.tank.hi = {1.6, 0.3};
  const double toe = 0.3;
  const double end = 1.7;
  scene.solids.push_back(mps::SolidProfile{{{toe, 0.0}, {end, slope * (end - toe)}, {end, 0.0}}});
  scene.fluid_blocks.push_back(mps::Box<2>{{0.0, 0.0}, {1.6, 0.2}});
  return scene;
}

/// Number density eq. (4) of particle i over every other particle (brute force).
double number_density(const mps::ParticleView<2>& view, std::size_t i, double re) {
  double n = 0;
  for (std::size_t j = 0; j < view.size(); ++j) {
    if (j == i)
      continue;
    const double dx = view.position[0][j] - view.position[0][i];
    const double dy = view.position[1][j] - view.position[1][i];
    n += mps::kernel_weight(std::sqrt(dx * dx + dy * dy), re);
  }
  return n;
}

}  // namespace

TEST_CASE("Fluid resting on a 1:10 slope has the full number density n0", "[slope]") {
  for (double slope : {0.1, 0.25}) {
    const mps::Scene<2> scene = still_water_on_slope(slope);
    const mps::Simulation<2> simulation(scene);
    const auto view = simulation.particles();
    const double l0 = scene.l0;
    const double re = simulation.options().re_number_density * l0;
    const double n0 = simulation.constants().n0_number_density;
    const double toe = 0.3;
    std::size_t fluid_on_slope = 0, walls_facing_fluid = 0;
    for (std::size_t i = 0; i < view.size(); ++i) {
      const double x = view.position[0][i], z = view.position[1][i];
      if (x < toe + 2 * l0 || x > 1.6 - 3 * l0 || z > 0.2 - 3 * l0)
        continue;  // away from the toe, the far wall and the free surface
      const double above_bed = z - slope * (x - toe);
      if (view.kind[i] == mps::ParticleKind::fluid && above_bed < 1.5 * l0) {
        // Eq. (4) at a fluid particle touching the staircase: within 1% of n0.
        CHECK(number_density(view, i, re) == Approx(n0).epsilon(0.01));
        ++fluid_on_slope;
      }
      if (view.kind[i] == mps::ParticleKind::wall && above_bed > -1.5 * l0 && above_bed < 0) {
        // A wall particle takes part in the pressure solve: it too must see a full lattice.
        CHECK(number_density(view, i, re) == Approx(n0).epsilon(0.01));
        ++walls_facing_fluid;
      }
    }
    CHECK(fluid_on_slope > 50);
    CHECK(walls_facing_fluid > 50);
  }
}

TEST_CASE("The slope's staircase keeps only the layers the number density needs", "[slope]") {
  const mps::Scene<2> scene = still_water_on_slope(0.1);
  const mps::Simulation<2> simulation(scene);
  const auto view = simulation.particles();
  const double l0 = scene.l0;
  const double reach = (1.5 + simulation.options().re_number_density) * l0;
  std::vector<std::size_t> fluid;
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.kind[i] == mps::ParticleKind::fluid)
      fluid.push_back(i);
  }
  // Every wall or dummy particle under the slope lies within reach of a lattice point on the
  // fluid side (a fluid particle, or the empty lattice above the water, which is not solid):
  // deeper ones would change no number density. Checked below the water, where fluid fills it.
  std::size_t checked = 0;
  for (std::size_t i = 0; i < view.size(); ++i) {
    const double x = view.position[0][i], z = view.position[1][i];
    if (view.kind[i] == mps::ParticleKind::fluid || x < 0.35 || x > 1.5 || z > 0.12 || z < 0)
      continue;
    double nearest = 1e9;
    for (std::size_t j : fluid) {
      const double dx = view.position[0][j] - x, dz = view.position[1][j] - z;
      nearest = std::min(nearest, std::sqrt(dx * dx + dz * dz));
    }
    CHECK(nearest <= reach + 1e-9);
    ++checked;
  }
  CHECK(checked > 100);
}
