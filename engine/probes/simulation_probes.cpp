/// @brief The probes on a Simulation, over the particle-view probes.
#include "mps/simulation_probes.hpp"

namespace mps {

template <int Dim>
FrontProbeOptions front_probe_options(const Simulation<Dim>& simulation, const FrontRule& rule) {
  const Scene<Dim>& scene = simulation.scene();
  return FrontProbeOptions{scene.l0, scene.tank.lo[Dim - 1], scene.tank.lo[0], rule};
}

template <int Dim>
double surge_front(const Simulation<Dim>& simulation, const FrontRule& rule) {
  return surge_front(simulation.particles(), front_probe_options(simulation, rule));
}

template <int Dim>
double column_height(const Simulation<Dim>& simulation, const FrontRule& rule) {
  return column_height(simulation.particles(), front_probe_options(simulation, rule));
}

template <int Dim>
double water_level(const Simulation<Dim>& simulation, double gauge) {
  const Scene<Dim>& scene = simulation.scene();
  return water_level(simulation.particles(), gauge, scene.tank.lo[Dim - 1], scene.l0);
}

template <int Dim>
Energies fluid_energies(const Simulation<Dim>& simulation) {
  const Scene<Dim>& scene = simulation.scene();
  return fluid_energies(simulation.particles(), scene.fluid.density, scene.l0, scene.gravity);
}

template <int Dim>
double volume_drift(const Simulation<Dim>& simulation) {
  return volume_drift(simulation.particles(), simulation.constants().n0_number_density);
}

template FrontProbeOptions front_probe_options<2>(const Simulation<2>&, const FrontRule&);
template FrontProbeOptions front_probe_options<3>(const Simulation<3>&, const FrontRule&);
template double surge_front<2>(const Simulation<2>&, const FrontRule&);
template double surge_front<3>(const Simulation<3>&, const FrontRule&);
template double column_height<2>(const Simulation<2>&, const FrontRule&);
template double column_height<3>(const Simulation<3>&, const FrontRule&);
template double water_level<2>(const Simulation<2>&, double);
template double water_level<3>(const Simulation<3>&, double);
template Energies fluid_energies<2>(const Simulation<2>&);
template Energies fluid_energies<3>(const Simulation<3>&);
template double volume_drift<2>(const Simulation<2>&);
template double volume_drift<3>(const Simulation<3>&);

}  // namespace mps
