/// @brief ProbeRecorder: probe rows and the breakers' records.
#include "mps/probe_recorder.hpp"

#include <cmath>
#include <string>

#include "mps/error.hpp"

namespace mps {

template <int Dim>
ProbeRecorder<Dim>::ProbeRecorder(std::vector<Probe<Dim>> probes, const Scene<Dim>& scene,
                                  double n0)
    : probes_(std::move(probes)), scene_(scene), n0_(n0), columns_(probe_columns(probes_)) {
  std::size_t column = 0;
  for (const auto& probe : probes_) {
    const std::size_t width = probe_columns(std::vector<Probe<Dim>>{probe}).size();
    if (const auto* breaker = std::get_if<BreakerProbe>(&probe))
      breakers_.push_back(BreakerRecord{breaker, column, {}});
    if (const auto* sensor = std::get_if<PressureSensorProbe<Dim>>(&probe))
      sensors_.push_back(SensorState{sensor, SensorRecord(sensor->sampling_rate)});
    column += width;
  }
}

template <int Dim>
std::vector<double> ProbeRecorder<Dim>::sample(const ParticleView<Dim>& particles, double time) {
  std::vector<double> values = probe_values(probes_, particles, scene_, n0_);
  for (BreakerRecord& record : breakers_) {
    const double* v = values.data() + record.first_column;  // the columns of probe_columns()
    BreakerSample sample;
    sample.time = time;
    sample.gauge_elevation = v[0];
    sample.run_up = v[1];
    sample.highest = v[2];
    sample.bore = v[3];
    if (!std::isnan(v[4]))
      sample.jet = ProfilePoint{v[4], v[5]};
    record.samples.push_back(sample);
  }
  return values;
}

template <int Dim>
void ProbeRecorder<Dim>::observe_step(const ParticleView<Dim>& particles, double begin,
                                      double end) {
  if (sensors_.empty())
    return;
  // Without wall particles (distance-field walls) the face reads the fluid beside it.
  const bool wall_particles = has_wall_particles(particles.kind);
  for (SensorState& sensor : sensors_) {
    const FaceReading reading =
        wall_particles ? face_pressure(particles, sensor.probe->face, scene_.l0)
                       : face_pressure_from_fluid(particles, sensor.probe->face, scene_.l0,
                                                  scene_.fluid.density, scene_.gravity);
    if (reading.covered == 0) {
      std::string center;
      for (const double c : sensor.probe->face.center)
        center += (center.empty() ? "[" : ", ") + std::to_string(c);
      throw InputError("probes." + sensor.probe->name + ".center", center + "]",
                       "the sensor's face lies on no wall particle (its centre must be on a "
                       "wall surface, the normal pointing into the wall)");
    }
    sensor.record.add(begin, end, reading.pressure);
  }
}

template <int Dim>
std::vector<std::pair<std::string, std::vector<SensorSample>>> ProbeRecorder<Dim>::sensor_samples()
    const {
  std::vector<std::pair<std::string, std::vector<SensorSample>>> records;
  for (const SensorState& sensor : sensors_)
    records.emplace_back(sensor.probe->name, sensor.record.samples());
  return records;
}

template <int Dim>
std::vector<std::pair<std::string, double>> ProbeRecorder<Dim>::summary() const {
  std::vector<std::pair<std::string, double>> figures;
  for (const SensorState& sensor : sensors_) {
    const auto& [from, to] = sensor.probe->plateau;
    const SensorSummary s = sensor.record.summary(from, to);
    const std::string& name = sensor.probe->name;
    figures.insert(figures.end(), {{name + "_peak", s.peak},
                                   {name + "_peak_time", s.peak_time},
                                   {name + "_arrival_time", s.arrival_time},
                                   {name + "_plateau", s.plateau}});
  }
  for (const BreakerRecord& record : breakers_) {
    const BreakerSummary s = summarize_breaker(record.samples);
    const std::string& name = record.probe->name;
    figures.insert(figures.end(), {{name + "_toe", record.probe->toe},
                                   {name + "_still_water_level", record.probe->still_water_level},
                                   {name + "_wave_height", s.wave_height},
                                   {name + "_broke", s.broke ? 1.0 : 0.0},
                                   {name + "_breaking_time", s.breaking_time},
                                   {name + "_breaking_x", s.breaking_x},
                                   {name + "_breaking_z", s.breaking_z},
                                   {name + "_run_up", s.run_up},
                                   {name + "_secondary_jet", s.secondary_jet},
                                   {name + "_bore_front", s.bore_front}});
  }
  return figures;
}

template class ProbeRecorder<2>;
template class ProbeRecorder<3>;

}  // namespace mps
