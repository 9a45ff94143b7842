/// @brief The paddle the viewer's user drags: where it stands, and the velocity that follows
/// the mouse.
#pragma once

#include <algorithm>
#include <cmath>

#include "mps/scene.hpp"

namespace mps::viewer {

/// The largest speed a drag gives the paddle [m/s]: about the free-fall speed of a 0.3 m drop,
/// fast enough to make waves, slow enough for the CFL step control to follow.
inline constexpr double max_paddle_speed = 2.0;

/// Adds a paddle to the scene: a moving wall 4 l0 thick standing on the tank bottom, as high
/// as the tank and as deep as it (3D), its left face at three quarters of the tank's width (on
/// the lattice), with an empty motion table (it stands until dragged). Scene validation or the
/// particle builder refuses it where it overlaps a fluid block or a solid.
template <int Dim>
void add_paddle(Scene<Dim>& scene) {
  MovingWall<Dim> paddle;
  paddle.name = "paddle";
  paddle.box = scene.tank;
  const double width = scene.tank.hi[0] - scene.tank.lo[0];
  paddle.box.lo[0] = scene.tank.lo[0] + std::round(0.75 * width / scene.l0) * scene.l0;
  paddle.box.hi[0] = std::min(scene.tank.hi[0], paddle.box.lo[0] + 4 * scene.l0);
  scene.moving_walls.push_back(paddle);
}

/// The velocity along x that takes the paddle's centre from `current` to `target` in one frame
/// of `frame_time` simulated seconds, at most max_speed either way; zero for no frame time.
inline double drag_velocity(double current, double target, double frame_time,
                            double max_speed = max_paddle_speed) {
  if (!(frame_time > 0))
    return 0.0;
  return std::clamp((target - current) / frame_time, -max_speed, max_speed);
}

}  // namespace mps::viewer
