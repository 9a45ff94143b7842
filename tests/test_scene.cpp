/// @brief Scenes, particle generation (fluid, wall and dummy layers, seed section 4) and input
/// validation at the API boundary.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "mps/mps.hpp"
#include "neighbors/cell_list.hpp"
#include "neighbors/neighbor_list.hpp"
#include "operators/lattice_constants.hpp"
#include "scene/particle_builder.hpp"
#include "scheme/stages.hpp"
#include "scheme/step_context.hpp"
#include "storage/particle_store.hpp"
#include "support/reference_operators.hpp"

namespace {

/// Expected particle counts of the dam-break tank, counted independently: the tank interior
/// has cells[d] lattice cells per axis; walls and dummies fill `layers` cells around it on
/// every side but the open top, of which the innermost one is the wall layer.
template <int Dim>
mps::ParticleCounts expected_tank_counts(const std::array<long, Dim>& cells, long layers,
                                         std::size_t fluid) {
  auto block = [&](long depth) {
    long outer = 1, inner = 1;
    for (int d = 0; d < Dim; ++d) {
      outer *= cells[d] + (d == Dim - 1 ? depth : 2 * depth);
      inner *= cells[d];
    }
    return static_cast<std::size_t>(outer - inner);
  };
  mps::ParticleCounts counts;
  counts.fluid = fluid;
  counts.wall = block(1);
  counts.dummy = block(layers) - block(1);
  return counts;
}

template <int Dim>
std::array<long, Dim> tank_cells(const mps::Scene<Dim>& scene) {
  std::array<long, Dim> cells;
  for (int d = 0; d < Dim; ++d)
    cells[d] = std::lround((scene.tank.hi[d] - scene.tank.lo[d]) / scene.l0);
  return cells;
}

/// Field named by the InputError that constructing a simulation throws ("" if none).
template <int Dim>
std::string rejected_field(const mps::Scene<Dim>& scene, const mps::Options& options = {}) {
  try {
    mps::Simulation<Dim> simulation(scene, options);
  } catch (const mps::InputError& error) {
    // The message names the field and its value too.
    CHECK(std::string(error.what()).find(error.field()) != std::string::npos);
    CHECK_FALSE(error.value().empty());
    return error.field();
  }
  return "";
}

template <int Dim>
mps::PositionColumns<Dim> positions_of(const mps::ParticleStore<Dim>& store) {
  mps::PositionColumns<Dim> x;
  for (int d = 0; d < Dim; ++d)
    x[d] = store.position(d);
  return x;
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("dam_break_scene: particle counts of fluid, wall and dummy layers",
                       "[scene]", ((int Dim), Dim), 2, 3) {
  const double resolution = Dim == 2 ? 10 : 6;
  mps::DamBreakParameters parameters;
  parameters.resolution = resolution;
  const mps::Scene<Dim> scene = mps::dam_break_scene<Dim>(parameters);
  const double L = parameters.column_width;
  CHECK(scene.l0 == Approx(L / resolution).epsilon(1e-15));
  CHECK(scene.gravity[Dim - 1] == Approx(-9.81));
  CHECK(scene.tank.hi[0] == Approx(4 * L));
  CHECK(scene.tank.hi[Dim - 1] == Approx(3 * L));
  const auto cells = tank_cells(scene);
  CHECK(cells[0] == 4 * resolution);
  CHECK(cells[Dim - 1] == 3 * resolution);

  // Fluid: (L/l0) x (2L/l0) (x depth cells in 3D).
  std::size_t fluid = static_cast<std::size_t>(resolution * 2 * resolution);
  if constexpr (Dim == 3)
    fluid *= static_cast<std::size_t>(std::lround(parameters.depth / scene.l0));

  for (const auto& [re, dummy_layers] : {std::pair{2.1, 2}, std::pair{3.1, 3}}) {
    INFO("re_number_density = " << re);
    CHECK(mps::dummy_layer_count(re) == dummy_layers);
    mps::Options options;
    options.re_number_density = re;
    const auto expected = expected_tank_counts<Dim>(cells, 1 + dummy_layers, fluid);

    mps::ParticleStore<Dim> store;
    mps::build_particles(scene, options, store);
    const mps::ParticleCounts built = mps::count_by_kind(store.view());
    CHECK(built.fluid == expected.fluid);
    CHECK(built.wall == expected.wall);
    CHECK(built.dummy == expected.dummy);

    const mps::Simulation<Dim> simulation(scene, options);
    const mps::ParticleCounts counts = simulation.counts();
    CHECK(counts.fluid == expected.fluid);
    CHECK(counts.wall == expected.wall);
    CHECK(counts.dummy == expected.dummy);
    CHECK(simulation.particles().size() == expected.total());

    // Ids are 0 .. n-1, each once.
    std::vector<std::uint32_t> ids(simulation.particles().id.begin(),
                                   simulation.particles().id.end());
    std::sort(ids.begin(), ids.end());
    for (std::size_t k = 0; k < ids.size(); ++k)
      REQUIRE(ids[k] == k);
  }
}

TEMPLATE_TEST_CASE_SIG("dam_break_scene: fluid inside the tank and the column, walls outside",
                       "[scene]", ((int Dim), Dim), 2, 3) {
  mps::DamBreakParameters parameters;
  parameters.resolution = Dim == 2 ? 12 : 5;
  const mps::Scene<Dim> scene = mps::dam_break_scene<Dim>(parameters);
  const mps::Simulation<Dim> simulation(scene);
  const auto view = simulation.particles();
  const auto& tank = scene.tank;
  const auto& column = scene.fluid_blocks.at(0);
  const double l0 = scene.l0;
  const long layers = 1 + mps::dummy_layer_count(simulation.options().re_number_density);
  std::size_t misplaced = 0;
  for (std::size_t i = 0; i < view.size(); ++i) {
    bool in_tank = true, in_column = true;
    double depth = 0;  // how far outside the tank interior, in l0 (max over the axes)
    for (int d = 0; d < Dim; ++d) {
      const double p = view.position[d][i];
      in_tank = in_tank && p > tank.lo[d] && p < tank.hi[d];
      in_column = in_column && p > column.lo[d] && p < column.hi[d];
      depth = std::max({depth, (tank.lo[d] - p) / l0, (p - tank.hi[d]) / l0});
    }
    switch (view.kind[i]) {
      case mps::ParticleKind::fluid:
        if (!in_tank || !in_column)
          ++misplaced;
        break;
      case mps::ParticleKind::wall:  // the first layer: half a spacing outside
        if (in_tank || std::abs(depth - 0.5) > 1e-9)
          ++misplaced;
        break;
      case mps::ParticleKind::dummy:
        if (in_tank || depth < 1.5 - 1e-9 || depth > layers - 0.5 + 1e-9)
          ++misplaced;
        break;
    }
    // Nothing above the open top of the tank.
    if (view.position[Dim - 1][i] > tank.hi[Dim - 1])
      ++misplaced;
  }
  CHECK(misplaced == 0);
}

TEMPLATE_TEST_CASE_SIG("wall particles with full support have number density n0", "[scene]",
                       ((int Dim), Dim), 2, 3) {
  // Seed section 4: the dummy layers behind the wall make the number density eq. (4) of the wall
  // layer equal n0, so that the wall is not taken for free surface. Floor particles under the
  // water column, and back-wall particles beside it, away from its edges, see a full lattice.
  mps::DamBreakParameters parameters;
  parameters.resolution = Dim == 2 ? 20 : 10;
  parameters.depth = Dim == 3 ? 0.146 : parameters.depth;
  const mps::Scene<Dim> scene = mps::dam_break_scene<Dim>(parameters);
  const double l0 = scene.l0;
  const auto& column = scene.fluid_blocks.at(0);
  for (const double ratio : {2.1, 3.1}) {
    INFO("re_number_density = " << ratio << " l0");
    mps::Options options;
    options.re_number_density = ratio;
    const double re = ratio * l0;
    mps::ParticleStore<Dim> store;
    mps::build_particles(scene, options, store);
    const mps::LatticeConstants constants =
        mps::lattice_constants<Dim>(l0, re, mps::laplacian_radius(options, Dim) * l0);
    // The engine's own number-density stage, on a cell list built here.
    mps::Vec<Dim> lo = scene.tank.lo, hi = scene.tank.hi;
    for (int d = 0; d < Dim; ++d) {
      lo[d] -= 5 * l0;
      hi[d] += 5 * l0;
    }
    mps::CellList<Dim> cells;
    cells.build(positions_of(store), mps::CellGrid<Dim>::covering(lo, hi, re));
    mps::NeighborList<Dim> neighbors;
    neighbors.build(cells, positions_of(store), re, [](std::size_t) { return true; });
    mps::StepWorkspace workspace;
    const mps::StepContext<Dim> context{store,         neighbors, options, scene.fluid,
                                        scene.gravity, constants, l0,      workspace};
    mps::compute_number_density(context);

    const auto x = positions_of(store);
    const auto kind = std::as_const(store).kind();
    const auto n = std::as_const(store).number_density();
    std::size_t checked = 0, wrong = 0;
    for (std::size_t i = 0; i < store.size(); ++i) {
      if (kind[i] != mps::ParticleKind::wall)
        continue;
      // Support fully inside the column (axes other than the wall's normal) and the wall.
      auto inside_column = [&](int axis) {
        return x[axis][i] - re > column.lo[axis] && x[axis][i] + re < column.hi[axis];
      };
      bool floor = std::abs(x[Dim - 1][i] - (scene.tank.lo[Dim - 1] - 0.5 * l0)) < 1e-9;
      bool back_wall = std::abs(x[0][i] - (scene.tank.lo[0] - 0.5 * l0)) < 1e-9;
      for (int d = 0; d < Dim; ++d) {
        if (d != Dim - 1)
          floor = floor && inside_column(d);
        if (d != 0)
          back_wall = back_wall && inside_column(d);
      }
      if (!floor && !back_wall)
        continue;
      ++checked;
      if (std::abs(n[i] - constants.n0_number_density) > 1e-12 * constants.n0_number_density)
        ++wrong;
      // The same with the operator called directly.
      const double direct =
          mps::number_density_at<Dim>(cells, x, i, re, [](std::uint32_t) { return true; });
      CHECK(direct == Approx(constants.n0_number_density).epsilon(1e-12));
    }
    CHECK(wrong == 0);
    CHECK(checked > 10);
    // Contrast: a floor particle with no fluid above it (the dry middle of the floor, x = 2L)
    // misses the upper half of its neighbours.
    std::size_t dry = 0;
    for (std::size_t i = 0; i < store.size(); ++i) {
      if (kind[i] != mps::ParticleKind::wall)
        continue;
      if (std::abs(x[Dim - 1][i] + 0.5 * l0) > 1e-9 ||
          std::abs(x[0][i] - 2 * column.hi[0]) > 0.5 * l0)
        continue;
      if (Dim == 3 && (x[1][i] < re || x[1][i] > scene.tank.hi[1] - re))
        continue;  // away from side walls
      ++dry;
      CHECK(n[i] < 0.8 * constants.n0_number_density);
    }
    CHECK(dry > 0);
  }
}

TEST_CASE("a floor particle under a filled 3D tank has number density n0", "[scene]") {
  // A tank filled to 60% of its height: floor particles away from the side walls have fluid
  // above and the dummy layers below them.
  mps::Scene<3> scene;
  scene.l0 = 0.01;
  scene.gravity = {0, 0, -9.81};
  scene.tank.hi = {0.1, 0.1, 0.1};
  mps::Box<3> block;
  block.hi = {0.1, 0.1, 0.06};
  scene.fluid_blocks.push_back(block);
  for (const double ratio : {2.1, 3.1}) {
    mps::Options options;
    options.re_number_density = ratio;
    const double re = ratio * scene.l0;
    mps::ParticleStore<3> store;
    mps::build_particles(scene, options, store);
    const auto x = positions_of(store);
    mps::CellList<3> cells;
    cells.build(x, mps::CellGrid<3>::covering({-0.05, -0.05, -0.05}, {0.15, 0.15, 0.15}, re));
    const double n0 = mps::lattice_number_density<3>(scene.l0, re);
    std::size_t checked = 0;
    for (std::size_t i = 0; i < store.size(); ++i) {
      if (store.kind()[i] != mps::ParticleKind::wall)
        continue;
      if (std::abs(x[2][i] + 0.5 * scene.l0) > 1e-9)
        continue;  // floor layer only
      if (x[0][i] < re || x[0][i] > 0.1 - re || x[1][i] < re || x[1][i] > 0.1 - re)
        continue;
      ++checked;
      CHECK(mps::number_density_at<3>(cells, x, i, re, [](std::uint32_t) { return true; }) ==
            Approx(n0).epsilon(1e-12));
    }
    CHECK(checked > 0);
  }
}

TEMPLATE_TEST_CASE_SIG("Simulation::constants() are the lattice constants", "[scene]",
                       ((int Dim), Dim), 2, 3) {
  mps::DamBreakParameters parameters;
  parameters.resolution = 6;
  const auto scene = mps::dam_break_scene<Dim>(parameters);
  mps::Options options;
  options.re_number_density = 2.1;
  options.re_laplacian = 4.0;
  const mps::Simulation<Dim> simulation(scene, options);
  const auto expected = mps::lattice_constants<Dim>(scene.l0, 2.1 * scene.l0, 4.0 * scene.l0);
  CHECK(simulation.constants().n0_number_density ==
        Approx(expected.n0_number_density).epsilon(1e-14));
  CHECK(simulation.constants().n0_laplacian == Approx(expected.n0_laplacian).epsilon(1e-14));
  CHECK(simulation.constants().lambda == Approx(expected.lambda).epsilon(1e-14));
  CHECK(simulation.constants().n0_number_density < simulation.constants().n0_laplacian);
}

TEST_CASE("bad inputs throw InputError naming the field", "[scene]") {
  mps::DamBreakParameters parameters;
  parameters.resolution = 8;
  const mps::Scene<2> good = mps::dam_break_scene<2>(parameters);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  REQUIRE(rejected_field(good).empty());  // the baseline is accepted

  SECTION("l0 <= 0") {
    for (const double l0 : {0.0, -0.01, nan}) {
      auto scene = good;
      scene.l0 = l0;
      CHECK(rejected_field(scene) == "scene.l0");
    }
  }
  SECTION("NaN gravity") {
    auto scene = good;
    scene.gravity[1] = nan;
    CHECK(rejected_field(scene) == "scene.gravity[1]");
    scene = good;
    scene.gravity[0] = std::numeric_limits<double>::infinity();
    CHECK(rejected_field(scene) == "scene.gravity[0]");
  }
  SECTION("negative viscosity") {
    auto scene = good;
    scene.fluid.viscosity = -1e-6;
    CHECK(rejected_field(scene) == "scene.fluid.viscosity");
  }
  SECTION("fluid block outside the tank") {
    auto scene = good;
    scene.fluid_blocks[0].hi[0] = 5 * parameters.column_width;
    CHECK(rejected_field(scene) == "scene.fluid_blocks[0].hi[0]");
    scene = good;
    scene.fluid_blocks[0].lo[1] = -0.1;
    CHECK(rejected_field(scene) == "scene.fluid_blocks[0].lo[1]");
    scene = good;
    mps::Box<2> far;
    far.lo = {10.0, 10.0};
    far.hi = {11.0, 11.0};
    scene.fluid_blocks.push_back(far);
    CHECK(rejected_field(scene).rfind("scene.fluid_blocks[1]", 0) == 0);
  }
  SECTION("empty fluid_blocks") {
    auto scene = good;
    scene.fluid_blocks.clear();
    CHECK(rejected_field(scene) == "scene.fluid_blocks");
  }
  SECTION("fluid block holding no particle centre") {
    auto scene = good;
    scene.fluid_blocks[0].lo = {0.1 * scene.l0, 0.1 * scene.l0};
    scene.fluid_blocks[0].hi = {0.3 * scene.l0, 0.3 * scene.l0};
    CHECK(rejected_field(scene) == "scene.fluid_blocks");
  }
  SECTION("tank not a whole number of l0") {
    auto scene = good;
    scene.tank.hi[0] += 0.3 * scene.l0;
    CHECK(rejected_field(scene) == "scene.tank.hi[0]");
    scene = good;
    scene.tank.hi[1] -= 0.5 * scene.l0;
    CHECK(rejected_field(scene) == "scene.tank.hi[1]");
  }
  SECTION("beta = 1.5") {
    mps::Options options;
    options.beta = 1.5;
    CHECK(rejected_field(good, options) == "options.beta");
  }
  SECTION("re_number_density = 0.9") {
    mps::Options options;
    options.re_number_density = 0.9;
    CHECK(rejected_field(good, options) == "options.re_number_density");
  }
  SECTION("dt_max = 0") {
    mps::Options options;
    options.time_step.dt_max = 0;
    CHECK(rejected_field(good, options) == "options.time_step.dt_max");
  }
  SECTION("cfl = 2") {
    mps::Options options;
    options.time_step.cfl = 2;
    CHECK(rejected_field(good, options) == "options.time_step.cfl");
  }
  SECTION("3D scene too") {
    auto scene = mps::dam_break_scene<3>(parameters);
    scene.l0 = -1;
    CHECK(rejected_field(scene) == "scene.l0");
  }
}

TEST_CASE("dam_break_scene rejects bad parameters", "[scene]") {
  mps::DamBreakParameters parameters;
  parameters.resolution = 1;
  try {
    (void)mps::dam_break_scene<2>(parameters);
    FAIL("no InputError");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "dam_break.resolution");
  }
  parameters = {};
  parameters.column_width = -1;
  try {
    (void)mps::dam_break_scene<3>(parameters);
    FAIL("no InputError");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "dam_break.column_width");
  }
  const auto names = mps::builtin_scene_names();
  CHECK(std::find(names.begin(), names.end(), "dam_break_2d") != names.end());
  CHECK(std::find(names.begin(), names.end(), "dam_break_3d") != names.end());
}
