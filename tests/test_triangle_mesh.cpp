/// Triangle meshes (mps/triangle_mesh.hpp) and the exact signed distance to them
/// (geometry/mesh_distance.hpp), against analytic answers: a box (exact), a thin plate (the sign
/// a hundredth of its size from either face), a sphere (within the tessellation's sagitta);
/// the same box read from ASCII STL, binary STL and OBJ; and the meshes that are refused.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "geometry/mesh_distance.hpp"
#include "mps/error.hpp"
#include "mps/triangle_mesh.hpp"
#include "support/meshes.hpp"

namespace {

using mps::TriangleMesh;
using mps::Vec;
using mps::test::box_mesh;
using mps::test::icosphere;

/// The exact signed distance to the box [lo, hi].
double box_distance(const Vec<3>& p, const Vec<3>& lo, const Vec<3>& hi) {
  double outside2 = 0, inside = -1e300;
  for (int d = 0; d < 3; ++d) {
    const double q = std::max(lo[d] - p[d], p[d] - hi[d]);
    outside2 += q > 0 ? q * q : 0;
    inside = std::max(inside, q);
  }
  return outside2 > 0 ? std::sqrt(outside2) : inside;
}

std::filesystem::path scratch_dir() {
  const auto dir = std::filesystem::temp_directory_path() / "mps_test_triangle_mesh";
  std::filesystem::create_directories(dir);
  return dir;
}

void write_ascii_stl(const TriangleMesh& mesh, const std::filesystem::path& file) {
  std::ofstream out(file);
  out.precision(17);
  out << "solid box\n";
  for (const auto& t : mesh.triangles) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (auto v : t)
      out << "   vertex " << mesh.vertices[v][0] << " " << mesh.vertices[v][1] << " "
          << mesh.vertices[v][2] << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid box\n";
}

void write_obj(const TriangleMesh& mesh, const std::filesystem::path& file) {
  std::ofstream out(file);
  out.precision(17);
  for (const auto& v : mesh.vertices)
    out << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const auto& t : mesh.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

/// The InputError check_triangle_mesh throws for `mesh`, as text ("" if none).
std::string refusal(TriangleMesh mesh) {
  try {
    mps::check_triangle_mesh(mesh, "obstacle.mesh");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "obstacle.mesh");
    return error.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Signed distance to a box mesh is the box's exact distance", "[mesh]") {
  const Vec<3> lo{0.0, 0.0, 0.0}, hi{1.0, 0.5, 0.25};
  TriangleMesh mesh = box_mesh(lo, hi);
  mps::check_triangle_mesh(mesh, "box");
  CHECK_FALSE(mesh.reversed);
  const mps::MeshDistance distance(mesh);
  // Points inside, outside near faces, edges and corners, and far away.
  for (int i = -3; i <= 13; ++i) {
    for (int j = -3; j <= 8; ++j) {
      for (int k = -3; k <= 5; ++k) {
        const Vec<3> p{0.1 * i + 0.013, 0.07 * j + 0.011, 0.06 * k + 0.007};
        INFO("p = " << p[0] << ", " << p[1] << ", " << p[2]);
        REQUIRE(distance.signed_distance(p) == Approx(box_distance(p, lo, hi)).margin(1e-12));
      }
    }
  }
}

TEST_CASE("Signed distance tells the two sides of a thin plate apart", "[mesh]") {
  // A plate 1 m square and 1 cm thick: points 1 mm inside and 1 mm outside either face.
  const Vec<3> lo{0.0, 0.0, 0.0}, hi{1.0, 1.0, 0.01};
  TriangleMesh mesh = box_mesh(lo, hi);
  mps::check_triangle_mesh(mesh, "plate");
  const mps::MeshDistance distance(mesh);
  for (double x : {0.001, 0.3, 0.5, 0.999}) {
    for (double z : {-0.001, 0.001, 0.009, 0.011}) {
      const Vec<3> p{x, 0.37, z};
      INFO("x = " << x << ", z = " << z);
      CHECK(distance.signed_distance(p) == Approx(box_distance(p, lo, hi)).margin(1e-12));
    }
  }
}

TEST_CASE("Signed distance to an icosphere is the sphere's within the sagitta", "[mesh]") {
  TriangleMesh mesh = icosphere(3);  // 1,280 triangles
  mps::check_triangle_mesh(mesh, "sphere");
  const mps::MeshDistance distance(mesh);
  // The mesh lies between the sphere and the sphere shrunk by the sagitta: the smallest
  // distance of a triangle's plane from the centre.
  double inner = 1;
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices[t[0]];
    const Vec<3> u{mesh.vertices[t[1]][0] - a[0], mesh.vertices[t[1]][1] - a[1],
                   mesh.vertices[t[1]][2] - a[2]};
    const Vec<3> w{mesh.vertices[t[2]][0] - a[0], mesh.vertices[t[2]][1] - a[1],
                   mesh.vertices[t[2]][2] - a[2]};
    const Vec<3> n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    inner = std::min(inner, (a[0] * n[0] + a[1] * n[1] + a[2] * n[2]) / length);
  }
  const double sagitta = 1 - inner;
  CHECK(sagitta < 0.01);
  for (int k = 0; k < 200; ++k) {
    // Points on a spiral at radii 0.3 to 1.7.
    const double radius = 0.3 + 1.4 * k / 199.0, z = -1 + 2 * (k + 0.5) / 200.0;
    const double phi = 2.399963 * k, ring = std::sqrt(1 - z * z);
    const Vec<3> p{radius * ring * std::cos(phi), radius * ring * std::sin(phi), radius * z};
    const double exact = radius - 1;
    INFO("radius = " << radius);
    CHECK(distance.signed_distance(p) >= exact - 1e-12);
    CHECK(distance.signed_distance(p) <= exact + sagitta + 1e-12);
  }
}

TEST_CASE("A box read from ASCII STL, binary STL and OBJ gives the same solid", "[mesh]") {
  const Vec<3> lo{0.0, 0.0, 0.0}, hi{0.5, 0.25, 0.125};  // exact in float too
  const TriangleMesh box = box_mesh(lo, hi);
  const auto dir = scratch_dir();
  write_ascii_stl(box, dir / "box_ascii.stl");
  mps::test::write_binary_stl(box, dir / "box_binary.stl");
  write_obj(box, dir / "box.obj");
  for (const char* name : {"box_ascii.stl", "box_binary.stl", "box.obj"}) {
    INFO(name);
    const TriangleMesh read = mps::load_triangle_mesh(dir / name, "obstacle.mesh");
    CHECK(read.vertices.size() == 8);  // corners shared between facets are merged
    CHECK(read.triangles.size() == 12);
    CHECK_FALSE(read.reversed);
    const mps::MeshDistance distance(read);
    for (const Vec<3>& p :
         {Vec<3>{0.25, 0.125, 0.0625}, Vec<3>{0.6, 0.3, 0.2}, Vec<3>{-0.1, 0.1, 0.1}}) {
      CHECK(distance.signed_distance(p) == Approx(box_distance(p, lo, hi)).margin(1e-7));
    }
  }
}

TEST_CASE("Meshes that bound no solid are refused with what is wrong", "[mesh]") {
  const TriangleMesh box = box_mesh({0, 0, 0}, {1, 1, 1});
  TriangleMesh open = box;
  open.triangles.pop_back();
  CHECK_THAT(refusal(open), Catch::Contains("open surface"));

  TriangleMesh fin = box;  // a third triangle on the edge from corner 0 to corner 1
  fin.vertices.push_back({0.5, -1.0, -1.0});
  fin.triangles.push_back({0, 1, 8});
  fin.triangles.push_back({1, 0, 8});
  CHECK_THAT(refusal(fin), Catch::Contains("non-manifold"));

  TriangleMesh flipped_one = box;
  std::swap(flipped_one.triangles[3][1], flipped_one.triangles[3][2]);
  CHECK_THAT(refusal(flipped_one), Catch::Contains("opposite orientation"));

  TriangleMesh degenerate = box;
  degenerate.triangles[0] = {0, 0, 3};
  CHECK_THAT(refusal(degenerate), Catch::Contains("degenerate"));

  TriangleMesh sliver = box;  // a corner moved onto the line through two others
  sliver.vertices[3] = {0.5, 0.0, 0.0};
  CHECK_THAT(refusal(sliver), Catch::Contains("degenerate"));

  TriangleMesh out_of_range = box;
  out_of_range.triangles[5][2] = 99;
  CHECK_THAT(refusal(out_of_range), Catch::Contains("out of range"));

  TriangleMesh non_finite = box;
  non_finite.vertices[2][1] = std::nan("");
  CHECK_THAT(refusal(non_finite), Catch::Contains("non-finite"));

  CHECK_THAT(refusal(TriangleMesh{}), Catch::Contains("needs triangles"));
}

TEST_CASE("An inside-out mesh is turned outward", "[mesh]") {
  TriangleMesh inside_out = box_mesh({0, 0, 0}, {1, 1, 1});
  for (auto& t : inside_out.triangles)
    std::swap(t[1], t[2]);
  mps::check_triangle_mesh(inside_out, "box");
  CHECK(inside_out.reversed);
  const mps::MeshDistance distance(inside_out);
  CHECK(distance.signed_distance({0.5, 0.5, 0.5}) == Approx(-0.5));
  CHECK(distance.signed_distance({1.5, 0.5, 0.5}) == Approx(0.5));
}

TEST_CASE("Unreadable mesh files are refused with the path", "[mesh]") {
  const auto dir = scratch_dir();
  const auto missing = dir / "no_such_mesh.stl";
  std::filesystem::remove(missing);
  try {
    mps::load_triangle_mesh(missing, "obstacle.mesh");
    FAIL("no InputError");
  } catch (const mps::InputError& error) {
    CHECK(error.field() == "obstacle.mesh");
    CHECK(error.value() == missing.string());
  }
  const auto garbage = dir / "garbage.obj";
  std::ofstream(garbage) << "this is not a mesh\n";
  CHECK_THROWS_AS(mps::load_triangle_mesh(garbage, "obstacle.mesh"), mps::InputError);
  // An open surface in a file: named with the file.
  TriangleMesh open = box_mesh({0, 0, 0}, {1, 1, 1});
  open.triangles.pop_back();
  write_obj(open, dir / "open.obj");
  try {
    mps::load_triangle_mesh(dir / "open.obj", "obstacle.mesh");
    FAIL("no InputError");
  } catch (const mps::InputError& error) {
    CHECK_THAT(error.field(), Catch::Contains("open.obj"));
    CHECK_THAT(error.what(), Catch::Contains("open surface"));
  }
}
