/// @brief Scene description: fluid blocks and walls on a lattice of spacing l0, and built-in
/// scenes.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mps/triangle_mesh.hpp"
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

/// A point (x, up) of the vertical profile plane: 2D scenes live in it, 3D scenes extrude a
/// profile across the whole tank depth (axis 1).
using ProfilePoint = std::array<double, 2>;

/// A solid bounded by a simple closed polygon in the profile plane (vertices in either
/// orientation, the last joined to the first): a slope, a bar, a step. Lattice points inside
/// it within the wall and dummy depth of its surface become wall and dummy particles.
struct SolidProfile {
  std::vector<ProfilePoint> vertices;
};

/// A solid bounded by a closed triangle mesh (3D scenes): a lattice point inside it becomes a
/// wall particle within one spacing of its surface, a dummy particle deeper down to the wall
/// and dummy depth, and nothing deeper; fluid blocks are carved by it. `file` is where the mesh
/// was read from (load_triangle_mesh), which a scene file names; empty for a mesh built in code.
struct SolidMesh {
  std::string file;
  TriangleMesh mesh;
};

/// Prescribed rigid motion of a wall body, tabulated: displacement from the initial position
/// and velocity at strictly increasing times, each interpolated linearly between samples.
/// Before the first sample the body is at rest at displacement[0]; after the last it stays at
/// the last displacement with zero velocity. An empty table means the body does not move.
template <int Dim>
struct PrescribedMotion {
  std::vector<double> time;            ///< [s]
  std::vector<Vec<Dim>> displacement;  ///< [m]
  std::vector<Vec<Dim>> velocity;      ///< [m/s]
};

/// A piston wave maker's target wave, in still water of depth h: a single wave of first-order
/// cnoidal theory (height H, period T), or a solitary wave (its long-wave limit, height H).
/// The piston follows the wave's depth-averaged velocity (Goring's method); the engine turns
/// this into a PrescribedMotion along axis 0 when the simulation is built.
struct PistonWave {
  enum class Theory { cnoidal, solitary };
  Theory theory = Theory::cnoidal;
  double height = 0.0;      ///< H [m]
  double period = 0.0;      ///< T [s] (cnoidal only)
  double depth = 0.0;       ///< still-water depth h [m]
  double start_time = 0.0;  ///< the piston starts moving at this time [s]
};

/// A wall body that moves (a piston wave maker, a paddle, a hull): a box of wall particles (the
/// layer on its surface) and dummy particles (deeper), or in 3D the solid a closed triangle mesh
/// bounds (layered by the signed distance as Scene::meshes are), all following `motion`
/// rigidly. Its wall particles take part in the pressure solve and in the viscous term with
/// their own velocity.
template <int Dim>
struct MovingWall {
  std::string name = "moving_wall";
  /// Initial position: the body itself, or, with a mesh, the region in which the mesh's solid
  /// is built (lattice points inside both).
  Box<Dim> box;
  /// 3D: the body is the solid this mesh bounds (within `box`) instead of the whole box; empty
  /// (no triangles, no file) for a box body. A scene file names its file (`mesh`).
  SolidMesh mesh;
  /// The motion: a table, or (when `wave` is set) generated from wave theory, not both.
  PrescribedMotion<Dim> motion;
  std::optional<PistonWave> wave;
};

/// A porous region (e.g. the permeable upper layer of a slope over an impermeable bottom):
/// fluid particles move through it freely and feel a Darcy-Forchheimer drag, linear plus
/// quadratic in velocity (Gotoh & Sakai 1999), only while inside it.
struct PermeableRegion {
  std::string name = "permeable_region";
  SolidProfile region;                  ///< polygon in the profile plane
  double porosity = 0.4;                ///< volume fraction of pores, in (0, 1)
  double grain_diameter = 0.0;          ///< representative grain size D [m]
  double linear_coefficient = 150.0;    ///< alpha of the laminar (Darcy) term (Ergun)
  double quadratic_coefficient = 1.75;  ///< beta of the turbulent (Forchheimer) term (Ergun)
};

