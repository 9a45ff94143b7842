/// @brief Lattice sums for n0 and lambda.
#include "operators/lattice_constants.hpp"

#include <array>
#include <cmath>

#include "operators/kernel.hpp"

namespace mps {
namespace {

/// Calls f(r, k) for the distance of every lattice point k != 0 with |k| l0 < re.
template <int Dim, class F>
void for_each_lattice_point(Real l0, Real re, const F& f) {
  const int reach = static_cast<int>(std::ceil(re / l0)) + 1;
  std::array<int, Dim> k;
  k.fill(-reach);
  while (true) {
    Real r2 = 0;
    bool origin = true;
    for (int d = 0; d < Dim; ++d) {
      r2 += Real(k[d]) * k[d];
      origin = origin && k[d] == 0;
    }
    const Real r = std::sqrt(r2) * l0;
    if (!origin && r < re)
      f(r, k);
    int d = 0;
    for (; d < Dim; ++d) {
      if (++k[d] <= reach)
        break;
      k[d] = -reach;
    }
    if (d == Dim)
      break;
  }
}

template <int Dim, class F>
void for_each_lattice_distance(Real l0, Real re, const F& f) {
  for_each_lattice_point<Dim>(l0, re, [&](Real r, const std::array<int, Dim>&) { f(r); });
}

}  // namespace

template <int Dim>
Real lattice_number_density(Real l0, Real re) {
  Real sum = 0;
  for_each_lattice_distance<Dim>(l0, re, [&](Real r) { sum += kernel_weight(r, re); });
  return sum;
}

template <int Dim>
Real lattice_lambda(Real l0, Real re) {
  Real weighted = 0;
  Real weights = 0;
  for_each_lattice_distance<Dim>(l0, re, [&](Real r) {
    const Real w = kernel_weight(r, re);
    weighted += w * r * r;
    weights += w;
  });
  return weighted / weights;
}

template <int Dim>
LatticeConstants lattice_constants(Real l0, Real re_number_density, Real re_laplacian) {
  LatticeConstants constants;
  constants.n0_number_density = lattice_number_density<Dim>(l0, re_number_density);
  constants.n0_laplacian = lattice_number_density<Dim>(l0, re_laplacian);
  constants.lambda = lattice_lambda<Dim>(l0, re_laplacian);
  for_each_lattice_distance<Dim>(l0, re_number_density,
                                 [&](Real) { constants.neighbor_count += 1; });
  // A particle on a flat free surface: neighbours only at or below its own height (the last
  // axis points up); by symmetry the asymmetry vector points straight up.
  Real upward = 0;
  for_each_lattice_point<Dim>(l0, re_number_density, [&](Real r, const std::array<int, Dim>& k) {
    if (k[Dim - 1] <= 0)
      upward += -Real(k[Dim - 1]) * l0 / r * kernel_weight(r, re_number_density);
  });
  constants.surface_asymmetry = upward / constants.n0_number_density;
  return constants;
}

template Real lattice_number_density<2>(Real, Real);
template Real lattice_number_density<3>(Real, Real);
template Real lattice_lambda<2>(Real, Real);
template Real lattice_lambda<3>(Real, Real);
template LatticeConstants lattice_constants<2>(Real, Real, Real);
template LatticeConstants lattice_constants<3>(Real, Real, Real);

}  // namespace mps
