/// @brief Complete elliptic integrals and Jacobi elliptic functions of parameter m = k^2
/// (Abramowitz & Stegun 1964, ch. 16 and 17), by the arithmetic-geometric mean.
#pragma once

namespace mps::waves {

/// K(m) = int_0^{pi/2} dtheta / sqrt(1 - m sin^2 theta), 0 <= m < 1 (A&S 17.6: pi / (2 a_N)).
double elliptic_k(double m);

/// E(m) = int_0^{pi/2} sqrt(1 - m sin^2 theta) dtheta, 0 <= m <= 1
/// (A&S 17.6: K(m) (1 - sum_n 2^(n-1) c_n^2)).
double elliptic_e(double m);

/// sn(u|m), cn(u|m), dn(u|m).
struct JacobiElliptic {
  double sn = 0.0;
  double cn = 1.0;
  double dn = 1.0;
};

/// Jacobi elliptic functions, 0 <= m <= 1, by the AGM scale of A&S 16.4 (descending Landen
/// transformation); m = 1 gives the limit tanh, sech, sech (A&S 16.15).
JacobiElliptic jacobi_elliptic(double u, double m);

}  // namespace mps::waves
