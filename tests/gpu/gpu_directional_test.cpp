// SPDX-License-Identifier: Apache-2.0
// GPU (fp32) vs C++ (double) for the directional in-scatter of kernels/transmittance.h, over
// optical depths 1e-4 … 1e2 and light-path optical depths 0 … 1e2, 1.2e5 random inputs.
//
// Error analysis (ε = 2^-24; Vulkan: exp ≤ 3 + 2|x| ulp, x/y ≤ 2.5 ulp, ±, × correctly rounded).
// Both sides evaluate the same source at the same fp32 inputs.  For x = σ_t d:
//  - the GPU rounds x (ε), and (1 − e^{−x})/x has |d ln f/d ln x| ≤ 1: ≤ ε;
//  - x < ln 2: the Horner series of media_exprel_low, 8 multiply-adds of terms < 1 summing to
//    ≥ 0.72: ≤ 6ε;
//  - x ≥ ln 2: e^{−x} to (6 + 4x)ε, amplified in 1 − e^{−x} by e^{−x}/(1 − e^{−x}) ≤ 1, then the
//    subtraction (ε) and the division (5ε): ≤ (6 + 4x)ε·e^{−x}/(1 − e^{−x}) + 6ε
//    (a condition number that decays with x: the exp error never matters at large depth);
//  - inscatter_directional(_t) multiplies by σ_s p (ε) and, below ln 2, by d (ε): + 2ε;
//  - the extinct variant: k = clamp(1 − μ) (ε), x' = σ_t k d (2ε more), and e^{−σ_t ℓ0}: the
//    argument τ_ℓ = σ_t ℓ0 carries ε τ_ℓ absolute (relative ε τ_ℓ in the result) and the exp
//    (6 + 4τ_ℓ)ε, plus two products: + (10 + 5τ_ℓ)ε.  At τ_ℓ = 100 that is 5e-5 — Vulkan allows
//    it; the target ≤ 1e-5 holds for the closed form itself (τ_ℓ = 0) everywhere.
//  - Range: for τ_ℓ ≳ 83, e^{−τ_ℓ}, σ_s p e^{−τ_ℓ} or the result fall below FLT_MIN = 2^-126;
//    Vulkan lets GPUs flush such denormals to zero (lavapipe does), so there (any of the three
//    below 2·FLT_MIN) the result is only asserted to within max(σ_s p, 1)·2 FLT_MIN·∫ (absolute): the
//    light is attenuated by more than 1e-36 anyway.
#include <gtest/gtest.h>

#include <algorithm>

#include "gpu_directional_test_shaders.h"
#include "gpu_test_util.h"
#include "media/kernels/all.h"

namespace media {
namespace {

namespace k = kernels;
using gpu_test::eps_f;

struct In {
  float a[4];  // σ_s p, σ_t, d, μ
  float b[4];  // ℓ0
};

double exprel_bound(double x) {
  if (x < 0.693147180559945309) return 7 * eps_f;
  const double e = std::exp(-x);
  return eps_f + (6 + 4 * x) * eps_f * e / (1 - e) + 6 * eps_f;
}

TEST(GpuDirectional, MatchesCppDouble) {
  POLYVOL_REQUIRE_DEVICE();
  const std::size_t n = 120000;
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<In> in(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double st = std::pow(10.0, -3.0 + 3.0 * uni(rng));  // σ_t ∈ [1e-3, 1]
    const double tau = std::pow(10.0, -4.0 + 6.0 * uni(rng));  // optical depth 1e-4 … 1e2
    const double tau_l = i % 5 == 0 ? 0.0 : std::pow(10.0, -4.0 + 6.0 * uni(rng));
    const double mu = 2 * uni(rng) - 1;
    const double sp = 0.013 * (0.2 + uni(rng));
    in[i] = In{{float(sp), float(st), float(tau / st), float(mu)}, {float(tau_l / st), 0, 0, 0}};
  }
  std::string err;
  const std::vector<float> out = gpu_test::run_kernel(directional_comp_spirv, in, 4, &err);
  ASSERT_EQ(out.size(), n * 4) << err;
  const char* names[4] = {"inscatter_directional", "inscatter_directional_t", "inscatter_directional_extinct",
                          "exprel_neg"};
  double max_err[4] = {0, 0, 0, 0}, max_ratio[4] = {0, 0, 0, 0}, max_err_closed = 0;
  std::size_t fails[4] = {0, 0, 0, 0}, n_flushed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double sp = in[i].a[0], st = in[i].a[1], d = in[i].a[2], mu = in[i].a[3], ell0 = in[i].b[0];
    const double x = st * d;
    const double kk = std::clamp(1.0 - mu, 0.0, 2.0), xk = st * kk * d, tl = st * ell0;
    const double ref[4] = {k::inscatter_directional(sp, st, d), k::inscatter_directional_t(sp, st, d, std::exp(-x)),
                           k::inscatter_directional_extinct(sp, st, d, mu, ell0), k::exprel_neg(x)};
    const double bound[4] = {exprel_bound(x) + 2 * eps_f, exprel_bound(x) + 2 * eps_f,
                             exprel_bound(xk) + 5 * eps_f + (10 + 5 * tl) * eps_f, exprel_bound(x)};
    const double fmin2 = std::ldexp(1.0, -125);  // 2·FLT_MIN
    const bool flushed = std::exp(-tl) < fmin2 || sp * std::exp(-tl) < fmin2 || ref[2] < fmin2;
    for (int s = 0; s < 4; ++s) {
      double e = test::rel_err(out[i * 4 + std::size_t(s)], ref[s]);
      if (s == 2 && flushed) {
        ++n_flushed;
        const double scale = std::max(sp, 1.0) * k::optical_segment_integral(st * kk, d) * fmin2 * (1 + 1e-6);
        if (!(std::abs(out[i * 4 + 2] - ref[2]) <= scale)) ++fails[2];
        continue;
      }
      max_err[s] = std::max(max_err[s], e);
      max_ratio[s] = std::max(max_ratio[s], e / bound[s]);
      if (!(e <= bound[s])) ++fails[s];
      if (s < 2) max_err_closed = std::max(max_err_closed, e);
    }
  }
  for (int s = 0; s < 4; ++s) {
    std::printf("[gpu] %-30s max rel err %.3g  max err/bound %.3f\n", names[s], max_err[s], max_ratio[s]);
    EXPECT_EQ(fails[s], 0u) << names[s];
  }
  std::printf("[gpu] %zu inputs with e^{-tau_l} < FLT_MIN checked in absolute terms\n", n_flushed);
  EXPECT_LT(max_err_closed, 1e-5);  // the closed form itself meets the 1e-5 target
  EXPECT_NO_VALIDATION_MESSAGES();
}

}  // namespace
}  // namespace media
