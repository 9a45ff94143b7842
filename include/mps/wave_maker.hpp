/// @brief Wave theory for a piston wave maker: first-order cnoidal waves, solitary waves and
/// Goring's piston stroke (docs/waves.md has the formulas and their sources).
#pragma once

#include "mps/scene.hpp"

namespace mps {

/// A first-order cnoidal wave (Korteweg & de Vries 1895; Wiegel 1960; Svendsen 2006, ch. 10)
/// of height H and period T in depth h: eta(x, t) = eta_t + H cn^2(2 K(m) (x / L - t / T) | m).
struct CnoidalWave {
  double height = 0.0;      ///< H [m]
  double period = 0.0;      ///< T [s]
  double depth = 0.0;       ///< h [m]
  double parameter = 0.0;   ///< elliptic parameter m = k^2, from T = L(m) / c(m)
  double wavelength = 0.0;  ///< L = sqrt(16 m h^3 / (3 H)) K(m) [m]
  double celerity = 0.0;    ///< c = sqrt(g h (1 + H / h (2 / m - 1 - 3 E / (m K)))) [m/s]
  double trough = 0.0;      ///< eta_t = H / m (1 - m - E / K): trough below the mean level [m]
  double ursell = 0.0;      ///< U = H L^2 / h^3 = 16 m K^2 / 3
  /// Speed of the wave relative to the water at its troughs: c h / (h + eta_t) = c - u_t, with
  /// u_t = c eta_t / (h + eta_t) < 0 the depth-averaged velocity under a trough (mass flux in
  /// the wave's frame). A single wave runs into still water at its trough level at this speed.
  double single_wave_celerity = 0.0;

  /// H cn^2(2 K (phase - 1/2) | m): elevation above the trough at phase (x / L - t / T
  /// measured from a trough), 0 at phase 0 and 1, H at the crest (phase 1/2).
  double elevation_above_trough(double phase) const;
};

/// Solves T = L(m) / c(m) for m in [1/2, 1) (bisection in log(1 - m)). Throws InputError for a
/// non-positive height, period, depth or gravity, or a wave that has no cnoidal solution.
CnoidalWave cnoidal_wave(double height, double period, double depth, double gravity);

/// The piston stroke of Goring's method (Goring 1978): dX/dt = c eta(X, t) / (h + eta(X, t)),
/// the wave's depth-averaged velocity at the piston face, integrated by RK4 and sampled every
/// `sample_interval` seconds along axis 0.
/// - cnoidal: a single wave, one period of the profile from trough to trough, raised so that
///   its troughs lie at the still-water level, in water at rest: eta = H cn^2(...) above the
///   still water, travelling at CnoidalWave::single_wave_celerity (the water ahead of a single
///   wave is its trough water, at rest). The piston starts and ends at rest and moves forward
///   once, by the wave's volume over the depth.
/// - solitary: eta = H sech^2(k (c t - x)), k = sqrt(3 H / (4 h^3)), c = sqrt(g (h + H)),
///   from eta = 0.001 H before the crest to 0.001 H after it.
/// The piston rests before wave.start_time and after the wave has passed.
template <int Dim>
PrescribedMotion<Dim> piston_motion(const PistonWave& wave, double gravity,
                                    double sample_interval = 1e-3);

/// Displacement and velocity of a tabulated motion at time t (linear between samples; at rest
/// outside the table, as PrescribedMotion documents).
template <int Dim>
struct MotionState {
  Vec<Dim> displacement{};
  Vec<Dim> velocity{};
};
template <int Dim>
MotionState<Dim> motion_at(const PrescribedMotion<Dim>& motion, double t);

}  // namespace mps
