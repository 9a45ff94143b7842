/// @brief FNV-1a 64-bit hash (Fowler, Noll & Vo; offset basis and prime of the 64-bit variant):
/// the checksum and the scene fingerprint of checkpoints.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace mps {

class Fnv1a64 {
 public:
  void add(std::span<const std::byte> bytes) noexcept {
    for (const std::byte b : bytes) {
      hash_ ^= static_cast<std::uint64_t>(b);
      hash_ *= prime;
    }
  }
  std::uint64_t value() const noexcept { return hash_; }

 private:
  static constexpr std::uint64_t offset_basis = 0xcbf29ce484222325ull;
  static constexpr std::uint64_t prime = 0x100000001b3ull;
  std::uint64_t hash_ = offset_basis;
};

}  // namespace mps
