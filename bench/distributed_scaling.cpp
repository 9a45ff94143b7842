/// @brief mps_distributed_bench: the dam break stepped across the ranks of an MPI launch, for the
/// scaling tables of docs/scaling.md. Prints one row: ranks, particles, the largest rank's own
/// particles, ghosts per own particle, wall seconds per step (the slowest rank's), CG
/// iterations, halo messages and bytes per step, reductions per CG iteration, the balance; and
/// each rank's stage times and its busy time against its time in MPI (waits included).
///   mpirun -np N mps_distributed_bench [--dim 3] [--resolution 20] [--depth-scale 1]
///       [--steps 100] [--threads 1] [--preconditioner automatic|rank_blocks|boomeramg|multigrid]
///       [--set KEY=VALUE]... [--one-process]
/// --depth-scale k makes the 3D tank and column k times deeper (k times the particles, the same
/// flow): the weak-scaling case. --one-process also times mps::Simulation on the same scene
/// (one rank only): the distributed path's own cost.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "distributed/distributed_simulation.hpp"
#include "mps/mps.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct BenchArguments {
  int dim = 3;
  double resolution = 20;
  double depth_scale = 1;
  int steps = 100;
  int threads = 1;
  bool one_process = false;
  std::string preconditioner = "automatic";
  std::vector<std::pair<std::string, std::string>> settings;  ///< --set KEY=VALUE
};

BenchArguments parse(int argc, char** argv) {
  BenchArguments arguments;
  for (int k = 1; k < argc; ++k) {
    const std::string flag = argv[k];
    const auto value = [&]() -> std::string {
      if (k + 1 >= argc)
        throw std::invalid_argument(flag + ": a value is missing");
      return argv[++k];
    };
    if (flag == "--dim")
      arguments.dim = std::stoi(value());
    else if (flag == "--resolution")
      arguments.resolution = std::stod(value());
    else if (flag == "--depth-scale")
      arguments.depth_scale = std::stod(value());
    else if (flag == "--steps")
      arguments.steps = std::stoi(value());
    else if (flag == "--threads")
      arguments.threads = std::stoi(value());
    else if (flag == "--set") {
      const std::string setting = value();
      const auto equals = setting.find('=');
      if (equals == std::string::npos)
        throw std::invalid_argument("--set " + setting + ": expected KEY=VALUE");
      arguments.settings.emplace_back(setting.substr(0, equals), setting.substr(equals + 1));
    } else if (flag == "--preconditioner")
      arguments.preconditioner = value();
    else if (flag == "--one-process")
      arguments.one_process = true;
    else
      throw std::invalid_argument(flag + ": unknown flag");
  }
  if (arguments.dim != 2 && arguments.dim != 3)
    throw std::invalid_argument("--dim " + std::to_string(arguments.dim) + ": 2 or 3");
  return arguments;
}

