/// @brief CellList against brute force: the neighbour search behind eqs. (4), (6), (7) must find
/// exactly the pairs with |r_j - r_i| < radius, for random and lattice point sets, points on
/// cell borders, at the domain edge and outside the grid (clamped into the border cells).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "neighbors/cell_list.hpp"
#include "neighbors/morton.hpp"
#include "neighbors/neighbor_list.hpp"
#include "storage/particle_store.hpp"

namespace {

template <int Dim>
using Points = std::array<std::vector<mps::Real>, Dim>;

template <int Dim>
mps::PositionColumns<Dim> columns_of(const Points<Dim>& points) {
  mps::PositionColumns<Dim> x;
  for (int d = 0; d < Dim; ++d)
    x[d] = points[d];
  return x;
}

template <int Dim>
void push(Points<Dim>& points, const mps::Vec<Dim>& p) {
  for (int d = 0; d < Dim; ++d)
    points[d].push_back(p[d]);
}

/// Squared distance exactly as the neighbour loop computes it (delta = x_j - x_i, summed over
/// the axes in order), so that pairs at |r| == radius are classified the same way.
template <int Dim>
mps::Real squared_distance(const mps::PositionColumns<Dim>& x, std::size_t i, std::size_t j) {
  mps::Real r2 = 0;
  for (int d = 0; d < Dim; ++d) {
    const mps::Real delta = x[d][j] - x[d][i];
    r2 += delta * delta;
  }
  return r2;
}

/// O(N^2) neighbour sets: every j != i at a distance 0 < r < radius (a particle at exactly the
/// same place is no neighbour, by the contract of for_each_neighbor).
template <int Dim>
std::vector<std::vector<std::uint32_t>> brute_force(const mps::PositionColumns<Dim>& x,
                                                    mps::Real radius) {
  const std::size_t n = x[0].size();
  std::vector<std::vector<std::uint32_t>> neighbours(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const mps::Real r2 = squared_distance<Dim>(x, i, j);
      if (j != i && r2 > 0 && r2 < radius * radius) {
        neighbours[i].push_back(static_cast<std::uint32_t>(j));
      }
    }
  }
  return neighbours;
}

/// Neighbour sets from the cell list (sorted), checking the reported r2 and delta on the way
/// and that no neighbour is reported twice.
template <int Dim>
std::vector<std::vector<std::uint32_t>> from_cell_list(const mps::CellList<Dim>& cells,
                                                       const mps::PositionColumns<Dim>& x,
                                                       mps::Real radius, std::size_t& bad_reports) {
  const std::size_t n = x[0].size();
  std::vector<std::vector<std::uint32_t>> neighbours(n);
  for (std::size_t i = 0; i < n; ++i) {
    cells.for_each_neighbor(x, i, radius,
                            [&](std::uint32_t j, mps::Real r2, const mps::Vec<Dim>& delta) {
                              neighbours[i].push_back(j);
                              bool ok = j != i && r2 == squared_distance<Dim>(x, i, j);
                              for (int d = 0; d < Dim; ++d)
                                ok = ok && delta[d] == x[d][j] - x[d][i];
                              if (!ok)
                                ++bad_reports;
                            });
    std::sort(neighbours[i].begin(), neighbours[i].end());
    if (std::adjacent_find(neighbours[i].begin(), neighbours[i].end()) != neighbours[i].end())
      ++bad_reports;
  }
  return neighbours;
}

template <int Dim>
void check_order_is_permutation(const mps::CellList<Dim>& cells, std::size_t n) {
  const auto order = cells.order();
  REQUIRE(order.size() == n);
  REQUIRE(cells.size() == n);
  std::vector<std::uint32_t> sorted(order.begin(), order.end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < n; ++k)
    REQUIRE(sorted[k] == k);
}

/// Particles along order() are grouped by cell with the cells in Morton order, ties (one
/// cell) by index.
template <int Dim>
void check_morton_grouping(const mps::CellList<Dim>& cells, const mps::PositionColumns<Dim>& x) {
  const auto order = cells.order();
  const auto& grid = cells.grid();
  std::size_t violations = 0;
  std::set<std::uint64_t> finished_cells;
  for (std::size_t k = 0; k < order.size(); ++k) {
    mps::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d)
      p[d] = x[d][order[k]];
    const std::uint64_t code = mps::morton_code<Dim>(grid.cell_of(p));
    if (k > 0) {
      mps::Vec<Dim> q;
      for (int d = 0; d < Dim; ++d)
        q[d] = x[d][order[k - 1]];
      const std::uint64_t previous = mps::morton_code<Dim>(grid.cell_of(q));
      if (code < previous)
        ++violations;
      if (code == previous && order[k] < order[k - 1])
        ++violations;
    }
  }
  CHECK(violations == 0);
}

