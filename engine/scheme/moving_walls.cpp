/// @brief Moving walls: tabulated rigid motion of wall bodies, piston strokes from wave theory.
#include "scheme/moving_walls.hpp"

#include <cmath>
#include <string>

#include "mps/error.hpp"
#include "mps/wave_maker.hpp"
#include "parallel/parallel.hpp"
#include "scheme/stage_helpers.hpp"

namespace mps {

template <int Dim>
std::vector<PrescribedMotion<Dim>> resolve_wall_motions(const Scene<Dim>& scene) {
  std::vector<PrescribedMotion<Dim>> motions;
  const double g = length<Dim>(scene.gravity);
  for (std::size_t w = 0; w < scene.moving_walls.size(); ++w) {
    const auto& wall = scene.moving_walls[w];
    if (!wall.wave) {
      motions.push_back(wall.motion);
      continue;
    }
    if (!(g > 0)) {
      throw InputError(
          "scene.gravity", "0",
          "scene.moving_walls[" + std::to_string(w) + "].wave needs gravity for its wave celerity");
    }
    // Samples of the stroke: 1000 per wave period (or per solitary time scale h / sqrt(g h)).
    const double scale = wall.wave->theory == PistonWave::Theory::cnoidal
                             ? wall.wave->period
                             : 10 * std::sqrt(wall.wave->depth / g);
    motions.push_back(piston_motion<Dim>(*wall.wave, g, scale / 1000));
  }
  return motions;
}

template <int Dim>
void place_walls(ParticleStore<Dim>& particles, std::span<const PrescribedMotion<Dim>> motions,
                 double t) {
  const auto body = std::as_const(particles).body();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (body[i] < 0)
      continue;
    const auto state = motion_at<Dim>(motions[static_cast<std::size_t>(body[i])], t);
    for (int d = 0; d < Dim; ++d) {
      particles.position(d)[i] += state.displacement[d];
      particles.velocity(d)[i] = state.velocity[d];
    }
  }
}

template <int Dim>
Real move_walls(const StepContext<Dim>& context, std::span<const PrescribedMotion<Dim>> motions,
                double t_old, double t_new) {
  if (motions.empty())
    return 0;
  std::vector<MotionState<Dim>> before, after;
  for (const auto& motion : motions) {
    before.push_back(motion_at<Dim>(motion, t_old));
    after.push_back(motion_at<Dim>(motion, t_new));
  }
  auto& store = context.particles;
  const auto body = std::as_const(store).body();
  return parallel::maximum(store.size(), Real(0), [&](std::size_t i) {
    if (body[i] < 0)
      return Real(0);
    const auto b = static_cast<std::size_t>(body[i]);
    Vec<Dim> step{};
    for (int d = 0; d < Dim; ++d) {
      step[d] = after[b].displacement[d] - before[b].displacement[d];
      store.position(d)[i] += step[d];
      store.velocity(d)[i] = after[b].velocity[d];
    }
    return length<Dim>(step);
  });
}

template std::vector<PrescribedMotion<2>> resolve_wall_motions<2>(const Scene<2>&);
template std::vector<PrescribedMotion<3>> resolve_wall_motions<3>(const Scene<3>&);
template void place_walls<2>(ParticleStore<2>&, std::span<const PrescribedMotion<2>>, double);
template void place_walls<3>(ParticleStore<3>&, std::span<const PrescribedMotion<3>>, double);
template Real move_walls<2>(const StepContext<2>&, std::span<const PrescribedMotion<2>>, double,
                            double);
template Real move_walls<3>(const StepContext<3>&, std::span<const PrescribedMotion<3>>, double,
                            double);

}  // namespace mps
