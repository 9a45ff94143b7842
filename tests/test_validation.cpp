/// @brief Validation runs of the default scheme (docs/validation.md): the hydrostatic tank against
/// rho g H, the 2D dam break at L/40 and the coarse 3D dam break against Martin & Moyce (1952).
/// Tagged [validation]: CTest labels them "validation"; `ctest -L unit` leaves them out.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <variant>
#include <vector>

#include "mps/mps.hpp"
#include "support/reference_data.hpp"

namespace {

constexpr double gravity = 9.81;

struct HydrostaticResult {
  double mean_ratio = 0;    ///< mean bottom-centre pressure / (rho g H) over t in [1, 5] s
  double corner_ratio = 0;  ///< the same in the corner of the floor and the left wall
  double noise = 0;         ///< its standard deviation over its mean
  double max_kinetic = 0;   ///< largest fluid kinetic energy over the run [J/m]
  double potential_scale =
      0;                 ///< rho g W H^2 / 2 [J/m], the fluid's potential energy over the floor
  std::size_t lost = 0;  ///< fluid particles non-finite or outside the tank
  std::size_t unconverged = 0;
};

HydrostaticResult run_hydrostatic(double resolution, const mps::Options& options = {}) {
  mps::HydrostaticParameters parameters;
  parameters.resolution = resolution;
  const auto scene = mps::hydrostatic_scene<2>(parameters);
  mps::Simulation<2> simulation(scene, options);
  // Distance-field walls have no wall particles: the sensor reads the surface pressure from
  // the fluid row above the floor (surface_pressure_at).
  const bool distance_walls = options.scheme.wall_model == mps::WallModel::distance_field;
  const double H = parameters.depth, W = scene.tank.hi[0] - scene.tank.lo[0];
  const double rho_g_H = scene.fluid.density * gravity * H;
  // Sensor at the bottom centre: the wall row below and the fluid row above the floor.
  const mps::Vec<2> sensor{0.5 * W, 0.0};
  const mps::Vec<2> corner{0.0, 0.0};  // the 90 degree corner of the floor and the left wall
  std::vector<double> ratios;
  double corner_sum = 0;
  HydrostaticResult result;
  result.potential_scale = scene.fluid.density * gravity * W * H * H / 2;
  simulation.advance_to(parameters.end_time, [&](const mps::StepReport& report) {
    if (!report.solver.converged)
      ++result.unconverged;
    const auto view = simulation.particles();
    const auto energies = mps::fluid_energies(view, scene.fluid.density, scene.l0, scene.gravity);
    result.max_kinetic = std::max(result.max_kinetic, energies.kinetic);
    const auto read = [&](const mps::Vec<2>& point) {
      return (distance_walls ? mps::surface_pressure_at(view, point, 1.1 * scene.l0,
                                                        scene.fluid.density, scene.gravity)
                             : mps::pressure_at(view, point, 1.1 * scene.l0))
                 .pressure /
             rho_g_H;
    };
    if (report.time >= 1.0) {
      ratios.push_back(read(sensor));
      corner_sum += read(corner);
    }
  });
  result.corner_ratio = corner_sum / double(ratios.size());
  double sum = 0, square = 0;
  for (double r : ratios)
    sum += r;
  result.mean_ratio = sum / double(ratios.size());
  for (double r : ratios)
    square += (r - result.mean_ratio) * (r - result.mean_ratio);
  result.noise = std::sqrt(square / double(ratios.size())) / result.mean_ratio;
  const auto view = simulation.particles();
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.kind[i] != mps::ParticleKind::fluid)
      continue;
    const double x = view.position[0][i], y = view.position[1][i];
    const bool inside = std::isfinite(x) && std::isfinite(y) &&
                        x > scene.tank.lo[0] - 0.5 * scene.l0 &&
                        x < scene.tank.hi[0] + 0.5 * scene.l0 &&
                        y > scene.tank.lo[1] - 0.5 * scene.l0 && y < scene.tank.hi[1];
    if (!inside)
      ++result.lost;
  }
  std::cout << "hydrostatic H/l0 = " << resolution << " (preconditioner "
            << static_cast<int>(options.solver.preconditioner) << ", tolerance "
            << options.solver.tolerance << ", operator weights "
            << (options.solver.operator_precision == mps::Precision::single_precision ? "float"
                                                                                      : "double")
            << (distance_walls ? ", distance-field walls" : "") << ")"
            << ": mean p_bottom / (rho g H) = " << result.mean_ratio << " (corner "
            << result.corner_ratio << "), noise " << 100 * result.noise << " %, max kinetic energy "
            << result.max_kinetic << " J/m (" << 100 * result.max_kinetic / result.potential_scale
            << " % of rho g W H^2 / 2)\n";
  return result;
}

