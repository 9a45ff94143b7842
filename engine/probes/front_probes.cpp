/// @brief Surge front and residual column height, robust to detached splash.
#include <algorithm>
#include <vector>

#include "mps/error.hpp"
#include "mps/probes.hpp"

namespace mps {
namespace {

/// Sorted coordinates (along `along`) of fluid particles whose `across` coordinate lies within
/// the band [across_origin, across_origin + band).
template <int Dim>
std::vector<Real> band_coordinates(const ParticleView<Dim>& particles, int along, int across,
                                   Real across_origin, Real band) {
  std::vector<Real> values;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind[i] != ParticleKind::fluid)
      continue;
    const Real offset = particles.position[across][i] - across_origin;
    if (offset >= 0 && offset < band)
      values.push_back(particles.position[along][i]);
  }
  std::sort(values.begin(), values.end());
  return values;
}

/// Walks out from `origin` through sorted coordinates; returns the extent of the connected run
/// (last coordinate before a gap wider than max_gap, plus half a spacing), from origin.
Real connected_extent(const std::vector<Real>& sorted, Real origin, Real l0, Real max_gap) {
  Real last = origin - Real(0.5) * l0;  // a particle at the wall sits half a spacing out
  bool any = false;
  for (Real value : sorted) {
    if (value - last > max_gap)
      break;
    last = value;
    any = true;
  }
  return any ? last + Real(0.5) * l0 - origin : Real(0);
}

void check(const FrontProbeOptions& where) {
  if (!(where.l0 > 0))
    throw InputError("FrontProbeOptions.l0", std::to_string(where.l0), "must be positive");
  if (!(where.rule.band > 0))
    throw InputError("FrontProbeOptions.rule.band", std::to_string(where.rule.band),
                     "must be positive");
  if (!(where.rule.max_gap > 0)) {
    throw InputError("FrontProbeOptions.rule.max_gap", std::to_string(where.rule.max_gap),
                     "must be positive");
  }
}

}  // namespace

template <int Dim>
double surge_front(const ParticleView<Dim>& particles, const FrontProbeOptions& where) {
  check(where);
  const auto xs = band_coordinates(particles, 0, Dim - 1, where.floor, where.rule.band * where.l0);
  return connected_extent(xs, where.wall, where.l0, where.rule.max_gap * where.l0);
}

template <int Dim>
double column_height(const ParticleView<Dim>& particles, const FrontProbeOptions& where) {
  check(where);
  const auto ys = band_coordinates(particles, Dim - 1, 0, where.wall, where.rule.band * where.l0);
  return connected_extent(ys, where.floor, where.l0, where.rule.max_gap * where.l0);
}

template double surge_front<2>(const ParticleView<2>&, const FrontProbeOptions&);
template double surge_front<3>(const ParticleView<3>&, const FrontProbeOptions&);
template double column_height<2>(const ParticleView<2>&, const FrontProbeOptions&);
template double column_height<3>(const ParticleView<3>&, const FrontProbeOptions&);

}  // namespace mps
