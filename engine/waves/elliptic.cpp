/// @brief Elliptic integrals and functions by the arithmetic-geometric mean (A&S 16.4, 17.6).
#include "waves/elliptic.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "mps/error.hpp"

namespace mps::waves {
namespace {

void require_parameter(double m, bool allow_one) {
  if (!(std::isfinite(m) && m >= 0 && (allow_one ? m <= 1 : m < 1))) {
    throw InputError("elliptic parameter m", std::to_string(m),
                     allow_one ? "must lie in [0, 1]" : "must lie in [0, 1)");
  }
}

/// Steps of the AGM scale a_n, b_n, c_n from a_0 = 1, b_0 = sqrt(1 - m), c_0 = sqrt(m)
/// (A&S 16.4.1) until c_N is below rounding; converges quadratically.
constexpr int max_agm_steps = 40;
struct AgmScale {
  std::array<double, max_agm_steps + 1> a{}, c{};
  int steps = 0;
};

AgmScale agm_scale(double m) {
  AgmScale scale;
  double a = 1.0, b = std::sqrt(1.0 - m), c = std::sqrt(m);
  scale.a[0] = a;
  scale.c[0] = c;
  int n = 0;
  while (std::abs(c) > 1e-16 * a && n < max_agm_steps) {
    const double next_a = 0.5 * (a + b);
    c = 0.5 * (a - b);
    b = std::sqrt(a * b);
    a = next_a;
    ++n;
    scale.a[n] = a;
    scale.c[n] = c;
  }
  scale.steps = n;
  return scale;
}

}  // namespace

double elliptic_k(double m) {
  require_parameter(m, false);
  const AgmScale scale = agm_scale(m);
  return std::numbers::pi / (2.0 * scale.a[scale.steps]);
}

double elliptic_e(double m) {
  require_parameter(m, true);
  if (m == 1.0)
    return 1.0;
  const AgmScale scale = agm_scale(m);
  double sum = 0.5 * scale.c[0] * scale.c[0];  // 2^(n-1) c_n^2 for n = 0
  double power = 1.0;
  for (int n = 1; n <= scale.steps; ++n) {
    sum += power * scale.c[n] * scale.c[n];
    power *= 2.0;
  }
  return elliptic_k(m) * (1.0 - sum);
}

JacobiElliptic jacobi_elliptic(double u, double m) {
  require_parameter(m, true);
  if (!std::isfinite(u))
    throw InputError("elliptic argument u", std::to_string(u), "must be finite");
  if (m == 1.0) {  // A&S 16.15
    const double sech = 1.0 / std::cosh(u);
    return {std::tanh(u), sech, sech};
  }
  if (m == 0.0)  // A&S 16.13
    return {std::sin(u), std::cos(u), 1.0};
  const AgmScale scale = agm_scale(m);
  // A&S 16.4.2-3: phi_N = 2^N a_N u, phi_(n-1) = (phi_n + asin(c_n / a_n sin phi_n)) / 2.
  const int N = scale.steps;
  double phi = std::ldexp(scale.a[N] * u, N);
  for (int n = N; n >= 1; --n) {
    phi = 0.5 * (phi + std::asin(scale.c[n] / scale.a[n] * std::sin(phi)));
  }
  // sn = sin phi_0, cn = cos phi_0 (A&S 16.4.4); dn = sqrt(1 - m sn^2) (A&S 16.9.2; dn > 0
  // for real u), which stays accurate where the form cos phi_0 / cos(phi_1 - phi_0) is 0 / 0.
  const double sn = std::sin(phi);
  return {sn, std::cos(phi), std::sqrt(1.0 - m * sn * sn)};
}

}  // namespace mps::waves
