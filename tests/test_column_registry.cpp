/// @brief ColumnRegistry and ParticleStore: every column is resized, permuted and copied together,
/// so that the Morton re-sort of the particle storage cannot separate a particle's values.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "storage/column_registry.hpp"
#include "storage/particle_store.hpp"

namespace {

/// A small trivially copyable record, to check that non-arithmetic column types work too.
struct Tag {
  std::uint16_t a = 0;
  std::int8_t b = 0;
};

/// Registry with columns of four types whose values are all functions of a tracking id.
struct Filled {
  mps::ColumnRegistry registry;
  mps::ColumnHandle<std::uint32_t> id;
  mps::ColumnHandle<double> value;
  mps::ColumnHandle<float> half;
  mps::ColumnHandle<std::uint8_t> flag;
  mps::ColumnHandle<Tag> tag;

  explicit Filled(std::size_t n) {
    id = registry.add<std::uint32_t>("id");
    value = registry.add<double>("value", -1.0);
    half = registry.add<float>("half", 7.0f);
    flag = registry.add<std::uint8_t>("flag", std::uint8_t{3});
    tag = registry.add<Tag>("tag");
    registry.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      set(i, static_cast<std::uint32_t>(i));
  }
  void set(std::size_t row, std::uint32_t k) {
    registry.get(id)[row] = k;
    registry.get(value)[row] = 0.25 * k + 1.0;
    registry.get(half)[row] = static_cast<float>(k) * 0.5f;
    registry.get(flag)[row] = static_cast<std::uint8_t>(k % 251);
    registry.get(tag)[row] =
        Tag{static_cast<std::uint16_t>(3 * k), static_cast<std::int8_t>(k % 100)};
  }
  /// Checks that row `row` holds the values of tracking id k in every column.
  void check_row(std::size_t row, std::uint32_t k) const {
    const auto& r = registry;
    REQUIRE(r.get(id)[row] == k);
    CHECK(r.get(value)[row] == 0.25 * k + 1.0);
    CHECK(r.get(half)[row] == static_cast<float>(k) * 0.5f);
    CHECK(r.get(flag)[row] == static_cast<std::uint8_t>(k % 251));
    CHECK(r.get(tag)[row].a == static_cast<std::uint16_t>(3 * k));
    CHECK(r.get(tag)[row].b == static_cast<std::int8_t>(k % 100));
  }
};

}  // namespace

TEST_CASE("ColumnRegistry: add, names, sizes and initial values", "[storage]") {
  mps::ColumnRegistry registry;
  CHECK(registry.size() == 0);
  CHECK(registry.column_count() == 0);
  CHECK(registry.bytes_per_particle() == 0);

  const auto a = registry.add<double>("a", 2.5);
  registry.resize(4);
  // A column added after particles exist gets size() entries of its initial value.
  const auto b = registry.add<std::int32_t>("b", -7);
  const auto c = registry.add<std::uint8_t>("c");
  REQUIRE(registry.column_count() == 3);
  CHECK(registry.column_name(0) == "a");
  CHECK(registry.column_name(1) == "b");
  CHECK(registry.column_name(2) == "c");
  CHECK(registry.column_index("a") == a.index);
  CHECK(registry.column_index("c") == c.index);
  CHECK_THROWS_WITH(registry.column_index("d"), Catch::Contains("no column named 'd'"));
  REQUIRE(registry.get(a).size() == 4);
  REQUIRE(registry.get(b).size() == 4);
  REQUIRE(registry.get(c).size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(registry.get(a)[i] == 2.5);
    CHECK(registry.get(b)[i] == -7);
    CHECK(registry.get(c)[i] == 0);
  }
  CHECK(registry.bytes_per_particle() ==
        sizeof(double) + sizeof(std::int32_t) + sizeof(std::uint8_t));

  // Growing keeps the old values and fills new rows with each column's initial value;
  // shrinking keeps the prefix.
  registry.get(a)[1] = 9.0;
  registry.get(b)[3] = 11;
  registry.resize(6);
  CHECK(registry.size() == 6);
  CHECK(registry.get(a)[1] == 9.0);
  CHECK(registry.get(b)[3] == 11);
  CHECK(registry.get(a)[5] == 2.5);
  CHECK(registry.get(b)[4] == -7);
  CHECK(registry.get(c)[5] == 0);
  registry.resize(2);
  CHECK(registry.size() == 2);
  CHECK(registry.get(a).size() == 2);
  CHECK(registry.get(b).size() == 2);
  CHECK(registry.get(a)[1] == 9.0);
}

