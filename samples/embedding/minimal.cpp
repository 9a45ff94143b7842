/// @brief The README's embedding example, built as a sample so that it keeps compiling.
#include <iostream>
#include <mps/mps.hpp>

int main() {
  mps::DamBreakParameters dam;  // L = 0.146 m, L / l0 = 20
  mps::Simulation<2> simulation(mps::dam_break_scene<2>(dam), mps::Options{});
  mps::FrontProbeOptions probe;
  probe.l0 = simulation.scene().l0;
  simulation.advance_to(0.2, [](const mps::StepReport& report) {
    if (!report.solver.converged)
      std::cerr << "PCG did not converge at t = " << report.time << "\n";
  });
  std::cout << "front at t = 0.2 s: " << mps::surge_front(simulation.particles(), probe) << " m\n";
}
