/// @brief The simulation object: builds particles from a scene and advances them in time.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>

#include "mps/options.hpp"
#include "mps/particles.hpp"
#include "mps/report.hpp"
#include "mps/run_control.hpp"
#include "mps/scene.hpp"

namespace mps {

struct SimulationAccess;

/// Lattice constants of the method, computed once on a full interior lattice.
struct LatticeConstants {
  double n0_number_density = 0.0;  ///< n0 with re = re_number_density, eq. (4)
  double n0_laplacian = 0.0;       ///< n0 with re = re_laplacian (used in eq. (7))
  double lambda = 0.0;             ///< eq. (8) by discrete sums, re = re_laplacian
  double neighbor_count = 0.0;     ///< N0: lattice neighbours within re_number_density
  /// |1/n0 sum (r_i - r_j) / r w| of a particle on a flat free surface of the lattice.
  double surface_asymmetry = 0.0;
};

/// What the neighbour lists of the last build hold (Simulation::neighbor_statistics): the
/// dry-wall and dummy policies leave rows empty (docs/design.md, the neighbour cache).
struct NeighborStatistics {
  ParticleCounts listed;  ///< particles of each kind with a non-empty row
  std::size_t pairs = 0;  ///< entries in all rows
};

/// An MPS simulation in Dim = 2 or 3 dimensions. Owns all its state: several simulations can
/// run side by side in one process, each on its own threads.
template <int Dim>
class Simulation {
 public:
  /// Throws InputError naming the field and value of the first bad input.
  Simulation(const Scene<Dim>& scene, const Options& options = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  using StepObserver = std::function<void(const Simulation&, const StepReport&)>;
  using FrameObserver = std::function<void(const Simulation&, std::size_t frame)>;

  /// One semi-implicit step, eqs. (9)-(13), then the observers. Throws SimulationError if the
  /// stability guard gives up (GuardOptions); the particles then keep the last good state.
  StepReport step();

  /// Steps until time() >= end_time, calling on_step after each step (if given). With a
  /// control: reports progress (fraction of the simulated interval) and stops early, with
  /// status cancelled, after the step during which cancellation was requested.
  AdvanceResult advance_to(double end_time,
                           const std::function<void(const StepReport&)>& on_step = {},
                           RunControl* control = nullptr);

  /// Steps for a wall-clock budget (an interactive tool's frame): at least one step, then
  /// another only while the time used plus the last step's duration stays within the budget.
  AdvanceResult advance_for(double wall_seconds, RunControl* control = nullptr);

  /// Observers run on the stepping thread after every step (step, advance_to, advance_for).
  ObserverId add_step_observer(StepObserver observer);
  /// Called once per frame k = 1, 2, ... when the simulated time reaches k * interval.
  /// Throws InputError for an interval that is not positive and finite.
  ObserverId add_frame_observer(double interval, FrameObserver observer);
  /// Returns false if no observer has that id.
  bool remove_observer(ObserverId id);

  /// Changes the scene while it runs (each takes effect from the next step).
  void set_gravity(const Vec<Dim>& gravity);
  /// Emitter: fluid particles at rest relative to `velocity` on the scene lattice inside
  /// `region` (which must lie in the tank), except where a particle is closer than
  /// collision_distance l0 already. Returns the count added.
  std::size_t add_fluid(const Box<Dim>& region, const Vec<Dim>& velocity = {});
  /// Sink: removes the fluid particles whose centre lies in `sink`. Returns the count removed.
  std::size_t remove_fluid(const Box<Dim>& sink);

  /// Moving walls (Scene::moving_walls, in that order) while the simulation runs. A wall's
  /// particles are always where its motion has it at time(), with its velocity: each step puts
  /// them at t + dt before the pressure solve (eq. (13) sees the wall where it will be).
  std::size_t moving_wall_count() const noexcept;
  /// Displacement of the wall from its box in the scene at time(), and its velocity. Throw
  /// InputError for a wall index >= moving_wall_count().
  Vec<Dim> wall_displacement(std::size_t wall) const;
  Vec<Dim> wall_velocity(std::size_t wall) const;
  /// Replaces the wall's motion by a table (PrescribedMotion; its times are absolute simulated
  /// times). The wall goes at once to the table's displacement at time(): give a table that
  /// starts from wall_displacement() for a motion without a jump. Throws InputError for a bad
  /// index or a bad table (naming the field and value).
  void set_wall_motion(std::size_t wall, PrescribedMotion<Dim> motion);
  /// From time() on, the wall moves at this constant velocity from where it is, until the
  /// next drive_wall or set_wall_motion (a zero velocity stops it: a mouse drag, released).
  /// Throws InputError for a bad index or a non-finite velocity.
  void drive_wall(std::size_t wall, const Vec<Dim>& velocity);

  double time() const noexcept;
  std::size_t step_count() const noexcept;
  ParticleView<Dim> particles() const;
  ParticleCounts counts() const;
  const Scene<Dim>& scene() const noexcept;
  const Options& options() const noexcept;
  const LatticeConstants& constants() const noexcept;
  NeighborStatistics neighbor_statistics() const;

 private:
  friend struct SimulationAccess;  // engine-internal (checkpoints, test hooks); not the API
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern template class Simulation<2>;
extern template class Simulation<3>;

}  // namespace mps
