// SPDX-License-Identifier: Apache-2.0
// Lorenz–Mie solver (include/media/mie/mie.h): published values (docs/references.md), an independent
// 40-digit evaluation, limits (Rayleigh, geometric optics, anomalous diffraction), energy and
// optical-theorem identities, size distributions, polydisperse averages, RGB reduction, errors.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "media/errors.h"
#include "media/mie/mie.h"
#include "media/quadrature.h"
#include "test_util.h"

namespace media::mie {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Bohren & Huffman's example sphere: r = 0.525 µm at λ = 0.6328 µm, x = 5.21282 (docs/references.md
// prints 5.213; the published digits belong to the exact ratio, and x = 5.213 misses them by 1e-4).
const double kBhX = 2.0 * kPi * 0.525 / 0.6328;

// Gauss–Legendre on [−1, 1] from media::quad (its exactness for degree ≤ 2n − 1 is proven in
// tests/quadrature_test.cpp, so it is an independent reference for the Mie solver).
using Rule = media::quad::GaussLegendreRule;
Rule gauss_legendre(int n) { return media::quad::gauss_legendre(n); }

using media::test::rel_err;  // (test_util.h)

// Published numbers are rounded to the digits shown: the computed value must round to them, i.e.
// lie within half a unit in the last printed place (plus 1e-12 for our own rounding).
void expect_published(double got, double published, double last_place, const char* what) {
  EXPECT_LE(std::abs(got - published), 0.5 * last_place + 1e-12)
      << what << ": got " << format_value(got) << ", published " << published;
}

// ---- Published values (docs/references.md) ------------------------------------------------------

TEST(MieReference, BohrenHuffmanSphere) {
  const Efficiencies e = compute_efficiencies({1.55, 0.0}, kBhX);
  expect_published(e.q_ext, 3.10543, 1e-5, "Qext");
  expect_published(e.q_sca, 3.10543, 1e-5, "Qsca");
  expect_published(e.g, 0.63314, 1e-5, "g");
  // BH appendix A prints QBACK = 2.92534 for this sphere (BH eq. 4.82 definition).
  expect_published(e.q_back, 2.92534, 1e-5, "Qback");
}

TEST(MieReference, WiscombeCases) {
  struct Case {
    RefractiveIndex m;
    double x, q_sca, q_sca_place, g, g_place;
  };
  const Case cases[] = {
      {{0.75, 0.0}, 10.0, 2.232265, 1e-6, 0.896473, 1e-6},
      {{1.5, 1.0}, 1.0, 0.6634538, 1e-7, 0.192136, 1e-6},
      {{1.33, 1e-5}, 100.0, 2.096594, 1e-6, 0.868959, 1e-6},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("m = " + format_value(c.m.n) + " - " + format_value(c.m.k) + "i, x = " + format_value(c.x));
    const Efficiencies e = compute_efficiencies(c.m, c.x);
    expect_published(e.q_sca, c.q_sca, c.q_sca_place, "Qsca");
    expect_published(e.g, c.g, c.g_place, "g");
  }
}

TEST(MieReference, BohrenHuffmanAngularTable) {
  const double deg[] = {0.0, 9.0, 18.0, 36.0, 90.0, 180.0};
  const double want[] = {1.0, 0.785390, 0.356897, 0.0355355, 0.0124601, 0.0383189};
  const double place[] = {0.0, 1e-6, 1e-6, 1e-7, 1e-7, 1e-7};
  std::vector<double> mu;
  for (double d : deg) mu.push_back(std::cos(d * kPi / 180.0));
  const SphereScattering s = compute_sphere({1.55, 0.0}, kBhX, mu);
  for (int i = 1; i < 6; ++i) {
    expect_published(s.s11[i] / s.s11[0], want[i], place[i], ("S11 ratio at " + format_value(deg[i])).c_str());
  }
}

// ---- Independent 40-digit evaluation ---------------------------------------------------------------
//
// Reference values from mpmath (mp.dps = 40) with ψ_n, χ_n, ψ_n(mx) taken directly from
// mp.besselj / mp.bessely of half-integer order (no recurrences), D_n = ψ_{n−1}/ψ_n − n/z, and the
// same n − ik, ξ = ψ + iχ convention and sums as media/mie/mie.h, truncated at N = ⌊x + 4.05 x^{1/3} + 2⌋ + 30.
// Observed agreement is ≤ 3e-14 relative (S11 at backscatter of the 10 − 10i sphere: 7e-15);
// the 1e-12 bar leaves a 30× margin for other compilers' libm.

TEST(MieReference, AgreesWithExtendedPrecision) {
  struct Case {
    RefractiveIndex m;
    double x;
    std::size_t n;
    double q_ext, q_sca, q_abs, q_back, g, s11_03, s11_m07;
    std::complex<double> s1_m07;
  };
  const Case cases[] = {
      {{1.33, 1e-9}, 30.0, 74, 1.998409854365872, 1.9984097378853609, 1.164805111010418e-7,
       0.39595789169395814, 0.8269386761488429, 62.852488783835909, 34.862546522133213,
       {-5.7984178928568816, -3.820634269296247}},
      {{10.0, 10.0}, 20.0, 62, 2.1486239887187771, 1.8932267019300132, 0.25539728678876391,
       0.82964267778610617, 0.55734833476159379, 92.520043963347873, 81.361835590225698,
       {-7.1100189736811445, -5.7561608926966083}},
      {{1.05, 0.0}, 80.0, 129, 1.6353678129594158, 1.6353678129594158, 0.0, 0.0023204714446154695,
       0.98144353735662358, 50.637846385051697, 2.158974405016362,
       {0.31466460305812116, -0.47892987608669247}},
  };
  constexpr double tol = 1e-12;
  for (const Case& c : cases) {
    SCOPED_TRACE("x = " + format_value(c.x));
    const Coefficients co = compute_coefficients(c.m, c.x, c.n);
    const Efficiencies e = efficiencies_from(co);
    EXPECT_LT(rel_err(e.q_ext, c.q_ext), tol);
    EXPECT_LT(rel_err(e.q_sca, c.q_sca), tol);
    if (c.q_abs == 0.0) {
      EXPECT_EQ(e.q_abs, 0.0);
    } else {
      // 1.16e-7 out of Q_ext ≈ 2: Q_ext − Q_sca would only be good to ~2e-9 relative here.
      EXPECT_LT(rel_err(e.q_abs, c.q_abs), tol);
    }
    EXPECT_LT(rel_err(e.q_back, c.q_back), tol);
    EXPECT_LT(rel_err(e.g, c.g), tol);
    const double mu[] = {0.3, -0.7};
    const Amplitudes s = amplitudes_from(co, mu);
    EXPECT_LT(rel_err(0.5 * (std::norm(s.s1[0]) + std::norm(s.s2[0])), c.s11_03), tol);
    EXPECT_LT(rel_err(0.5 * (std::norm(s.s1[1]) + std::norm(s.s2[1])), c.s11_m07), tol);
    EXPECT_LT(std::abs(s.s1[1] - c.s1_m07) / std::abs(c.s1_m07), tol);
  }
}

// ---- Limits -----------------------------------------------------------------------------------------

// Rayleigh: Q_sca = (8/3) x⁴ |K|² (1 + (6/5) x² Re((m²−2)/(m²+2)) + …), Q_abs = −4x Im K (1 + O(x²))
// with K = (m²−1)/(m²+2) (Im K < 0 for m = n − ik), g = O(x²), p → 3(1 + μ²)/(16π).  The next
// terms are ≤ 1.2 x² |(m² − 2)/(m² + 2)| ≲ x² relative here, so 3x² is a safe bar; at x = 1e-3 it
// is 3e-6, which a wrong prefactor, power or sign could not meet.
TEST(MieLimits, Rayleigh) {
  const RefractiveIndex ms[] = {{1.33, 0.0}, {1.5, 0.01}, {1.7, 0.37}};
  for (const RefractiveIndex m : ms) {
    for (double x : {1e-2, 1e-3}) {
      SCOPED_TRACE("n = " + format_value(m.n) + ", k = " + format_value(m.k) + ", x = " + format_value(x));
      const std::complex<double> mm = m.value() * m.value();
      const std::complex<double> K = (mm - 1.0) / (mm + 2.0);
      const double bar = 3.0 * x * x;
      const double mu[] = {1.0, 0.61, 0.0, -0.37, -1.0};
      const SphereScattering s = compute_sphere(m, x, mu);
      EXPECT_LT(rel_err(s.q.q_sca, 8.0 / 3.0 * std::pow(x, 4) * std::norm(K)), bar);
      if (m.k > 0.0) {
        EXPECT_LT(rel_err(s.q.q_abs, -4.0 * x * K.imag()), bar);
      }
      EXPECT_LT(std::abs(s.q.g), x * x);
      for (std::size_t j = 0; j < 5; ++j) {
        EXPECT_LT(rel_err(s.phase[j], 3.0 * (1.0 + mu[j] * mu[j]) / (16.0 * kPi)), bar) << "mu = " << mu[j];
      }
    }
  }
}

TEST(MieLimits, TinySizeParameterStaysExact) {
  // At x = 1e-12 the Rayleigh formula is exact to 1e-24; the series must still deliver it (the
  // naive ψ_1 = sin x/x − cos x would be pure rounding noise here).
  const double x = kMinSizeParameter;
  const RefractiveIndex m{1.33, 1e-3};
  const std::complex<double> mm = m.value() * m.value();
  const std::complex<double> K = (mm - 1.0) / (mm + 2.0);
  const double mu[] = {1.0, 0.0, -1.0};
  const SphereScattering s = compute_sphere(m, x, mu);
  EXPECT_LT(rel_err(s.q.q_sca, 8.0 / 3.0 * std::pow(x, 4) * std::norm(K)), 1e-12);
  EXPECT_LT(rel_err(s.q.q_abs, -4.0 * x * K.imag()), 1e-12);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(rel_err(s.phase[j], 3.0 * (1.0 + mu[j] * mu[j]) / (16.0 * kPi)), 1e-12);
  }
  // Far more terms than needed: χ_n overflows, the surplus a_n, b_n (~x^{2n+1}) are 0, not NaN.
  const Efficiencies e = efficiencies_from(compute_coefficients(m, x, 200));
  EXPECT_EQ(e.q_sca, s.q.q_sca);
  EXPECT_EQ(e.q_ext, s.q.q_ext);
}

