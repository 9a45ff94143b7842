/// @brief mps.Simulation: one Simulation<2> or Simulation<3>, chosen by the scene's dimension,
/// with the scene file's probes. The engine steps with the GIL released (two simulations in two
/// Python threads run in parallel); Python callables given as observers or progress callbacks
/// take the GIL back only while they run. Particle columns come out as read-only NumPy views of
/// the engine's own storage (no copy), valid until the next call that steps or edits.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "mps/async_writer.hpp"
#include "mps/checkpoint.hpp"
#include "mps/error.hpp"
#include "mps/probe_recorder.hpp"
#include "mps/simulation.hpp"
#include "mps/simulation_probes.hpp"
#include "mps/vtk_writer.hpp"

namespace mps::python {

namespace {

/// A Python callable that C++ may copy and destroy without the GIL (the engine keeps observers
/// in std::function objects): the reference is dropped under the GIL, whoever drops it last.
class SharedCallable {
 public:
  explicit SharedCallable(py::object callable)
      : callable_(new py::object(std::move(callable)), [](py::object* object) {
          py::gil_scoped_acquire gil;
          delete object;
        }) {}
  template <class... Args>
  void operator()(Args&&... args) const {
    py::gil_scoped_acquire gil;
    (*callable_)(std::forward<Args>(args)...);
  }

 private:
  std::shared_ptr<py::object> callable_;
};

template <int Dim>
struct State {
  std::unique_ptr<Simulation<Dim>> simulation;
  std::unique_ptr<ProbeRecorder<Dim>> probes;
  std::vector<std::unique_ptr<AsyncFrameWriter<Dim>>> frame_writers;
};

template <int Dim>
bool has_sensor(const std::vector<Probe<Dim>>& probes) {
  return std::any_of(probes.begin(), probes.end(), [](const Probe<Dim>& probe) {
    return std::holds_alternative<PressureSensorProbe<Dim>>(probe);
  });
}

template <int Dim>
State<Dim> make_state(const SceneFile<Dim>& file, const Options& options) {
  State<Dim> state;
  state.simulation = std::make_unique<Simulation<Dim>>(file.scene, options);
  state.probes = std::make_unique<ProbeRecorder<Dim>>(
      file.probes, file.scene, state.simulation->constants().n0_number_density);
  if (has_sensor(file.probes)) {
    ProbeRecorder<Dim>* recorder = state.probes.get();
    state.simulation->add_step_observer(
        [recorder](const Simulation<Dim>& simulation, const StepReport& report) {
          recorder->observe_step(simulation.particles(), report.time - report.dt, report.time);
        });
  }
  return state;
}

/// A NumPy view of one column, owned by `owner` (the Python Simulation, kept alive by the
/// view), read-only; a copy when `copy` (or when the column is empty).
template <class T>
py::array column(std::span<const T> values, py::handle owner, bool copy) {
  if (copy || values.empty()) {
    py::array_t<T> out(py::ssize_t(values.size()));
    std::copy(values.begin(), values.end(), out.mutable_data());
    return out;
  }
  py::array view(py::dtype::of<T>(), {py::ssize_t(values.size())}, {py::ssize_t(sizeof(T))},
                 values.data(), owner);
  view.attr("setflags")(py::arg("write") = false);
  return view;
}

template <class Enum>
std::span<const std::uint8_t> bytes(std::span<const Enum> values) {
  static_assert(sizeof(Enum) == 1);
  return {reinterpret_cast<const std::uint8_t*>(values.data()), values.size()};
}

template <int Dim>
py::dict columns(const ParticleView<Dim>& view, py::handle owner, bool copy) {
  py::tuple position(Dim), velocity(Dim);
  for (int d = 0; d < Dim; ++d) {
    position[d] = column(view.position[d], owner, copy);
    velocity[d] = column(view.velocity[d], owner, copy);
  }
  py::dict result;
  result["position"] = position;
  result["velocity"] = velocity;
  result["pressure"] = column(view.pressure, owner, copy);
  result["number_density"] = column(view.number_density, owner, copy);
  result["kind"] = column(bytes(view.kind), owner, copy);
  result["condition"] = column(bytes(view.condition), owner, copy);
  result["id"] = column(view.id, owner, copy);
  result["body"] = column(view.body, owner, copy);
  return result;
}

template <int Dim>
Vec<Dim> to_vec(const std::vector<double>& values, const char* field) {
  if (values.size() != std::size_t(Dim))
    throw InputError(field, std::to_string(values.size()) + " numbers",
                     "expected " + std::to_string(Dim));
  Vec<Dim> vector{};
  std::copy(values.begin(), values.end(), vector.begin());
  return vector;
}

template <int Dim>
std::vector<double> from_vec(const Vec<Dim>& vector) {
  return {vector.begin(), vector.end()};
}

py::dict counts_dict(const ParticleCounts& counts) {
  py::dict result;
  result["fluid"] = counts.fluid;
  result["wall"] = counts.wall;
  result["dummy"] = counts.dummy;
  result["total"] = counts.total();
  return result;
}

const char* status_name(AdvanceStatus status) {
  switch (status) {
    case AdvanceStatus::reached:
      return "reached";
    case AdvanceStatus::budget_spent:
      return "budget_spent";
    case AdvanceStatus::cancelled:
      return "cancelled";
  }
  return "?";
}

/// Sets control->on_progress to a Python callable for the length of one call, then puts back
/// what was there.
class ProgressScope {
 public:
  ProgressScope(RunControl*& control, RunControl& local, const py::object& progress)
      : control_(nullptr) {
    if (progress.is_none())
      return;
    if (!control)
      control = &local;
    control_ = control;
    saved_ = std::move(control->on_progress);
    control->on_progress = SharedCallable(progress);
  }
  ~ProgressScope() {
    if (control_)
      control_->on_progress = std::move(saved_);
  }
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;

