/// @brief Progress and cancellation for long calls (advance_to, advance_for), passed in by the
/// caller: no global flag, one control per call or per thread as the caller likes.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

namespace mps {

/// Lets another thread cancel a long call between two steps, and reports progress.
class RunControl {
 public:
  /// Thread-safe: the running call stops after the step in progress.
  void request_cancel() noexcept { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancel_requested() const noexcept { return cancelled_.load(std::memory_order_relaxed); }
  /// Clears a cancellation so that the control can serve the next call.
  void reset() noexcept { cancelled_.store(false, std::memory_order_relaxed); }

  /// Called after every step with the fraction in [0, 1] of the call's work done (simulated
  /// time for advance_to, wall time for advance_for). Runs on the stepping thread.
  std::function<void(double fraction)> on_progress;

 private:
  std::atomic<bool> cancelled_{false};
};

/// Handle returned when an observer is added to a simulation; pass it back to remove it.
using ObserverId = std::size_t;

/// Why a long call returned.
enum class AdvanceStatus {
  reached,       ///< advance_to reached its end time
  budget_spent,  ///< advance_for used its wall-clock budget
  cancelled      ///< RunControl::request_cancel was called
};

/// What a long call did.
struct AdvanceResult {
  AdvanceStatus status = AdvanceStatus::reached;
  std::size_t steps = 0;      ///< steps taken by this call
  double time = 0.0;          ///< simulated time at return [s]
  double wall_seconds = 0.0;  ///< wall-clock time the call took [s]
};

}  // namespace mps