/// Neighbour sets from a NeighborList gathered at `list_radius` and queried at `radius`.
template <int Dim>
std::vector<std::vector<std::uint32_t>> from_neighbor_list(const mps::NeighborList<Dim>& list,
                                                           const mps::PositionColumns<Dim>& x,
                                                           mps::Real radius,
                                                           std::size_t& bad_reports) {
  const std::size_t n = x[0].size();
  std::vector<std::vector<std::uint32_t>> neighbours(n);
  for (std::size_t i = 0; i < n; ++i) {
    list.for_each_neighbor(x, i, radius,
                           [&](std::uint32_t j, mps::Real r2, const mps::Vec<Dim>& delta) {
                             neighbours[i].push_back(j);
                             bool ok = j != i && r2 == squared_distance<Dim>(x, i, j);
                             for (int d = 0; d < Dim; ++d)
                               ok = ok && delta[d] == x[d][j] - x[d][i];
                             if (!ok)
                               ++bad_reports;
                           });
    std::sort(neighbours[i].begin(), neighbours[i].end());
    if (std::adjacent_find(neighbours[i].begin(), neighbours[i].end()) != neighbours[i].end())
      ++bad_reports;
  }
  return neighbours;
}

/// Builds the cell list and compares it with brute force for each radius; returns the number
/// of pairs found over all radii.
template <int Dim>
std::size_t check_all(const Points<Dim>& points, const mps::CellGrid<Dim>& grid,
                      const std::vector<mps::Real>& radii) {
  const auto x = columns_of<Dim>(points);
  const std::size_t n = x[0].size();
  mps::CellList<Dim> cells;
  cells.build(x, grid);
  check_order_is_permutation<Dim>(cells, n);
  check_morton_grouping<Dim>(cells, x);
  std::size_t pairs = 0;
  std::vector<std::vector<std::vector<std::uint32_t>>> expected_by_radius;
  for (const mps::Real radius : radii) {
    INFO("radius = " << radius << ", cell size = " << grid.cell_size << ", reach = " << grid.reach
                     << ", n = " << n);
    REQUIRE(radius <= grid.query_radius());
    std::size_t bad_reports = 0;
    expected_by_radius.push_back(brute_force<Dim>(x, radius));
    const auto& expected = expected_by_radius.back();
    const auto found = from_cell_list<Dim>(cells, x, radius, bad_reports);
    CHECK(bad_reports == 0);
    std::size_t mismatched = 0;
    for (std::size_t i = 0; i < n; ++i) {
      pairs += expected[i].size();
      if (found[i] != expected[i])
        ++mismatched;
    }
    CHECK(mismatched == 0);
  }
  // The per-particle lists gathered from the cell list (at the largest radius) give the same
  // sets at that radius and at every smaller one.
  mps::NeighborList<Dim> list;
  list.build(cells, x, radii.front(), [](std::size_t) { return true; });
  CHECK(list.size() == n);
  CHECK(list.radius() == radii.front());
  std::size_t listed = 0;
  for (std::size_t i = 0; i < n; ++i)
    listed += list.neighbors(i).size();
  CHECK(list.pair_count() == listed);
  for (std::size_t r = 0; r < radii.size(); ++r) {
    INFO("neighbour list, radius = " << radii[r]);
    std::size_t bad_reports = 0;
    CHECK(from_neighbor_list<Dim>(list, x, radii[r], bad_reports) == expected_by_radius[r]);
    CHECK(bad_reports == 0);
  }
  return pairs;
}

/// The box [0, side] on every axis, as (lo, hi).
template <int Dim>
std::array<mps::Vec<Dim>, 2> cube(mps::Real side) {
  std::array<mps::Vec<Dim>, 2> box{};
  for (int d = 0; d < Dim; ++d)
    box[1][d] = side;
  return box;
}

