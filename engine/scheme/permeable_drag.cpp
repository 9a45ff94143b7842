/// @brief Darcy-Forchheimer drag inside permeable regions.
#include "scheme/permeable_drag.hpp"

#include <cmath>
#include <vector>

#include "parallel/parallel.hpp"
#include "scene/profile_geometry.hpp"
#include "scheme/stage_helpers.hpp"

namespace mps {

DragCoefficients drag_coefficients(const PermeableRegion& region, double viscosity) {
  const double eps = region.porosity;
  const double D = region.grain_diameter;
  DragCoefficients drag;
  drag.linear = region.linear_coefficient * viscosity * (1 - eps) * (1 - eps) / (eps * eps * D * D);
  drag.quadratic = region.quadratic_coefficient * (1 - eps) / (eps * D);
  return drag;
}

template <int Dim>
std::size_t apply_permeable_drag(const StepContext<Dim>& context,
                                 std::span<const PermeableRegion> regions, Real dt) {
  if (regions.empty())
    return 0;
  std::vector<DragCoefficients> drag;
  for (const auto& region : regions)
    drag.push_back(drag_coefficients(region, context.fluid.viscosity));
  auto& store = context.particles;
  const auto kind = std::as_const(store).kind();
  std::vector<std::uint8_t> dragged(store.size(), 0);
  parallel::for_each_index(store.size(), [&](std::size_t i) {
    if (!is_fluid(kind[i]))
      return;
    const ProfilePoint p = profile_of<Dim>(store.position_of(i));
    for (std::size_t r = 0; r < regions.size(); ++r) {
      if (!inside_profile(regions[r].region.vertices, p[0], p[1]))
        continue;
      Vec<Dim> u{};
      for (int d = 0; d < Dim; ++d)
        u[d] = store.velocity(d)[i];
      const Real factor = 1 / (1 + dt * (drag[r].linear + drag[r].quadratic * length<Dim>(u)));
      for (int d = 0; d < Dim; ++d) {
        const Real change = (factor - 1) * u[d];
        store.velocity(d)[i] += change;
        store.position(d)[i] += dt * change;  // r* = r + dt u*, with the damped u*
      }
      dragged[i] = 1;
      return;  // overlapping regions: the first one counts
    }
  });
  std::size_t count = 0;
  for (auto flag : dragged)
    count += flag;
  return count;
}

template std::size_t apply_permeable_drag<2>(const StepContext<2>&,
                                             std::span<const PermeableRegion>, Real);
template std::size_t apply_permeable_drag<3>(const StepContext<3>&,
                                             std::span<const PermeableRegion>, Real);

}  // namespace mps
