/// @brief Multicolour symmetric successive over-relaxation (SSOR) preconditioner of the pressure
/// matrix eq. (13): the sweeps of one colour are independent and run in parallel (Saad,
/// Iterative Methods for Sparse Linear Systems, 2nd ed. 2003, sections 10.2.1 and 12.4).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "parallel/parallel.hpp"
#include "solver/assembled_rows.hpp"

namespace mps {

inline constexpr std::uint32_t no_colour = std::numeric_limits<std::uint32_t>::max();

/// Greedy colouring of the graph of A's unknowns, taken in index order in blocks of
/// block_size consecutive unknowns: each block takes the smallest colour that no already
/// coloured block coupled to it has (Saad 2003, Algorithm 3.6; with blocks, the algebraic
/// block multicolour ordering of Iwashita & Shimasaki, IPDPS 2002). block_size = 1 colours the
/// unknowns themselves. Serial, hence deterministic. Returns the colour of every particle
/// (no_colour for the non-unknowns) and sets colour_count.
template <AssembledRows Rows>
std::vector<std::uint32_t> greedy_colouring(const Rows& a, std::size_t& colour_count,
                                            std::size_t block_size = 1) {
  const std::size_t n = a.size();
  const auto is_unknown = a.is_unknown();
  std::vector<std::uint32_t> colour(n, no_colour);
  std::vector<std::size_t> taken_by;  // taken_by[c] == b + 1: a block coupled to b has colour c
  colour_count = 0;
  std::size_t i = 0, block = 0;
  std::vector<std::uint32_t> members;
  while (i < n) {
    members.clear();
    for (; i < n && members.size() < block_size; ++i) {
      if (is_unknown[i])
        members.push_back(static_cast<std::uint32_t>(i));
    }
    if (members.empty())
      break;
    ++block;
    for (const std::uint32_t k : members) {
      for (const std::uint32_t j : a.row_columns(k)) {
        // Unknowns of this block are still uncoloured; earlier blocks are coloured.
        if (colour[j] != no_colour)
          taken_by[colour[j]] = block;
      }
    }
    std::uint32_t c = 0;
    while (c < colour_count && taken_by[c] == block)
      ++c;
    if (c == colour_count) {
      ++colour_count;
      taken_by.push_back(0);
    }
    for (const std::uint32_t k : members)
      colour[k] = c;
  }
  return colour;
}

struct MulticolorSsorOptions {
  /// Relaxation factor w in (0, 2); 1 is symmetric Gauss-Seidel.
  double omega = 1.0;
  /// Unknowns per colouring block (consecutive in index order, i.e. Morton order): 1 colours
  /// single unknowns; larger blocks sweep each block serially, in index order, which brings
  /// the convergence closer to that of the natural order.
  std::size_t block_size = 1;
};

/// M = (D + w E) D^-1 (D + w E^T) / (w (2 - w)), A = D + E + E^T with E the strictly lower part
/// of A in the multicolour order (unknowns sorted by colour, then by index; a block's unknowns
/// are consecutive). M is symmetric positive definite for SPD A and 0 < w < 2, so it serves
/// CG; w = 1 is symmetric Gauss-Seidel. z = M^-1 r is one forward sweep over the colours in
/// increasing order and one backward sweep in decreasing order; blocks of one colour are not
/// coupled, so each colour runs its blocks through parallel::for_each_index with a result
/// independent of the thread count (serial below its threshold of 2048 blocks per colour).
/// Non-unknown entries pass through (z_i = r_i). Built once per solve (the colouring is serial).
class MulticolorSsorPreconditioner {
 public:
  template <AssembledRows Rows>
  explicit MulticolorSsorPreconditioner(const Rows& a, const MulticolorSsorOptions& options = {});
  template <AssembledRows Rows>
  MulticolorSsorPreconditioner(const Rows& a, Real omega)
      : MulticolorSsorPreconditioner(a, MulticolorSsorOptions{.omega = omega}) {}

  /// z = M^-1 r.
  void apply(std::span<const Real> r, std::span<Real> z) const;

  std::size_t size() const noexcept { return n_; }
  Real omega() const noexcept { return omega_; }
  std::size_t colour_count() const noexcept { return colour_blocks_.size() - 1; }
  std::size_t block_count() const noexcept { return block_begin_.size() - 1; }
  /// Colour of every particle (no_colour for the non-unknowns).
  std::span<const std::uint32_t> colours() const noexcept { return colour_; }