/// Random points: most inside the grid box, some outside it (clamped into the border cells),
/// plus points exactly on cell borders (multiples of the cell size) and on the domain edge.
template <int Dim>
Points<Dim> random_points(const mps::Vec<Dim>& lo, const mps::Vec<Dim>& hi, mps::Real h,
                          std::size_t n, unsigned seed) {
  std::mt19937_64 random(seed);
  Points<Dim> points;
  // Uniform over the box widened by 1.5 cells on each side: about a fifth lies outside.
  for (std::size_t k = 0; k < n; ++k) {
    mps::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d) {
      std::uniform_real_distribution<mps::Real> u(lo[d] - 1.5 * h, hi[d] + 1.5 * h);
      p[d] = u(random);
    }
    push<Dim>(points, p);
  }
  // Points on cell borders: every coordinate lo + m h for an integer m (some beyond the grid),
  // and each such point's neighbours just across the border.
  std::uniform_int_distribution<int> cell_index(-2, 12);
  std::uniform_int_distribution<int> axis(0, Dim - 1);
  for (std::size_t k = 0; k < n / 4; ++k) {
    mps::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d)
      p[d] = lo[d] + cell_index(random) * h;
    push<Dim>(points, p);
    mps::Vec<Dim> q = p;
    const int a = axis(random);
    q[a] = p[a] + h;  // exactly one cell size away along one axis: r == h
    push<Dim>(points, q);
    q[a] = std::nextafter(p[a] + h, p[a]);  // just inside one cell size
    push<Dim>(points, q);
  }
  // Domain edge: on lo and hi and a hair outside them.
  for (int d = 0; d < Dim; ++d) {
    mps::Vec<Dim> p;
    for (int e = 0; e < Dim; ++e)
      p[e] = 0.5 * (lo[e] + hi[e]);
    for (mps::Real edge :
         {lo[d], hi[d], std::nextafter(lo[d], lo[d] - 1), std::nextafter(hi[d], hi[d] + 1)}) {
      p[d] = edge;
      push<Dim>(points, p);
    }
  }
  // Corners of the grid box and far outside them.
  for (int corner = 0; corner < (1 << Dim); ++corner) {
    mps::Vec<Dim> p, far;
    for (int d = 0; d < Dim; ++d) {
      p[d] = (corner >> d) & 1 ? hi[d] : lo[d];
      far[d] = (corner >> d) & 1 ? hi[d] + 5.25 * h : lo[d] - 5.25 * h;
    }
    push<Dim>(points, p);
    push<Dim>(points, far);
    for (int d = 0; d < Dim; ++d)
      far[d] += (corner >> d) & 1 ? 0.5 * h : -0.5 * h;
    push<Dim>(points, far);  // within one cell of the previous far point: must pair with it
  }
  return points;
}

/// Lattice points lo + k s, with k running from -2 to beyond hi: a spacing that divides the
/// cell size puts whole planes of points exactly on cell borders.
template <int Dim>
Points<Dim> lattice_points(const mps::Vec<Dim>& lo, mps::Real spacing, int per_axis) {
  Points<Dim> points;
  std::array<int, Dim> k;
  k.fill(-2);
  while (true) {
    mps::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d)
      p[d] = lo[d] + k[d] * spacing;
    push<Dim>(points, p);
    int d = 0;
    for (; d < Dim; ++d) {
      if (++k[d] < per_axis - 2)
        break;
      k[d] = -2;
    }
    if (d == Dim)
      break;
  }
  return points;
}

}  // namespace

TEST_CASE("morton_code: known values", "[neighbors]") {
  using C2 = std::array<std::int32_t, 2>;
  using C3 = std::array<std::int32_t, 3>;
  CHECK(mps::morton_code<2>(C2{0, 0}) == 0);
  CHECK(mps::morton_code<2>(C2{1, 0}) == 1);
  CHECK(mps::morton_code<2>(C2{0, 1}) == 2);
  CHECK(mps::morton_code<2>(C2{1, 1}) == 3);
  CHECK(mps::morton_code<2>(C2{2, 0}) == 4);
  CHECK(mps::morton_code<2>(C2{3, 3}) == 15);
  CHECK(mps::morton_code<2>(C2{0, 4}) == 32);
  CHECK(mps::morton_code<3>(C3{0, 0, 0}) == 0);
  CHECK(mps::morton_code<3>(C3{1, 0, 0}) == 1);
  CHECK(mps::morton_code<3>(C3{0, 1, 0}) == 2);
  CHECK(mps::morton_code<3>(C3{0, 0, 1}) == 4);
  CHECK(mps::morton_code<3>(C3{1, 1, 1}) == 7);
  CHECK(mps::morton_code<3>(C3{2, 0, 0}) == 8);
  CHECK(mps::morton_code<3>(C3{0, 0, 2}) == 32);
}

