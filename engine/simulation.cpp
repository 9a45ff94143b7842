/// @brief Simulation: the public methods over the state in simulation_impl.hpp.
#include "mps/simulation.hpp"

#include "simulation_impl.hpp"

namespace mps {

const char* to_string(TimeStepLimit limit) noexcept {
  switch (limit) {
    case TimeStepLimit::fixed:
      return "fixed";
    case TimeStepLimit::maximum:
      return "dt_max";
    case TimeStepLimit::cfl:
      return "cfl";
    case TimeStepLimit::guard:
      return "guard";
    case TimeStepLimit::viscous:
      return "viscous";
  }
  return "?";
}

template <int Dim>
ParticleCounts count_by_kind(const ParticleView<Dim>& particles) {
  ParticleCounts counts;
  for (const ParticleKind kind : particles.kind) {
    switch (kind) {
      case ParticleKind::fluid:
        ++counts.fluid;
        break;
      case ParticleKind::wall:
        ++counts.wall;
        break;
      case ParticleKind::dummy:
        ++counts.dummy;
        break;
    }
  }
  return counts;
}

template <int Dim>
Simulation<Dim>::Simulation(const Scene<Dim>& scene, const Options& options)
    : impl_(std::make_unique<Impl>(scene, options)) {
  impl_->saved = impl_->particles.columns();
}

template <int Dim>
Simulation<Dim>::~Simulation() = default;
template <int Dim>
Simulation<Dim>::Simulation(Simulation&&) noexcept = default;
template <int Dim>
Simulation<Dim>& Simulation<Dim>::operator=(Simulation&&) noexcept = default;

template <int Dim>
StepReport Simulation<Dim>::step() {
  return impl_->step();
}

template <int Dim>
void Simulation<Dim>::advance_to(double end_time,
                                 const std::function<void(const StepReport&)>& on_step) {
  // Stop within a billionth of dt_max of the end: accumulated rounding of time += dt must not
  // cost an extra step.
  const double tolerance = 1e-9 * impl_->options.time_step.dt_max;
  while (impl_->time < end_time - tolerance) {
    const StepReport report = impl_->step();
    if (on_step)
      on_step(report);
  }
}

template <int Dim>
double Simulation<Dim>::time() const noexcept {
  return impl_->time;
}
template <int Dim>
std::size_t Simulation<Dim>::step_count() const noexcept {
  return impl_->step_index;
}
template <int Dim>
ParticleView<Dim> Simulation<Dim>::particles() const {
  return impl_->particles.view();
}
template <int Dim>
ParticleCounts Simulation<Dim>::counts() const {
  return count_by_kind(particles());
}
template <int Dim>
const Scene<Dim>& Simulation<Dim>::scene() const noexcept {
  return impl_->scene;
}
template <int Dim>
const Options& Simulation<Dim>::options() const noexcept {
  return impl_->options;
}
template <int Dim>
const LatticeConstants& Simulation<Dim>::constants() const noexcept {
  return impl_->constants;
}

template class Simulation<2>;
template class Simulation<3>;
template ParticleCounts count_by_kind<2>(const ParticleView<2>&);
template ParticleCounts count_by_kind<3>(const ParticleView<3>&);

}  // namespace mps
