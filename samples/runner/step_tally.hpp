/// @brief What the runner's summary says of the steps: CG iterations (mean, max), steps whose
/// solve did not converge, neighbour-list builds, and the attempts the stability guard discarded
/// (steps retried at half the dt), and the fluid put back on a wall's face; added up from each
/// step's report.
#pragma once

#include <algorithm>
#include <cstddef>
#include <ostream>

#include "mps/report.hpp"

namespace mps::runner {

struct StepTally {
  std::size_t iterations_total = 0;
  int iterations_max = 0;
  std::size_t unconverged = 0;
  std::size_t neighbor_builds = 0;
  std::size_t guard_retries = 0;
  std::size_t wall_crossings = 0;

  void add(const StepReport& report) {
    iterations_total += static_cast<std::size_t>(report.solver.iterations);
    iterations_max = std::max(iterations_max, report.solver.iterations);
    unconverged += report.solver.converged ? 0 : 1;
    neighbor_builds += report.neighbor_builds;
    guard_retries += static_cast<std::size_t>(report.retries);
    wall_crossings += report.wall_crossings;
  }

  /// The summary's solver, list and guard lines for `steps` steps.
  void write_summary(std::ostream& out, std::size_t steps) const {
    out << "  CG iterations  mean " << (steps ? double(iterations_total) / double(steps) : 0.0)
        << ", max " << iterations_max << ", unconverged steps " << unconverged << "\n"
        << "  neighbour lists built " << neighbor_builds << " times\n"
        << "  guard retries  " << guard_retries << " (steps retried at half the dt)\n"
        << "  wall crossings " << wall_crossings
        << " (fluid put back on a wall's face from past its wall layer)\n";
  }
};

}  // namespace mps::runner
