/// @brief The seed's interaction models at one particle, written as the equations read: number
/// density eq. (4), gradient eq. (6), Laplacian eq. (7) and the corrective matrix. The engine
/// computes them in fused SIMD kernels over neighbour-list rows; the tests hold those kernels to
/// these scalar forms. Each takes a neighbour source (CellList or NeighborList: anything with
/// for_each_neighbor) and a predicate choosing which neighbours count.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <span>

#include "neighbors/cell_list.hpp"
#include "operators/corrective_matrix.hpp"
#include "operators/kernel.hpp"
#include "simd/interaction_kernels.hpp"

namespace mps {

/// n_i = sum_{j != i} w(|r_j - r_i|), eq. (4), over neighbours with counts(j).
template <int Dim, class Neighbors, class Counts>
Real number_density_at(const Neighbors& cells, const PositionColumns<Dim>& x, std::size_t i,
                       Real re, const Counts& counts) {
  Real n = 0;
  cells.for_each_neighbor(x, i, re, [&](std::uint32_t j, Real r2, const Vec<Dim>&) {
    if (counts(j))
      n += kernel_weight_squared(r2, re);
  });
  return n;
}

/// <lap phi>_i = 2d / (lambda n0) sum (phi_j - phi_i) w, eq. (7), over neighbours with
/// counts(j).
template <int Dim, class Neighbors, class Counts>
Real laplacian_at(const Neighbors& cells, const PositionColumns<Dim>& x, std::size_t i,
                  std::span<const Real> phi, Real re, Real lambda, Real n0, const Counts& counts) {
  Real sum = 0;
  cells.for_each_neighbor(x, i, re, [&](std::uint32_t j, Real r2, const Vec<Dim>&) {
    if (counts(j))
      sum += (phi[j] - phi[i]) * kernel_weight_squared(r2, re);
  });
  return Real(2 * Dim) / (lambda * n0) * sum;
}

/// <grad phi>_i = d / n0 sum (phi_j - phi_min) (r_j - r_i) / |r_j - r_i|^2 w, eq. (6), with
/// phi_min the minimum of phi_i and its counted neighbours. Subtracting the minimum instead
/// of phi_i is standard MPS practice (Koshizuka & Oka 1996): every pair then pushes the
/// particles apart, which stabilises the method against clustering. On a symmetric
/// neighbourhood both forms agree; on a disordered one the minimum form adds
/// (phi_i - phi_min) d/n0 sum r_ij / r^2 w, which no corrective matrix removes.
/// subtract_minimum = false gives the plain difference form (phi_j - phi_i). The seed divides
/// by n_i; we use n0 as the textbook does.
template <int Dim, class Neighbors, class Counts>
Vec<Dim> gradient_at(const Neighbors& cells, const PositionColumns<Dim>& x, std::size_t i,
                     std::span<const Real> phi, Real re, Real n0, const Counts& counts,
                     bool subtract_minimum = true) {
  Real phi_min = phi[i];
  if (subtract_minimum) {
    cells.for_each_neighbor(x, i, re, [&](std::uint32_t j, Real, const Vec<Dim>&) {
      if (counts(j))
        phi_min = std::min(phi_min, phi[j]);
    });
  }
  Vec<Dim> gradient{};
  cells.for_each_neighbor(x, i, re, [&](std::uint32_t j, Real r2, const Vec<Dim>& delta) {
    if (!counts(j))
      return;
    const Real scale = (phi[j] - phi_min) / r2 * kernel_weight_squared(r2, re);
    for (int d = 0; d < Dim; ++d)
      gradient[d] += scale * delta[d];
  });
  for (int d = 0; d < Dim; ++d)
    gradient[d] *= Real(Dim) / n0;
  return gradient;
}

/// Corrective matrix C_i = (d/n0 sum w r_ij r_ij^T / r^2)^-1 over counted neighbours
/// (Randles & Libersky 1996; Khayyer & Gotoh 2011): C_i <grad phi>_i is exact for linear
/// fields on any distribution. The identity where the moment matrix is near singular
/// (det < 0.25; it is 1 on the full lattice): too few or collinear neighbours, as on a splash.
template <int Dim, class Neighbors, class Counts>
Eigen::Matrix<Real, Dim, Dim> corrective_matrix_at(const Neighbors& cells,
                                                   const PositionColumns<Dim>& x, std::size_t i,
                                                   Real re, Real n0, const Counts& counts) {
  Eigen::Matrix<Real, Dim, Dim> moment = Eigen::Matrix<Real, Dim, Dim>::Zero();
  cells.for_each_neighbor(x, i, re, [&](std::uint32_t j, Real r2, const Vec<Dim>& delta) {
    if (counts(j))
      add_to_moment<Dim>(moment, r2, delta, re);
  });
  return corrective_matrix_from_moment<Dim>(moment, n0);
}

namespace simd {

/// The two scans that number_density_and_divergence_row fuses into one, each over a whole
/// neighbour-list row: its number density and its divergence sum have these bits.
/// n_i = sum_j w(|x_j - x_i|), eq. (4), over the neighbour list row `neighbors` of particle i.
template <std::size_t W, int Dim>
Real number_density_row(const PositionColumns<Dim>& x, std::size_t i,
                        std::span<const std::uint32_t> neighbors, Real re) {
  const Vec<Dim> xi = position_of<Dim>(x, i);
  const std::uint32_t* row = neighbors.data();
  const std::size_t count = neighbors.size();
  std::size_t k = 0;
  Real sum = 0;
  if constexpr (W > 1) {
    Batch<Real, W> lanes = broadcast<W>(Real(0));
    std::array<Batch<Real, W>, Dim> delta;
    for (; k + W <= count; k += W)
      lanes += kernel_weight_lanes(squared_distance<W, Dim>(x, xi, row + k, delta), re);
    sum = reduce_add(lanes);
  }
  std::array<Real, Dim> delta;
  for (; k < count; ++k)
    sum += kernel_weight_lanes(squared_distance<1, Dim>(x, xi, row + k, delta), re);
  return sum;
}

/// sum_j ((u_j - u_i) . r_ij) w(r_ij) / r_ij^2 over the neighbours j of particle i in
/// `neighbors` with 0 < r_ij < re and counts(j) (for_each_packed_pair): the velocity divergence
/// of the mixed source term, d / n0 times this sum. W = 1 gives the bits of the plain loop.
template <std::size_t W, int Dim, class Counts>
Real velocity_divergence_sum_row(const PositionColumns<Dim>& x,
                                 const std::array<std::span<const Real>, Dim>& u, std::size_t i,
                                 std::span<const std::uint32_t> neighbors, Real re,
                                 const Counts& counts) {
  DivergenceSums<W, Dim> sums(u, i, re);
  for_each_packed_pair<W, Dim>(
      x, i, neighbors, re, counts,
      [&](const auto* j, const auto& r2, const auto& dx) { sums.add(j, r2, dx); });
  return sums.sum();
}

}  // namespace simd
}  // namespace mps
