/// @brief Subdomains of a real scene's particles across the ranks of the run: the Morton-range
/// decomposition balances the cost, migration keeps every particle (id and values) exactly
/// once, and the halo gives each own particle every neighbour within the list radius, with the
/// owners' values after a refresh.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "distributed_fixture.hpp"

namespace {

using mps::distributed::Communicator;
using mps::distributed::MortonDecomposition;
using mps::testing::on_every_rank;

/// Every id of `store` across the ranks, sorted.
template <int Dim>
std::vector<std::uint64_t> all_ids(const Communicator& comm, const mps::ParticleStore<Dim>& store,
                                   std::size_t rows) {
  std::vector<std::uint64_t> ids(store.id().begin(), store.id().begin() + rows);
  std::vector<std::uint64_t> all = comm.all_gather_varying(ids);
  std::sort(all.begin(), all.end());
  return all;
}

/// 0, 1, ..., n - 1.
std::vector<std::uint64_t> identity(std::size_t n) {
  std::vector<std::uint64_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  return ids;
}

template <int Dim>
void check_balance_and_migration(double resolution) {
  const Communicator comm;
  const mps::testing::SteppedScene<Dim> stepped(resolution, 20);
  const std::size_t total = stepped.particles.size();
  const auto grid = stepped.grid();
  // Cost per particle: 1 + its row length (the pair loops' work), the same on every rank.
  const mps::testing::ListedStore<Dim> whole(stepped, stepped.particles);
  std::vector<std::uint32_t> costs(total);
  for (std::size_t i = 0; i < total; ++i)
    costs[i] = 1 + static_cast<std::uint32_t>(whole.cache.lists().neighbors(i).size());
  // Each rank passes an interleaved share of the particles, as after a run's migrations.
  mps::ParticleStore<Dim> share = stepped.particles;
  std::vector<std::uint8_t> mine(total);
  std::vector<std::uint32_t> share_costs;
  for (std::size_t i = 0; i < total; ++i) {
    mine[i] = static_cast<int>(i % static_cast<std::size_t>(comm.size())) == comm.rank();
    if (mine[i])
      share_costs.push_back(costs[i]);
  }
  share.columns().keep_rows(mine);
  const auto decomposition =
      MortonDecomposition<Dim>::balanced(comm, grid, share.positions(), share_costs);

  SECTION("the ranks' costs are equal within one cell's cost") {
    std::map<std::uint64_t, double> cell_cost;
    double owned_cost = 0, total_cost = 0;
    for (std::size_t i = 0; i < total; ++i) {
      const std::uint64_t key = decomposition.key_of(stepped.particles.position_of(i));
      cell_cost[key] += costs[i];
      total_cost += costs[i];
      if (decomposition.owner_of_key(key) == comm.rank())
        owned_cost += costs[i];
    }
    double heaviest_cell = 0;
    for (const auto& [key, cost] : cell_cost)
      heaviest_cell = std::max(heaviest_cell, cost);
    const double mean = total_cost / comm.size();
    // A split lies at a cell boundary: a rank's cost misses its share by less than one cell.
    CHECK(on_every_rank(comm, std::abs(owned_cost - mean) <= heaviest_cell));
    const double imbalance = mps::distributed::cost_imbalance(comm, owned_cost);
    CHECK(imbalance >= 1.0);
    CHECK(imbalance <= 1.0 + comm.size() * heaviest_cell / total_cost);
  }

  SECTION("migration keeps every particle once, with its id and values") {
    mps::distributed::migrate_particles(comm, decomposition, share);
    auto ids = share.id();
    const auto& rows = stepped.row_of_id;
    bool owned_here = true, values_kept = true;
    for (std::size_t i = 0; i < share.size(); ++i) {
      owned_here = owned_here && decomposition.owner_of(share.position_of(i)) == comm.rank();
      const std::size_t row = rows[ids[i]];
      for (int d = 0; d < Dim; ++d) {
        values_kept = values_kept && share.position(d)[i] == stepped.particles.position(d)[row] &&
                      share.velocity(d)[i] == stepped.particles.velocity(d)[row];
      }
      values_kept = values_kept && share.pressure()[i] == stepped.particles.pressure()[row] &&
                    share.kind()[i] == stepped.particles.kind()[row];
    }
    CHECK(on_every_rank(comm, owned_here));
    CHECK(on_every_rank(comm, values_kept));
    CHECK(all_ids(comm, share, share.size()) == identity(total));

    // Particles that cross to another subdomain (mirrored in x) move there, ids unchanged.
    const double mirror = stepped.domain.lo[0] + stepped.domain.hi[0];
    for (std::size_t i = 0; i < share.size(); ++i) {
      if (ids[i] % 7 == 0)
        share.position(0)[i] = mirror - share.position(0)[i];
    }
    const auto counts = mps::distributed::migrate_particles(comm, decomposition, share);
    CHECK(comm.sum(std::uint64_t{counts.sent}) == comm.sum(std::uint64_t{counts.received}));
    if (comm.size() > 1)
      CHECK(comm.sum(std::uint64_t{counts.sent}) > 0);
    bool moved_right = true;
    for (std::size_t i = 0; i < share.size(); ++i) {
      const auto id = share.id()[i];
      const std::size_t row = rows[id];
      const double expected = id % 7 == 0 ? mirror - stepped.particles.position(0)[row]
                                          : stepped.particles.position(0)[row];
      moved_right = moved_right && share.position(0)[i] == expected &&
                    decomposition.owner_of(share.position_of(i)) == comm.rank() &&
                    share.velocity(0)[i] == stepped.particles.velocity(0)[row];
    }
    CHECK(on_every_rank(comm, moved_right));
    CHECK(all_ids(comm, share, share.size()) == identity(total));
  }
}

template <int Dim>
void check_halo(double resolution) {
  const Communicator comm;
  const mps::testing::SteppedScene<Dim> stepped(resolution, 20);
  const std::size_t total = stepped.particles.size();
  const auto grid = stepped.grid();
  mps::ParticleStore<Dim> local = stepped.particles;
  const std::vector<std::uint32_t> unit_costs(total, 1);
  const auto decomposition =
      MortonDecomposition<Dim>::balanced(comm, grid, local.positions(), unit_costs);
  mps::distributed::keep_owned_particles(comm, decomposition, local);
  const std::size_t owned = local.size();
  const double width = stepped.domain.cell_size;
  const auto halo = mps::distributed::append_ghosts(comm, decomposition, width, local);
  REQUIRE(halo.owned == owned);
  CHECK(local.size() == owned + halo.ghost_count());
  CHECK(comm.sum(std::uint64_t{halo.sent_rows()}) == comm.sum(std::uint64_t{halo.ghost_count()}));

  // Every own particle's neighbours within the width, by brute force over the whole scene, are
  // in the local store.
  std::vector<std::uint8_t> present(total, 0);
  for (std::size_t i = 0; i < local.size(); ++i)
    present[local.id()[i]] = 1;
  const double width2 = width * width;
  bool complete = true;
  for (std::size_t i = 0; i < owned; ++i) {
    const auto xi = local.position_of(i);
    for (std::size_t j = 0; j < total; ++j) {
      double r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        const double delta = stepped.particles.position(d)[j] - xi[d];
        r2 += delta * delta;
      }
      complete = complete && (r2 >= width2 || present[stepped.particles.id()[j]]);
    }
  }
  CHECK(on_every_rank(comm, complete));
  if (comm.size() > 1)
    CHECK(comm.sum(std::uint64_t{halo.ghost_count()}) > 0);

