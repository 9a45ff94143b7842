/// @brief The batch-width kernels of simd/interaction_kernels.hpp: width 1 gives exactly the sums
/// of the plain operators (same terms, same order), the native width the same to rounding.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "neighbors/cell_list.hpp"
#include "neighbors/neighbor_list.hpp"
#include "operators/kernel.hpp"
#include "operators/laplacian_weight.hpp"
#include "simd/interaction_kernels.hpp"
#include "support/reference_operators.hpp"

namespace {

constexpr std::size_t native = mps::simd::native_width<double>;

/// A jittered lattice of side^Dim points of spacing l0 with its cell list and neighbour lists
/// within `radius` (a disordered neighbourhood, as after some steps of a flow).
template <int Dim>
struct Cloud {
  std::array<std::vector<double>, Dim> x;
  std::array<std::vector<double>, Dim> u;
  mps::CellList<Dim> cells;
  mps::NeighborList<Dim> neighbors;

  Cloud(int side, double l0, double radius) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> jitter(-0.2 * l0, 0.2 * l0);
    std::uniform_real_distribution<double> speed(-1.0, 1.0);
    std::array<int, Dim> k{};
    while (true) {
      for (int d = 0; d < Dim; ++d) {
        x[d].push_back(k[d] * l0 + jitter(random));
        u[d].push_back(speed(random));
      }
      int d = 0;
      for (; d < Dim; ++d) {
        if (++k[d] < side)
          break;
        k[d] = 0;
      }
      if (d == Dim)
        break;
    }
    mps::Vec<Dim> lo, hi;
    lo.fill(-l0);
    hi.fill(side * l0);
    cells.build(columns(x), mps::CellGrid<Dim>::covering(lo, hi, radius));
    neighbors.build(cells, columns(x), radius, [](std::size_t) { return true; });
  }
  static mps::PositionColumns<Dim> columns(const std::array<std::vector<double>, Dim>& v) {
    mps::PositionColumns<Dim> c;
    for (int d = 0; d < Dim; ++d)
      c[d] = v[d];
    return c;
  }
  std::size_t size() const { return x[0].size(); }
};

/// |a - b| within a few roundings of the sum of the magnitudes of its terms.
bool within_rounding(double a, double b, double magnitude, std::size_t terms) {
  return std::abs(a - b) <= 4 * double(terms + 1) * 1.2e-16 * magnitude;
}

/// A pressure field of n values drawn uniformly from [0, 1000) Pa.
std::vector<double> random_pressure(std::size_t n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> value(0.0, 1000.0);
  std::vector<double> pressure(n);
  for (auto& p : pressure)
    p = value(random);
  return pressure;
}

template <int Dim>
void check_number_density(int side) {
  const double l0 = 1.0, re = 2.1 * l0;
  const Cloud<Dim> cloud(side, l0, 3.3 * l0);
  const auto x = Cloud<Dim>::columns(cloud.x);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto row = cloud.neighbors.neighbors(i);
    const double reference =
        mps::number_density_at<Dim>(cloud.neighbors, x, i, re, [](std::uint32_t) { return true; });
    const double scalar = mps::simd::number_density_row<1, Dim>(x, i, row, re);
    const double batched = mps::simd::number_density_row<native, Dim>(x, i, row, re);
    REQUIRE(scalar == reference);  // width 1 is the plain loop, bit for bit
    REQUIRE(within_rounding(batched, reference, reference, row.size()));
  }
}

