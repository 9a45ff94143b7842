/// @brief The factorisations and triangular solves of IncompleteCholeskyPreconditioner.
#include "solver/incomplete_cholesky.hpp"

#include <cmath>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

namespace mps {

struct IncompleteCholeskyPreconditioner::EigenFactor {
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>> ic;
  mutable Eigen::VectorXd rhs, solution;
};

IncompleteCholeskyPreconditioner::~IncompleteCholeskyPreconditioner() = default;
IncompleteCholeskyPreconditioner::IncompleteCholeskyPreconditioner(
    IncompleteCholeskyPreconditioner&&) noexcept = default;
IncompleteCholeskyPreconditioner& IncompleteCholeskyPreconditioner::operator=(
    IncompleteCholeskyPreconditioner&&) noexcept = default;

namespace {

/// IC(0) by rows (the symmetric form of Saad 2003, Algorithm 10.4): for k < i in the pattern of
/// row i, L_ik = (A_ik - sum_{j < k} L_ij L_kj) / L_kk, then L_ii = sqrt(A_ii - sum_k L_ik^2),
/// with A_ii scaled by 1 + shift. a holds the A_ik of the strictly lower rows, l receives the
/// L_ik on the same pattern. Returns false if a pivot is not positive.
bool factor_zero_fill(const std::vector<std::size_t>& offsets,
                      const std::vector<std::uint32_t>& columns, const std::vector<Real>& a,
                      const std::vector<Real>& diagonal, Real shift, std::vector<Real>& l,
                      std::vector<Real>& inverse_pivot) {
  const std::size_t m = diagonal.size();
  // L_ij of the current row i, scattered; zero off its pattern and where not yet computed, so
  // the sum over j needs no pattern test. Reset after each row.
  std::vector<Real> row(m, 0);
  for (std::size_t i = 0; i < m; ++i) {
    Real pivot = diagonal[i] * (1 + shift);
    for (std::size_t e = offsets[i]; e < offsets[i + 1]; ++e) {
      const std::uint32_t k = columns[e];
      Real sum = a[e];
      for (std::size_t f = offsets[k]; f < offsets[k + 1]; ++f)
        sum -= row[columns[f]] * l[f];
      const Real lik = sum * inverse_pivot[k];
      l[e] = lik;
      row[k] = lik;
      pivot -= lik * lik;
    }
    for (std::size_t e = offsets[i]; e < offsets[i + 1]; ++e)
      row[columns[e]] = 0;
    if (!(pivot > 0))
      return false;
    inverse_pivot[i] = 1 / std::sqrt(pivot);
  }
  return true;
}

}  // namespace

IncompleteCholeskyPreconditioner::IncompleteCholeskyPreconditioner(
    HalfRows rows, const IncompleteCholeskyOptions& options)
    : method_(options.method),
      compact_(std::move(rows.compact)),
      unknowns_(std::move(rows.unknowns)) {
  const std::size_t m = unknowns_.size();
  if (method_ == IncompleteCholeskyMethod::zero_fill) {
    // rows holds the strictly lower rows of A: the pattern of L.
    lower_offsets_ = std::move(rows.offsets);
    lower_columns_ = std::move(rows.columns);
    lower_values_.resize(rows.values.size());
    inverse_pivot_.resize(m);
    work_.resize(m);
    for (int attempt = 0; !factor_zero_fill(lower_offsets_, lower_columns_, rows.values,
                                            rows.diagonal, shift_, lower_values_, inverse_pivot_);
         ++attempt) {
      if (attempt == 30) {
        throw std::runtime_error("IncompleteCholeskyPreconditioner: no positive IC(0) factor");
      }
      shift_ = shift_ == 0 ? Real(1e-3) : 2 * shift_;
    }
    return;
  }
  eigen_ = std::make_unique<EigenFactor>();
  const auto size = static_cast<Eigen::Index>(m);
  eigen_->rhs.resize(size);
  eigen_->solution.resize(size);
  if (m == 0)
    return;
  // Column j of the lower triangle: the diagonal, then row j's entries right of it (rows holds
  // the strictly upper rows).
  if (rows.columns.size() + m > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::length_error("IncompleteCholeskyPreconditioner: too many entries for int indices");
  }
  std::vector<int> offsets(m + 1, 0), indices(rows.columns.size() + m);
  std::vector<Real> values(rows.columns.size() + m);
  for (std::size_t j = 0, at = 0; j < m; ++j) {
    indices[at] = static_cast<int>(j);
    values[at++] = rows.diagonal[j];
    for (std::size_t e = rows.offsets[j]; e < rows.offsets[j + 1]; ++e) {
      indices[at] = static_cast<int>(rows.columns[e]);
      values[at++] = rows.values[e];
    }
    offsets[j + 1] = static_cast<int>(at);
  }
  const Eigen::Map<const EigenFactor::Matrix> lower(size, size,
                                                    static_cast<Eigen::Index>(values.size()),
                                                    offsets.data(), indices.data(), values.data());
  eigen_->ic.compute(lower);
  if (eigen_->ic.info() != Eigen::Success) {
    throw std::runtime_error("IncompleteCholeskyPreconditioner: Eigen's factorisation failed");
  }
}

std::size_t IncompleteCholeskyPreconditioner::factor_nonzeros() const noexcept {
  if (method_ == IncompleteCholeskyMethod::zero_fill)
    return lower_columns_.size() + unknowns_.size();
  return eigen_ && !unknowns_.empty() ? static_cast<std::size_t>(eigen_->ic.matrixL().nonZeros())
                                      : 0;
}

void IncompleteCholeskyPreconditioner::apply(std::span<const Real> r, std::span<Real> z) const {
  for (std::size_t i = 0; i < compact_.size(); ++i) {
    if (compact_[i] == not_unknown)
      z[i] = r[i];
  }
  const std::size_t m = unknowns_.size();
  if (m == 0)
    return;
  if (method_ == IncompleteCholeskyMethod::zero_fill) {
    // L y = r by rows, then L^T z = y by columns of L^T (= rows of L), in place in work_.
    for (std::size_t i = 0; i < m; ++i) {
      Real sum = r[unknowns_[i]];
      for (std::size_t e = lower_offsets_[i]; e < lower_offsets_[i + 1]; ++e) {
        sum -= lower_values_[e] * work_[lower_columns_[e]];
      }
      work_[i] = sum * inverse_pivot_[i];
    }
    for (std::size_t i = m; i-- > 0;) {
      const Real zi = work_[i] * inverse_pivot_[i];
      work_[i] = zi;
      for (std::size_t e = lower_offsets_[i]; e < lower_offsets_[i + 1]; ++e) {
        work_[lower_columns_[e]] -= lower_values_[e] * zi;
      }
    }
    for (std::size_t i = 0; i < m; ++i)
      z[unknowns_[i]] = work_[i];
    return;
  }
  Eigen::VectorXd& rhs = eigen_->rhs;
  Eigen::VectorXd& solution = eigen_->solution;
  for (std::size_t k = 0; k < m; ++k)
    rhs[static_cast<Eigen::Index>(k)] = r[unknowns_[k]];
  solution = eigen_->ic.solve(rhs);
  for (std::size_t k = 0; k < m; ++k)
    z[unknowns_[k]] = solution[static_cast<Eigen::Index>(k)];
}

}  // namespace mps