 private:
  RunControl* control_;
  std::function<void(double)> saved_;
};

/// What Python holds: the simulation of the scene's dimension and the scene file it came from.
class SimulationHandle {
 public:
  SimulationHandle(const SceneHandle& scene, const std::optional<Options>& options,
                   std::optional<int> threads)
      : scene_(scene) {
    std::visit(
        [&](const auto& file) {
          Options chosen = options.value_or(file.options);
          if (threads)
            chosen.threads = *threads;
          py::gil_scoped_release release;
          state_ = make_state(file, chosen);
        },
        scene_.file);
  }

  template <class Function>
  decltype(auto) visit(Function&& function) {
    check_access();
    return std::visit(
        [&](auto& state) -> decltype(auto) { return function(*state.simulation, state); }, state_);
  }
  template <class Function>
  decltype(auto) visit(Function&& function) const {
    check_access();
    return std::visit(
        [&](const auto& state) -> decltype(auto) { return function(*state.simulation, state); },
        state_);
  }

  int dimension() const noexcept { return scene_.dimension(); }
  const SceneHandle& scene() const noexcept { return scene_; }

  /// A call that works on the engine without the GIL (stepping, editing, checkpoints): while it
  /// runs, no other Python thread may use the simulation, and it may not step again from one of
  /// its own callbacks (`exclusive`); reading from those callbacks is fine. Built and destroyed
  /// with the GIL held, which orders the threads that try.
  class BusyScope {
   public:
    BusyScope(const SimulationHandle& handle, bool exclusive) : handle_(handle) {
      const std::thread::id me = std::this_thread::get_id();
      const std::thread::id busy = handle.busy_.load();
      if (busy == std::thread::id{}) {
        handle.busy_.store(me);
        owner_ = true;
      } else if (busy != me) {
        throw std::runtime_error(
            "mps.Simulation is in use by another thread (one simulation "
            "per thread at a time; RunControl.cancel() stops it)");
      } else if (exclusive) {
        throw std::runtime_error(
            "mps.Simulation cannot step or change from its own callbacks "
            "(observers and progress may read it)");
      }
    }
    ~BusyScope() {
      if (owner_)
        handle_.busy_.store(std::thread::id{});
    }
    BusyScope(const BusyScope&) = delete;
    BusyScope& operator=(const BusyScope&) = delete;

   private:
    const SimulationHandle& handle_;
    bool owner_ = false;
  };