template <int Dim>
void check_vector_laplacian(int side) {
  const double l0 = 1.0, re = 3.1 * l0, lambda = 1.7, n0 = 20.0;
  const Cloud<Dim> cloud(side, l0, 3.3 * l0);
  const auto x = Cloud<Dim>::columns(cloud.x);
  const auto u = Cloud<Dim>::columns(cloud.u);
  const double factor = double(2 * Dim) / (lambda * n0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto row = cloud.neighbors.neighbors(i);
    const auto scalar = mps::simd::vector_laplacian_sum_row<1, Dim>(x, u, i, row, re);
    const auto batched = mps::simd::vector_laplacian_sum_row<native, Dim>(x, u, i, row, re);
    for (int d = 0; d < Dim; ++d) {
      const double reference = mps::laplacian_at<Dim>(cloud.neighbors, x, i, u[d], re, lambda, n0,
                                                      [](std::uint32_t) { return true; });
      REQUIRE(factor * scalar[d] == reference);
      // Each term is at most 2 max|u| w(r) with w(r) < re / l0 on this cloud.
      double magnitude = 0;
      cloud.neighbors.for_each_neighbor(x, i, re, [&](std::uint32_t, double r2, const auto&) {
        magnitude += 2 * mps::kernel_weight_squared(r2, re);
      });
      REQUIRE(within_rounding(batched[d], scalar[d], magnitude, row.size()));
    }
  }
}

template <int Dim>
void check_gradient_sums(int side) {
  const double l0 = 1.0, re = 2.1 * l0;
  const Cloud<Dim> cloud(side, l0, 3.3 * l0);
  const auto x = Cloud<Dim>::columns(cloud.x);
  const std::vector<double> pressure = random_pressure(cloud.size(), 5);
  // Every fifth particle does not count (as dummies without a pressure).
  const auto counts = [](std::uint32_t j) { return j % 5 != 0; };
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto row = cloud.neighbors.neighbors(i);
    // The plain loop of the correction stage: the pairs one by one, and add_to_moment.
    mps::simd::GradientLanes<double, Dim, false> reference(pressure[i]);
    Eigen::Matrix<double, Dim, Dim> moment = Eigen::Matrix<double, Dim, Dim>::Zero();
    double magnitude = 0, moment_magnitude = 0;
    std::size_t pairs = 0;
    cloud.neighbors.for_each_neighbor(x, i, re, [&](std::uint32_t j, double r2, const auto& delta) {
      if (!counts(j))
        return;
      reference.add(pressure[j], r2, delta, re);
      mps::add_to_moment<Dim>(moment, r2, delta, re);
      const double scale = mps::kernel_weight_squared(r2, re) / std::sqrt(r2);
      magnitude += scale * (pressure[j] + 1);
      moment_magnitude += scale * std::sqrt(r2);
      ++pairs;
    });
    const double n0 = 1.0;
    const auto expected = reference.gradient(n0);
    const auto scalar =
        mps::simd::gradient_sums_row<1, Dim, true>(x, pressure.data(), i, row, re, counts);
    const auto batched =
        mps::simd::gradient_sums_row<native, Dim, true>(x, pressure.data(), i, row, re, counts);
    const auto batched_plain =
        mps::simd::gradient_sums_row<native, Dim, false>(x, pressure.data(), i, row, re, counts);
    REQUIRE(scalar.lowest == batched.lowest);  // a minimum has no rounding
    for (int d = 0; d < Dim; ++d) {
      REQUIRE(scalar.gradient(n0)[d] == expected[d]);  // width 1 is the plain loop, bit for bit
      REQUIRE(within_rounding(batched.weighted[d], scalar.weighted[d], magnitude, pairs));
      REQUIRE(within_rounding(batched.plain[d], scalar.plain[d], magnitude, pairs));
      REQUIRE(batched_plain.weighted[d] == batched.weighted[d]);
      for (int e = 0; e < Dim; ++e) {
        REQUIRE(scalar.moment[d * Dim + e] == moment(d, e));
        REQUIRE(
            within_rounding(batched.moment[d * Dim + e], moment(d, e), moment_magnitude, pairs));
      }
    }
  }
}

