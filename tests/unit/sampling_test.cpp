// SPDX-License-Identifier: Apache-2.0
// Phase-function importance sampling: inverse-CDF consistency, sample == pdf, chi-square.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "media/phase_sampler.h"
#include "test_util.h"

namespace media {
namespace {

using test::rel_err;

// Upper quantile of χ²(k) by the Wilson–Hilferty cube approximation (accurate to ~1 % of the
// quantile for k ≥ 10, far better than the margin between a correct and a wrong sampler).
double chi2_quantile(int k, double z) {
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + z * std::sqrt(a);
  return k * c * c * c;
}

struct Chi2 {
  double statistic;
  int dof;
  double critical;
};

// Pearson χ² of `n` samples of `sample(u1, u2)` against the density 2π·p(μ) dμ.  Bins are 200
// uniform cells in μ (the forward peak is resolved with extra cells near μ = 1), merged left to
// right until each expects ≥ 20 samples; expected counts come from adaptive quadrature of p.
template <class S, class P>
Chi2 chi_square(S&& sample, P&& pdf, int n, std::uint64_t seed) {
  std::vector<double> edges;
  for (int j = 0; j <= 180; ++j) edges.push_back(-1.0 + 1.9 * j / 180.0);
  for (int j = 1; j <= 100; ++j) edges.push_back(0.9 + 0.1 * j / 100.0);
  edges.back() = 1.0;
  std::vector<double> expected(edges.size() - 1);
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    expected[b] = n * 2.0 * MEDIA_PI * quad::gauss_kronrod(pdf, edges[b], edges[b + 1], 1e-12).value;
  }
  std::vector<double> counts(expected.size(), 0.0);
  auto g = test::rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    const double mu = sample(u(g), u(g));
    auto it = std::upper_bound(edges.begin(), edges.end(), mu);
    const std::size_t b = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - edges.begin() - 1, 0), counts.size() - 1);
    counts[b] += 1.0;
  }
  double stat = 0.0, e_acc = 0.0, c_acc = 0.0;
  int bins = 0;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    e_acc += expected[b];
    c_acc += counts[b];
    if (e_acc >= 20.0 || b + 1 == counts.size()) {
      stat += (c_acc - e_acc) * (c_acc - e_acc) / std::max(e_acc, 1e-300);
      ++bins;
      e_acc = c_acc = 0.0;
    }
  }
  // z = 4.265: upper 1e-5 tail.  Seeds are fixed, so the test is deterministic; the margin
  // makes it insensitive to the seed choice while still rejecting the power-check case below.
  return {stat, bins - 1, chi2_quantile(bins - 1, 4.265)};
}

struct Case {
  std::string name;
  PhaseFunction phase;
};

std::vector<Case> cases() {
  return {{"isotropic", PhaseFunction::isotropic()},
          {"rayleigh", PhaseFunction::rayleigh()},
          {"hg_0.37", PhaseFunction::henyey_greenstein(0.37)},
          {"hg_-0.7", PhaseFunction::henyey_greenstein(-0.7)},
          {"hg_0.9", PhaseFunction::henyey_greenstein(0.9)},
          {"hg_-0.3", PhaseFunction::henyey_greenstein(-0.3)},
          {"hg_1e-5", PhaseFunction::henyey_greenstein(1e-5)},
          {"cs_0.8", PhaseFunction::cornette_shanks(0.8)},
          {"cs_-0.45", PhaseFunction::cornette_shanks(-0.45)},
          {"draine_0.6_5", PhaseFunction::draine(0.6, 5.0)},
          {"draine_-0.33_2", PhaseFunction::draine(-0.33, 2.0)},
          {"mie_hazy", PhaseFunction::mie_hazy()},
          {"mie_murky", PhaseFunction::mie_murky()},
          {"jd_2.3", PhaseFunction::jendersie_deon(2.3)},
          {"jd_12", PhaseFunction::jendersie_deon(12.0)},
          {"jd_40", PhaseFunction::jendersie_deon(40.0)}};
}

TEST(Sampling, ChiSquare) {
  std::uint64_t seed = 1234;
  for (const Case& c : cases()) {
    const PhaseSampler s(c.phase);
    const Chi2 r = chi_square([&](double u1, double u2) { return s.sample(u1, u2); },
                              [&](double mu) { return c.phase.evaluate(mu); }, 200000, seed++);
    EXPECT_LT(r.statistic, r.critical) << c.name << " dof " << r.dof;
  }
}