TEST_CASE("ColumnRegistry: bytes_per_particle sums every column", "[storage]") {
  const Filled filled(3);
  CHECK(filled.registry.bytes_per_particle() == sizeof(std::uint32_t) + sizeof(double) +
                                                    sizeof(float) + sizeof(std::uint8_t) +
                                                    sizeof(Tag));
}

TEST_CASE("ColumnRegistry: permute moves every column together", "[storage]") {
  constexpr std::size_t n = 257;
  Filled filled(n);
  std::vector<std::uint32_t> new_to_old(n);
  std::iota(new_to_old.begin(), new_to_old.end(), 0u);
  std::mt19937 random(12345);
  std::shuffle(new_to_old.begin(), new_to_old.end(), random);

  filled.registry.permute(new_to_old);
  REQUIRE(filled.registry.size() == n);
  // new[k] = old[new_to_old[k]], and old row i held tracking id i.
  for (std::size_t k = 0; k < n; ++k)
    filled.check_row(k, new_to_old[k]);

  // Applying the inverse permutation restores the original order.
  std::vector<std::uint32_t> inverse(n);
  for (std::size_t k = 0; k < n; ++k)
    inverse[new_to_old[k]] = static_cast<std::uint32_t>(k);
  filled.registry.permute(inverse);
  for (std::size_t k = 0; k < n; ++k)
    filled.check_row(k, static_cast<std::uint32_t>(k));

  // A permutation of the wrong length is refused and changes nothing.
  const std::vector<std::uint32_t> short_permutation(n - 1, 0);
  CHECK_THROWS_AS(filled.registry.permute(short_permutation), std::logic_error);
  for (std::size_t k = 0; k < n; ++k)
    filled.check_row(k, static_cast<std::uint32_t>(k));
}

TEST_CASE("ColumnRegistry: copies are deep and copy_values_from restores a saved state",
          "[storage]") {
  constexpr std::size_t n = 40;
  Filled filled(n);
  const mps::ColumnRegistry copy(filled.registry);  // copy constructor
  REQUIRE(copy.size() == n);
  REQUIRE(copy.column_count() == filled.registry.column_count());
  CHECK(copy.bytes_per_particle() == filled.registry.bytes_per_particle());
  for (std::size_t c = 0; c < copy.column_count(); ++c) {
    CHECK(copy.column_name(c) == filled.registry.column_name(c));
  }

  // Changing the original does not change the copy.
  std::vector<std::uint32_t> reverse(n);
  for (std::size_t k = 0; k < n; ++k)
    reverse[k] = static_cast<std::uint32_t>(n - 1 - k);
  filled.registry.permute(reverse);
  filled.registry.get(filled.value)[0] = 1e300;
  for (std::size_t k = 0; k < n; ++k) {
    CHECK(copy.get(filled.id)[k] == k);
    CHECK(copy.get(filled.value)[k] == 0.25 * static_cast<double>(k) + 1.0);
  }

  // Copy assignment is deep as well, and keeps each column's initial value for later growth.
  mps::ColumnRegistry assigned;
  assigned = copy;
  assigned.resize(n + 2);
  CHECK(assigned.get(filled.value)[n + 1] == -1.0);
  CHECK(assigned.get(filled.half)[n] == 7.0f);
  CHECK(assigned.get(filled.flag)[n] == 3);
  CHECK(copy.size() == n);

  // copy_values_from brings back the saved values, including a different size.
  filled.registry.resize(n + 5);
  filled.registry.copy_values_from(copy);
  REQUIRE(filled.registry.size() == n);
  // Every column has the registry's size again.
  CHECK(filled.registry.get(filled.id).size() == n);
  CHECK(filled.registry.get(filled.value).size() == n);
  CHECK(filled.registry.get(filled.flag).size() == n);
  CHECK(filled.registry.get(filled.tag).size() == n);
  CHECK(filled.registry.get(filled.half).size() == n);
  for (std::size_t k = 0; k < n; ++k)
    filled.check_row(k, static_cast<std::uint32_t>(k));

  // A registry with different columns is refused.
  mps::ColumnRegistry other;
  other.add<double>("only");
  CHECK_THROWS_AS(filled.registry.copy_values_from(other), std::logic_error);
}

