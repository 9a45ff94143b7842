/// @brief Probes that turn particles into the numbers experiments report.
#pragma once

#include "mps/particles.hpp"

namespace mps {

/// What counts as the fluid on the floor (or beside the wall) and what as splash: the rule of
/// the front probes, the same in FrontProbeOptions, in a scene file's FrontProbe and in the
/// probes on a Simulation (mps/simulation_probes.hpp).
struct FrontRule {
  /// Band above the floor (or beside the wall) that counts as "on" it, in l0.
  double band = 1.5;
  /// A gap between consecutive particles in the band wider than this (in l0) ends the
  /// connected fluid: particles beyond it are splash and are ignored.
  double max_gap = 2.5;
};

/// Where the probes look and what counts as splash.
struct FrontProbeOptions {
  double l0 = 0.0;     ///< particle spacing [m]
  double floor = 0.0;  ///< height of the tank floor (interior) [m]
  double wall = 0.0;   ///< position of the wall behind the column (interior) [m]
  FrontRule rule;
};

/// Surge front: distance from the wall to the furthest fluid particle on the floor that is
/// connected to the main body (walking out from the wall, stopping at the first gap wider
/// than max_gap), plus half a spacing (each particle stands for an l0-wide cell). Along axis 0.
template <int Dim>
double surge_front(const ParticleView<Dim>& particles, const FrontProbeOptions& where);

/// Residual column height at the wall: highest fluid particle in the band beside the wall
/// connected to the floor (same gap rule), plus half a spacing, measured from the floor.
template <int Dim>
double column_height(const ParticleView<Dim>& particles, const FrontProbeOptions& where);

}  // namespace mps
