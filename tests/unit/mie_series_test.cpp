// SPDX-License-Identifier: Apache-2.0
// The Lorenz–Mie series (include/media/mie/mie.h) against an arbitrary-precision computation of its
// own (tests/mie_reference.py, mpmath; committed as tests/mie_reference_data.h and re-run live by
// the ctest test mie_reference_live), and the index-matched limit m → 1 (Rayleigh–Gans).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "media/errors.h"
#include "media/mie/mie.h"
#include "media/quadrature.h"
#include "mie_reference_data.h"
#include "test_util.h"

namespace media::mie {
namespace {

constexpr double kPi = 3.14159265358979323846;

using media::test::rel_err;  // (test_util.h)

std::string name(double n, double k, double x) {
  return "m = " + format_value(n) + " - " + format_value(k) + "i, x = " + format_value(x);
}

// 1e-10 relative in Q_ext, Q_sca, Q_back and g over the documented domain: the series' term
// count (media/mie/mie.h) leaves a truncation error ≲ 1e-12, and rounding in double grows with the number
// of terms (measured here: ≤ 3e-14 in Q_ext, Q_sca, Q_abs, 2e-15 in g, and 5e-12 in Q_back at
// x = 1e4, a sum of ~1e4 alternating terms).  The table rows are converged to 1e-25
// and printed to 21 digits, so the bar is this code's error alone.  Q_abs likewise where k > 0
// (computed without cancellation, media/mie/mie.h), and exactly 0 where k = 0.
TEST(MieSeries, MatchesArbitraryPrecisionTable) {
  constexpr double tol = 1e-10;
  for (const mie_reference::Row& r : mie_reference::kRows) {
    SCOPED_TRACE(name(r.n, r.k, r.x));
    const Efficiencies e = compute_efficiencies({r.n, r.k}, r.x);
    EXPECT_LT(rel_err(e.q_ext, r.q_ext), tol) << e.q_ext << " vs " << r.q_ext;
    EXPECT_LT(rel_err(e.q_sca, r.q_sca), tol) << e.q_sca << " vs " << r.q_sca;
    EXPECT_LT(rel_err(e.q_back, r.q_back), tol) << e.q_back << " vs " << r.q_back;
    EXPECT_LT(rel_err(e.g, r.g), tol) << e.g << " vs " << r.g;
    if (r.k > 0.0) {
      EXPECT_LT(rel_err(e.q_abs, r.q_abs), tol) << e.q_abs << " vs " << r.q_abs;
    } else {
      EXPECT_EQ(e.q_abs, 0.0);
    }
  }
}

// The defect's own case, pinned: m = 1.5 − 0.1i, x = 2π; Q_back = 0.17073085166385146721
// (mpmath, 21 digits; scattnlay prints 0.17073085166).  One term short gave 0.17073085344.
TEST(MieSeries, BackscatterAtTwoPiIsConverged) {
  const Efficiencies e = compute_efficiencies({1.5, 0.1}, 2.0 * kPi);
  EXPECT_LT(rel_err(e.q_back, 0.170730851663851467209), 1e-10) << format_value(e.q_back);
}

// m = 1 exactly: the sphere is not there.  Every coefficient is exactly 0, so Q = 0, and g = 0,
// p = 1/(4π) by the documented convention, at every x (the two recurrences used to leave
// a_n ~ 1e-17 i for x ≥ 1, and g, p were then ratios of rounding noise: g = 0.5 at x = 1).
TEST(MieSeries, IndexMatchedSphereHasExactlyZeroCoefficients) {
  for (double x : {1e-12, 0.3, 1.0, 7.0, 100.0, 250.0, 1e4}) {
    SCOPED_TRACE("x = " + format_value(x));
    const Coefficients c = compute_coefficients({1.0, 0.0}, x);
    for (std::size_t i = 0; i < c.size(); ++i) {
      ASSERT_EQ(c.a[i], std::complex<double>(0.0)) << "a_" << i + 1;
      ASSERT_EQ(c.b[i], std::complex<double>(0.0)) << "b_" << i + 1;
    }
    const double mu[] = {1.0, 0.5, 0.0, -1.0};
    const SphereScattering s = compute_sphere({1.0, 0.0}, x, mu);
    EXPECT_EQ(s.q.q_ext, 0.0);
    EXPECT_EQ(s.q.q_sca, 0.0);
    EXPECT_EQ(s.q.q_abs, 0.0);
    EXPECT_EQ(s.q.q_back, 0.0);
    EXPECT_EQ(s.q.g, 0.0);
    for (double p : s.phase) EXPECT_EQ(p, 1.0 / (4.0 * kPi));
  }
}

// Rayleigh–Gans (Born) for |m − 1| ≪ 1 and |m − 1| x ≪ 1 (van de Hulst 1957 §7.2, Bohren &
// Huffman §6.1): S11 = (2/3)² |m − 1|² x⁶ G(u)² (1 + μ²)/2, G(u) = 3(sin u − u cos u)/u³,
// u = 2x sin(θ/2) = x √(2(1 − μ)), hence
//   Q_sca = (4/9) |m − 1|² x⁴ ∫ (1 + μ²) G² dμ,   g = ∫ μ (1 + μ²) G² dμ / ∫ (1 + μ²) G² dμ,
//   p(μ) = (1 + μ²) G² / (2π ∫ (1 + μ²) G² dμ),    Q_abs = (8/3) k x (a thin absorber).
// The integrand is entire in μ; Gauss–Legendre with 400 nodes (media::quad, proven in
// quadrature_test.cpp) integrates it to rounding for x ≤ 20.
struct RayleighGans {
  double q_sca_over_dm2, g;
  double norm;  // 2π ∫ (1 + μ²) G² dμ
};

double rg_g_of_u(double u) {
  if (u < 0.05) {  // the closed form cancels as u³/3; its series to u⁶ is good to 1e-17 here
    const double u2 = u * u;
    return 1.0 - u2 / 10.0 + u2 * u2 / 280.0 - u2 * u2 * u2 / 15120.0;
  }
  return 3.0 * (std::sin(u) - u * std::cos(u)) / (u * u * u);
}

double rg_unnormalised(double x, double mu) {
  const double G = rg_g_of_u(x * std::sqrt(2.0 * (1.0 - mu)));
  return (1.0 + mu * mu) * G * G;
}

RayleighGans rayleigh_gans(double x) {
  const auto rule = media::quad::gauss_legendre(400);
  double i0 = 0.0, i1 = 0.0;
  for (std::size_t j = 0; j < rule.x.size(); ++j) {
    const double f = rg_unnormalised(x, rule.x[j]);
    i0 += rule.w[j] * f;
    i1 += rule.w[j] * rule.x[j] * f;
  }
  return {4.0 / 9.0 * x * x * x * x * i0, i1 / i0, 2.0 * kPi * i0};
}

// m = 1 ± 1e-12 and 1 − 1e-12 i must be Rayleigh–Gans: the corrections are O(|m − 1| x) ≤ 2e-11
// relative here, so 1e-9 is the bar (phase: relative to its peak, as G has zeros).  Before the
// coefficients were formed with the factor m − 1 explicit, a_n and b_n had relative precision
// ε/|m − 1| ≈ 1e-4 there, and g, Q_sca, p missed this by orders of magnitude.  The same holds on
// the far side of 1 and for an absorbing index: the limit is continuous.
TEST(MieSeries, NearlyIndexMatchedSphereIsRayleighGans) {
  const RefractiveIndex indices[] = {{1.0 + 1e-12, 0.0}, {1.0 - 1e-12, 0.0}, {1.0, 1e-12}, {1.0 + 1e-9, 0.0}};
  for (const RefractiveIndex& m : indices) {
    // |m − 1| of the double actually passed (1 + 1e-12 rounds to 1 + 1.0000889e-12); n − 1 is exact.
    const double dm = std::hypot(m.n - 1.0, m.k);
    for (double x : {0.5, 1.0, 5.0, 20.0}) {
      SCOPED_TRACE(name(m.n, m.k, x));
      const RayleighGans rg = rayleigh_gans(x);
      std::vector<double> mu;
      for (int j = 0; j <= 40; ++j) mu.push_back(std::cos(kPi * j / 40.0));
      const SphereScattering s = compute_sphere(m, x, mu);
      const double tol = 1e-9 + 4.0 * dm * x;  // O(|m − 1| x) corrections, for 1e-9 at x = 20
      EXPECT_LT(rel_err(s.q.q_sca / (dm * dm), rg.q_sca_over_dm2), tol);
      EXPECT_LT(rel_err(s.q.g, rg.g), tol);
      double p_max = 0.0;
      for (double c : mu) p_max = std::max(p_max, rg_unnormalised(x, c) / rg.norm);
      for (std::size_t j = 0; j < mu.size(); ++j) {
        EXPECT_NEAR(s.phase[j], rg_unnormalised(x, mu[j]) / rg.norm, tol * p_max) << "mu = " << mu[j];
      }
      if (m.k > 0.0) {
        EXPECT_LT(rel_err(s.q.q_abs, 8.0 / 3.0 * m.k * x), tol);
        EXPECT_LT(rel_err(s.q.q_ext, s.q.q_abs + s.q.q_sca), 1e-12);
      } else {
        EXPECT_EQ(s.q.q_abs, 0.0);
        EXPECT_LT(rel_err(s.q.q_ext, s.q.q_sca), 1e-9);  // optical theorem, with nothing to spare
      }
    }
  }
}

}  // namespace
}  // namespace media::mie