// m = 1 is an index-matched (invisible) sphere: nothing scatters; the result must stay finite,
// with the documented g = 0 / isotropic p if Q_sca is exactly 0 and rounding-level Q otherwise.
TEST(MieLimits, IndexMatchedSphereIsInvisible) {
  for (double x : {0.3, 7.0, 250.0}) {
    const double mu[] = {1.0, 0.0, -1.0};
    const SphereScattering s = compute_sphere({1.0, 0.0}, x, mu);
    EXPECT_LT(s.q.q_ext, 1e-13) << "x = " << x;
    EXPECT_LT(s.q.q_sca, 1e-13) << "x = " << x;
    EXPECT_EQ(s.q.q_abs, 0.0);
    EXPECT_TRUE(std::isfinite(s.q.g));
    for (double p : s.phase) EXPECT_TRUE(std::isfinite(p) && p >= 0.0);
  }
}

// Geometric optics: Q_ext → 2 (extinction paradox) with an edge correction ≈ 2 x^{-2/3}·O(1)
// (van de Hulst 1957 §17), 0.004 at x = 1e4; Q_abs of a strongly absorbing sphere → 1 − (mean
// Fresnel reflectance).  Bars: Q_ext ∈ [2, 2.02].
TEST(MieLimits, LargeSphereExtinctionParadox) {
  std::vector<double> mu(1000);
  for (int i = 0; i < 1000; ++i) mu[i] = std::cos(kPi * i / 999.0);
  for (const RefractiveIndex m : {RefractiveIndex{1.33, 1e-5}, RefractiveIndex{1.5, 1.0}, RefractiveIndex{0.75, 0.0}}) {
    SCOPED_TRACE("n = " + format_value(m.n) + ", k = " + format_value(m.k));
    const auto t0 = std::chrono::steady_clock::now();
    const SphereScattering s = compute_sphere(m, 1e4, mu);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_GE(s.q.q_ext, 2.0);
    EXPECT_LE(s.q.q_ext, 2.02);
    EXPECT_EQ(s.q.n_terms, series_terms(1e4));
    for (std::size_t j = 0; j < mu.size(); ++j) {
      ASSERT_TRUE(std::isfinite(s.phase[j]) && s.phase[j] > 0.0) << "mu = " << mu[j];
    }
    EXPECT_TRUE(std::isfinite(s.q.g) && std::isfinite(s.q.q_back) && std::isfinite(s.q.q_abs));
    // Optical theorem at N ≈ 1e4 terms.
    EXPECT_LT(rel_err(4.0 / 1e8 * s.s1[0].real(), s.q.q_ext), 1e-12);
#ifdef NDEBUG
    EXPECT_LT(seconds, 1.0) << "x = 1e4 with 1000 angles (measured ~0.05 s at -O2)";
#else
    EXPECT_LT(seconds, 30.0) << "unoptimised build";
#endif
  }
}

