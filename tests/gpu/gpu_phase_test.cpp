// SPDX-License-Identifier: Apache-2.0
// GPU (SPIR-V, fp32) vs C++ (double) for every phase function and sampling kernel of
// kernels/phase.h and kernels/phase_sampling.h, over 1.2e5 random inputs each.
//
// Error analysis.  The GPU and the C++ side evaluate the SAME source at the SAME fp32 inputs
// (μ, g, α, d, u are floats; the C++ side promotes them to double), so the difference is the
// fp32 rounding of the GPU evaluation alone.  ε = 2^-24.  Vulkan's precision rules (SPIR-V
// environment, "Precision and Operation of SPIR-V Instructions"): +, −, × correctly rounded
// (≤ ε relative), x/y ≤ 2.5 ulp (≤ 5ε), sqrt inherited from 1/inversesqrt (≤ 2 + 2.5 ulp, ≤ 9ε),
// exp ≤ 3 + 2|x| ulp (≤ (6 + 4|x|)ε), log ≤ 3 ulp outside [0.5, 2] and ≤ 2^-21 absolute inside,
// pow inherited from exp2(y·log2 x), sin/cos ≤ 2^-11 absolute on [−π, π] and unbounded outside.
//  - HG: b = (1 − g)² + 2g(1 − μ) has condition number κ_b = ((1 − g)² + 2|g|(1 − μ))/b (> 1 only
//    for g < 0, where the two terms have opposite signs: up to ~1500 at g = −0.95, μ → −1).  b
//    is good to (4κ_b + 1)ε, b^{3/2} to 1.5× that + 10ε, the numerator (1 − g)(1 + g) to 3ε, the
//    division and the constant 6ε: |δp/p| ≤ (6κ_b + 22)ε.
//  - Cornette–Shanks: HG's bound + 8ε (1 + μ², 2 + g², two more products); Draine: HG's + 14ε
//    (1 + αμ², the normaliser, a division).  GameWorks HG: HG's bound.
//  - Rayleigh: 4ε.  Isotropic: ε (the constant).
//  - Mie-Hazy/Murky: x = (1 + μ)/2 is exact for μ ≤ −1/2 (Sterbenz) and good to ε otherwise;
//    x^{2^k} by k squarings carries 2^k·ε from x plus (2^k − 1)ε: ≤ 20ε (x⁸), ≤ 70ε (x³²).
//  - Jendersie–d'Eon: its four fitted parameters are evaluated on the GPU with exp (d ≥ 5 µm,
//    |argument| ≤ 4: ≤ (6 + 16)ε + the argument's rounding 4·3ε, i.e. 40ε relative each) and fed
//    to HG + Draine.  The bound is the HG/Draine bound plus Σ_k |∂ln p/∂ln θ_k|·40ε with the
//    sensitivities taken by central differences in double.  For d < 5 µm the fits use cos/tan of
//    arguments outside [−π, π], for which Vulkan guarantees nothing: the test only reports that
//    error, and asserts instead the recommended path — the parameters computed on the host in
//    double (make_gpu_medium) and the GPU evaluating MEDIA_GPU_PHASE_HG_DRAINE_MIX.
//  - Sampling (absolute error in μ): isotropic 2ε; HG, |g| ≥ 1/2: μ = (1 + g² − s²)/(2g) with s
//    good to 8ε, so ≤ 24ε (1 + g² + s²)/(2|g|); |g| < 1/2: the series numerator over (1 + gζ)² ≥ 1/4,
//    ≤ 32ε (|num| + 1)/den²; Rayleigh: A = ∛(z + √(z² + 1)) through pow: log2 on [1, 2.6] ⊂
//    [0.5, 2] up to a factor 2 is 2^-21 absolute (÷3), exp2 ≤ 8ε: δA/A ≤ 2^-21 ln2/3 + 20ε, and
//    μ = A − 1/A gives |δμ| ≤ (A + 1/A)·δA/A + 8ε; Mie shapes (Newton on x + xⁿ = 2u to the fp32 fixed point):
//    |δx| ≤ 2ε (x + (n + 1)xⁿ + 2u)/(1 + n xⁿ⁻¹) + 4ε, |δμ| = 2|δx|.  The CDF of HG: the
//    numerator (1 − g)²(2 + g) − 2(1 − μ) cancels; |δCDF| ≤ ((|A| + |B|)·4ε/den + |z|·24ε)/2.
// Every bound is first order; the assertions use it as is and print the largest error/bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "gpu_phase_test_shaders.h"
#include "gpu_test_util.h"
#include "media/gpu_structs.h"
#include "media/kernels/all.h"

