/// @brief mps_run: runs a scene file (scene_file_run.cpp) or a built-in scene, writes VTK frames
/// and a CSV of the surge front and residual column height (or, for the wave scenes, of gauges and
/// run-up: breaker_run.cpp), shows progress and ends with a summary.
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "../common/command_line.hpp"
#include "breaker_run.hpp"
#include "mps/mps.hpp"
#include "periodic_schedule.hpp"
#include "run_options.hpp"
#include "scene_file_run.hpp"
#include "step_tally.hpp"

namespace {

using Clock = std::chrono::steady_clock;

/// What the runner measures for each kind of scene.
enum class SceneKind { dam_break, hydrostatic };

template <int Dim>
mps::Scene<Dim> make_scene(SceneKind kind, const mps::runner::RunOptions& run_options,
                           double reference_length) {
  const double resolution = run_options.l0 > 0
                                ? std::round(reference_length / run_options.l0 * 1e6) / 1e6
                                : run_options.resolution;
  if (kind == SceneKind::dam_break) {
    mps::DamBreakParameters parameters;
    parameters.resolution = resolution;
    return mps::dam_break_scene<Dim>(parameters);
  }
  mps::HydrostaticParameters parameters;
  parameters.resolution = resolution;
  return mps::hydrostatic_scene<Dim>(parameters);
}

template <int Dim>
int run(SceneKind scene_kind, const mps::runner::RunOptions& run_options,
        const mps::cli::OptionFlags& flags) {
  const double L = mps::DamBreakParameters{}.column_width;
  const double H = mps::HydrostaticParameters{}.depth;
  const auto scene =
      make_scene<Dim>(scene_kind, run_options, scene_kind == SceneKind::dam_break ? L : H);
  mps::Options options;
  flags.apply(options);
  mps::Simulation<Dim> simulation(scene, options);
  const double end_time = run_options.end_time >= 0 ? run_options.end_time : scene.end_time;

  mps::AsyncFrameWriter<Dim> vtk(run_options.output, "particles");
  const auto csv_path = std::filesystem::path(run_options.output) /
                        (scene_kind == SceneKind::dam_break ? "front.csv" : "probes.csv");
  std::ofstream csv(csv_path);
  if (!csv)
    throw mps::InputError("--output", run_options.output,
                          csv_path.string() + " could not be opened");
  const double g = 9.81;
  csv.precision(10);
  csv << "t,dt,cg_iterations,cg_converged,cg_residual,kinetic,potential,volume_drift";
  if (scene_kind == SceneKind::dam_break) {
    csv << ",T,Z,tau,H,front_m,height_m\n";
  } else {
    csv << ",p_bottom,p_bottom_over_rho_g_H\n";
  }
  mps::FrontProbeOptions probe;
  probe.l0 = scene.l0;
  mps::Vec<Dim> bottom_centre{};
  for (int d = 0; d + 1 < Dim; ++d)
    bottom_centre[d] = 0.5 * (scene.tank.lo[d] + scene.tank.hi[d]);
  bottom_centre[Dim - 1] = scene.tank.lo[Dim - 1];
  auto record = [&](const mps::StepReport* report) {
    const auto view = simulation.particles();
    const double t = simulation.time();
    const auto energies = mps::fluid_energies(view, scene.fluid.density, scene.l0, scene.gravity);
    csv << t << ',' << (report ? report->dt : 0.0) << ','
        << (report ? report->solver.iterations : 0) << ','
        << (report ? report->solver.converged : 1) << ','
        << (report ? report->solver.relative_residual : 0.0) << ',' << energies.kinetic << ','
        << energies.potential << ','
        << mps::volume_drift(view, simulation.constants().n0_number_density);
    if (scene_kind == SceneKind::dam_break) {
      const double front = mps::surge_front(view, probe);
      const double height = mps::column_height(view, probe);
      csv << ',' << t * std::sqrt(2 * g / L) << ',' << front / L << ',' << t * std::sqrt(g / L)
          << ',' << height / (2 * L) << ',' << front << ',' << height << '\n';
    } else {
      // Bottom-centre sensor: the wall row below and the fluid row above the floor (radius 1.1 l0).
      const double p = mps::pressure_at(view, bottom_centre, 1.1 * scene.l0).pressure;
      csv << ',' << p << ',' << p / (scene.fluid.density * g * H) << '\n';
    }
  };

  const auto counts = simulation.counts();
  std::cerr << "mps_run: " << scene.name << ", l0 = " << scene.l0 << " m, " << counts.fluid
            << " fluid + " << counts.wall << " wall + " << counts.dummy << " dummy particles, "
            << end_time << " s simulated -> " << run_options.output << "/\n";
  const bool interactive = !run_options.quiet && isatty(STDERR_FILENO);
  mps::runner::PeriodicSchedule frames(run_options.output_interval);
  if (run_options.output_interval > 0)
    vtk.submit(0.0, simulation.particles());
  record(nullptr);
  mps::runner::StepTally tally;
  int last_percent = -1;
  const auto start = Clock::now();
  simulation.advance_to(end_time, [&](const mps::StepReport& report) {
    tally.add(report);
    record(&report);
    if (frames.due(report.time))
      vtk.submit(report.time, simulation.particles());
    const int percent = static_cast<int>(100 * std::min(1.0, report.time / end_time));
    if (run_options.quiet || percent == last_percent)
      return;
    last_percent = percent;
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const double steps_per_second = report.step / std::max(wall, 1e-9);
    const double eta =
        report.time > 0 ? std::max(0.0, wall * (end_time - report.time) / report.time) : 0.0;
    char line[200];
    std::snprintf(line, sizeof line, "t = %.4f s  %3d%%  %.1f steps/s  ETA %.0f s  CG %d",
                  report.time, percent, steps_per_second, eta, report.solver.iterations);
    if (interactive) {
      std::cerr << '\r' << line << std::flush;
    } else if (percent % 10 == 0) {
      std::cerr << line << '\n';
    }
  });
  vtk.finish();  // frames were written on the writer node while the steps ran
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  if (interactive)
    std::cerr << '\n';
  const std::size_t steps = simulation.step_count();
  std::cout << "summary: " << scene.name << "\n"
            << "  particles      " << counts.fluid << " fluid, " << counts.wall << " wall, "
            << counts.dummy << " dummy (" << counts.total() << ")\n"
            << "  steps          " << steps << " to t = " << simulation.time() << " s\n"
            << "  wall time      " << wall << " s\n"
            << "  particle-steps " << (steps * counts.total()) / std::max(wall, 1e-9) << " per s\n";
  tally.write_summary(std::cout, steps);
  std::cout << "  output         " << vtk.frames_written() << " frames in "
            << vtk.collection_path().string() << ", probes in " << csv_path.string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto command_line =
      mps::cli::make_app("mps_run: a Moving Particle Semi-implicit simulation", "mps_run");
  CLI::App& app = *command_line;
  mps::runner::RunOptions options;
  mps::runner::add_run_flags(app, options);
  const mps::cli::OptionFlags flags(app);
  if (const auto code = mps::cli::parse(app, argc, argv))
    return *code;
  if (flags.list_requested()) {
    std::cout << mps::option_reference_markdown();
    return 0;
  }
  try {
    mps::runner::finish_run_flags(app, options);
    if (mps::runner::is_scene_file(options.scene))
      return mps::runner::run_scene_file(options, flags);
    if (options.scene == "dam_break_2d")
      return run<2>(SceneKind::dam_break, options, flags);
    if (options.scene == "dam_break_3d")
      return run<3>(SceneKind::dam_break, options, flags);
    if (options.scene == "hydrostatic_2d")
      return run<2>(SceneKind::hydrostatic, options, flags);
    if (options.scene == "hydrostatic_3d")
      return run<3>(SceneKind::hydrostatic, options, flags);
    if (options.scene == "uniform_slope_2d" || options.scene == "permeable_slope_2d")
      return mps::runner::run_breaker(options, flags);
    throw mps::InputError(
        "--scene", options.scene,
        "unknown scene (dam_break_2d, dam_break_3d, hydrostatic_2d, "
        "hydrostatic_3d, uniform_slope_2d, permeable_slope_2d, or a .toml scene file)");
  } catch (const mps::InputError& error) {
    std::cerr << "mps_run: input error: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "mps_run: " << error.what() << "\n";
    return 1;
  }
}
