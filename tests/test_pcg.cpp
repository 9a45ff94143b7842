/// @brief Matrix-free preconditioned conjugate gradient (the solver of the pressure Poisson
/// equation eq. (13); seed section 3) and the pressure operator it is applied to.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include <tbb/task_arena.h>
#include <Eigen/Dense>

#include "neighbors/cell_list.hpp"
#include "neighbors/neighbor_list.hpp"
#include "operators/kernel.hpp"
#include "operators/laplacian_weight.hpp"
#include "parallel/parallel.hpp"
#include "solver/pcg.hpp"
#include "solver/pressure_operator.hpp"
#include "support/coarse_dam_break.hpp"

namespace {

/// A dense Eigen matrix as a LinearOperator.
struct DenseOperator {
  const Eigen::MatrixXd& matrix;
  std::size_t size() const { return static_cast<std::size_t>(matrix.rows()); }
  void apply(std::span<const mps::Real> x, std::span<mps::Real> y) const {
    const Eigen::Map<const Eigen::VectorXd> in(x.data(), static_cast<Eigen::Index>(x.size()));
    Eigen::Map<Eigen::VectorXd> out(y.data(), static_cast<Eigen::Index>(y.size()));
    out = matrix * in;
  }
};
static_assert(mps::LinearOperator<DenseOperator>);
static_assert(mps::Preconditioner<mps::JacobiPreconditioner>);

/// Random SPD matrix Q diag(eigenvalues) Q^T with eigenvalues spread over [1, condition].
Eigen::MatrixXd random_spd(int n, double condition, unsigned seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      g(i, j) = normal(random);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
  const Eigen::MatrixXd q = qr.householderQ();
  Eigen::VectorXd eigenvalues(n);
  for (int i = 0; i < n; ++i)
    eigenvalues[i] = std::pow(condition, double(i) / (n - 1));
  Eigen::MatrixXd a = q * eigenvalues.asDiagonal() * q.transpose();
  return 0.5 * (a + a.transpose());  // exactly symmetric
}

Eigen::VectorXd random_vector(int n, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i)
    v[i] = u(random);
  return v;
}

std::span<const mps::Real> view(const Eigen::VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}
std::span<mps::Real> view(Eigen::VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

}  // namespace

TEST_CASE("conjugate_gradient with Jacobi matches a dense Cholesky solve", "[solver]") {
  for (const int n : {5, 40, 120}) {
    INFO("n = " << n);
    Eigen::MatrixXd a = random_spd(n, 1e3, 17u + n);
    // Unequal row scales give the Jacobi preconditioner something to do.
    Eigen::VectorXd scale(n);
    for (int i = 0; i < n; ++i)
      scale[i] = 1.0 + 9.0 * (i % 7) / 6.0;
    a = scale.asDiagonal() * a * scale.asDiagonal();
    const Eigen::VectorXd b = random_vector(n, 5u + n);
    const Eigen::VectorXd expected = a.llt().solve(b);

    const Eigen::VectorXd diagonal = a.diagonal();
    const mps::JacobiPreconditioner jacobi(view(diagonal));
    mps::SolverOptions options;
    options.tolerance = 1e-10;
    options.max_iterations = 10 * n;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const mps::SolverReport report =
        mps::conjugate_gradient(DenseOperator{a}, jacobi, view(b), view(x), options);
    CHECK(report.converged);
    CHECK(report.iterations > 0);
    CHECK(report.iterations <= options.max_iterations);
    // The reported residual is the true one (up to the drift of the recursive residual), and
    // meets the tolerance.
    const double true_residual = (b - a * x).norm() / b.norm();
    CHECK(report.relative_residual <= options.tolerance);
    CHECK(true_residual <= 10 * options.tolerance);
    // ||x - x*|| / ||x*|| <= cond(A) ||b - A x|| / ||b||, and cond(A) <= 1e3 * 10^2 here
    // (eigenvalues over [1, 1e3], row scales over [1, 10]).
    CHECK((x - expected).norm() <= 1e5 * true_residual * expected.norm() + 1e-14 * expected.norm());

    // A warm start at the solution needs no iteration.
    Eigen::VectorXd warm = expected;
    const mps::SolverReport again =
        mps::conjugate_gradient(DenseOperator{a}, jacobi, view(b), view(warm), options);
    CHECK(again.converged);
    CHECK(again.iterations == 0);
  }
}

TEST_CASE("conjugate_gradient: b = 0 gives x = 0", "[solver]") {
  const int n = 20;
  const Eigen::MatrixXd a = random_spd(n, 10, 3u);
  const Eigen::VectorXd diagonal = a.diagonal();
  const Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd x = random_vector(n, 4u);  // a non-zero initial guess must be overwritten
  const mps::SolverReport report = mps::conjugate_gradient(
      DenseOperator{a}, mps::JacobiPreconditioner(view(diagonal)), view(b), view(x), {});
  CHECK(report.converged);
  CHECK(report.relative_residual == 0.0);
  for (int i = 0; i < n; ++i)
    CHECK(x[i] == 0.0);
}

