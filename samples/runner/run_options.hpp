/// @brief Command-line options of the runner, parsed with errors that name the flag and value.
#pragma once

#include <set>
#include <string>
#include <vector>

namespace mps::runner {

struct RunOptions {
  /// A built-in name, or a scene file (a path ending in .toml: scene_file_run.hpp).
  std::string scene = "dam_break_2d";
  double resolution = 20.0;       ///< L / l0 of the dam break
  double l0 = 0.0;                ///< if > 0, overrides resolution (L / l0 must be whole)
  double end_time = -1.0;         ///< < 0: the scene's own end time
  double output_interval = 0.02;  ///< simulated seconds between frames (0: no VTK frames)
  std::string output = "out";
  int threads = 0;
  double dt_max = 0.0;         ///< > 0 overrides the default
  double cfl = -1.0;           ///< >= 0 overrides the default
  std::string source = "";     ///< scheme: nd | mixed | hs (empty: default)
  std::string laplacian = "";  ///< standard | hl
  std::string gradient = "";   ///< min | cmps
  std::string surface = "";    ///< nd | count | distribution
  std::string scheme = "";     ///< seed | default (empty: default): the base the flags modify
  std::string gradient_correction = "";  ///< on | off
  std::string dummy_pressure = "";       ///< on | off
  std::string preconditioner = "";       ///< auto | jacobi | ic | eigen-ic | ssor | chebyshev | amg
  int resort_interval = -1;              ///< >= 0 overrides Options::resort_interval
  double neighbor_skin = -1.0;           ///< >= 0 overrides Options::neighbor_skin
  int preconditioner_blocks = -1;        ///< >= 0 overrides SolverOptions::preconditioner_blocks
  bool solid_layer = false;  ///< permeable_slope_2d: make the layer solid (the reference case)
  bool quiet = false;
  bool help = false;
  /// The flags given on the command line ("--output", ...): a scene file's own values hold
  /// unless the flag overrides them.
  std::set<std::string> given;

  bool is_given(const std::string& flag) const { return given.count(flag) > 0; }
};

/// True if `scene` names a scene file (ends in .toml) rather than a built-in scene.
bool is_scene_file(const std::string& scene);

/// Throws mps::InputError naming the flag and its value.
RunOptions parse_run_options(const std::vector<std::string>& arguments);

std::string usage();

}  // namespace mps::runner
