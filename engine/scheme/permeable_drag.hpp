/// @brief Darcy-Forchheimer drag on fluid particles inside permeable regions (Gotoh & Sakai
/// 1999), with Ergun's (1952) coefficients.
#pragma once

#include <cstddef>
#include <span>

#include "mps/scene.hpp"
#include "scheme/step_context.hpp"

namespace mps {

/// Drag per unit mass of pore water, f = -(a + b |u|) u, for the pore (seepage) velocity u:
/// Ergun's pressure gradient for the superficial velocity U = porosity u, divided by rho,
/// a = alpha nu (1 - eps)^2 / (eps^2 D^2), b = beta (1 - eps) / (eps D).
struct DragCoefficients {
  double linear = 0.0;     ///< a [1/s]
  double quadratic = 0.0;  ///< b [1/m]
};
DragCoefficients drag_coefficients(const PermeableRegion& region, double viscosity);

/// After the explicit forces: u* <- u* / (1 + dt (a + b |u*|)) for fluid particles inside a
/// region (at r*), and r* moved by dt times the change, i.e. the drag taken implicitly in its
/// linear factor, stable for any a dt. Returns how many particles felt drag.
template <int Dim>
std::size_t apply_permeable_drag(const StepContext<Dim>& context,
                                 std::span<const PermeableRegion> regions, Real dt);

}  // namespace mps