TEST_CASE("morton_code: bit interleaving against a bit-by-bit reference", "[neighbors]") {
  std::mt19937 random(7);
  std::uniform_int_distribution<std::int32_t> u2(0, (1 << 30) - 1), u3(0, (1 << 21) - 1);
  for (int trial = 0; trial < 1000; ++trial) {
    const std::array<std::int32_t, 2> c2{u2(random), u2(random)};
    std::uint64_t expected2 = 0;
    for (int bit = 0; bit < 30; ++bit) {
      for (int d = 0; d < 2; ++d)
        expected2 |= std::uint64_t((c2[d] >> bit) & 1) << (2 * bit + d);
    }
    REQUIRE(mps::morton_code<2>(c2) == expected2);
    const std::array<std::int32_t, 3> c3{u3(random), u3(random), u3(random)};
    std::uint64_t expected3 = 0;
    for (int bit = 0; bit < 21; ++bit) {
      for (int d = 0; d < 3; ++d)
        expected3 |= std::uint64_t((c3[d] >> bit) & 1) << (3 * bit + d);
    }
    REQUIRE(mps::morton_code<3>(c3) == expected3);
  }
}

TEST_CASE("CellGrid: covering and clamping", "[neighbors]") {
  const auto grid = mps::CellGrid<2>::covering({0.0, -1.0}, {2.0, 0.5}, 0.5);
  CHECK(grid.dims[0] == 5);  // [0, 2] in cells of 0.5: the point x = 2 is in cell 4
  CHECK(grid.dims[1] == 4);
  CHECK(grid.cell_count() == 20);
  using C = std::array<std::int32_t, 2>;
  CHECK(grid.cell_of({0.0, -1.0}) == C{0, 0});
  CHECK(grid.cell_of({0.5, -0.5}) == C{1, 1});  // on a border: the upper cell
  CHECK(grid.cell_of({2.0, 0.5}) == C{4, 3});   // the far corner
  CHECK(grid.cell_of({-7.0, 9.0}) == C{0, 3});  // outside: clamped
  CHECK(grid.cell_of({1e300, -1e300}) == C{4, 0});
  for (std::size_t c = 0; c < grid.cell_count(); ++c)
    CHECK(grid.linear(grid.unlinear(c)) == c);
  CHECK_THROWS(mps::CellGrid<2>::covering({0.0, 0.0}, {1.0, 1.0}, 0.0));
  CHECK_THROWS(mps::CellGrid<3>::covering({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, -1.0));
  // Cells radius / reach wide; a reach the query window has no room for is refused.
  const auto fine = mps::CellGrid<2>::covering_radius({0.0, -1.0}, {2.0, 0.5}, 0.5, 2);
  CHECK(fine.cell_size == 0.25);
  CHECK(fine.reach == 2);
  CHECK(fine.query_radius() == 0.5);
  CHECK(fine.dims[0] == 9);
  const auto thirds = mps::CellGrid<3>::covering_radius({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 0.1, 3);
  CHECK(thirds.query_radius() >= 0.1);
  CHECK_THROWS(mps::CellGrid<2>::covering_radius({0.0, 0.0}, {1.0, 1.0}, 0.5, 0));
  CHECK_THROWS(mps::CellGrid<2>::covering_radius({0.0, 0.0}, {1.0, 1.0}, 0.5, 4));
  CHECK_THROWS(mps::CellGrid<2>::covering_radius({0.0, 0.0}, {1.0, 1.0}, 0.0, 2));
}

TEMPLATE_TEST_CASE_SIG("CellList: random points match brute force", "[neighbors]", ((int Dim), Dim),
                       2, 3) {
  // The grid covers [lo, hi] = 10 cells per axis; points go 1.5 cells beyond it on every side.
  // Reach 1: cells of the query radius h; reach 2 and 3: cells of h / 2 and h / 3, of which the
  // query skips those wholly beyond its radius.
  for (const mps::Real h : {0.25, 0.3}) {  // a binary-exact cell size and one that is not
    mps::Vec<Dim> lo, hi;
    for (int d = 0; d < Dim; ++d) {
      lo[d] = -1.0 + 0.1 * d;
      hi[d] = lo[d] + 10 * h;
    }
    const std::size_t n = Dim == 2 ? 1200 : 2400;
    const auto points = random_points<Dim>(lo, hi, h, n, 1000u + Dim);
    for (const std::int32_t reach : {1, 2, 3}) {
      const auto grid = mps::CellGrid<Dim>::covering_radius(lo, hi, h, reach);
      CHECK(grid.query_radius() >= h);
      // Every radius finds pairs in a random set this dense (the test must exercise something).
      for (const mps::Real radius : {h, 0.7 * h, 0.31 * h})
        CHECK(check_all<Dim>(points, grid, {radius}) > 0);
    }
  }
}

TEMPLATE_TEST_CASE_SIG("CellList: lattice points match brute force", "[neighbors]",
                       ((int Dim), Dim), 2, 3) {
  // Lattice spacings that divide the cell size (points on every cell border), equal it, and do
  // not divide it; the lattice starts two spacings outside the grid and runs past its far side.
  const mps::Real h = 0.3;
  mps::Vec<Dim> lo, hi;
  for (int d = 0; d < Dim; ++d) {
    lo[d] = 0.0;
    hi[d] = (Dim == 2 ? 6 : 4) * h;
  }
  for (const std::int32_t reach : {1, 2})
    for (const mps::Real spacing : {h / 3, h / 2, h, 0.7 * h}) {
      const auto grid = mps::CellGrid<Dim>::covering_radius(lo, hi, h, reach);
      const int per_axis = static_cast<int>((Dim == 2 ? 8 : 6.5) * h / spacing) + 1;
      const auto points = lattice_points<Dim>(lo, spacing, per_axis);
      // Radii: the cell size (hit exactly by lattice pairs for spacings h/3, h/2 and h: pairs at
      // |r| == radius are not neighbours), a radius equal to a lattice distance, and a smaller one.
      INFO("lattice spacing = " << spacing << ", reach = " << reach);
      const std::size_t pairs =
          check_all<Dim>(points, grid, {h, 2 * spacing <= h ? 2 * spacing : spacing, 0.5 * h});
      if (spacing < h)
        CHECK(pairs > 0);
    }
}

TEMPLATE_TEST_CASE_SIG("CellList: all points outside the grid are still exact", "[neighbors]",
                       ((int Dim), Dim), 2, 3) {
  // A grid far smaller than the point cloud: nearly every point is clamped into a border cell.
  mps::Vec<Dim> lo, hi;
  for (int d = 0; d < Dim; ++d) {
    lo[d] = 0.0;
    hi[d] = 1.0;
  }
  std::mt19937_64 random(99);
  std::uniform_real_distribution<mps::Real> u(-3.0, 4.0);
  Points<Dim> points;
  for (int k = 0; k < (Dim == 2 ? 600 : 1500); ++k) {
    mps::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d)
      p[d] = u(random);
    push<Dim>(points, p);
  }
  for (const std::int32_t reach : {1, 2})
    CHECK(check_all<Dim>(points, mps::CellGrid<Dim>::covering_radius(lo, hi, 0.5, reach),
                         {0.5, 0.2}) > 0);
}

TEMPLATE_TEST_CASE_SIG("CellList: queries at moved positions skip no cell that holds a neighbour",
                       "[neighbors]", ((int Dim), Dim), 2, 3) {
  // The contract of build: queries of radius r stay exact while every point has moved by at
  // most (query radius - r) / 2 since the build. The cells skipped are those at least
  // (r + query radius) / 2 from the query point; points moved by exactly that bound, in random
  // directions, test the edge of it.
  const mps::Real h = 0.3;
  const auto [lo, hi] = cube<Dim>(8 * h);
  const auto built_at = random_points<Dim>(lo, hi, h, Dim == 2 ? 1500 : 3000, 77u);
  const std::size_t n = built_at[0].size();
  for (const std::int32_t reach : {1, 2, 3}) {
    const auto grid = mps::CellGrid<Dim>::covering_radius(lo, hi, h, reach);
    mps::CellList<Dim> cells;
    cells.build(columns_of<Dim>(built_at), grid);
    for (const mps::Real radius : {0.6 * h, 0.85 * h}) {
      const mps::Real moved = 0.5 * (grid.query_radius() - radius);
      std::mt19937_64 random(5u + static_cast<unsigned>(reach));
      std::normal_distribution<mps::Real> gauss;
      Points<Dim> now = built_at;
      for (std::size_t i = 0; i < n; ++i) {
        mps::Vec<Dim> direction;
        mps::Real norm = 0;
        for (int d = 0; d < Dim; ++d) {
          direction[d] = gauss(random);
          norm += direction[d] * direction[d];
        }
        norm = std::sqrt(norm);
        for (int d = 0; d < Dim; ++d)
          now[d][i] += 0.999999 * moved * direction[d] / norm;
      }
      const auto x = columns_of<Dim>(now);
      INFO("reach = " << reach << ", radius = " << radius);
      std::size_t bad_reports = 0;
      const auto found = from_cell_list<Dim>(cells, x, radius, bad_reports);
      CHECK(bad_reports == 0);
      CHECK(found == brute_force<Dim>(x, radius));
    }
  }
}

TEMPLATE_TEST_CASE_SIG("CellList: permuting by order() and adopt_own_order keeps neighbours",
                       "[neighbors]", ((int Dim), Dim), 2, 3) {
  const mps::Real h = 0.25;
  mps::Vec<Dim> lo, hi;
  for (int d = 0; d < Dim; ++d) {
    lo[d] = 0.0;
    hi[d] = 8 * h;
  }
  const auto grid = mps::CellGrid<Dim>::covering(lo, hi, h);
  const auto points = random_points<Dim>(lo, hi, h, Dim == 2 ? 800 : 1500, 4242u);
  const std::size_t n = points[0].size();

  mps::ParticleStore<Dim> store;
  for (std::size_t i = 0; i < n; ++i) {
    mps::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d)
      p[d] = points[d][i];
    store.append(p, i % 3 == 0 ? mps::ParticleKind::wall : mps::ParticleKind::fluid);
  }
  auto positions = [&] {
    mps::PositionColumns<Dim> x;
    for (int d = 0; d < Dim; ++d)
      x[d] = std::as_const(store).position(d);
    return x;
  };
  const mps::Real radius = 0.9 * h;
  mps::CellList<Dim> cells;
  cells.build(positions(), grid);
  std::size_t bad_reports = 0;
  const auto before = from_cell_list<Dim>(cells, positions(), radius, bad_reports);
  const std::vector<std::uint32_t> order(cells.order().begin(), cells.order().end());
  // The order is not the identity to begin with (the test would prove nothing otherwise).
  std::vector<std::uint32_t> identity(n);
  std::iota(identity.begin(), identity.end(), 0u);
  REQUIRE(order != identity);

  store.columns().permute(order);
  cells.adopt_own_order();
  CHECK(std::equal(cells.order().begin(), cells.order().end(), identity.begin(), identity.end()));
  // Particle k of the new storage is particle order[k] of the old one; its neighbours, named by
  // their ids, are the same as before.
  const auto after = from_cell_list<Dim>(cells, positions(), radius, bad_reports);
  CHECK(bad_reports == 0);
  const auto id = std::as_const(store).id();
  std::size_t mismatched = 0;
  for (std::size_t k = 0; k < n; ++k) {
    REQUIRE(id[k] == order[k]);
    std::vector<std::uint32_t> ids;
    for (const std::uint32_t j : after[k])
      ids.push_back(id[j]);
    std::sort(ids.begin(), ids.end());
    if (ids != before[order[k]])
      ++mismatched;
  }
  CHECK(mismatched == 0);
  // The adopted list matches brute force on the permuted storage as well.
  const auto expected = brute_force<Dim>(positions(), radius);
  CHECK(after == expected);
  check_morton_grouping<Dim>(cells, positions());

  // A fresh build of storage already in cell order gives the identity order.
  mps::CellList<Dim> fresh;
  fresh.build(positions(), grid);
  CHECK(std::equal(fresh.order().begin(), fresh.order().end(), identity.begin(), identity.end()));
}

