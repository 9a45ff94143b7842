/// @brief mps_scene_bench: runs the reference cases end to end through the public API and
/// prints one table row per case and thread count: particles by kind, steps, simulated and
/// wall time, throughput, CG iterations, the share of wall time per stage, peak memory and how
/// deep the fluid reached past the tank's faces.
///
///   mps_scene_bench [--case 2d|3d|all] [--threads N[,M...]] [--repeat K] [--end-time T]
///                   [--output-interval T [--output DIR]] [--csv FILE]
///                   [--set KEY=VALUE ...] [the option table's short flags, --help lists them]
///
/// Reference cases (docs/performance.md):
///   2d  tank 1.0 x 0.6 m, water column 0.25 x 0.5 m at the left wall, l0 = 0.005 m, fixed
///       dt = 2e-4 s, 0.2 s simulated, re = 2.1 l0 (number density, gradient), 3.1 l0
///       (Laplacian), PCG to a relative residual of 1e-8.
///   3d  tank 4 (x) x 3 (y) x 1.5 (z, up) m, a 1 x 1 x 1 m column at the left wall (x = 0),
///       centred across the width, l0 = 0.025 m (64,000 fluid particles), CFL-driven dt
///       (default options), 0.5 s simulated.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "../samples/common/command_line.hpp"
#include "mps/mps.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Arguments {
  std::string which = "all";
  std::vector<int> threads{0};
  int repeat = 1;
  double end_time = -1;        // < 0: the case's own
  double output_interval = 0;  // 0: no output
  std::string output = "scene_bench_out";
  std::string csv;
  long long trace_particle = -1;  // fluid particle id traced on stderr at every step; -1: none
};

/// One run's measurements.
struct Result {
  std::string name;
  int threads = 0;
  mps::ParticleCounts counts;
  std::size_t steps = 0;
  double simulated = 0;
  double wall = 0;
  double cg_mean = 0;
  int cg_max = 0;
  std::size_t unconverged = 0;
  mps::StageTimes stages;
  double output = 0;
  std::size_t frames = 0;
  double cpu = 0;  // user + system CPU seconds of the process during the run
  double peak_mib = 0;
  std::size_t neighbor_builds = 0;
  std::size_t walls_listed = 0;  // wall particles holding a neighbour list at the end
  double unknowns_mean = 0;      // pressure unknowns per step (StepReport::pressure_unknowns)
  /// Deepest fluid centre past a face of the tank (a side or the floor) after any step, in l0;
  /// negative when none reached a face. Half a spacing is the wall layer's centre line.
  double deepest_reach = -std::numeric_limits<double>::infinity();
  std::size_t wall_crossings = 0;  // fluid put back on a wall's face (StepReport::wall_crossings)
};

/// The deepest fluid centre past the tank's sides and floor, in l0 (the open top excluded).
template <int Dim>
double deepest_reach(const mps::Simulation<Dim>& simulation) {
  const auto particles = simulation.particles();
  const mps::Box<Dim>& tank = simulation.scene().tank;
  double deepest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind[i] != mps::ParticleKind::fluid)
      continue;
    for (int d = 0; d < Dim; ++d) {
      const double x = particles.position[d][i];
      deepest = std::max(deepest, tank.lo[d] - x);
      if (d + 1 < Dim)
        deepest = std::max(deepest, x - tank.hi[d]);
    }
  }
  return deepest / simulation.scene().l0;
}

/// One line on stderr for the fluid particle `id` after a step: position, velocity, pressure,
/// n*, surface condition, and its nearest wall particle (distance in l0, largest wall pressure
/// within re_number_density): what a wall does to a particle that reaches it.
template <int Dim>
void trace_particle(const mps::Simulation<Dim>& simulation, const mps::StepReport& report,
                    long long id) {
  const auto particles = simulation.particles();
  std::size_t me = particles.size();
  for (std::size_t i = 0; i < particles.size() && me == particles.size(); ++i) {
    if (particles.id[i] == static_cast<std::uint32_t>(id))
      me = i;
  }
  if (me == particles.size())
    return;
  const double l0 = simulation.scene().l0;
  const double re = simulation.options().re_number_density * l0;
  double nearest = std::numeric_limits<double>::infinity(), wall_pressure = 0;
  for (std::size_t j = 0; j < particles.size(); ++j) {
    if (particles.kind[j] != mps::ParticleKind::wall)
      continue;
    double r2 = 0;
    for (int d = 0; d < Dim; ++d) {
      const double delta = particles.position[d][j] - particles.position[d][me];
      r2 += delta * delta;
    }
    nearest = std::min(nearest, std::sqrt(r2));
    if (r2 < re * re)
      wall_pressure = std::max(wall_pressure, particles.pressure[j]);
  }
  std::cerr << "trace step " << report.step << " t " << report.time << " x";
  for (int d = 0; d < Dim; ++d)
    std::cerr << ' ' << particles.position[d][me];
  std::cerr << " u";
  for (int d = 0; d < Dim; ++d)
    std::cerr << ' ' << particles.velocity[d][me];
  std::cerr << " p " << particles.pressure[me] << " n " << particles.number_density[me]
            << " surface " << (particles.condition[me] == mps::PressureCondition::free_surface)
            << " nearest_wall_l0 " << nearest / l0 << " wall_p_max " << wall_pressure << "\n";
}

