/// @brief Moving walls: wall and dummy particles that follow a prescribed rigid motion.
#pragma once

#include <span>
#include <vector>

#include "mps/scene.hpp"
#include "scheme/step_context.hpp"

namespace mps {

/// Each moving wall's motion, in the order of Scene::moving_walls: its table, or the piston
/// stroke of its wave (Goring's method, mps/wave_maker.hpp) with the scene's gravity.
template <int Dim>
std::vector<PrescribedMotion<Dim>> resolve_wall_motions(const Scene<Dim>& scene);

/// When the simulation starts at time t: every particle of a moving body is displaced by D(t)
/// from where the scene put it (its box is the position at displacement zero) and takes the
/// velocity V(t).
template <int Dim>
void place_walls(ParticleStore<Dim>& particles, std::span<const PrescribedMotion<Dim>> motions,
                 double t);

/// In the explicit part of the step: every particle of a moving body goes to the body's
/// position at t_new and takes its velocity there (r += D(t_new) - D(t_old), u = V(t_new)),
/// so that n*, the divergence of the source term and the viscous term see the wall where it
/// will be. Returns the largest displacement.
template <int Dim>
Real move_walls(const StepContext<Dim>& context, std::span<const PrescribedMotion<Dim>> motions,
                double t_old, double t_new);

}  // namespace mps
