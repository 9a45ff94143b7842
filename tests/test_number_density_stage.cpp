/// @brief What compute_number_density's scan of the rows leaves for the later stages of a step:
/// the mixed source term's velocity divergence (seed eq. (13) with the divergence model d/n0
/// sum (u_j - u_i) . r_ij / r^2 w), equal to the plain loop over the pairs within re at every
/// fluid and wall particle, left only for the mixed source term, and required by solve_pressure;
/// and each fluid particle's pairs within re, exactly those of its row, over which the pressure
/// gradient eq. (6) then sums with the bits of the whole-row scan, once.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

#include "mps/mps.hpp"
#include "neighbors/cell_list.hpp"
#include "neighbors/neighbor_list.hpp"
#include "operators/kernel.hpp"
#include "operators/lattice_constants.hpp"
#include "scene/particle_builder.hpp"
#include "scheme/listed_pairs.hpp"
#include "scheme/stages.hpp"
#include "scheme/step_context.hpp"
#include "storage/particle_store.hpp"

namespace {

/// A dam-break tank at rest with random fluid velocities, its lists within 3.1 l0 (so that the
/// stages' rows hold more than the pairs within re_number_density, as the engine's do).
template <int Dim>
struct StirredTank {
  mps::Scene<Dim> scene;
  mps::Options options;
  mps::ParticleStore<Dim> store;
  mps::LatticeConstants constants;
  mps::CellList<Dim> cells;
  mps::NeighborList<Dim> neighbors;
  mps::StepWorkspace workspace;

  explicit StirredTank(mps::SourceTerm source) {
    mps::DamBreakParameters parameters;
    parameters.resolution = Dim == 2 ? 20 : 8;
    parameters.depth = Dim == 3 ? 0.146 : parameters.depth;
    scene = mps::dam_break_scene<Dim>(parameters);
    options.scheme.source = source;
    mps::build_particles(scene, options, store);
    const double l0 = scene.l0;
    constants = mps::lattice_constants<Dim>(l0, options.re_number_density * l0,
                                            mps::laplacian_radius(options, Dim) * l0);
    std::mt19937 random(11);
    std::uniform_real_distribution<double> speed(-0.5, 0.5);
    const auto kind = std::as_const(store).kind();
    for (std::size_t i = 0; i < store.size(); ++i) {
      for (int d = 0; d < Dim; ++d)
        store.velocity(d)[i] = kind[i] == mps::ParticleKind::fluid ? speed(random) : 0.0;
    }
    mps::Vec<Dim> lo = scene.tank.lo, hi = scene.tank.hi;
    for (int d = 0; d < Dim; ++d) {
      lo[d] -= 5 * l0;
      hi[d] += 5 * l0;
    }
    const double radius = mps::laplacian_radius(options, Dim) * l0;
    cells.build(positions(), mps::CellGrid<Dim>::covering(lo, hi, radius));
    neighbors.build(cells, positions(), radius, [](std::size_t) { return true; });
  }
  mps::PositionColumns<Dim> positions() const {
    mps::PositionColumns<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = store.position(d);
    return x;
  }
  mps::StepContext<Dim> context() {
    return mps::StepContext<Dim>{store,         neighbors, options,  scene.fluid,
                                 scene.gravity, constants, scene.l0, workspace};
  }
};

template <int Dim>
void check_divergence_from_number_density() {
  StirredTank<Dim> tank(mps::SourceTerm::mixed);
  const auto context = tank.context();
  // Without the number-density stage there is no divergence to read: solve_pressure takes it.
  STATIC_REQUIRE_FALSE(std::is_invocable_v<decltype(&mps::solve_pressure<Dim>),
                                           const mps::StepContext<Dim>&, double>);
  const auto divergence = mps::compute_number_density(context).velocity_divergence;
  REQUIRE(divergence.size() == tank.store.size());
  const auto x = tank.positions();
  const auto kind = std::as_const(tank.store).kind();
  const double re = tank.options.re_number_density * tank.scene.l0;
  const double n0 = tank.constants.n0_number_density;
  std::size_t checked = 0, fluid = 0, flowing = 0;
  for (std::size_t i = 0; i < tank.store.size(); ++i) {
    if (kind[i] == mps::ParticleKind::dummy) {
      CHECK(divergence[i] == 0.0);
      continue;
    }
    // The divergence model over the fluid and wall neighbours within re, a plain loop.
    double sum = 0, magnitude = 0;
    tank.neighbors.for_each_neighbor(
        x, i, re, [&](std::uint32_t j, double r2, const mps::Vec<Dim>& delta) {
          if (kind[j] == mps::ParticleKind::dummy)
            return;
          double projection = 0;
          for (int d = 0; d < Dim; ++d)
            projection += (tank.store.velocity(d)[j] - tank.store.velocity(d)[i]) * delta[d];
          const double term = projection / r2 * mps::kernel_weight_squared(r2, re);
          sum += term;
          magnitude += std::abs(term);
        });
    const double expected = double(Dim) / n0 * sum;
    CHECK(std::abs(divergence[i] - expected) <= 1e-13 * double(Dim) / n0 * magnitude + 1e-300);
    ++checked;
    if (kind[i] == mps::ParticleKind::fluid) {
      ++fluid;
      flowing += std::abs(expected) > 1e-3;
    }
  }
  CHECK(checked > 100);
  CHECK(flowing > fluid / 2);  // the random velocities make the fluid's sums far from zero
}

}  // namespace