// van de Hulst's anomalous diffraction (same e^{+iωt}, m = n − ik convention as this module):
// S(0) = x² K(iρ), K(w) = 1/2 + e^{−w}/w + (e^{−w} − 1)/w², ρ = 2x(m − 1).  Its error is
// O(|m − 1|) + O(x^{-2/3}); for m = 1.01 and x ≥ 30 that is ≤ 2 %.  Checks the sign convention of
// the amplitudes (BH's e^{−iωt} would flip Im S(0)), including the sign change between ρ = 0.6 and 6.
TEST(MieLimits, AnomalousDiffractionForwardAmplitude) {
  for (double x : {30.0, 100.0, 300.0}) {
    const double mu[] = {1.0};
    const SphereScattering s = compute_sphere({1.01, 0.0}, x, mu);
    const std::complex<double> w(0.0, 2.0 * x * 0.01);
    const std::complex<double> adt = x * x * (0.5 + std::exp(-w) / w + (std::exp(-w) - 1.0) / (w * w));
    EXPECT_LT(std::abs(s.s1[0] - adt) / std::abs(adt), 0.02) << "x = " << x;
    EXPECT_EQ(std::signbit(s.s1[0].imag()), std::signbit(adt.imag())) << "x = " << x;
  }
}

// ---- Identities that hold for every sphere -----------------------------------------------------------

struct Sphere {
  RefractiveIndex m;
  double x;
};
const Sphere kSpheres[] = {
    {{1.55, 0.0}, kBhX}, {{0.75, 0.0}, 10.0},   {{1.5, 1.0}, 1.0},      {{1.33, 1e-5}, 100.0},
    {{1.05, 0.0}, 80.0}, {{10.0, 10.0}, 20.0},  {{1.33, 0.0}, 0.05},    {{0.2, 3.1}, 7.3},
    {{1.33, 1e-9}, 1000.0}, {{2.41, 0.013}, 0.37}, {{1.0001, 0.0}, 12.7}, {{1.59, 0.0}, 3000.0},
};

std::string name(const Sphere& s) {
  return "m = " + format_value(s.m.n) + " - " + format_value(s.m.k) + "i, x = " + format_value(s.x);
}

// S11 is a polynomial of degree ≤ 2N in μ (π_n has degree n − 1, τ_n degree n), so Gauss–Legendre
// with N + 2 points integrates p and μp exactly; what is left is rounding.  Two parts: the sum of
// positive terms (≲ 1e-14), and the forward peak of width Δμ ~ 1/x², where one ulp of a node
// (whose 1 − z² also cancels in the weight) moves p by ~x² ε relative (media/mie/mie.h, "Conditioning in
// μ"); the peak holds a fraction of the power, measured ~0.01 x² ε in total.  Bar:
// 1e-12 + 0.1 x² ε.
TEST(MieIdentities, PhaseIsNormalisedAndItsMeanCosineIsG) {
  for (const Sphere& sp : kSpheres) {
    SCOPED_TRACE(name(sp));
    const std::size_t n = series_terms(sp.x);
    const Rule r = gauss_legendre(static_cast<int>(n) + 2);
    const SphereScattering s = compute_sphere(sp.m, sp.x, r.x);
    double norm = 0.0, mean = 0.0;
    for (std::size_t j = 0; j < r.x.size(); ++j) {
      norm += 2.0 * kPi * r.w[j] * s.phase[j];
      mean += 2.0 * kPi * r.w[j] * r.x[j] * s.phase[j];
    }
    const double bar = 1e-12 + 0.1 * sp.x * sp.x * std::numeric_limits<double>::epsilon();
    EXPECT_NEAR(norm, 1.0, bar);
    EXPECT_NEAR(mean, s.q.g, bar);
  }
}

