/// @brief Incomplete Cholesky preconditioner IC(0) of the pressure matrix eq. (13): the ICCG of
/// the seed (section 3; Meijerink & van der Vorst, Math. Comp. 31, 1977), by blocks in parallel.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "parallel/parallel.hpp"
#include "solver/assembled_rows.hpp"

namespace mps {

/// IC(0) of Meijerink & van der Vorst (1977): L has exactly the pattern of the lower triangle of
/// A (Saad 2003, Algorithm 10.4 in its symmetric form); if a pivot is not positive, the
/// factorisation restarts on A + s diag(A), s = 1e-3, 2e-3, ... (Manteuffel 1980).
struct IncompleteCholeskyOptions {
  /// Factor entries rounded to float for the triangular solves (computed in double; the solves
  /// accumulate in double).
  bool single_precision_factor = false;
  /// The unknowns (in index order) are cut into this many contiguous ranges of equal
  /// size; those with a neighbour in another range (the separators) are numbered last, the
  /// others range by range (a one-level domain decomposition ordering, as in George 1973's
  /// dissection). IC(0) in that order is exact IC(0) (nothing dropped), and the interiors are
  /// independent: the factorisation and both triangular solves run one block per task, the
  /// separator rows after (forward) or before (backward) them, serially. 1 = natural order;
  /// 0 = automatic: 1 below automatic_blocks_from unknowns (too small to split), else 2 (the
  /// measured best on 2 threads: docs/performance.md). The result depends on the block count
  /// (and so on the unknown count), never on the thread count.
  std::size_t blocks = 1;
};

/// Unknown count from which IncompleteCholeskyOptions::blocks = 0 cuts the unknowns in two.
inline constexpr std::size_t automatic_blocks_from = 2048;

/// M = L L^T with L an incomplete Cholesky factor of A restricted to the unknowns, in their
/// index order (the Morton order of the particle store). A fill-reducing (AMD) order is not
/// used: it is meant for complete factorisations and weakens incomplete ones on grid-like
/// matrices (Duff & Meurant, BIT 29, 1989). The pressure matrix is an M-matrix (positive
/// diagonal, non-positive off-diagonal, diagonally dominant), for which IC(0) exists without a
/// shift (Meijerink & van der Vorst 1977). Non-unknown entries pass through (z_i = r_i).
/// Built once per solve; serial, hence deterministic; apply() uses scratch vectors, so it is
/// not for concurrent calls on one object.
class IncompleteCholeskyPreconditioner {
 public:
  /// Empty (size 0) until factorize(): a workspace member whose memory serves every step.
  IncompleteCholeskyPreconditioner() = default;
  template <AssembledRows Rows>
  explicit IncompleteCholeskyPreconditioner(const Rows& a,
                                            const IncompleteCholeskyOptions& options = {})
      : IncompleteCholeskyPreconditioner() {
    factorize(a, options);
  }

  /// Factorises A anew, reusing the memory of the last factor (no allocation once the sizes
  /// have been reached). Throws std::runtime_error if no factor is found.
  template <AssembledRows Rows>
  void factorize(const Rows& a, const IncompleteCholeskyOptions& options = {}) {
    single_precision_ = options.single_precision_factor;
    half_rows(a, options.blocks, rows_);
    factorize_rows();
  }

  /// z = M^-1 r.
  void apply(std::span<const Real> r, std::span<Real> z) const;

  std::size_t size() const noexcept { return rows_.compact.size(); }
  std::size_t unknowns() const noexcept { return rows_.unknowns.size(); }
  /// Blocks of the factor (1 for plain IC(0)).
  std::size_t blocks() const noexcept {
    return rows_.block_bounds.empty() ? 0 : rows_.block_bounds.size() - 1;
  }
  /// Unknowns numbered last because they couple two blocks (0 with one block).
  std::size_t separators() const noexcept {
    return rows_.block_bounds.empty() ? 0 : unknowns() - rows_.block_bounds.back();
  }
  /// Entries of the factor L (diagonal included).
  std::size_t factor_nonzeros() const noexcept;
  /// The shift s of A + s diag(A) the factorisation needed (0 for an M-matrix).
  Real shift() const noexcept { return shift_; }

 private:
  static constexpr std::uint32_t not_unknown = std::numeric_limits<std::uint32_t>::max();

  /// The strictly lower triangle of A on the unknowns (the pattern of L) in compressed rows of
  /// compact indices: row k holds the A_kc with c < k, columns increasing; and the diagonal,
  /// and the particle <-> compact index maps. With several blocks the compact order is
  /// the interior of block 0, ..., of block B-1, then the separators: block b's interior is
  /// [block_bounds[b], block_bounds[b + 1]), the separators [block_bounds[B], unknown count).
  struct HalfRows {
    std::vector<std::size_t> block_bounds;
    std::vector<std::uint8_t> separator;  // scratch: natural index -> has a foreign neighbour
    std::vector<std::uint32_t> natural;   // scratch: natural index -> particle
    std::vector<std::uint32_t> compact;   // particle -> compact index (not_unknown if none)
    std::vector<std::uint32_t> unknowns;  // compact index -> particle
    std::vector<std::size_t> offsets;
    std::vector<std::uint32_t> columns;
    std::vector<Real> values;
    std::vector<Real> diagonal;
  };
  template <AssembledRows Rows>
  static void half_rows(const Rows& a, std::size_t blocks, HalfRows& rows);
  /// Factorises rows_.
  void factorize_rows();
  void transpose_factor();