namespace media {
namespace {

namespace k = kernels;
using gpu_test::eps_f;

struct In {
  float a[4];  // μ, g, α, d
  float b[4];  // u
  float c[4];  // host Jendersie–d'Eon parameters
};
constexpr std::size_t kSlots = 20;

std::vector<In> make_inputs(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const float gs[] = {0.95f, -0.95f, 0.5f, -0.5f, 0.0f, 0.37f, -0.61f, 0.83f, -0.2f};
  std::vector<In> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    double mu;
    const double r = uni(rng);
    if (r < 0.6) {
      mu = 2.0 * uni(rng) - 1.0;
    } else {  // grazing: μ within 10^-[1, 7] of ±1
      const double e = std::pow(10.0, -1.0 - 6.0 * uni(rng));
      mu = r < 0.8 ? 1.0 - e : -1.0 + e;
    }
    const float g = i % 3 == 0 ? gs[i / 3 % 9] : float(1.9 * uni(rng) - 0.95);
    const float alpha = float(5.0 * uni(rng));
    const float d = i % 4 == 0 ? float(0.05 + 4.9 * uni(rng)) : float(5.0 + 45.0 * uni(rng));
    double ghg, gd, al, wd;
    k::jendersie_deon_params(double(d), ghg, gd, al, wd);
    v[i] = In{{float(mu), g, alpha, d}, {float(uni(rng)), 0, 0, 0}, {float(ghg), float(gd), float(al), float(wd)}};
  }
  return v;
}

double hg_kappa(double mu, double g) {
  const double a = (1 - g) * (1 - g), b = 2 * g * (1 - mu);
  return (std::abs(a) + std::abs(b)) / (a + b);
}

struct Stat {
  double max_rel = 0, max_ratio = 0;
  std::size_t n = 0, fails = 0;
  void add(double err, double bound) {
    ++n;
    max_rel = std::max(max_rel, err);
    max_ratio = std::max(max_ratio, err / bound);
    if (!(err <= bound)) ++fails;
  }
};

TEST(GpuPhase, MatchesCppDouble) {
  POLYVOL_REQUIRE_DEVICE();
  const std::size_t n = 120000;
  const std::vector<In> in = make_inputs(n, 0x9e3779b97f4a7c15ull);
  std::string err;
  const std::vector<float> out = gpu_test::run_kernel(phase_comp_spirv, in, kSlots, &err);
  ASSERT_EQ(out.size(), n * kSlots) << err;

  const char* names[kSlots] = {"isotropic", "rayleigh", "hg", "cornette_shanks", "draine", "mie_hazy", "mie_murky",
                               "jendersie_deon(d>=5)", "gw_isotropic", "gw_rayleigh", "gw_hg", "gw_mie_hazy",
                               "gw_mie_murky", "sample_isotropic", "sample_rayleigh", "sample_hg", "cdf_hg",
                               "sample_mie_hazy", "sample_mie_murky", "hg_draine_mix(host params)"};
  Stat st[kSlots];
  Stat jd_small;  // d < 5: reported only (no spec bound, see above)
  for (std::size_t i = 0; i < n; ++i) {
    const double mu = in[i].a[0], g = in[i].a[1], alpha = in[i].a[2], d = in[i].a[3], u = in[i].b[0];
    const float* o = &out[i * kSlots];
    const double kb = hg_kappa(mu, g);
    const double hg_b = (6 * kb + 22) * eps_f;
    auto relc = [&](int s, double ref, double bound) { st[s].add(test::rel_err(o[s], ref), bound); };
    auto absc = [&](int s, double ref, double bound) { st[s].add(std::abs(o[s] - ref), bound); };
    relc(0, k::phase_isotropic(mu), eps_f);
    relc(1, k::phase_rayleigh(mu), 4 * eps_f);
    relc(2, k::phase_hg(mu, g), hg_b);
    relc(3, k::phase_cornette_shanks(mu, g), hg_b + 8 * eps_f);
    relc(4, k::phase_draine(mu, g, alpha), hg_b + 14 * eps_f);
    relc(5, k::phase_mie_hazy(mu), 20 * eps_f);
    relc(6, k::phase_mie_murky(mu), 70 * eps_f);
    {
      // Jendersie–d'Eon: sensitivities to the four parameters (central differences in double).
      double p[4];
      k::jendersie_deon_params(d, p[0], p[1], p[2], p[3]);
      auto eval = [&](const double* q) { return (1 - q[3]) * k::phase_hg(mu, q[0]) + q[3] * k::phase_draine(mu, q[1], q[2]); };
      const double ref = eval(p);
      double sens = 0;
      for (int j = 0; j < 4; ++j) {
        double q[4] = {p[0], p[1], p[2], p[3]};
        const double hstep = 1e-7 * std::max(std::abs(p[j]), 1e-3);
        q[j] = p[j] + hstep;
        const double up = eval(q);
        q[j] = p[j] - hstep;
        const double dn = eval(q);
        sens += std::abs((up - dn) / (2 * hstep) * p[j] / ref);
      }
      const double lobe_b = (6 * std::max(hg_kappa(mu, p[0]), hg_kappa(mu, p[1])) + 36) * eps_f;
      const double e = test::rel_err(o[7], k::phase_jendersie_deon(mu, d));
      if (d >= 5) {
        st[7].add(e, lobe_b + 40 * eps_f * sens);
      } else {
        jd_small.add(e, 1.0);
      }
      // Host-computed parameters (rounded to float, as uploaded): only the lobe evaluation.
      relc(19, eval(std::array<double, 4>{in[i].c[0], in[i].c[1], in[i].c[2], in[i].c[3]}.data()), lobe_b + 4 * eps_f);
    }
    relc(8, k::phase_gameworks_isotropic(mu), 0.0);
    relc(9, k::phase_gameworks_rayleigh(mu), 3 * eps_f);
    relc(10, k::phase_gameworks_hg(mu, g), hg_b);
    relc(11, k::phase_gameworks_mie_hazy(mu), 20 * eps_f);
    relc(12, k::phase_gameworks_mie_murky(mu), 70 * eps_f);
    absc(13, k::sample_isotropic(u), 2 * eps_f);
    {
      const double z = std::abs(4 * u - 2), A = std::cbrt(z + std::sqrt(z * z + 1));
      const double dA = std::ldexp(1.0, -21) * std::log(2.0) / 3 + 20 * eps_f;  // relative
      absc(14, k::sample_rayleigh(u), (A + 1 / A) * dA + 8 * eps_f);
    }
    {
      double bound;
      const double ag = std::abs(g);
      if (ag >= 0.5) {
        const double uu = g > 0 ? u : 1 - u;
        const double s = (1 - ag) * (1 + ag) / ((1 - ag) + 2 * ag * uu);
        bound = 24 * eps_f * (1 + ag * ag + s * s) / (2 * ag) + 4 * eps_f;
      } else {
        const double zz = 2 * u - 1, num = zz + g * (0.5 * (zz * zz + 3) + g * (zz + 0.5 * g * (zz * zz - 1)));
        const double den = 1 + g * zz;
        bound = 32 * eps_f * (std::abs(num) + 1) / (den * den);
      }
      absc(15, k::sample_hg(u, g), bound);
    }
    {
      const double gg = std::abs(g), m = g < 0 ? -mu : mu;
      const double omg = 1 - gg, A = omg * omg * (2 + gg), B = 2 * (1 - m);
      const double sb = std::sqrt(k::hg_base(m, gg)), den = sb * (omg * (1 + gg) + sb);
      const double z = (A - B) / den;
      absc(16, k::cdf_hg(mu, g), 0.5 * ((A + B) * 4 * eps_f / den + std::abs(z) * 24 * eps_f) + 2 * eps_f);
    }
    for (int s : {17, 18}) {
      const double nn = s == 17 ? 9.0 : 33.0;
      const double mu_ref = s == 17 ? k::sample_mie_hazy(u) : k::sample_mie_murky(u);
      const double x = 0.5 * (1 + mu_ref);
      const double dx = 2 * eps_f * (x + (nn + 1) * std::pow(x, nn) + 2 * u) / (1 + nn * std::pow(x, nn - 1)) + 4 * eps_f;
      absc(s, mu_ref, 2 * dx);
    }
  }
  for (std::size_t s = 0; s < kSlots; ++s) {
    std::printf("[gpu] %-28s n = %6zu  max err %.3g  max err/bound %.3f\n", names[s], st[s].n, st[s].max_rel,
                st[s].max_ratio);
    EXPECT_EQ(st[s].fails, 0u) << names[s] << ": " << st[s].fails << " of " << st[s].n << " exceed the bound";
  }
  std::printf("[gpu] jendersie_deon(d<5), GPU-side fits (no Vulkan bound): max rel err %.3g\n", jd_small.max_rel);
  EXPECT_NO_VALIDATION_MESSAGES();
}

// The GPU encoding of phase terms (gpu_structs.h phase_term_evaluate, as make_gpu_medium fills
// it) evaluates exactly the C++ PhaseFunction for every non-tabulated type, in both modes.
TEST(GpuPhase, TermEncodingMatchesPhaseFunction) {
  POLYVOL_REQUIRE_DEVICE();
  const std::vector<PhaseTerm> terms = {{PhaseFunction::isotropic(), Rgb(0.1)},
                                        {PhaseFunction::rayleigh(), Rgb(0.1)},
                                        {PhaseFunction::henyey_greenstein(-0.43), Rgb(0.1)},
                                        {PhaseFunction::cornette_shanks(0.71), Rgb(0.1)},
                                        {PhaseFunction::draine(0.52, 1.7), Rgb(0.1)},
                                        {PhaseFunction::mie_hazy(), Rgb(0.1)},
                                        {PhaseFunction::mie_murky(), Rgb(0.1)},
                                        {PhaseFunction::jendersie_deon(13.0), Rgb(0.1)}};
  for (PhaseMode mode : {PhaseMode::physical, PhaseMode::gameworks}) {
    std::vector<PhaseTerm> t = terms;
    if (mode == PhaseMode::gameworks) t.resize(3), t.push_back(terms[5]), t.push_back(terms[6]);
    const Medium m(t, Rgb(0.01), mode);
    auto g = vk::make_gpu_medium(m);
    POLYVOL_ASSERT_OK(g);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const glm::vec4 s = g.value().term_sigma_s[i], p = g.value().term_params[i];
      for (double mu : {-1.0, -0.3, 0.2, 0.97}) {
        const double want = t[i].phase.evaluate(mu, mode);
        const double got = k::phase_term_evaluate(int(s.w), double(p.x), double(p.y), double(p.z), double(p.w), mu);
        EXPECT_LT(test::rel_err(got, want), 1e-6) << i << " " << mu;  // float-rounded parameters
      }
    }
  }
}

}  // namespace
}  // namespace media
