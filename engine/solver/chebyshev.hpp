/// @brief Chebyshev polynomial preconditioner of the pressure matrix eq. (13): a fixed number of
/// Jacobi-preconditioned Chebyshev steps from zero (Saad, Iterative Methods for Sparse Linear
/// Systems, 2nd ed. 2003, Algorithm 12.1 and section 12.3; Adams, Brezina, Hu & Tuminaro,
/// J. Comput. Phys. 188, 2003). Only operator products and vector updates: fully parallel.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

#include "parallel/parallel.hpp"
#include "solver/assembled_rows.hpp"
#include "solver/pcg.hpp"

namespace mps {

struct ChebyshevOptions {
  /// Degree m of the polynomial: operator products per application.
  int degree = 4;
  /// The lower end of the interval is lower_fraction * upper (as for Chebyshev smoothers,
  /// Adams et al. 2003: the polynomial then damps the upper part of the spectrum and leaves
  /// the few small eigenvalues to CG; on the dam-break matrices 1/30 takes half the CG
  /// iterations that the full interval [lambda_min, upper] takes at degree 4).
  double lower_fraction = 1.0 / 30;
  /// If > 0: instead, the lower end is the smallest Ritz value of this many Lanczos steps on
  /// D^-1/2 A D^-1/2 (never below the smallest eigenvalue).
  int lanczos_steps = 0;
};

/// z = p(D^-1 A) D^-1 r, where p of degree m is the Chebyshev polynomial that makes
/// 1 - lambda p(lambda) smallest over [lower, upper], D = diag(A). M^-1 = D^-1/2 p(B) D^-1/2
/// with B = D^-1/2 A D^-1/2 is symmetric, and positive definite as long as upper bounds the
/// spectrum of B (below lower, 1 - lambda p(lambda) stays in (0, 1)): upper is Gershgorin's
/// bound max_i (1 + sum_j |A_ij| / A_ii), lower a fraction of it or the smallest Ritz value of
/// a few Lanczos steps (ChebyshevOptions).
/// The operator must outlive the preconditioner. Non-unknown entries pass through. apply()
/// uses scratch vectors: not for concurrent calls on one object.
template <class Op>
requires AssembledRows<Op> && LinearOperator<Op>
class ChebyshevPreconditioner {
 public:
  explicit ChebyshevPreconditioner(const Op& a, const ChebyshevOptions& options = {})
      : a_(a), degree_(options.degree) {
    if (options.degree < 0)
      throw std::invalid_argument("ChebyshevPreconditioner: degree < 0");
    const std::size_t n = a.size();
    const auto is_unknown = a.is_unknown();
    const auto diagonal = a.diagonal();
    inverse_diagonal_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_unknown[i])
        others_.push_back(static_cast<std::uint32_t>(i));
    }
    parallel::for_each_index(n, [&](std::size_t i) {
      if (is_unknown[i])
        inverse_diagonal_[i] = Real(1) / diagonal[i];
    });
    upper_ = parallel::maximum(n, Real(0), [&](std::size_t i) {
      if (!is_unknown[i])
        return Real(0);
      Real radius = 0;
      for (const Real w : a.row_weights(i))
        radius += std::abs(w);
      return 1 + radius * inverse_diagonal_[i];
    });
    if (upper_ == 0)
      return;  // no unknowns
    if (options.lanczos_steps <= 0 && !(options.lower_fraction > 0 && options.lower_fraction < 1)) {
      throw std::invalid_argument("ChebyshevPreconditioner: lower_fraction must lie in (0, 1)");
    }
    lower_ = options.lanczos_steps > 0 ? smallest_ritz_value(options.lanczos_steps)
                                       : options.lower_fraction * upper_;
    lower_ = std::clamp(lower_, upper_ * 1e-12, upper_ * (1 - 1e-6));
    // Coefficients of Saad's Algorithm 12.1: d_0 = D^-1 r / theta, then
    // rho_s = 1 / (2 sigma - rho_{s-1}), d_s = rho_s rho_{s-1} d_{s-1} + 2 rho_s / delta D^-1 r_s.
    theta_ = (upper_ + lower_) / 2;
    const Real delta = (upper_ - lower_) / 2;
    const Real sigma = theta_ / delta;
    Real rho = 1 / sigma;
    for (int s = 0; s < degree_; ++s) {
      const Real next = 1 / (2 * sigma - rho);
      keep_.push_back(next * rho);
      step_.push_back(2 * next / delta);
      rho = next;
    }
    residual_.resize(n);
    direction_.resize(n);
    product_.resize(n);
  }

  /// z = M^-1 r.
  void apply(std::span<const Real> r, std::span<Real> z) const {
    const std::size_t n = a_.size();
    if (upper_ == 0) {
      for (const std::uint32_t i : others_)
        z[i] = r[i];
      return;
    }
    const Real first = 1 / theta_;
    parallel::for_each_index(n, [&](std::size_t i) {
      residual_[i] = r[i];
      direction_[i] = first * inverse_diagonal_[i] * r[i];
      z[i] = direction_[i];
    });
    for (int s = 0; s < degree_; ++s) {
      a_.apply(direction_, product_);
      const Real keep = keep_[s], step = step_[s];
      parallel::for_each_index(n, [&](std::size_t i) {
        residual_[i] -= product_[i];
        direction_[i] = keep * direction_[i] + step * inverse_diagonal_[i] * residual_[i];
        z[i] += direction_[i];
      });
    }
    for (const std::uint32_t i : others_)
      z[i] = r[i];
  }

  std::size_t size() const noexcept { return a_.size(); }
  int degree() const noexcept { return degree_; }
  /// The interval [lower, upper] of the spectrum of D^-1 A the polynomial is fitted to.
  Real lower() const noexcept { return lower_; }
  Real upper() const noexcept { return upper_; }

 private:
  /// Lanczos on B = D^-1/2 A D^-1/2 from the constant vector on the unknowns, without
  /// reorthogonalisation (enough for the extreme Ritz values; Saad 2003, section 6.6).
  Real smallest_ritz_value(int steps) const {
    const std::size_t n = a_.size();
    const auto is_unknown = a_.is_unknown();
    std::vector<Real> v(n, 0), previous(n, 0), w(n), scaled(n), product(n);
    const Real count = static_cast<Real>(n - others_.size());
    parallel::for_each_index(n, [&](std::size_t i) { v[i] = is_unknown[i] / std::sqrt(count); });
    std::vector<Real> alpha, beta;
    Real beta_previous = 0;
    for (int j = 0; j < std::max(steps, 1); ++j) {
      parallel::for_each_index(
          n, [&](std::size_t i) { scaled[i] = std::sqrt(inverse_diagonal_[i]) * v[i]; });
      a_.apply(scaled, product);
      parallel::for_each_index(n, [&](std::size_t i) {
        w[i] = std::sqrt(inverse_diagonal_[i]) * product[i] - beta_previous * previous[i];
      });
      const Real a = dot(w, v);
      parallel::for_each_index(n, [&](std::size_t i) { w[i] -= a * v[i]; });
      const Real b = std::sqrt(dot(w, w));
      alpha.push_back(a);
      if (!(b > 1e-12 * std::abs(a)))
        break;  // invariant subspace found
      beta.push_back(b);
      parallel::for_each_index(n, [&](std::size_t i) {
        previous[i] = v[i];
        v[i] = w[i] / b;
      });
      beta_previous = b;
    }
    const auto m = static_cast<Eigen::Index>(alpha.size());
    Eigen::VectorXd diagonal = Eigen::Map<const Eigen::VectorXd>(alpha.data(), m);
    Eigen::VectorXd sub(std::max<Eigen::Index>(m - 1, 0));
    for (Eigen::Index k = 0; k + 1 < m; ++k)
      sub[k] = beta[static_cast<std::size_t>(k)];
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tridiagonal;
    tridiagonal.computeFromTridiagonal(diagonal, sub, Eigen::EigenvaluesOnly);
    return tridiagonal.eigenvalues().minCoeff();
  }

  const Op& a_;
  int degree_;
  Real lower_ = 0, upper_ = 0, theta_ = 1;
  std::vector<Real> inverse_diagonal_;
  std::vector<std::uint32_t> others_;
  std::vector<Real> keep_, step_;
  mutable std::vector<Real> residual_, direction_, product_;
};

}  // namespace mps
