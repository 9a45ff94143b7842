/// Particle walls from triangle meshes (Scene::meshes): the seed's wall and dummy layers placed
/// on the lattice by the signed distance to the mesh. A box mesh must give the particles, and so
/// the run, of the box obstacle it bounds; a sphere read from an STL file must hold a dam break.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "geometry/mesh_distance.hpp"
#include "mps/mps.hpp"
#include "support/meshes.hpp"

namespace {

constexpr double l0 = 0.01;

mps::Scene<3> tank_scene() {
  return mps::test::mesh_test_tank();
}  // l0 = 1 cm

/// Two simulations built with the same particles in the same order run bit for bit alike.
void check_same_run(mps::Simulation<3>& a, mps::Simulation<3>& b, double end_time) {
  REQUIRE(a.counts().wall == b.counts().wall);
  REQUIRE(a.counts().dummy == b.counts().dummy);
  REQUIRE(a.counts().fluid == b.counts().fluid);
  a.advance_to(end_time);
  b.advance_to(end_time);
  REQUIRE(a.step_count() == b.step_count());
  const auto pa = a.particles(), pb = b.particles();
  REQUIRE(pa.size() == pb.size());
  for (int d = 0; d < 3; ++d) {
    CHECK(std::equal(pa.position[d].begin(), pa.position[d].end(), pb.position[d].begin()));
    CHECK(std::equal(pa.velocity[d].begin(), pa.velocity[d].end(), pb.velocity[d].begin()));
  }
  CHECK(std::equal(pa.pressure.begin(), pa.pressure.end(), pb.pressure.begin()));
}

/// The InputError a simulation of `scene` is refused with (the test fails when there is none).
mps::InputError refusal(const mps::Scene<3>& scene, const mps::Options& options = {}) {
  try {
    const mps::Simulation<3> refused(scene, options);
  } catch (const mps::InputError& error) {
    return error;
  }
  FAIL("no InputError");
  return {"", "", ""};
}

}  // namespace

TEST_CASE("A box mesh builds the particles and the run of the box obstacle it bounds",
          "[mesh][walls]") {
  const mps::Box<3> box{{0.12, 0.0, 0.0}, {0.16, 0.1, 0.05}};  // on the floor, wall to wall
  mps::Scene<3> with_box = tank_scene(), with_mesh = tank_scene();
  with_box.obstacles.push_back(box);
  with_mesh.meshes.push_back({"", mps::test::box_mesh(box.lo, box.hi)});
  // Built in the same order (tank, the box, fluid), so the runs agree bit for bit.
  mps::Simulation<3> a(with_box), b(with_mesh);
  check_same_run(a, b, 0.05);
}

TEST_CASE("A dam break meets a sphere read from an STL file and stays out of it", "[mesh][walls]") {
  // A sphere of radius 3 cm resting 1 cm above the floor, in the surge's path.
  mps::TriangleMesh sphere = mps::test::icosphere(3);
  for (auto& v : sphere.vertices)
    v = {0.12 + 0.03 * v[0], 0.05 + 0.03 * v[1], 0.04 + 0.03 * v[2]};
  const auto file = std::filesystem::temp_directory_path() / "mps_test_mesh_walls_sphere.stl";
  mps::test::write_binary_stl(sphere, file);
  mps::Scene<3> scene = tank_scene();
  scene.meshes.push_back({file.string(), mps::load_triangle_mesh(file, "scene.meshes[0]")});
  const mps::MeshDistance distance(scene.meshes[0].mesh);
  mps::Simulation<3> simulation(scene);
  // Its particles: a wall layer within one spacing of the surface and dummies below it.
  const auto start = simulation.particles();
  std::size_t walls_inside = 0, dummies_inside = 0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    const mps::Vec<3> p{start.position[0][i], start.position[1][i], start.position[2][i]};
    if (start.kind[i] == mps::ParticleKind::fluid)
      continue;
    const double depth = -distance.signed_distance(p) / l0;
    if (depth <= 0)
      continue;  // the tank's
    if (start.kind[i] == mps::ParticleKind::wall) {
      CHECK(depth <= 1.0);
      ++walls_inside;
    } else {
      CHECK(depth > 1.0);
      ++dummies_inside;
    }
  }
  CHECK(walls_inside > 100);  // about 4 pi r^2 / l0^2 = 113
  CHECK(dummies_inside > 0);
  // The surge reaches the sphere at about 0.1 s; no fluid centre gets past its wall layer.
  double deepest = -1e300;
  simulation.advance_to(0.2, [&](const mps::StepReport&) {
    const auto view = simulation.particles();
    for (std::size_t i = 0; i < view.size(); ++i) {
      if (view.kind[i] != mps::ParticleKind::fluid)
        continue;
      const mps::Vec<3> p{view.position[0][i], view.position[1][i], view.position[2][i]};
      deepest = std::max(deepest, -distance.signed_distance(p) / l0);
    }
  });
  INFO("deepest fluid centre below the sphere's surface: " << deepest << " l0");
  CHECK(deepest > -1.0);  // the water did reach the sphere
  CHECK(deepest < 0.5);
}

