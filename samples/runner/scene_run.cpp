/// @brief The runner's run loop: frames, probe rows, checkpoints, progress and the summary.
#include "scene_run.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <variant>

#include "mps/mps.hpp"
#include "periodic_schedule.hpp"
#include "run_summary.hpp"
#include "step_tally.hpp"

namespace mps::runner {
namespace {

using Clock = std::chrono::steady_clock;

template <int Dim>
int run(const SceneFile<Dim>& file, const RunOptions& run_options, const cli::OptionFlags& flags) {
  const Scene<Dim>& scene = file.scene;
  Options options = file.options;  // the file's options with the command-line flags on top
  flags.apply(options);
  Simulation<Dim> simulation(scene, options);
  if (!run_options.restart.empty())
    restore_checkpoint(simulation, run_options.restart);
  const double start_time = simulation.time();
  const auto [end_time, folder, frame_interval] = run_targets(file, run_options);

  std::filesystem::create_directories(folder);
  AsyncFrameWriter<Dim> vtk(folder, "particles");
  const auto csv_path = folder / "probes.csv";
  std::ofstream csv(csv_path);
  if (!csv)
    throw InputError("--output", folder.string(), csv_path.string() + " could not be opened");
  csv.precision(10);
  ProbeRecorder<Dim> probes(file.probes, scene, simulation.constants().n0_number_density);
  csv << "t,dt,cg_iterations,cg_converged,cg_residual";
  for (const auto& column : probes.columns())
    csv << ',' << column;
  csv << '\n';
  auto record = [&](const StepReport* report) {
    csv << simulation.time() << ',' << (report ? report->dt : 0.0) << ','
        << (report ? report->solver.iterations : 0) << ','
        << (report ? report->solver.converged : 1) << ','
        << (report ? report->solver.relative_residual : 0.0);
    for (const double value : probes.sample(simulation.particles(), simulation.time()))
      csv << ',' << value;
    csv << '\n';
  };

  const auto counts = simulation.counts();
  std::cerr << "mps_run: " << scene.name << ", l0 = " << scene.l0 << " m, " << counts.fluid
            << " fluid + " << counts.wall << " wall + " << counts.dummy << " dummy particles, "
            << end_time << " s simulated -> " << folder.string() << "/\n";
  PeriodicSchedule frames(frame_interval, start_time);
  PeriodicSchedule rows(file.output.probe_interval, start_time);
  PeriodicSchedule checkpoints(run_options.checkpoint_interval, start_time);
  const auto checkpoint_path = folder / "checkpoint.mpsckpt";
  if (frame_interval > 0)
    vtk.submit(start_time, simulation.particles());
  record(nullptr);
  StepTally tally;
  Progress progress(start_time, end_time, run_options.quiet || !isatty(STDERR_FILENO),
                    run_options.quiet);
  const auto start = Clock::now();
  simulation.advance_to(end_time, [&](const StepReport& report) {
    tally.add(report);
    probes.observe_step(simulation.particles(), report.time - report.dt, report.time);
    if (file.output.probe_interval <= 0 || rows.due(report.time))
      record(&report);
    if (frames.due(report.time))
      vtk.submit(report.time, simulation.particles());
    if (checkpoints.due(report.time))
      write_checkpoint(simulation, checkpoint_path);
    progress.step(report);
  });
  vtk.finish();  // frames were written on the writer node while the steps ran
  progress.finish();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const std::size_t steps = simulation.step_count();

  std::ofstream summary(folder / "summary.csv");
  summary.precision(10);
  begin_summary(
      summary, std::cout,
      RunSummary{scene.name, "", scene.l0, counts, "", steps, simulation.time(), wall, {}});
  tally.write_summary(std::cout, steps);
  for (const auto& wall : scene.moving_walls) {
    if (wall.wave)
      summary << wall.name << "_wave_height," << wall.wave->height << '\n';  // the target
  }
  end_summary(summary, std::cout, probes, folder, vtk.frames_written(), vtk.collection_path(),
              csv_path,
              run_options.checkpoint_interval > 0 ? checkpoint_path : std::filesystem::path());
  return 0;
}

}  // namespace

int run_scene(const AnySceneFile& file, const RunOptions& run_options,
              const cli::OptionFlags& flags) {
  return std::visit([&](const auto& loaded) { return run(loaded, run_options, flags); }, file);
}

}  // namespace mps::runner