TEST_CASE("conjugate_gradient: the iteration cap reports converged = false", "[solver]") {
  const int n = 60;
  const Eigen::MatrixXd a = random_spd(n, 1e6, 11u);  // hard: eigenvalues over six decades
  const Eigen::VectorXd diagonal = a.diagonal();
  const Eigen::VectorXd b = random_vector(n, 12u);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  mps::SolverOptions options;
  options.tolerance = 1e-10;
  options.max_iterations = 1;
  const mps::SolverReport report = mps::conjugate_gradient(
      DenseOperator{a}, mps::JacobiPreconditioner(view(diagonal)), view(b), view(x), options);
  CHECK_FALSE(report.converged);
  CHECK(report.iterations == 1);
  CHECK(report.relative_residual > options.tolerance);
  // It reports the residual of the iterate it leaves in x.
  CHECK(report.relative_residual == Approx((b - a * x).norm() / b.norm()).epsilon(1e-6));
}

TEST_CASE("JacobiPreconditioner divides by the diagonal, zero entries pass through", "[solver]") {
  const std::vector<double> diagonal = {2.0, 0.0, -4.0, 0.5};
  const std::vector<double> r = {1.0, 3.0, 2.0, 1.0};
  std::vector<double> z(4);
  mps::JacobiPreconditioner(diagonal).apply(r, z);
  CHECK(z[0] == 0.5);
  CHECK(z[1] == 3.0);
  CHECK(z[2] == -0.5);
  CHECK(z[3] == 2.0);
}

TEST_CASE("dot() gives the same bits on 1 and 2 threads", "[solver][parallel]") {
  // Sizes below and above the length at which the block sums themselves run in parallel
  // (serial_threshold blocks of reduction_block values).
  const std::size_t parallel_length =
      mps::parallel::serial_threshold * mps::parallel::reduction_block;
  for (const std::size_t n : {std::size_t(1000000), parallel_length + 12345}) {
    INFO("n = " << n);
    std::mt19937_64 random(2024);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) {
      // Mixed magnitudes: a plain parallel reduction would round differently.
      a[i] = u(random) * std::pow(10.0, double(i % 13) - 6);
      b[i] = u(random);
    }
    double one = 0, two = 0, two_again = 0;
    tbb::task_arena(1).execute([&] { one = mps::dot(a, b); });
    tbb::task_arena(2).execute([&] { two = mps::dot(a, b); });
    tbb::task_arena(2).execute([&] { two_again = mps::dot(a, b); });
    CHECK(std::memcmp(&one, &two, sizeof(double)) == 0);
    CHECK(std::memcmp(&two, &two_again, sizeof(double)) == 0);
    // The documented order: fixed blocks summed serially, block sums added in block order.
    double blocked = 0;
    for (std::size_t begin = 0; begin < n; begin += mps::parallel::reduction_block) {
      double partial = 0;
      const std::size_t end = std::min(n, begin + mps::parallel::reduction_block);
      for (std::size_t i = begin; i < end; ++i)
        partial += a[i] * b[i];
      blocked += partial;
    }
    CHECK(std::memcmp(&one, &blocked, sizeof(double)) == 0);
  }
}

