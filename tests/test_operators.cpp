/// @brief The particle interaction models of the seed: kernel eq. (3), number density eq. (4),
/// gradient eq. (6), Laplacian eq. (7) and its parameter lambda, eq. (8).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "neighbors/cell_list.hpp"
#include "operators/kernel.hpp"
#include "operators/lattice_constants.hpp"
#include "simd/interaction_kernels.hpp"
#include "support/reference_operators.hpp"

namespace {

/// Independent lattice sums over every k != 0 of Z^Dim with |k| l0 < re: returns {sum w,
/// sum w r^2} (the discrete numerator and denominator of eq. (8), and n0 of eq. (4)).
template <int Dim>
std::array<double, 2> lattice_sums(double l0, double re) {
  const int m = static_cast<int>(std::floor(re / l0)) + 1;
  double weights = 0, weighted = 0;
  for (int a = -m; a <= m; ++a) {
    for (int b = -m; b <= m; ++b) {
      for (int c = (Dim == 3 ? -m : 0); c <= (Dim == 3 ? m : 0); ++c) {
        if (a == 0 && b == 0 && c == 0)
          continue;
        const double r = l0 * std::hypot(double(a), double(b), double(c));
        if (r >= re)
          continue;
        const double w = re / r - 1;  // eq. (3)
        weights += w;
        weighted += w * r * r;
      }
    }
  }
  return {weights, weighted};
}

/// A full block of lattice points x = origin + k l0, k in [-half, half]^Dim, so that points
/// deeper than re inside the block have the full support of the kernel.
template <int Dim>
struct LatticeBlock {
  std::array<std::vector<double>, Dim> x;
  std::vector<std::array<int, Dim>> index;
  int half = 0;

  LatticeBlock(double l0, const mps::Vec<Dim>& origin, int half_width) : half(half_width) {
    std::array<int, Dim> k;
    k.fill(-half);
    while (true) {
      for (int d = 0; d < Dim; ++d)
        x[d].push_back(origin[d] + k[d] * l0);
      index.push_back(k);
      int d = 0;
      for (; d < Dim; ++d) {
        if (++k[d] <= half)
          break;
        k[d] = -half;
      }
      if (d == Dim)
        break;
    }
  }
  std::size_t size() const { return x[0].size(); }
  mps::PositionColumns<Dim> columns() const {
    mps::PositionColumns<Dim> c;
    for (int d = 0; d < Dim; ++d)
      c[d] = x[d];
    return c;
  }
  /// Whether the point's kernel support (radius re) lies wholly inside the block.
  bool fully_supported(std::size_t i, double l0, double re) const {
    for (int d = 0; d < Dim; ++d) {
      if ((half - std::abs(index[i][d])) * l0 <= re)
        return false;
    }
    return true;
  }
  mps::CellGrid<Dim> grid(double cell_size) const {
    mps::Vec<Dim> lo, hi;
    for (int d = 0; d < Dim; ++d) {
      lo[d] = *std::min_element(x[d].begin(), x[d].end());
      hi[d] = *std::max_element(x[d].begin(), x[d].end());
    }
    return mps::CellGrid<Dim>::covering(lo, hi, cell_size);
  }
};

constexpr auto every = [](std::uint32_t) { return true; };

}  // namespace

