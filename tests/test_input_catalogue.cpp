/// @brief The catalogue of bad inputs: each one is refused at the API boundary
/// (the Simulation constructor, the writers) with an InputError that names the field and the
/// value; the process never aborts.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "mps/checkpoint.hpp"
#include "mps/mps.hpp"
#include "scene/memory_estimate.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

mps::Scene<2> coarse_dam_break() {
  mps::DamBreakParameters parameters;
  parameters.resolution = 8;
  return mps::dam_break_scene<2>(parameters);
}

/// One bad input: what it sets, and the field the error must name.
struct BadInput {
  std::string field;
  double value;
  std::function<void(mps::Scene<2>&, mps::Options&, double)> set;
};

/// The InputError the Simulation constructor throws for the scene and options ("" if none).
struct Refusal {
  bool thrown = false;
  std::string field, value, message;
};
Refusal refusal(const mps::Scene<2>& scene, const mps::Options& options) {
  try {
    const mps::Simulation<2> simulation(scene, options);
  } catch (const mps::InputError& error) {
    return {true, error.field(), error.value(), error.what()};
  }
  return {};
}

/// The value in the error is the value that was set (both NaN, or equal).
bool names_value(const std::string& text, double value) {
  double parsed = 0;
  try {
    parsed = std::stod(text);
  } catch (const std::exception&) {
    return false;
  }
  return std::isnan(value) ? std::isnan(parsed) : parsed == value;
}

using Set = std::function<void(mps::Scene<2>&, mps::Options&, double)>;

/// Every numeric input with a value it must refuse.
std::vector<BadInput> catalogue() {
  std::vector<BadInput> cases;
  const auto add = [&](std::string field, std::vector<double> values, Set set) {
    for (const double v : values)
      cases.push_back({field, v, set});
  };
  // Scene.
  add("scene.l0", {0.0, -0.01, nan, inf}, [](auto& s, auto&, double v) { s.l0 = v; });
  add("scene.fluid.density", {0.0, -1000.0, nan, inf},
      [](auto& s, auto&, double v) { s.fluid.density = v; });
  add("scene.fluid.viscosity", {-1e-6, nan, inf},
      [](auto& s, auto&, double v) { s.fluid.viscosity = v; });
  add("scene.gravity[0]", {nan, inf}, [](auto& s, auto&, double v) { s.gravity[0] = v; });
  add("scene.gravity[1]", {nan, -inf}, [](auto& s, auto&, double v) { s.gravity[1] = v; });
  add("scene.end_time", {-1.0, nan, inf}, [](auto& s, auto&, double v) { s.end_time = v; });
  add("scene.tank.lo[0]", {nan, -inf}, [](auto& s, auto&, double v) { s.tank.lo[0] = v; });
  add("scene.tank.hi[1]", {nan, inf}, [](auto& s, auto&, double v) { s.tank.hi[1] = v; });
  add("scene.fluid_blocks[0].lo[1]", {nan},
      [](auto& s, auto&, double v) { s.fluid_blocks[0].lo[1] = v; });
  add("scene.fluid_blocks[0].hi[0]", {inf},
      [](auto& s, auto&, double v) { s.fluid_blocks[0].hi[0] = v; });
  // Options: effective radii must exceed l0.
  add("options.re_number_density", {1.0, 0.5, -2.1, nan, inf},
      [](auto&, auto& o, double v) { o.re_number_density = v; });
  add("options.re_laplacian", {1.0, 0.5, -3.1, nan, inf},  // 0 is automatic
      [](auto&, auto& o, double v) { o.re_laplacian = v; });
  add("options.beta", {0.0, 1.0, -0.5, 1.5, nan, inf},
      [](auto&, auto& o, double v) { o.beta = v; });
  add("options.relaxation", {0.0, 1.5, nan}, [](auto&, auto& o, double v) { o.relaxation = v; });
  add("options.compressibility", {-1e-9, nan, inf},
      [](auto&, auto& o, double v) { o.compressibility = v; });
  add("options.collision_distance", {-0.1, 1.0, nan},
      [](auto&, auto& o, double v) { o.collision_distance = v; });
  add("options.restitution", {-0.1, 1.5, nan}, [](auto&, auto& o, double v) { o.restitution = v; });
  add("options.neighbor_skin", {-0.1, nan, inf},
      [](auto&, auto& o, double v) { o.neighbor_skin = v; });
  add("options.resort_interval", {-1.0},
      [](auto&, auto& o, double v) { o.resort_interval = int(v); });
  add("options.threads", {-2.0}, [](auto&, auto& o, double v) { o.threads = int(v); });
  add("options.solver.tolerance", {0.0, 1.0, -1e-8, nan},
      [](auto&, auto& o, double v) { o.solver.tolerance = v; });
  add("options.solver.max_iterations", {0.0, -5.0},
      [](auto&, auto& o, double v) { o.solver.max_iterations = int(v); });
  add("options.solver.preconditioner_blocks", {-1.0, 5000.0},
      [](auto&, auto& o, double v) { o.solver.preconditioner_blocks = int(v); });
  // dt <= 0; CFL outside [0, 1] (0 is documented: CFL control off, fixed dt = dt_max).
  add("options.time_step.dt_max", {0.0, -1e-3, nan, inf},
      [](auto&, auto& o, double v) { o.time_step.dt_max = v; });
  add("options.time_step.cfl", {-0.1, 1.5, nan, inf},
      [](auto&, auto& o, double v) { o.time_step.cfl = v; });
  add("options.time_step.viscous_number", {0.0, -0.2, nan},
      [](auto&, auto& o, double v) { o.time_step.viscous_number = v; });
  add("options.guard.max_retries", {-1.0},
      [](auto&, auto& o, double v) { o.guard.max_retries = int(v); });
  add("options.guard.max_courant", {0.0, -1.0, nan},
      [](auto&, auto& o, double v) { o.guard.max_courant = v; });
  return cases;
}

}  // namespace

