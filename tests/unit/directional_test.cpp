// SPDX-License-Identifier: Apache-2.0
// The closed-form directional in-scatter against adaptive quadrature of its integrand.
#include <gtest/gtest.h>

#include "media/inscatter.h"
#include "media/presets.h"
#include "test_util.h"

namespace media {
namespace {

using test::rel_err;

// Reference: ∫₀^d σsp e^{−σ_t t} dt by adaptive GK in double.  The integrand decays on the
// scale 1/σ_t, so the segment is split at 1/σ_t·{1, 4, 16, …} (pure bookkeeping: every piece is
// still integrated by quadrature, no closed form enters the reference).
double reference(double sigma_s_phase, double sigma_t, double d, double k = 1.0, double ell0 = 0.0) {
  const double s = sigma_t * k;
  std::vector<double> cuts = {0.0};
  if (s > 0.0) {
    for (double c = 1.0 / s; c < d; c *= 4.0) cuts.push_back(c);
  }
  cuts.push_back(d);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double lo = cuts[i], hi = cuts[i + 1];
    // Beyond 800/s the integrand is below e^{-800} of its start: exactly 0 in double.
    if (s > 0.0 && lo * s > 800.0) break;
    const quad::Result r = quad::gauss_kronrod(
        [&](double t) { return sigma_s_phase * std::exp(-sigma_t * ell0) * std::exp(-s * t); }, lo, hi,
        1e-15, 1e-300, 20000);
    sum += r.value;
  }
  return sum;
}

TEST(Directional, ReferenceValue) {
  // docs/references.md: σ_s = 0.01, σ_t = 0.015, d = 100, HG g = 0.6 at μ = 1 → 0.412142250504622.
  const double p = kernels::phase_hg(1.0, 0.6);
  EXPECT_LT(rel_err(p, 0.795774715459477), 1e-14);
  const double l = kernels::inscatter_directional(0.01 * p, 0.015, 100.0);
  EXPECT_LT(rel_err(l, 0.412142250504622), 1e-14);
}

// Closed form vs quadrature over random media and depths: σ_t log-uniform in [1e-8, 1e3], depth
// 0 or log-uniform in [1e-6, 1e6].  In double the closed form has ~3 roundings plus expm1 (≤ 1
// ulp), GK at 1e-15 relative: the required 1e-12 is 1000× above both.
TEST(Directional, DoubleMatchesQuadrature) {
  auto g = test::rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    const double st = test::log_uniform(g, 1e-8, 1e3);
    const double ss = st * u(g);
    const double p = kernels::phase_hg(2.0 * u(g) - 1.0, 0.37);
    const double d = (i % 50 == 0) ? 0.0 : test::log_uniform(g, 1e-6, 1e6);
    const double got = kernels::inscatter_directional(ss * p, st, d);
    const double want = reference(ss * p, st, d);
    EXPECT_LE(rel_err(got, want), 1e-12) << "st " << st << " d " << d;
  }
}

// Float: inputs rounded to float carry 2^-24 ≈ 6e-8 relative each; the result's relative
// condition number w.r.t. σ_s is 1 and w.r.t. σ_t and d at most 1, so input rounding costs
// ≤ 1.8e-7, and float evaluation (expm1, one divide, one multiply, series) ≤ ~4 ulp = 2.4e-7.
// Total ≤ 4.2e-7 < 1e-6 (the required bar).
TEST(Directional, FloatMatchesDoubleReference) {
  auto g = test::rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const double st = test::log_uniform(g, 1e-8, 1e3);
    const double sp = st * u(g) * 0.1;
    const double d = (i % 50 == 0) ? 0.0 : test::log_uniform(g, 1e-6, 1e6);
    const float got = kernels::inscatter_directional<float>(float(sp), float(st), float(d));
    const double want = reference(sp, st, d);
    worst = std::max(worst, rel_err(got, want));
    EXPECT_LE(rel_err(got, want), 1e-6) << "st " << st << " d " << d;
  }
  RecordProperty("worst_float_rel_error", std::to_string(worst));
}

TEST(Directional, LightPathExtinctionMatchesQuadrature) {
  auto g = test::rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double st = test::log_uniform(g, 1e-6, 10.0);
    const double mu = 2.0 * u(g) - 1.0;
    const double d = test::log_uniform(g, 1e-3, 1e4);
    // ℓ(t) = ℓ0 − tμ must stay ≥ 0 on [0, d]: pick ℓ0 ≥ max(0, dμ).
    const double ell0 = std::max(0.0, d * mu) + test::log_uniform(g, 1e-3, 10.0 / st);
    const double sp = 0.3 * st;
    const double got = kernels::inscatter_directional_extinct(sp, st, d, mu, ell0);
    const double want = reference(sp, st, d, 1.0 - mu, ell0);
    EXPECT_LE(rel_err(got, want), 1e-12) << st << " " << mu << " " << d << " " << ell0;
  }
  // μ = 1 (looking into the light): k = 0, no decay along the ray beyond e^{−σ_t ℓ0}.
  EXPECT_LT(rel_err(kernels::inscatter_directional_extinct(0.2, 0.5, 3.0, 1.0, 2.0),
                    0.2 * std::exp(-1.0) * 3.0), 1e-15);
}