// Optical theorem Q_ext = (4/x²) Re S(0); S1(0) = S2(0); Q_back = 4|S1(π)|²/x²; S1(π) = −S2(π);
// Q_ext = Q_sca + Q_abs.  Each side is computed by a different sum (coefficients vs the π_n, τ_n
// recurrences; Q_abs from the Wronskian form), so agreement to rounding (1e-12) tests both.
TEST(MieIdentities, OpticalTheoremBackscatterAndEnergyBalance) {
  for (const Sphere& sp : kSpheres) {
    SCOPED_TRACE(name(sp));
    const double mu[] = {1.0, -1.0};
    const SphereScattering s = compute_sphere(sp.m, sp.x, mu);
    const double x2 = sp.x * sp.x;
    EXPECT_LT(rel_err(4.0 / x2 * s.s1[0].real(), s.q.q_ext), 1e-12);
    EXPECT_LT(std::abs(s.s1[0] - s.s2[0]), 1e-12 * std::abs(s.s1[0]));
    EXPECT_LT(rel_err(4.0 / x2 * std::norm(s.s1[1]), s.q.q_back), 1e-11);
    EXPECT_LT(std::abs(s.s1[1] + s.s2[1]), 1e-12 * std::abs(s.s1[0]));
    EXPECT_LT(rel_err(s.q.q_sca + s.q.q_abs, s.q.q_ext), 1e-12);
    EXPECT_GE(s.q.q_abs, 0.0);
    EXPECT_GT(s.q.q_sca, 0.0);
  }
}

// For real m, |a_n − ½| = ½ exactly, so Re a_n = |a_n|² and Q_ext = Q_sca; Q_abs is exactly zero
// (Im A_n = 0).  1e-13 covers the rounding of sums of up to 1e4 terms of one sign.
TEST(MieIdentities, NonAbsorbingSphereDoesNotAbsorb) {
  for (double x : {0.013, 0.7, kBhX, 100.0, 1000.0, 1e4}) {
    for (double n : {0.75, 1.33, 2.0}) {
      const Efficiencies e = compute_efficiencies({n, 0.0}, x);
      EXPECT_EQ(e.q_abs, 0.0) << "n = " << n << ", x = " << x;
      EXPECT_LT(rel_err(e.q_ext, e.q_sca), 1e-13) << "n = " << n << ", x = " << x;
    }
  }
}

// N_stop: the neglected terms (checked with 40 more) change the quadratic quantities (Q_sca, g)
// at rounding level, the linear ones (Q_ext of absorbing spheres, Q_back) within the bounds
// stated in media/mie/mie.h (4e-8, 1e-5 worst measured; bars 1e-7, 2e-5).
TEST(MieIdentities, WiscombeTermCountIsConverged) {
  for (const Sphere& sp : kSpheres) {
    SCOPED_TRACE(name(sp));
    const Coefficients c1 = compute_coefficients(sp.m, sp.x);
    const Coefficients c2 = compute_coefficients(sp.m, sp.x, c1.size() + 40);
    EXPECT_EQ(c1.size(), series_terms(sp.x));
    const Efficiencies e1 = efficiencies_from(c1), e2 = efficiencies_from(c2);
    EXPECT_LT(rel_err(e1.q_sca, e2.q_sca), 1e-13);
    EXPECT_NEAR(e1.g, e2.g, 2e-12);
    EXPECT_LT(rel_err(e1.q_ext, e2.q_ext), 1e-7);
    EXPECT_LT(rel_err(e1.q_back, e2.q_back), 2e-5);
    // The term count of media/mie/mie.h is chosen for 1e-10 in Q_ext, Q_sca, Q_back and g (truncation
    // ≲ 1e-12, measured): 40 more terms change none of them by more than that.
    EXPECT_LT(rel_err(e1.q_ext, e2.q_ext), 1e-12);
    EXPECT_LT(rel_err(e1.q_back, e2.q_back), 1e-12);
    EXPECT_LT(std::abs(e1.g - e2.g), 1e-12 * std::abs(e2.g));
  }
}

TEST(MieIdentities, TermCountFormula) {
  // N = ⌊x + 7 x^{1/3} + 5⌋ (media/mie/mie.h).
  EXPECT_EQ(series_terms(1e-6), 5u);      // 1e-6 + 7·0.01 + 5 = 5.07
  EXPECT_EQ(series_terms(0.02), 6u);      // 0.02 + 7·0.2714 + 5 = 6.92
  EXPECT_EQ(series_terms(1.0), 13u);      // 1 + 7 + 5
  EXPECT_EQ(series_terms(8.0), 27u);      // 8 + 14 + 5
  EXPECT_EQ(series_terms(100.0), 137u);   // 100 + 7·4.6416 + 5 = 137.49
  EXPECT_EQ(series_terms(1e4), 10155u);   // 1e4 + 7·21.544 + 5 = 10155.8
}

// ---- Size distributions ---------------------------------------------------------------------------

const SizeDistribution kDistributions[] = {
    LogNormal{0.1, 1.8}, LogNormal{1.0, 1.5}, LogNormal{0.03, 2.5}, LogNormal{2.0, 1.07},
    Gamma{10.0, 0.1},    Gamma{0.37, 0.27},  Gamma{4.0, 0.01},     Gamma{1.0, 1e-6},
};

std::string name(const SizeDistribution& d) {
  if (const auto* l = std::get_if<LogNormal>(&d)) {
    return "log-normal r_g = " + format_value(l->median_radius_um) + ", sigma_g = " + format_value(l->geometric_std_dev);
  }
  const auto& g = std::get<Gamma>(d);
  return "gamma r_eff = " + format_value(g.effective_radius_um) + ", v_eff = " + format_value(g.effective_variance);
}

// ∫ n(r) dr = 1 by adaptive Gauss–Kronrod on n(e^u) e^u over u, independent of the library's
// quadrature; 1e-11 is the GK tolerance requested, with margin.
TEST(SizeDistribution, PdfIsNormalised) {
  for (const SizeDistribution& d : kDistributions) {
    SCOPED_TRACE(name(d));
    const double r_eff = effective_radius(d);
    const double lo = std::log(r_eff) - 40.0, hi = std::log(r_eff) + 6.0;
    const auto f = [&](double u) { return number_density_pdf(d, std::exp(u)) * std::exp(u); };
    // Breakpoints every 0.05 in u around the mode keep narrow distributions from being missed.
    double total = 0.0;
    double a = lo;
    for (double b = std::log(r_eff) - 2.0; b < hi; b += 0.05) {
      total += quad::gauss_kronrod(f, a, b, 1e-13, 1e-300, 4000).value;
      a = b;
    }
    total += quad::gauss_kronrod(f, a, hi, 1e-13, 1e-300, 4000).value;
    EXPECT_NEAR(total, 1.0, 1e-11);
  }
}

