/// @brief The mixed-precision preconditioner (SolverOptions::preconditioner_precision): an IC(0)
/// factor rounded to float inside the double CG still meets the same relative residual, and the
/// coarse dam break it drives has the same surge front as with the double factor.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "mps/mps.hpp"
#include "solver/incomplete_cholesky.hpp"
#include "solver/pcg.hpp"
#include "support/coarse_dam_break.hpp"

namespace {

/// The 5-point Laplacian of a side x side grid with a free-surface (Dirichlet) border and a small
/// diagonal shift, in the row form of AssembledRows: the M-matrix shape of eq. (13).
struct GridLaplacian {
  explicit GridLaplacian(int side_in) : side(side_in) {
    const std::size_t n = std::size_t(side) * std::size_t(side);
    unknown.assign(n, 1);
    diagonal_values.assign(n, 4.01);
    offsets.assign(n + 1, 0);
    for (int i = 0; i < side; ++i) {
      for (int j = 0; j < side; ++j) {
        const int di[] = {-1, 1, 0, 0}, dj[] = {0, 0, -1, 1};
        for (int k = 0; k < 4; ++k) {
          const int a = i + di[k], b = j + dj[k];
          if (a < 0 || b < 0 || a >= side || b >= side)
            continue;
          columns.push_back(static_cast<std::uint32_t>(a * side + b));
          weights.push_back(1.0);
        }
        offsets[std::size_t(i * side + j) + 1] = columns.size();
      }
    }
  }
  std::size_t size() const { return unknown.size(); }
  std::span<const double> diagonal() const { return diagonal_values; }
  std::span<const std::uint8_t> is_unknown() const { return unknown; }
  std::span<const std::uint32_t> row_columns(std::size_t i) const {
    return {columns.data() + offsets[i], columns.data() + offsets[i + 1]};
  }
  std::span<const double> row_weights(std::size_t i) const {
    return {weights.data() + offsets[i], weights.data() + offsets[i + 1]};
  }
  void apply(std::span<const double> x, std::span<double> y) const {
    for (std::size_t i = 0; i < size(); ++i) {
      double sum = diagonal_values[i] * x[i];
      for (std::size_t k = offsets[i]; k < offsets[i + 1]; ++k)
        sum -= weights[k] * x[columns[k]];
      y[i] = sum;
    }
  }

  int side;
  std::vector<std::uint8_t> unknown;
  std::vector<double> diagonal_values;
  std::vector<std::size_t> offsets;
  std::vector<std::uint32_t> columns;
  std::vector<double> weights;
};

}  // namespace

TEST_CASE("A float IC(0) factor in double CG meets the same relative residual", "[unit][solver]") {
  const GridLaplacian a(60);
  const std::size_t n = a.size();
  std::vector<double> b(n);
  for (std::size_t i = 0; i < n; ++i)
    b[i] = std::sin(0.37 * double(i)) + 1.0;
  mps::SolverOptions options;
  options.tolerance = 1e-8;
  for (const bool single : {false, true}) {
    mps::IncompleteCholeskyOptions ic;
    ic.single_precision_factor = single;
    const mps::IncompleteCholeskyPreconditioner m(a, ic);
    std::vector<double> x(n, 0.0), r(n);
    const auto report =
        mps::conjugate_gradient(a, m, std::span<const double>(b), std::span<double>(x), options);
    INFO("single-precision factor " << single);
    REQUIRE(report.converged);
    // The true residual, recomputed here: the float factor changes only the search directions.
    a.apply(x, r);
    double residual = 0, norm = 0;
    for (std::size_t i = 0; i < n; ++i) {
      residual += (b[i] - r[i]) * (b[i] - r[i]);
      norm += b[i] * b[i];
    }
    CHECK(std::sqrt(residual) <= 1.01e-8 * std::sqrt(norm));
  }
}

TEST_CASE("The float IC(0) factor gives the same coarse dam break", "[unit][solver]") {
  mps::Options double_factor;
  double_factor.solver.preconditioner = mps::PreconditionerKind::incomplete_cholesky;
  mps::Options float_factor = double_factor;
  float_factor.solver.preconditioner_precision = mps::Precision::single_precision;
  mps::testing::check_same_coarse_front(double_factor, float_factor);
}
