/// @brief Checkpoints of a distributed run: written by all the ranks of the launch, restored by
/// half of them (a communicator split off the world) and by one process, each continuation
/// follows the run that was never stopped; bad files are refused on every rank alike.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "distributed/distributed_simulation.hpp"
#include "distributed_fixture.hpp"

namespace {

using mps::distributed::Communicator;
using mps::distributed::DistributedSimulation;
using mps::testing::on_every_rank;

/// The ranks [0, half) and [half, size) of the world as two communicators (freed at the end).
class SplitCommunicator {
 public:
  explicit SplitCommunicator(const Communicator& world) {
    const int half = std::max(1, world.size() / 2);
    MPI_Comm_split(world.handle(), world.rank() < half ? 0 : 1, world.rank(), &comm_);
  }
  ~SplitCommunicator() { MPI_Comm_free(&comm_); }
  SplitCommunicator(const SplitCommunicator&) = delete;
  SplitCommunicator& operator=(const SplitCommunicator&) = delete;
  MPI_Comm handle() const { return comm_; }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
};

struct Probes {
  double front = 0, kinetic = 0, potential = 0;
  std::size_t fluid = 0;
};

template <int Dim>
Probes probes_of(const DistributedSimulation<Dim>& simulation) {
  const auto energies = mps::distributed::distributed_energies(simulation);
  return {mps::distributed::distributed_surge_front(simulation), energies.kinetic,
          energies.potential, mps::distributed::distributed_fluid_count(simulation)};
}

/// Within the 1e-6 bounds of the distributed run tests (test_distributed_run.cpp).
bool close(const Probes& a, const Probes& b) {
  constexpr double column_width = 0.146;
  return a.fluid == b.fluid && std::abs(a.front - b.front) <= 1e-6 * column_width &&
         std::abs(a.kinetic - b.kinetic) <= 1e-6 * std::abs(b.kinetic) &&
         std::abs(a.potential - b.potential) <= 1e-6 * std::abs(b.potential);
}

template <int Dim>
void check_restart(double resolution, int before, int after) {
  const Communicator world;
  mps::DamBreakParameters parameters;
  parameters.resolution = resolution;
  const auto scene = mps::dam_break_scene<Dim>(parameters);
  mps::Options options;
  options.threads = 1;
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("mps_distributed_checkpoint_" + std::to_string(Dim) + "d_" +
                                      std::to_string(world.size()) + "_ranks.mpsckpt");

  DistributedSimulation<Dim> whole(world, scene, options);
  for (int s = 0; s < before; ++s)
    whole.step();
  whole.write_checkpoint(file);
  const double written_at = whole.time();
  for (int s = 0; s < after; ++s)
    whole.step();
  const Probes uninterrupted = probes_of(whole);

  // Half of the ranks restore it and go on.
  const SplitCommunicator split(world);
  const Communicator half(split.handle());
  DistributedSimulation<Dim> restarted(half, scene, options);
  restarted.restore_checkpoint(file);
  CHECK(on_every_rank(world, restarted.time() == written_at));
  CHECK(on_every_rank(world, restarted.step_count() == static_cast<std::size_t>(before)));
  for (int s = 0; s < after; ++s)
    restarted.step();
  CHECK(on_every_rank(world, close(probes_of(restarted), uninterrupted)));

  // One process reads the same file.
  mps::Simulation<Dim> alone(scene, options);
  mps::restore_checkpoint(alone, file);
  CHECK(on_every_rank(world, alone.time() == written_at));
  for (int s = 0; s < after; ++s)
    alone.step();
  const auto energies = mps::fluid_energies(alone);
  const Probes one{mps::surge_front(alone, mps::FrontRule{}), energies.kinetic, energies.potential,
                   alone.counts().fluid};
  CHECK(on_every_rank(world, close(one, uninterrupted)));

  // A checkpoint of another scene is refused by every rank with the same field.
  mps::DamBreakParameters other = parameters;
  other.resolution = resolution + 2;
  DistributedSimulation<Dim> different(world, mps::dam_break_scene<Dim>(other), options);
  std::string field;
  try {
    different.restore_checkpoint(file);
  } catch (const mps::CheckpointError& error) {
    field = error.field();
  }
  CHECK(on_every_rank(world, field == "checkpoint.scene_fingerprint"));
  world.barrier();
  if (world.rank() == 0)
    std::filesystem::remove(file);
}

}  // namespace

TEST_CASE("a 2D checkpoint of all the ranks restarts on half of them and on one process",
          "[distributed]") {
  check_restart<2>(20, 60, 60);
}

TEST_CASE("a 3D checkpoint of all the ranks restarts on half of them and on one process",
          "[distributed]") {
  check_restart<3>(8, 30, 20);
}
