/// @brief The distributed run loop: frames as pieces, probe rows and the summary on rank 0.
#include "distributed_run.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <variant>

#include "distributed/distributed_output.hpp"
#include "distributed/distributed_simulation.hpp"
#include "mps/mps.hpp"
#include "periodic_schedule.hpp"
#include "run_summary.hpp"
#include "step_tally.hpp"

namespace mps::runner {
namespace {

using Clock = std::chrono::steady_clock;

template <int Dim>
ParticleCounts global_counts(const distributed::DistributedSimulation<Dim>& simulation) {
  const ParticleView<Dim> own = simulation.own_particles();
  std::vector<std::uint64_t> by_kind(3, 0);
  for (std::size_t i = 0; i < own.size(); ++i)
    ++by_kind[own.kind[i] == ParticleKind::fluid ? 0 : own.kind[i] == ParticleKind::dummy ? 2 : 1];
  const auto total = simulation.communicator().sum(std::span<const std::uint64_t>(by_kind));
  return ParticleCounts{total[0], total[1], total[2]};
}

template <int Dim>
int run(const distributed::Communicator& comm, const SceneFile<Dim>& file,
        const RunOptions& run_options, const cli::OptionFlags& flags) {
  const Scene<Dim>& scene = file.scene;
  Options options = file.options;
  flags.apply(options);
  distributed::DistributedSimulation<Dim> simulation(comm, scene, options);
  if (!run_options.restart.empty())
    simulation.restore_checkpoint(run_options.restart);
  const bool root = comm.rank() == 0;
  const auto [end_time, folder, frame_interval] = run_targets(file, run_options);
  if (root)
    std::filesystem::create_directories(folder);
  distributed::DistributedFrameWriter vtk(comm, folder, "particles");
  const auto csv_path = folder / "probes.csv";
  std::ofstream csv;
  if (root) {
    csv.open(csv_path);
    if (!csv)
      throw InputError("--output", folder.string(), csv_path.string() + " could not be opened");
    csv.precision(10);
  }
  ProbeRecorder<Dim> probes(file.probes, scene, simulation.constants().n0_number_density);
  if (root) {
    csv << "t,dt,cg_iterations,cg_converged,cg_residual";
    for (const auto& column : probes.columns())
      csv << ',' << column;
    csv << '\n';
  }
  // The probes read the whole run's particles: gathered on rank 0 where a probe reads them.
  const bool observe_every_step = !file.probes.empty();
  auto record = [&](const StepReport* report, const ParticleStore<Dim>& gathered) {
    if (!root)
      return;
    csv << simulation.time() << ',' << (report ? report->dt : 0.0) << ','
        << (report ? report->solver.iterations : 0) << ','
        << (report ? report->solver.converged : 1) << ','
        << (report ? report->solver.relative_residual : 0.0);
    for (const double value : probes.sample(gathered.view(), simulation.time()))
      csv << ',' << value;
    csv << '\n';
  };

  const ParticleCounts counts = global_counts(simulation);
  if (root) {
    std::cerr << "mps_run: " << scene.name << " on " << comm.size() << " ranks, l0 = " << scene.l0
              << " m, " << counts.fluid << " fluid + " << counts.wall << " wall + " << counts.dummy
              << " dummy particles, " << end_time << " s simulated -> " << folder.string() << "/\n";
  }
  const double start_time = simulation.time();
  PeriodicSchedule frames(frame_interval, start_time);
  PeriodicSchedule rows(file.output.probe_interval, start_time);
  PeriodicSchedule checkpoints(run_options.checkpoint_interval, start_time);
  const auto checkpoint_path = folder / "checkpoint.mpsckpt";
  if (frame_interval > 0)
    vtk.write_frame(start_time, simulation);
  record(nullptr, distributed::gather_particles(simulation));
  StepTally tally;
  const auto start = Clock::now();
  const double tolerance = 1e-9 * options.time_step.dt_max;
  while (simulation.time() < end_time - tolerance) {
    const StepReport report = simulation.step();
    tally.add(report);
    const bool row_due = file.output.probe_interval <= 0 || rows.due(report.time);
    if (observe_every_step || row_due) {
      const ParticleStore<Dim> gathered = distributed::gather_particles(simulation);
      if (root)
        probes.observe_step(gathered.view(), report.time - report.dt, report.time);
      if (row_due)
        record(&report, gathered);
    }
    if (frames.due(report.time))
      vtk.write_frame(report.time, simulation);
    if (checkpoints.due(report.time))
      simulation.write_checkpoint(checkpoint_path);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const std::size_t steps = simulation.step_count();
  const distributed::SubdomainCounts subdomains = simulation.counts();
  const std::uint64_t ghosts = comm.sum(std::uint64_t{subdomains.ghosts});
  if (!root)
    return 0;
  std::ofstream summary(folder / "summary.csv");
  summary.precision(10);
  begin_summary(summary, std::cout,
                RunSummary{scene.name,
                           " on " + std::to_string(comm.size()) + " ranks",
                           scene.l0,
                           counts,
                           ", " + std::to_string(ghosts) + " ghost copies",
                           steps,
                           simulation.time(),
                           wall,
                           {{"ranks", std::to_string(comm.size())},
                            {"ghosts", std::to_string(ghosts)},
                            {"imbalance", std::to_string(subdomains.imbalance)}}});
  tally.write_summary(std::cout, steps);
  end_summary(summary, std::cout, probes, folder, vtk.frames(), vtk.collection_path(), csv_path,
              run_options.checkpoint_interval > 0 ? checkpoint_path : std::filesystem::path());
  return 0;
}

}  // namespace

int run_scene_distributed(const distributed::Communicator& comm, const AnySceneFile& file,
                          const RunOptions& run_options, const cli::OptionFlags& flags) {
  return std::visit([&](const auto& loaded) { return run(comm, loaded, run_options, flags); },
                    file);
}

}  // namespace mps::runner
