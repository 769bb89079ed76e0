// SPDX-License-Identifier: Apache-2.0
// Phase-function fitting (media/fit/fit.h): recovery of synthetic HG mixtures, Mie fog, error
// measures, validation, the JSON fragment and speed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "media/fit/fit.h"
#include "media/kernels/phase.h"
#include "media/io/medium_json.h"
#include "media/mie/mie.h"

namespace {

media::FitOptions opts(int lobes, bool hg_draine, int starts) {
  media::FitOptions o;
  o.lobes = lobes;
  o.hg_draine = hg_draine;
  o.starts = starts;
  return o;
}

struct Lobe {
  double w, g;
};

std::vector<double> uniform_mu(int n) {
  std::vector<double> mu(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) mu[std::size_t(i)] = -1.0 + 2.0 * double(i) / double(n - 1);
  return mu;
}

// A mixture sampled on n uniform μ, scaled by an arbitrary 3.7 (the fitter must normalise).
media::PhaseCurve mixture_curve(const std::vector<Lobe>& lobes, int n) {
  media::PhaseCurve c;
  c.mu = uniform_mu(n);
  for (double mu : c.mu) {
    double p = 0.0;
    for (const Lobe& l : lobes) p += l.w * media::kernels::phase_hg(mu, l.g);
    c.value.push_back(3.7 * p);
  }
  return c;
}

// Tolerance analysis for the recovery tests.  The data are an exact mixture, so the only error is
// the trapezoid normalisation: with h = 2/499 its relative error is ≈ (h²/12) 2π Σ w_k p_k'(±1),
// ≈ 1e-3 for a g = 0.83 lobe (p'(1) = 3g p(1)/(1−g)² ≈ 330/sr).  That is a constant offset δ in
// log p_data which the normalised model cannot absorb; it moves the parameters by O(δ), i.e.
// ~1e-3.  The 3-lobe problem is less well conditioned (a middle lobe trades against the outer
// two), so its bounds are a few times wider.  Bounds: 2 lobes 5e-3, 3 lobes 2e-2.
void expect_recovered(const std::vector<Lobe>& truth, const media::FitResult& r, double tol) {
  ASSERT_EQ(r.lobes.size(), truth.size());
  double wsum = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {  // both sorted by decreasing g
    EXPECT_NEAR(r.lobes[k].weight, truth[k].w, tol) << "lobe " << k;
    EXPECT_NEAR(r.lobes[k].g, truth[k].g, tol) << "lobe " << k;
    wsum += r.lobes[k].weight;
  }
  EXPECT_NEAR(wsum, 1.0, 1e-12);
}

TEST(FitPhase, RecoversTwoLobeMixture) {
  const std::vector<Lobe> truth{{0.63, 0.72}, {0.37, -0.27}};
  media::FitOptions o;
  o.lobes = 2;
  const media::FitResult r = media::fit_phase(mixture_curve(truth, 500), o);
  std::printf("2 lobes: w %.5f %.5f  g %.5f %.5f  rms %.3g\n", r.lobes[0].weight, r.lobes[1].weight,
              r.lobes[0].g, r.lobes[1].g, r.rms_log_error);
  expect_recovered(truth, r, 5e-3);
  EXPECT_LT(r.rms_log_error, 2e-3);
}

TEST(FitPhase, RecoversThreeLobeMixture) {
  const std::vector<Lobe> truth{{0.52, 0.83}, {0.31, 0.24}, {0.17, -0.46}};
  media::FitOptions o;
  o.lobes = 3;
  const media::FitResult r = media::fit_phase(mixture_curve(truth, 500), o);
  std::printf("3 lobes: w %.5f %.5f %.5f  g %.5f %.5f %.5f  rms %.3g\n", r.lobes[0].weight, r.lobes[1].weight,
              r.lobes[2].weight, r.lobes[0].g, r.lobes[1].g, r.lobes[2].g, r.rms_log_error);
  expect_recovered(truth, r, 2e-2);
  EXPECT_LT(r.rms_log_error, 2e-3);
}

// One HG lobe fitted to one HG curve: the fit is exact up to the normalisation offset δ
// (≈ 2e-4 for g = 0.58 on 500 samples), so rms, forward/backward and mean-cosine errors are ~δ.
TEST(FitPhase, PureHgHasNearZeroError) {
  const media::FitResult r = media::fit_phase(mixture_curve({{1.0, 0.58}}, 500), opts(1, false, 4));
  std::printf("1 lobe: g %.6f rms %.3g fwd %.3g bwd %.3g dg %.3g\n", r.lobes[0].g, r.rms_log_error,
              r.forward_error, r.backward_error, r.mean_cosine_error);
  EXPECT_NEAR(r.lobes[0].g, 0.58, 1e-3);
  EXPECT_LT(r.rms_log_error, 1e-3);
  EXPECT_LT(std::abs(r.forward_error), 2e-3);
  EXPECT_LT(std::abs(r.backward_error), 2e-3);
  EXPECT_LT(std::abs(r.mean_cosine_error), 1e-3);
}

media::PhaseCurve mie_fog_curve(int angles) {
  media::PhaseCurve c;
  for (int i = 0; i < angles; ++i) {
    c.mu.push_back(i == 0 ? -1.0 : i == angles - 1 ? 1.0 : std::cos(MEDIA_PI * double(angles - 1 - i) / double(angles - 1)));
  }
  const double x = 2.0 * MEDIA_PI * 5.0 / 0.55;  // 10 µm diameter at 550 nm
  c.value = media::mie::compute_sphere(media::mie::water_refractive_index(0.55), x, c.mu).phase;
  return c;
}

// Water fog, 10 µm, 550 nm: a second lobe must help (forward peak + broad body/backscatter).
TEST(FitPhase, MieFogTwoLobesBeatOne) {
  const media::PhaseCurve c = mie_fog_curve(721);
  const media::FitResult r1 = media::fit_phase(c, opts(1, false, 8));
  const media::FitResult r2 = media::fit_phase(c, opts(2, false, 8));
  const media::FitResult rd = media::fit_phase(c, opts(2, true, 8));
  std::printf("Mie fog: rms log error 1 lobe %.4f, 2 lobes %.4f, HG+Draine %.4f; g_data %.4f\n", r1.rms_log_error,
              r2.rms_log_error, rd.rms_log_error, r2.data_mean_cosine);
  EXPECT_LT(r2.rms_log_error, r1.rms_log_error);
  EXPECT_LE(rd.rms_log_error, r2.rms_log_error * 1.0001);  // HG + Draine contains 2-lobe HG at α → 0
  EXPECT_GT(r2.lobes[0].g, 0.8);
}

// Fog droplets 2–50 µm (monodisperse water, 550 nm, 721 angles uniform in θ): two HG lobes
// beat one, and the fitted HG + Draine pair is no worse than the published Jendersie–d'Eon 2023
// approximation for the same diameter (which has no free parameters), both scored with the same
// solid-angle-weighted rms log error against the trapezoid-normalised curve.
TEST(FitPhase, FogDropletsTwoLobesBeatOneAndHgDraineBeatsJendersieDeon) {
  for (double d : {2.0, 5.0, 10.0, 20.0, 50.0}) {
    media::PhaseCurve c;
    const int n = 721;
    for (int i = 0; i < n; ++i) c.mu.push_back(i == 0 ? -1.0 : i == n - 1 ? 1.0 : std::cos(MEDIA_PI * double(n - 1 - i) / (n - 1)));
    c.value = media::mie::compute_sphere(media::mie::water_refractive_index(0.55), MEDIA_PI * d / 0.55, c.mu).phase;
    // The common score: trapezoid weights in μ, data normalised to 2π∫p dμ = 1.
    std::vector<double> w(c.mu.size(), 0.0);
    double mass = 0.0;
    for (std::size_t j = 0; j + 1 < c.mu.size(); ++j) {
      const double hj = c.mu[j + 1] - c.mu[j];
      w[j] += 0.5 * hj;
      w[j + 1] += 0.5 * hj;
      mass += 0.5 * hj * (c.value[j] + c.value[j + 1]);
    }
    mass *= 2.0 * MEDIA_PI;
    auto rms = [&](auto&& p) {
      double num = 0.0, den = 0.0;
      for (std::size_t j = 0; j < c.mu.size(); ++j) {
        const double e = std::log(p(c.mu[j])) - std::log(c.value[j] / mass);
        num += w[j] * e * e;
        den += w[j];
      }
      return std::sqrt(num / den);
    };
    const media::FitResult r1 = media::fit_phase(c, opts(1, false, 8));
    const media::FitResult r2 = media::fit_phase(c, opts(2, false, 8));
    const media::FitResult rd = media::fit_phase(c, opts(2, true, 8));
    const double e1 = rms([&](double m) { return media::evaluate_fit(r1, m); });
    const double e2 = rms([&](double m) { return media::evaluate_fit(r2, m); });
    const double ed = rms([&](double m) { return media::evaluate_fit(rd, m); });
    const double ejd = rms([&](double m) { return media::kernels::phase_jendersie_deon(m, d); });
    std::printf("d = %4.1f um: rms log error 1 HG %.4f, 2 HG %.4f, HG+Draine fit %.4f, Jendersie-d'Eon %.4f\n", d, e1,
                e2, ed, ejd);
    EXPECT_LT(e2, e1) << d;
    EXPECT_LE(ed, ejd) << d;
  }
}

TEST(FitPhase, HgDraineRecoversItsOwnFamily) {
  media::PhaseCurve c;
  c.mu = uniform_mu(400);
  for (double mu : c.mu) {
    c.value.push_back(0.64 * media::kernels::phase_hg(mu, 0.61) + 0.36 * media::kernels::phase_draine(mu, -0.23, 3.3));
  }
  const media::FitResult r = media::fit_phase(c, opts(2, true, 8));
  ASSERT_EQ(r.lobes.size(), 2u);
  EXPECT_EQ(r.lobes[1].type, media::PhaseType::draine);
  EXPECT_LT(r.rms_log_error, 1e-3);
  EXPECT_NEAR(r.lobes[0].weight, 0.64, 2e-2);
  EXPECT_NEAR(r.lobes[0].g, 0.61, 2e-2);
}

TEST(FitPhase, RobustLossStillRecovers) {
  const std::vector<Lobe> truth{{0.63, 0.72}, {0.37, -0.27}};
  media::PhaseCurve c = mixture_curve(truth, 500);
  c.value[250] *= 20.0;  // one wild outlier
  media::FitOptions o;
  o.robust = true;
  const media::FitResult r = media::fit_phase(c, o);
  expect_recovered(truth, r, 1e-2);
}

TEST(FitPhase, JsonFragmentIsAMediumTerms) {
  const media::FitResult r = media::fit_phase(mixture_curve({{0.63, 0.72}, {0.37, -0.27}}, 200), {});
  const media::Medium m = media::medium_from_json("{\"polyvol_medium\": 1, \"absorption\": [0, 0, 0], \"terms\": " +
                                                  r.medium_json_fragment + "}");
  ASSERT_EQ(m.terms().size(), 2u);
  EXPECT_NEAR(m.sigma_s().g, 1.0, 1e-15);
  for (double mu : {-0.93, 0.11, 0.87}) EXPECT_NEAR(m.phase(mu).r, media::evaluate_fit(r, mu), 1e-14);
}

TEST(FitPhase, Validation) {
  const media::PhaseCurve good = mixture_curve({{1.0, 0.4}}, 20);
  auto field_of = [](const media::PhaseCurve& c, const media::FitOptions& o = {}) {
    try {
      (void)media::fit_phase(c, o);
    } catch (const media::ValidationError& e) {
      return e.field();
    }
    return std::string("(no error)");
  };
  media::PhaseCurve c = good;
  c.value[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field_of(c), "curve.value[3]");
  c = good;
  c.value[4] = -1e-3;
  EXPECT_EQ(field_of(c), "curve.value[4]");
  c = good;
  std::swap(c.mu[5], c.mu[6]);
  EXPECT_EQ(field_of(c), "curve.mu[6]");
  c = good;
  c.mu[0] = -1.0001;
  EXPECT_EQ(field_of(c), "curve.mu[0]");
  c = good;
  c.mu[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(field_of(c), "curve.mu[2]");
  c = good;
  c.value.pop_back();
  EXPECT_EQ(field_of(c), "curve.value");
  c.mu.assign(good.mu.begin(), good.mu.begin() + 7);
  c.value.assign(good.value.begin(), good.value.begin() + 7);
  EXPECT_EQ(field_of(c), "curve.mu");
  c = good;
  for (std::size_t i = 0; i < 14; ++i) c.value[i] = 0.0;
  EXPECT_EQ(field_of(c), "curve.value");
  EXPECT_EQ(field_of(good, opts(0, false, 8)), "options.lobes");
  EXPECT_EQ(field_of(good, opts(5, false, 8)), "options.lobes");
  EXPECT_EQ(field_of(good, opts(2, false, 0)), "options.starts");
}

TEST(FitPhase, ThreeLobesOnThousandSamplesIsFast) {
  const media::PhaseCurve c = mixture_curve({{0.52, 0.83}, {0.31, 0.24}, {0.17, -0.46}}, 1000);
  media::FitOptions o;
  o.lobes = 3;
  const auto t0 = std::chrono::steady_clock::now();
  const media::FitResult r = media::fit_phase(c, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("K = 3, 1000 samples, %d starts: %.3f s (rms %.3g)\n", o.starts, s, r.rms_log_error);
  EXPECT_LT(s, 5.0);  // target < 1 s; loose for slow/debug CI machines
}

}  // namespace