TEST_CASE("kernel eq. (3): w(r) = re/r - 1 inside re, 0 outside", "[operators]") {
  const double re = 2.1;
  CHECK(mps::kernel_weight(1.0, re) == Approx(1.1).epsilon(1e-15));
  CHECK(mps::kernel_weight(0.5, 2.0) == 3.0);
  CHECK(mps::kernel_weight(std::sqrt(2.0), re) == Approx(2.1 / std::sqrt(2.0) - 1).epsilon(1e-15));
  CHECK(mps::kernel_weight(2.0, re) == Approx(0.05).epsilon(1e-13));
  CHECK(mps::kernel_weight(re, re) == 0.0);  // r = re: outside
  CHECK(mps::kernel_weight(3.0, re) == 0.0);
  CHECK(mps::kernel_weight(0.0, re) == 0.0);  // r = 0 excluded (j != i in eq. (4))
  // Positive and decreasing on (0, re), continuous at re.
  double previous = mps::kernel_weight(1e-3, re);
  for (double r = 2e-3; r < re; r += 1e-3) {
    const double w = mps::kernel_weight(r, re);
    REQUIRE(w > 0);
    REQUIRE(w < previous);
    previous = w;
  }
  CHECK(mps::kernel_weight(std::nextafter(re, 0.0), re) < 1e-15);
  // From squared distances, as the neighbour loops call it.
  for (double r : {0.3, 1.0, 1.7, 2.05, 2.2}) {
    CHECK(mps::kernel_weight_squared(r * r, re) == Approx(mps::kernel_weight(r, re)).margin(1e-15));
  }
}

TEST_CASE("n0 on a lattice, eq. (4): closed forms for re = 2.1 l0", "[operators]") {
  const double l0 = 0.02, re = 2.1 * l0;
  // 2D: 4 neighbours at l0, 4 at sqrt(2) l0, 4 at 2 l0 (sqrt(5) l0 > re).
  const double n0_2d = 4 * (2.1 - 1) + 4 * (2.1 / std::sqrt(2.0) - 1) + 4 * (2.1 / 2 - 1);
  CHECK(mps::lattice_number_density<2>(l0, re) == Approx(n0_2d).epsilon(1e-12));
  // 3D: 6 at l0, 12 at sqrt(2) l0, 8 at sqrt(3) l0, 6 at 2 l0.
  const double n0_3d = 6 * (2.1 - 1) + 12 * (2.1 / std::sqrt(2.0) - 1) +
                       8 * (2.1 / std::sqrt(3.0) - 1) + 6 * (2.1 / 2 - 1);
  CHECK(mps::lattice_number_density<3>(l0, re) == Approx(n0_3d).epsilon(1e-12));
}

TEMPLATE_TEST_CASE_SIG("n0 and lambda eq. (8) equal independent lattice sums", "[operators]",
                       ((int Dim), Dim), 2, 3) {
  for (const double l0 : {1.0, 0.0073, 0.146 / 20}) {
    for (const double ratio : {1.5, 2.1, 3.1, 4.0, 5.3}) {
      const double re = ratio * l0;
      INFO("l0 = " << l0 << ", re = " << ratio << " l0");
      const auto [weights, weighted] = lattice_sums<Dim>(l0, re);
      CHECK(mps::lattice_number_density<Dim>(l0, re) == Approx(weights).epsilon(1e-12));
      CHECK(mps::lattice_lambda<Dim>(l0, re) == Approx(weighted / weights).epsilon(1e-12));
      const mps::LatticeConstants c = mps::lattice_constants<Dim>(l0, 2.1 * l0, re);
      CHECK(c.n0_number_density == Approx(lattice_sums<Dim>(l0, 2.1 * l0)[0]).epsilon(1e-12));
      CHECK(c.n0_laplacian == Approx(weights).epsilon(1e-12));
      CHECK(c.lambda == Approx(weighted / weights).epsilon(1e-12));
    }
  }
}

