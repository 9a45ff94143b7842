/// @brief The probes of a scene file evaluated on particles: one CSV column each (vectors and
/// energies have several), by the functions of probes.hpp and field_probes.hpp.
#include <limits>
#include <string>
#include <vector>

#include "mps/field_probes.hpp"
#include "mps/pressure_sensor.hpp"
#include "mps/probes.hpp"
#include "mps/scene_file.hpp"
#include "mps/wave_probes.hpp"

namespace mps {
namespace {

/// 1.1 l0 reaches the nearest row of particles around a point on the lattice.
constexpr double default_radius_in_l0 = 1.1;

}  // namespace

template <int Dim>
BreakerProbes breaker_probes(const BreakerProbe& probe, const Scene<Dim>& scene) {
  BreakerProbes where;
  where.l0 = scene.l0;
  where.slope.toe = probe.toe;
  where.slope.slope = probe.slope;
  where.slope.floor = scene.tank.lo[Dim - 1];
  where.slope.still_water_level = probe.still_water_level;
  where.gauge = probe.gauge;
  where.x_end = scene.tank.hi[0];
  return where;
}

template <int Dim>
std::vector<std::string> probe_columns(const std::vector<Probe<Dim>>& probes) {
  std::vector<std::string> columns;
  for (const auto& probe : probes) {
    if (const auto* force = std::get_if<WallForceProbe<Dim>>(&probe)) {
      for (int d = 0; d < Dim; ++d)
        columns.push_back(force->name + "_" + std::to_string(d));
    } else if (const auto* fluid = std::get_if<FluidProbe>(&probe);
               fluid && fluid->quantity == FluidProbe::Quantity::energies) {
      columns.push_back(fluid->name + "_kinetic");
      columns.push_back(fluid->name + "_potential");
    } else if (const auto* breaker = std::get_if<BreakerProbe>(&probe)) {
      for (const char* part : {"_gauge_eta", "_run_up", "_highest", "_bore", "_jet_x", "_jet_z"})
        columns.push_back(breaker->name + part);
    } else {
      columns.push_back(std::visit([](const auto& p) { return p.name; }, probe));
    }
  }
  return columns;
}

template <int Dim>
std::vector<double> probe_values(const std::vector<Probe<Dim>>& probes,
                                 const ParticleView<Dim>& particles, const Scene<Dim>& scene,
                                 double n0) {
  std::vector<double> values;
  const double floor = scene.tank.lo[Dim - 1];
  // Without wall particles (distance-field walls) a pressure probe reads the wall's surface
  // pressure from the fluid beside it (surface_pressure_at).
  const bool wall_particles = has_wall_particles(particles.kind);
  for (const auto& probe : probes) {
    if (const auto* level = std::get_if<WaterLevelProbe>(&probe)) {
      values.push_back(water_level(particles, level->x, floor, scene.l0));
    } else if (const auto* sensor = std::get_if<PressureProbe<Dim>>(&probe)) {
      const double radius = sensor->radius > 0 ? sensor->radius : default_radius_in_l0 * scene.l0;
      if (!wall_particles) {
        values.push_back(surface_pressure_at(particles, sensor->point, radius, scene.fluid.density,
                                             scene.gravity)
                             .pressure);
      } else {
        values.push_back(sensor->wall_only
                             ? wall_pressure_at(particles, sensor->point, radius).pressure
                             : pressure_at(particles, sensor->point, radius).pressure);
      }
    } else if (const auto* sensor = std::get_if<PressureSensorProbe<Dim>>(&probe)) {
      values.push_back(wall_particles ? face_pressure(particles, sensor->face, scene.l0).pressure
                                      : face_pressure_from_fluid(particles, sensor->face, scene.l0,
                                                                 scene.fluid.density, scene.gravity)
                                            .pressure);
    } else if (const auto* force = std::get_if<WallForceProbe<Dim>>(&probe)) {
      const Vec<Dim> f = wall_force(particles, force->region, force->normal, scene.l0);
      values.insert(values.end(), f.begin(), f.end());
    } else if (const auto* front = std::get_if<FrontProbe>(&probe)) {
      FrontProbeOptions where;
      where.l0 = scene.l0;
      where.floor = floor;
      where.wall = scene.tank.lo[0];
      where.rule = front->rule;
      values.push_back(front->quantity == FrontProbe::Quantity::surge_front
                           ? surge_front(particles, where)
                           : column_height(particles, where));
    } else if (const auto* fluid = std::get_if<FluidProbe>(&probe)) {
      if (fluid->quantity == FluidProbe::Quantity::energies) {
        const Energies energies =
            fluid_energies(particles, scene.fluid.density, scene.l0, scene.gravity);
        values.push_back(energies.kinetic);
        values.push_back(energies.potential);
      } else {
        values.push_back(volume_drift(particles, n0));
      }
    } else if (const auto* breaker = std::get_if<BreakerProbe>(&probe)) {
      const BreakerSample sample = sample_breaker(particles, 0.0, breaker_probes(*breaker, scene));
      const double none = std::numeric_limits<double>::quiet_NaN();
      values.insert(values.end(),
                    {sample.gauge_elevation, sample.run_up, sample.highest, sample.bore,
                     sample.jet ? (*sample.jet)[0] : none, sample.jet ? (*sample.jet)[1] : none});
    }
  }
  return values;
}

template BreakerProbes breaker_probes<2>(const BreakerProbe&, const Scene<2>&);
template BreakerProbes breaker_probes<3>(const BreakerProbe&, const Scene<3>&);
template std::vector<std::string> probe_columns<2>(const std::vector<Probe<2>>&);
template std::vector<std::string> probe_columns<3>(const std::vector<Probe<3>>&);
template std::vector<double> probe_values<2>(const std::vector<Probe<2>>&, const ParticleView<2>&,
                                             const Scene<2>&, double);
template std::vector<double> probe_values<3>(const std::vector<Probe<3>>&, const ParticleView<3>&,
                                             const Scene<3>&, double);

}  // namespace mps