[[noreturn]] void fail(const std::string& message) {
  std::cerr << "mps_scene_bench: " << message << "\n";
  std::exit(2);
}

void add_flags(CLI::App& app, Arguments& args) {
  app.description(
      "Runs the reference cases end to end and prints a table row per case and thread count. "
      "The numerical options (--set KEY=VALUE, the short flags) apply to both cases on top of "
      "their own: the 2d case has a fixed dt (time_step.cfl = 0), the 3d case the defaults.");
  app.add_option("--case", args.which, "reference case(s) to run (default all)")
      ->check(CLI::IsMember({"2d", "3d", "all"}));
  app.add_option("--threads", args.threads,
                 "worker threads, a comma list runs each (default 0 = all cores)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  app.add_option("--repeat", args.repeat,
                 "runs per case and thread count; the row is the median wall time")
      ->check(CLI::PositiveNumber);
  app.add_option("--end-time", args.end_time,
                 "simulated time [s] instead of the case's (2d 0.2 s, 3d 0.5 s)")
      ->check(CLI::PositiveNumber);
  app.add_option("--output-interval", args.output_interval,
                 "write VTK frames every T simulated seconds (timed as output)")
      ->check(CLI::PositiveNumber);
  app.add_option("--output", args.output, "folder of the VTK frames (default scene_bench_out)");
  app.add_option("--csv", args.csv, "also write the table as CSV to FILE");
  app.add_option("--trace-particle", args.trace_particle,
                 "print the fluid particle with this id after every step on stderr (position, "
                 "velocity, pressure, n*, its nearest wall particle)")
      ->check(CLI::Range(0LL, 4294967295LL));
}

/// 2D: a column 0.25 m wide and 0.5 m high in a 1 m x 0.6 m tank, l0 = 5 mm (5,000 fluid
/// particles).
mps::Scene<2> scene_2d() {
  mps::Scene<2> scene;
  scene.name = "2d";
  scene.l0 = 0.005;
  scene.gravity = {0.0, -9.81};
  scene.tank.hi = {1.0, 0.6};
  scene.fluid_blocks.push_back(mps::Box<2>{{0.0, 0.0}, {0.25, 0.5}});
  scene.end_time = 0.2;
  return scene;
}

mps::Options options_2d() {
  mps::Options options;
  options.re_number_density = 2.1;
  options.re_laplacian = 3.1;
  options.time_step.cfl = 0;  // fixed dt = dt_max
  options.time_step.dt_max = 2e-4;
  return options;
}

/// 3D: a 1 m cube of water at the left wall of a 4 x 3 x 1.5 m tank (z up).
mps::Scene<3> scene_3d() {
  mps::Scene<3> scene;
  scene.name = "3d";
  scene.l0 = 0.025;
  scene.gravity = {0.0, 0.0, -9.81};
  scene.tank.hi = {4.0, 3.0, 1.5};
  scene.fluid_blocks.push_back(mps::Box<3>{{0.0, 1.0, 0.0}, {1.0, 2.0, 1.0}});
  scene.end_time = 0.5;
  return scene;
}

mps::Options options_3d() {
  return mps::Options{};
}

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double peak_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

