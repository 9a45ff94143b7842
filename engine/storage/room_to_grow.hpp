/// @brief How the arrays filled by claimed blocks (the neighbour lists, the cached pressure
/// operator) grow when a pass finds them too short.
#pragma once

#include <cstddef>

namespace mps {

/// Sizes every array to hold `total` entries: exactly that many the first time (an empty
/// array), 1/32 more afterwards, so that slow growth does not make every pass run twice. Each
/// is reserved first: a resize alone may double the capacity.
template <class... Arrays>
void make_room(std::size_t total, Arrays&... arrays) {
  const auto grow = [total](auto& array) {
    const std::size_t room = array.empty() ? total : total + total / 32;
    array.reserve(room);
    array.resize(room);
  };
  (grow(arrays), ...);
}

}  // namespace mps