TEMPLATE_TEST_CASE_SIG("NeighborList: only particles that need a list get one", "[neighbors]",
                       ((int Dim), Dim), 2, 3) {
  const mps::Real h = 0.25;
  mps::Vec<Dim> lo, hi;
  for (int d = 0; d < Dim; ++d) {
    lo[d] = 0.0;
    hi[d] = 6 * h;
  }
  const auto grid = mps::CellGrid<Dim>::covering(lo, hi, h);
  const auto points = random_points<Dim>(lo, hi, h, Dim == 2 ? 500 : 1000, 31u);
  const auto x = columns_of<Dim>(points);
  const std::size_t n = x[0].size();
  mps::CellList<Dim> cells;
  cells.build(x, grid);
  mps::NeighborList<Dim> list;
  list.build(cells, x, h, [](std::size_t i) { return i % 3 != 1; });  // like dummies: no list
  const auto expected = brute_force<Dim>(x, h);
  std::size_t wrong = 0, pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::uint32_t> got(list.neighbors(i).begin(), list.neighbors(i).end());
    std::sort(got.begin(), got.end());
    if (i % 3 == 1) {
      if (!got.empty())
        ++wrong;
    } else {
      // Listed particles see every neighbour, including those without a list of their own.
      if (got != expected[i])
        ++wrong;
      pairs += got.size();
    }
  }
  CHECK(wrong == 0);
  CHECK(list.pair_count() == pairs);
  CHECK(pairs > 0);
}

