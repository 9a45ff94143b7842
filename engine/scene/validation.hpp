/// @brief Checks of every scene and option value before any work starts.
#pragma once

#include "mps/options.hpp"
#include "mps/scene.hpp"

namespace mps {

/// Throws InputError naming the first field whose value is out of range.
template <int Dim>
void validate(const Scene<Dim>& scene, const Options& options);

}  // namespace mps
