/// @brief Wall-clock seconds of the stages of a step (StepReport::seconds).
#pragma once

#include <chrono>

namespace mps {

/// Seconds since the last lap.
class StageTimer {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return seconds;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace mps
