// Elliptic integrals and functions against tabulated values (Abramowitz & Stegun 1964, tables
// 17.1 and 16.x), identities and limits; the cnoidal wave's dispersion; Goring's piston stroke
// against the mass balance.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "mps/error.hpp"
#include "mps/wave_maker.hpp"
#include "waves/elliptic.hpp"

using mps::waves::elliptic_e;
using mps::waves::elliptic_k;
using mps::waves::jacobi_elliptic;

TEST_CASE("Complete elliptic integrals match tabulated values", "[waves]") {
  // A&S 17.3.11 / table 17.1: K(0) = E(0) = pi/2, K(0.5) = 1.8540746773013719,
  // E(0.5) = 1.3506438810476755, K(0.9) = 2.5780921133481733, E(0.9) = 1.1047747327040734.
  CHECK(elliptic_k(0.0) == Approx(std::numbers::pi / 2).epsilon(1e-15));
  CHECK(elliptic_e(0.0) == Approx(std::numbers::pi / 2).epsilon(1e-15));
  CHECK(elliptic_k(0.5) == Approx(1.8540746773013719).epsilon(1e-14));
  CHECK(elliptic_e(0.5) == Approx(1.3506438810476755).epsilon(1e-14));
  CHECK(elliptic_k(0.9) == Approx(2.5780921133481733).epsilon(1e-14));
  CHECK(elliptic_e(0.9) == Approx(1.1047747327040734).epsilon(1e-14));
  CHECK(elliptic_e(1.0) == 1.0);
  // Legendre's relation (A&S 17.3.13): E K' + E' K - K K' = pi / 2, with K' = K(1 - m).
  for (double m : {0.1, 0.3, 0.7, 0.99}) {
    const double legendre = elliptic_e(m) * elliptic_k(1 - m) + elliptic_e(1 - m) * elliptic_k(m) -
                            elliptic_k(m) * elliptic_k(1 - m);
    CHECK(legendre == Approx(std::numbers::pi / 2).epsilon(1e-13));
  }
  // Logarithmic singularity (A&S 17.3.26): K -> ln(4 / sqrt(1 - m)) as m -> 1.
  const double m_near_one = 1 - 1e-12;
  CHECK(elliptic_k(m_near_one) == Approx(std::log(4 / std::sqrt(1 - m_near_one))).epsilon(1e-10));
  CHECK_THROWS_AS(elliptic_k(1.0), mps::InputError);
  CHECK_THROWS_AS(elliptic_k(-0.1), mps::InputError);
}

TEST_CASE("Jacobi elliptic functions match known values and identities and limits", "[waves]") {
  // sn(K) = 1, cn(K) = 0, dn(K) = sqrt(1 - m) (A&S 16.5).
  for (double m : {0.2, 0.5, 0.9, 0.999}) {
    const auto at_k = jacobi_elliptic(elliptic_k(m), m);
    CHECK(at_k.sn == Approx(1.0).epsilon(1e-12));
    CHECK(std::abs(at_k.cn) < 1e-7);
    CHECK(at_k.dn == Approx(std::sqrt(1 - m)).epsilon(1e-7));
  }
  // sn(K/2) = 1 / sqrt(1 + sqrt(1 - m)) (A&S 16.5.2).
  const double m = 0.5;
  CHECK(jacobi_elliptic(elliptic_k(m) / 2, m).sn ==
        Approx(1 / std::sqrt(1 + std::sqrt(1 - m))).epsilon(1e-13));
  // sn(0.5 | 0.5), an independent evaluation (mpmath.ellipfun, 15 digits).
  CHECK(jacobi_elliptic(0.5, 0.5).sn == Approx(0.4707504736556572).epsilon(1e-12));
  for (double mm : {0.0, 0.3, 0.8, 0.99, 1.0}) {
    for (double u : {-2.0, 0.1, 0.7, 1.9, 4.0}) {
      const auto f = jacobi_elliptic(u, mm);
      CHECK(f.sn * f.sn + f.cn * f.cn == Approx(1.0).epsilon(1e-13));       // A&S 16.9.1
      CHECK(f.dn * f.dn + mm * f.sn * f.sn == Approx(1.0).epsilon(1e-12));  // A&S 16.9.2
    }
  }
  // Limits m -> 0: sin, cos; m -> 1: tanh, sech (A&S 16.13, 16.15).
  for (double u : {0.3, 1.2, 2.5}) {
    CHECK(jacobi_elliptic(u, 1e-12).sn == Approx(std::sin(u)).epsilon(1e-10));
    CHECK(jacobi_elliptic(u, 1e-12).cn == Approx(std::cos(u)).epsilon(1e-10));
    CHECK(jacobi_elliptic(u, 1 - 1e-12).sn == Approx(std::tanh(u)).epsilon(1e-9));
    CHECK(jacobi_elliptic(u, 1 - 1e-12).cn == Approx(1 / std::cosh(u)).epsilon(1e-9));
  }
}

