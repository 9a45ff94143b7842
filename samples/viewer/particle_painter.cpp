/// @brief Point drawing of the particles, projected on the (x, up) plane.
#include "particle_painter.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>

namespace mps::viewer {

Colour colour_map(double t) {
  const auto s = static_cast<float>(std::clamp(t, 0.0, 1.0));
  return {0.1f + 0.85f * s, 0.25f * (1.0f - std::abs(2.0f * s - 1.0f)) + 0.15f, 0.95f - 0.85f * s};
}

template <int Dim>
ParticlePainter<Dim>::ParticlePainter(const Scene<Dim>& scene) : scene_(scene) {}

template <int Dim>
typename ParticlePainter<Dim>::Fit ParticlePainter<Dim>::fit(int width, int height) const {
  // The tank with room for its wall and dummy layers (4 l0) on each side.
  const double margin = 4 * scene_.l0;
  const double x0 = scene_.tank.lo[0] - margin, x1 = scene_.tank.hi[0] + margin;
  const double y0 = scene_.tank.lo[Dim - 1] - margin, y1 = scene_.tank.hi[Dim - 1] + margin;
  return {0.5 * (x0 + x1), 0.5 * (y0 + y1), std::min(width / (x1 - x0), height / (y1 - y0))};
}

template <int Dim>
double ParticlePainter<Dim>::scene_x(double pixel_x, int width, int height) const {
  const Fit view = fit(width, height);
  return view.cx + (pixel_x - 0.5 * width) / view.scale;
}

template <int Dim>
void ParticlePainter<Dim>::draw_solids(double scale) const {
  // The walls as the solid they bound, under the particles: with particle walls the wall
  // particles cover them, with distance-field walls (no wall particles) they are the walls.
  constexpr int up = Dim - 1;
  const Box<Dim>& tank = scene_.tank;
  const double band = std::max(scene_.l0, 2.0 / scale);  // the wall layer, at least 2 pixels
  const auto quad = [](double x0, double y0, double x1, double y1) {
    glVertex2d(x0, y0);
    glVertex2d(x1, y0);
    glVertex2d(x1, y1);
    glVertex2d(x0, y1);
  };
  glColor3f(wall_colour.r, wall_colour.g, wall_colour.b);
  glBegin(GL_QUADS);
  quad(tank.lo[0] - band, tank.lo[up] - band, tank.lo[0], tank.hi[up]);  // left
  quad(tank.hi[0], tank.lo[up] - band, tank.hi[0] + band, tank.hi[up]);  // right
  quad(tank.lo[0], tank.lo[up] - band, tank.hi[0], tank.lo[up]);         // floor
  for (const Box<Dim>& box : scene_.obstacles)
    quad(box.lo[0], box.lo[up], box.hi[0], box.hi[up]);
  glEnd();
  // Solid profiles (slopes) in the (x, up) plane, each as a fan from its first vertex: exact for
  // the convex ones (and those star-shaped from that vertex), which slopes and wedges are.
  for (const SolidProfile& solid : scene_.solids) {
    glBegin(GL_TRIANGLE_FAN);
    for (const ProfilePoint& vertex : solid.vertices)
      glVertex2d(vertex[0], vertex[1]);
    glEnd();
  }
  // Triangle meshes (3D), each triangle projected on the (x, up) plane.
  glBegin(GL_TRIANGLES);
  for (const SolidMesh& solid : scene_.meshes) {
    for (const auto& triangle : solid.mesh.triangles) {
      for (const auto vertex : triangle)
        glVertex2d(solid.mesh.vertices[vertex][0], solid.mesh.vertices[vertex][up]);
    }
  }
  glEnd();
}

template <int Dim>
void ParticlePainter<Dim>::draw(const ParticleView<Dim>& particles, ColourBy colour_by,
                                double range, int width, int height) {
  const auto [cx, cy, scale] = fit(width, height);  // scale: pixels per metre
  const double half_w = 0.5 * width / scale, half_h = 0.5 * height / scale;

  glViewport(0, 0, width, height);
  glClearColor(background_colour.r, background_colour.g, background_colour.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(cx - half_w, cx + half_w, cy - half_h, cy + half_h, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();

  draw_solids(scale);
  const std::size_t n = particles.size();
  points_.resize(2 * n);
  colours_.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    points_[2 * i] = static_cast<float>(particles.position[0][i]);
    points_[2 * i + 1] = static_cast<float>(particles.position[Dim - 1][i]);
    Colour colour = wall_colour;
    if (particles.kind[i] == ParticleKind::dummy) {
      colour = dummy_colour;
    } else if (particles.kind[i] == ParticleKind::fluid) {
      double value = particles.pressure[i];
      if (colour_by == ColourBy::speed) {
        double speed2 = 0;
        for (int d = 0; d < Dim; ++d)
          speed2 += particles.velocity[d][i] * particles.velocity[d][i];
        value = std::sqrt(speed2);
      }
      colour = colour_map(value / range);
    }
    colours_[3 * i] = colour.r;
    colours_[3 * i + 1] = colour.g;
    colours_[3 * i + 2] = colour.b;
  }
  glPointSize(static_cast<float>(std::max(1.0, 0.9 * scene_.l0 * scale)));
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(2, GL_FLOAT, 0, points_.data());
  glColorPointer(3, GL_FLOAT, 0, colours_.data());
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(n));
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

template class ParticlePainter<2>;
template class ParticlePainter<3>;

}  // namespace mps::viewer