  bool single_precision_ = false;
  Real shift_ = 0;
  HalfRows rows_;
  // L on the pattern of rows_ (strictly lower part) and 1 / L_ii.
  std::vector<Real> lower_values_;
  std::vector<Real> inverse_pivot_;
  // Rows of L^T (the columns of L), so that both triangular solves are row sums.
  std::vector<std::size_t> upper_offsets_;
  std::vector<std::uint32_t> upper_columns_;
  std::vector<Real> upper_values_;
  // single_precision_: the entries of L and L^T rounded to float (the solves use these).
  std::vector<float> lower_values_float_;
  std::vector<float> upper_values_float_;
  template <class Value>
  void solve_zero_fill(const Value* lower, const Value* upper, std::span<const Real> r) const;
  std::vector<std::size_t> next_;  // scratch of transpose_factor
  std::vector<Real> row_;          // scratch of the factorisation
  mutable std::vector<Real> work_;
};

template <AssembledRows Rows>
void IncompleteCholeskyPreconditioner::half_rows(const Rows& a, std::size_t blocks,
                                                 HalfRows& rows) {
  const std::size_t n = a.size();
  const std::span<const std::uint8_t> is_unknown = a.is_unknown();
  const std::span<const Real> diagonal = a.diagonal();
  // Natural order first: the unknowns in index order (compact holds the natural index).
  rows.compact.assign(n, not_unknown);
  rows.unknowns.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_unknown[i])
      continue;
    rows.compact[i] = static_cast<std::uint32_t>(rows.unknowns.size());
    rows.unknowns.push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t m = rows.unknowns.size();
  if (blocks == 0)
    blocks = m < automatic_blocks_from ? 1 : 2;
  blocks = std::clamp<std::size_t>(blocks, 1, std::max<std::size_t>(m, 1));
  rows.block_bounds.assign(blocks + 1, 0);
  if (blocks > 1) {
    // Cut the natural order into `blocks` equal ranges; an unknown with a neighbour in another
    // range is a separator. Renumber: the interior of block 0, of block 1, ..., then the
    // separators, each group in natural order.
    // Range b is [floor(b m / B), floor((b + 1) m / B)): t lies in the largest b whose range
    // starts at or before t.
    auto block_of = [&](std::size_t t) { return ((t + 1) * blocks - 1) / m; };
    rows.separator.assign(m, 0);
    parallel::for_each_index(m, [&](std::size_t t) {
      const std::size_t b = block_of(t);
      for (const std::uint32_t j : a.row_columns(rows.unknowns[t])) {
        if (rows.compact[j] != not_unknown && block_of(rows.compact[j]) != b) {
          rows.separator[t] = 1;
          break;
        }
      }
    });
    rows.natural.assign(rows.unknowns.begin(), rows.unknowns.end());
    std::size_t next = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
      rows.block_bounds[b] = next;
      for (std::size_t t = b * m / blocks; t < (b + 1) * m / blocks; ++t) {
        if (!rows.separator[t])
          rows.unknowns[next++] = rows.natural[t];
      }
    }
    rows.block_bounds[blocks] = next;
    for (std::size_t t = 0; t < m; ++t) {
      if (rows.separator[t])
        rows.unknowns[next++] = rows.natural[t];
    }
    parallel::for_each_index(
        m, [&](std::size_t k) { rows.compact[rows.unknowns[k]] = static_cast<std::uint32_t>(k); });
  } else {
    rows.block_bounds[1] = m;
  }
  auto keep = [&](std::uint32_t c, std::size_t k) { return c != not_unknown && c < k; };
  rows.offsets.assign(m + 1, 0);
  rows.diagonal.resize(m);
  parallel::for_each_index(m, [&](std::size_t k) {
    std::size_t count = 0;
    for (const std::uint32_t j : a.row_columns(rows.unknowns[k]))
      count += keep(rows.compact[j], k);
    rows.offsets[k + 1] = count;
  });
  for (std::size_t k = 0; k < m; ++k)
    rows.offsets[k + 1] += rows.offsets[k];
  rows.columns.resize(rows.offsets[m]);
  rows.values.resize(rows.offsets[m]);
  parallel::for_each_index(m, [&](std::size_t k) {
    const std::size_t i = rows.unknowns[k];
    const auto columns = a.row_columns(i);
    const auto weights = a.row_weights(i);
    const std::size_t begin = rows.offsets[k];
    std::size_t end = begin;
    for (std::size_t e = 0; e < columns.size(); ++e) {
      const std::uint32_t c = rows.compact[columns[e]];
      if (!keep(c, k))
        continue;
      // Insertion into the sorted row (rows are short: a few tens of entries).
      std::size_t at = end++;
      for (; at > begin && rows.columns[at - 1] > c; --at) {
        rows.columns[at] = rows.columns[at - 1];
        rows.values[at] = rows.values[at - 1];
      }
      rows.columns[at] = c;
      rows.values[at] = -weights[e];
    }
    rows.diagonal[k] = diagonal[i];
  });
}

}  // namespace mps