TEMPLATE_TEST_CASE_SIG("lambda by lattice sums approaches the integral of eq. (8) as l0/re -> 0",
                       "[operators]", ((int Dim), Dim), 2, 3) {
  // Eq. (8) with w of eq. (3): in 2D  int_0^re (re/r - 1) r^2 2 pi r dr / int_0^re (re/r - 1)
  // 2 pi r dr = (re^4/12) / (re^2/2) = re^2/6; in 3D (re^5/20) / (re^3/6) = 3 re^2/10.
  // The lattice sums replace each integral by l0^-d times a sum over lattice points. The
  // difference is dominated by the missing origin cell, where w ~ re/r is singular: the
  // denominator loses about re l0^(d-1) int_cell dv/r, i.e. a relative 4 ln(1 + sqrt 2)/pi
  // (l0/re) = 1.12 (l0/re) in 2D and (3/(2 pi)) 2.38 (l0/re)^2 = 1.14 (l0/re)^2 in 3D (the
  // numerator, with w r^2 ~ re r, loses only O((l0/re)^(d+1))). So lambda_lattice exceeds the
  // integral by about 1.1 (l0/re)^(d-1); the bound below allows twice that.
  const double l0 = 1.0;
  const double continuous_factor = Dim == 2 ? 1.0 / 6.0 : 3.0 / 10.0;
  const std::vector<double> ratios =
      Dim == 2 ? std::vector<double>{10, 20, 40} : std::vector<double>{8, 16};
  double previous_error = 1e300;
  for (const double ratio : ratios) {
    const double re = ratio * l0;
    const double continuous = continuous_factor * re * re;
    const double relative_error = mps::lattice_lambda<Dim>(l0, re) / continuous - 1;
    const double bound = 2 * std::pow(l0 / re, Dim - 1);
    INFO("re = " << ratio << " l0: relative error " << relative_error << ", bound " << bound);
    CHECK(relative_error > 0);  // the missing singular origin cell makes the sums' lambda larger
    CHECK(relative_error < bound);
    CHECK(relative_error < previous_error);
    previous_error = relative_error;
  }
}

TEMPLATE_TEST_CASE_SIG("number density eq. (4) at a fully supported lattice point equals n0",
                       "[operators]", ((int Dim), Dim), 2, 3) {
  const double l0 = 0.01;
  mps::Vec<Dim> origin;
  for (int d = 0; d < Dim; ++d)
    origin[d] = 0.3 + 0.4 * d;
  for (const double ratio : {2.1, 3.1}) {
    const double re = ratio * l0;
    const LatticeBlock<Dim> block(l0, origin, static_cast<int>(std::ceil(ratio)) + 1);
    mps::CellList<Dim> cells;
    cells.build(block.columns(), block.grid(re));
    const double n0 = mps::lattice_number_density<Dim>(l0, re);
    std::size_t checked = 0;
    for (std::size_t i = 0; i < block.size(); ++i) {
      if (!block.fully_supported(i, l0, re))
        continue;
      CHECK(mps::number_density_at<Dim>(cells, block.columns(), i, re, every) ==
            Approx(n0).epsilon(1e-12));
      ++checked;
    }
    CHECK(checked > 0);
    // Excluding every neighbour leaves nothing.
    const std::size_t centre = block.size() / 2;
    CHECK(mps::number_density_at<Dim>(cells, block.columns(), centre, re,
                                      [](std::uint32_t) { return false; }) == 0.0);
  }
}