TEST_CASE("the mixed source term's divergence comes from the number-density stage",
          "[unit][scheme]") {
  check_divergence_from_number_density<2>();
  check_divergence_from_number_density<3>();
}

TEST_CASE("the number-density stage leaves no divergence for the other source terms",
          "[unit][scheme]") {
  for (const auto source : {mps::SourceTerm::number_density, mps::SourceTerm::higher_order}) {
    StirredTank<2> tank(source);
    tank.workspace.velocity_divergence.assign(3, 1.0);  // a stale one from another scheme
    CHECK(mps::compute_number_density(tank.context()).velocity_divergence.empty());
    CHECK(tank.store.number_density()[0] >= 0.0);
  }
}

namespace {

template <int Dim>
void check_listed_pairs() {
  StirredTank<Dim> tank(mps::SourceTerm::mixed);
  // A pressure field with a gradient everywhere (hydrostatic plus a ramp along x).
  for (std::size_t i = 0; i < tank.store.size(); ++i) {
    tank.store.pressure()[i] =
        1000.0 * (0.6 - tank.store.position(Dim - 1)[i]) + 300.0 * tank.store.position(0)[i];
  }
  const auto context = tank.context();
  mps::ListedPairs& listed = mps::compute_number_density(context).listed_pairs;
  REQUIRE(listed.valid);
  const auto x = tank.positions();
  const auto kind = std::as_const(tank.store).kind();
  const double re = tank.options.re_number_density * tank.scene.l0;
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < tank.store.size(); ++i) {
    if (kind[i] != mps::ParticleKind::fluid) {
      CHECK_FALSE(listed.listed(i));
      continue;
    }
    ++fluid;
    REQUIRE(listed.listed(i));
    // Exactly the row's entries within re, in row order.
    const auto row = tank.neighbors.neighbors_within(i, re);
    std::vector<std::uint16_t> expected;
    for (std::size_t k = 0; k < row.size(); ++k) {
      double r2 = 0;
      for (int d = 0; d < Dim; ++d)
        r2 += (x[d][row[k]] - x[d][i]) * (x[d][row[k]] - x[d][i]);
      if (r2 > 0 && r2 < re * re)
        expected.push_back(static_cast<std::uint16_t>(k));
    }
    const auto pairs = listed.pairs_of(i);
    REQUIRE(std::vector<std::uint16_t>(pairs.begin(), pairs.end()) == expected);
  }
  CHECK(fluid > 100);
  // The correction over the listed pairs against the same correction over whole rows: the
  // same velocities and positions, bit for bit.
  StirredTank<Dim> twin(mps::SourceTerm::mixed);
  for (std::size_t i = 0; i < twin.store.size(); ++i)
    twin.store.pressure()[i] = tank.store.pressure()[i];
  const auto twin_context = twin.context();
  mps::compute_number_density(twin_context);
  const double dt = 1e-4;
  const double moved = mps::correct_with_pressure_gradient(context, dt, &listed);
  // The whole-row scan: no listed pairs.
  const double twin_moved = mps::correct_with_pressure_gradient(twin_context, dt, nullptr);
  CHECK_FALSE(listed.valid);  // read once: the particles have moved
  CHECK(moved == twin_moved);
  CHECK(moved > 0);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < tank.store.size(); ++i) {
    for (int d = 0; d < Dim; ++d) {
      differing += tank.store.velocity(d)[i] != twin.store.velocity(d)[i];
      differing += tank.store.position(d)[i] != twin.store.position(d)[i];
    }
  }
  CHECK(differing == 0);
}

}  // namespace

TEST_CASE("the number-density stage lists each fluid particle's pairs for the gradient",
          "[unit][scheme]") {
  check_listed_pairs<2>();
  check_listed_pairs<3>();
}
