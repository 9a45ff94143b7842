/// @brief The factorisations and triangular solves of IncompleteCholeskyPreconditioner.
#include "solver/incomplete_cholesky.hpp"

#include <algorithm>
#include <cmath>

#include "simd/interaction_kernels.hpp"

namespace mps {

namespace {

/// IC(0) by rows (the symmetric form of Saad 2003, Algorithm 10.4) of the rows [first, last),
/// whose pattern stays inside that range: for k < i in the pattern of row i, L_ik = (A_ik -
/// sum_{j < k} L_ij L_kj) / L_kk, then L_ii = sqrt(A_ii - sum_k L_ik^2), with A_ii scaled by
/// 1 + shift. a holds the A_ik of the strictly lower rows, l receives the L_ik on the same
/// pattern. row is zero on entry and on return over [first, last) (rows of other blocks may use
/// the rest at the same time). Returns false if a pivot is not positive.
bool factor_zero_fill(std::size_t first, std::size_t last, const std::vector<std::size_t>& offsets,
                      const std::vector<std::uint32_t>& columns, const std::vector<Real>& a,
                      const std::vector<Real>& diagonal, Real shift, std::vector<Real>& l,
                      std::vector<Real>& inverse_pivot, std::vector<Real>& row) {
  // row: the L_ij of the current row i, scattered; zero off its pattern and where not yet
  // computed, so the sum over j needs no pattern test. Reset after each row.
  for (std::size_t i = first; i < last; ++i) {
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

void IncompleteCholeskyPreconditioner::factorize_rows() {
  const std::size_t m = rows_.unknowns.size();
  shift_ = 0;
  // rows_ holds the strictly lower rows of A: the pattern of L.
  lower_values_.resize(rows_.values.size());
  inverse_pivot_.resize(m);
  work_.resize(m);
  row_.assign(m, 0);
  const auto& bounds = rows_.block_bounds;
  const std::size_t blocks = bounds.size() - 1;
  std::vector<std::uint8_t> failed(blocks + 1);
  // Block interiors share no entry: one task each; then the separators, which reference any
  // earlier row. A failed pivot anywhere restarts everything with the next shift, so the
  // factor does not depend on the order the blocks finish in.
  auto factor_range = [&](std::size_t first, std::size_t last) -> std::uint8_t {
    return !factor_zero_fill(first, last, rows_.offsets, rows_.columns, rows_.values,
                             rows_.diagonal, shift_, lower_values_, inverse_pivot_, row_);
  };
  auto factor_blocks = [&] {
    parallel::for_each_task(
        blocks, [&](std::size_t b) { failed[b] = factor_range(bounds[b], bounds[b + 1]); });
    failed[blocks] = factor_range(bounds[blocks], m);
    return std::find(failed.begin(), failed.end(), 1) == failed.end();
  };
  for (int attempt = 0; !factor_blocks(); ++attempt) {
    if (attempt == 30) {
      throw std::runtime_error("IncompleteCholeskyPreconditioner: no positive IC(0) factor");
    }
    shift_ = shift_ == 0 ? Real(1e-3) : 2 * shift_;
  }
  transpose_factor();
  if (single_precision_) {
    lower_values_float_.assign(lower_values_.begin(), lower_values_.end());
    upper_values_float_.assign(upper_values_.begin(), upper_values_.end());
  }
}

void IncompleteCholeskyPreconditioner::transpose_factor() {
  // Rows of L^T (= columns of L) by a counting sort of the entries of L by column; within a
  // row the columns come out increasing, as the rows of L were visited in order.
  const std::size_t m = rows_.unknowns.size();
  const auto& lower_offsets = rows_.offsets;
  const auto& lower_columns = rows_.columns;
  upper_offsets_.assign(m + 1, 0);
  for (const std::uint32_t c : lower_columns)
    ++upper_offsets_[c + 1];
  for (std::size_t k = 0; k < m; ++k)
    upper_offsets_[k + 1] += upper_offsets_[k];
  upper_columns_.resize(lower_columns.size());
  upper_values_.resize(lower_columns.size());
  next_.assign(upper_offsets_.begin(), upper_offsets_.end() - 1);
  // A block interior row's entries have columns in the same block: one task per block; the
  // separator rows (any column) after them, so that rows of L^T stay sorted.
  const auto& bounds = rows_.block_bounds;
  const std::size_t blocks = bounds.size() - 1;
  auto transpose_rows = [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
      for (std::size_t e = lower_offsets[i]; e < lower_offsets[i + 1]; ++e) {
        const std::size_t at = next_[lower_columns[e]]++;
        upper_columns_[at] = static_cast<std::uint32_t>(i);
        upper_values_[at] = lower_values_[e];
      }
    }
  };
  parallel::for_each_task(blocks, [&](std::size_t b) { transpose_rows(bounds[b], bounds[b + 1]); });
  transpose_rows(bounds[blocks], m);
}

template <class Value>
void IncompleteCholeskyPreconditioner::solve_zero_fill(const Value* lower, const Value* upper,
                                                       std::span<const Real> r) const {
  // L y = r by rows of L, then L^T z = y by rows of L^T, both as row sums in batches
  // (simd/interaction_kernels.hpp), in place in work_; sums in double whatever Value is. Forward:
  // the block interiors (independent) one task each, then the separator rows; backward: the
  // separator rows first, then the interiors, one task each.
  constexpr std::size_t W = simd::engine_width;
  const auto& offsets = rows_.offsets;
  const auto& bounds = rows_.block_bounds;
  const std::size_t blocks = bounds.size() - 1;
  const std::size_t m = rows_.unknowns.size();
  const std::uint32_t* lower_columns = rows_.columns.data();
  const std::uint32_t* upper_columns = upper_columns_.data();
  Real* work = work_.data();
  auto forward = [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
      const std::size_t begin = offsets[i];
      const Real sum = r[rows_.unknowns[i]] - simd::row_dot<W>(lower + begin, lower_columns + begin,
                                                               offsets[i + 1] - begin, work);
      work[i] = sum * inverse_pivot_[i];
    }
  };
  auto backward = [&](std::size_t first, std::size_t last) {
    for (std::size_t i = last; i-- > first;) {
      const std::size_t begin = upper_offsets_[i];
      const Real sum = work[i] - simd::row_dot<W>(upper + begin, upper_columns + begin,
                                                  upper_offsets_[i + 1] - begin, work);
      work[i] = sum * inverse_pivot_[i];
    }
  };
  parallel::for_each_task(blocks, [&](std::size_t b) { forward(bounds[b], bounds[b + 1]); });
  forward(bounds[blocks], m);
  backward(bounds[blocks], m);
  parallel::for_each_task(blocks, [&](std::size_t b) { backward(bounds[b], bounds[b + 1]); });
}

std::size_t IncompleteCholeskyPreconditioner::factor_nonzeros() const noexcept {
  return rows_.columns.size() + rows_.unknowns.size();
}

void IncompleteCholeskyPreconditioner::apply(std::span<const Real> r, std::span<Real> z) const {
  const auto& compact = rows_.compact;
  const auto& unknowns = rows_.unknowns;
  parallel::for_each_index(compact.size(), [&](std::size_t i) {
    if (compact[i] == not_unknown)
      z[i] = r[i];
  });
  const std::size_t m = unknowns.size();
  if (m == 0)
    return;
  if (single_precision_)
    solve_zero_fill(lower_values_float_.data(), upper_values_float_.data(), r);
  else
    solve_zero_fill(lower_values_.data(), upper_values_.data(), r);
  parallel::for_each_index(m, [&](std::size_t i) { z[unknowns[i]] = work_[i]; });
}

}  // namespace mps
