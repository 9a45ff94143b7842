/// @brief The sweeps of MulticolorSsorPreconditioner.
#include "solver/multicolor_ssor.hpp"

namespace mps {

void MulticolorSsorPreconditioner::apply(std::span<const Real> r, std::span<Real> z) const {
  for (const std::uint32_t i : others_)
    z[i] = r[i];
  const std::size_t colours = colour_count();
  // Forward: (D + w E) y = w (2 - w) r, colour by colour, each block in order; y lands in z.
  for (std::size_t c = 0; c < colours; ++c) {
    const std::size_t first = colour_blocks_[c];
    parallel::for_each_index(colour_blocks_[c + 1] - first, [&](std::size_t offset) {
      const std::size_t b = first + offset;
      for (std::size_t k = block_begin_[b], end = block_begin_[b + 1]; k < end; ++k) {
        const std::uint32_t i = rows_[k];
        Real sum = scale_[k] * r[i];
        for (std::size_t e = lower_offsets_[k], stop = lower_offsets_[k + 1]; e < stop; ++e) {
          sum += lower_values_[e] * z[lower_columns_[e]];
        }
        z[i] = sum;
      }
    });
  }
  // Backward: (D + w E^T) z = D y, colours in decreasing order, each block in reverse, in place.
  for (std::size_t c = colours; c-- > 0;) {
    const std::size_t first = colour_blocks_[c];
    parallel::for_each_index(colour_blocks_[c + 1] - first, [&](std::size_t offset) {
      const std::size_t b = first + offset;
      for (std::size_t k = block_begin_[b + 1], begin = block_begin_[b]; k-- > begin;) {
        const std::uint32_t i = rows_[k];
        Real sum = z[i];
        for (std::size_t e = upper_offsets_[k], stop = upper_offsets_[k + 1]; e < stop; ++e) {
          sum += upper_values_[e] * z[upper_columns_[e]];
        }
        z[i] = sum;
      }
    });
  }
}

}  // namespace mps
