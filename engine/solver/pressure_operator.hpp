/// @brief The pressure Poisson operator of eq. (13), applied matrix-free through the cell list.
#pragma once

#include <cstdint>
#include <span>

#include "neighbors/cell_list.hpp"
#include "operators/kernel.hpp"
#include "parallel/parallel.hpp"

namespace mps {

/// (A P)_i = diag_i P_i - a sum_{j unknown} w_ij P_j for unknown i, 0 otherwise, with
/// a = 2d / (lambda n0) (eq. (7) negated) and diag_i = a sum_{j fluid or wall} w_ij + c.
/// Free-surface neighbours (P = 0) appear only in the diagonal: their columns are gone, so A
/// is symmetric (w_ij = w_ji) and, with c > 0 or one free-surface neighbour, positive definite.
template <int Dim>
class PressureOperator {
 public:
  PressureOperator(const CellList<Dim>& cells, const PositionColumns<Dim>& positions,
                   std::span<const std::uint8_t> is_unknown, std::span<const Real> diagonal,
                   Real re, Real coefficient)
      : cells_(cells),
        positions_(positions),
        is_unknown_(is_unknown),
        diagonal_(diagonal),
        re_(re),
        coefficient_(coefficient) {}

  std::size_t size() const noexcept { return is_unknown_.size(); }
  std::span<const Real> diagonal() const noexcept { return diagonal_; }

  void apply(std::span<const Real> x, std::span<Real> y) const {
    parallel::for_each_index(size(), [&](std::size_t i) {
      if (!is_unknown_[i]) {
        y[i] = 0;
        return;
      }
      Real off_diagonal = 0;
      cells_.for_each_neighbor(positions_, i, re_, [&](std::uint32_t j, Real r2, const Vec<Dim>&) {
        if (is_unknown_[j]) off_diagonal += kernel_weight_squared(r2, re_) * x[j];
      });
      y[i] = diagonal_[i] * x[i] - coefficient_ * off_diagonal;
    });
  }

 private:
  const CellList<Dim>& cells_;
  PositionColumns<Dim> positions_;
  std::span<const std::uint8_t> is_unknown_;
  std::span<const Real> diagonal_;
  Real re_;
  Real coefficient_;
};

}  // namespace mps