  // A refresh gives the ghosts their owners' values.
  auto pressure = local.pressure();
  for (std::size_t i = 0; i < local.size(); ++i)
    pressure[i] = i < owned ? 3.0 * local.id()[i] + 0.5 : -1.0;
  mps::distributed::HaloExchange exchange;
  exchange.refresh(comm, halo, pressure);
  bool refreshed = true;
  for (std::size_t i = owned; i < local.size(); ++i)
    refreshed = refreshed && pressure[i] == 3.0 * local.id()[i] + 0.5;
  CHECK(on_every_rank(comm, refreshed));
  // Several columns in one message: positions moved on the owners arrive at the ghosts.
  std::vector<std::size_t> columns;
  for (int d = 0; d < Dim; ++d)
    columns.push_back(local.columns().column_index(std::string("position_") + "xyz"[d]));
  for (std::size_t i = 0; i < owned; ++i)
    local.position(Dim - 1)[i] += 1e-3 * local.id()[i];
  exchange.refresh_columns(comm, halo, local.columns(), columns);
  bool moved = true;
  for (std::size_t i = owned; i < local.size(); ++i) {
    const auto id = local.id()[i];
    const double expected = stepped.particles.position(Dim - 1)[stepped.row_of_id[id]] + 1e-3 * id;
    moved = moved && local.position(Dim - 1)[i] == expected;
  }
  CHECK(on_every_rank(comm, moved));
}

}  // namespace

