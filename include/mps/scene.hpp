/// @brief Scene description: fluid blocks and walls on a lattice of spacing l0, and built-in
/// scenes.
#pragma once

#include <string>
#include <vector>

#include "mps/types.hpp"

namespace mps {

/// An axis-aligned box [lo, hi].
template <int Dim>
struct Box {
  Vec<Dim> lo{};
  Vec<Dim> hi{};
};

/// Physical properties of the fluid.
struct Material {
  double density = 1000.0;    ///< rho [kg/m^3]
  double viscosity = 1.0e-6;  ///< kinematic viscosity nu [m^2/s]
};

/// A scene: a tank (walls on every side but the top), solid obstacles and fluid blocks. All
/// particles sit on one lattice of spacing l0 whose cell centres are tank.lo + (k + 1/2) l0;
/// wall and dummy layers are generated as deep as the number-density radius needs.
template <int Dim>
struct Scene {
  std::string name = "scene";
  double l0 = 0.0;  ///< particle spacing [m]
  Material fluid;
  Vec<Dim> gravity{};               ///< [m/s^2]
  Box<Dim> tank;                    ///< interior of the container; its top is open
  std::vector<Box<Dim>> obstacles;  ///< solid boxes inside the tank
  std::vector<Box<Dim>> fluid_blocks;
  double end_time = 1.0;  ///< default simulated time of the scene [s]
};

/// Koshizuka & Oka's water-column collapse (the Martin & Moyce experiment): a column
/// L = 0.146 m wide and 2L high at the left of a tank 4L wide (and 3L high); water.
/// In 3D the tank and column are `depth` deep (default L).
struct DamBreakParameters {
  double column_width = 0.146;  ///< L [m]
  double resolution = 20.0;     ///< L / l0
  double depth = 0.146;         ///< 3D only [m]
  double end_time = 1.0;        ///< [s]
};

template <int Dim>
Scene<Dim> dam_break_scene(const DamBreakParameters& parameters = {});

/// Water at rest in a tank: depth H resolved by `resolution` particles, tank `width_ratio` H
/// wide (and deep in 3D) and `height_ratio` H high. The hydrostatic bottom pressure is rho g H.
struct HydrostaticParameters {
  double depth = 0.5;         ///< H [m]
  double resolution = 20.0;   ///< H / l0
  double width_ratio = 2.0;   ///< tank width / H
  double height_ratio = 1.5;  ///< tank height / H
  double end_time = 5.0;      ///< [s]
};

template <int Dim>
Scene<Dim> hydrostatic_scene(const HydrostaticParameters& parameters = {});

/// Names of the built-in scenes ("dam_break_2d", "dam_break_3d", "hydrostatic_2d",
/// "hydrostatic_3d").
std::vector<std::string> builtin_scene_names();

}  // namespace mps
