/// @brief The probes on a Simulation: what the particle-view probes (probes.hpp,
/// field_probes.hpp) take by hand (the spacing, the tank's floor and wall, the fluid's density,
/// gravity, the lattice's number density) read from the simulation's scene and constants.
#pragma once

#include "mps/field_probes.hpp"
#include "mps/probes.hpp"
#include "mps/simulation.hpp"

namespace mps {

/// Where the front probes of `simulation` look: its spacing, the tank's floor and the wall at
/// tank.lo[0], with `rule`.
template <int Dim>
FrontProbeOptions front_probe_options(const Simulation<Dim>& simulation,
                                      const FrontRule& rule = {});

/// surge_front() of the simulation's particles, measured from the tank's wall and floor.
template <int Dim>
double surge_front(const Simulation<Dim>& simulation, const FrontRule& rule = {});

/// column_height() of the simulation's particles, measured from the tank's floor.
template <int Dim>
double column_height(const Simulation<Dim>& simulation, const FrontRule& rule = {});

/// water_level() at x = `gauge` above the tank's floor.
template <int Dim>
double water_level(const Simulation<Dim>& simulation, double gauge);

/// fluid_energies() with the scene's density, spacing and gravity.
template <int Dim>
Energies fluid_energies(const Simulation<Dim>& simulation);

/// volume_drift() against the lattice number density n0 of the simulation.
template <int Dim>
double volume_drift(const Simulation<Dim>& simulation);

}  // namespace mps