/// Simulated front Z(T) and height H(tau) of a dam break up to T_end.
struct DamBreakCurves {
  std::vector<std::pair<double, double>> front;   // (T, Z)
  std::vector<std::pair<double, double>> height;  // (tau, H)
  std::size_t unconverged = 0;
};

template <int Dim>
DamBreakCurves run_dam_break(double resolution, double T_end, const mps::Options& options = {}) {
  mps::DamBreakParameters parameters;
  parameters.resolution = resolution;
  const auto scene = mps::dam_break_scene<Dim>(parameters);
  const double L = parameters.column_width;
  mps::Simulation<Dim> simulation(scene, options);
  mps::FrontProbeOptions where;
  where.l0 = scene.l0;
  DamBreakCurves curves;
  auto record = [&] {
    const auto view = simulation.particles();
    const double t = simulation.time();
    curves.front.emplace_back(t * std::sqrt(2 * gravity / L), mps::surge_front(view, where) / L);
    curves.height.emplace_back(t * std::sqrt(gravity / L),
                               mps::column_height(view, where) / (2 * L));
  };
  record();
  simulation.advance_to(T_end / std::sqrt(2 * gravity / L), [&](const mps::StepReport& report) {
    if (!report.solver.converged)
      ++curves.unconverged;
    record();
  });
  return curves;
}

/// RMS of simulated minus measured over the reference points with x <= x_max, the simulation
/// read at x - shift.
double rms_error(const std::vector<std::pair<double, double>>& reference,
                 const std::vector<std::pair<double, double>>& simulated, double x_max,
                 double shift) {
  double sum = 0;
  int count = 0;
  for (const auto& [x, measured] : reference) {
    if (x > x_max)
      continue;
    const double error = mps::testing::interpolate(simulated, x - shift) - measured;
    sum += error * error;
    ++count;
  }
  return std::sqrt(sum / count);
}

constexpr double gate_shift = 0.175;  // see the csv header and docs/validation.md

}  // namespace

TEST_CASE("hydrostatic tank, H/l0 = 20, 5 s: stable, nothing lost, energy bounded",
          "[validation][hydrostatic]") {
  // The largest kinetic energy of one 5 s run is a chaotic statistic: round-off differences of
  // the pressure solve grow into different trajectories of the spurious motion. So the claim is
  // checked on six solves that are all exact to their tolerance: the default preconditioner
  // (multigrid), IC(0) and Jacobi, each to 1e-8 and to 1e-11. Measured: 0.079 to 0.117 % of
  // the potential energy (docs/validation.md); a bound of 0.1 %, set on the IC(0) run alone
  // (0.094 %), held for three of the six. The seed's scheme reaches about 1.4 % (17 J/m).
  for (const auto kind :
       {mps::PreconditionerKind::automatic, mps::PreconditionerKind::incomplete_cholesky,
        mps::PreconditionerKind::jacobi}) {
    for (const double tolerance : {1e-8, 1e-11}) {
      mps::Options options;
      options.solver.preconditioner = kind;
      options.solver.tolerance = tolerance;
      INFO("preconditioner " << static_cast<int>(kind) << ", tolerance " << tolerance);
      const auto result = run_hydrostatic(20, options);
      CHECK(result.lost == 0);
      CHECK(result.unconverged == 0);
      // Bounded kinetic energy: below 0.15 % of the fluid's potential energy over the floor.
      CHECK(result.max_kinetic < 1.5e-3 * result.potential_scale);
      CHECK(std::isfinite(result.mean_ratio));
    }
  }
}

