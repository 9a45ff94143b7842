/// @brief Observers of a simulation: called after every step, or once per output frame (each
/// time the simulated time reaches the next multiple of a frame interval).
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "mps/report.hpp"
#include "mps/run_control.hpp"

namespace mps {

template <class Subject>
class ObserverSet {
 public:
  using StepObserver = std::function<void(const Subject&, const StepReport&)>;
  using FrameObserver = std::function<void(const Subject&, std::size_t frame)>;

  ObserverId add_step(StepObserver observer) {
    steps_.push_back({next_id_, std::move(observer)});
    return next_id_++;
  }
  /// Frames k = 1, 2, ... at simulated times k * interval, counted from time zero; frames
  /// already passed when the observer is added are not delivered.
  ObserverId add_frame(double interval, double now, FrameObserver observer) {
    const auto passed = static_cast<std::size_t>(std::floor(now / interval + 1e-9));
    frames_.push_back({next_id_, interval, passed + 1, std::move(observer)});
    return next_id_++;
  }
  bool remove(ObserverId id) {
    const auto before = steps_.size() + frames_.size();
    std::erase_if(steps_, [&](const auto& entry) { return entry.id == id; });
    std::erase_if(frames_, [&](const auto& entry) { return entry.id == id; });
    return steps_.size() + frames_.size() != before;
  }

  /// After a step that reached `report.time`: every step observer, then every frame observer
  /// once per frame time passed (a long step can pass several; each is delivered, in order).
  void notify(const Subject& subject, const StepReport& report) {
    // Copies: an observer may add or remove observers while it runs.
    const auto steps = steps_;
    for (const auto& entry : steps)
      entry.observer(subject, report);
    for (std::size_t k = 0; k < frames_.size(); ++k) {
      while (k < frames_.size() && report.time >= static_cast<double>(frames_[k].next_frame) *
                                                      frames_[k].interval * (1 - 1e-12)) {
        const std::size_t frame = frames_[k].next_frame++;
        const FrameObserver observer = frames_[k].observer;
        observer(subject, frame);
      }
    }
  }

 private:
  struct StepEntry {
    ObserverId id;
    StepObserver observer;
  };
  struct FrameEntry {
    ObserverId id;
    double interval;
    std::size_t next_frame;
    FrameObserver observer;
  };
  std::vector<StepEntry> steps_;
  std::vector<FrameEntry> frames_;
  ObserverId next_id_ = 1;
};

}  // namespace mps