TEST(SizeDistribution, PdfMatchesPublishedForms) {
  // Hansen & Travis 1974 eq. 2.56, evaluated literally (fine for moderate κ): κ = 5.7 takes the
  // direct lgamma branch of the library, κ = 18 its Stirling-series branch.  The literal form
  // loses ~κ ε relative in pow/exp, so 1e-12.
  for (const double b : {0.13, 0.05}) {
    const double a = 3.7;
    const Gamma g{a, b};
    for (double r : {0.5, 2.0, 3.7, 6.1, 11.0}) {
      const double c = std::pow(a * b, (2.0 * b - 1.0) / b) / std::tgamma((1.0 - 2.0 * b) / b);
      const double want = c * std::pow(r, (1.0 - 3.0 * b) / b) * std::exp(-r / (a * b));
      EXPECT_LT(rel_err(number_density_pdf(g, r), want), 1e-12) << "b = " << b << ", r = " << r;
    }
  }
  const Gamma g{3.7, 0.13};
  const LogNormal l{0.42, 1.63};
  for (double r : {0.05, 0.42, 1.3}) {
    const double s = std::log(1.63);
    const double z = std::log(r / 0.42) / s;
    const double want = std::exp(-0.5 * z * z) / (std::sqrt(2.0 * kPi) * r * s);
    EXPECT_LT(rel_err(number_density_pdf(l, r), want), 1e-13) << "r = " << r;
  }
  EXPECT_EQ(number_density_pdf(g, 0.0), 0.0);
}

// The radius nodes: Σw = 1 − (≤ 2 tail_mass = 2e-12), and the moments r_eff = <r³>/<r²>,
// v_eff = <(r − r_eff)² r²>/(r_eff² <r²>) equal the closed forms (for the log-normal
// r_eff = r_g e^{5s²/2}, v_eff = e^{s²} − 1; for the gamma they are its parameters).  The bar
// 1e-9 is set by the upper cut, which is placed for r⁴ weighting while v_eff uses r⁴ too.
TEST(SizeDistribution, QuadratureReproducesMoments) {
  for (const SizeDistribution& d : kDistributions) {
    SCOPED_TRACE(name(d));
    const std::vector<RadiusNode> nodes = radius_quadrature(d, 0.55);
    double s0 = 0.0, s2 = 0.0, s3 = 0.0;
    for (const RadiusNode& n : nodes) {
      s0 += n.weight;
      s2 += n.weight * n.radius_um * n.radius_um;
      s3 += n.weight * n.radius_um * n.radius_um * n.radius_um;
    }
    const double r_eff = s3 / s2;
    double s4 = 0.0;
    for (const RadiusNode& n : nodes) {
      s4 += n.weight * n.radius_um * n.radius_um * (n.radius_um - r_eff) * (n.radius_um - r_eff);
    }
    EXPECT_NEAR(s0, 1.0, 3e-12);
    EXPECT_LT(rel_err(r_eff, effective_radius(d)), 1e-9);
    EXPECT_LT(rel_err(s4 / (r_eff * r_eff * s2), effective_variance(d)), 1e-7);
  }
}

// ---- Polydisperse --------------------------------------------------------------------------------

// A log-normal of σ_g = 1 + 1e-6 is a delta at r_g up to O(s²) = 1e-12 relative (times x²|Q''/Q|
// ≲ 30 here), so 1e-9 is generous.  A gamma with v_eff = b has relative width √b and its
// cross-section-weighted radius differs from r_eff by O(b): errors b·(|d ln p/d ln x| +
// |d² ln p/d ln x²|), where the second derivative of p at fixed angles reaches ~1e2 (measured: b =
// 1e-8 gave 1.2e-6).  With b = 1e-10 the bar is 1e-7.
TEST(Polydisperse, NarrowDistributionIsMonodisperse) {
  const double lambda = 0.6328;
  const double mu[] = {1.0, 0.83, 0.2, -0.5, -1.0};
  const RefractiveIndex m{1.55, 0.0};
  const SphereScattering mono = compute_sphere(m, 2.0 * kPi * 0.525 / lambda, mu);
  struct Case {
    SizeDistribution d;
    double tol;
  };
  const Case cases[] = {{LogNormal{0.525, 1.000001}, 1e-9}, {Gamma{0.525, 1e-10}, 1e-7}};
  for (const Case& c : cases) {
    SCOPED_TRACE(name(c.d));
    const BulkScattering b = compute_polydisperse(c.d, m, lambda, 1e9, mu);
    double area = 0.0;
    for (const RadiusNode& n : radius_quadrature(c.d, lambda)) area += n.weight * kPi * n.radius_um * n.radius_um;
    EXPECT_LT(rel_err(b.c_sca_um2 / area, mono.q.q_sca), c.tol);
    EXPECT_LT(rel_err(b.c_ext_um2 / area, mono.q.q_ext), c.tol);
    EXPECT_NEAR(b.g, mono.q.g, c.tol);
    for (std::size_t j = 0; j < 5; ++j) EXPECT_LT(rel_err(b.phase[j], mono.phase[j]), c.tol) << "mu = " << mu[j];
    // Units: σ [1/m] = N [1/m³] · C [µm²] · 1e-12.
    EXPECT_LT(rel_err(b.sigma_s, 1e9 * b.c_sca_um2 * 1e-12), 1e-15);
    EXPECT_EQ(b.sigma_a, 0.0);
  }
}

