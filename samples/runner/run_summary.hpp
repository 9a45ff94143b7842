/// @brief What both run loops (scene_run.cpp, distributed_run.cpp) report when a run ends:
/// summary.csv's rows and the printed summary, the probes' record figures and sensors.csv.
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "mps/mps.hpp"

namespace mps::runner {

struct RunSummary {
  std::string scene;
  std::string where;  ///< after the scene's name in the printed title ("", " on 2 ranks")
  double l0 = 0;
  ParticleCounts counts;
  std::string more_particles;  ///< after the counts ("", ", 310 ghost copies")
  std::size_t steps = 0;
  double end_time = 0;
  double wall_seconds = 0;
  std::vector<std::pair<std::string, std::string>> rows;  ///< more rows of summary.csv
};

/// summary.csv's first rows into `csv`, the summary's first lines into `out`.
inline void begin_summary(std::ostream& csv, std::ostream& out, const RunSummary& run) {
  csv << "key,value\nscene," << run.scene << "\nl0," << run.l0 << "\nfluid," << run.counts.fluid
      << "\nwall," << run.counts.wall << "\ndummy," << run.counts.dummy << "\nsteps," << run.steps
      << "\nend_time," << run.end_time << "\nwall_seconds," << run.wall_seconds << '\n';
  for (const auto& [key, value] : run.rows)
    csv << key << ',' << value << '\n';
  out << "summary: " << run.scene << run.where << "\n"
      << "  particles      " << run.counts.fluid << " fluid, " << run.counts.wall << " wall, "
      << run.counts.dummy << " dummy (" << run.counts.total() << ")" << run.more_particles << "\n"
      << "  steps          " << run.steps << " to t = " << run.end_time << " s\n"
      << "  wall time      " << run.wall_seconds << " s\n"
      << "  particle-steps "
      << double(run.steps * run.counts.total()) / std::max(run.wall_seconds, 1e-9) << " per s\n";
}

/// The probes' record figures (rows and lines), sensors.csv in `folder` where a probe sampled
/// sensors, and the lines naming the output and the checkpoint (empty: none).
template <int Dim>
void end_summary(std::ostream& csv, std::ostream& out, const ProbeRecorder<Dim>& probes,
                 const std::filesystem::path& folder, std::size_t frames,
                 const std::filesystem::path& collection, const std::filesystem::path& csv_path,
                 const std::filesystem::path& checkpoint) {
  for (const auto& [key, value] : probes.summary()) {
    csv << key << ',' << value << '\n';
    out << "  " << key << ' ' << value << '\n';
  }
  const auto sensors = probes.sensor_samples();
  if (!sensors.empty()) {
    std::ofstream sensor_csv(folder / "sensors.csv");
    sensor_csv.precision(10);
    sensor_csv << "sensor,begin,end,pressure\n";
    for (const auto& [name, samples] : sensors)
      for (const SensorSample& s : samples)
        sensor_csv << name << ',' << s.begin << ',' << s.end << ',' << s.pressure << '\n';
  }
  out << "  output         " << frames << " frames in " << collection.string() << ", probes in "
      << csv_path.string() << "\n";
  if (!checkpoint.empty())
    out << "  checkpoint     " << checkpoint.string() << "\n";
}

}  // namespace mps::runner