template <int Dim>
Result run_once(const mps::Scene<Dim>& scene, mps::Options options, const Arguments& args,
                int threads) {
  options.threads = threads;
  mps::Simulation<Dim> simulation(scene, options);
  Result result;
  result.name = scene.name;
  result.threads = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  result.counts = simulation.counts();
  const double end_time = args.end_time > 0 ? args.end_time : scene.end_time;

  std::optional<mps::VtkSeriesWriter> vtk;
  double next_frame = 0;
  std::size_t cg_total = 0, unknowns_total = 0;
  const double cpu_start = cpu_seconds();
  const auto start = Clock::now();
  auto write_frame = [&](double t) {
    const auto before = Clock::now();
    vtk->write_frame(t, simulation.particles());
    result.output += std::chrono::duration<double>(Clock::now() - before).count();
  };
  if (args.output_interval > 0) {
    vtk.emplace(
        std::filesystem::path(args.output) / (scene.name + "_t" + std::to_string(result.threads)),
        "particles");
    write_frame(0.0);
    next_frame = args.output_interval;
  }
  simulation.advance_to(end_time, [&](const mps::StepReport& report) {
    cg_total += static_cast<std::size_t>(report.solver.iterations);
    unknowns_total += report.pressure_unknowns;
    result.cg_max = std::max(result.cg_max, report.solver.iterations);
    result.unconverged += report.solver.converged ? 0 : 1;
    result.neighbor_builds += report.neighbor_builds;
    const auto& s = report.seconds;
    result.stages.neighbors += s.neighbors;
    result.stages.explicit_forces += s.explicit_forces;
    result.stages.collision += s.collision;
    result.stages.number_density += s.number_density;
    result.stages.pressure_solve += s.pressure_solve;
    result.stages.correction += s.correction;
    result.stages.checks += s.checks;
    result.deepest_reach = std::max(result.deepest_reach, deepest_reach(simulation));
    result.wall_crossings += report.wall_crossings;
    if (args.trace_particle >= 0)
      trace_particle(simulation, report, args.trace_particle);
    if (vtk && report.time >= next_frame - 1e-12) {
      write_frame(report.time);
      while (next_frame <= report.time + 1e-12)
        next_frame += args.output_interval;
    }
  });
  result.wall = std::chrono::duration<double>(Clock::now() - start).count();
  result.cpu = cpu_seconds() - cpu_start;
  result.steps = simulation.step_count();
  result.simulated = simulation.time();
  result.cg_mean = result.steps ? double(cg_total) / double(result.steps) : 0.0;
  result.unknowns_mean = result.steps ? double(unknowns_total) / double(result.steps) : 0.0;
  result.frames = vtk ? vtk->frames() : 0;
  result.peak_mib = peak_mib();
  result.walls_listed = simulation.neighbor_statistics().listed.wall;
  return result;
}

/// K runs; the one with the median wall time (lower median for even K).
template <int Dim>
Result run_median(const mps::Scene<Dim>& scene, const mps::Options& options, const Arguments& args,
                  int threads) {
  std::vector<Result> runs;
  for (int k = 0; k < args.repeat; ++k) {
    runs.push_back(run_once<Dim>(scene, options, args, threads));
    std::cerr << "mps_scene_bench: " << scene.name << ", threads " << runs.back().threads
              << ", run " << k + 1 << "/" << args.repeat << ": " << runs.back().wall << " s wall, "
              << runs.back().steps << " steps\n";
  }
  std::sort(runs.begin(), runs.end(),
            [](const Result& a, const Result& b) { return a.wall < b.wall; });
  Result median = runs[(runs.size() - 1) / 2];
  median.peak_mib = peak_mib();
  return median;
}

struct Column {
  const char* header;
  int width;
};

const Column columns[] = {
    {"case", 4},        {"thr", 3},      {"fluid", 7},    {"wall", 6},   {"dummy", 7},
    {"total", 7},       {"steps", 6},    {"sim_s", 6},    {"wall_s", 8}, {"cpu_s", 8},
    {"pstep/s", 9},     {"wall/sim", 8}, {"cg_mean", 7},  {"cg_max", 6}, {"builds", 6},
    {"neigh%", 6},      {"expl%", 5},    {"coll%", 5},    {"ndens%", 6}, {"press%", 6},
    {"corr%", 5},       {"check%", 6},   {"out%", 5},     {"other%", 6}, {"peak_MiB", 8},
    {"wall_lists", 10}, {"unknowns", 8}, {"reach_l0", 8}, {"held", 4},
};

