/// @brief Records a scene file's probes over a run: a row of values per sample (the CSV columns of
/// probe_columns()) and the figures that need the whole record (a breaker's breaking point).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "mps/scene_file.hpp"

namespace mps {

template <int Dim>
class ProbeRecorder {
 public:
  /// `n0`: the number density of the full lattice (Simulation::constants().n0_number_density).
  ProbeRecorder(std::vector<Probe<Dim>> probes, const Scene<Dim>& scene, double n0);

  const std::vector<std::string>& columns() const noexcept { return columns_; }

  /// The probes' values on `particles` at `time`, in the order of columns(); the breakers'
  /// values are kept for summary().
  std::vector<double> sample(const ParticleView<Dim>& particles, double time);

  /// Key and value of each figure over the record: for a breaker probe NAME, NAME_wave_height,
  /// NAME_broke (0 or 1), NAME_breaking_time, NAME_breaking_x, NAME_breaking_z, NAME_run_up,
  /// NAME_secondary_jet, NAME_bore_front (summarize_breaker()), and its NAME_toe and
  /// NAME_still_water_level. Empty without breaker probes.
  std::vector<std::pair<std::string, double>> summary() const;

 private:
  struct BreakerRecord {
    const BreakerProbe* probe = nullptr;
    std::size_t first_column = 0;
    std::vector<BreakerSample> samples;
  };
  std::vector<Probe<Dim>> probes_;
  Scene<Dim> scene_;
  double n0_;
  std::vector<std::string> columns_;
  std::vector<BreakerRecord> breakers_;
};

extern template class ProbeRecorder<2>;
extern template class ProbeRecorder<3>;

}  // namespace mps
