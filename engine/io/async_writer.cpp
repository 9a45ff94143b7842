/// @brief AsyncFrameWriter: a serial oneTBB flow-graph node that writes snapshots in order.
#include "mps/async_writer.hpp"

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <vector>

#include <tbb/flow_graph.h>

#include "mps/vtk_writer.hpp"

namespace mps {
namespace {

/// An owned copy of every column a frame shows.
template <int Dim>
struct Snapshot {
  double time = 0;
  std::array<std::vector<Real>, Dim> position, velocity;
  std::vector<Real> pressure, number_density;
  std::vector<ParticleKind> kind;
  std::vector<PressureCondition> condition;
  std::vector<std::uint32_t> id;

  explicit Snapshot(double t, const ParticleView<Dim>& view)
      : time(t),
        pressure(view.pressure.begin(), view.pressure.end()),
        number_density(view.number_density.begin(), view.number_density.end()),
        kind(view.kind.begin(), view.kind.end()),
        condition(view.condition.begin(), view.condition.end()),
        id(view.id.begin(), view.id.end()) {
    for (int d = 0; d < Dim; ++d) {
      position[d].assign(view.position[d].begin(), view.position[d].end());
      velocity[d].assign(view.velocity[d].begin(), view.velocity[d].end());
    }
  }
  ParticleView<Dim> view() const {
    ParticleView<Dim> v;
    for (int d = 0; d < Dim; ++d) {
      v.position[d] = position[d];
      v.velocity[d] = velocity[d];
    }
    v.pressure = pressure;
    v.number_density = number_density;
    v.kind = kind;
    v.condition = condition;
    v.id = id;
    return v;
  }
};

}  // namespace

template <int Dim>
struct AsyncFrameWriter<Dim>::Impl {
  using Frame = std::shared_ptr<const Snapshot<Dim>>;

  Impl(std::filesystem::path directory, std::string base_name, std::size_t pending_limit)
      : writer(std::move(directory), std::move(base_name)),
        max_pending(pending_limit == 0 ? 1 : pending_limit),
        write_node(graph, tbb::flow::serial, [this](const Frame& frame) {
          try {
            if (!failed()) {
              writer.write_frame(frame->time, frame->view());
              written.fetch_add(1, std::memory_order_release);
            }
          } catch (...) {
            std::lock_guard lock(mutex);
            if (!error)
              error = std::current_exception();
          }
          {
            std::lock_guard lock(mutex);
            --pending;
          }
          done.notify_all();
        }) {}

  bool failed() {
    std::lock_guard lock(mutex);
    return error != nullptr;
  }
  void rethrow_error() {
    std::exception_ptr first;
    {
      std::lock_guard lock(mutex);
      first = error;
    }
    if (first)
      std::rethrow_exception(first);
  }

  VtkSeriesWriter writer;  // touched only by write_node (serial) once frames flow
  std::size_t max_pending;
  tbb::flow::graph graph;
  tbb::flow::function_node<Frame, tbb::flow::continue_msg, tbb::flow::queueing> write_node;
  std::mutex mutex;
  std::condition_variable done;
  std::size_t pending = 0;
  std::exception_ptr error;
  std::atomic<std::size_t> written{0};
};

template <int Dim>
AsyncFrameWriter<Dim>::AsyncFrameWriter(std::filesystem::path directory, std::string base_name,
                                        std::size_t max_pending)
    : impl_(std::make_unique<Impl>(std::move(directory), std::move(base_name), max_pending)) {}

template <int Dim>
AsyncFrameWriter<Dim>::~AsyncFrameWriter() {
  impl_->graph.wait_for_all();
}

template <int Dim>
void AsyncFrameWriter<Dim>::submit(double time, const ParticleView<Dim>& particles) {
  impl_->rethrow_error();
  auto frame = std::make_shared<const Snapshot<Dim>>(time, particles);
  {
    std::unique_lock lock(impl_->mutex);
    impl_->done.wait(lock, [&] { return impl_->pending < impl_->max_pending; });
    ++impl_->pending;
  }
  impl_->write_node.try_put(std::move(frame));
}

template <int Dim>
void AsyncFrameWriter<Dim>::finish() {
  impl_->graph.wait_for_all();
  impl_->rethrow_error();
}

template <int Dim>
std::size_t AsyncFrameWriter<Dim>::frames_written() const {
  return impl_->written.load(std::memory_order_acquire);
}

template <int Dim>
std::filesystem::path AsyncFrameWriter<Dim>::collection_path() const {
  return impl_->writer.collection_path();
}

template class AsyncFrameWriter<2>;
template class AsyncFrameWriter<3>;

}  // namespace mps