TEST_CASE("input catalogue: every bad number is refused naming its field and value",
          "[unit][input]") {
  const auto good = coarse_dam_break();
  REQUIRE_FALSE(refusal(good, {}).thrown);  // the baseline is accepted
  for (const BadInput& bad : catalogue()) {
    auto scene = good;
    mps::Options options;
    bad.set(scene, options, bad.value);
    INFO(bad.field << " = " << bad.value);
    const Refusal r = refusal(scene, options);
    REQUIRE(r.thrown);
    CHECK(r.field == bad.field);
    CHECK(names_value(r.value, bad.value));
    CHECK(r.message.find(bad.field) != std::string::npos);  // what() repeats field and value
  }
}

TEST_CASE("input catalogue: the edges that are allowed are accepted", "[unit][input]") {
  const auto good = coarse_dam_break();
  mps::Options options;
  options.time_step.cfl = 1.0;  // CFL in (0, 1]
  CHECK_FALSE(refusal(good, options).thrown);
  options.time_step.cfl = 0.0;  // documented: CFL control off, fixed dt = dt_max
  CHECK_FALSE(refusal(good, options).thrown);
  options = {};
  options.beta = 0.5;
  options.re_number_density = 1.01;
  CHECK_FALSE(refusal(good, options).thrown);
  auto scene = good;
  scene.fluid.viscosity = 0;  // inviscid is allowed
  CHECK_FALSE(refusal(scene, {}).thrown);
}

TEST_CASE("input catalogue: fluid outside the tank, overlapping a wall, or empty",
          "[unit][input]") {
  const auto good = coarse_dam_break();
  SECTION("a fluid block reaching into the tank's side wall") {
    auto scene = good;
    scene.fluid_blocks[0].lo[0] = scene.tank.lo[0] - scene.l0;
    const Refusal r = refusal(scene, {});
    CHECK(r.field == "scene.fluid_blocks[0].lo[0]");
    CHECK(names_value(r.value, scene.fluid_blocks[0].lo[0]));
    CHECK(r.message.find("outside the tank") != std::string::npos);
  }
  SECTION("a fluid block overlapping an obstacle") {
    auto scene = good;
    mps::Box<2> obstacle;
    obstacle.lo = {scene.tank.lo[0] + 2 * scene.l0, scene.tank.lo[1]};
    obstacle.hi = {scene.tank.lo[0] + 4 * scene.l0, scene.tank.lo[1] + 2 * scene.l0};
    scene.obstacles.push_back(obstacle);  // inside the water column
    const Refusal r = refusal(scene, {});
    CHECK(r.field == "scene.obstacles[0]");
    CHECK(r.value.find("overlaps a fluid block") != std::string::npos);
  }
  SECTION("no fluid block, or one with no particle in it") {
    auto scene = good;
    scene.fluid_blocks.clear();
    Refusal r = refusal(scene, {});
    CHECK(r.field == "scene.fluid_blocks");
    CHECK(r.value == "[]");
    scene = good;
    scene.fluid_blocks[0].hi = {scene.fluid_blocks[0].lo[0] + 0.2 * scene.l0,
                                scene.fluid_blocks[0].lo[1] + 0.2 * scene.l0};
    r = refusal(scene, {});
    CHECK(r.field == "scene.fluid_blocks");
    CHECK(r.message.find("no fluid particle") != std::string::npos);
  }
  SECTION("an inverted box") {
    auto scene = good;
    std::swap(scene.fluid_blocks[0].lo[1], scene.fluid_blocks[0].hi[1]);
    const Refusal r = refusal(scene, {});
    CHECK(r.field == "scene.fluid_blocks[0].hi[1]");
    CHECK(names_value(r.value, scene.fluid_blocks[0].hi[1]));
  }
}

