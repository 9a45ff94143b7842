/// @brief mps_distance_bench: the exact signed distance of the engine (geometry/mesh_distance.hpp,
/// a bounding-volume hierarchy over the triangles) against OpenVDB's level set of the same mesh
/// (tools::meshToSignedDistanceField, sampled trilinearly, the normal from the sampled gradient
/// of the level set), on the queries the distance-field walls make: points within the wall
/// model's reach of the surface. Prints one table row per mesh and method: build time, memory,
/// time per query (distance and normal), and the errors against the exact distance to the mesh
/// (the hierarchy's answer, itself checked against analytic shapes in test_triangle_mesh.cpp):
/// RMS and largest distance error in units of l0, the 99th percentile of the normal's angle to
/// the distance's gradient in degrees, and the share of queries whose inside/outside sign is
/// wrong. The hierarchy's own row scores its pseudo-normal the same way.
///
///   mps_distance_bench [--l0 L] [--queries N] [--voxels-per-l0 K[,K...]]
#include <openvdb/openvdb.h>
#include <openvdb/tools/GridOperators.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "geometry/mesh_distance.hpp"
#include "mps/triangle_mesh.hpp"
#include "support/meshes.hpp"

namespace {

using mps::MeshDistance;
using mps::TriangleMesh;
using mps::Vec;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double norm(const Vec<3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

struct Case {
  std::string name;
  TriangleMesh mesh;
};

/// The meshes of the comparison, sized for l0: a box obstacle, a sphere of 64 l0 radius
/// tessellated finely (20,480 triangles), and a plate thinner than l0 (a baffle).
std::vector<Case> cases(double l0) {
  std::vector<Case> out;
  out.push_back(
      {"box 40 x 20 x 12 l0", mps::test::box_mesh({0, 0, 0}, {40 * l0, 20 * l0, 12 * l0})});
  TriangleMesh sphere = mps::test::icosphere(5);
  for (auto& v : sphere.vertices)
    for (double& c : v)
      c *= 16 * l0;
  out.push_back({"sphere r 16 l0", sphere});
  out.push_back(
      {"plate 40 x 40 x 0.4 l0", mps::test::box_mesh({0, 0, 0}, {40 * l0, 40 * l0, 0.4 * l0})});
  for (auto& c : out)
    mps::check_triangle_mesh(c.mesh, c.name);
  return out;
}

/// Query points: uniform in the mesh's box grown by `reach`, kept where the exact distance is
/// within reach (where the distance-field walls ask).
std::vector<Vec<3>> queries(const MeshDistance& exact, double reach, std::size_t count) {
  std::mt19937_64 random(42);
  std::vector<Vec<3>> points;
  std::uniform_real_distribution<double> unit(0, 1);
  while (points.size() < count) {
    Vec<3> p;
    for (int d = 0; d < 3; ++d)
      p[d] = exact.lo()[d] - reach + unit(random) * (exact.hi()[d] - exact.lo()[d] + 2 * reach);
    if (std::abs(exact.signed_distance(p)) <= reach)
      points.push_back(p);
  }
  return points;
}

struct Row {
  std::string mesh, method;
  double build_s = 0, memory_mib = 0, query_ns = 0;
  double rms_l0 = 0, max_l0 = 0, normal_deg = 0, wrong_sign = 0;
};

void print(const Row& r) {
  std::printf("%-24s %-20s %9.4f %9.2f %9.1f %9.4f %9.4f %9.2f %9.4f\n", r.mesh.c_str(),
              r.method.c_str(), r.build_s, r.memory_mib, r.query_ns, r.rms_l0, r.max_l0,
              r.normal_deg, 100 * r.wrong_sign);
}

/// Errors of (distance, normal) answers at `points` against the exact ones. The exact normal is
/// the gradient of the signed distance, (p - q) / d for the closest point q, where |d| > 0.05 l0
/// (nearer, it is the face's); the row gives the 99th percentile of the angle to it, since the
/// gradient itself jumps across the medial axis, where any sampled field must smooth it.
template <class Answer>
void score(Row& row, const std::vector<Vec<3>>& points,
           const std::vector<MeshDistance::Closest>& truth, const std::vector<Answer>& got,
           double l0) {
  double sum2 = 0;
  std::size_t wrong = 0;
  std::vector<double> angles;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const double error = got[k].distance - truth[k].distance;
    sum2 += error * error;
    row.max_l0 = std::max(row.max_l0, std::abs(error) / l0);
    if (std::abs(truth[k].distance) <= 0.05 * l0)
      continue;
    if ((got[k].distance < 0) != (truth[k].distance < 0))
      ++wrong;
    double cosine = 0;
    for (int d = 0; d < 3; ++d)
      cosine += got[k].normal[d] * (points[k][d] - truth[k].point[d]) / truth[k].distance;
    const double n = norm(got[k].normal);
    cosine = n > 0 ? std::clamp(cosine / n, -1.0, 1.0) : -1.0;
    angles.push_back(std::acos(cosine) * 180 / M_PI);
  }
  row.rms_l0 = std::sqrt(sum2 / double(truth.size())) / l0;
  row.wrong_sign = double(wrong) / double(truth.size());
  if (!angles.empty()) {
    const auto p99 = angles.begin() + std::ptrdiff_t(0.99 * double(angles.size() - 1));
    std::nth_element(angles.begin(), p99, angles.end());
    row.normal_deg = *p99;
  }
}

struct Arguments {
  double l0 = 0.025;
  std::size_t queries = 200000;
  std::vector<int> voxels_per_l0{2, 4};
};

}  // namespace

