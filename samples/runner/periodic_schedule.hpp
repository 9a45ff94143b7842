/// @brief When the runner writes something every `interval` of simulated time (frames, probe
/// rows): the next due time, advanced past the current time once it is reached.
#pragma once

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

}  // namespace mps::runner
