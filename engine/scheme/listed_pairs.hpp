/// @brief The pairs within re_number_density that the number-density stage found in each fluid
/// particle's neighbour row at r*, kept for the pressure gradient eq. (6) of the same step, which
/// sums over the same pairs at the same positions (simd::for_each_listed_pair): in 3D three
/// quarters of a row lie outside re, and the gradient no longer scans them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace mps {

struct ListedPairs {
  static constexpr std::uint32_t no_slot = std::numeric_limits<std::uint32_t>::max();
  /// count() of a particle whose pairs did not fit (its stage scans the whole row instead).
  static constexpr std::uint16_t unlisted = std::numeric_limits<std::uint16_t>::max();

  /// Pairs listed per fluid particle at most: the lattice has 12 (2D) and 32 (3D) within 2.1 l0,
  /// so that only a strongly compressed neighbourhood overflows.
  template <int Dim>
  static constexpr std::size_t capacity_for = Dim == 2 ? 32 : 64;

  /// Per particle: its slot among the fluid particles, or no_slot.
  std::vector<std::uint32_t> slot;
  /// capacity positions per slot (positions k in the particle's row), count[s] of them used.
  std::vector<std::uint16_t> positions;
  std::vector<std::uint16_t> count;
  std::size_t capacity = 0;
  /// Set by compute_number_density; the gradient stage that reads the pairs clears it, so that
  /// they are read once, at the positions they were listed at.
  bool valid = false;

  /// Slots for the fluid particles of `is_fluid` (n flags), capacity pairs each.
  template <class IsFluid>
  void assign_slots(std::size_t n, std::size_t pair_capacity, const IsFluid& is_fluid) {
    slot.resize(n);
    std::uint32_t next = 0;
    for (std::size_t i = 0; i < n; ++i)
      slot[i] = is_fluid(i) ? next++ : no_slot;
    capacity = pair_capacity;
    positions.resize(std::size_t(next) * capacity);
    count.assign(next, unlisted);
  }
  /// Room for the pairs of the particle in slot s.
  std::span<std::uint16_t> room(std::uint32_t s) {
    return {positions.data() + std::size_t(s) * capacity, capacity};
  }
  /// The pairs listed for particle i, or nothing (empty, listed() false) where it has none.
  bool listed(std::size_t i) const {
    return valid && i < slot.size() && slot[i] != no_slot && count[slot[i]] != unlisted;
  }
  std::span<const std::uint16_t> pairs_of(std::size_t i) const {
    return {positions.data() + std::size_t(slot[i]) * capacity, count[slot[i]]};
  }
};

}  // namespace mps