 private:
  std::size_t n_ = 0;
  Real omega_ = 1.0;
  std::vector<std::uint32_t> colour_;
  std::vector<std::uint32_t> others_;       // the non-unknowns
  std::vector<std::uint32_t> rows_;         // unknowns by colour, then by index
  std::vector<std::size_t> block_begin_;    // block b: rows_[block_begin_[b], ...[b + 1])
  std::vector<std::size_t> colour_blocks_;  // colour c: blocks [colour_blocks_[c], ...[c + 1])
  std::vector<Real> scale_;                 // w (2 - w) / d_i, per position in rows_
  // Per position k in rows_, the entries of row i = rows_[k] before and after it in the
  // multicolour order, as (column, w * weight / d_i).
  std::vector<std::size_t> lower_offsets_, upper_offsets_;
  std::vector<std::uint32_t> lower_columns_, upper_columns_;
  std::vector<Real> lower_values_, upper_values_;
};

template <AssembledRows Rows>
MulticolorSsorPreconditioner::MulticolorSsorPreconditioner(const Rows& a,
                                                           const MulticolorSsorOptions& options)
    : n_(a.size()), omega_(options.omega) {
  if (!(omega_ > 0 && omega_ < 2)) {
    throw std::invalid_argument("MulticolorSsorPreconditioner: omega must lie in (0, 2)");
  }
  if (options.block_size == 0) {
    throw std::invalid_argument("MulticolorSsorPreconditioner: block_size must be positive");
  }
  const auto is_unknown = a.is_unknown();
  const auto diagonal = a.diagonal();
  std::size_t colours = 0;
  colour_ = greedy_colouring(a, colours, options.block_size);

  // Block of every unknown (rank in index order / block_size); counting sort of the unknowns
  // by colour, stable: within a colour, blocks in order and each block's unknowns in order.
  std::vector<std::uint32_t> block_of(n_, 0);
  std::vector<std::size_t> colour_begin(colours + 1, 0);
  std::size_t rank = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    if (is_unknown[i]) {
      block_of[i] = static_cast<std::uint32_t>(rank++ / options.block_size);
      ++colour_begin[colour_[i] + 1];
    } else {
      others_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  for (std::size_t c = 0; c < colours; ++c)
    colour_begin[c + 1] += colour_begin[c];
  rows_.resize(colour_begin[colours]);
  {
    std::vector<std::size_t> next(colour_begin.begin(), colour_begin.end() - 1);
    for (std::size_t i = 0; i < n_; ++i) {
      if (is_unknown[i])
        rows_[next[colour_[i]]++] = static_cast<std::uint32_t>(i);
    }
  }
  const std::size_t m = rows_.size();
  colour_blocks_.assign(1, 0);
  block_begin_.clear();
  for (std::size_t c = 0, k = 0; c < colours; ++c) {
    for (; k < colour_begin[c + 1]; ++k) {
      if (k == colour_begin[c] || block_of[rows_[k]] != block_of[rows_[k - 1]]) {
        block_begin_.push_back(k);
      }
    }
    colour_blocks_.push_back(block_begin_.size());
  }
  block_begin_.push_back(m);

  // Split every row into its parts before and after it in the order, scaled by w / d_i.
  // Coupled unknowns of one colour must share a block (else the pattern is not symmetric).
  auto before = [&](std::uint32_t j, std::uint32_t i) {
    return colour_[j] < colour_[i] || (colour_[j] == colour_[i] && j < i);
  };
  scale_.resize(m);
  lower_offsets_.assign(m + 1, 0);
  upper_offsets_.assign(m + 1, 0);
  std::vector<std::uint8_t> clash(m, 0);
  parallel::for_each_index(m, [&](std::size_t k) {
    const std::uint32_t i = rows_[k];
    std::size_t lower = 0, upper = 0;
    for (const std::uint32_t j : a.row_columns(i)) {
      if (colour_[j] == colour_[i] && block_of[j] != block_of[i])
        clash[k] = 1;
      if (before(j, i)) {
        ++lower;
      } else {
        ++upper;
      }
    }
    lower_offsets_[k + 1] = lower;
    upper_offsets_[k + 1] = upper;
  });
  for (const std::uint8_t c : clash) {
    if (c) {
      throw std::invalid_argument(
          "MulticolorSsorPreconditioner: two coupled blocks share a colour (the pattern of A "
          "is not symmetric)");
    }
  }
  for (std::size_t k = 0; k < m; ++k) {
    lower_offsets_[k + 1] += lower_offsets_[k];
    upper_offsets_[k + 1] += upper_offsets_[k];
  }
  lower_columns_.resize(lower_offsets_[m]);
  lower_values_.resize(lower_offsets_[m]);
  upper_columns_.resize(upper_offsets_[m]);
  upper_values_.resize(upper_offsets_[m]);
  parallel::for_each_index(m, [&](std::size_t k) {
    const std::uint32_t i = rows_[k];
    const Real inverse = Real(1) / diagonal[i];
    scale_[k] = omega_ * (2 - omega_) * inverse;
    const auto columns = a.row_columns(i);
    const auto weights = a.row_weights(i);
    std::size_t lower = lower_offsets_[k], upper = upper_offsets_[k];
    for (std::size_t e = 0; e < columns.size(); ++e) {
      const std::uint32_t j = columns[e];
      // A_ij = -weights[e]: -w A_ij / d_i moves to the right-hand side of the sweep.
      const Real value = omega_ * weights[e] * inverse;
      if (before(j, i)) {
        lower_columns_[lower] = j;
        lower_values_[lower++] = value;
      } else {
        upper_columns_[upper] = j;
        upper_values_[upper++] = value;
      }
    }
  });
}

}  // namespace mps
