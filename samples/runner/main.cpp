/// @brief mps_run: runs a built-in scene, writes VTK frames and a CSV of the surge front and
/// residual column height, shows progress and ends with a summary.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "mps/mps.hpp"
#include "run_options.hpp"

namespace {

using Clock = std::chrono::steady_clock;

template <int Dim>
int run(const mps::runner::RunOptions& run_options) {
  mps::DamBreakParameters parameters;
  parameters.resolution = run_options.l0 > 0 ? parameters.column_width / run_options.l0
                                             : run_options.resolution;
  if (run_options.l0 > 0) parameters.resolution = std::round(parameters.resolution * 1e6) / 1e6;
  const auto scene = mps::dam_break_scene<Dim>(parameters);
  mps::Options options;
  options.threads = run_options.threads;
  if (run_options.dt_max > 0) options.time_step.dt_max = run_options.dt_max;
  if (run_options.cfl >= 0) options.time_step.cfl = run_options.cfl;
  mps::Simulation<Dim> simulation(scene, options);
  const double end_time = run_options.end_time >= 0 ? run_options.end_time : scene.end_time;

  mps::VtkSeriesWriter vtk(run_options.output, "particles");
  std::ofstream csv(std::filesystem::path(run_options.output) / "front.csv");
  if (!csv) throw mps::InputError("--output", run_options.output, "front.csv could not be opened");
  const double L = parameters.column_width;
  const double g = 9.81;
  csv << "t,T,Z,tau,H,front_m,height_m,dt,cg_iterations,cg_converged,cg_residual\n";
  mps::FrontProbeOptions probe;
  probe.l0 = scene.l0;
  auto record = [&](const mps::StepReport* report) {
    const auto view = simulation.particles();
    const double t = simulation.time();
    const double front = mps::surge_front(view, probe);
    const double height = mps::column_height(view, probe);
    csv << t << ',' << t * std::sqrt(2 * g / L) << ',' << front / L << ',' << t * std::sqrt(g / L)
        << ',' << height / (2 * L) << ',' << front << ',' << height << ','
        << (report ? report->dt : 0.0) << ',' << (report ? report->solver.iterations : 0) << ','
        << (report ? report->solver.converged : 1) << ','
        << (report ? report->solver.relative_residual : 0.0) << '\n';
  };

  const auto counts = simulation.counts();
  std::cerr << "mps_run: " << scene.name << ", l0 = " << scene.l0 << " m, " << counts.fluid
            << " fluid + " << counts.wall << " wall + " << counts.dummy << " dummy particles, "
            << end_time << " s simulated -> " << run_options.output << "/\n";
  const bool interactive = !run_options.quiet && isatty(STDERR_FILENO);
  double next_frame = 0;
  if (run_options.output_interval > 0) {
    vtk.write_frame(0.0, simulation.particles());
    next_frame = run_options.output_interval;
  }
  record(nullptr);
  std::size_t iterations_total = 0;
  int iterations_max = 0;
  std::size_t unconverged = 0;
  int last_percent = -1;
  const auto start = Clock::now();
  simulation.advance_to(end_time, [&](const mps::StepReport& report) {
    iterations_total += report.solver.iterations;
    iterations_max = std::max(iterations_max, report.solver.iterations);
    unconverged += report.solver.converged ? 0 : 1;
    record(&report);
    if (run_options.output_interval > 0 && report.time >= next_frame - 1e-12) {
      vtk.write_frame(report.time, simulation.particles());
      while (next_frame <= report.time + 1e-12) next_frame += run_options.output_interval;
    }
    const int percent = static_cast<int>(100 * std::min(1.0, report.time / end_time));
    if (run_options.quiet || percent == last_percent) return;
    last_percent = percent;
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const double steps_per_second = report.step / std::max(wall, 1e-9);
    const double eta = report.time > 0 ? wall * (end_time - report.time) / report.time : 0;
    char line[200];
    std::snprintf(line, sizeof line, "t = %.4f s  %3d%%  %.1f steps/s  ETA %.0f s  CG %d", report.time,
                  percent, steps_per_second, eta, report.solver.iterations);
    if (interactive) {
      std::cerr << '\r' << line << std::flush;
    } else if (percent % 10 == 0) {
      std::cerr << line << '\n';
    }
  });
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  if (interactive) std::cerr << '\n';
  const std::size_t steps = simulation.step_count();
  std::cout << "summary: " << scene.name << "\n"
            << "  particles      " << counts.fluid << " fluid, " << counts.wall << " wall, "
            << counts.dummy << " dummy (" << counts.total() << ")\n"
            << "  steps          " << steps << " to t = " << simulation.time() << " s\n"
            << "  wall time      " << wall << " s\n"
            << "  particle-steps " << (steps * counts.total()) / std::max(wall, 1e-9) << " per s\n"
            << "  CG iterations  mean " << (steps ? double(iterations_total) / steps : 0.0)
            << ", max " << iterations_max << ", unconverged steps " << unconverged << "\n"
            << "  output         " << vtk.frames() << " frames in " << vtk.collection_path().string()
            << ", probes in " << (std::filesystem::path(run_options.output) / "front.csv").string()
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto options =
        mps::runner::parse_run_options(std::vector<std::string>(argv + 1, argv + argc));
    if (options.help) {
      std::cout << mps::runner::usage();
      return 0;
    }
    if (options.scene == "dam_break_2d") return run<2>(options);
    if (options.scene == "dam_break_3d") return run<3>(options);
    throw mps::InputError("--scene", options.scene, "unknown scene (dam_break_2d, dam_break_3d)");
  } catch (const mps::InputError& error) {
    std::cerr << "mps_run: input error: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "mps_run: " << error.what() << "\n";
    return 1;
  }
}
