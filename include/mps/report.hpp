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
enum class TimeStepLimit { fixed, maximum, cfl, viscous };

const char* to_string(TimeStepLimit limit) noexcept;

struct StepReport {
  std::size_t step = 0;      ///< index of the step just taken (1 for the first)
  double time = 0.0;         ///< simulated time after the step [s]
  double dt = 0.0;           ///< the step taken [s]
  TimeStepLimit dt_limit = TimeStepLimit::fixed;
  double max_speed = 0.0;    ///< largest fluid speed before the step [m/s]
  SolverReport solver;
  std::size_t pressure_unknowns = 0;
  std::size_t free_surface_particles = 0;
  std::size_t collisions = 0;        ///< particle pairs corrected by the collision step
  std::size_t neighbor_builds = 0;   ///< cell-list builds in this step
  bool resorted = false;             ///< storage re-sorted into Morton order in this step
};

}  // namespace mps