TEST(Sampling, ChiSquareHasPower) {
  // The test must be able to fail: HG(0.5) samples against the HG(0.52) density are rejected.
  const PhaseSampler s(PhaseFunction::henyey_greenstein(0.5));
  const Chi2 r = chi_square([&](double u1, double) { return s.sample(u1); },
                            [](double mu) { return kernels::phase_hg(mu, 0.52); }, 200000, 99);
  EXPECT_GT(r.statistic, r.critical);
}

TEST(Sampling, SampleMatchesPdf) {
  // For the closed-form samplers pdf is the phase function itself (exact); for the tabulated
  // inverse (CS, Draine, JD) the sampler's own pdf differs from p by the piecewise-linear error
  // of the smooth ratio q(w) = p/p_HG on 8192 cells, h²/8·max|q''|/q, worst at the backward end
  // for the largest |g| here (0.8): 2.3e-6 (analysis in phase_sampler.h); 1e-5 bounds it.
  for (const Case& c : cases()) {
    const PhaseSampler s(c.phase);
    const bool closed = c.phase.type != PhaseType::cornette_shanks &&
                        c.phase.type != PhaseType::draine &&
                        c.phase.type != PhaseType::jendersie_deon;
    for (double mu = -1.0; mu <= 1.0; mu += 0.00731) {
      const double tol = closed ? 1e-15 : 1e-5;
      EXPECT_LT(rel_err(s.pdf(mu), c.phase.evaluate(mu)), tol) << c.name << " mu " << mu;
    }
  }
}

TEST(Sampling, HgInverseIsTheCdf) {
  // sample_hg and cdf_hg are inverse to each other to rounding, including g → 0 where the
  // textbook formula cancels (the stable form is exact at g = 0: μ = 2u − 1).
  for (double g : {-0.999, -0.95, -0.5, -0.4, -1e-7, 0.0, 1e-7, 0.23, 0.49999, 0.5, 0.8, 0.99, 0.9999}) {
    for (double u = 0.0; u <= 1.0; u += 0.01) {
      const double mu = kernels::sample_hg(u, g);
      // μ carries ~1 ulp of rounding and the CDF amplifies it by dCDF/dμ = 2π p(μ) (1e4 at the
      // g = 0.99 peak), so the round trip is good to ~8 ulp × max(1, 2π p).
      const double tol = 8.0 * 2.2e-16 * std::max(1.0, 2.0 * MEDIA_PI * kernels::phase_hg(mu, g));
      EXPECT_NEAR(kernels::cdf_hg(mu, g), u, tol) << g << " " << u;
    }
  }
  for (double u = 0.0; u <= 1.0; u += 0.125) EXPECT_EQ(kernels::sample_hg(u, 0.0), 2.0 * u - 1.0);
}

TEST(Sampling, ClosedFormCdfsInvert) {
  // Rayleigh CDF (μ³ + 3μ + 4)/8; Mie shapes (x + x^n)/2 — the sampled μ reproduces u to rounding
  // (the Newton loop stops when it stalls, i.e. at full double precision).
  for (double u = 0.0; u <= 1.0; u += 0.0037) {
    const double m = kernels::sample_rayleigh(u);
    EXPECT_NEAR((m * m * m + 3.0 * m + 4.0) / 8.0, u, 1e-14);
    const double xh = 0.5 * (1.0 + kernels::sample_mie_hazy(u));
    EXPECT_NEAR(0.5 * (xh + std::pow(xh, 9.0)), u, 1e-14);
    const double xm = 0.5 * (1.0 + kernels::sample_mie_murky(u));
    EXPECT_NEAR(0.5 * (xm + std::pow(xm, 33.0)), u, 1e-14);
  }
  EXPECT_EQ(kernels::sample_rayleigh(0.0), -1.0);
  EXPECT_NEAR(kernels::sample_rayleigh(1.0), 1.0, 1e-15);
}

TEST(Sampling, Tabulated) {
  std::vector<double> mu = {-1.0, -0.5, 0.0, 0.3, 0.8, 1.0};
  std::vector<double> v = {0.2, 0.1, 0.5, 0.0, 3.0, 1.0};
  auto t = std::make_shared<TabulatedPhase>(mu, v);
  const PhaseFunction p = PhaseFunction::tabulated(t);
  const PhaseSampler s(p);
  const Chi2 r = chi_square([&](double u1, double) { return s.sample(u1); },
                            [&](double m) { return t->evaluate(m); }, 200000, 7);
  EXPECT_LT(r.statistic, r.critical);
}

}  // namespace
}  // namespace media