TEST_CASE("Triangle meshes are refused in 2D scenes and when inside-out", "[mesh][walls]") {
  mps::Scene<2> flat;
  flat.l0 = l0;
  flat.tank.hi = {0.2, 0.1};
  flat.fluid_blocks.push_back(mps::Box<2>{{0.0, 0.0}, {0.05, 0.05}});
  flat.meshes.push_back({"", mps::test::box_mesh({0.1, 0.0, 0.0}, {0.15, 0.05, 0.05})});
  CHECK_THROWS_WITH(mps::Simulation<2>(flat), Catch::Contains("3D scenes only"));

  mps::Scene<3> scene = tank_scene();
  mps::TriangleMesh inside_out = mps::test::box_mesh({0.12, 0.0, 0.0}, {0.16, 0.1, 0.05});
  for (auto& t : inside_out.triangles)
    std::swap(t[1], t[2]);
  scene.meshes.push_back({"", inside_out});
  {
    const mps::InputError error = refusal(scene);
    CHECK(error.field() == "scene.meshes[0].mesh");
    CHECK_THAT(error.what(), Catch::Contains("face inward"));
  }
}

TEST_CASE("Scene files name meshes by file, relative to the scene file", "[mesh][scene_file]") {
  const std::filesystem::path scene_path =
      std::filesystem::path(MPS_SCENES_DIR) / "dam_break_3d_pier.toml";
  const auto loaded = std::get<mps::SceneFile<3>>(mps::load_scene_file(scene_path));
  REQUIRE(loaded.scene.meshes.size() == 1);
  CHECK(loaded.scene.meshes[0].file == "meshes/pier.stl");
  CHECK(loaded.scene.meshes[0].mesh.triangles.size() == 64);  // a 16-sided prism
  const mps::Simulation<3> simulation(loaded.scene, loaded.options);
  CHECK(simulation.counts().fluid == 15 * 30 * 30);

  // Written back, the file is named as it was read.
  const std::string written = mps::write_scene_file(loaded);
  CHECK_THAT(written, Catch::Contains("[[meshes]]\nfile = \"meshes/pier.stl\""));
  // From text no file is read: the mesh stays empty and the simulation says so.
  const auto parsed = std::get<mps::SceneFile<3>>(mps::parse_scene_file(written, "pier"));
  REQUIRE(parsed.scene.meshes.size() == 1);
  CHECK(parsed.scene.meshes[0].mesh.triangles.empty());
  {
    const mps::InputError error = refusal(parsed.scene, parsed.options);
    CHECK(error.field() == "scene.meshes[0].file");
    CHECK(error.value() == "meshes/pier.stl");
  }
  // A mesh built in code names no file to write.
  mps::SceneFile<3> in_code = loaded;
  in_code.scene.meshes[0].file.clear();
  CHECK_THROWS_AS(mps::write_scene_file(in_code), mps::InputError);
  // A missing mesh file is named in the error.
  const auto dir = std::filesystem::temp_directory_path() / "mps_test_mesh_walls";
  std::filesystem::create_directories(dir);
  std::string text = written;
  text.replace(text.find("meshes/pier.stl"), std::string("meshes/pier.stl").size(), "gone.stl");
  std::ofstream(dir / "scene.toml") << text;
  try {
    mps::load_scene_file(dir / "scene.toml");
    FAIL("no InputError");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "meshes[0].file");
    CHECK(error.value() == (dir / "gone.stl").string());
  }
}