// The averaged phase is a positive combination of polynomials of degree ≤ 2 N(r_max), so
// Gauss–Legendre with N(x_max) + 2 points integrates p and μp exactly, whatever the radius
// quadrature did: ∫ p dΩ = 1 and 2π∫ μ p dμ = g to rounding.
TEST(Polydisperse, PhaseIsNormalisedAndMeanCosineIsG) {
  const SizeDistribution ds[] = {LogNormal{0.3, 1.6}, Gamma{1.5, 0.2}};
  for (const SizeDistribution& d : ds) {
    SCOPED_TRACE(name(d));
    const double lambda = 0.55;
    const std::vector<RadiusNode> nodes = radius_quadrature(d, lambda);
    const double x_max = 2.0 * kPi * nodes.back().radius_um / lambda;
    const Rule r = gauss_legendre(static_cast<int>(series_terms(x_max)) + 2);
    const BulkScattering b = compute_polydisperse(d, {1.46, 3e-4}, lambda, 1e10, r.x);
    double norm = 0.0, mean = 0.0;
    for (std::size_t j = 0; j < r.x.size(); ++j) {
      norm += 2.0 * kPi * r.w[j] * b.phase[j];
      mean += 2.0 * kPi * r.w[j] * r.x[j] * b.phase[j];
    }
    EXPECT_NEAR(norm, 1.0, 1e-12);
    EXPECT_NEAR(mean, b.g, 1e-12);
    EXPECT_LT(rel_err(b.sigma_t, b.sigma_s + b.sigma_a), 1e-15);
    EXPECT_LT(rel_err(b.c_ext_um2, b.c_sca_um2 + b.c_abs_um2), 1e-12);
  }
}

// Convergence in max_dx (media/mie/mie.h's table).  Damped: an absorbing aerosol (m = 1.53 − 0.01i) converges
// spectrally; halving the default spacing changes C_sca by ~4e-6, g by ~2e-6, C_abs by 2e-5 (the
// resonances weigh more in absorption) and the phase by ~1e-4 (measured); bars 2.5–3×: 1e-5,
// 5e-5, 3e-4.  Undamped (k = 0): the change is ripple-sampling noise (measured 1e-4 in C and g,
// 4e-3 in the phase); bars 1e-3 and 2e-2 document that level.
TEST(Polydisperse, RadiusQuadratureIsConverged) {
  const SizeDistribution d = LogNormal{0.5, 1.5};
  std::vector<double> mu(91);
  for (int i = 0; i < 91; ++i) mu[i] = std::cos(kPi * i / 90.0);
  QuadratureOptions fine;
  fine.max_dx = 0.5 * QuadratureOptions{}.max_dx;
  struct Case {
    RefractiveIndex m;
    double c_bar, abs_bar, phase_bar;
  };
  for (const Case& c : {Case{{1.53, 1e-2}, 1e-5, 5e-5, 3e-4}, Case{{1.53, 0.0}, 1e-3, 0.0, 2e-2}}) {
    SCOPED_TRACE("k = " + format_value(c.m.k));
    const BulkScattering a = compute_polydisperse(d, c.m, 0.55, 1e9, mu);
    const BulkScattering b = compute_polydisperse(d, c.m, 0.55, 1e9, mu, fine);
    EXPECT_GT(b.n_nodes, a.n_nodes);
    EXPECT_LT(rel_err(a.c_sca_um2, b.c_sca_um2), c.c_bar);
    if (c.m.k > 0.0) {
      EXPECT_LT(rel_err(a.c_abs_um2, b.c_abs_um2), c.abs_bar);
    } else {
      EXPECT_EQ(a.c_abs_um2, 0.0);
    }
    EXPECT_NEAR(a.g, b.g, c.c_bar);
    for (std::size_t j = 0; j < mu.size(); ++j) {
      EXPECT_LT(rel_err(a.phase[j], b.phase[j]), c.phase_bar) << "mu = " << mu[j];
    }
  }
}

// Fog: droplets of r_eff = 10 µm are in the geometric-optics regime (x_eff ≈ 114), where
// Q_ext → 2 + O(x^{-2/3}) (≈ 2.08 here), so <C_ext>/<πr²> ∈ [2, 2.15]; water droplets are
// forward scattering with g ≈ 0.86 (Hansen & Travis 1974 Fig. 13 range 0.8–0.9).
TEST(Polydisperse, FogDropletsAreGeometric) {
  const SizeDistribution d = Gamma{10.0, 0.1};
  const double mu[] = {1.0, -1.0};
  const BulkScattering b = compute_polydisperse(d, water_refractive_index(0.55), 0.55, 1e8, mu);
  double area = 0.0;
  for (const RadiusNode& n : radius_quadrature(d, 0.55)) area += n.weight * kPi * n.radius_um * n.radius_um;
  EXPECT_GE(b.c_ext_um2 / area, 2.0);
  EXPECT_LE(b.c_ext_um2 / area, 2.15);
  EXPECT_GT(b.g, 0.8);
  EXPECT_LT(b.g, 0.9);
  EXPECT_LT(b.sigma_a, 1e-4 * b.sigma_s);
  EXPECT_GT(b.phase[0], 100.0 * b.phase[1]);
}

// ---- RGB ------------------------------------------------------------------------------------------

TEST(Rgb, SingleWavelengthChannelsEqualThePolydisperseResult) {
  const SizeDistribution d = LogNormal{0.2, 1.4};
  const double mu[] = {1.0, 0.5, -0.25, -1.0};
  const auto index = [](double lambda) { return RefractiveIndex{1.45 + 0.01 * lambda, 1e-4}; };
  const RgbScattering rgb = compute_rgb(d, index, 3e9, mu, single_wavelength_bands());
  const double lambdas[] = {0.680, 0.550, 0.440};
  for (int c = 0; c < 3; ++c) {
    const BulkScattering b = compute_polydisperse(d, index(lambdas[c]), lambdas[c], 3e9, mu);
    EXPECT_DOUBLE_EQ(rgb.sigma_s[c], b.sigma_s);
    EXPECT_DOUBLE_EQ(rgb.sigma_a[c], b.sigma_a);
    EXPECT_DOUBLE_EQ(rgb.g[c], b.g);
    for (std::size_t j = 0; j < 4; ++j) EXPECT_DOUBLE_EQ(rgb.phase[c][j], b.phase[j]);
  }
}

