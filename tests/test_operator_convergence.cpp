/// @brief Convergence of the interaction models on a randomly perturbed lattice: gradient eq. (6)
/// of a linear field and Laplacian eq. (7) of a quadratic field, error against the spacing l0
/// and the perturbation size. MPS operators are zeroth-order consistent only on the regular
/// lattice (Souto-Iglesias et al. 2013): on a perturbed one the error does not fall with l0 but
/// grows with the perturbation (the Laplacian's even grows as l0 falls); the corrective matrix
/// (Randles & Libersky 1996) restores exact gradients of linear fields in the difference form.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "neighbors/cell_list.hpp"
#include "operators/lattice_constants.hpp"
#include "support/reference_operators.hpp"

namespace {

struct Errors {
  double gradient = 0;  ///< max |<grad phi> - G| / |G|, phi linear, eq. (6) with the minimum
  double difference_gradient = 0;  ///< the plain difference form (phi_j - phi_i)
  double corrected_gradient = 0;   ///< the difference form with the corrective matrix
  double laplacian = 0;            ///< max |<lap phi> - 4| / 4, phi = x^2 + y^2
};

/// A unit square of particles at spacing l0, each moved by a uniform random offset in
/// [-perturbation, perturbation] l0 per axis; errors at the particles at least re from the edge.
Errors perturbed_lattice_errors(double l0, double perturbation, unsigned seed) {
  const double re_gradient = 2.1 * l0, re_laplacian = 3.1 * l0;
  const auto constants = mps::lattice_constants<2>(l0, re_gradient, re_laplacian);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-perturbation * l0, perturbation * l0);
  const int cells = static_cast<int>(std::lround(1.0 / l0));
  std::vector<double> x, y;
  for (int a = 0; a < cells; ++a) {
    for (int b = 0; b < cells; ++b) {
      x.push_back((a + 0.5) * l0 + (perturbation > 0 ? offset(random) : 0.0));
      y.push_back((b + 0.5) * l0 + (perturbation > 0 ? offset(random) : 0.0));
    }
  }
  const mps::PositionColumns<2> positions{x, y};
  mps::CellList<2> cells_list;
  cells_list.build(positions, mps::CellGrid<2>::covering({0.0, 0.0}, {1.0, 1.0}, re_laplacian));
  std::vector<double> linear(x.size()), quadratic(x.size());
  const double gx = 2.0, gy = -3.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    linear[i] = gx * x[i] + gy * y[i] + 1.0;
    quadratic[i] = x[i] * x[i] + y[i] * y[i];
  }
  auto all = [](std::uint32_t) { return true; };
  Errors errors;
  const double g_norm = std::hypot(gx, gy);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double margin = re_laplacian + l0;
    if (x[i] < margin || x[i] > 1 - margin || y[i] < margin || y[i] > 1 - margin)
      continue;
    const auto g = mps::gradient_at<2>(cells_list, positions, i, linear, re_gradient,
                                       constants.n0_number_density, all);
    errors.gradient = std::max(errors.gradient, std::hypot(g[0] - gx, g[1] - gy) / g_norm);
    const auto plain = mps::gradient_at<2>(cells_list, positions, i, linear, re_gradient,
                                           constants.n0_number_density, all, false);
    errors.difference_gradient =
        std::max(errors.difference_gradient, std::hypot(plain[0] - gx, plain[1] - gy) / g_norm);
    const Eigen::Vector2d corrected =
        mps::corrective_matrix_at<2>(cells_list, positions, i, re_gradient,
                                     constants.n0_number_density, all) *
        Eigen::Vector2d(plain[0], plain[1]);
    errors.corrected_gradient = std::max(errors.corrected_gradient,
                                         std::hypot(corrected[0] - gx, corrected[1] - gy) / g_norm);
    const double lap = mps::laplacian_at<2>(cells_list, positions, i, quadratic, re_laplacian,
                                            constants.lambda, constants.n0_laplacian, all);
    errors.laplacian = std::max(errors.laplacian, std::abs(lap - 4.0) / 4.0);
  }
  return errors;
}

}  // namespace

TEST_CASE("operators on a perturbed lattice: error against l0 and perturbation size",
          "[unit][operators][convergence]") {
  const std::vector<double> spacings = {1.0 / 20, 1.0 / 40, 1.0 / 80};
  const std::vector<double> perturbations = {0.0, 0.05, 0.1, 0.2};
  std::vector<std::vector<Errors>> table;
  for (const double l0 : spacings) {
    table.emplace_back();
    for (const double eps : perturbations)
      table.back().push_back(perturbed_lattice_errors(l0, eps, 7));
  }
  for (std::size_t a = 0; a < spacings.size(); ++a) {
    for (std::size_t b = 0; b < perturbations.size(); ++b) {
      const auto& e = table[a][b];
      std::cout << "l0 = 1/" << std::lround(1 / spacings[a]) << ", perturbation "
                << perturbations[b] << " l0: gradient error (minimum form) " << e.gradient
                << ", difference form " << e.difference_gradient << ", corrected "
                << e.corrected_gradient << ", Laplacian error " << e.laplacian << "\n";
    }
  }
  for (std::size_t a = 0; a < spacings.size(); ++a) {
    INFO("l0 = " << spacings[a]);
    const auto& row = table[a];
    // Exact on the regular lattice (eq. (8) by lattice sums makes eq. (7) exact for quadratics).
    CHECK(row[0].gradient < 1e-10);
    CHECK(row[0].laplacian < 1e-10);
    // The error grows with the perturbation ...
    for (std::size_t b = 1; b + 1 < perturbations.size(); ++b) {
      CHECK(row[b].gradient < row[b + 1].gradient);
      CHECK(row[b].difference_gradient < row[b + 1].difference_gradient);
      CHECK(row[b].laplacian < row[b + 1].laplacian);
    }
    // ... and the corrective matrix makes the difference form exact for linear fields at every
    // perturbation (the minimum form keeps its offset term: see support/reference_operators.hpp).
    for (const auto& e : row)
      CHECK(e.corrected_gradient < 1e-10);
  }
  // Zeroth-order consistency: refining l0 at a fixed relative perturbation does not reduce the
  // error (it stays above half the coarsest value), unlike a consistent scheme.
  for (std::size_t b = 1; b < perturbations.size(); ++b) {
    CHECK(table.back()[b].gradient > 0.5 * table.front()[b].gradient);
    CHECK(table.back()[b].difference_gradient > 0.5 * table.front()[b].difference_gradient);
    CHECK(table.back()[b].laplacian > 0.5 * table.front()[b].laplacian);
  }
}