namespace {

/// A paddle moving along x at 0.2 m/s for 0.1 s, then resting.
mps::PrescribedMotion<3> paddle_motion() {
  mps::PrescribedMotion<3> motion;
  motion.time = {0.0, 0.1, 0.2};
  motion.displacement = {{0.0, 0.0, 0.0}, {0.02, 0.0, 0.0}, {0.02, 0.0, 0.0}};
  motion.velocity = {{0.2, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  return motion;
}

}  // namespace

TEST_CASE("A moving box mesh builds the particles and the run of the moving box wall",
          "[mesh][walls][moving_walls]") {
  const mps::Box<3> box{{0.12, 0.0, 0.0}, {0.14, 0.1, 0.05}};
  mps::Scene<3> with_box = tank_scene(), with_mesh = tank_scene();
  with_box.moving_walls.push_back({"paddle", box, {}, paddle_motion(), {}});
  with_mesh.moving_walls.push_back(
      {"paddle", box, {"", mps::test::box_mesh(box.lo, box.hi)}, paddle_motion(), {}});
  mps::Simulation<3> a(with_box), b(with_mesh);
  check_same_run(a, b, 0.05);
  CHECK(b.wall_displacement(0)[0] == Approx(0.01).margin(0.002));
}

TEST_CASE("A sphere mesh body moves rigidly through the water and keeps it out",
          "[mesh][walls][moving_walls]") {
  // A sphere of radius 2.5 cm in a tank full to 10 cm, pushed 2 cm along x in 0.1 s.
  constexpr double radius = 0.025;
  const mps::Vec<3> centre{0.09, 0.05, 0.05};
  mps::TriangleMesh sphere = mps::test::icosphere(3);
  for (auto& v : sphere.vertices)
    v = {centre[0] + radius * v[0], centre[1] + radius * v[1], centre[2] + radius * v[2]};
  mps::Scene<3> scene = tank_scene();
  scene.fluid_blocks = {mps::Box<3>{{0.0, 0.0, 0.0}, {0.2, 0.1, 0.1}}};
  const mps::Box<3> region{{0.06, 0.02, 0.02}, {0.12, 0.08, 0.08}};
  scene.moving_walls.push_back({"ball", region, {"", sphere}, paddle_motion(), {}});
  mps::Simulation<3> simulation(scene);
  const auto start = simulation.particles();
  std::vector<std::array<double, 3>> body_start(start.size());
  std::size_t body_particles = 0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    const double r = std::hypot(start.position[0][i] - centre[0], start.position[1][i] - centre[1],
                                start.position[2][i] - centre[2]);
    if (start.body[i] == 0) {
      ++body_particles;
      CHECK(r < radius);  // built inside the sphere
      CHECK(start.kind[i] != mps::ParticleKind::fluid);
    } else if (start.kind[i] == mps::ParticleKind::fluid) {
      CHECK(r >= radius);  // the fluid block is carved by the body
    }
  }
  // Nearly every lattice point of its volume (4/3 pi r^3 / l0^3 = 65; the icosphere lies just
  // inside the sphere).
  CHECK(body_particles >= 52);
  std::vector<std::uint32_t> ids;
  std::vector<mps::Vec<3>> positions;
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (start.body[i] == 0) {
      ids.push_back(start.id[i]);
      positions.push_back({start.position[0][i], start.position[1][i], start.position[2][i]});
    }
  }
  // The deepest fluid centre inside the moving sphere after any step, in l0 below its surface.
  double deepest = -1e300;
  simulation.advance_to(0.1, [&](const mps::StepReport&) {
    const auto view = simulation.particles();
    const mps::Vec<3> d = simulation.wall_displacement(0);
    for (std::size_t i = 0; i < view.size(); ++i) {
      if (view.kind[i] != mps::ParticleKind::fluid)
        continue;
      const double r =
          std::hypot(view.position[0][i] - centre[0] - d[0], view.position[1][i] - centre[1] - d[1],
                     view.position[2][i] - centre[2] - d[2]);
      deepest = std::max(deepest, (radius - r) / l0);
    }
  });
  // A moving body's wall layer is overrun by part of a spacing where it pushes into the water
  // (a box body of this motion in the same flow: 0.86 l0, docs/reliability.md); no fluid centre
  // gets through the layer into the dummies, a spacing deep.
  INFO("deepest fluid centre inside the moving sphere: " << deepest << " l0");
  CHECK(deepest > -1.0);  // the water is at the sphere
  CHECK(deepest < 1.0);
  const mps::Vec<3> moved = simulation.wall_displacement(0);
  CHECK(moved[0] == Approx(0.02).margin(1e-3));
  const auto end = simulation.particles();
  std::size_t found = 0;
  for (std::size_t i = 0; i < end.size(); ++i) {
    const auto k = std::find(ids.begin(), ids.end(), end.id[i]);
    if (k != ids.end()) {  // rigid: every body particle displaced by the body's displacement
      ++found;
      for (int d = 0; d < 3; ++d)
        CHECK(end.position[d][i] ==
              Approx(positions[std::size_t(k - ids.begin())][d] + moved[d]).margin(1e-12));
    }
  }
  CHECK(found == ids.size());
}

TEST_CASE("A mesh body is built and carves the fluid only within its box",
          "[mesh][walls][moving_walls]") {
  // A box mesh reaching 3 cm past the box it is built in: the fluid there stays (nothing would
  // hold it out of a hole that does not move with the body).
  mps::Scene<3> clipped = tank_scene(), exact = tank_scene();
  clipped.fluid_blocks = exact.fluid_blocks = {mps::Box<3>{{0.0, 0.0, 0.0}, {0.2, 0.1, 0.1}}};
  const mps::Box<3> box{{0.12, 0.0, 0.0}, {0.14, 0.1, 0.05}};
  clipped.moving_walls.push_back(
      {"paddle", box, {"", mps::test::box_mesh(box.lo, {0.17, 0.1, 0.05})}, {}, {}});
  exact.moving_walls.push_back({"paddle", box, {"", mps::test::box_mesh(box.lo, box.hi)}, {}, {}});
  const mps::Simulation<3> a(clipped), b(exact);
  CHECK(a.counts().fluid == b.counts().fluid);
  CHECK(a.counts().wall + a.counts().dummy > 0);
}