namespace {

/// The H/l0 = 40 tank's claims: nothing lost, every solve converged, kinetic energy below 0.1 %
/// of rho g W H^2 / 2, bottom pressure within 2 % of rho g H, noise at most 5 %, and within
/// 2 % of rho g H in the 90 degree corner too (polygon wall models are known to err by about
/// 10 % in acute corners).
void check_hydrostatic_40(const HydrostaticResult& result) {
  CHECK(result.lost == 0);
  CHECK(result.unconverged == 0);
  CHECK(result.max_kinetic < 1e-3 * result.potential_scale);
  CHECK(result.mean_ratio == Approx(1.0).epsilon(0.02));
  CHECK(result.corner_ratio == Approx(1.0).epsilon(0.02));
  CHECK(result.noise <= 0.05);
}

/// The front, with the gate-release shift, within 15 % of Martin & Moyce at the core issue's
/// points T = 1.0, 1.5, 2.0, 2.5.
void check_front_points(const std::vector<std::pair<double, double>>& front,
                        const DamBreakCurves& curves) {
  for (const double T : {1.0, 1.5, 2.0, 2.5}) {
    const double measured = mps::testing::interpolate(front, T);
    const double simulated = mps::testing::interpolate(curves.front, T - gate_shift);
    INFO("T = " << T << ": measured " << measured << ", simulated (shifted) " << simulated);
    CHECK(std::abs(simulated - measured) <= 0.15 * measured);
  }
}

/// The 2D dam break at L/40 with these solver options against Martin & Moyce (1952): every
/// solve converged, residual height RMS at most 0.05, the front points; prints the RMS errors
/// (table points with T <= 3.0; for the height, T = sqrt(2) tau <= 3.0).
void check_dam_break_l40(const mps::Options& options, const char* label) {
  const auto front = mps::testing::read_reference(mps::testing::martin_moyce_file(), "front");
  const auto height = mps::testing::read_reference(mps::testing::martin_moyce_file(), "height");
  const auto curves = run_dam_break<2>(40, 3.2, options);
  CHECK(curves.unconverged == 0);
  const double front_raw = rms_error(front, curves.front, 3.0, 0.0);
  const double front_shifted = rms_error(front, curves.front, 3.0, gate_shift);
  const double height_rms = rms_error(height, curves.height, 3.0 / std::sqrt(2.0), 0.0);
  std::cout << "dam break L/40 (" << label << "): front RMS error raw " << front_raw
            << ", with the gate shift " << front_shifted
            << " (targets 0.25 and 0.10: see docs/validation.md), residual height RMS "
            << height_rms << "\n";
  CHECK(height_rms <= 0.05);
  check_front_points(front, curves);
}

}  // namespace

TEST_CASE("hydrostatic tank, H/l0 = 40, 5 s: bottom pressure within 2 % of rho g H, noise <= 5 %",
          "[validation][hydrostatic]") {
  check_hydrostatic_40(run_hydrostatic(40));
}

TEST_CASE("2D dam break, L/40, default scheme, against Martin & Moyce (1952)",
          "[validation][dam_break]") {
  check_dam_break_l40(mps::Options{}, "default options: float operator weights");
}

TEST_CASE("2D dam break, L/20 and L/40: the front within 0.05 of the converged VOF answer",
          "[validation][dam_break]") {
  // The converged answer of the incompressible equations for this column: OpenFOAM's interFoam
  // at 80 cells per L (tests/data/vof_interfoam_dam_break_2d.csv, scripts/vof_dam_break.py), which
  // runs ahead of Martin & Moyce's gate-delayed front (docs/validation.md, "The converged
  // answer"). Compared at the experiment's 13 abscissae T <= 3, as the report does. Measured:
  // 0.034 at L/20 and 0.039 at L/40 with gradient_correction_min_eigenvalue 0.8 (the default),
  // 0.032 and 0.078 with 0 (the corrected gradient at one-sided neighbourhoods drives the front).
  const auto table = mps::testing::read_reference(mps::testing::martin_moyce_file(), "front");
  const auto vof = mps::testing::read_finest_vof(mps::testing::vof_dam_break_file(), "front");
  // The converged answer at the table's abscissae, compared as the experiment is (rms_error).
  std::vector<std::pair<double, double>> converged;
  for (const auto& point : table)
    converged.emplace_back(point.first, mps::testing::interpolate(vof, point.first));
  for (const double resolution : {20.0, 40.0}) {
    const auto curves = run_dam_break<2>(resolution, 3.2);
    const double rms = rms_error(converged, curves.front, 3.0, 0.0);
    std::cout << "dam break L/" << resolution << ": front RMS to the converged VOF answer " << rms
              << "\n";
    INFO("L/" << resolution);
    CHECK(curves.unconverged == 0);
    CHECK(rms <= 0.05);
  }
}

TEST_CASE("3D dam break, L/10, default scheme: front against Martin & Moyce (1952)",
          "[validation][dam_break][3d]") {
  const auto front = mps::testing::read_reference(mps::testing::martin_moyce_file(), "front");
  const auto curves = run_dam_break<3>(10, 2.6);
  CHECK(curves.unconverged == 0);
  std::cout << "3D dam break L/10: front RMS error raw " << rms_error(front, curves.front, 2.6, 0.0)
            << ", with the gate shift " << rms_error(front, curves.front, 2.6, gate_shift) << "\n";
  check_front_points(front, curves);
}