template <int Dim>
void check_velocity_divergence(int side) {
  const double l0 = 1.0, re = 2.1 * l0;
  const Cloud<Dim> cloud(side, l0, 3.3 * l0);
  const auto x = Cloud<Dim>::columns(cloud.x);
  const auto u = Cloud<Dim>::columns(cloud.u);
  const auto counts = [](std::uint32_t j) { return j % 7 != 0; };
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto row = cloud.neighbors.neighbors(i);
    // The plain loop of the mixed source term (the form scheme/pressure_solve.cpp once had).
    double reference = 0, magnitude = 0;
    std::size_t pairs = 0;
    cloud.neighbors.for_each_neighbor(x, i, re, [&](std::uint32_t j, double r2, const auto& delta) {
      if (!counts(j))
        return;
      double projection = 0;
      for (int d = 0; d < Dim; ++d)
        projection += (u[d][j] - u[d][i]) * delta[d];
      reference += projection / r2 * mps::kernel_weight_squared(r2, re);
      magnitude += 2 * Dim * mps::kernel_weight_squared(r2, re) / std::sqrt(r2);  // |u| <= 1
      ++pairs;
    });
    const double scalar = mps::simd::velocity_divergence_sum_row<1, Dim>(x, u, i, row, re, counts);
    const double batched =
        mps::simd::velocity_divergence_sum_row<native, Dim>(x, u, i, row, re, counts);
    REQUIRE(scalar == reference);  // width 1 is the plain loop, bit for bit
    REQUIRE(within_rounding(batched, reference, magnitude, pairs));
  }
}

/// The number density and the divergence from one scan of each row (the engine's
/// compute_number_density with the mixed source term) against their own kernels: every sum bit
/// for bit where the widths match, the number density of packed lanes to rounding. Rows of 3.3
/// l0 in 3D hold about 150 candidates, so the packs of pair_pack (64) are crossed.
template <int Dim>
void check_number_density_and_divergence(int side) {
  const double l0 = 1.0, re = 2.1 * l0;
  const Cloud<Dim> cloud(side, l0, 3.3 * l0);
  const auto x = Cloud<Dim>::columns(cloud.x);
  const auto u = Cloud<Dim>::columns(cloud.u);
  const auto in_divergence = [](std::uint32_t j) { return j % 7 != 0; };  // the dummies
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto row = cloud.neighbors.neighbors(i);
    const double density = mps::simd::number_density_row<1, Dim>(x, i, row, re);
    const double divergence_1 =
        mps::simd::velocity_divergence_sum_row<1, Dim>(x, u, i, row, re, in_divergence);
    const double divergence_native =
        mps::simd::velocity_divergence_sum_row<native, Dim>(x, u, i, row, re, in_divergence);
    const auto scalar = mps::simd::number_density_and_divergence_row<1, 1, Dim, true>(
        x, u, i, row, re, in_divergence);
    const auto engine_2d = mps::simd::number_density_and_divergence_row<1, native, Dim, true>(
        x, u, i, row, re, in_divergence);
    const auto wide = mps::simd::number_density_and_divergence_row<native, native, Dim, true>(
        x, u, i, row, re, in_divergence);
    REQUIRE(scalar.number_density == density);
    REQUIRE(scalar.divergence_sum == divergence_1);
    REQUIRE(engine_2d.number_density == density);
    REQUIRE(engine_2d.divergence_sum == divergence_native);
    REQUIRE(wide.divergence_sum == divergence_native);
    REQUIRE(within_rounding(wide.number_density, density, density, row.size()));
  }
}

/// Bits of two gradient sums.
template <int Dim, bool WithMoment>
bool same_bits(const mps::simd::GradientLanes<double, Dim, WithMoment>& a,
               const mps::simd::GradientLanes<double, Dim, WithMoment>& b) {
  bool same = a.lowest == b.lowest;
  for (int d = 0; d < Dim; ++d)
    same = same && a.weighted[d] == b.weighted[d] && a.plain[d] == b.plain[d];
  for (std::size_t e = 0; e < std::size_t(Dim * Dim); ++e)
    same = same && a.moment[e] == b.moment[e];
  return same;
}

