/// @brief What one time step reports: time step choice and pressure-solver state.
#pragma once

#include <cstddef>

namespace mps {

/// State of one pressure solve (as OpenVDB's ConjGradient reports it).
struct SolverReport {
  bool converged = false;
  int iterations = 0;
  double relative_residual = 0.0;  ///< ||b - A x|| / ||b|| at exit
};

/// Which bound chose the time step.
enum class TimeStepLimit {
  fixed,
  maximum,
  cfl,
  viscous,
  guard  ///< halved by the stability guard after a failed attempt
};

const char* to_string(TimeStepLimit limit) noexcept;

/// Wall-clock seconds spent in each stage of one step.
struct StageTimes {
  double neighbors = 0;        ///< cell list, Morton re-sort, neighbour lists
  double explicit_forces = 0;  ///< time step choice, eqs. (9)-(10)
  double collision = 0;        ///< collision step
  double number_density = 0;   ///< eq. (4) and the free-surface test
  double pressure_solve = 0;   ///< eq. (13): assembly of the source, PCG
  double correction = 0;       ///< eq. (12)
  double checks = 0;           ///< saving the last good state, the finiteness check
  double total() const noexcept {
    return neighbors + explicit_forces + collision + number_density + pressure_solve + correction +
           checks;
  }
};

struct StepReport {
  std::size_t step = 0;  ///< index of the step just taken (1 for the first)
  double time = 0.0;     ///< simulated time after the step [s]
  double dt = 0.0;       ///< the step taken [s]
  TimeStepLimit dt_limit = TimeStepLimit::fixed;
  double max_speed = 0.0;  ///< largest fluid speed before the step [m/s]
  SolverReport solver;
  std::size_t pressure_unknowns = 0;
  std::size_t free_surface_particles = 0;
  std::size_t collisions = 0;       ///< particle pairs corrected by the collision step
  std::size_t neighbor_builds = 0;  ///< cell-list builds in this step
  bool resorted = false;            ///< storage re-sorted into Morton order in this step
  int retries = 0;                  ///< attempts the stability guard discarded
  /// Fluid particles removed after the step because they flew over a wall of the tank and
  /// out of the domain (splash lost to the scene; see docs/reliability.md).
  std::size_t escaped_particles = 0;
  /// Fluid particles put back on a wall's face after passing half a spacing into a box wall
  /// (a droplet that a dry wall of particles did not stop; docs/reliability.md).
  std::size_t wall_crossings = 0;
  StageTimes seconds;  ///< where the step's wall time went
};

}  // namespace mps