TEMPLATE_TEST_CASE_SIG(
    "NeighborList: a radius per particle gives each list in the full list's order", "[neighbors]",
    ((int Dim), Dim), 2, 3) {
  // Like the dummies' short lists: each particle's list holds its neighbours within its own
  // radius (none for radius 0), in the order they hold in the list of the full radius, so that
  // sums over either list add the same terms in the same order.
  const mps::Real h = 0.25;
  const auto [lo, hi] = cube<Dim>(6 * h);
  const auto points = random_points<Dim>(lo, hi, h, Dim == 2 ? 700 : 1400, 57u);
  const auto x = columns_of<Dim>(points);
  const std::size_t n = x[0].size();
  const auto own_radius = [&](std::size_t i) {
    return i % 3 == 0 ? h : i % 3 == 1 ? 0.6 * h : mps::Real(0);
  };
  const auto full_expected = brute_force<Dim>(x, h);
  const auto short_expected = brute_force<Dim>(x, 0.6 * h);
  for (const std::int32_t reach : {1, 2}) {
    INFO("reach = " << reach);
    mps::CellList<Dim> cells;
    cells.build(x, mps::CellGrid<Dim>::covering_radius(lo, hi, h, reach));
    mps::NeighborList<Dim> full, own;
    full.build(cells, x, h, [](std::size_t) { return true; });
    own.build_with_radii(cells, x, h, own_radius);
    std::size_t wrong_sets = 0, wrong_order = 0, short_pairs = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto list = own.neighbors(i);
      std::vector<std::uint32_t> sorted(list.begin(), list.end());
      std::sort(sorted.begin(), sorted.end());
      const auto& expected = i % 3 == 0   ? full_expected[i]
                             : i % 3 == 1 ? short_expected[i]
                                          : decltype(sorted){};
      if (sorted != expected)
        ++wrong_sets;
      if (i % 3 == 1)
        short_pairs += list.size();
      // The full list filtered to the particle's radius, in its order.
      std::vector<std::uint32_t> filtered;
      full.for_each_neighbor(
          x, i, own_radius(i),
          [&](std::uint32_t j, mps::Real, const mps::Vec<Dim>&) { filtered.push_back(j); });
      if (own_radius(i) > 0 &&
          !std::equal(list.begin(), list.end(), filtered.begin(), filtered.end()))
        ++wrong_order;
    }
    CHECK(wrong_sets == 0);
    CHECK(wrong_order == 0);
    CHECK(short_pairs > 0);
    CHECK(own.pair_count() < full.pair_count());
  }
}