/// The pairs within re that the number-density pass records, and the gradient sums over them
/// (gradient_sums_listed) against the whole-row scan (gradient_sums_row): the same bits at
/// width 1 and at the native width, with and without the moment, with a filter that drops some
/// of the listed pairs; a room too small for a row's pairs reports listing_overflow.
template <int Dim>
void check_listed_gradient(int side) {
  const double l0 = 1.0, re = 2.1 * l0;
  const Cloud<Dim> cloud(side, l0, 3.3 * l0);
  const auto x = Cloud<Dim>::columns(cloud.x);
  const auto u = Cloud<Dim>::columns(cloud.u);
  const std::vector<double> pressure = random_pressure(cloud.size(), 9);
  const auto counts = [](std::uint32_t j) { return j % 5 != 0; };
  const auto every = [](std::uint32_t) { return true; };
  std::vector<std::uint16_t> room(128);
  std::size_t crossing_packs = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto row = cloud.neighbors.neighbors(i);
    const auto sums = mps::simd::number_density_and_divergence_row<1, native, Dim, false>(
        x, u, i, row, re, every, std::span<std::uint16_t>(room));
    REQUIRE(sums.listed != mps::simd::listing_overflow);
    const std::span<const std::uint16_t> listed(room.data(), sums.listed);
    std::size_t within = 0;
    for (std::size_t k = 0; k < row.size(); ++k) {
      double r2 = 0;
      for (int d = 0; d < Dim; ++d)
        r2 += (x[d][row[k]] - x[d][i]) * (x[d][row[k]] - x[d][i]);
      within += r2 > 0 && r2 < re * re;
    }
    REQUIRE(sums.listed == within);
    crossing_packs += row.size() > mps::simd::pair_pack;
    const auto* phi = pressure.data();
    REQUIRE(same_bits<Dim, true>(
        mps::simd::gradient_sums_listed<1, Dim, true>(x, phi, i, row, listed, re, counts),
        mps::simd::gradient_sums_row<1, Dim, true>(x, phi, i, row, re, counts)));
    REQUIRE(same_bits<Dim, true>(
        mps::simd::gradient_sums_listed<native, Dim, true>(x, phi, i, row, listed, re, counts),
        mps::simd::gradient_sums_row<native, Dim, true>(x, phi, i, row, re, counts)));
    REQUIRE(same_bits<Dim, false>(
        mps::simd::gradient_sums_listed<native, Dim, false>(x, phi, i, row, listed, re, every),
        mps::simd::gradient_sums_row<native, Dim, false>(x, phi, i, row, re, every)));
    // Less room than pairs: nothing usable is reported.
    if (within > 0) {
      const auto cramped = mps::simd::number_density_and_divergence_row<1, native, Dim, false>(
          x, u, i, row, re, every, std::span<std::uint16_t>(room.data(), within - 1));
      REQUIRE(cramped.listed == mps::simd::listing_overflow);
      REQUIRE(cramped.number_density == sums.number_density);
    }
  }
  if (Dim == 3)
    CHECK(crossing_packs > 0);
}

}  // namespace

TEST_CASE("the gradient over the pairs the number-density pass lists has the row scan's bits",
          "[simd]") {
  check_listed_gradient<2>(14);
  check_listed_gradient<3>(7);
}

TEST_CASE("Number density and velocity divergence in one pass have each kernel's sums", "[simd]") {
  check_number_density_and_divergence<2>(14);
  check_number_density_and_divergence<3>(7);
}

TEST_CASE("SIMD number density equals the scalar operator", "[simd]") {
  check_number_density<2>(14);
  check_number_density<3>(7);
}