TEST(Directional, Limits) {
  // σ_t → 0: L = σsp·d exactly (series branch), continuous across the branch switch at x = 1e-3.
  EXPECT_EQ(kernels::inscatter_directional(0.25, 0.0, 8.0), 2.0);
  EXPECT_LT(rel_err(kernels::inscatter_directional(0.25, 1e-300, 8.0), 2.0), 1e-16);
  const double below = kernels::optical_segment_integral(1.0, std::nextafter(1e-3, 0.0));
  const double above = kernels::optical_segment_integral(1.0, 1e-3);
  EXPECT_LT(rel_err(below, above), 1e-15);
  // d → ∞: L = σsp/σ_t, including d = +∞.
  EXPECT_LT(rel_err(kernels::inscatter_directional(0.3, 0.02, 1e30), 15.0), 1e-15);
  EXPECT_EQ(kernels::inscatter_directional(0.3, 0.5, HUGE_VAL), 0.6);
  // d = 0: nothing.
  EXPECT_EQ(kernels::inscatter_directional(0.3, 0.5, 0.0), 0.0);
  EXPECT_EQ(kernels::inscatter_directional<float>(0.3f, 0.0f, 0.0f), 0.0f);
}

// Segment [t_a, t_b] and the cascade slice form G(t) = ∫_{t_a}^{clamp(t, t_a, t_b)} against
// quadrature of the integrand over the segment (the reference above shifted by t_a: the integrand
// at t_a + s is σsp e^{−σ_t t_a} e^{−σ_t s}); G = 0 before the slice, constant after it, and the
// slices of a partition sum to the whole ray.
TEST(Directional, SegmentAndSliceMatchQuadrature) {
  auto g = test::rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double st = test::log_uniform(g, 1e-6, 10.0);
    const double sp = st * u(g) * kernels::phase_hg(2.0 * u(g) - 1.0, 0.6);
    const double ta = (i % 40 == 0) ? 0.0 : test::log_uniform(g, 1e-4, 1e2);
    const double tb = ta + test::log_uniform(g, 1e-6, 1e3);
    const double want = sp * std::exp(-st * ta) * reference(1.0, st, tb - ta);
    EXPECT_LE(rel_err(kernels::inscatter_directional_segment(sp, st, ta, tb), want), 1e-12) << st << " " << ta << " " << tb;
    EXPECT_LE(rel_err(kernels::inscatter_directional_slice(sp, st, tb + 1.0 + u(g) * 1e3, ta, tb), want), 1e-12);
    EXPECT_EQ(kernels::inscatter_directional_slice(sp, st, ta * u(g), ta, tb), 0.0);
  }
  // [0, d] is bit for bit the cumulative form, also in float (the one-cascade case of the GPU).
  EXPECT_EQ(kernels::inscatter_directional_segment(0.3, 0.02, 0.0, 7.5), kernels::inscatter_directional(0.3, 0.02, 7.5));
  EXPECT_EQ(kernels::inscatter_directional_slice<float>(0.3f, 0.02f, 7.5f, 0.0f, HUGE_VALF),
            kernels::inscatter_directional<float>(0.3f, 0.02f, 7.5f));
  // Empty slices (t_a = +∞: a split beyond every ray) and an infinite last slice.
  EXPECT_EQ(kernels::inscatter_directional_slice(0.3, 0.02, 5.0, HUGE_VAL, HUGE_VAL), 0.0);
  EXPECT_LT(rel_err(kernels::inscatter_directional_slice(0.3, 0.02, HUGE_VAL, 10.0, HUGE_VAL),
                    15.0 * std::exp(-0.2)), 1e-15);
  // A partition of [0, t] into slices sums to the cumulative form.
  const double splits[] = {0.0, 0.7, 3.1, 12.0, HUGE_VAL};
  for (double t : {0.3, 2.0, 5.0, 40.0}) {
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) sum += kernels::inscatter_directional_slice(0.3, 0.02, t, splits[k], splits[k + 1]);
    EXPECT_LT(rel_err(sum, kernels::inscatter_directional(0.3, 0.02, t)), 4e-15) << t;
  }
}

TEST(Directional, MediumRgbIsTheSumOfItsTerms) {
  const Medium m({{PhaseFunction::henyey_greenstein(0.72), Rgb(0.011, 0.013, 0.017)},
                  {PhaseFunction::rayleigh(), Rgb(0.002, 0.004, 0.009)},
                  {PhaseFunction::draine(-0.2, 3.0), Rgb(0.0031, 0.0, 0.0007)}},
                 Rgb(0.001, 0.0, 0.004));
  const double mu = 0.413, d = 57.3;
  const Rgb l = inscatter_directional(m, mu, d);
  const Rgb st = m.sigma_t();
  for (int c = 0; c < 3; ++c) {
    double want = 0.0;
    for (const PhaseTerm& t : m.terms()) want += reference(t.sigma_s[c] * t.phase.evaluate(mu), st[c], d);
    EXPECT_LT(rel_err(l[c], want), 1e-12) << c;
  }
  // The float fast path agrees within the float bound above.
  const DirectionalInscatterF f(m);
  float out[3];
  f.evaluate(float(mu), float(d), out);
  for (int c = 0; c < 3; ++c) EXPECT_LT(rel_err(out[c], l[c]), 2e-6) << c;
  // Transmittance.
  const Rgb tr = transmittance(m, d);
  for (int c = 0; c < 3; ++c) EXPECT_LT(rel_err(tr[c], std::exp(-st[c] * d)), 1e-15);
}

}  // namespace
}  // namespace media