template <int Dim>
void run(const mps::distributed::Communicator& comm, const BenchArguments& arguments) {
  mps::DamBreakParameters parameters;
  parameters.resolution = arguments.resolution;
  parameters.depth *= arguments.depth_scale;
  const auto scene = mps::dam_break_scene<Dim>(parameters);
  mps::Options options;
  options.threads = arguments.threads;
  mps::set_option(options, "distributed.preconditioner", arguments.preconditioner);
  for (const auto& [key, value] : arguments.settings)
    mps::set_option(options, key, value);
  double one_process_seconds = 0;
  mps::StageTimes one_process_stages;
  const auto add = [](mps::StageTimes& sum, const mps::StageTimes& step) {
    sum.neighbors += step.neighbors;
    sum.explicit_forces += step.explicit_forces;
    sum.collision += step.collision;
    sum.number_density += step.number_density;
    sum.pressure_solve += step.pressure_solve;
    sum.correction += step.correction;
    sum.checks += step.checks;
  };
  if (arguments.one_process && comm.size() == 1) {
    mps::Simulation<Dim> simulation(scene, options);
    const auto start = Clock::now();
    for (int s = 0; s < arguments.steps; ++s)
      add(one_process_stages, simulation.step().seconds);
    one_process_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  }
  mps::distributed::DistributedSimulation<Dim> simulation(comm, scene, options);
  const auto before = simulation.counts();
  comm.barrier();
  const double mpi_before = comm.seconds_in_mpi();
  const auto start = Clock::now();
  double iterations = 0;
  mps::StageTimes stages;
  for (int s = 0; s < arguments.steps; ++s) {
    const mps::StepReport report = simulation.step();
    iterations += report.solver.iterations;
    add(stages, report.seconds);
  }
  const double own_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const double mpi_seconds = comm.seconds_in_mpi() - mpi_before;
  const double seconds = comm.max(own_seconds);
  const auto after = simulation.counts();
  const double steps = arguments.steps;
  const std::uint64_t total = after.total;
  const double owned_max = comm.max(static_cast<double>(after.owned));
  const std::uint64_t owned = comm.sum(std::uint64_t{after.owned});
  const std::uint64_t ghosts = comm.sum(std::uint64_t{after.ghosts});
  const std::uint64_t messages =
      comm.sum(std::uint64_t{after.halo_messages - before.halo_messages});
  const std::uint64_t bytes = comm.sum(std::uint64_t{after.halo_bytes - before.halo_bytes +
                                                     after.cg_halo_bytes - before.cg_halo_bytes});
  const double reductions = static_cast<double>(after.cg_reductions - before.cg_reductions);
  const double cg = static_cast<double>(after.cg_iterations - before.cg_iterations);
  const auto print_stages = [&](const std::string& what, const mps::StageTimes& t) {
    std::printf(
        "  %s ms per step: neighbours %.2f explicit %.2f collision %.2f density %.2f "
        "pressure %.2f correction %.2f checks %.2f\n",
        what.c_str(), 1e3 * t.neighbors / steps, 1e3 * t.explicit_forces / steps,
        1e3 * t.collision / steps, 1e3 * t.number_density / steps, 1e3 * t.pressure_solve / steps,
        1e3 * t.correction / steps, 1e3 * t.checks / steps);
  };
  // Each rank's stage times (waits for the others included), in rank order.
  for (int r = 0; r < comm.size(); ++r) {
    comm.barrier();
    if (r == comm.rank()) {
      print_stages("rank " + std::to_string(r) + " (" + std::to_string(after.owned) + " own)",
                   stages);
      std::printf("  rank %d ms per step: busy %.2f in MPI %.2f (waits included)\n", r,
                  1e3 * (own_seconds - mpi_seconds) / arguments.steps,
                  1e3 * mpi_seconds / arguments.steps);
      mps::StageTimes busy = after.busy;
      for (const auto stage : {&mps::StageTimes::neighbors, &mps::StageTimes::explicit_forces,
                               &mps::StageTimes::collision, &mps::StageTimes::number_density,
                               &mps::StageTimes::pressure_solve, &mps::StageTimes::correction})
        busy.*stage -= before.busy.*stage;
      print_stages("rank " + std::to_string(r) + " busy", busy);
      std::fflush(stdout);
    }
  }
  comm.barrier();
  if (comm.rank() != 0)
    return;
  std::printf(
      "%dD ranks %d threads %d particles %llu own_max %.0f ghosts_per_own %.3f steps %d "
      "s_per_step %.5f cg_iterations %.2f halo_messages_per_step %.1f "
      "halo_MB_per_step %.3f reductions_per_iteration %.2f imbalance %.3f",
      Dim, comm.size(), arguments.threads, static_cast<unsigned long long>(total), owned_max,
      double(ghosts) / double(owned), arguments.steps, seconds / steps, iterations / steps,
      double(messages) / steps, double(bytes) / steps / 1e6, cg > 0 ? reductions / cg : 0.0,
      after.imbalance);
  if (one_process_seconds > 0)
    std::printf(" one_process_s_per_step %.5f", one_process_seconds / steps);
  std::printf("\n");
  if (one_process_seconds > 0)
    print_stages("one process", one_process_stages);
}

}  // namespace

int main(int argc, char** argv) {
  mps::distributed::MpiSession mpi(argc, argv);
  const mps::distributed::Communicator comm;
  try {
    const BenchArguments arguments = parse(argc, argv);
    if (arguments.dim == 2)
      run<2>(comm, arguments);
    else
      run<3>(comm, arguments);
  } catch (const std::exception& error) {
    if (comm.rank() == 0)
      std::fprintf(stderr, "mps_distributed_bench: %s\n", error.what());
    return 2;
  }
  return 0;
}
