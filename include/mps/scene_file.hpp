/// @brief Scene files: a whole run (scene, numerical options, probes, outputs) in one TOML
/// document. The format, every key and its default are in docs/scene-format.md.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "mps/options.hpp"
#include "mps/particles.hpp"
#include "mps/pressure_sensor.hpp"
#include "mps/probes.hpp"
#include "mps/scene.hpp"
#include "mps/wave_probes.hpp"

namespace mps {

/// Height of the free surface over the floor at horizontal position x (water_level()).
struct WaterLevelProbe {
  std::string name = "water_level";
  double x = 0.0;  ///< gauge position along axis 0 [m]
};

/// Mean pressure within `radius` of `point` (pressure_at(), or wall_pressure_at() when
/// wall_only: a sensor mounted in a wall).
template <int Dim>
struct PressureProbe {
  std::string name = "pressure";
  Vec<Dim> point{};
  double radius = 0.0;  ///< [m]; 0 means 1.1 l0 (the nearest row of particles)
  bool wall_only = false;
};

/// A pressure transducer flush with a wall (mps/pressure_sensor.hpp): its face-averaged wall
/// pressure at each probe row (face_pressure()), every step averaged over its sampling intervals
/// (a runner's sensors.csv), and its peak, peak time, arrival and plateau over the record.
template <int Dim>
struct PressureSensorProbe {
  std::string name = "sensor";
  SensorFace<Dim> face;        ///< keys center, normal, diameter
  double sampling_rate = 0.0;  ///< [Hz]; 0: every step is a sample
  /// [from, to] of the plateau [s]; none while from >= to.
  std::array<double, 2> plateau{0.0, 0.0};
};

/// Force of the fluid on the wall particles inside `region` along the outward normal
/// (wall_force()).
template <int Dim>
struct WallForceProbe {
  std::string name = "wall_force";
  Box<Dim> region;
  Vec<Dim> normal{};  ///< unit, from the fluid into the wall
};

/// Surge front or residual column height of a dam break (surge_front(), column_height()),
/// measured from the tank's floor and its wall at x = tank.lo[0].
struct FrontProbe {
  enum class Quantity { surge_front, column_height };
  std::string name = "front";
  Quantity quantity = Quantity::surge_front;
  FrontRule rule;  ///< the keys band and max_gap
};

/// Kinetic and potential energy of the fluid (fluid_energies()) or the volume drift
/// (volume_drift()): whole-fluid quantities.
struct FluidProbe {
  enum class Quantity { energies, volume_drift };
  std::string name = "energies";
  Quantity quantity = Quantity::energies;
};

/// A breaking wave on a slope (mps/wave_probes.hpp, sample_breaker()): the water level at a
/// gauge over the flat bed, run-up, highest fluid, bore height and the overturning jet, each
/// sample; over the whole record, the breaking point (summarize_breaker()). The bed is the
/// tank's floor up to `toe`, then rises with `slope`; the bore is scanned to the right wall.
struct BreakerProbe {
  std::string name = "breaker";
  double toe = 0.0;                ///< x of the slope's toe [m]
  double slope = 0.1;              ///< rise over run
  double still_water_level = 0.0;  ///< height of the still water surface [m]
  double gauge = 0.0;              ///< x of the wave gauge [m]
};

/// What a runner records at every probe row, one CSV column (or one per component) each.
template <int Dim>
using Probe = std::variant<WaterLevelProbe, PressureProbe<Dim>, PressureSensorProbe<Dim>,
                           WallForceProbe<Dim>, FrontProbe, FluidProbe, BreakerProbe>;

/// Where and how often a runner writes its results.
struct OutputSettings {
  std::string folder = "out";
  double frame_interval = 0.02;  ///< simulated seconds between VTK frames; 0: no frames
  double probe_interval = 0.0;   ///< simulated seconds between probe rows; 0: every step
};

/// Everything one scene file holds.
template <int Dim>
struct SceneFile {
  Scene<Dim> scene;
  Options options;
  std::vector<Probe<Dim>> probes;
  OutputSettings output;
};

/// A scene file of either dimension (the file's `dimension` key decides).
using AnySceneFile = std::variant<SceneFile<2>, SceneFile<3>>;

/// CSV column names of the probes, in order: one per probe, except a wall force (one
/// column per axis: name_0, name_1[, name_2]), energies (name_kinetic, name_potential) and a
/// breaker (name_gauge_eta, name_run_up, name_highest, name_bore, name_jet_x, name_jet_z; the
/// jet's are NaN while there is none).
template <int Dim>
std::vector<std::string> probe_columns(const std::vector<Probe<Dim>>& probes);

/// The probes' values for `particles` of `scene`, in the order of probe_columns(); `n0` is the
/// number density of the full lattice (Simulation::constants().n0_number_density).
template <int Dim>
std::vector<double> probe_values(const std::vector<Probe<Dim>>& probes,
                                 const ParticleView<Dim>& particles, const Scene<Dim>& scene,
                                 double n0);

/// Where a breaker probe looks in `scene`: its floor, its spacing, the bore scanned to the right
/// wall.
template <int Dim>
BreakerProbes breaker_probes(const BreakerProbe& probe, const Scene<Dim>& scene);

/// How big a built-in scene is built.
struct BuiltinSceneSize {
  /// Reference length over l0: the column width L of a dam break, the depth H of a
  /// hydrostatic tank (at least 2).
  double resolution = 20.0;
  /// > 0: the particle spacing [m] instead: of a wave scene (whose own is 0.01 m), or of a dam
  /// break or tank (the reference length over it must then be a whole number).
  double l0 = 0.0;
  bool solid_layer = false;  ///< permeable_slope_2d: the layer made solid (the reference)
};

/// A built-in scene (builtin_scene_names()) as the scene file that runs it
/// (samples/scenes/NAME.toml holds the same scene at the default size): the scene from its builder
/// (dam_break_scene() ...), default options, the probes its experiment measures and an output
/// folder "out". InputError naming `scene` if there is no such scene, or the size field that is out
/// of range.
AnySceneFile builtin_scene_file(std::string_view name, const BuiltinSceneSize& size = {});

/// Parses a scene file. Syntax errors, unknown keys, wrong types and wrong shapes (a box with
/// three numbers in 2D) throw InputError naming the key's full dotted path (e.g.
/// "moving_walls[0].wave.height") and the line. Ranges are checked later, by the Simulation.
/// The [[meshes]] it names are read from their files (relative to the scene file's folder,
/// load_triangle_mesh).
AnySceneFile load_scene_file(const std::filesystem::path& path);

/// Same, from text; `source_name` names the document in error messages. Reads no other file:
/// a [[meshes]] table keeps its `file` and an empty mesh, which the Simulation refuses.
AnySceneFile parse_scene_file(std::string_view text, std::string_view source_name = "scene");

/// Writes a scene file that parse_scene_file() reads back to the same values, bit for bit.
/// Every key is written, defaults included.
template <int Dim>
std::string write_scene_file(const SceneFile<Dim>& file);

extern template BreakerProbes breaker_probes<2>(const BreakerProbe&, const Scene<2>&);
extern template BreakerProbes breaker_probes<3>(const BreakerProbe&, const Scene<3>&);
extern template std::vector<std::string> probe_columns<2>(const std::vector<Probe<2>>&);
extern template std::vector<std::string> probe_columns<3>(const std::vector<Probe<3>>&);
extern template std::vector<double> probe_values<2>(const std::vector<Probe<2>>&,
                                                    const ParticleView<2>&, const Scene<2>&,
                                                    double);
extern template std::vector<double> probe_values<3>(const std::vector<Probe<3>>&,
                                                    const ParticleView<3>&, const Scene<3>&,
                                                    double);
extern template std::string write_scene_file<2>(const SceneFile<2>&);
extern template std::string write_scene_file<3>(const SceneFile<3>&);

}  // namespace mps