TEST_CASE("input catalogue: a scene over the memory budget is refused before allocation",
          "[unit][input][memory]") {
  SECTION("the lattice count is the particle count the builder makes") {
    for (const double resolution : {8.0, 20.0}) {
      mps::DamBreakParameters parameters;
      parameters.resolution = resolution;
      const auto scene2 = mps::dam_break_scene<2>(parameters);
      const mps::Simulation<2> two(scene2);
      CHECK(mps::estimate_memory(scene2, {}).particles == double(two.particles().kind.size()));
      parameters.resolution = resolution / 2;
      const auto scene3 = mps::dam_break_scene<3>(parameters);
      const mps::Simulation<3> three(scene3);
      CHECK(mps::estimate_memory(scene3, {}).particles == double(three.particles().kind.size()));
    }
    mps::HydrostaticParameters hydrostatic;
    hydrostatic.resolution = 10;
    const auto tank = mps::hydrostatic_scene<2>(hydrostatic);
    const mps::Simulation<2> simulation(tank);
    CHECK(mps::estimate_memory(tank, {}).particles == double(simulation.particles().kind.size()));
    // Distance-field walls build fluid particles only, and the estimate counts only those.
    mps::Options distance;
    distance.scheme.wall_model = mps::WallModel::distance_field;
    const mps::Simulation<2> fluid_only(tank, distance);
    CHECK(mps::estimate_memory(tank, distance).particles ==
          double(fluid_only.particles().kind.size()));
  }
  SECTION("per particle: at least the columns twice (state and the guard's saved copy)") {
    const auto scene = coarse_dam_break();
    // docs/design.md: the columns hold 54 bytes per particle in 2D; the neighbour list alone
    // adds about 37 pairs x 4 bytes.
    CHECK(mps::estimate_memory(scene, {}).bytes_per_particle > 2 * 54 + 37 * 4);
  }
  SECTION("a scene of 2 10^12 particles is refused at once, with the estimate") {
    auto scene = coarse_dam_break();
    scene.l0 = scene.tank.hi[0] / 4e6;  // a 4e6 x 3e6 lattice, 2e12 points in the column
    const auto started = std::chrono::steady_clock::now();
    const Refusal r = refusal(scene, {});
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    CHECK(r.field == "options.memory_budget_bytes");
    CHECK(r.value == std::to_string(mps::Options{}.memory_budget_bytes));
    CHECK(r.message.find("GiB") != std::string::npos);
    CHECK(r.message.find("particles") != std::string::npos);
    // Refused from the lattice count, not after building particles: building 2 10^12 of them
    // would take hours and petabytes.
    CHECK(seconds < 1.0);
  }
  SECTION("a small budget refuses a scene that fits the default") {
    const auto scene = coarse_dam_break();
    mps::Options options;
    const double needed = mps::estimate_memory(scene, options).bytes();
    options.memory_budget_bytes = std::size_t(needed) + 1;
    CHECK_FALSE(refusal(scene, options).thrown);
    options.memory_budget_bytes = std::size_t(needed / 2);
    const Refusal r = refusal(scene, options);
    CHECK(r.field == "options.memory_budget_bytes");
    CHECK(r.value == std::to_string(options.memory_budget_bytes));
  }
}

TEST_CASE("input catalogue: an output folder that cannot be written is refused naming it",
          "[unit][input]") {
  const fs::path dir =
      fs::temp_directory_path() /
      ("mps_catalogue_" + std::to_string(::getpid()) + "_" +
       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  fs::create_directories(dir);
  const fs::path regular = dir / "a_file";
  std::ofstream(regular) << "not a folder";
  const fs::path below_a_file = regular / "out";
  try {
    mps::VtkSeriesWriter writer(below_a_file, "run");
    FAIL("VtkSeriesWriter accepted a folder below a regular file");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "output directory");
    CHECK(error.value() == below_a_file.string());
  }
  try {
    mps::AsyncFrameWriter<2> writer(below_a_file, "run");
    FAIL("AsyncFrameWriter accepted a folder below a regular file");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "output directory");
  }
  const mps::Simulation<2> simulation(coarse_dam_break());
  try {
    mps::write_checkpoint(simulation, below_a_file / "state.mpsckpt");
    FAIL("write_checkpoint accepted a folder below a regular file");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "checkpoint file");
    CHECK(error.value() == (below_a_file / "state.mpsckpt").string());
  }
  // A folder without write permission: root writes anyway, so this part needs another user.
  if (::geteuid() != 0) {
    const fs::path read_only = dir / "read_only";
    fs::create_directories(read_only);
    fs::permissions(read_only, fs::perms::owner_read | fs::perms::owner_exec);
    CHECK_THROWS_AS(mps::write_checkpoint(simulation, read_only / "state.mpsckpt"),
                    mps::InputError);
    fs::permissions(read_only, fs::perms::owner_all);
  } else {
    WARN("running as root: the read-only-folder case is not exercised (root may write there)");
  }
  std::error_code ignored;
  fs::remove_all(dir, ignored);
}
