/// @brief Walls seen dry and free surface hold no neighbour list while they stay dry
/// (Simulation::Impl::build_neighbor_lists, docs/performance.md "No neighbour lists for dry
/// walls"); walls near fluid and every wall of a scene with moving walls keep theirs.
#include <catch2/catch.hpp>

#include <cstddef>

#include "mps/mps.hpp"
#include "simulation_impl.hpp"

namespace {

/// Whether a fluid particle lies within `radius` of particle i.
template <int Dim>
bool fluid_within(const mps::ParticleView<Dim>& view, std::size_t i, double radius) {
  for (std::size_t j = 0; j < view.size(); ++j) {
    if (view.kind[j] != mps::ParticleKind::fluid)
      continue;
    double r2 = 0;
    for (int d = 0; d < Dim; ++d)
      r2 +=
          (view.position[d][j] - view.position[d][i]) * (view.position[d][j] - view.position[d][i]);
    if (r2 < radius * radius)
      return true;
  }
  return false;
}

}  // namespace

TEST_CASE("Dry free-surface walls hold no list, wet walls and moving-wall scenes keep theirs",
          "[unit][neighbors]") {
  SECTION("3D dam break: most of the tank is dry") {
    mps::DamBreakParameters parameters;
    parameters.resolution = 8;
    const auto scene = mps::dam_break_scene<3>(parameters);
    mps::Simulation<3> simulation(scene);
    simulation.advance_to(0.1, [](const mps::StepReport&) {});
    const auto& lists = mps::SimulationAccess::neighbor_lists(simulation);
    const auto view = simulation.particles();
    const double reach =
        mps::laplacian_radius(simulation.options(), 3) * scene.l0;  // the widest stage radius
    std::size_t walls = 0, without_list = 0, wet_without_list = 0, unknown_without_list = 0;
    for (std::size_t i = 0; i < view.size(); ++i) {
      if (view.kind[i] != mps::ParticleKind::wall)
        continue;
      ++walls;
      if (!lists.neighbors(i).empty())
        continue;
      ++without_list;
      if (fluid_within<3>(view, i, reach))
        ++wet_without_list;
      if (view.condition[i] != mps::PressureCondition::free_surface || view.pressure[i] != 0)
        ++unknown_without_list;
    }
    INFO(without_list << " of " << walls << " walls hold no list");
    CHECK(without_list > walls / 2);
    CHECK(wet_without_list == 0);
    CHECK(unknown_without_list == 0);
  }
  SECTION("a piston wave maker: every wall keeps its list") {
    const auto scene = mps::uniform_slope_scene();
    REQUIRE_FALSE(scene.moving_walls.empty());
    mps::Simulation<2> simulation(scene);
    simulation.advance_to(0.05, [](const mps::StepReport&) {});
    const auto& lists = mps::SimulationAccess::neighbor_lists(simulation);
    const auto view = simulation.particles();
    std::size_t walls_without_list = 0;
    for (std::size_t i = 0; i < view.size(); ++i)
      if (view.kind[i] == mps::ParticleKind::wall && lists.neighbors(i).empty())
        ++walls_without_list;
    CHECK(walls_without_list == 0);
  }
}
