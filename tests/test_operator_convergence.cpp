/// @brief Convergence of the interaction models on a randomly perturbed lattice, in 2D and 3D and
/// at each Laplacian radius a scene may choose (2.1, 2.4, 2.7, 3.1 l0): gradient eq. (6) of a
/// linear field and Laplacian eq. (7) of a quadratic field, error against the spacing l0 and the
/// perturbation size. MPS operators are zeroth-order consistent only on the regular lattice
/// (Souto-Iglesias et al. 2013): on a perturbed one the error does not fall with l0 but grows with
/// the perturbation (the Laplacian's even grows as l0 falls); the corrective matrix (Randles &
/// Libersky 1996) restores exact gradients of linear fields in the difference form. A shorter
/// Laplacian radius sums fewer neighbours, so its error on a perturbed lattice is larger: the
/// table printed here is the operator part of the radius study (docs/performance.md, "Laplacian
/// radius").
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
  double laplacian = 0;            ///< max |<lap phi> - 2 Dim| / (2 Dim), phi = |x|^2
};

/// A unit square (cube) of particles at spacing l0, each moved by a uniform random offset in
/// [-perturbation, perturbation] l0 per axis; errors at the particles at least re + l0 from the
/// edge. The gradient radius is 2.1 l0, the Laplacian's re_laplacian l0.
template <int Dim>
Errors perturbed_lattice_errors(double l0, double perturbation, double re_laplacian_l0,
                                unsigned seed) {
  using Vector = Eigen::Matrix<double, Dim, 1>;
  const double re_gradient = 2.1 * l0, re_laplacian = re_laplacian_l0 * l0;
  const auto constants = mps::lattice_constants<Dim>(l0, re_gradient, re_laplacian);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-perturbation * l0, perturbation * l0);
  const int cells = static_cast<int>(std::lround(1.0 / l0));
  std::array<std::vector<double>, Dim> coordinates;
  std::array<int, Dim> index{};
  const long total = static_cast<long>(std::pow(cells, Dim));
  for (long n = 0; n < total; ++n) {
    long rest = n;
    for (int d = 0; d < Dim; ++d) {
      index[d] = static_cast<int>(rest % cells);
      rest /= cells;
    }
    for (int d = 0; d < Dim; ++d)
      coordinates[d].push_back((index[d] + 0.5) * l0 + (perturbation > 0 ? offset(random) : 0.0));
  }
  mps::PositionColumns<Dim> positions;
  for (int d = 0; d < Dim; ++d)
    positions[d] = coordinates[d];
  mps::Vec<Dim> lo{}, hi{};
  hi.fill(1.0);
  mps::CellList<Dim> cells_list;
  cells_list.build(positions, mps::CellGrid<Dim>::covering(lo, hi, re_laplacian));
  const std::size_t count = coordinates[0].size();
  Vector slope;
  for (int d = 0; d < Dim; ++d)
    slope[d] = std::array{2.0, -3.0, 1.5}[d];
  std::vector<double> linear(count), quadratic(count);
  for (std::size_t i = 0; i < count; ++i) {
    linear[i] = 1.0;
    quadratic[i] = 0.0;
    for (int d = 0; d < Dim; ++d) {
      linear[i] += slope[d] * coordinates[d][i];
      quadratic[i] += coordinates[d][i] * coordinates[d][i];
    }
  }
  auto all = [](std::uint32_t) { return true; };
  auto as_vector = [](const mps::Vec<Dim>& v) {
    Vector out;
    for (int d = 0; d < Dim; ++d)
      out[d] = v[d];
    return out;
  };
  Errors errors;
  const double margin = re_laplacian + l0;
  const double exact_laplacian = 2.0 * Dim;
  for (std::size_t i = 0; i < count; ++i) {
    bool interior = true;
    for (int d = 0; d < Dim; ++d)
      interior = interior && coordinates[d][i] >= margin && coordinates[d][i] <= 1 - margin;
    if (!interior)
      continue;
    const Vector g = as_vector(mps::gradient_at<Dim>(cells_list, positions, i, linear, re_gradient,
                                                     constants.n0_number_density, all));
    errors.gradient = std::max(errors.gradient, (g - slope).norm() / slope.norm());
    const Vector plain = as_vector(mps::gradient_at<Dim>(
        cells_list, positions, i, linear, re_gradient, constants.n0_number_density, all, false));
    errors.difference_gradient =
        std::max(errors.difference_gradient, (plain - slope).norm() / slope.norm());
    const Vector corrected = mps::corrective_matrix_at<Dim>(cells_list, positions, i, re_gradient,
                                                            constants.n0_number_density, all) *
                             plain;
    errors.corrected_gradient =
        std::max(errors.corrected_gradient, (corrected - slope).norm() / slope.norm());
    const double lap = mps::laplacian_at<Dim>(cells_list, positions, i, quadratic, re_laplacian,
                                              constants.lambda, constants.n0_laplacian, all);
    errors.laplacian =
        std::max(errors.laplacian, std::abs(lap - exact_laplacian) / exact_laplacian);
  }
  return errors;
}

