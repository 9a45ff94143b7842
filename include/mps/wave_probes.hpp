/// @brief Probes of breaking waves on a slope: overturning jet, run-up, splash and bore
/// height. Each reads a ParticleView (profile plane: axis 0 and the vertical axis Dim - 1).
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

#include "mps/particles.hpp"
#include "mps/scene.hpp"

namespace mps {

/// A bed that is flat at `floor` up to `toe`, then rises with `slope` (rise over run).
struct SlopeProfile {
  double toe = 0.0;                ///< x of the slope's toe [m]
  double slope = 0.1;              ///< rise over run
  double floor = 0.0;              ///< height of the flat bed [m]
  double still_water_level = 0.0;  ///< height of the still water surface [m]
  double bed(double x) const { return floor + std::max(0.0, slope * (x - toe)); }
};

/// An overturning jet (shoreward of x_from): a fluid particle P with air under it (no fluid
/// particle within |dx| < l0 and min_gap l0 below it), water further down in that band, and
/// at least min_particles - 1 fluid particles on top of it (|dx| < l0 / 2, up to 2 l0): the
/// crest's front face has passed the vertical and hangs over the water. Of all such particles,
/// the one furthest shoreward (the jet's tip).
template <int Dim>
std::optional<ProfilePoint> overturning_jet(const ParticleView<Dim>& particles, double x_from,
                                            double l0, double min_gap = 2.0,
                                            std::size_t min_particles = 2);

/// Run-up: elevation above the still water level of the highest fluid particle on the slope
/// (within 2 l0 above its bed, or inside it), over x >= x_from.
template <int Dim>
double run_up(const ParticleView<Dim>& particles, const SlopeProfile& slope, double x_from,
              double l0);

/// Elevation above the still water level of the highest fluid particle over x >= x_from that
/// has at least two fluid neighbours within 2 l0 (jets count, lone droplets do not).
template <int Dim>
double highest_fluid(const ParticleView<Dim>& particles, const SlopeProfile& slope, double x_from,
                     double l0);

/// Bore height: the largest elevation above the still water level of a connected water column
/// standing on the bed (mps::water_level from one spacing below the bed), over columns of width
/// l0 from x_from to x_to: detached splash does not count.
template <int Dim>
double bore_height(const ParticleView<Dim>& particles, const SlopeProfile& slope, double x_from,
                   double x_to, double l0);

}  // namespace mps

namespace mps {

/// Where the breaker probes look.
struct BreakerProbes {
  SlopeProfile slope;
  double gauge = 0.0;  ///< x of the wave gauge over the flat bed [m]
  double l0 = 0.0;
  double x_end = 0.0;  ///< shoreward end of the bore scan (the tank's right wall) [m]
};

/// One instant of a breaker record.
struct BreakerSample {
  double time = 0.0;
  double gauge_elevation = 0.0;     ///< water level at the gauge above the still water [m]
  double run_up = 0.0;              ///< mps::run_up over x >= toe [m]
  double highest = 0.0;             ///< mps::highest_fluid over x >= toe [m]
  double bore = 0.0;                ///< mps::bore_height from the toe to x_end [m]
  std::optional<ProfilePoint> jet;  ///< mps::overturning_jet over x >= the gauge
};

template <int Dim>
BreakerSample sample_breaker(const ParticleView<Dim>& particles, double time,
                             const BreakerProbes& where);

/// What a breaker record shows, times measured from the breaking time t_b as the seed's
/// figures are (t = 0: jet generation).
struct BreakerSummary {
  double wave_height = 0.0;  ///< crest elevation at the gauge above the still water, before t_b
  bool broke = false;
  double breaking_time = 0.0;  ///< first sample with an overturning jet [s]
  double breaking_x = 0.0;     ///< its position [m]
  double breaking_z = 0.0;
  double run_up = 0.0;         ///< largest run-up over the record [m]
  double secondary_jet = 0.0;  ///< largest highest-fluid elevation over t_b + [0.15, 0.55] s
  double bore_front = 0.0;     ///< largest bore height over t_b + [0.7, 1.1] s
};

BreakerSummary summarize_breaker(const std::vector<BreakerSample>& record);

}  // namespace mps
