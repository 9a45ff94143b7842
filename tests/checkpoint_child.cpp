/// @brief Helper process of tests/test_checkpoint.cpp: restores the checkpoint FILE if it
/// exists, then steps the coarse 2D dam break and writes FILE after every step, until killed.
#include <filesystem>
#include <iostream>

#include "mps/mps.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " FILE\n";
    return 2;
  }
  const std::filesystem::path file = argv[1];
  mps::DamBreakParameters parameters;
  parameters.resolution = 10;  // the scene test_checkpoint.cpp restores into
  mps::Simulation<2> simulation(mps::dam_break_scene<2>(parameters));
  if (std::filesystem::exists(file))
    mps::restore_checkpoint(simulation, file);
  while (true) {
    simulation.step();
    mps::write_checkpoint(simulation, file);
  }
}
