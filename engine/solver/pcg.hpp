/// @brief Matrix-free preconditioned conjugate gradient for symmetric positive definite operators.
#pragma once

#include <cmath>
#include <concepts>
#include <span>
#include <vector>

#include "mps/options.hpp"
#include "mps/report.hpp"
#include "parallel/parallel.hpp"

namespace mps {

/// What PCG needs of a matrix: its size and y = A x. The operator never forms A.
template <class Op>
concept LinearOperator = requires(const Op& op, std::span<const Real> x, std::span<Real> y) {
  { op.size() } -> std::convertible_to<std::size_t>;
  op.apply(x, y);
};

/// What PCG needs of a preconditioner: z = M^-1 r with M symmetric positive definite.
template <class Pre>
concept Preconditioner = requires(const Pre& pre, std::span<const Real> r, std::span<Real> z) {
  pre.apply(r, z);
};

/// Jacobi preconditioner M = diag(A); entries with a zero diagonal pass through unchanged.
class JacobiPreconditioner {
 public:
  explicit JacobiPreconditioner(std::span<const Real> diagonal) : diagonal_(diagonal) {}
  void apply(std::span<const Real> r, std::span<Real> z) const {
    parallel::for_each_index(
        r.size(), [&](std::size_t i) { z[i] = diagonal_[i] != 0 ? r[i] / diagonal_[i] : r[i]; });
  }

 private:
  std::span<const Real> diagonal_;
};

/// Deterministic dot product (fixed-block partial sums: same bits for any thread count).
inline Real dot(std::span<const Real> a, std::span<const Real> b) {
  return parallel::deterministic_sum(a.size(), [&](std::size_t i) { return a[i] * b[i]; });
}

/// y = A x and x . y: in one pass where the operator offers it (apply_and_dot), with the same
/// bits as the two calls.
template <LinearOperator Op>
Real apply_and_dot(const Op& A, std::span<const Real> x, std::span<Real> y) {
  if constexpr (requires { A.apply_and_dot(x, y); }) {
    return A.apply_and_dot(x, y);
  } else {
    A.apply(x, y);
    return dot(x, y);
  }
}

/// z = M^-1 r and r . z: in one pass where the preconditioner offers it (apply_and_dot), with
/// the same bits as the two calls.
template <Preconditioner Pre>
Real apply_and_dot(const Pre& M, std::span<const Real> r,
                   std::span<Real> z) requires(!LinearOperator<Pre>) {
  if constexpr (requires { M.apply_and_dot(r, z); }) {
    return M.apply_and_dot(r, z);
  } else {
    M.apply(r, z);
    return dot(r, z);
  }
}

/// Solves A x = b from the initial guess in x. Stops when ||r|| <= tolerance ||b|| or at the
/// iteration cap; reports {converged, iterations, relative residual}. b = 0 gives x = 0.
template <LinearOperator Op, Preconditioner Pre>
SolverReport conjugate_gradient(const Op& A, const Pre& M, std::span<const Real> b,
                                std::span<Real> x, const SolverOptions& options) {
  const std::size_t n = A.size();
  SolverReport report;
  const Real b_norm = std::sqrt(dot(b, b));
  if (b_norm == 0) {
    parallel::for_each_index(n, [&](std::size_t i) { x[i] = 0; });
    report.converged = true;
    return report;
  }
  std::vector<Real> r(n), z(n), p(n), q(n);
  A.apply(x, r);
  parallel::for_each_index(n, [&](std::size_t i) { r[i] = b[i] - r[i]; });
  Real r_norm = std::sqrt(dot(r, r));
  const Real target = options.tolerance * b_norm;
  if (r_norm <= target) {
    report.converged = true;
    report.relative_residual = r_norm / b_norm;
    return report;
  }
  Real rz = apply_and_dot(M, r, z);
  p = z;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    const Real pq = apply_and_dot(A, p, q);
    if (!(pq > 0))
      break;  // not positive definite along p (or NaN): give up, report
    const Real alpha = rz / pq;
    // The updates and r . r in one pass (deterministic_sum visits every i once, in its blocks).
    r_norm = std::sqrt(parallel::deterministic_sum(n, [&](std::size_t i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      return r[i] * r[i];
    }));
    report.iterations = iteration;
    if (r_norm <= target) {
      report.converged = true;
      break;
    }
    const Real rz_next = apply_and_dot(M, r, z);
    const Real beta = rz_next / rz;
    rz = rz_next;
    parallel::for_each_index(n, [&](std::size_t i) { p[i] = z[i] + beta * p[i]; });
  }
  report.relative_residual = r_norm / b_norm;
  return report;
}

}  // namespace mps