std::vector<std::string> cells_of(const Result& r) {
  auto fixed = [](double v, int digits) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", digits, v);
    return std::string(text);
  };
  auto sci = [](double v) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", v);
    return std::string(text);
  };
  const double wall = std::max(r.wall, 1e-300);
  auto share = [&](double seconds) { return fixed(100.0 * seconds / wall, 1); };
  const double other = r.wall - r.stages.total() - r.output;
  return {r.name,
          std::to_string(r.threads),
          std::to_string(r.counts.fluid),
          std::to_string(r.counts.wall),
          std::to_string(r.counts.dummy),
          std::to_string(r.counts.total()),
          std::to_string(r.steps),
          fixed(r.simulated, 3),
          fixed(r.wall, 2),
          fixed(r.cpu, 2),
          sci(double(r.steps) * double(r.counts.total()) / wall),
          fixed(r.wall / std::max(r.simulated, 1e-300), 1),
          fixed(r.cg_mean, 1),
          std::to_string(r.cg_max),
          std::to_string(r.neighbor_builds),
          share(r.stages.neighbors),
          share(r.stages.explicit_forces),
          share(r.stages.collision),
          share(r.stages.number_density),
          share(r.stages.pressure_solve),
          share(r.stages.correction),
          share(r.stages.checks),
          share(r.output),
          share(other),
          fixed(r.peak_mib, 0),
          std::to_string(r.walls_listed),
          fixed(r.unknowns_mean, 0),
          fixed(r.deepest_reach, 2),
          std::to_string(r.wall_crossings)};
}

/// One line of right-aligned cells, each padded to its column's width.
void print_row(const std::vector<std::string>& cells, std::ostream& out) {
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const int pad = std::max(0, columns[k].width - static_cast<int>(cells[k].size()));
    out << (k == 0 ? "" : " ") << std::string(static_cast<std::size_t>(pad), ' ') << cells[k];
  }
  out << "\n";
}

void print_table(const std::vector<Result>& results, std::ostream& out) {
  std::vector<std::string> headers;
  for (const auto& c : columns)
    headers.emplace_back(c.header);
  print_row(headers, out);
  for (const auto& r : results)
    print_row(cells_of(r), out);
}

void write_csv(const std::vector<Result>& results, const std::string& file) {
  std::ofstream out(file);
  if (!out)
    fail("--csv: cannot write " + file);
  out << "case,threads,fluid,wall,dummy,total,steps,simulated_s,wall_s,cpu_s,particle_steps_per_s,"
         "wall_s_per_simulated_s,cg_mean,cg_max,cg_unconverged_steps,neighbor_builds,neighbors_s,"
         "explicit_forces_s,"
         "collision_s,number_density_s,pressure_solve_s,correction_s,checks_s,output_s,other_s,"
         "frames,peak_rss_mib,walls_listed,pressure_unknowns_mean,deepest_wall_reach_l0,"
         "wall_crossings\n";
  out.precision(9);
  for (const auto& r : results) {
    const double other = r.wall - r.stages.total() - r.output;
    out << r.name << ',' << r.threads << ',' << r.counts.fluid << ',' << r.counts.wall << ','
        << r.counts.dummy << ',' << r.counts.total() << ',' << r.steps << ',' << r.simulated << ','
        << r.wall << ',' << r.cpu << ','
        << double(r.steps) * double(r.counts.total()) / std::max(r.wall, 1e-300) << ','
        << r.wall / std::max(r.simulated, 1e-300) << ',' << r.cg_mean << ',' << r.cg_max << ','
        << r.unconverged << ',' << r.neighbor_builds << ',' << r.stages.neighbors << ','
        << r.stages.explicit_forces << ',' << r.stages.collision << ',' << r.stages.number_density
        << ',' << r.stages.pressure_solve << ',' << r.stages.correction << ',' << r.stages.checks
        << ',' << r.output << ',' << other << ',' << r.frames << ',' << r.peak_mib << ','
        << r.walls_listed << ',' << r.unknowns_mean << ',' << r.deepest_reach << ','
        << r.wall_crossings << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  const auto command_line =
      mps::cli::make_app("mps_scene_bench: the reference cases end to end", "mps_scene_bench");
  CLI::App& app = *command_line;
  Arguments args;
  add_flags(app, args);
  const mps::cli::OptionFlags flags(app, {"threads"});
  if (const auto code = mps::cli::parse(app, flags, argc, argv))
    return *code;
  return mps::cli::exit_code_of("mps_scene_bench", [&] {
    std::vector<Result> results;
    mps::Options options_two = options_2d(), options_three = options_3d();
    flags.apply(options_two);
    flags.apply(options_three);
    if (args.which == "2d" || args.which == "all") {
      for (int t : args.threads)
        results.push_back(run_median<2>(scene_2d(), options_two, args, t));
    }
    if (args.which == "3d" || args.which == "all") {
      for (int t : args.threads)
        results.push_back(run_median<3>(scene_3d(), options_three, args, t));
    }
    print_table(results, std::cout);
    if (!args.csv.empty())
      write_csv(results, args.csv);
    return 0;
  });
}