TEST_CASE("Double operator weights meet the bounds of the default float ones: L/40, H/l0 = 40",
          "[validation][precision]") {
  // The default SolverOptions::operator_precision = single rounds the cached operator's pair
  // weights to float (docs/performance.md, "Float operator weights"); the two tests above check
  // it against the published data (Martin & Moyce 1952) and rho g H. The same claims with double
  // weights, and their figures printed beside those of the default runs.
  mps::Options options;
  options.solver.operator_precision = mps::Precision::double_precision;
  check_dam_break_l40(options, "double operator weights");
  const auto tank = run_hydrostatic(40, options);
  check_hydrostatic_40(tank);
}

TEST_CASE("Distance-field walls meet the bounds of the particle walls: L/40, H/l0 = 40",
          "[validation][distance_walls]") {
  // The wall model of Harada et al. (2008) (SchemeOptions::wall_model, docs/schemes.md): no
  // wall or dummy particles. The claims of the two default tests above, against Martin & Moyce
  // (1952) and rho g H, the sensor reading the wall's surface pressure from the fluid beside it
  // (docs/validation.md, "Wall models", has the figures of both models). At a step of 1 ms: at
  // the default 2 ms the distance-field floor row turns free surface now and then and the floor
  // noise is a matter of chance (1.5-8.4 % in the wedge of the test below, 6.6 % in this tank;
  // docs/performance.md, "Courant number 0.2 and dt_max 2e-3 s").
  mps::Options options;
  options.scheme.wall_model = mps::WallModel::distance_field;
  options.time_step.dt_max = 1e-3;
  check_dam_break_l40(options, "distance-field walls");
  check_hydrostatic_40(run_hydrostatic(40, options));
}

namespace {

/// Means over t in [1, 5] s of the wedge scene's floor and corner probes over rho g H, and the
/// floor's noise (std / mean).
struct WedgeResult {
  double floor = 0, corner = 0, floor_noise = 0;
};

WedgeResult run_wedge(mps::WallModel model) {
  auto file = std::get<mps::SceneFile<2>>(
      mps::load_scene_file(std::filesystem::path(MPS_SCENES_DIR) / "hydrostatic_wedge_30.toml"));
  file.options.scheme.wall_model = model;
  file.options.threads = 1;
  mps::Simulation<2> simulation(file.scene, file.options);
  const double rho_g_h = 1000.0 * gravity * 0.5;
  std::vector<double> floor, corner;
  simulation.advance_to(file.scene.end_time, [&](const mps::StepReport& report) {
    if (report.time < 1.0)
      return;
    const auto values = mps::probe_values(file.probes, simulation.particles(), file.scene,
                                          simulation.constants().n0_number_density);
    floor.push_back(values[0] / rho_g_h);   // p_bottom, the open floor
    corner.push_back(values[1] / rho_g_h);  // p_corner, the wedge's corner
  });
  WedgeResult result;
  for (std::size_t k = 0; k < floor.size(); ++k) {
    result.floor += floor[k] / double(floor.size());
    result.corner += corner[k] / double(corner.size());
  }
  for (const double p : floor)
    result.floor_noise += (p - result.floor) * (p - result.floor) / double(floor.size());
  result.floor_noise = std::sqrt(result.floor_noise) / result.floor;
  return result;
}

}  // namespace

TEST_CASE("Distance-field walls hold rho g H in a 30-degree corner within 2 %",
          "[validation][distance_walls]") {
  // samples/scenes/hydrostatic_wedge_30.toml: water at rest, H/l0 = 40, in a 30-degree wedge
  // under a solid profile. Polygon wall models are known to err by about 10 % in acute corners;
  // the distance field's plane through the nearest boundary point holds the wedge's corner to
  // 2 % (measured 0.9886 rho g H), the open floor to 2 % with at most 5 % noise. The particle
  // model's lattice staircase reads 0.737 rho g H there (docs/validation.md, "Wall models").
  const WedgeResult result = run_wedge(mps::WallModel::distance_field);
  INFO("floor " << result.floor << " (noise " << result.floor_noise << "), corner "
                << result.corner);
  CHECK(result.floor == Approx(1.0).epsilon(0.02));
  CHECK(result.floor_noise <= 0.05);
  CHECK(result.corner == Approx(1.0).epsilon(0.02));
}