// Band averaging: σ_c is the weighted mean of the per-wavelength σ, and the scattering-weighted
// channel phase stays normalised (Gauss–Legendre exact as above).
TEST(Rgb, BandAverageIsScatteringWeighted) {
  const SizeDistribution d = Gamma{0.6, 0.15};
  const auto index = [](double) { return RefractiveIndex{1.50, 2e-3}; };
  RgbBands bands;
  bands.channels[0] = {{0.65, 0.70}, {1.0, 3.0}};
  bands.channels[1] = {{0.53, 0.55, 0.57}, {1.0, 1.0, 2.0}};
  bands.channels[2] = {{0.44}, {5.0}};
  const double x_max = 2.0 * kPi * radius_quadrature(d, 0.44).back().radius_um / 0.44;
  const Rule r = gauss_legendre(static_cast<int>(series_terms(x_max)) + 2);
  const RgbScattering rgb = compute_rgb(d, index, 2e9, r.x, bands);
  for (int c = 0; c < 3; ++c) {
    const SpectralChannel& ch = bands.channels[c];
    double wsum = 0.0, ss = 0.0, sa = 0.0, sg = 0.0;
    for (double w : ch.weights) wsum += w;
    for (std::size_t j = 0; j < ch.weights.size(); ++j) {
      const BulkScattering b = compute_polydisperse(d, index(ch.wavelengths_um[j]), ch.wavelengths_um[j], 2e9, {});
      ss += ch.weights[j] / wsum * b.sigma_s;
      sa += ch.weights[j] / wsum * b.sigma_a;
      sg += ch.weights[j] / wsum * b.sigma_s * b.g;
    }
    EXPECT_LT(rel_err(rgb.sigma_s[c], ss), 1e-13);
    EXPECT_LT(rel_err(rgb.sigma_a[c], sa), 1e-13);
    EXPECT_LT(rel_err(rgb.g[c], sg / ss), 1e-13);
    double norm = 0.0, mean = 0.0;
    for (std::size_t j = 0; j < r.x.size(); ++j) {
      norm += 2.0 * kPi * r.w[j] * rgb.phase[c][j];
      mean += 2.0 * kPi * r.w[j] * r.x[j] * rgb.phase[c][j];
    }
    EXPECT_NEAR(norm, 1.0, 1e-12);
    EXPECT_NEAR(mean, rgb.g[c], 1e-12);
  }
}

// Small particles: σ_s = N (8π/3) k⁴ |K|² <r⁶> (1 + O(x_e²)), K = (m²−1)/(m²+2), with the
// log-normal moment <r⁶> = r_g⁶ e^{18 s²}: an absolute check of the Rayleigh limit, the
// polydisperse weighting and the units (µm² → m²) at once.  The corrections scale with
// x_e² = k² <r⁸>/<r⁶> = (k r_g)² e^{14 s²} (0.013 in the blue here); their coefficients are
// ≤ 1.2 |(m²−2)/(m²+2)| ≈ 0.1 for σ_s and ≈ 0.5 for p(0°)/p(90°) = 2 (measured), so the bars are
// x_e² and 2 x_e².  The default bands average λ^{-4} over 40 nm boxes: ±1e-2 relative to the
// centre (10 (w/λ)²/12 ≤ 7e-3 in the blue, plus the x² term), so only the ratio is checked there.
TEST(Rgb, SmallParticlesAreRayleigh) {
  const double r_g = 0.005, sigma_g = 1.3, s = std::log(sigma_g), N = 1e14;
  const SizeDistribution d = LogNormal{r_g, sigma_g};
  const RefractiveIndex m{1.33, 0.0};
  const auto index = [m](double) { return m; };
  const std::complex<double> mm = m.value() * m.value();
  const double K2 = std::norm((mm - 1.0) / (mm + 2.0));
  const double r6 = std::pow(r_g, 6) * std::exp(18.0 * s * s);
  const double mu[] = {1.0, 0.0};
  const RgbScattering rgb = compute_rgb(d, index, N, mu, single_wavelength_bands());
  const double lambdas[] = {0.680, 0.550, 0.440};
  for (int c = 0; c < 3; ++c) {
    const double k = 2.0 * kPi / lambdas[c];
    const double xe2 = k * k * r_g * r_g * std::exp(14.0 * s * s);
    const double want = N * 1e-12 * 8.0 * kPi / 3.0 * std::pow(k, 4) * K2 * r6;
    EXPECT_LT(rel_err(rgb.sigma_s[c], want), xe2) << "channel " << c;
    EXPECT_EQ(rgb.sigma_a[c], 0.0);
    EXPECT_LT(std::abs(rgb.g[c]), xe2);
    EXPECT_LT(rel_err(rgb.phase[c][0] / rgb.phase[c][1], 2.0), 2.0 * xe2);
  }
  const RgbScattering box = compute_rgb(d, index, N, mu, default_rgb_bands());
  EXPECT_LT(rel_err(box.sigma_s[2] / box.sigma_s[0], std::pow(680.0 / 440.0, 4)), 2e-2);
  EXPECT_LT(rel_err(box.sigma_s[1] / box.sigma_s[0], std::pow(680.0 / 550.0, 4)), 2e-2);
}

TEST(Rgb, DefaultBands) {
  const RgbBands b = default_rgb_bands();
  const double centres[] = {0.680, 0.550, 0.440};
  for (int c = 0; c < 3; ++c) {
    ASSERT_EQ(b.channels[c].wavelengths_um.size(), 5u);
    double mean = 0.0;
    for (double l : b.channels[c].wavelengths_um) {
      mean += l / 5.0;
      EXPECT_LE(std::abs(l - centres[c]), 0.020);
    }
    EXPECT_NEAR(mean, centres[c], 1e-15);
  }
}

// ---- Water ---------------------------------------------------------------------------------------

