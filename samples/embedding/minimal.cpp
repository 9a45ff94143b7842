/// @brief The README's embedding example, built as a sample and run by the tests.
#include <iostream>
#include <mps/mps.hpp>

int main() {
  mps::Simulation<2> simulation(mps::dam_break_scene<2>(), mps::Options{});  // L/l0 = 20
  simulation.add_frame_observer(0.05, [](const mps::Simulation<2>& sim, std::size_t frame) {
    std::cout << "frame " << frame << " t = " << sim.time() << " s, kinetic "
              << mps::fluid_energies(sim).kinetic << " J/m\n";
  });
  const mps::AdvanceResult run = simulation.advance_to(0.2);
  std::cout << run.steps << " steps; front at " << mps::surge_front(simulation) << " m\n";
}