/// A scene: a tank (walls on every side but the top), solid obstacles, solid profiles (slopes),
/// moving walls, permeable regions and fluid blocks. All particles sit on one lattice of
/// spacing l0 whose cell centres are tank.lo + (k + 1/2) l0; wall and dummy layers are
/// generated as deep as the number-density radius needs.
template <int Dim>
struct Scene {
  std::string name = "scene";
  double l0 = 0.0;  ///< particle spacing [m]
  Material fluid;
  Vec<Dim> gravity{};                ///< [m/s^2]
  Box<Dim> tank;                     ///< interior of the container; its top is open
  std::vector<Box<Dim>> obstacles;   ///< solid boxes inside the tank
  std::vector<SolidProfile> solids;  ///< solid polygons in the profile plane (slopes)
  std::vector<SolidMesh> meshes;     ///< solids bounded by triangle meshes (3D only)
  std::vector<MovingWall<Dim>> moving_walls;
  std::vector<PermeableRegion> permeable_regions;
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

/// A plunging breaker on a 1:10 slope (seed section 5.2; Koshizuka, Nobe & Oka 1998): a piston
/// wave maker (3 l0 thick, at the left end) sends a single cnoidal wave over a flat bed of
/// flat_length, then up a straight slope that rises to the tank top, freeboard above the still
/// water. The defaults give the seed's scene: l0 = 1 cm, H = 9 cm, T = 1.5 s and
/// h = 0.20 m, flat 0.60 m: 0.60 h + h^2 / (2 slope) = 0.32 m^2 of water, 3,200 particles
/// (docs/waves.md has the choice).
struct SlopeWaveParameters {
  double l0 = 0.01;           ///< particle spacing [m]
  double depth = 0.20;        ///< still-water depth h over the flat bed [m]
  double flat_length = 0.60;  ///< from the piston face to the slope's toe [m]
  double slope = 0.1;         ///< rise over run (1:10)
  double freeboard = 0.20;    ///< tank top above the still water [m]
  double wave_height = 0.09;  ///< H [m]
  double wave_period = 1.5;   ///< T [s]
  double end_time = 4.0;      ///< [s]
};

/// Scene<2> of SlopeWaveParameters (2D only: the vertical plane of the tank).
Scene<2> uniform_slope_scene(const SlopeWaveParameters& parameters = {});

/// The permeable upper layer of the slope (seed section 5.3; Gotoh & Sakai 1999): thickness
/// measured vertically, over an impermeable slope parallel to it; Ergun's coefficients.
struct PermeableLayerParameters {
  double thickness = 0.08;              ///< [m]
  double porosity = 0.4;                ///< eps
  double grain_diameter = 0.02;         ///< D [m]
  double linear_coefficient = 150.0;    ///< Ergun's alpha
  double quadratic_coefficient = 1.75;  ///< Ergun's beta
  /// Make the layer solid (an impermeable slope of the same surface): the reference case of
  /// the permeable-versus-impermeable comparison.
  bool solid = false;
};

/// The plunging breaker on a permeable 1:10 slope (seed section 5.3): l0 = 1 cm, H = 11.8 cm,
/// T = 1.5 s, h = 0.26 m (H / h = 0.45 as in the uniform-slope scene), flat 0.80 m, layer
/// 8 cm: 7,500 fluid particles in all, open water and pore water (docs/waves.md).
struct PermeableSlopeParameters {
  SlopeWaveParameters wave{.l0 = 0.01,
                           .depth = 0.26,
                           .flat_length = 0.80,
                           .slope = 0.1,
                           .freeboard = 0.20,
                           .wave_height = 0.118,
                           .wave_period = 1.5,
                           .end_time = 4.5};
  PermeableLayerParameters layer;
};

Scene<2> permeable_slope_scene(const PermeableSlopeParameters& parameters = {});

/// x of the piston face (3 l0 from the tank's left wall) and of the slope's toe in the scenes
/// above.
double piston_face(const SlopeWaveParameters& parameters);
double slope_toe(const SlopeWaveParameters& parameters);

/// Names of the built-in scenes ("dam_break_2d", "dam_break_3d", "hydrostatic_2d",
/// "hydrostatic_3d", "uniform_slope_2d", "permeable_slope_2d").
std::vector<std::string> builtin_scene_names();

}  // namespace mps
