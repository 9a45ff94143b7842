/// Wall containment (scheme/wall_containment.hpp): a droplet that a dry wall of particles does
/// not stop. A lone droplet meets only free-surface wall particles (P = 0), so only the
/// collision step (pairs closer than 0.5 l0) can hold it; in 3D the middle of a square of the
/// wall layer is l0 / sqrt(2) from its corners, so a droplet aimed there passes the layer. The
/// 3D reference case of mps_scene_bench lost a droplet that way at dt_max = 2e-3 s
/// (docs/performance.md, "Courant number 0.2 and dt_max 2e-3 s").
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "mps/mps.hpp"
#include "support/meshes.hpp"

namespace {

constexpr double l0 = 0.01;

/// A dry 3D tank 20 x 10 x 10 l0 without gravity and one droplet on the lattice at
/// (x, 4.5 l0, 4.5 l0) thrown with `velocity`; `obstacle` adds a solid box.
mps::Simulation<3> droplet(double x, const mps::Vec<3>& velocity,
                           const mps::Box<3>* obstacle = nullptr, bool as_mesh = false) {
  mps::Scene<3> scene;
  scene.name = "droplet";
  scene.l0 = l0;
  scene.tank.hi = {20 * l0, 10 * l0, 10 * l0};
  if (obstacle && as_mesh)
    scene.meshes.push_back({"", mps::test::box_mesh(obstacle->lo, obstacle->hi)});
  else if (obstacle)
    scene.obstacles.push_back(*obstacle);
  scene.fluid_blocks.push_back(mps::Box<3>{{0, 0, 0}, {l0, l0, l0}});  // removed below
  mps::Simulation<3> simulation(scene, mps::Options{});
  simulation.remove_fluid(mps::Box<3>{{0, 0, 0}, {l0, l0, l0}});
  const mps::Box<3> cell{{x - 0.5 * l0, 4 * l0, 4 * l0}, {x + 0.5 * l0, 5 * l0, 5 * l0}};
  REQUIRE(simulation.add_fluid(cell, velocity) == 1);
  return simulation;
}

struct Flight {
  std::size_t wall_crossings = 0;
  double deepest = -std::numeric_limits<double>::infinity();  // past the face, in l0
  mps::Vec<3> last_position{}, last_velocity{};
};

/// Runs to `end` s; `depth(x)` is how far the droplet's centre is past the face, in l0.
template <class Depth>
Flight fly(mps::Simulation<3>& simulation, double end, const Depth& depth) {
  Flight flight;
  simulation.advance_to(end, [&](const mps::StepReport& report) {
    flight.wall_crossings += report.wall_crossings;
    const auto particles = simulation.particles();
    for (std::size_t i = 0; i < particles.size(); ++i) {
      if (particles.kind[i] != mps::ParticleKind::fluid)
        continue;
      flight.deepest = std::max(flight.deepest, depth(particles.position[0][i]) / l0);
      for (int d = 0; d < 3; ++d) {
        flight.last_position[d] = particles.position[d][i];
        flight.last_velocity[d] = particles.velocity[d][i];
      }
    }
  });
  return flight;
}

}  // namespace

TEST_CASE("A droplet through the middle of a wall's lattice square is put back on the face",
          "[wall_containment]") {
  // From x = 5.5 l0 to the wall layer at -0.5 l0 (6 l0) the droplet moves 1.5 l0 along y and z:
  // it crosses the layer at (6 l0, 6 l0), the middle of a square of wall particles.
  mps::Simulation<3> simulation = droplet(5.5 * l0, {-4.0, 1.0, 1.0});
  const Flight flight = fly(simulation, 0.03, [](double x) { return -x; });
  // Without containment it coasts through the dummies and out of the domain (SimulationError,
  // check 'domain'); held, it is back on the face the step it passes the layer's centre line.
  CHECK(flight.wall_crossings >= 1);
  CHECK(flight.deepest <= 0.5);
  CHECK(flight.last_velocity[0] > 0);  // bounced off, at restitution 0.2 of its approach
  CHECK(flight.last_position[0] > 0);  // back in the tank
}

TEST_CASE("A droplet aimed at a wall particle is stopped by the collision step alone",
          "[wall_containment]") {
  // Head-on at the wall particle (-0.5 l0, 4.5 l0, 4.5 l0): the pair comes within 0.5 l0.
  mps::Simulation<3> simulation = droplet(5.5 * l0, {-4.0, 0.0, 0.0});
  const Flight flight = fly(simulation, 0.03, [](double x) { return -x; });
  CHECK(flight.wall_crossings == 0);
  CHECK(flight.deepest < 0.5);
}

TEST_CASE("A droplet thrown into an obstacle leaves it through the face it came in by",
          "[wall_containment]") {
  const mps::Box<3> obstacle{{10 * l0, 2 * l0, 2 * l0}, {16 * l0, 8 * l0, 8 * l0}};
  // From x = 3.5 l0 to the obstacle's wall layer at 10.5 l0 (7 l0): 1.5 l0 along y and z.
  mps::Simulation<3> simulation = droplet(3.5 * l0, {4.0, 6.0 / 7.0, 6.0 / 7.0}, &obstacle);
  const Flight flight = fly(simulation, 0.03, [](double x) { return x - 10 * l0; });
  CHECK(flight.wall_crossings >= 1);
  CHECK(flight.deepest <= 0.5);
  CHECK(flight.last_velocity[0] < 0);
  CHECK(flight.last_position[0] < 10 * l0);  // out of the obstacle, on the side it came from
}

TEST_CASE("A droplet thrown into a triangle mesh leaves it through the face it came in by",
          "[wall_containment][mesh]") {
  // The obstacle of the test above as a closed box mesh: the builder places the same particles
  // from its signed distance, and the droplet passes the wall layer through the middle of a
  // lattice square the same way; the mesh's surface takes it back.
  const mps::Box<3> obstacle{{10 * l0, 2 * l0, 2 * l0}, {16 * l0, 8 * l0, 8 * l0}};
  mps::Simulation<3> simulation =
      droplet(3.5 * l0, {4.0, 6.0 / 7.0, 6.0 / 7.0}, &obstacle, /*as_mesh=*/true);
  const Flight flight = fly(simulation, 0.03, [](double x) { return x - 10 * l0; });
  CHECK(flight.wall_crossings >= 1);
  CHECK(flight.deepest <= 0.5);
  CHECK(flight.last_velocity[0] < 0);
  CHECK(flight.last_position[0] < 10 * l0);
}
