/// @brief The corrective matrix of the gradient (Randles & Libersky 1996; Khayyer & Gotoh 2011):
/// C_i = (d/n0 sum_j w r_ij r_ij^T / r^2)^-1, so that C_i <grad phi>_i of eq. (6) is exact for
/// linear fields on any particle distribution.
#pragma once

#include <algorithm>

#include <Eigen/Dense>

#include "operators/kernel.hpp"

namespace mps {

/// The moment sum_j w r_ij r_ij^T / r^2 of one neighbourhood, accumulated pair by pair (so that
/// a stage can gather it in the same pass as another sum over the same pairs).
template <int Dim>
void add_to_moment(Eigen::Matrix<Real, Dim, Dim>& moment, Real r2, const Vec<Dim>& delta, Real re) {
  const Real scale = kernel_weight_squared(r2, re) / r2;
  for (int a = 0; a < Dim; ++a) {
    for (int b = 0; b < Dim; ++b)
      moment(a, b) += scale * delta[a] * delta[b];
  }
}

/// Half the width of the eigenvalue band over which the corrective matrix is blended in.
inline constexpr Real correction_blend_half_width = Real(0.05);

/// The share s in [0, 1] of the correction at a moment matrix whose smallest eigenvalue is
/// `eigenvalue`: 0 below min_eigenvalue - 0.05, 1 above min_eigenvalue + 0.05, linear between,
/// so that the corrected gradient is continuous in the particle positions (a hard switch at the
/// threshold turns rounding differences into jumps of a particle's gradient). 1 where
/// min_eigenvalue is 0.
inline Real correction_share(Real eigenvalue, Real min_eigenvalue) {
  if (!(min_eigenvalue > 0))
    return 1;
  const Real s = (eigenvalue - (min_eigenvalue - correction_blend_half_width)) /
                 (2 * correction_blend_half_width);
  return std::clamp(s, Real(0), Real(1));
}

/// C_i from its moment sum: (d/n0 moment)^-1, or the identity where that matrix is near singular
/// (det < 0.25); with min_eigenvalue > 0, I + s (C_i - I) with s = correction_share of the
/// matrix's smallest eigenvalue (the identity where a neighbourhood misses one side).
template <int Dim>
Eigen::Matrix<Real, Dim, Dim> corrective_matrix_from_moment(Eigen::Matrix<Real, Dim, Dim> moment,
                                                            Real n0, Real min_eigenvalue = 0) {
  using Matrix = Eigen::Matrix<Real, Dim, Dim>;
  moment *= Real(Dim) / n0;
  if (moment.determinant() < Real(0.25))
    return Matrix::Identity();
  if (!(min_eigenvalue > 0))
    return moment.inverse();
  Eigen::SelfAdjointEigenSolver<Matrix> eigen;
  eigen.computeDirect(moment, Eigen::EigenvaluesOnly);
  const Real share = correction_share(eigen.eigenvalues().minCoeff(), min_eigenvalue);
  if (share <= 0)
    return Matrix::Identity();
  if (share >= 1)
    return moment.inverse();
  return Matrix::Identity() + share * (moment.inverse() - Matrix::Identity());
}

}  // namespace mps