constexpr std::array laplacian_radii{2.1, 2.4, 2.7, 3.1};
const std::vector<double> perturbations = {0.0, 0.05, 0.1, 0.2};

/// errors[radius][spacing][perturbation] for one dimension.
template <int Dim>
std::vector<std::vector<std::vector<Errors>>> error_table(const std::vector<double>& spacings) {
  std::vector<std::vector<std::vector<Errors>>> table;
  for (const double radius : laplacian_radii) {
    auto& by_spacing = table.emplace_back();
    for (const double l0 : spacings) {
      auto& row = by_spacing.emplace_back();
      for (const double eps : perturbations)
        row.push_back(perturbed_lattice_errors<Dim>(l0, eps, radius, 7));
      for (std::size_t b = 0; b < perturbations.size(); ++b) {
        const auto& e = row[b];
        std::cout << Dim << "D, re_laplacian " << radius << " l0, l0 = 1/" << std::lround(1 / l0)
                  << ", perturbation " << perturbations[b] << " l0: gradient error (minimum form) "
                  << e.gradient << ", difference form " << e.difference_gradient << ", corrected "
                  << e.corrected_gradient << ", Laplacian error " << e.laplacian << "\n";
      }
    }
  }
  return table;
}

template <int Dim>
void check_convergence(const std::vector<double>& spacings) {
  const auto table = error_table<Dim>(spacings);
  for (std::size_t r = 0; r < laplacian_radii.size(); ++r) {
    for (std::size_t a = 0; a < spacings.size(); ++a) {
      INFO(Dim << "D, re_laplacian " << laplacian_radii[r] << " l0, l0 = " << spacings[a]);
      const auto& row = table[r][a];
      // Exact on the regular lattice (eq. (8) by lattice sums makes eq. (7) exact for quadratics).
      CHECK(row[0].gradient < 1e-10);
      CHECK(row[0].laplacian < 1e-10);
      // The error grows with the perturbation ...
      for (std::size_t b = 1; b + 1 < perturbations.size(); ++b) {
        CHECK(row[b].gradient < row[b + 1].gradient);
        CHECK(row[b].difference_gradient < row[b + 1].difference_gradient);
        CHECK(row[b].laplacian < row[b + 1].laplacian);
      }
      // ... and the corrective matrix makes the difference form exact for linear fields at
      // every perturbation (the minimum form keeps its offset term: see
      // support/reference_operators.hpp).
      for (const auto& e : row)
        CHECK(e.corrected_gradient < 1e-10);
    }
    // Zeroth-order consistency: refining l0 at a fixed relative perturbation does not reduce
    // the error (it stays above half the coarsest value), unlike a consistent scheme.
    for (std::size_t b = 1; b < perturbations.size(); ++b) {
      INFO(Dim << "D, re_laplacian " << laplacian_radii[r] << " l0, perturbation "
               << perturbations[b]);
      CHECK(table[r].back()[b].gradient > 0.5 * table[r].front()[b].gradient);
      CHECK(table[r].back()[b].difference_gradient > 0.5 * table[r].front()[b].difference_gradient);
      CHECK(table[r].back()[b].laplacian > 0.5 * table[r].front()[b].laplacian);
    }
  }
  // The radius's price: on a perturbed lattice the longest radius's Laplacian is more accurate
  // than the shortest's at every spacing and perturbation (the radii between need not order).
  for (std::size_t a = 0; a < spacings.size(); ++a) {
    for (std::size_t b = 1; b < perturbations.size(); ++b) {
      INFO(Dim << "D, l0 = " << spacings[a] << ", perturbation " << perturbations[b]);
      CHECK(table.back()[a][b].laplacian < table.front()[a][b].laplacian);
    }
  }
}

}  // namespace

TEST_CASE("operators on a perturbed lattice: error against l0, perturbation and radius, 2D",
          "[unit][operators][convergence]") {
  check_convergence<2>({1.0 / 20, 1.0 / 40, 1.0 / 80});
}

TEST_CASE("operators on a perturbed lattice: error against l0, perturbation and radius, 3D",
          "[unit][operators][convergence]") {
  check_convergence<3>({1.0 / 16, 1.0 / 24, 1.0 / 32});
}
