/// @brief Float pair weights in the cached pressure operator (SolverOptions::operator_precision):
/// the stored weights are the double weights rounded, the diagonal sums the rounded weights (so A
/// stays symmetric with consistent rows), products and solutions agree with the double operator to
/// the rounding of the weights, and a coarse dam break driven by it has the same surge front.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "mps/mps.hpp"
#include "neighbors/cell_list.hpp"
#include "neighbors/neighbor_list.hpp"
#include "operators/laplacian_weight.hpp"
#include "solver/aggregation_multigrid.hpp"
#include "solver/pcg.hpp"
#include "solver/pressure_operator.hpp"
#include "support/coarse_dam_break.hpp"

namespace {

/// A jittered lattice of per_axis^Dim particles, 3 in 4 of them pressure unknowns, with its cell
/// and neighbour lists at re = 3.1 l0 (the Laplacian radius of the reference cases).
template <int Dim>
struct JitteredSystem {
  explicit JitteredSystem(int per_axis) {
    std::mt19937_64 random(2026);
    x = mps::testing::jittered_lattice<Dim>(per_axis, l0, 0.2 * l0, random);
    mps::Vec<Dim> lo, hi;
    for (int d = 0; d < Dim; ++d) {
      positions[d] = x[d];
      lo[d] = 0;
      hi[d] = (per_axis - 1) * l0;
    }
    cells.build(positions, mps::CellGrid<Dim>::covering(lo, hi, re));
    neighbors.build(cells, positions, re, [](std::size_t) { return true; });
    std::uniform_int_distribution<int> pick(0, 3);
    is_unknown.resize(x[0].size());
    for (auto& u : is_unknown)
      u = pick(random) != 0 ? 1 : 0;
  }
  std::size_t size() const { return x[0].size(); }

  static constexpr double l0 = 0.01;
  static constexpr double re = 3.1 * l0;
  std::array<std::vector<double>, Dim> x;
  mps::PositionColumns<Dim> positions;
  mps::CellList<Dim> cells;
  mps::NeighborList<Dim> neighbors;
  std::vector<std::uint8_t> is_unknown;
  /// Pair weights of eq. (7) as the pressure solve builds them (standard model).
  mps::LaplacianPairWeight weight{mps::LaplacianModel::standard, Dim, re, 1.7 * l0* l0, 20.0};
  static constexpr double shift = 1e3;  // the compressibility term of the diagonal
};

template <int Dim, class Weight>
mps::CachedPressureOperator<Dim, Weight> gather(const JitteredSystem<Dim>& s,
                                                std::vector<double>& diagonal) {
  diagonal.assign(s.size(), 0.0);
  return mps::CachedPressureOperator<Dim, Weight>(
      s.neighbors, s.positions, s.is_unknown, std::span<double>(diagonal), s.re, s.weight,
      [](std::uint32_t) { return true; }, s.shift, mps::CachedOperatorStorage<Weight>{});
}

template <int Dim>
void check_float_operator(int per_axis) {
  const JitteredSystem<Dim> s(per_axis);
  const std::size_t n = s.size();
  std::vector<double> diagonal_double, diagonal_float;
  const auto a_double = gather<Dim, double>(s, diagonal_double);
  const auto a_float = gather<Dim, float>(s, diagonal_float);

  // Same rows; each stored weight is the double weight rounded to float; the diagonal is the
  // shift plus the rounded weights summed in list order (recomputed here in the same order).
  std::size_t wrong_rows = 0, wrong_diagonals = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto cd = a_double.row_columns(i), cf = a_float.row_columns(i);
    const auto wd = a_double.row_weights(i);
    const auto wf = a_float.row_weights(i);
    bool same = cd.size() == cf.size() && wf.size() == wd.size();
    for (std::size_t k = 0; same && k < cd.size(); ++k)
      same = cd[k] == cf[k] && wf[k] == static_cast<float>(wd[k]);
    wrong_rows += same ? 0 : 1;
    if (!s.is_unknown[i])
      continue;
    double sum = 0;
    s.neighbors.for_each_neighbor(s.positions, i, s.re, [&](std::uint32_t, double r2, const auto&) {
      sum += static_cast<double>(static_cast<float>(s.weight(r2)));
    });
    wrong_diagonals += diagonal_float[i] == sum + s.shift ? 0 : 1;
  }
  CHECK(wrong_rows == 0);
  CHECK(wrong_diagonals == 0);