TEST_CASE("First-order cnoidal wave: dispersion and mean level and solitary limit", "[waves]") {
  const double g = 9.81, H = 0.09, T = 1.5, h = 0.20;
  const mps::CnoidalWave wave = mps::cnoidal_wave(H, T, h, g);
  CHECK(wave.parameter > 0.0);
  CHECK(wave.parameter < 1.0);
  CHECK(wave.wavelength / wave.celerity == Approx(T).epsilon(1e-9));
  CHECK(wave.ursell == Approx(H * wave.wavelength * wave.wavelength / (h * h * h)).epsilon(1e-12));
  // A long wave: the celerity lies between the linear shallow-water sqrt(g h) (times the
  // small-amplitude correction) and the solitary sqrt(g (h + H)) (Svendsen 2006, fig. 10.6).
  CHECK(wave.celerity < std::sqrt(g * (h + H)));
  CHECK(wave.celerity > 0.9 * std::sqrt(g * h));
  // Relative to its trough water the wave is faster, still below the solitary limit.
  CHECK(wave.single_wave_celerity > wave.celerity);
  CHECK(wave.single_wave_celerity < std::sqrt(g * (h + H)));
  // The trough lies below the mean level, the crest above; the profile averages to the mean:
  // integral of eta_t + H cn^2 over one wavelength vanishes (midpoint rule).
  CHECK(wave.trough < 0.0);
  CHECK(wave.trough > -H);
  double mean = 0;
  const int samples = 20000;
  for (int k = 0; k < samples; ++k)
    mean += wave.trough + wave.elevation_above_trough((k + 0.5) / samples);
  CHECK(std::abs(mean / samples) < 1e-6 * H);
  CHECK(wave.elevation_above_trough(0.5) == Approx(H).epsilon(1e-12));
  CHECK(wave.elevation_above_trough(0.0) < 1e-12);
  // Longer periods approach the solitary wave: m -> 1 and c rises towards sqrt(g (h + H))
  // (slowly: the deficit goes as 1 / K(m), Svendsen 2006, eq. 10.45).
  const mps::CnoidalWave longer = mps::cnoidal_wave(H, 2 * T, h, g);
  const mps::CnoidalWave longest = mps::cnoidal_wave(H, 3 * T, h, g);
  CHECK(longer.parameter > wave.parameter);
  CHECK(longest.parameter > 1 - 1e-6);
  CHECK(wave.celerity < longer.celerity);
  CHECK(longer.celerity < longest.celerity);
  CHECK(longest.celerity < std::sqrt(g * (h + H)));
  CHECK_THROWS_AS(mps::cnoidal_wave(-H, T, h, g), mps::InputError);
}

TEST_CASE("Goring's piston stroke balances the wave's volume", "[waves]") {
  const double g = 9.81, h = 0.20;
  for (auto theory : {mps::PistonWave::Theory::cnoidal, mps::PistonWave::Theory::solitary}) {
    mps::PistonWave wave{theory, 0.09, 1.5, h, 0.25};
    const auto motion = mps::piston_motion<2>(wave, g, 1e-4);
    REQUIRE(motion.time.size() > 100);
    CHECK(motion.time.front() == Approx(0.25));
    CHECK(motion.velocity.front()[0] < 1e-3);  // starts (nearly) at rest
    CHECK(motion.velocity.back()[0] == 0.0);   // ends at rest
    double stroke = motion.displacement.back()[0];
    // Mass balance at the piston face, (h + eta) dX = c eta dt (Goring 1978), with the phase
    // dtheta = dt / T - dX / (c T): integrated, h X = c T integral of eta dtheta, the volume of
    // the wave above the still water. The stroke times the depth is the wave's volume.
    double wave_volume = 0;
    if (theory == mps::PistonWave::Theory::cnoidal) {
      const auto cnoidal = mps::cnoidal_wave(0.09, 1.5, h, g);
      // One period of the profile above the trough, over the single wave's length c_s T.
      const int samples = 20000;
      for (int k = 0; k < samples; ++k)
        wave_volume += cnoidal.elevation_above_trough((k + 0.5) / samples);
      wave_volume *= cnoidal.single_wave_celerity * cnoidal.period / samples;
    } else {
      // integral of H sech^2(k x) dx = 2 H / k (Boussinesq), k = sqrt(3 H / (4 h^3)), over the
      // generated part |k x| < acosh(sqrt(1000)) (sech^2 = 0.001): 2 H / k tanh(acosh(...)).
      wave_volume = 2 * 0.09 / std::sqrt(3 * 0.09 / (4 * h * h * h)) * std::sqrt(1 - 1e-3);
    }
    CHECK(stroke * h == Approx(wave_volume).epsilon(1e-4));
    // The piston's velocity is the derivative of its displacement.
    const std::size_t mid = motion.time.size() / 2;
    const double slope = (motion.displacement[mid + 1][0] - motion.displacement[mid - 1][0]) /
                         (motion.time[mid + 1] - motion.time[mid - 1]);
    CHECK(slope == Approx(motion.velocity[mid][0]).epsilon(1e-3));
    // Halfway through the table the interpolation returns the sample.
    const auto state = mps::motion_at<2>(motion, motion.time[mid]);
    CHECK(state.displacement[0] == Approx(motion.displacement[mid][0]));
    CHECK(mps::motion_at<2>(motion, 0.0).velocity[0] == 0.0);
    CHECK(mps::motion_at<2>(motion, 1e3).displacement[0] == Approx(stroke));
  }
}