TEST_CASE("Scene files name a mesh body's file, and 2D or unread mesh bodies are refused",
          "[mesh][scene_file][moving_walls]") {
  const auto dir = std::filesystem::temp_directory_path() / "mps_test_mesh_body";
  std::filesystem::create_directories(dir);
  mps::test::write_binary_stl(mps::test::box_mesh({0.12, 0.0, 0.0}, {0.14, 0.1, 0.05}),
                              dir / "paddle.stl");
  mps::SceneFile<3> file;
  file.scene = tank_scene();
  file.scene.moving_walls.push_back(
      {"paddle", {{0.12, 0.0, 0.0}, {0.14, 0.1, 0.05}}, {"paddle.stl", {}}, paddle_motion(), {}});
  const std::string text = mps::write_scene_file(file);
  CHECK_THAT(text, Catch::Contains("mesh = \"paddle.stl\""));
  std::ofstream(dir / "scene.toml") << text;
  const auto loaded = std::get<mps::SceneFile<3>>(mps::load_scene_file(dir / "scene.toml"));
  REQUIRE(loaded.scene.moving_walls.size() == 1);
  CHECK(loaded.scene.moving_walls[0].mesh.mesh.triangles.size() == 12);
  const mps::Simulation<3> simulation(loaded.scene, loaded.options);
  CHECK(simulation.moving_wall_count() == 1);

  // Parsed from text, the mesh is not read: the simulation names the field.
  const auto parsed = std::get<mps::SceneFile<3>>(mps::parse_scene_file(text, "scene"));
  {
    const mps::InputError error = refusal(parsed.scene, parsed.options);
    CHECK(error.field() == "scene.moving_walls[0].mesh");
    CHECK(error.value() == "paddle.stl");
  }
  // A 2D scene has no mesh bodies.
  mps::Scene<2> flat = mps::dam_break_scene<2>();
  flat.moving_walls.push_back({"paddle",
                               {{0.3, 0.0}, {0.32, 0.1}},
                               {"", mps::test::box_mesh({0.3, 0.0, 0.0}, {0.32, 0.1, 0.1})},
                               {},
                               {}});
  CHECK_THROWS_WITH(mps::Simulation<2>(flat), Catch::Contains("3D scenes only"));
}

TEST_CASE("Solids that overlap on the lattice are refused, naming both and the point",
          "[mesh][walls][scene]") {
  // Two particles on one lattice point would sit at distance zero; solids that only touch are
  // fine (a box on another, a mesh beside a box).
  mps::Scene<3> scene = tank_scene();
  scene.obstacles.push_back({{0.10, 0.0, 0.0}, {0.14, 0.1, 0.04}});
  scene.obstacles.push_back({{0.10, 0.0, 0.04}, {0.14, 0.1, 0.06}});  // stacked on the first
  scene.meshes.push_back({"", mps::test::box_mesh({0.14, 0.0, 0.0}, {0.16, 0.1, 0.05})});
  CHECK_NOTHROW(mps::Simulation<3>(scene));

  mps::Scene<3> boxes = scene;
  boxes.obstacles[1].lo[2] = 0.03;  // now one layer inside the first
  {
    const mps::InputError error = refusal(boxes);
    CHECK(error.field() == "scene.obstacles[1]");
    CHECK_THAT(error.value(), Catch::StartsWith("overlaps scene.obstacles[0] at ("));
  }
  mps::Scene<3> mesh = scene;
  mesh.meshes[0].mesh = mps::test::box_mesh({0.13, 0.0, 0.0}, {0.16, 0.1, 0.05});
  {
    const mps::InputError error = refusal(mesh);
    CHECK(error.field() == "scene.meshes[0]");
    CHECK_THAT(error.value(), Catch::StartsWith("overlaps scene.obstacles[0] at ("));
  }
  mps::Scene<3> body = scene;
  body.moving_walls.push_back({"paddle", {{0.12, 0.0, 0.06}, {0.14, 0.1, 0.08}}, {}, {}, {}});
  body.meshes.clear();
  CHECK_NOTHROW(mps::Simulation<3>(body));
  body.moving_walls[0].box.lo[2] = 0.05;  // one layer into the stacked box
  CHECK_THROWS_WITH(mps::Simulation<3>(body), Catch::Contains("overlaps scene.obstacles[1]"));
}