namespace {

/// Checks <A e_i, e_j> == <A e_j, e_i> bitwise, the entries against a hand assembly, that the
/// operator couples neighbours, and that it is positive definite on the unknowns.
template <int Dim, class Op>
void check_symmetric_operator(const Op& op, const std::array<std::vector<double>, Dim>& x,
                              const std::vector<std::uint8_t>& is_unknown,
                              const std::vector<double>& diagonal, double re, double coefficient) {
  const std::size_t n = op.size();
  std::mt19937_64 random(5);
  // Columns A e_j.
  std::vector<std::vector<double>> column(n, std::vector<double>(n));
  std::vector<double> e(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    e[j] = 1.0;
    op.apply(e, column[j]);
    e[j] = 0.0;
  }
  std::size_t asymmetric = 0, off_diagonal = 0, wrong = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (column[j][i] != column[i][j])
        ++asymmetric;  // <A e_j, e_i> vs <A e_i, e_j>
      if (i != j && column[j][i] != 0)
        ++off_diagonal;
      // The entry assembled by hand: rows and columns of non-unknowns are empty.
      double expected = 0;
      if (is_unknown[i] && is_unknown[j]) {
        if (i == j) {
          expected = diagonal[i];
        } else {
          double r2 = 0;
          for (int d = 0; d < Dim; ++d)
            r2 += (x[d][j] - x[d][i]) * (x[d][j] - x[d][i]);
          expected = r2 < re * re ? -coefficient * mps::kernel_weight_squared(r2, re) : 0.0;
        }
      }
      if (std::abs(column[j][i] - expected) > 1e-12 * std::abs(diagonal[i] + 1))
        ++wrong;
    }
  }
  CHECK(asymmetric == 0);
  CHECK(wrong == 0);
  CHECK(off_diagonal > n);  // the operator couples neighbours: the test is not vacuous

  // Positive definite on the unknowns (diagonal dominance through the compressibility term),
  // so CG applies: <x, A x> > 0 for random x supported on unknowns.
  for (unsigned trial = 0; trial < 5; ++trial) {
    std::vector<double> v(n), av(n);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t i = 0; i < n; ++i)
      v[i] = is_unknown[i] ? u(random) : 0.0;
    op.apply(v, av);
    CHECK(mps::dot(v, av) > 0);
  }
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("PressureOperator of eq. (13) is symmetric", "[solver]", ((int Dim), Dim), 2,
                       3) {
  // A jittered lattice of particles; some are unknowns, others free surface / dummies (not
  // unknowns). A_ij = -a w_ij for unknown i, j and w_ij = w_ji, so <A e_i, e_j> = <A e_j, e_i>.
  const double l0 = 0.01, re = 3.1 * l0;
  const int per_axis = Dim == 2 ? 12 : 6;
  std::mt19937_64 random(77);
  const auto x = mps::testing::jittered_lattice<Dim>(per_axis, l0, 0.2 * l0, random);
  const std::size_t n = x[0].size();
  mps::PositionColumns<Dim> columns;
  mps::Vec<Dim> lo, hi;
  for (int d = 0; d < Dim; ++d) {
    columns[d] = x[d];
    lo[d] = 0;
    hi[d] = (per_axis - 1) * l0;
  }
  mps::CellList<Dim> cells;
  cells.build(columns, mps::CellGrid<Dim>::covering(lo, hi, re));

  std::vector<std::uint8_t> is_unknown(n);
  std::uniform_int_distribution<int> pick(0, 3);
  for (auto& u : is_unknown)
    u = pick(random) != 0 ? 1 : 0;  // about 3 in 4
  const double coefficient = 2.0 * Dim / (1.7 * l0 * l0 * 20.0);
  std::vector<double> diagonal(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_unknown[i])
      continue;
    double weights = 0;
    cells.for_each_neighbor(columns, i, re, [&](std::uint32_t, double r2, const mps::Vec<Dim>&) {
      weights += mps::kernel_weight_squared(r2, re);
    });
    diagonal[i] = coefficient * weights + 1e3;
  }
  // The operator as the pressure solve builds it: pair weights c_ij = a w_ij of eq. (7)
  // (LaplacianPairWeight, standard model, with lambda n0 chosen so that a = coefficient).
  const mps::LaplacianPairWeight weight(mps::LaplacianModel::standard, Dim, re, 1.7 * l0 * l0,
                                        20.0);
  REQUIRE(weight(0.25 * re * re) ==
          Approx(coefficient * mps::kernel_weight_squared(0.25 * re * re, re)));
  const mps::PressureOperator<Dim, mps::CellList<Dim>, mps::LaplacianPairWeight> matrix_free(
      cells, columns, is_unknown, diagonal, re, weight);
  // The cached form gathers the same weights once, from a neighbour list.
  mps::NeighborList<Dim> neighbors;
  neighbors.build(cells, columns, re, [](std::size_t) { return true; });
  const mps::CachedPressureOperator<Dim> cached(neighbors, columns, is_unknown, diagonal, re,
                                                coefficient);
  const mps::CachedPressureOperator<Dim> cached_weight(neighbors, columns, is_unknown, diagonal, re,
                                                       weight);
  REQUIRE(matrix_free.size() == n);
  REQUIRE(cached.size() == n);
  check_symmetric_operator<Dim>(matrix_free, x, is_unknown, diagonal, re, coefficient);
  check_symmetric_operator<Dim>(cached, x, is_unknown, diagonal, re, coefficient);
  check_symmetric_operator<Dim>(cached_weight, x, is_unknown, diagonal, re, coefficient);
  // Same products (up to the summation order of the neighbours).
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(n), a1(n), a2(n);
  for (auto& value : v)
    value = u(random);
  matrix_free.apply(v, a1);
  cached.apply(v, a2);
  for (std::size_t i = 0; i < n; ++i)
    CHECK(a2[i] == Approx(a1[i]).margin(1e-12 * (std::abs(diagonal[i]) + 1)));
  // The cached rows list the unknown neighbours with weights a w_ij.
  std::size_t rows_wrong = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto columns_i = cached.row_columns(i);
    const auto weights_i = cached.row_weights(i);
    if (columns_i.size() != weights_i.size())
      ++rows_wrong;
    if (!is_unknown[i] && !columns_i.empty())
      ++rows_wrong;
    for (std::size_t k = 0; k < columns_i.size(); ++k) {
      const std::uint32_t j = columns_i[k];
      double r2 = 0;
      for (int d = 0; d < Dim; ++d)
        r2 += (x[d][j] - x[d][i]) * (x[d][j] - x[d][i]);
      if (!is_unknown[j] ||
          std::abs(weights_i[k] - coefficient * mps::kernel_weight_squared(r2, re)) >
              1e-12 * coefficient)
        ++rows_wrong;
    }
  }
  CHECK(rows_wrong == 0);
}