TEST_CASE("the 2D dam break splits into balanced subdomains and its particles migrate whole",
          "[distributed]") {
  check_balance_and_migration<2>(20);
}

TEST_CASE("the 3D dam break splits into balanced subdomains and its particles migrate whole",
          "[distributed]") {
  check_balance_and_migration<3>(8);
}

TEST_CASE("the 2D dam break's halo holds every neighbour of the own particles", "[distributed]") {
  check_halo<2>(20);
}

TEST_CASE("the 3D dam break's halo holds every neighbour of the own particles", "[distributed]") {
  check_halo<3>(8);
}

TEST_CASE("the split takes the cell order that leaves the fewest particles at a boundary",
          "[distributed]") {
  const Communicator comm;
  // The 3D dam break at L/20 in a tank twice as wide (docs/scaling.md, weak scaling): its two
  // halves across the width mirror each other, and on 2 ranks the slabs along y, which cut it
  // between them, leave the fewest particles at the boundary (at L/10 the slabs along x do:
  // the choice is the counts', not the axis's).
  mps::DamBreakParameters parameters;
  parameters.resolution = 20;
  parameters.depth *= 2;
  const auto scene = mps::dam_break_scene<3>(parameters);
  const mps::Options options;
  const mps::Simulation<3> simulation(scene, options);
  const mps::ParticleStore<3>& particles = mps::SimulationAccess::particles(simulation);
  const auto domain = mps::scene_domain(scene, options);
  const auto grid = mps::cell_grid(domain);
  const std::size_t total = particles.size();
  // Each rank passes an interleaved share, unit costs.
  mps::ParticleStore<3> share = particles;
  std::vector<std::uint8_t> mine(total);
  for (std::size_t i = 0; i < total; ++i)
    mine[i] = static_cast<int>(i % static_cast<std::size_t>(comm.size())) == comm.rank();
  share.columns().keep_rows(mine);
  const std::vector<std::uint32_t> costs(share.size(), 1);
  const auto chosen = MortonDecomposition<3>::least_interface(comm, grid, share.positions(), costs,
                                                              domain.cell_size);
  const std::uint64_t at_boundary =
      chosen.particles_at_boundary(comm, share.positions(), share.size(), domain.cell_size);
  for (const auto order :
       {mps::distributed::CellOrder::morton, mps::distributed::CellOrder::slabs_along_x,
        mps::distributed::CellOrder::slabs_along_y, mps::distributed::CellOrder::slabs_along_z}) {
    const auto candidate =
        MortonDecomposition<3>::balanced(comm, grid, share.positions(), costs, order);
    CHECK(at_boundary <=
          candidate.particles_at_boundary(comm, share.positions(), share.size(), domain.cell_size));
  }
  if (comm.size() == 1) {
    CHECK(at_boundary == 0);
    CHECK(chosen.order() == mps::distributed::CellOrder::morton);  // ties go to the first
  } else {
    CHECK(at_boundary > 0);
    if (comm.size() == 2)
      CHECK(chosen.order() == mps::distributed::CellOrder::slabs_along_y);
  }
  // Balanced as the Morton ranges are: every rank within one cell's particles of its share.
  std::size_t owned = 0;
  std::map<std::uint64_t, std::size_t> per_cell;
  for (std::size_t i = 0; i < total; ++i) {
    const std::uint64_t key = chosen.key_of(particles.position_of(i));
    ++per_cell[key];
    owned += chosen.owner_of_key(key) == comm.rank() ? 1 : 0;
  }
  std::size_t fullest = 0;
  for (const auto& [key, count] : per_cell)
    fullest = std::max(fullest, count);
  const double share_of_rank = static_cast<double>(total) / comm.size();
  CHECK(on_every_rank(
      comm, std::abs(static_cast<double>(owned) - share_of_rank) <= static_cast<double>(fullest)));
}