TEMPLATE_TEST_CASE_SIG("Laplacian eq. (7) is exact for quadratics on a full lattice", "[operators]",
                       ((int Dim), Dim), 2, 3) {
  // phi = x^2 + 3 y^2 (+ z^2): the analytic Laplacian is 2 (1 + 3 (+ 1)). With lambda from the
  // same lattice sums as n0 (eq. (8) discretised), eq. (7) reproduces it: the linear part of
  // phi_j - phi_i cancels by symmetry, and sum w x_d^2 = sum w r^2 / d.
  const double l0 = 0.01;
  mps::Vec<Dim> origin;
  for (int d = 0; d < Dim; ++d)
    origin[d] = 0.3 - 0.2 * d;
  const double coefficients[3] = {1.0, 3.0, 1.0};
  double expected = 0;
  for (int d = 0; d < Dim; ++d)
    expected += 2 * coefficients[d];
  for (const double ratio : {3.1, 4.0}) {
    const double re = ratio * l0;
    const LatticeBlock<Dim> block(l0, origin, static_cast<int>(std::ceil(ratio)) + 1);
    std::vector<double> phi(block.size());
    for (std::size_t i = 0; i < block.size(); ++i) {
      phi[i] = 0;
      for (int d = 0; d < Dim; ++d)
        phi[i] += coefficients[d] * block.x[d][i] * block.x[d][i];
    }
    mps::CellList<Dim> cells;
    cells.build(block.columns(), block.grid(re));
    const double lambda = mps::lattice_lambda<Dim>(l0, re);
    const double n0 = mps::lattice_number_density<Dim>(l0, re);
    std::size_t checked = 0;
    for (std::size_t i = 0; i < block.size(); ++i) {
      if (!block.fully_supported(i, l0, re))
        continue;
      INFO("re = " << ratio << " l0, particle " << i);
      const double laplacian =
          mps::laplacian_at<Dim>(cells, block.columns(), i, phi, re, lambda, n0, every);
      CHECK(laplacian == Approx(expected).epsilon(1e-10));
      ++checked;
    }
    CHECK(checked > 0);
    // A linear field has zero Laplacian there (to rounding of the field's magnitude).
    std::vector<double> linear(block.size());
    for (std::size_t i = 0; i < block.size(); ++i)
      linear[i] = 2.0 + 5.0 * block.x[0][i] - 1.5 * block.x[Dim - 1][i];
    const std::size_t centre = block.size() / 2;
    REQUIRE(block.fully_supported(centre, l0, re));
    // Bound: rounding of phi (~1e-15 * |phi| ~ 1e-14) over ~100 terms, times 2d/(lambda n0) ~ 1e3.
    CHECK(std::abs(mps::laplacian_at<Dim>(cells, block.columns(), centre, linear, re, lambda, n0,
                                          every)) < 1e-8);
  }
}

TEMPLATE_TEST_CASE_SIG("gradient eq. (6) with minimum subtraction is exact for linear fields",
                       "[operators]", ((int Dim), Dim), 2, 3) {
  // phi = c + a . x: on a symmetric neighbourhood (phi_j - phi_min) = a . (x_j - x_i) + const;
  // the constant cancels (sum of (x_j - x_i)/r^2 w vanishes) and sum w (r r^T)/r^2 = (n0/d) I,
  // so d/n0 times the sum is a.
  const double l0 = 0.01;
  const double re = 2.1 * l0;
  mps::Vec<Dim> origin, a;
  for (int d = 0; d < Dim; ++d) {
    origin[d] = 0.5 + 0.1 * d;
    a[d] = 1.5 - 1.75 * d;  // 1.5, -2, -5
  }
  const LatticeBlock<Dim> block(l0, origin, 4);
  std::vector<double> phi(block.size()), constant(block.size(), 4.25);
  for (std::size_t i = 0; i < block.size(); ++i) {
    phi[i] = 7.0;
    for (int d = 0; d < Dim; ++d)
      phi[i] += a[d] * block.x[d][i];
  }
  mps::CellList<Dim> cells;
  cells.build(block.columns(), block.grid(re));
  const double n0 = mps::lattice_number_density<Dim>(l0, re);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < block.size(); ++i) {
    if (!block.fully_supported(i, l0, re))
      continue;
    const mps::Vec<Dim> gradient =
        mps::gradient_at<Dim>(cells, block.columns(), i, phi, re, n0, every);
    for (int d = 0; d < Dim; ++d) {
      INFO("particle " << i << ", axis " << d);
      CHECK(gradient[d] == Approx(a[d]).epsilon(1e-10));
    }
    // A constant field has no gradient.
    const mps::Vec<Dim> zero =
        mps::gradient_at<Dim>(cells, block.columns(), i, constant, re, n0, every);
    for (int d = 0; d < Dim; ++d)
      CHECK(zero[d] == 0.0);
    ++checked;
  }
  CHECK(checked > 0);
}

