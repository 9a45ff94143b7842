/// @brief When the runner writes something every `interval` of simulated time (frames, probe
/// rows): the next due time, advanced past the current time once it is reached; and its
/// progress line every tenth of the run.
#pragma once

#include <algorithm>
#include <iostream>

#include "mps/report.hpp"

namespace mps::runner {

class PeriodicSchedule {
 public:
  /// Due first at `interval` (the caller writes time zero itself); never due if interval <= 0.
  explicit PeriodicSchedule(double interval) : interval_(interval), next_(interval) {}

  /// True once per step that reaches the next due time; a long step that passes several due
  /// times is due once (one frame or row per step at most).
  bool due(double time) {
    if (interval_ <= 0 || time < next_ - 1e-12)
      return false;
    while (next_ <= time + 1e-12)
      next_ += interval_;
    return true;
  }

 private:
  double interval_;
  double next_;
};

/// The runner's plain progress line (scene files, wave scenes): one line on stderr each time the
/// run passes another tenth of its end time, none when quiet.
class TenthsProgress {
 public:
  TenthsProgress(double end_time, bool quiet) : end_time_(end_time), quiet_(quiet) {}

  void step(const StepReport& report) {
    const int tenth = static_cast<int>(10 * report.time / std::max(end_time_, 1e-300));
    if (quiet_ || tenth == last_tenth_)
      return;
    last_tenth_ = tenth;
    std::cerr << "t = " << report.time << " s, step " << report.step << ", CG "
              << report.solver.iterations << "\n";
  }

 private:
  double end_time_;
  bool quiet_;
  int last_tenth_ = -1;
};

}  // namespace mps::runner
