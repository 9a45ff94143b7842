/// @brief Breaking-wave probes: overturning jet, run-up, splash and bore height.
#include "mps/wave_probes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "mps/error.hpp"
#include "mps/field_probes.hpp"

namespace mps {
namespace {

void require_spacing(double l0) {
  if (!(std::isfinite(l0) && l0 > 0))
    throw InputError("l0", std::to_string(l0), "must be positive and finite");
}

}  // namespace

template <int Dim>
std::optional<ProfilePoint> overturning_jet(const ParticleView<Dim>& particles, double x_from,
                                            double l0, double min_gap, std::size_t min_particles) {
  require_spacing(l0);
  // Fluid particles by column of width l0: (height, x), sorted by height.
  std::map<long, std::vector<std::array<double, 2>>> columns;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind[i] != ParticleKind::fluid || particles.position[0][i] < x_from - 2 * l0)
      continue;  // (particles just before x_from still count as the water below)
    const double x = particles.position[0][i];
    columns[static_cast<long>(std::floor((x - x_from) / l0))].push_back(
        {double(particles.position[Dim - 1][i]), x});
  }
  for (auto& entry : columns)
    std::sort(entry.second.begin(), entry.second.end());
  // P hangs over the water when, within |dx| < l0 of it (a band two spacings wide, which no
  // gap of the bulk crosses), nothing lies in [z_P - min_gap l0, z_P), something lies lower,
  // and at least min_particles - 1 particles lie above it within |dx| < l0 / 2 and 2 l0.
  std::optional<ProfilePoint> jet;
  for (const auto& [column, members] : columns) {
    for (const auto& p : members) {
      if (p[1] < x_from)
        continue;
      bool air_below = true, water_below = false;
      std::size_t above = 0;
      for (long c = column - 1; c <= column + 1 && air_below; ++c) {
        const auto found = columns.find(c);
        if (found == columns.end())
          continue;
        for (const auto& q : found->second) {
          const double dx = std::abs(q[1] - p[1]), dz = q[0] - p[0];
          if (dx >= l0 || (dx == 0 && dz == 0))
            continue;
          if (dz < 0 && dz >= -min_gap * l0) {
            air_below = false;
            break;
          }
          water_below = water_below || dz < -min_gap * l0;
          if (dz > 0 && dz <= 2 * l0 && dx < 0.5 * l0)
            ++above;
        }
      }
      if (air_below && water_below && above + 1 >= min_particles && (!jet || p[1] > (*jet)[0]))
        jet = ProfilePoint{p[1], p[0]};
    }
  }
  return jet;
}

template <int Dim>
double run_up(const ParticleView<Dim>& particles, const SlopeProfile& slope, double x_from,
              double l0) {
  require_spacing(l0);
  double highest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double x = particles.position[0][i];
    const double z = particles.position[Dim - 1][i];
    if (particles.kind[i] != ParticleKind::fluid || x < x_from || z > slope.bed(x) + 2 * l0)
      continue;
    highest = std::max(highest, z);
  }
  return highest - slope.still_water_level;
}

template <int Dim>
double highest_fluid(const ParticleView<Dim>& particles, const SlopeProfile& slope, double x_from,
                     double l0) {
  require_spacing(l0);
  std::vector<std::size_t> fluid;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind[i] == ParticleKind::fluid)
      fluid.push_back(i);
  }
  std::vector<std::size_t> candidates;
  for (std::size_t i : fluid) {
    if (particles.position[0][i] >= x_from)
      candidates.push_back(i);
  }
  const auto up = [&](std::size_t i) { return double(particles.position[Dim - 1][i]); };
  std::sort(candidates.begin(), candidates.end(),
            [&](std::size_t a, std::size_t b) { return up(a) > up(b); });
  // From the top down, the first particle with two fluid neighbours within 2 l0: a piece of a
  // jet, not a lone droplet.
  for (std::size_t i : candidates) {
    int neighbours = 0;
    for (std::size_t j : fluid) {
      double r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        const double delta = particles.position[d][j] - particles.position[d][i];
        r2 += delta * delta;
      }
      if (j != i && r2 < 4 * l0 * l0 && ++neighbours >= 2)
        return up(i) - slope.still_water_level;
    }
  }
  return -std::numeric_limits<double>::infinity();
}

template <int Dim>
double bore_height(const ParticleView<Dim>& particles, const SlopeProfile& slope, double x_from,
                   double x_to, double l0) {
  require_spacing(l0);
  double highest = -std::numeric_limits<double>::infinity();
  for (double x = x_from + 0.5 * l0; x < x_to; x += l0) {
    const double floor = slope.bed(x) - l0;
    const double level = water_level<Dim>(particles, x, floor, l0);
    if (level > 0)
      highest = std::max(highest, floor + level);
  }
  return highest - slope.still_water_level;
}

template std::optional<ProfilePoint> overturning_jet<2>(const ParticleView<2>&, double, double,
                                                        double, std::size_t);
template std::optional<ProfilePoint> overturning_jet<3>(const ParticleView<3>&, double, double,
                                                        double, std::size_t);
template double run_up<2>(const ParticleView<2>&, const SlopeProfile&, double, double);
template double run_up<3>(const ParticleView<3>&, const SlopeProfile&, double, double);
template double highest_fluid<2>(const ParticleView<2>&, const SlopeProfile&, double, double);
template double highest_fluid<3>(const ParticleView<3>&, const SlopeProfile&, double, double);
template double bore_height<2>(const ParticleView<2>&, const SlopeProfile&, double, double, double);
template double bore_height<3>(const ParticleView<3>&, const SlopeProfile&, double, double, double);

}  // namespace mps

namespace mps {

template <int Dim>
BreakerSample sample_breaker(const ParticleView<Dim>& particles, double time,
                             const BreakerProbes& where) {
  BreakerSample sample;
  sample.time = time;
  const double depth = where.slope.still_water_level - where.slope.floor;
  sample.gauge_elevation =
      water_level<Dim>(particles, where.gauge, where.slope.floor, where.l0) - depth;
  sample.run_up = run_up<Dim>(particles, where.slope, where.slope.toe, where.l0);
  sample.highest = highest_fluid<Dim>(particles, where.slope, where.slope.toe, where.l0);
  sample.bore = bore_height<Dim>(particles, where.slope, where.slope.toe, where.x_end, where.l0);
  sample.jet = overturning_jet<Dim>(particles, where.gauge, where.l0);
  return sample;
}

BreakerSummary summarize_breaker(const std::vector<BreakerSample>& record) {
  BreakerSummary summary;
  for (const auto& sample : record) {
    if (sample.jet && !summary.broke) {
      summary.broke = true;
      summary.breaking_time = sample.time;
      summary.breaking_x = (*sample.jet)[0];
      summary.breaking_z = (*sample.jet)[1];
    }
    if (!summary.broke)
      summary.wave_height = std::max(summary.wave_height, sample.gauge_elevation);
    summary.run_up = std::max(summary.run_up, sample.run_up);
  }
  if (!summary.broke)
    return summary;
  for (const auto& sample : record) {
    const double after = sample.time - summary.breaking_time;
    if (after >= 0.15 && after <= 0.55)
      summary.secondary_jet = std::max(summary.secondary_jet, sample.highest);
    if (after >= 0.7 && after <= 1.1)
      summary.bore_front = std::max(summary.bore_front, sample.bore);
  }
  return summary;
}

template BreakerSample sample_breaker<2>(const ParticleView<2>&, double, const BreakerProbes&);
template BreakerSample sample_breaker<3>(const ParticleView<3>&, double, const BreakerProbes&);

}  // namespace mps