int main(int argc, char** argv) try {
  Arguments args;
  CLI::App app{"mps_distance_bench: the exact mesh distance against OpenVDB's level set of it",
               "mps_distance_bench"};
  app.add_option("--l0", args.l0, "particle spacing [m] the meshes and errors are scaled by")
      ->check(CLI::PositiveNumber);
  app.add_option("--queries", args.queries, "query points per mesh")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}));
  app.add_option("--voxels-per-l0", args.voxels_per_l0, "OpenVDB voxels per l0, one row each")
      ->delimiter(',')
      ->check(CLI::Range(1, 64));
  CLI11_PARSE(app, argc, argv);
  openvdb::initialize();
  // The reach of the wall model: the list radius, 2.4 l0 + the 0.35 l0 skin, rounded up.
  const double reach = 3 * args.l0;
  std::printf("l0 = %g m, %zu queries within %g l0 of the surface, one thread\n", args.l0,
              args.queries, reach / args.l0);
  std::printf("%-24s %-20s %9s %9s %9s %9s %9s %9s %9s\n", "mesh", "method", "build_s", "MiB",
              "query_ns", "rms_l0", "max_l0", "n_p99_deg", "sign_%");
  for (const Case& c : cases(args.l0)) {
    Row exact_row{c.name, "exact BVH"};
    auto start = Clock::now();
    const MeshDistance exact(c.mesh);
    exact_row.build_s = seconds_since(start);
    exact_row.memory_mib = double(exact.memory_bytes()) / (1 << 20);
    const auto points = queries(exact, reach, args.queries);
    std::vector<MeshDistance::Closest> truth(points.size());
    start = Clock::now();
    for (std::size_t k = 0; k < points.size(); ++k)
      truth[k] = exact.closest(points[k]);
    exact_row.query_ns = 1e9 * seconds_since(start) / double(points.size());
    score(exact_row, points, truth, truth, args.l0);
    print(exact_row);

    std::vector<openvdb::Vec3s> vertices;
    for (const auto& v : c.mesh.vertices)
      vertices.emplace_back(float(v[0]), float(v[1]), float(v[2]));
    std::vector<openvdb::Vec3I> triangles;
    for (const auto& t : c.mesh.triangles)
      triangles.emplace_back(t[0], t[1], t[2]);
    for (const int per_l0 : args.voxels_per_l0) {
      Row row{c.name, "OpenVDB h = l0/" + std::to_string(per_l0)};
      const double h = args.l0 / per_l0;
      start = Clock::now();
      const auto transform = openvdb::math::Transform::createLinearTransform(h);
      // The narrow band covers the reach on both sides, plus the trilinear stencil's voxel.
      const float band = float(reach / h + 1);
      const auto grid = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
          *transform, vertices, triangles, std::vector<openvdb::Vec4I>{}, band, band);
      const auto gradient = openvdb::tools::gradient(*grid);
      row.build_s = seconds_since(start);
      row.memory_mib = double(grid->memUsage() + gradient->memUsage()) / (1 << 20);
      // The samplers hold references to these accessors (which cache the path to the last leaf).
      const auto distance_values = grid->getConstAccessor();
      const auto gradient_values = gradient->getConstAccessor();
      const openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor,
                                        openvdb::tools::BoxSampler>
          distance(distance_values, grid->transform());
      const openvdb::tools::GridSampler<openvdb::Vec3SGrid::ConstAccessor,
                                        openvdb::tools::BoxSampler>
          normal(gradient_values, gradient->transform());
      std::vector<MeshDistance::Closest> got(points.size());
      start = Clock::now();
      for (std::size_t k = 0; k < points.size(); ++k) {
        const openvdb::Vec3d p(points[k][0], points[k][1], points[k][2]);
        got[k].distance = distance.wsSample(p);
        const openvdb::Vec3s g = normal.wsSample(p);
        got[k].normal = {g[0], g[1], g[2]};
      }
      row.query_ns = 1e9 * seconds_since(start) / double(points.size());
      score(row, points, truth, got, args.l0);
      print(row);
    }
  }
  return 0;
} catch (const std::exception& error) {
  std::fprintf(stderr, "mps_distance_bench: %s\n", error.what());
  return 2;
}