TEST_CASE("SIMD pressure gradient sums equal the correction stage's plain loop", "[simd]") {
  // Eq. (6) with P_min subtracted and the corrective matrix's moment, over the pairs within
  // 2.1 l0 that count, from rows of 3.3 l0 (three quarters of the 3D entries are outside re).
  check_gradient_sums<2>(14);
  check_gradient_sums<3>(7);
}

TEST_CASE("SIMD velocity divergence equals the mixed source term's plain loop", "[simd]") {
  check_velocity_divergence<2>(14);
  check_velocity_divergence<3>(7);
}

TEST_CASE("SIMD vector Laplacian equals the scalar operator per component", "[simd]") {
  check_vector_laplacian<2>(14);
  check_vector_laplacian<3>(7);
}

TEST_CASE("SIMD row sum equals the scalar row sum for every row length", "[simd]") {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  const std::size_t size = 200;
  std::vector<double> x(size);
  for (auto& v : x)
    v = value(random);
  std::uniform_int_distribution<std::uint32_t> column(0, size - 1);
  for (std::size_t count = 0; count <= 40; ++count) {
    std::vector<double> weights(count);
    std::vector<float> weights_float(count);
    std::vector<std::uint32_t> columns(count);
    double magnitude = 0, reference = 0;
    for (std::size_t k = 0; k < count; ++k) {
      weights[k] = value(random);
      weights_float[k] = static_cast<float>(weights[k]);
      columns[k] = column(random);
      magnitude += std::abs(weights[k] * x[columns[k]]);
      reference += weights[k] * x[columns[k]];
    }
    const double scalar = mps::simd::row_dot<1>(weights.data(), columns.data(), count, x.data());
    const double batched =
        mps::simd::row_dot<native>(weights.data(), columns.data(), count, x.data());
    REQUIRE(scalar == reference);
    REQUIRE(within_rounding(batched, reference, magnitude, count));
    // Float weights: the products of the rounded weights, summed in double.
    double rounded = 0;
    for (std::size_t k = 0; k < count; ++k)
      rounded += double(weights_float[k]) * x[columns[k]];
    const double batched_float =
        mps::simd::row_dot<native>(weights_float.data(), columns.data(), count, x.data());
    REQUIRE(within_rounding(batched_float, rounded, magnitude, count));
  }
}

TEST_CASE("Laplacian pair weights on batches have the bits of the scalar weight", "[simd]") {
  // The gather of the pressure operator computes a row's weights W at a time
  // (LaplacianPairWeight::on_lanes); each lane must be operator()'s value, bit for bit, for both
  // models, inside re, at r = 0, at and beyond re, and for NaN.
  using Batch = mps::simd::Batch<double, native>;
  const double re = 3.1;
  std::mt19937 random(11);
  std::uniform_real_distribution<double> distance(0.0, 1.2 * re);
  std::vector<double> r2 = {0.0, re * re, std::nextafter(re, 0.0) * std::nextafter(re, 0.0),
                            std::nextafter(re * re, 100.0),
                            // sqrt = re exactly though r2 < re^2: the lanes must compare r, not r2
                            std::nextafter(re * re, 0.0), std::nan("")};
  while (r2.size() % native != 0 || r2.size() < 400) {
    const double r = distance(random);
    r2.push_back(r * r);
  }
  for (const auto model : {mps::LaplacianModel::standard, mps::LaplacianModel::higher_order}) {
    const mps::LaplacianPairWeight weight(model, 2, re, 1.3, 6.5);
    for (std::size_t k = 0; k < r2.size(); k += native) {
      alignas(64) double lanes[native];
      if constexpr (native == 1)
        lanes[0] = weight.on_lanes(r2[k]);
      else
        weight.on_lanes(Batch::load_unaligned(r2.data() + k)).store_aligned(lanes);
      for (std::size_t l = 0; l < native; ++l) {
        INFO("r2 = " << r2[k + l]);
        const double expected = weight(r2[k + l]);
        REQUIRE(std::memcmp(&lanes[l], &expected, sizeof(double)) == 0);
      }
    }
  }
}
