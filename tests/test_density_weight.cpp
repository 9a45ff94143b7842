/// @brief The mixed source term's density weight at long steps
/// (SchemeOptions::mixed_density_reference_step): it holds up to the reference step and grows as
/// (dt / reference)^2 beyond, so that a tank at rest keeps the volume of the reference step when
/// it steps longer.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include "mps/mps.hpp"
#include "scheme/pressure_solve.hpp"

TEST_CASE(
    "mixed source term: the density weight holds up to the reference step, then grows as dt^2",
    "[unit][scheme]") {
  mps::SchemeOptions scheme;
  scheme.mixed_density_weight = 0.01;
  scheme.mixed_density_reference_step = 1e-3;
  CHECK(mps::mixed_density_weight(scheme, 1e-4) == 0.01);
  CHECK(mps::mixed_density_weight(scheme, 1e-3) == 0.01);  // exactly: the defaults' runs
  CHECK(mps::mixed_density_weight(scheme, 2e-3) == Approx(0.04).epsilon(1e-12));
  CHECK(mps::mixed_density_weight(scheme, 3e-3) == Approx(0.09).epsilon(1e-12));
  // The coefficient weight / dt^2 stays that of the reference step beyond it.
  CHECK(mps::mixed_density_weight(scheme, 4e-3) / (4e-3 * 4e-3) ==
        Approx(0.01 / (1e-3 * 1e-3)).epsilon(1e-12));
  scheme.mixed_density_reference_step = 0;  // a fixed weight
  CHECK(mps::mixed_density_weight(scheme, 4e-3) == 0.01);
}

namespace {

/// The H/l0 = 20 tank at rest run for 5 s at a fixed step; its volume drift at the end
/// (volume_drift(): the interior fluid's mean n / n0 - 1).
double tank_volume_drift(double dt, double reference_step) {
  mps::HydrostaticParameters parameters;
  parameters.resolution = 20;
  parameters.end_time = 5.0;
  mps::Options options;
  options.threads = 1;
  options.time_step.cfl = 0;  // fixed dt = dt_max
  options.time_step.dt_max = dt;
  options.scheme.mixed_density_reference_step = reference_step;
  mps::Simulation<2> simulation(mps::hydrostatic_scene<2>(parameters), options);
  simulation.advance_to(parameters.end_time);
  return mps::volume_drift(simulation);
}

}  // namespace

TEST_CASE("mixed source term: at twice the step the tank keeps the volume of the reference step",
          "[validation][scheme]") {
  // The number-density error one step leaves grows as dt^2 and the density part removes the
  // share `weight` of it each step, so a fixed weight lets the tank drift about 4x as far at
  // 2 ms as at 1 ms; the weight grown as (dt / 1 ms)^2 keeps the drift of 1 ms. Measured (H/20,
  // 5 s): +0.12 % at 1 ms, +0.10 % at 2 ms scaled, +0.44 % at 2 ms with the weight fixed.
  const double at_reference = tank_volume_drift(1e-3, 1e-3);
  const double scaled = tank_volume_drift(2e-3, 1e-3);
  const double fixed = tank_volume_drift(2e-3, 0);
  std::cout << "tank H/20, 5 s, volume drift: 1 ms " << at_reference << ", 2 ms scaled weight "
            << scaled << ", 2 ms fixed weight " << fixed << "\n";
  CHECK(std::abs(scaled) <= 1.25 * std::abs(at_reference));
  CHECK(std::abs(fixed) >= 2.5 * std::abs(at_reference));
}
