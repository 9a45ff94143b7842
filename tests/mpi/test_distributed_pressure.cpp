/// @brief The pressure Poisson equation (13) of a real scene solved across the ranks: the
/// engine's stages over each rank's own particles and ghosts (n*, div u*, the free surface,
/// the assembly), then distributed PCG, give the pressure of one process's solve within the
/// solver's tolerance, for each preconditioner (Jacobi, and the rank-local multigrid and
/// incomplete Cholesky blocks).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "distributed/distributed_pressure.hpp"
#include "distributed_fixture.hpp"
#include "scheme/pressure_solve.hpp"

namespace {

using mps::distributed::Communicator;
using mps::testing::on_every_rank;

template <int Dim>
void check_distributed_pressure(
    double resolution, int steps, mps::PreconditionerKind choice,
    mps::DistributedPreconditioner across = mps::DistributedPreconditioner::rank_blocks) {
  const Communicator comm;
  mps::Options options;
  options.solver.preconditioner = choice;
  options.distributed.preconditioner = across;
  options.solver.tolerance = 1e-10;
  const mps::testing::SteppedScene<Dim> stepped(resolution, steps, options);
  const std::size_t total = stepped.particles.size();

  // One process: the stages over the whole store.
  mps::testing::ListedStore<Dim> whole(stepped, stepped.particles);
  {
    const auto context = whole.context();
    const auto density = mps::compute_number_density(context);
    mps::set_pressure_conditions(context);
    mps::assemble_pressure_system(context, density, stepped.dt, whole.workspace.pressure_system);
  }
  const mps::SolverReport serial =
      mps::solve_pressure_system(whole.context(), whole.workspace.pressure_system);
  REQUIRE(serial.converged);
  std::vector<double> serial_pressure(total);
  double largest = 0;
  for (std::size_t i = 0; i < total; ++i) {
    serial_pressure[whole.particles.id()[i]] = whole.particles.pressure()[i];
    largest = std::max(largest, std::abs(whole.particles.pressure()[i]));
  }

  // Across the ranks: own particles and ghosts, the same stages, conditions refreshed.
  mps::ParticleStore<Dim> local = stepped.particles;
  std::vector<std::uint32_t> costs(total, 1);
  const auto decomposition = mps::distributed::MortonDecomposition<Dim>::balanced(
      comm, stepped.grid(), local.positions(), costs);
  mps::distributed::keep_owned_particles(comm, decomposition, local);
  const auto halo =
      mps::distributed::append_ghosts(comm, decomposition, stepped.domain.cell_size, local);
  mps::testing::ListedStore<Dim> mine(stepped, std::move(local));
  const auto context = mine.context();
  const auto density = mps::compute_number_density(context);
  mps::set_pressure_conditions(context);
  mps::distributed::HaloExchange exchange;
  exchange.refresh_columns(
      comm, halo, mine.particles.columns(),
      std::vector<std::size_t>{mine.particles.columns().column_index("number_density"),
                               mine.particles.columns().column_index("condition")});
  auto& system = mine.workspace.pressure_system;
  mps::assemble_pressure_system(context, density, stepped.dt, system);
  const auto result = mps::distributed::solve_distributed_pressure(comm, halo, context, system);
  CHECK(result.solver.converged);
  CHECK(comm.sum(std::uint64_t{result.owned_unknowns}) ==
        whole.workspace.pressure_system.unknown_count);

  // Own rows against one process's pressure: the difference of two solves to a relative
  // residual of 1e-10 (the orders of their sums differ).
  double difference = 0;
  for (std::size_t i = 0; i < halo.owned; ++i)
    difference = std::max(difference, std::abs(mine.particles.pressure()[i] -
                                               serial_pressure[mine.particles.id()[i]]));
  difference = comm.max(difference);
  CHECK(difference <= 1e-6 * largest);
  // Ghost rows hold their owners' solution.
  double ghost_difference = 0;
  for (std::size_t i = halo.owned; i < mine.particles.size(); ++i)
    ghost_difference =
        std::max(ghost_difference,
                 std::abs(mine.particles.pressure()[i] - serial_pressure[mine.particles.id()[i]]));
  CHECK(comm.max(ghost_difference) <= 1e-6 * largest);
  // Jacobi's iteration is the same on every rank count (the preconditioner is local to a
  // row): the iteration counts agree to the rounding of the sums.
  if (choice == mps::PreconditionerKind::jacobi &&
      across == mps::DistributedPreconditioner::rank_blocks)
    CHECK(std::abs(result.solver.iterations - serial.iterations) <= 2 + serial.iterations / 50);
  // The multigrid across the ranks keeps the coupling the blocks cut: its iterations stay near
  // one process's multigrid (3D L/10: 13 on 1, 2 and 4 ranks, where the blocks take 17 and 27);
  // only the aggregates, which stop at the subdomain boundaries, differ.
  if (across == mps::DistributedPreconditioner::multigrid)
    CHECK(result.solver.iterations <= serial.iterations + 2 + serial.iterations / 10);
  if (comm.rank() == 0) {
    std::printf(
        "%dD ranks %d preconditioner %d across %d: one process %d iterations, distributed %d; "
        "max |dP| %.3g of %.3g; halo refreshes %zu, reductions %zu\n",
        Dim, comm.size(), static_cast<int>(choice), static_cast<int>(across), serial.iterations,
        result.solver.iterations, difference, largest, result.counts.halo_refreshes,
        result.counts.reductions);
  }
}

}  // namespace

TEST_CASE("the 2D dam break's pressure solved across ranks is one process's", "[distributed]") {
  for (const auto choice :
       {mps::PreconditionerKind::jacobi, mps::PreconditionerKind::aggregation_multigrid,
        mps::PreconditionerKind::incomplete_cholesky}) {
    check_distributed_pressure<2>(40, 100, choice);
  }
}

TEST_CASE("the 3D dam break's pressure solved across ranks is one process's", "[distributed]") {
  for (const auto choice :
       {mps::PreconditionerKind::jacobi, mps::PreconditionerKind::aggregation_multigrid}) {
    check_distributed_pressure<3>(10, 40, choice);
  }
}

TEST_CASE(
    "the dam break's pressure solved with BoomerAMG, or the multigrid across the ranks, "
    "is one process's",
    "[distributed]") {
  for (const auto across :
       {mps::DistributedPreconditioner::boomeramg, mps::DistributedPreconditioner::multigrid}) {
    check_distributed_pressure<2>(40, 100, mps::PreconditionerKind::aggregation_multigrid, across);
    check_distributed_pressure<3>(10, 40, mps::PreconditionerKind::aggregation_multigrid, across);
  }
}

TEST_CASE("automatic takes the multigrid across the ranks below 512 ranks, BoomerAMG from 512",
          "[distributed]") {
  using mps::DistributedPreconditioner;
  using mps::distributed::resolved_preconditioner;
  CHECK(resolved_preconditioner(DistributedPreconditioner::automatic, 1) ==
        DistributedPreconditioner::multigrid);
  CHECK(resolved_preconditioner(DistributedPreconditioner::automatic, 511) ==
        DistributedPreconditioner::multigrid);
  CHECK(resolved_preconditioner(DistributedPreconditioner::automatic, 512) ==
        DistributedPreconditioner::boomeramg);
  CHECK(resolved_preconditioner(DistributedPreconditioner::rank_blocks, 4096) ==
        DistributedPreconditioner::rank_blocks);
}