// The pressure-gradient stage gathers eq. (6) and its minimum in one pass
// (simd::GradientLanes, here pair by pair): sum phi_j v_ij - phi_min sum v_ij. On a disordered
// cloud with a hydrostatic field far from zero (cancellation of two digits) it must give
// gradient_at's two-pass value.
TEMPLATE_TEST_CASE_SIG("gradient eq. (6) in one pass equals the two-pass form", "[operators]",
                       ((int Dim), Dim), 2, 3) {
  const double l0 = 0.01;
  const double re = 2.1 * l0;
  mps::Vec<Dim> origin{};
  LatticeBlock<Dim> block(l0, origin, 5);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> jitter(-0.2 * l0, 0.2 * l0);
  for (auto& column : block.x)
    for (auto& value : column)
      value += jitter(rng);
  std::vector<double> p(block.size());
  for (std::size_t i = 0; i < block.size(); ++i)  // rho g (H - y) and a ripple
    p[i] = 1000 * 9.81 * (1.0 - block.x[Dim - 1][i]) + 50 * std::sin(300 * block.x[0][i]);
  mps::CellList<Dim> cells;
  const auto columns = block.columns();
  cells.build(columns, block.grid(re));
  const double n0 = mps::lattice_number_density<Dim>(l0, re);
  double largest = 0;
  std::vector<mps::Vec<Dim>> two_pass(block.size()), one_pass(block.size());
  for (std::size_t i = 0; i < block.size(); ++i) {
    two_pass[i] = mps::gradient_at<Dim>(cells, columns, i, p, re, n0, every);
    mps::simd::GradientLanes<double, Dim, false> sums(p[i]);
    cells.for_each_neighbor(columns, i, re,
                            [&](std::uint32_t j, double r2, const mps::Vec<Dim>& delta) {
                              sums.add(p[j], r2, delta, re);
                            });
    one_pass[i] = sums.gradient(n0);
    for (int d = 0; d < Dim; ++d)
      largest = std::max(largest, std::abs(two_pass[i][d]));
  }
  REQUIRE(largest > 1000 * 9.81 * 0.5);  // about rho g, the hydrostatic gradient
  for (std::size_t i = 0; i < block.size(); ++i)
    for (int d = 0; d < Dim; ++d) {
      INFO("particle " << i << ", axis " << d);
      CHECK(std::abs(one_pass[i][d] - two_pass[i][d]) <= 1e-11 * largest);
    }
}

TEST_CASE("gradient eq. (6): minimum subtraction makes every pair repulsive", "[operators]") {
  // Three particles on a line with the pressure peaking at the middle one. gradient_at uses
  // phi_j - phi_min instead of the seed's phi_j - phi_i (Koshizuka & Oka 1996): at the left
  // particle phi_min = 1, so only the middle one contributes, (3 - 1)/1^2 w(1) along +x, and
  // -grad P pushes the left particle away from the middle one. At the middle particle
  // (phi_min = 1, both others at phi_min) nothing contributes.
  const double re = 2.1;
  const std::array<std::vector<double>, 2> x = {std::vector<double>{-1.0, 0.0, 1.0},
                                                std::vector<double>{0.0, 0.0, 0.0}};
  const mps::PositionColumns<2> columns = {x[0], x[1]};
  mps::CellList<2> cells;
  cells.build(columns, mps::CellGrid<2>::covering({-1.0, 0.0}, {1.0, 0.0}, re));
  const std::vector<double> p = {1.0, 3.0, 1.0};
  const double n0 = 1.0;
  const auto middle = mps::gradient_at<2>(cells, columns, 1, p, re, n0, every);
  CHECK(middle[0] == 0.0);
  CHECK(middle[1] == 0.0);
  const auto left = mps::gradient_at<2>(cells, columns, 0, p, re, n0, every);
  // d / n0 = 2; the right particle (distance 2 < re) has phi_j - phi_min = 0.
  CHECK(left[0] == Approx(2.0 * (3.0 - 1.0) / 1.0 * (re / 1.0 - 1)).epsilon(1e-14));
  CHECK(left[1] == 0.0);
  // Excluding the middle particle through the predicate leaves no gradient.
  const auto excluded =
      mps::gradient_at<2>(cells, columns, 0, p, re, n0, [](std::uint32_t j) { return j != 1; });
  CHECK(excluded[0] == 0.0);
}

