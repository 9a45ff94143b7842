/// @brief mps_run for a scene file: the file's scene, options, probes and outputs, with the
/// command line on top.
#include "scene_file_run.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <variant>

#include "mps/mps.hpp"
#include "mps/scene_file.hpp"
#include "periodic_schedule.hpp"
#include "step_tally.hpp"

namespace mps::runner {
namespace {

/// Flags that change the scene itself: a file fixes l0 and its solids, so these are refused
/// rather than silently ignored.
void refuse_scene_flags(const RunOptions& run_options) {
  const std::pair<const char*, std::string> flags[] = {
      {"--resolution", std::to_string(run_options.resolution)},
      {"--l0", std::to_string(run_options.l0)},
      {"--solid-layer", "(given)"}};
  for (const auto& [flag, value] : flags) {
    if (run_options.is_given(flag))
      throw InputError(flag, value,
                       "does not apply to a scene file (" + run_options.scene +
                           " fixes l0 and the solids: edit the file instead)");
  }
}

template <int Dim>
int run(const SceneFile<Dim>& file, const RunOptions& run_options, const cli::OptionFlags& flags) {
  const Scene<Dim>& scene = file.scene;
  Options options = file.options;  // the file's options with the command-line flags on top
  flags.apply(options);
  Simulation<Dim> simulation(scene, options);
  const double end_time =
      run_options.is_given("--end-time") ? run_options.end_time : scene.end_time;
  const std::filesystem::path folder =
      run_options.is_given("--output") ? run_options.output : file.output.folder;
  const double frame_interval = run_options.is_given("--output-interval")
                                    ? run_options.output_interval
                                    : file.output.frame_interval;

  std::filesystem::create_directories(folder);
  AsyncFrameWriter<Dim> vtk(folder, "particles");
  const auto csv_path = folder / "probes.csv";
  std::ofstream csv(csv_path);
  if (!csv)
    throw InputError("output.folder", folder.string(), csv_path.string() + " could not be opened");
  csv.precision(10);
  csv << "t,dt,cg_iterations,cg_converged,cg_residual";
  for (const auto& column : probe_columns(file.probes))
    csv << ',' << column;
  csv << '\n';
  const double n0 = simulation.constants().n0_number_density;
  auto record = [&](const StepReport* report) {
    csv << simulation.time() << ',' << (report ? report->dt : 0.0) << ','
        << (report ? report->solver.iterations : 0) << ','
        << (report ? report->solver.converged : 1) << ','
        << (report ? report->solver.relative_residual : 0.0);
    for (const double value : probe_values(file.probes, simulation.particles(), scene, n0))
      csv << ',' << value;
    csv << '\n';
  };

  const auto counts = simulation.counts();
  std::cerr << "mps_run: " << run_options.scene << " (" << scene.name << "), l0 = " << scene.l0
            << " m, " << counts.fluid << " fluid + " << counts.wall << " wall + " << counts.dummy
            << " dummy particles, " << end_time << " s simulated -> " << folder.string() << "/\n";
  runner::PeriodicSchedule frames(frame_interval);
  if (frame_interval > 0)
    vtk.submit(0.0, simulation.particles());
  record(nullptr);
  StepTally tally;
  TenthsProgress progress(end_time, run_options.quiet);
  const auto start = std::chrono::steady_clock::now();
  simulation.advance_to(end_time, [&](const StepReport& report) {
    tally.add(report);
    record(&report);
    if (frames.due(report.time))
      vtk.submit(report.time, simulation.particles());
    progress.step(report);
  });
  vtk.finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t steps = simulation.step_count();
  std::cout << "summary: " << scene.name << " (" << run_options.scene << ")\n"
            << "  particles      " << counts.fluid << " fluid, " << counts.wall << " wall, "
            << counts.dummy << " dummy (" << counts.total() << ")\n"
            << "  steps          " << steps << " to t = " << simulation.time() << " s\n"
            << "  wall time      " << wall << " s\n";
  tally.write_summary(std::cout, steps);
  std::cout << "  output         " << vtk.frames_written() << " frames in "
            << vtk.collection_path().string() << ", probes in " << csv_path.string() << "\n";
  return 0;
}

}  // namespace

int run_scene_file(const RunOptions& run_options, const cli::OptionFlags& flags) {
  refuse_scene_flags(run_options);
  const AnySceneFile file = load_scene_file(run_options.scene);
  return std::visit([&](const auto& loaded) { return run(loaded, run_options, flags); }, file);
}

}  // namespace mps::runner