TEST(Water, RefractiveIndex) {
  // Handbook indices of water at 20 °C relative to air (Abbe number (n_D − 1)/(n_F − n_C) = 55.8):
  // n_F (486.1 nm) = 1.33712, n_D (589.3 nm) = 1.33299, n_C (656.3 nm) = 1.33115.  Bar 5e-5: the
  // fit's ~1e-5 plus the handbook's last digit.  Without the air correction n_D would be 1.33335.
  EXPECT_NEAR(water_refractive_index(0.4861).n, 1.33712, 5e-5);
  EXPECT_NEAR(water_refractive_index(0.5893).n, 1.33299, 5e-5);
  EXPECT_NEAR(water_refractive_index(0.6563).n, 1.33115, 5e-5);
  // Normal dispersion: n falls with λ across the visible.
  EXPECT_GT(water_refractive_index(0.44).n, water_refractive_index(0.55).n);
  EXPECT_GT(water_refractive_index(0.55).n, water_refractive_index(0.68).n);
  // Hale & Querry's table at its nodes, and log-linear in between.
  EXPECT_LT(rel_err(water_refractive_index(0.55).k, 1.96e-9), 1e-13);
  EXPECT_LT(rel_err(water_refractive_index(0.70).k, 3.35e-8), 1e-13);
  EXPECT_LT(rel_err(water_refractive_index(0.5625).k, std::sqrt(1.96e-9 * 3.60e-9)), 1e-13);
  EXPECT_LT(rel_err(water_refractive_index(0.25).k, 3.35e-8), 1e-13);
  EXPECT_LT(rel_err(water_refractive_index(1.0).k, 2.89e-6), 1e-13);
}

// ---- Bad input --------------------------------------------------------------------------------------

template <class F>
void expect_rejects(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << field;
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(MieErrors, RejectsBadSphereInput) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  for (double x : {0.0, -1.0, nan, 1e4 * (1 + 1e-12), 1e-13, inf}) {
    expect_rejects([&] { (void)compute_efficiencies({1.33, 0.0}, x); }, "mie.x");
  }
  for (double n : {0.0, -1.33, nan, inf}) {
    expect_rejects([&] { (void)compute_efficiencies({n, 0.0}, 1.0); }, "mie.m.n");
  }
  for (double k : {-1e-6, nan, inf}) {
    expect_rejects([&] { (void)compute_efficiencies({1.33, k}, 1.0); }, "mie.m.k");
  }
  expect_rejects([] { (void)compute_efficiencies({200.0, 0.0}, 1e4); }, "mie.|m|x");
  const double bad_mu[] = {0.5, 1.0 + 1e-12};
  expect_rejects([&] { (void)compute_sphere({1.33, 0.0}, 1.0, bad_mu); }, "mie.mu[1]");
  // The message carries the value, too.
  try {
    (void)compute_efficiencies({1.33, 0.0}, -2.5);
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "mie.x");
    EXPECT_EQ(e.value(), "-2.5");
  }
}

TEST(MieErrors, RejectsBadDistributionsAndMedia) {
  const double nan = std::nan("");
  expect_rejects([] { (void)radius_quadrature(LogNormal{0.0, 1.5}, 0.55); }, "log_normal.median_radius_um");
  expect_rejects([] { (void)radius_quadrature(LogNormal{1.0, 1.0}, 0.55); }, "log_normal.geometric_std_dev");
  expect_rejects([&] { (void)radius_quadrature(LogNormal{1.0, nan}, 0.55); }, "log_normal.geometric_std_dev");
  expect_rejects([] { (void)radius_quadrature(Gamma{-1.0, 0.1}, 0.55); }, "gamma.effective_radius_um");
  expect_rejects([] { (void)radius_quadrature(Gamma{1.0, 0.5}, 0.55); }, "gamma.effective_variance");
  expect_rejects([] { (void)radius_quadrature(Gamma{1.0, 0.0}, 0.55); }, "gamma.effective_variance");
  expect_rejects([] { (void)radius_quadrature(Gamma{1.0, 0.1}, 0.0); }, "wavelength_um");
  expect_rejects([] { (void)number_density_pdf(Gamma{1.0, 0.1}, -1.0); }, "radius_um");
  // 1 mm rain drops at 440 nm reach x ≈ 3e4.
  expect_rejects([] { (void)radius_quadrature(LogNormal{1000.0, 1.5}, 0.44); }, "upper_radius_um");
  QuadratureOptions tiny;
  tiny.max_nodes = 64;
  expect_rejects([&] { (void)radius_quadrature(Gamma{10.0, 0.1}, 0.55, tiny); }, "quadrature.max_nodes");
  QuadratureOptions bad_dx;
  bad_dx.max_dx = 0.0;
  expect_rejects([&] { (void)radius_quadrature(Gamma{10.0, 0.1}, 0.55, bad_dx); }, "quadrature.max_dx");
  expect_rejects([] { (void)compute_polydisperse(LogNormal{1.0, 1.5}, {1.33, 0.0}, 0.55, -1.0, {}); },
                 "number_density_per_m3");
  expect_rejects([] { (void)water_refractive_index(0.2); }, "water.wavelength_um");
  expect_rejects([] { (void)water_refractive_index(1.2); }, "water.wavelength_um");
  RgbBands bands = single_wavelength_bands();
  bands.channels[1].weights = {1.0, 2.0};
  expect_rejects([&] { (void)compute_rgb(LogNormal{0.1, 1.5}, water_refractive_index, 1e9, {}, bands); },
                 "rgb.channels[1].weights.size");
  bands = single_wavelength_bands();
  bands.channels[2].weights = {0.0};
  expect_rejects([&] { (void)compute_rgb(LogNormal{0.1, 1.5}, water_refractive_index, 1e9, {}, bands); },
                 "rgb.channels[2].weights (sum)");
  expect_rejects([&] { (void)compute_rgb(LogNormal{0.1, 1.5}, nullptr, 1e9, {}); }, "rgb.index_of_wavelength_um");
}

}  // namespace
}  // namespace media::mie
