// SPDX-License-Identifier: Apache-2.0
// The kernel headers compile and differentiate correctly for ceres::Jet (used by the fitter).
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "media/kernels/all.h"
#include "test_util.h"

namespace media {
namespace {

using J = ceres::Jet<double, 2>;
using test::rel_err;

// Central difference with step h has truncation error h²/6·|f'''| and rounding error ε|f|/h; with
// h = 1e-5 both are ≤ ~1e-9 relative for these smooth functions, so 1e-7 is a safe bar.
template <class F>
double central(F&& f, double x) {
  const double h = 1e-5;
  return (f(x + h) - f(x - h)) / (2.0 * h);
}

TEST(CeresJet, PhaseFunctionsValueAndDerivatives) {
  for (double mu : {-0.91, -0.2, 0.33, 0.87}) {
    for (double g : {-0.6, 0.15, 0.8}) {
      const J jmu(mu, 0), jg(g, 1);
      const J p = kernels::phase_hg(jmu, jg);
      EXPECT_LT(rel_err(p.a, kernels::phase_hg(mu, g)), 1e-15);
      // Analytic dp/dμ = 3g(1 − g²)/(4π b^{5/2}).
      const double b = 1 + g * g - 2 * g * mu;
      EXPECT_LT(rel_err(p.v[0], 3 * g * (1 - g * g) / (4 * MEDIA_PI * std::pow(b, 2.5))), 1e-13);
      EXPECT_LT(rel_err(p.v[1], central([&](double x) { return kernels::phase_hg(mu, x); }, g)), 1e-7);

      const J d = kernels::phase_draine(jmu, jg, J(2.5));
      EXPECT_LT(rel_err(d.v[1], central([&](double x) { return kernels::phase_draine(mu, x, 2.5); }, g)), 1e-7);
      const J cs = kernels::phase_cornette_shanks(jmu, jg);
      EXPECT_LT(rel_err(cs.v[0], central([&](double x) { return kernels::phase_cornette_shanks(x, g); }, mu)), 1e-7);
    }
    const J jmu(mu, 0);
    EXPECT_LT(rel_err(kernels::phase_rayleigh(jmu).v[0], 6.0 * mu / (16.0 * MEDIA_PI)), 1e-15);
    // Analytic: d/dμ (1 + c xⁿ)/(8π) = c n x^{n−1}/(16π), x = (1 + μ)/2 (a finite difference would
    // drown in rounding where the derivative is ~1e-9 of the value).
    const double xm = 0.5 * (1.0 + mu);
    EXPECT_LT(rel_err(kernels::phase_mie_hazy(jmu).v[0], 72.0 * std::pow(xm, 7) / (16.0 * MEDIA_PI)), 1e-14);
    EXPECT_LT(rel_err(kernels::phase_mie_murky(jmu).v[0], 1056.0 * std::pow(xm, 31) / (16.0 * MEDIA_PI)), 1e-13);
    const J jd = kernels::phase_jendersie_deon(jmu, J(12.0, 1));
    EXPECT_LT(rel_err(jd.v[1], central([&](double x) { return kernels::phase_jendersie_deon(mu, x); }, 12.0)), 1e-6);
    EXPECT_EQ(kernels::phase_isotropic(jmu).a, 1.0 / (4.0 * MEDIA_PI));
  }
}

TEST(CeresJet, SamplingAndDirectionalKernels) {
  const J u(0.37, 0), g(0.45, 1);
  const J mu = kernels::sample_hg(u, g);
  EXPECT_LT(rel_err(mu.a, kernels::sample_hg(0.37, 0.45)), 1e-15);
  EXPECT_LT(rel_err(mu.v[1], central([](double x) { return kernels::sample_hg(0.37, x); }, 0.45)), 1e-7);
  EXPECT_LT(rel_err(kernels::cdf_hg(mu, g).a, 0.37), 1e-14);
  EXPECT_LT(rel_err(kernels::sample_rayleigh(u).a, kernels::sample_rayleigh(0.37)), 1e-15);
  EXPECT_LT(rel_err(kernels::sample_mie_hazy(u).a, kernels::sample_mie_hazy(0.37)), 1e-14);
  EXPECT_LT(rel_err(kernels::sample_mie_murky(u).a, kernels::sample_mie_murky(0.37)), 1e-14);
  // Directional in-scatter: derivative w.r.t. σ_t on both branches of exprel.
  // (ceres::Jet's expm1 forms e^x as expm1(x) + 1, which loses e^x's relative precision once
  // e^x ≪ 1 — absolute error 1e-16 — so the relative check stays at σ_t d ≤ 5.)
  for (double st : {2e-6, 0.015, 0.05}) {
    const J l = kernels::inscatter_directional(J(0.01), J(st, 0), J(100.0, 1));
    EXPECT_LT(rel_err(l.a, kernels::inscatter_directional(0.01, st, 100.0)), 1e-15);
    EXPECT_LT(rel_err(l.v[0], central([](double x) { return kernels::inscatter_directional(0.01, x, 100.0); }, st)), 1e-6);
    // d/dd = σsp e^{−σ_t d}, exactly.
    EXPECT_LT(rel_err(l.v[1], 0.01 * std::exp(-st * 100.0)), 1e-13);
  }
  const J e = kernels::inscatter_directional_extinct(J(0.01), J(0.02, 0), J(30.0), J(0.4), J(5.0, 1));
  EXPECT_LT(rel_err(e.v[1], -0.02 * e.a), 1e-14);
  EXPECT_LT(rel_err(kernels::transmittance(J(0.1), J(3.0)).a, std::exp(-0.3)), 1e-15);
}

}  // namespace
}  // namespace media