TEMPLATE_TEST_CASE_SIG(
    "NeighborList: the near prefix holds the short list, the rest follows in the row's order",
    "[neighbors]", ((int Dim), Dim), 2, 3) {
  // Rows built with a near prefix (as the engine builds them for its number-density radius):
  // first the neighbours within the near radius, in the order of the full list, then the
  // others, in that order too. Queries up to the prefix's query radius visit only the prefix
  // and see what the full list gives them, in the same order; longer queries see every pair.
  const mps::Real h = 0.25, near_radius = 0.6 * h, near_query = 0.5 * h;
  const auto [lo, hi] = cube<Dim>(6 * h);
  const auto points = random_points<Dim>(lo, hi, h, Dim == 2 ? 700 : 1400, 91u);
  const auto x = columns_of<Dim>(points);
  const std::size_t n = x[0].size();
  // A third of the particles list only within the near radius (like dummies), a third none.
  const auto own_radius = [&](std::size_t i) {
    return i % 3 == 0 ? h : i % 3 == 1 ? near_radius : mps::Real(0);
  };
  mps::CellList<Dim> cells;
  cells.build(x, mps::CellGrid<Dim>::covering_radius(lo, hi, h, Dim == 3 ? 2 : 1));
  mps::NeighborList<Dim> plain, split;
  plain.build_with_radii(cells, x, h, own_radius);
  split.build_with_radii(cells, x, h, own_radius,
                         typename mps::NeighborList<Dim>::NearPrefix{near_radius, near_query});
  CHECK(split.near_query_radius() == near_query);
  CHECK(split.pair_count() == plain.pair_count());
  std::size_t wrong_prefix = 0, wrong_rest = 0, wrong_queries = 0, prefix_pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = plain.neighbors(i);
    std::vector<std::uint32_t> near, rest;
    for (const std::uint32_t j : row) {
      mps::Real r2 = 0;
      for (int d = 0; d < Dim; ++d)
        r2 += (x[d][j] - x[d][i]) * (x[d][j] - x[d][i]);
      (r2 < near_radius * near_radius ? near : rest).push_back(j);
    }
    const auto prefix = split.neighbors_within(i, near_query);
    const auto whole = split.neighbors(i);
    prefix_pairs += prefix.size();
    if (!std::equal(prefix.begin(), prefix.end(), near.begin(), near.end()))
      ++wrong_prefix;
    if (whole.size() != row.size() ||
        !std::equal(whole.begin() + prefix.size(), whole.end(), rest.begin(), rest.end()))
      ++wrong_rest;
    if (split.neighbors_within(i, 1.01 * near_query).size() != whole.size())
      ++wrong_queries;
    // A query at the prefix radius gives the full list's pairs in the full list's order.
    for (const mps::Real radius : {near_query, mps::Real(0.9) * h}) {
      std::vector<std::uint32_t> from_plain, from_split;
      plain.for_each_neighbor(x, i, radius, [&](std::uint32_t j, mps::Real, const mps::Vec<Dim>&) {
        from_plain.push_back(j);
      });
      split.for_each_neighbor(x, i, radius, [&](std::uint32_t j, mps::Real, const mps::Vec<Dim>&) {
        from_split.push_back(j);
      });
      if (radius == near_query ? from_plain != from_split
                               : std::is_permutation(from_plain.begin(), from_plain.end(),
                                                     from_split.begin(), from_split.end()) == false)
        ++wrong_queries;
    }
  }
  CHECK(wrong_prefix == 0);
  CHECK(wrong_rest == 0);
  CHECK(wrong_queries == 0);
  CHECK(prefix_pairs > 0);
  CHECK(prefix_pairs < split.pair_count());  // the full-radius rows have a rest
}

