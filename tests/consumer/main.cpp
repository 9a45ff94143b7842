// A tiny application built against the installed mps package: a few steps of the dam break.
#include <mps/mps.hpp>

#include <cstdio>

int main() {
  mps::DamBreakParameters dam;
  dam.resolution = 8;
  mps::Simulation<2> simulation(mps::dam_break_scene<2>(dam));
  for (int k = 0; k < 5; ++k)
    simulation.step();
  const auto counts = simulation.counts();
  std::printf("consumer: %zu fluid particles after %zu steps, t = %g s\n", counts.fluid,
              simulation.step_count(), simulation.time());
  return counts.fluid == 128 && simulation.step_count() == 5 ? 0 : 1;
}