TEST_CASE("gradient eq. (6) ignores a coincident particle, as w(0) = 0 does", "[operators]") {
  // The kernel eq. (3) gives w(0) = 0 (j != i in eq. (4)): a particle at exactly the same place
  // as particle i contributes nothing to n_i, to eq. (7) or to the pressure matrix. Eq. (6) has
  // the factor (phi_j - phi_min) / |r_ij|^2 w(|r_ij|), which must then be 0 as well (the
  // collision step skips r2 = 0 too), not 0/0 = NaN.
  const double re = 2.1;
  std::array<std::vector<double>, 2> x = {std::vector<double>{0.0, 1.0, -1.0, 0.0, 0.0},
                                          std::vector<double>{0.0, 0.0, 0.0, 1.0, -1.0}};
  x[0].push_back(0.0);  // particle 5 sits exactly on particle 0
  x[1].push_back(0.0);
  const mps::PositionColumns<2> columns = {x[0], x[1]};
  mps::CellList<2> cells;
  cells.build(columns, mps::CellGrid<2>::covering({-1.0, -1.0}, {1.0, 1.0}, re));
  const std::vector<double> p = {2.0, 3.0, 1.0, 5.0, 2.0, 2.0};  // phi_5 = phi_0 = phi_min + 1
  const double n0 = 1.0;
  const auto without =
      mps::gradient_at<2>(cells, columns, 0, p, re, n0, [](std::uint32_t j) { return j != 5; });
  const auto with = mps::gradient_at<2>(cells, columns, 0, p, re, n0, every);
  CHECK(std::isfinite(without[0]));
  CHECK(std::isfinite(with[0]));
  CHECK(std::isfinite(with[1]));
  CHECK(with[0] == Approx(without[0]));
  CHECK(with[1] == Approx(without[1]));
  // The other operators already treat it as absent.
  CHECK(mps::number_density_at<2>(cells, columns, 0, re, every) ==
        Approx(mps::number_density_at<2>(cells, columns, 0, re,
                                         [](std::uint32_t j) { return j != 5; })));
}

TEST_CASE("corrective matrix: blended in continuously across the eigenvalue threshold",
          "[operators]") {
  // A moment d/n0 M = diag(lambda, 1): the correction's share rises linearly from 0 at
  // lambda = E - 0.05 to 1 at E + 0.05, so the corrected gradient has no jump at E (a hard
  // switch made runs on 1 and 2 ranks part where a particle's eigenvalue crossed E).
  constexpr double n0 = 2.0;  // d/n0 = 1 in 2D
  const double threshold = 0.8;
  const auto corrected = [&](double lambda) {
    Eigen::Matrix<mps::Real, 2, 2> moment;
    moment << mps::Real(lambda), 0, 0, 1;
    return mps::corrective_matrix_from_moment<2>(moment, mps::Real(n0), mps::Real(threshold));
  };
  CHECK(corrected(0.70)(0, 0) == Approx(1.0));         // below the band: uncorrected
  CHECK(corrected(0.90)(0, 0) == Approx(1.0 / 0.90));  // above it: the whole inverse
  CHECK(corrected(0.80)(0, 0) == Approx(1.0 + 0.5 * (1.0 / 0.80 - 1.0)));
  for (const double lambda : {0.75, 0.8, 0.85}) {
    const double below = corrected(lambda - 1e-6)(0, 0), above = corrected(lambda + 1e-6)(0, 0);
    INFO("lambda " << lambda);
    CHECK(std::abs(above - below) < 1e-4);
  }
  // E = 0 keeps the whole correction wherever det >= 0.25.
  Eigen::Matrix<mps::Real, 2, 2> one_sided;
  one_sided << mps::Real(0.5), 0, 0, 1;
  CHECK(mps::corrective_matrix_from_moment<2>(one_sided, mps::Real(n0))(0, 0) == Approx(2.0));
}