 private:
  void check_access() const {
    const std::thread::id busy = busy_.load();
    if (busy != std::thread::id{} && busy != std::this_thread::get_id())
      throw std::runtime_error(
          "mps.Simulation is stepping in another thread: read it from that "
          "thread's callbacks, or after the call returns");
  }
  SceneHandle scene_;
  std::variant<State<2>, State<3>> state_;
  mutable std::atomic<std::thread::id> busy_{};  ///< the thread working without the GIL, if any
};

template <class Function>
decltype(auto) on(SimulationHandle& self, Function&& function) {
  return self.visit(
      [&](auto& simulation, auto&) -> decltype(auto) { return function(simulation); });
}
template <class Function>
decltype(auto) on(const SimulationHandle& self, Function&& function) {
  return self.visit(
      [&](const auto& simulation, const auto&) -> decltype(auto) { return function(simulation); });
}

template <class SimulationType>
struct DimensionOf;
template <int Dim>
struct DimensionOf<Simulation<Dim>> {
  static constexpr int value = Dim;
};
/// Dim of a (reference to a) Simulation<Dim>.
template <class SimulationType>
constexpr int dimension_of = DimensionOf<std::decay_t<SimulationType>>::value;

}  // namespace

void bind_simulation(py::module_& module) {
  py::class_<SolverReport>(module, "SolverReport", "State of one pressure solve.")
      .def_readonly("converged", &SolverReport::converged)
      .def_readonly("iterations", &SolverReport::iterations)
      .def_readonly("relative_residual", &SolverReport::relative_residual);
  py::class_<StageTimes>(module, "StageTimes", "Wall-clock seconds of each stage of a step.")
      .def_readonly("neighbors", &StageTimes::neighbors)
      .def_readonly("explicit_forces", &StageTimes::explicit_forces)
      .def_readonly("collision", &StageTimes::collision)
      .def_readonly("number_density", &StageTimes::number_density)
      .def_readonly("pressure_solve", &StageTimes::pressure_solve)
      .def_readonly("correction", &StageTimes::correction)
      .def_readonly("checks", &StageTimes::checks)
      .def_property_readonly("total", &StageTimes::total);
  py::class_<StepReport>(module, "StepReport", "What one time step reports.")
      .def_readonly("step", &StepReport::step)
      .def_readonly("time", &StepReport::time)
      .def_readonly("dt", &StepReport::dt)
      .def_property_readonly("dt_limit",
                             [](const StepReport& report) { return to_string(report.dt_limit); })
      .def_readonly("max_speed", &StepReport::max_speed)
      .def_readonly("solver", &StepReport::solver)
      .def_readonly("pressure_unknowns", &StepReport::pressure_unknowns)
      .def_readonly("free_surface_particles", &StepReport::free_surface_particles)
      .def_readonly("collisions", &StepReport::collisions)
      .def_readonly("neighbor_builds", &StepReport::neighbor_builds)
      .def_readonly("resorted", &StepReport::resorted)
      .def_readonly("retries", &StepReport::retries)
      .def_readonly("escaped_particles", &StepReport::escaped_particles)
      .def_readonly("wall_crossings", &StepReport::wall_crossings)
      .def_readonly("seconds", &StepReport::seconds)
      .def("__repr__", [](const StepReport& report) {
        return "<mps.StepReport step " + std::to_string(report.step) + " t " +
               py::repr(py::float_(report.time)).cast<std::string>() + " dt " +
               py::repr(py::float_(report.dt)).cast<std::string>() + " (" +
               to_string(report.dt_limit) + "), CG " + std::to_string(report.solver.iterations) +
               ">";
      });
  py::class_<AdvanceResult>(module, "AdvanceResult", "What advance_to or advance_for did.")
      .def_property_readonly("status",
                             [](const AdvanceResult& result) { return status_name(result.status); })
      .def_readonly("steps", &AdvanceResult::steps)
      .def_readonly("time", &AdvanceResult::time)
      .def_readonly("wall_seconds", &AdvanceResult::wall_seconds)
      .def("__repr__", [](const AdvanceResult& result) {
        return std::string("<mps.AdvanceResult ") + status_name(result.status) + ", " +
               std::to_string(result.steps) + " steps, t " +
               py::repr(py::float_(result.time)).cast<std::string>() + ">";
      });
  py::class_<RunControl>(module, "RunControl",
                         "Cancels a running advance_to / advance_for from another thread.")
      .def(py::init<>())
      .def("cancel", &RunControl::request_cancel,
           "Thread-safe: the running call stops after the step in progress.")
      .def_property_readonly("cancelled", &RunControl::cancel_requested)
      .def("reset", &RunControl::reset, "Clears a cancellation for the next call.");

  py::class_<SimulationHandle> type(
      module, "Simulation",
      "An MPS simulation of the scene's dimension. Views from particles() are valid until the "
      "next call that steps or edits the simulation.");
  type.def(py::init<const SceneHandle&, const std::optional<Options>&, std::optional<int>>(),
           py::arg("scene"), py::arg("options") = py::none(), py::arg("threads") = py::none(),
           "Builds the particles of `scene` with `options` (default: the scene's), `threads` "
           "overriding options.threads. Raises InputError naming the first bad field.");
  type.def_property_readonly("dimension", &SimulationHandle::dimension);
  type.def_property_readonly("scene", &SimulationHandle::scene, py::return_value_policy::copy,
                             "The scene file the simulation was built from (a copy).");
  type.def_property_readonly("time", [](const SimulationHandle& self) {
    return on(self, [](const auto& simulation) { return simulation.time(); });
  });
  type.def_property_readonly("step_count", [](const SimulationHandle& self) {
    return on(self, [](const auto& simulation) { return simulation.step_count(); });
  });
  type.def_property_readonly("options", [](const SimulationHandle& self) {
    return on(self, [](const auto& simulation) { return simulation.options(); });
  });
  type.def(
      "counts",
      [](const SimulationHandle& self) {
        return counts_dict(on(self, [](const auto& simulation) { return simulation.counts(); }));
      },
      "Particles by kind: fluid, wall, dummy, total.");
  type.def(
      "constants",
      [](const SimulationHandle& self) {
        const LatticeConstants c =
            on(self, [](const auto& simulation) { return simulation.constants(); });
        py::dict result;
        result["n0_number_density"] = c.n0_number_density;
        result["n0_laplacian"] = c.n0_laplacian;
        result["lambda"] = c.lambda;
        result["neighbor_count"] = c.neighbor_count;
        result["surface_asymmetry"] = c.surface_asymmetry;
        return result;
      },
      "The lattice constants n0, lambda, N0 of the method.");

  type.def(
      "step",
      [](SimulationHandle& self) {
        const SimulationHandle::BusyScope busy(self, true);
        py::gil_scoped_release release;
        return on(self, [](auto& simulation) { return simulation.step(); });
      },
      "One semi-implicit step; raises SimulationError if the stability guard gives up.");
  type.def(
      "advance_to",
      [](SimulationHandle& self, double end_time, const py::object& on_step,
         const py::object& progress, RunControl* control) {
        std::function<void(const StepReport&)> step_callback;
        const SimulationHandle::BusyScope busy(self, true);
        if (!on_step.is_none())
          step_callback = SharedCallable(on_step);
        RunControl local;
        const ProgressScope scope(control, local, progress);
        py::gil_scoped_release release;
        return on(self, [&](auto& simulation) {
          return simulation.advance_to(end_time, step_callback, control);
        });
      },
      py::arg("end_time"), py::arg("on_step") = py::none(), py::arg("progress") = py::none(),
      py::arg("control") = py::none(),
      "Steps until time >= end_time; on_step(report) after each step, progress(fraction) after "
      "each step, control (RunControl) to cancel from another thread.");
  type.def(
      "advance_for",
      [](SimulationHandle& self, double wall_seconds, const py::object& progress,
         RunControl* control) {
        const SimulationHandle::BusyScope busy(self, true);
        RunControl local;
        const ProgressScope scope(control, local, progress);
        py::gil_scoped_release release;
        return on(self,
                  [&](auto& simulation) { return simulation.advance_for(wall_seconds, control); });
      },
      py::arg("wall_seconds"), py::arg("progress") = py::none(), py::arg("control") = py::none(),
      "Steps for a wall-clock budget: at least one step, then more while they fit.");

  type.def(
      "add_step_observer",
      [](py::object self, const py::object& observer) {
        const SharedCallable callable(observer);
        PyObject* python_self = self.ptr();  // alive whenever the simulation steps
        return on(self.cast<SimulationHandle&>(), [&](auto& simulation) {
          using S = std::decay_t<decltype(simulation)>;
          return simulation.add_step_observer(
              [callable, python_self](const S&, const StepReport& report) {
                callable(py::handle(python_self), report);
              });
        });
      },
      py::arg("observer"), "observer(simulation, report) after every step; returns its id.");
  type.def(
      "add_frame_observer",
      [](py::object self, double interval, const py::object& observer) {
        const SharedCallable callable(observer);
        PyObject* python_self = self.ptr();
        return on(self.cast<SimulationHandle&>(), [&](auto& simulation) {
          using S = std::decay_t<decltype(simulation)>;
          return simulation.add_frame_observer(
              interval, [callable, python_self](const S&, std::size_t frame) {
                callable(py::handle(python_self), frame);
              });
        });
      },
      py::arg("interval"), py::arg("observer"),
      "observer(simulation, frame) each time the simulated time reaches frame * interval.");
  type.def(
      "remove_observer",
      [](SimulationHandle& self, ObserverId id) {
        return on(self, [&](auto& simulation) { return simulation.remove_observer(id); });
      },
      py::arg("id"));

  type.def(
      "_columns",
      [](py::object self, bool copy) {
        return self.cast<const SimulationHandle&>().visit([&](const auto& simulation, const auto&) {
          return columns(simulation.particles(), self, copy);
        });
      },
      py::arg("copy") = false);
  type.def(
      "_column_address",
      [](const SimulationHandle& self, const std::string& name) {
        return on(self, [&](const auto& simulation) -> std::uintptr_t {
          const auto view = simulation.particles();
          if (name == "pressure")
            return reinterpret_cast<std::uintptr_t>(view.pressure.data());
          if (name == "number_density")
            return reinterpret_cast<std::uintptr_t>(view.number_density.data());
          if (name == "id")
            return reinterpret_cast<std::uintptr_t>(view.id.data());
          if (name == "position0")
            return reinterpret_cast<std::uintptr_t>(view.position[0].data());
          throw InputError("column", name, "one of pressure, number_density, id, position0");
        });
      },
      "The address of an engine column (for the tests that check the views do not copy).");

  type.def(
      "set_gravity",
      [](SimulationHandle& self, const std::vector<double>& gravity) {
        on(self, [&](auto& simulation) {
          simulation.set_gravity(to_vec<dimension_of<decltype(simulation)>>(gravity, "gravity"));
        });
      },
      py::arg("gravity"));
  type.def(
      "add_fluid",
      [](SimulationHandle& self, const std::vector<double>& lo, const std::vector<double>& hi,
         const std::optional<std::vector<double>>& velocity) {
        return on(self, [&](auto& simulation) {
          constexpr int Dim = dimension_of<decltype(simulation)>;
          const Box<Dim> region{to_vec<Dim>(lo, "region.lo"), to_vec<Dim>(hi, "region.hi")};
          const Vec<Dim> u = velocity ? to_vec<Dim>(*velocity, "velocity") : Vec<Dim>{};
          const SimulationHandle::BusyScope busy(self, false);  // an edit between steps
          py::gil_scoped_release release;
          return simulation.add_fluid(region, u);
        });
      },
      py::arg("lo"), py::arg("hi"), py::arg("velocity") = py::none(),
      "Emitter: fluid on the lattice inside the box (lo, hi) at `velocity`; returns the count.");
  type.def(
      "remove_fluid",
      [](SimulationHandle& self, const std::vector<double>& lo, const std::vector<double>& hi) {
        return on(self, [&](auto& simulation) {
          constexpr int Dim = dimension_of<decltype(simulation)>;
          return simulation.remove_fluid(
              Box<Dim>{to_vec<Dim>(lo, "sink.lo"), to_vec<Dim>(hi, "sink.hi")});
        });
      },
      py::arg("lo"), py::arg("hi"), "Sink: removes the fluid inside the box; returns the count.");
  type.def_property_readonly("moving_wall_count", [](const SimulationHandle& self) {
    return on(self, [](const auto& simulation) { return simulation.moving_wall_count(); });
  });
  type.def(
      "wall_displacement",
      [](const SimulationHandle& self, std::size_t wall) {
        return on(self, [&](const auto& simulation) {
          return from_vec<dimension_of<decltype(simulation)>>(simulation.wall_displacement(wall));
        });
      },
      py::arg("wall"));
  type.def(
      "wall_velocity",
      [](const SimulationHandle& self, std::size_t wall) {
        return on(self, [&](const auto& simulation) {
          return from_vec<dimension_of<decltype(simulation)>>(simulation.wall_velocity(wall));
        });
      },
      py::arg("wall"));
  type.def(
      "drive_wall",
      [](SimulationHandle& self, std::size_t wall, const std::vector<double>& velocity) {
        on(self, [&](auto& simulation) {
          simulation.drive_wall(wall,
                                to_vec<dimension_of<decltype(simulation)>>(velocity, "velocity"));
        });
      },
      py::arg("wall"), py::arg("velocity"),
      "From now on the moving wall goes at this constant velocity (zero stops it).");
  type.def(
      "set_wall_motion",
      [](SimulationHandle& self, std::size_t wall, const std::vector<double>& time,
         const std::vector<std::vector<double>>& displacement,
         const std::vector<std::vector<double>>& velocity) {
        on(self, [&](auto& simulation) {
          constexpr int Dim = dimension_of<decltype(simulation)>;
          PrescribedMotion<Dim> motion;
          motion.time = time;
          for (const auto& d : displacement)
            motion.displacement.push_back(to_vec<Dim>(d, "motion.displacement"));
          for (const auto& v : velocity)
            motion.velocity.push_back(to_vec<Dim>(v, "motion.velocity"));
          simulation.set_wall_motion(wall, std::move(motion));
        });
      },
      py::arg("wall"), py::arg("time"), py::arg("displacement"), py::arg("velocity"),
      "Replaces the wall's motion by a table (absolute times; displacement from its scene "
      "position and velocity at each); the wall goes at once to the table's displacement now.");

  type.def(
      "surge_front",
      [](const SimulationHandle& self, double band, double max_gap) {
        return on(self, [&](const auto& simulation) {
          return surge_front(simulation, FrontRule{band, max_gap});
        });
      },
      py::arg("band") = FrontRule{}.band, py::arg("max_gap") = FrontRule{}.max_gap,
      "Surge front of a dam break from the tank's wall at tank.lo[0] [m].");
  type.def(
      "column_height",
      [](const SimulationHandle& self, double band, double max_gap) {
        return on(self, [&](const auto& simulation) {
          return column_height(simulation, FrontRule{band, max_gap});
        });
      },
      py::arg("band") = FrontRule{}.band, py::arg("max_gap") = FrontRule{}.max_gap,
      "Residual column height at the wall above the floor [m].");
  type.def(
      "water_level",
      [](const SimulationHandle& self, double x) {
        return on(self, [&](const auto& simulation) { return water_level(simulation, x); });
      },
      py::arg("x"), "Height of the free surface above the floor at x [m].");
  type.def(
      "fluid_energies",
      [](const SimulationHandle& self) {
        const Energies e =
            on(self, [](const auto& simulation) { return fluid_energies(simulation); });
        return py::make_tuple(e.kinetic, e.potential);
      },
      "(kinetic, potential) energy of the fluid [J, or J/m in 2D].");
  type.def(
      "volume_drift",
      [](const SimulationHandle& self) {
        return on(self, [](const auto& simulation) { return volume_drift(simulation); });
      },
      "Relative change of the fluid volume from the number density.");
  type.def(
      "probes",
      [](SimulationHandle& self) {
        return self.visit([](auto& simulation, auto& state) {
          const std::vector<double> values =
              state.probes->sample(simulation.particles(), simulation.time());
          py::dict result;
          for (std::size_t c = 0; c < values.size(); ++c)
            result[py::str(state.probes->columns()[c])] = values[c];
          return result;
        });
      },
      "The scene file's probes now, by column (Scene.probe_columns).");
  type.def(
      "probe_summary",
      [](const SimulationHandle& self) {
        return self.visit([](const auto&, const auto& state) {
          py::dict result;
          for (const auto& [key, value] : state.probes->summary())
            result[py::str(key)] = value;
          return result;
        });
      },
      "Figures over the record: each sensor's peak, peak time, arrival, plateau; each breaker's.");
  type.def(
      "sensor_samples",
      [](const SimulationHandle& self) {
        return self.visit([](const auto&, const auto& state) {
          py::dict result;
          for (const auto& [name, samples] : state.probes->sensor_samples()) {
            py::array_t<double> table({py::ssize_t(samples.size()), py::ssize_t(3)});
            auto cells = table.mutable_unchecked<2>();
            for (std::size_t k = 0; k < samples.size(); ++k) {
              cells(py::ssize_t(k), 0) = samples[k].begin;
              cells(py::ssize_t(k), 1) = samples[k].end;
              cells(py::ssize_t(k), 2) = samples[k].pressure;
            }
            result[py::str(name)] = table;
          }
          return result;
        });
      },
      "Each pressure sensor's samples so far: rows (begin, end, pressure [Pa]).");

  type.def(
      "write_vtu",
      [](const SimulationHandle& self, const std::filesystem::path& file) {
        on(self, [&](const auto& simulation) { write_vtu(file, simulation.particles()); });
      },
      py::arg("file"), "One VTK .vtu file of the particles now.");
  type.def(
      "write_frames",
      [](SimulationHandle& self, const std::filesystem::path& folder, double interval,
         const std::string& base_name) {
        return self.visit([&](auto& simulation, auto& state) {
          using S = std::decay_t<decltype(simulation)>;
          constexpr int Dim = dimension_of<decltype(simulation)>;
          if (!(interval > 0))
            throw InputError("interval", std::to_string(interval), "must be positive");
          auto writer = std::make_unique<AsyncFrameWriter<Dim>>(folder, base_name);
          AsyncFrameWriter<Dim>* frames = writer.get();
          frames->submit(simulation.time(), simulation.particles());
          state.frame_writers.push_back(std::move(writer));
          return simulation.add_frame_observer(interval, [frames](const S& s, std::size_t) {
            frames->submit(s.time(), s.particles());
          });
        });
      },
      py::arg("folder"), py::arg("interval"), py::arg("base_name") = "particles",
      "VTK frames <folder>/<base_name>_<k>.vtu and <base_name>.pvd, now and every `interval` "
      "simulated seconds, written off the stepping thread; returns the observer id.");
  type.def(
      "finish_frames",
      [](SimulationHandle& self) {
        const SimulationHandle::BusyScope busy(self, false);
        py::gil_scoped_release release;
        self.visit([](auto&, auto& state) {
          for (auto& writer : state.frame_writers)
            writer->finish();
        });
      },
      "Waits until every frame is written; raises the first write error.");

  type.def(
      "save_checkpoint",
      [](const SimulationHandle& self, const std::filesystem::path& file) {
        const SimulationHandle::BusyScope busy(self, false);
        py::gil_scoped_release release;
        on(self, [&](const auto& simulation) { write_checkpoint(simulation, file); });
      },
      py::arg("file"),
      "Writes the whole state atomically; a restart continues bit for bit (also in C++).");
  type.def(
      "restore_checkpoint",
      [](SimulationHandle& self, const std::filesystem::path& file, bool same_options) {
        const SimulationHandle::BusyScope busy(self, true);
        py::gil_scoped_release release;
        on(self, [&](auto& simulation) {
          restore_checkpoint(
              simulation, file,
              same_options ? CheckpointMatch::scene_and_options : CheckpointMatch::scene_only);
        });
      },
      py::arg("file"), py::arg("same_options") = true,
      "Replaces the state with the checkpoint's (of the same scene, and with same_options the "
      "same options); raises CheckpointError naming what does not match.");
  module.def(
      "read_checkpoint_header",
      [](const std::filesystem::path& file) {
        const CheckpointHeader header = read_checkpoint_header(file);
        py::dict result;
        result["format_version"] = header.format_version;
        result["dimension"] = header.dimension;
        result["scalar_bytes"] = header.scalar_bytes;
        result["file_bytes"] = header.file_bytes;
        result["particle_count"] = header.particle_count;
        result["time"] = header.time;
        result["step"] = header.step;
        result["scene_fingerprint"] = header.scene_fingerprint;
        result["options_fingerprint"] = header.options_fingerprint;
        return result;
      },
      py::arg("file"), "What a checkpoint's header says (checked, nothing restored).");
}

}  // namespace mps::python
