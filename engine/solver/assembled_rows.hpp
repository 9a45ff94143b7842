/// @brief What the assembled preconditioners (incomplete Cholesky, aggregation multigrid)
/// read of the pressure matrix: its rows. CachedPressureOperator satisfies it.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mps/types.hpp"

namespace mps {

/// A symmetric matrix given row by row, as CachedPressureOperator<Dim> stores eq. (13): for an
/// unknown i, A_ii = diagonal()[i] and A_ij = -row_weights(i)[k] for j = row_columns(i)[k]
/// (every j unknown, j != i, each at most once); the rows and columns of a non-unknown i are
/// empty. The preconditioners treat the non-unknown block as the identity (z_i = r_i there).
template <class Rows>
concept AssembledRows = requires(const Rows& a, std::size_t i) {
  { a.size() } -> std::convertible_to<std::size_t>;
  { a.diagonal() } -> std::convertible_to<std::span<const Real>>;
  { a.is_unknown() } -> std::convertible_to<std::span<const std::uint8_t>>;
  { a.row_columns(i) } -> std::convertible_to<std::span<const std::uint32_t>>;
  { a.row_weights(i).size() } -> std::convertible_to<std::size_t>;
  { a.row_weights(i)[0] } -> std::convertible_to<Real>;  // double, or float (8 B per pair)
};

}  // namespace mps