// The lists are built in one pass, block by block, into the array the last build left; where
// it is too short the pass runs again on a longer one. Whatever it held, a rebuild must give
// the rows of a fresh list: here the second build, of a set squeezed into a smaller box, has
// more pairs than the first (the overflow path), the third fewer (room to spare).
TEMPLATE_TEST_CASE_SIG("NeighborList: a rebuild into the last build's arrays gives fresh rows",
                       "[neighbors]", ((int Dim), Dim), 2, 3) {
  const mps::Real h = 0.25;
  const auto [lo, hi] = cube<Dim>(8 * h);
  const auto points = random_points<Dim>(lo, hi, h, Dim == 2 ? 1500 : 3000, 43u);
  REQUIRE(columns_of<Dim>(points)[0].size() > 512);  // several blocks, built in parallel
  mps::NeighborList<Dim> reused;
  std::size_t last_pairs = 0;
  for (const double squeeze : {1.0, 0.7, 1.3}) {
    CAPTURE(squeeze);
    auto scaled = points;
    for (auto& column : scaled)
      for (auto& value : column)
        value *= squeeze;
    const auto x = columns_of<Dim>(scaled);
    mps::Vec<Dim> box_hi;
    for (int d = 0; d < Dim; ++d)
      box_hi[d] = hi[d] * squeeze;
    mps::CellList<Dim> cells;
    cells.build(x, mps::CellGrid<Dim>::covering(lo, box_hi, h));
    const auto needs = [](std::size_t i) { return i % 5 != 2; };
    reused.build(cells, x, h, needs);
    mps::NeighborList<Dim> fresh;
    fresh.build(cells, x, h, needs);
    REQUIRE(reused.size() == fresh.size());
    REQUIRE(reused.pair_count() == fresh.pair_count());
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < fresh.size(); ++i)
      if (!std::equal(reused.neighbors(i).begin(), reused.neighbors(i).end(),
                      fresh.neighbors(i).begin(), fresh.neighbors(i).end()))
        ++wrong;
    CHECK(wrong == 0);
    if (squeeze == 0.7)
      CHECK(reused.pair_count() > last_pairs);  // the array had to grow
    last_pairs = reused.pair_count();
  }
}

TEST_CASE("CellList: empty and single-point sets", "[neighbors]") {
  const auto grid = mps::CellGrid<2>::covering({0.0, 0.0}, {1.0, 1.0}, 0.5);
  mps::CellList<2> cells;
  Points<2> none;
  cells.build(columns_of<2>(none), grid);
  CHECK(cells.size() == 0);
  Points<2> one;
  push<2>(one, {0.3, 0.3});
  cells.build(columns_of<2>(one), grid);
  REQUIRE(cells.size() == 1);
  int calls = 0;
  cells.for_each_neighbor(columns_of<2>(one), 0, 0.5,
                          [&](std::uint32_t, mps::Real, const mps::Vec<2>&) { ++calls; });
  CHECK(calls == 0);  // j != i
}
