/// @brief Visiting the cells of a box of a cell grid, last axis fastest.
#pragma once

#include <array>
#include <cstdint>

namespace mps {

/// Calls visit(cell) for every cell with first[d] <= cell[d] <= last[d] (first <= last on every
/// axis), the last axis fastest, until visit returns false; returns whether every cell was visited.
template <int Dim, class Visit>
bool visit_cell_box(const std::array<std::int32_t, Dim>& first,
                    const std::array<std::int32_t, Dim>& last, const Visit& visit) {
  std::array<std::int32_t, Dim> cell = first;
  while (true) {
    if (!visit(cell))
      return false;
    int d = Dim - 1;
    while (d >= 0 && ++cell[d] > last[d]) {
      cell[d] = first[d];
      --d;
    }
    if (d < 0)
      return true;
  }
}

}  // namespace mps