TEST_CASE("ColumnRegistry: packed rows carry every column to another registry", "[storage]") {
  Filled source(50);
  Filled destination(5);
  const std::vector<std::uint32_t> rows{7, 0, 49, 7, 13};
  std::vector<std::byte> packed;
  source.registry.pack_rows(rows, packed);
  CHECK(packed.size() == rows.size() * source.registry.row_bytes());
  const std::size_t first = destination.registry.append_rows(packed);
  REQUIRE(first == 5);
  REQUIRE(destination.registry.size() == 10);
  for (std::size_t k = 0; k < 5; ++k)
    destination.check_row(k, static_cast<std::uint32_t>(k));
  for (std::size_t k = 0; k < rows.size(); ++k)
    destination.check_row(first + k, rows[k]);
  // Bytes that are not whole rows are refused, and the registry is left as it was.
  const std::vector<std::byte> torn(packed.begin(), packed.end() - 1);
  CHECK_THROWS_AS(destination.registry.append_rows(torn), std::invalid_argument);
  CHECK(destination.registry.size() == 10);
}

TEST_CASE("ColumnRegistry: keep_rows keeps the marked rows in order", "[storage]") {
  Filled filled(20);
  std::vector<std::uint8_t> keep(20, 0);
  for (std::size_t i = 0; i < 20; i += 3)
    keep[i] = 1;
  filled.registry.keep_rows(keep);
  REQUIRE(filled.registry.size() == 7);
  for (std::size_t k = 0; k < 7; ++k)
    filled.check_row(k, static_cast<std::uint32_t>(3 * k));
  CHECK_THROWS_AS(filled.registry.keep_rows(std::vector<std::uint8_t>(3, 1)), std::logic_error);
}

TEMPLATE_TEST_CASE_SIG("ParticleStore: append and view", "[storage]", ((int Dim), Dim), 2, 3) {
  mps::ParticleStore<Dim> store;
  CHECK(store.size() == 0);
  // Positions, velocities, pressure, number density, kind, condition, id, moving body.
  CHECK(store.columns().bytes_per_particle() ==
        2 * Dim * sizeof(mps::Real) + 2 * sizeof(mps::Real) + sizeof(mps::ParticleKind) +
            sizeof(mps::PressureCondition) + sizeof(std::uint32_t) + sizeof(std::int32_t) +
            sizeof(std::uint8_t));

  const mps::ParticleKind kinds[] = {mps::ParticleKind::fluid, mps::ParticleKind::wall,
                                     mps::ParticleKind::dummy, mps::ParticleKind::fluid,
                                     mps::ParticleKind::wall};
  constexpr std::size_t n = sizeof(kinds) / sizeof(kinds[0]);
  auto position_of_index = [](std::size_t i) {
    mps::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d)
      p[d] = 0.1 * static_cast<double>(i) + static_cast<double>(d) - 0.5;
    return p;
  };
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(store.append(position_of_index(i), kinds[i]) == i);
  }
  REQUIRE(store.size() == n);

  const mps::ParticleView<Dim> view = store.view();
  REQUIRE(view.size() == n);
  for (int d = 0; d < Dim; ++d) {
    REQUIRE(view.position[d].size() == n);
    REQUIRE(view.velocity[d].size() == n);
  }
  REQUIRE(view.kind.size() == n);
  REQUIRE(view.condition.size() == n);
  REQUIRE(view.id.size() == n);
  REQUIRE(view.number_density.size() == n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = position_of_index(i);
    for (int d = 0; d < Dim; ++d) {
      CHECK(view.position[d][i] == p[d]);
      CHECK(view.velocity[d][i] == 0.0);  // appended at rest
    }
    CHECK(store.position_of(i) == p);
    CHECK(view.pressure[i] == 0.0);
    CHECK(view.kind[i] == kinds[i]);
    CHECK(view.id[i] == i);
    // Dummy particles carry no pressure unknown; the others start as unknowns.
    CHECK(view.condition[i] == (kinds[i] == mps::ParticleKind::dummy
                                    ? mps::PressureCondition::not_solved
                                    : mps::PressureCondition::unknown));
  }
  const mps::ParticleCounts counts = mps::count_by_kind(view);
  CHECK(counts.fluid == 2);
  CHECK(counts.wall == 2);
  CHECK(counts.dummy == 1);
  CHECK(counts.total() == n);

  // The view is a view: a write through the store shows in it (no copy).
  store.velocity(0)[2] = 4.5;
  CHECK(view.velocity[0][2] == 4.5);

  // Permuting the store's registry moves positions, kinds and ids together.
  const std::vector<std::uint32_t> new_to_old = {4, 2, 0, 3, 1};
  store.columns().permute(new_to_old);
  const auto after = store.view();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t old = new_to_old[k];
    CHECK(after.id[k] == old);
    CHECK(after.kind[k] == kinds[old]);
    CHECK(store.position_of(k) == position_of_index(old));
  }
  CHECK(after.velocity[0][1] == 4.5);  // old row 2 is new row 1
}