  // Symmetric to the bit: w_ij and w_ji come from the same r^2 and round alike.
  std::size_t asymmetric = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto columns = a_float.row_columns(i);
    const auto weights = a_float.row_weights(i);
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const auto back = a_float.row_columns(columns[k]);
      const auto back_weights = a_float.row_weights(columns[k]);
      bool found = false;
      for (std::size_t m = 0; m < back.size(); ++m)
        found = found || (back[m] == i && back_weights[m] == weights[k]);
      asymmetric += found ? 0 : 1;
    }
  }
  CHECK(asymmetric == 0);

  // Products agree to the rounding of the weights (2^-24 relative per weight).
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(n), yd(n), yf(n);
  for (auto& value : v)
    value = u(random);
  a_double.apply(std::span<const double>(v), std::span<double>(yd));
  a_float.apply(std::span<const double>(v), std::span<double>(yf));
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, std::abs(yf[i] - yd[i]) / (2 * diagonal_double[i]));
  INFO("largest product difference / (2 A_ii): " << worst);
  CHECK(worst > 0);  // the weights were rounded
  CHECK(worst < 1.2e-7);

  // 8 bytes per stored pair instead of 12.
  const double pairs = static_cast<double>(a_double.pair_count());
  REQUIRE(a_float.pair_count() == a_double.pair_count());
  CHECK(static_cast<double>(a_double.bytes() - a_float.bytes()) == Approx(4 * pairs));

  // Both solves meet 1e-8 with the default multigrid; the solutions differ by the weights'
  // rounding amplified by the condition number (measured 4-5e-9 of the largest pressure).
  std::vector<double> b(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    b[i] = s.is_unknown[i] ? 1e4 * (1.0 + 0.5 * std::sin(0.1 * double(i))) : 0.0;
  mps::SolverOptions options;
  std::vector<double> pd(n, 0.0), pf(n, 0.0);
  mps::AggregationMultigridOptions multigrid;
  multigrid.aggregate_size = std::size_t{1} << Dim;
  const auto rd = mps::conjugate_gradient(
      a_double, mps::AggregationMultigridPreconditioner(a_double, multigrid),
      std::span<const double>(b), std::span<double>(pd), options);
  const auto rf =
      mps::conjugate_gradient(a_float, mps::AggregationMultigridPreconditioner(a_float, multigrid),
                              std::span<const double>(b), std::span<double>(pf), options);
  REQUIRE(rd.converged);
  REQUIRE(rf.converged);
  double largest = 0, difference = 0;
  for (std::size_t i = 0; i < n; ++i) {
    largest = std::max(largest, std::abs(pd[i]));
    difference = std::max(difference, std::abs(pf[i] - pd[i]));
  }
  INFO("iterations double " << rd.iterations << ", float " << rf.iterations
                            << "; largest difference / largest p " << difference / largest);
  CHECK(std::abs(rf.iterations - rd.iterations) <= 1);
  CHECK(difference <= 1e-7 * largest);
}

}  // namespace

TEST_CASE("Float operator weights: rounded, symmetric, consistent diagonal, same solve",
          "[unit][solver]") {
  SECTION("2D") {
    check_float_operator<2>(40);
  }
  SECTION("3D") {
    check_float_operator<3>(14);
  }
}

TEST_CASE("Float operator weights give the same coarse dam break", "[unit][solver]") {
  mps::Options double_weights, float_weights;
  double_weights.solver.operator_precision = mps::Precision::double_precision;
  float_weights.solver.operator_precision = mps::Precision::single_precision;
  mps::testing::check_same_coarse_front(double_weights, float_weights);
}
