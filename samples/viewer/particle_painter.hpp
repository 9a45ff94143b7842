/// @brief Draws particles as points with OpenGL (fixed-function pipeline: runs on Mesa's
/// software renderer), fluid coloured by speed or pressure.
#pragma once

#include <vector>

#include "mps/particles.hpp"
#include "mps/scene.hpp"

namespace mps::viewer {

enum class ColourBy { speed, pressure };

/// Blue (0) through purple to red (1): t is clamped to [0, 1].
struct Colour {
  float r, g, b;
};
Colour colour_map(double t);

inline constexpr Colour background_colour{0.08f, 0.08f, 0.10f};
inline constexpr Colour wall_colour{0.62f, 0.62f, 0.62f};
inline constexpr Colour dummy_colour{0.34f, 0.34f, 0.34f};

/// The (x, up) plane of the scene's tank and its walls, fitted into a viewport.
template <int Dim>
class ParticlePainter {
 public:
  explicit ParticlePainter(const Scene<Dim>& scene);
  /// Draws into the current OpenGL context's viewport of width x height pixels; values from
  /// 0 to `range` span the colour map.
  void draw(const ParticleView<Dim>& particles, ColourBy colour_by, double range, int width,
            int height);

 private:
  Scene<Dim> scene_;
  std::vector<float> points_;
  std::vector<float> colours_;
};

extern template class ParticlePainter<2>;
extern template class ParticlePainter<3>;

}  // namespace mps::viewer
