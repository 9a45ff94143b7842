/// @brief When the runner writes something every `interval` of simulated time (frames, probe
/// rows, checkpoints): the next due time, advanced past the current time once it is reached;
/// and its progress line.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "mps/report.hpp"

namespace mps::runner {

class PeriodicSchedule {
 public:
  /// Due first at the first multiple of `interval` after `start` (the caller writes the start
  /// itself); never due if interval <= 0.
  explicit PeriodicSchedule(double interval, double start = 0.0) : interval_(interval) {
    next_ = interval;
    while (interval > 0 && next_ <= start + 1e-12)
      next_ += interval;
  }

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
  double next_ = 0;
};

/// The runner's progress on stderr: on a terminal one line rewritten as the run goes (time,
/// percent, steps per second, ETA, CG iterations); otherwise a line each time the run passes
/// another tenth; nothing when quiet.
class Progress {
 public:
  Progress(double start_time, double end_time, bool plain, bool quiet)
      : start_time_(start_time), end_time_(end_time), plain_(plain), quiet_(quiet) {}

  void step(const StepReport& report) {
    ++steps_;
    if (quiet_)
      return;
    const double span = std::max(end_time_ - start_time_, 1e-300);
    const double done = std::clamp((report.time - start_time_) / span, 0.0, 1.0);
    const int mark = plain_ ? static_cast<int>(10 * done) : static_cast<int>(100 * done);
    if (mark == last_mark_)
      return;
    last_mark_ = mark;
    const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
    char line[200];
    std::snprintf(line, sizeof line, "t = %.4f s  %3d%%  step %zu  %.1f steps/s  ETA %.0f s  CG %d",
                  report.time, static_cast<int>(100 * done), report.step,
                  double(steps_) / std::max(wall, 1e-9), done > 0 ? wall * (1 - done) / done : 0.0,
                  report.solver.iterations);
    std::cerr << (plain_ ? "" : "\r") << line << (plain_ ? "\n" : "") << std::flush;
  }

  /// Ends the rewritten line.
  void finish() const {
    if (!quiet_ && !plain_ && last_mark_ >= 0)
      std::cerr << '\n';
  }

 private:
  using Clock = std::chrono::steady_clock;
  double start_time_, end_time_;
  bool plain_, quiet_;
  int last_mark_ = -1;
  std::size_t steps_ = 0;  ///< steps of this run (a restart counts from its checkpoint)
  Clock::time_point start_ = Clock::now();
};

}  // namespace mps::runner
