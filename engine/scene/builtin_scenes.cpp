/// @brief Built-in scenes: Koshizuka & Oka's dam break and a hydrostatic tank, in 2D and 3D.
#include <algorithm>
#include <cmath>

#include "mps/error.hpp"
#include "mps/scene.hpp"

namespace mps {

template <int Dim>
Scene<Dim> dam_break_scene(const DamBreakParameters& parameters) {
  const double L = parameters.column_width;
  if (!(std::isfinite(L) && L > 0)) {
    throw InputError("dam_break.column_width", std::to_string(L), "must be positive and finite");
  }
  if (!(std::isfinite(parameters.resolution) && parameters.resolution >= 2)) {
    throw InputError("dam_break.resolution", std::to_string(parameters.resolution),
                     "L / l0 must be at least 2");
  }
  Scene<Dim> scene;
  scene.name = Dim == 2 ? "dam_break_2d" : "dam_break_3d";
  scene.l0 = L / parameters.resolution;
  scene.gravity[Dim - 1] = -9.81;
  scene.end_time = parameters.end_time;
  // The tank's width and height must be whole multiples of l0: 4L and 3L are, for any integer
  // L / l0; the 3D depth is rounded to the nearest multiple.
  scene.tank.hi[0] = 4 * L;
  scene.tank.hi[Dim - 1] = 3 * L;
  Box<Dim> column;
  column.hi[0] = L;
  column.hi[Dim - 1] = 2 * L;
  if constexpr (Dim == 3) {
    const double cells = std::max(1.0, std::round(parameters.depth / scene.l0));
    scene.tank.hi[1] = cells * scene.l0;
    column.hi[1] = cells * scene.l0;
  }
  scene.fluid_blocks.push_back(column);
  return scene;
}

template <int Dim>
Scene<Dim> hydrostatic_scene(const HydrostaticParameters& parameters) {
  const double H = parameters.depth;
  if (!(std::isfinite(H) && H > 0)) {
    throw InputError("hydrostatic.depth", std::to_string(H), "must be positive and finite");
  }
  if (!(std::isfinite(parameters.resolution) && parameters.resolution >= 2)) {
    throw InputError("hydrostatic.resolution", std::to_string(parameters.resolution),
                     "H / l0 must be at least 2");
  }
  Scene<Dim> scene;
  scene.name = Dim == 2 ? "hydrostatic_2d" : "hydrostatic_3d";
  scene.l0 = H / parameters.resolution;
  scene.gravity[Dim - 1] = -9.81;
  scene.end_time = parameters.end_time;
  // Whole multiples of l0 for every extent.
  auto cells = [&](double ratio) {
    return std::max(1.0, std::round(ratio * parameters.resolution)) * scene.l0;
  };
  Box<Dim> water;
  for (int d = 0; d + 1 < Dim; ++d) {
    scene.tank.hi[d] = cells(parameters.width_ratio);
    water.hi[d] = scene.tank.hi[d];
  }
  scene.tank.hi[Dim - 1] = cells(parameters.height_ratio);
  water.hi[Dim - 1] = parameters.resolution * scene.l0;
  scene.fluid_blocks.push_back(water);
  return scene;
}

std::vector<std::string> builtin_scene_names() {
  return {"dam_break_2d", "dam_break_3d", "hydrostatic_2d", "hydrostatic_3d"};
}

template Scene<2> hydrostatic_scene<2>(const HydrostaticParameters&);
template Scene<3> hydrostatic_scene<3>(const HydrostaticParameters&);

template Scene<2> dam_break_scene<2>(const DamBreakParameters&);
template Scene<3> dam_break_scene<3>(const DamBreakParameters&);

}  // namespace mps
