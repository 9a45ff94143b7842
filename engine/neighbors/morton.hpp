/// @brief Morton (Z-order) codes of cell coordinates: bits of the axes interleaved.
#pragma once

#include <array>
#include <cstdint>

namespace mps {

/// Spreads the low 32 bits of v so that bit k lands on bit 2k.
constexpr std::uint64_t spread_bits_2(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}

/// Spreads the low 21 bits of v so that bit k lands on bit 3k.
constexpr std::uint64_t spread_bits_3(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | (v << 32)) & 0x1f00000000ffffULL;
  v = (v | (v << 16)) & 0x1f0000ff0000ffULL;
  v = (v | (v << 8)) & 0x100f00f00f00f00fULL;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x1249249249249249ULL;
  return v;
}

/// Morton code of non-negative cell coordinates (2D: 32 bits per axis, 3D: 21 bits per axis).
template <int Dim>
constexpr std::uint64_t morton_code(const std::array<std::int32_t, Dim>& cell) {
  if constexpr (Dim == 2) {
    return spread_bits_2(static_cast<std::uint32_t>(cell[0])) |
           (spread_bits_2(static_cast<std::uint32_t>(cell[1])) << 1);
  } else {
    return spread_bits_3(static_cast<std::uint32_t>(cell[0])) |
           (spread_bits_3(static_cast<std::uint32_t>(cell[1])) << 1) |
           (spread_bits_3(static_cast<std::uint32_t>(cell[2])) << 2);
  }
}

}  // namespace mps
