/// @brief Pair weights of the Laplacian models: the factor c_ij in <lap phi>_i = sum c_ij (phi_j -
/// phi_i).
#pragma once

#include "mps/options.hpp"
#include "mps/types.hpp"
#include "simd/batch.hpp"

namespace mps {

/// c_ij as a function of r^2 for the chosen model (symmetric in i and j for both):
///  standard, eq. (7):             c = 2d / (lambda n0) w(r)
///  higher order (Khayyer & Gotoh 2010, 2012): c = (5 - d) re / (n0 r^3) for r < re
struct LaplacianPairWeight {
  LaplacianPairWeight(LaplacianModel model_in, int dimension, Real re_in, Real lambda, Real n0)
      : model(model_in),
        re(re_in),
        // The constant factor of each model, computed once (no division per pair).
        factor(model_in == LaplacianModel::standard ? Real(2 * dimension) / (lambda * n0)
                                                    : Real(5 - dimension) * re_in / n0) {}

  Real operator()(Real r2) const { return on_lanes(r2); }

  /// The same for the lanes of B (Real, or simd::Batch<Real, W>: then the square root and the
  /// division cost one instruction per batch), written once so that every lane has the bits of
  /// the scalar weight; 0 outside 0 < r < re (the kernel of eq. (3) for the standard model).
  template <class B>
  B on_lanes(const B& r2) const {
    const B r = simd::sqrt(r2);
    const auto inside = simd::both(r > B(0), r < B(re));
    if (model == LaplacianModel::standard)
      return simd::select(inside, B(factor) * (B(re) / r - B(1)), B(0));
    return simd::select(inside, B(factor) / (r2 * r), B(0));
  }

  LaplacianModel model;
  Real re;
  Real factor;
};

}  // namespace mps
