/// @brief mps_run for the breaking-wave scenes: gauges, run-up, splash, bore and the breaking
/// point (mps/wave_probes.hpp) every probe interval, VTK frames, and a summary.
#include "breaker_run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "mps/mps.hpp"
#include "mps/wave_maker.hpp"
#include "mps/wave_probes.hpp"
#include "periodic_schedule.hpp"

namespace mps::runner {

int run_breaker(const RunOptions& run_options, const cli::OptionFlags& flags) {
  const bool permeable = run_options.scene == "permeable_slope_2d";
  PermeableSlopeParameters parameters;
  if (!permeable)
    parameters.wave = SlopeWaveParameters{};  // the uniform slope's defaults
  SlopeWaveParameters& wave = parameters.wave;
  if (run_options.l0 > 0)
    wave.l0 = run_options.l0;
  parameters.layer.solid = run_options.solid_layer;
  const Scene<2> scene = permeable ? permeable_slope_scene(parameters) : uniform_slope_scene(wave);
  Options options;
  flags.apply(options);
  Simulation<2> simulation(scene, options);
  const double end_time = run_options.end_time >= 0 ? run_options.end_time : scene.end_time;

  BreakerProbes where;
  where.l0 = scene.l0;
  where.slope.toe = slope_toe(wave);
  where.slope.slope = wave.slope;
  where.slope.floor = scene.tank.lo[1];
  where.slope.still_water_level = wave.depth;
  where.gauge = where.slope.toe - 0.1;  // over the flat bed, 10 cm before the toe
  where.x_end = scene.tank.hi[0];
  const auto stroke = piston_motion<2>(*scene.moving_walls[0].wave, 9.81, 1e-3);

  std::filesystem::create_directories(run_options.output);
  AsyncFrameWriter<2> vtk(run_options.output, "particles");
  const auto csv_path = std::filesystem::path(run_options.output) / "waves.csv";
  std::ofstream csv(csv_path);
  if (!csv)
    throw InputError("--output", run_options.output, csv_path.string() + " could not be opened");
  csv.precision(8);
  csv << "t,dt,cg_iterations,cg_converged,kinetic,potential,volume_drift,fluid,piston_x,"
         "gauge_eta,run_up,highest,bore,jet_x,jet_z\n";
  std::vector<BreakerSample> record;
  auto probe = [&](const StepReport* report) {
    const auto view = simulation.particles();
    const double t = simulation.time();
    const BreakerSample sample = sample_breaker(view, t, where);
    record.push_back(sample);
    const auto energies = fluid_energies(view, scene.fluid.density, scene.l0, scene.gravity);
    csv << t << ',' << (report ? report->dt : 0.0) << ','
        << (report ? report->solver.iterations : 0) << ','
        << (report ? report->solver.converged : 1) << ',' << energies.kinetic << ','
        << energies.potential << ',' << volume_drift(view, simulation.constants().n0_number_density)
        << ',' << simulation.counts().fluid << ',' << motion_at<2>(stroke, t).displacement[0] << ','
        << sample.gauge_elevation << ',' << sample.run_up << ',' << sample.highest << ','
        << sample.bore << ',';
    if (sample.jet)
      csv << (*sample.jet)[0] << ',' << (*sample.jet)[1] << '\n';
    else
      csv << ",\n";
  };

  const auto counts = simulation.counts();
  std::cerr << "mps_run: " << scene.name << (run_options.solid_layer ? " (layer solid)" : "")
            << ", l0 = " << scene.l0 << " m, " << counts.fluid << " fluid + " << counts.wall
            << " wall + " << counts.dummy << " dummy particles, " << end_time << " s simulated -> "
            << run_options.output << "/\n";
  const double probe_interval = 0.01;
  runner::PeriodicSchedule probe_rows(probe_interval), frames(run_options.output_interval);
  if (run_options.output_interval > 0)
    vtk.submit(0.0, simulation.particles());
  probe(nullptr);
  const auto start = std::chrono::steady_clock::now();
  TenthsProgress progress(end_time, run_options.quiet);
  simulation.advance_to(end_time, [&](const StepReport& report) {
    if (probe_rows.due(report.time))
      probe(&report);
    if (frames.due(report.time))
      vtk.submit(report.time, simulation.particles());
    progress.step(report);
  });
  vtk.finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const BreakerSummary summary = summarize_breaker(record);
  const double drift =
      volume_drift(simulation.particles(), simulation.constants().n0_number_density);
  std::ofstream out(std::filesystem::path(run_options.output) / "summary.csv");
  out.precision(8);
  out << "key,value\n"
      << "scene," << scene.name << (run_options.solid_layer ? "_solid_layer" : "") << '\n'
      << "l0," << scene.l0 << "\nfluid," << counts.fluid << "\nwall," << counts.wall << "\ndummy,"
      << counts.dummy << "\ntarget_height," << wave.wave_height << "\ndepth," << wave.depth
      << "\ngauge_x," << where.gauge << "\ntoe_x," << where.slope.toe << "\nstroke,"
      << stroke.displacement.back()[0] << "\nwave_height," << summary.wave_height << "\nbroke,"
      << summary.broke << "\nbreaking_time," << summary.breaking_time << "\nbreaking_x,"
      << summary.breaking_x << "\nbreaking_z," << summary.breaking_z << "\nrun_up,"
      << summary.run_up << "\nsecondary_jet," << summary.secondary_jet << "\nbore_front,"
      << summary.bore_front << "\nfinal_volume_drift," << drift << "\nsteps,"
      << simulation.step_count() << "\nwall_seconds," << wall << '\n';
  std::cout << "summary: " << scene.name << (run_options.solid_layer ? " (layer solid)" : "")
            << "\n  particles       " << counts.fluid << " fluid, " << counts.wall << " wall, "
            << counts.dummy << " dummy\n  piston stroke   " << stroke.displacement.back()[0]
            << " m\n  wave height     " << summary.wave_height << " m at x = " << where.gauge
            << " (target " << wave.wave_height << ")\n  breaking        "
            << (summary.broke ? "" : "none; ") << "t = " << summary.breaking_time
            << " s at x = " << summary.breaking_x << " m, z = " << summary.breaking_z
            << " m\n  run-up          " << summary.run_up << " m\n  secondary jet   "
            << summary.secondary_jet << " m\n  bore front      " << summary.bore_front
            << " m\n  volume drift    " << drift << "\n  steps           "
            << simulation.step_count() << " in " << wall << " s\n";
  return 0;
}

}  // namespace mps::runner
