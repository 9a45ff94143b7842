/// @brief The corrective matrix of the gradient (Randles & Libersky 1996; Khayyer & Gotoh 2011):
/// C_i = (d/n0 sum_j w r_ij r_ij^T / r^2)^-1, so that C_i <grad phi>_i of eq. (6) is exact for
/// linear fields on any particle distribution.
#pragma once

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

/// C_i from its moment sum : (d/n0 moment)^-1, or the identity where
/// that matrix is near singular (det < 0.25) or, with min_eigenvalue > 0, where its smallest
/// eigenvalue is below min_eigenvalue (a neighbourhood missing on one side).
template <int Dim>
Eigen::Matrix<Real, Dim, Dim> corrective_matrix_from_moment(Eigen::Matrix<Real, Dim, Dim> moment,
                                                            Real n0, Real min_eigenvalue = 0) {
  moment *= Real(Dim) / n0;
  if (moment.determinant() < Real(0.25))
    return Eigen::Matrix<Real, Dim, Dim>::Identity();
  if (min_eigenvalue > 0) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Real, Dim, Dim>> eigen;
    eigen.computeDirect(moment, Eigen::EigenvaluesOnly);
    if (eigen.eigenvalues().minCoeff() < min_eigenvalue)
      return Eigen::Matrix<Real, Dim, Dim>::Identity();
  }
  return moment.inverse();
}

}  // namespace mps
