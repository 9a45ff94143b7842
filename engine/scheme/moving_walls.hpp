/// @brief Moving walls: wall and dummy particles that follow a rigid motion, prescribed by a
/// table or driven at a constant velocity while the simulation runs.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mps/scene.hpp"
#include "mps/wave_maker.hpp"
#include "scheme/step_context.hpp"

namespace mps {

/// A moving wall's motion while the simulation runs: its table (absolute times) and, once it is
/// driven, a ramp at constant velocity that replaces the table from the ramp's start on.
template <int Dim>
struct WallMotion {
  /// From `start` on: displacement(t) = displacement + velocity (t - start).
  struct Ramp {
    double start = 0.0;       ///< [s]
    Vec<Dim> displacement{};  ///< at start [m]
    Vec<Dim> velocity{};      ///< [m/s]
  };
  PrescribedMotion<Dim> table;
  std::optional<Ramp> ramp;
};

/// Displacement and velocity of a wall at time t: the ramp's from its start, else the table's.
template <int Dim>
MotionState<Dim> wall_state(const WallMotion<Dim>& motion, double t);

/// The motion that follows `motion` up to time t and from then on moves at `velocity` from
/// where `motion` has the wall at t.
template <int Dim>
WallMotion<Dim> driven_from(const WallMotion<Dim>& motion, double t, const Vec<Dim>& velocity);

/// Each moving wall's motion, in the order of Scene::moving_walls: its table, or the piston
/// stroke of its wave (Goring's method, mps/wave_maker.hpp) with the scene's gravity.
template <int Dim>
std::vector<WallMotion<Dim>> resolve_wall_motions(const Scene<Dim>& scene);

/// When the simulation starts at time t: every particle of a moving body is displaced by D(t)
/// from where the scene put it (its box is the position at displacement zero) and takes the
/// velocity V(t).
template <int Dim>
void place_walls(ParticleStore<Dim>& particles, std::span<const WallMotion<Dim>> motions, double t);

/// When the motion of body `wall` changes between steps: its particles go from the state
/// `from` to the state `to` (r += D_to - D_from, u = V_to), so that they sit where the new
/// motion has them. Returns the length of the jump D_to - D_from.
template <int Dim>
Real shift_wall(ParticleStore<Dim>& particles, std::int32_t wall, const MotionState<Dim>& from,
                const MotionState<Dim>& to);

/// In the explicit part of the step: every particle of a moving body goes to the body's
/// position at t_new and takes its velocity there (r += D(t_new) - D(t_old), u = V(t_new)),
/// so that n*, the divergence of the source term and the viscous term see the wall where it
/// will be. Returns the largest displacement.
template <int Dim>
Real move_walls(const StepContext<Dim>& context, std::span<const WallMotion<Dim>> motions,
                double t_old, double t_new);

}  // namespace mps
