// SPDX-License-Identifier: Apache-2.0
// GPU vs C++ for the point-light in-scatter through the medium-only table (media/tables/medium_lut.h,
// kernels/point_inscatter.h): the table uploaded as a sampler2DArray, the GLSL
// medium_inscatter_point (tests/gpu/medium_lut.glsl) with hardware and with manual bilinear
// filtering, against the C++ inscatter_point through the SAME table (double), 1.2e5 rays over
// optical depths 1e-4 … 1e2; and both against the adaptive double reference on a subset.
//
// Error analysis (ε = 2^-24, Vulkan's precision rules as in gpu_phase_test.cpp).  Per channel
// L = (I/h)(S_a − S_b), S_e = E_e F_e Σσ_s,i R_i(x_e, z_e), E_e = e^{−τ_e}, τ_e = σ_t (t_e + r_e):
//  - E_e: the argument's rounding (t + r to 3ε, times σ_t: 4ε relative, i.e. 4ε τ_e absolute)
//    plus exp's 3 + 2τ_e ulp: (6 + 8τ_e)ε;
//  - F_e, the products, the σ_s-weighted sum over terms and I/h: ≤ 30ε;
//  - the lookup: the coordinates' error moves the filtered value by (coordinate error in texels)
//    × J_e, J_e = the largest relative difference between the four texels around the lookup
//    (computed from the table here).  Manual filtering: x and z are good to ≤ 32ε absolute
//    (three log1p of Vulkan's log, 2^-21 absolute, over a denominator ≥ 1; z from a sqrt), i.e.
//    32ε (n − 1) texels, and the fp32 weights and lerps add ≤ 4ε.  Hardware filtering: the
//    weights are quantised to subTexelPrecisionBits, an extra 2^-(bits+1) texels;
//  - so η_e = (36 + 8τ_e)ε + J_e q and |δL|/L ≤ (S_a η_a + S_b η_b)/(S_a − S_b) (κ ≤ 2 keeps
//    this ≤ 3 max η);
//  - where the C++ side takes the direct Gauss–Legendre path (κ > 2): 64 nodes of an integrand
//    with exp of |argument| ≤ 1 and the phase sum: E_a (6 + 8τ_a)ε, the fp32 sum of 64 nodes 64ε,
//    per node the phase sum ~40ε, the exp ~10ε, y_offset's sin/cos/division ~20ε, weights and
//    widths ~10ε (sin/cos/atan assumed good to a few ulp for |x| ≤ π — Vulkan only promises
//    2^-11 absolute for sin/cos and 4096 ulp for atan; lavapipe and desktop GPUs do far better,
//    and the one place where atan's relative error mattered, the segment width, uses a series):
//    ≤ (150 + 64 + 6 + 8τ_a)ε, plus the phase's
//    sensitivity to ξ (ξ_a = 2 atan y_a − π/2 + φ is good to 12ε absolute: atan ~4ε of ≤ π/2,
//    doubled, ulp(π/2) = 2ε, the addition 2ε): 12ε |d ln Σσ_s p(−sin ξ)/dξ|, large
//    near the forward peak of a narrow lobe (JD's g_HG = 0.99: ~1/(1 − g));
//  - the geometry: with κ_h = |P − o|/h (large for a ray aimed close to a distant light), h =
//    |(P − o) × v| from fp32 vectors carries ≤ 4εκ_h relative (P − o: √3 ε|P − o|, the cross
//    product of nearly parallel vectors 2ε|P − o|) and t0 = (P − o)·v ≤ 5εκ_h h absolute, so each
//    δ_e = t_e − t0 moves by that much.  L depends on h through 1/h (4εκ_h), and the width
//    Δξ = 2Δt(y_a + y_b)/((r_a + r_b)(1 + y_a y_b)) on each y_e (sensitivity ≤ 2, relative error
//    ≤ 5εκ_h) and r_e (≤ 1, ≤ 5εκ_h): 4 + 2(10 + 5) = 34εκ_h; and E_e = e^{−σ_t(t_e + r_e)} gets
//    the absolute error 5ε|P − o| of r_e in its exponent: 10ε σ_t|P − o| (both ends).  So
//    + (34κ_h + 10σ_t|P − o|)ε always.  This first-order count is exceeded (by ≤ 1.5×, on ~1e-4 of
//    the rays) for rays aimed within ~1° of a distant light (κ_h > 50) over segments shorter than
//    ~1e-6 optical depths, where the correlated errors of h, t0 and both δ_e no longer add up
//    linearly; those rays (counted and printed) are held to twice the geometric term;
//  - where κ lies within 1% of the limit the fp32 and double sides may take different paths;
//    there the difference is bounded by |L_lookup − L_direct| (both computed in double) + the
//    bound above.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

#include "gpu_point_test_shaders.h"
#include "gpu_test_util.h"
#include "media/tables/medium_lut.h"
#include "media/vulkan/light.h"

namespace media {
namespace {

namespace k = kernels;
using gpu_test::eps_f;

struct RayIn {
  float origin[4];  // xyz, t_a
  float dir[4];     // xyz, t_b (< 0: ∞)
};
struct Block {
  gpu::GpuMedium medium;
  gpu::GpuLight light;
};

Medium test_medium() {
  return Medium({{PhaseFunction::henyey_greenstein(0.83), Rgb(0.011, 0.013, 0.017)},
                 {PhaseFunction::henyey_greenstein(-0.35), Rgb(0.004, 0.005, 0.006)},
                 {PhaseFunction::rayleigh(), Rgb(0.002, 0.003, 0.005)},
                 {PhaseFunction::jendersie_deon(12.0), Rgb(0.003, 0.002, 0.001)},
                 {PhaseFunction::mie_murky(), Rgb(0.001, 0.0015, 0.002)}},
                Rgb(0.001, 0.002, 0.0015));
}

// The double-side quantities the bound needs, for one channel (mirrors inscatter_point).
struct Cond {
  double s_a = 0, s_b = 0, tau_a = 0, tau_b = 0, j_a = 0, j_b = 0, kappa_h = 1, phase_xi = 0, tau_r = 0, h = 1;
  bool direct = false, ambiguous = false;
  double l_lookup = 0, l_direct = 0;
};

double jump(const MediumLut& lut, const Medium& m, int c, double x, double z) {
  const double fs = std::clamp(x * (lut.nx() - 1), 0.0, double(lut.nx() - 1));
  const double ft = std::clamp(z * (lut.nz() - 1), 0.0, double(lut.nz() - 1));
  const int i0 = std::min(int(fs), lut.nx() - 2), j0 = std::min(int(ft), lut.nz() - 2);
  double v[4], lo = HUGE_VAL, hi = -HUGE_VAL;
  for (int q = 0; q < 4; ++q) {
    v[q] = 0;
    for (int t = 0; t < lut.channels(); ++t) {
      v[q] += m.terms()[std::size_t(t)].sigma_s[c] * lut.texel(0, i0 + (q & 1), j0 + (q >> 1), t);
    }
    lo = std::min(lo, v[q]);
    hi = std::max(hi, v[q]);
  }
  return (hi - lo) / std::max(std::abs(lo), 1e-300);
}

Cond condition(const MediumLut& lut, const PointLight& light, glm::dvec3 o, glm::dvec3 v, double t_a, double t_b, int c) {
  const Medium& m = lut.medium();
  const bool b_inf = std::isinf(t_b);
  double h, ya, yb, pa, pb, dy;
  k::point_segment_geometry(o, v, light.position, light.min_distance, t_a, b_inf ? 0.0 : t_b, b_inf, h, ya, yb, pa, pb,
                            dy);
  const double wp = lut.peak_width(), wb = lut.back_peak_width(), wz = lut.depth_width(), st = m.sigma_t()[c], u = st * h;
  std::vector<double> r(std::size_t(lut.channels()));
  auto weighted = [&](double x, double z) {
    lut.lookup(0, x, z, r.data());
    double s = 0;
    for (int i = 0; i < lut.channels(); ++i) s += m.terms()[std::size_t(i)].sigma_s[c] * r[std::size_t(i)];
    return s;
  };
  Cond q;
  q.h = h;
  q.kappa_h = glm::length(light.position - o) / h;
  q.tau_r = st * glm::length(light.position - o);
  q.tau_a = st * pa;
  const double xa = k::point_lut_x_from_y(ya, wp, wb), za = k::point_lut_z_from_uy(u, ya, wz);
  q.s_a = k::point_endpoint_term(std::exp(-q.tau_a), u, ya, wz, weighted(xa, za));
  q.j_a = jump(lut, m, c, xa, za);
  if (!b_inf) {
    q.tau_b = st * pb;
    const double xb = k::point_lut_x_from_y(yb, wp, wb), zb = k::point_lut_z_from_uy(u, yb, wz);
    if (std::exp(-q.tau_b) > 0) q.s_b = k::point_endpoint_term(std::exp(-q.tau_b), u, yb, wz, weighted(xb, zb));
    q.j_b = jump(lut, m, c, xb, zb);
  }
  double l;
  q.direct = !k::point_combine(q.s_a, q.s_b, lut.conditioning_limit(), l);
  const double kappa = q.s_a / (q.s_a - q.s_b);
  q.ambiguous = !(q.s_a - q.s_b > 0) || std::abs(kappa - lut.conditioning_limit()) < 0.01 * lut.conditioning_limit();
  auto sp = [&m](int ch, double mu) {
    double s = 0;
    for (const PhaseTerm& t : m.terms()) s += t.sigma_s[ch] * t.phase.evaluate(mu, m.mode());
    return s;
  };
  {
    // |d ln Σσ_s p(−sin ξ)/dξ| over the segment (ends and middle), by central differences.
    const double xa_ = k::point_xi_from_y(ya), wd = k::point_xi_width(ya, yb, dy, b_inf);
    for (double f : {0.0, 0.5, 1.0}) {
      const double xi = std::min(xa_ + f * wd, 0.5 * MEDIA_PI - 1e-6), hs = 1e-6;
      const double up = sp(c, -std::sin(xi + hs)), dn = sp(c, -std::sin(std::max(xi - hs, -0.5 * MEDIA_PI)));
      q.phase_xi = std::max(q.phase_xi, std::abs(std::log(up / dn)) / (xi + hs - std::max(xi - hs, -0.5 * MEDIA_PI)));
    }
  }
  q.l_lookup = light.intensity[c] * (q.s_a - q.s_b) / h;
  q.l_direct = light.intensity[c] * k::point_direct_segment(sp, c, u, k::point_xi_from_y(ya), k::point_xi_width(ya, yb, dy, b_inf),
                                                                  std::exp(-q.tau_a), 8) / h;
  return q;
}

TEST(GpuPoint, MatchesCppThroughTheSameTable) {
  POLYVOL_REQUIRE_DEVICE();
  vk::HeadlessDevice& dev = gpu_test::device();
  const Medium medium = test_medium();
  LutOptions lo;
  lo.nx = 256;
  lo.nz = 64;
  lo.spot_layers = false;
  const auto t_build = std::chrono::steady_clock::now();
  const MediumLut lut = MediumLut::build(medium, lo);
  std::printf("[gpu] MediumLut::build %dx%d, %d terms: %.2f s\n", lo.nx, lo.nz, lut.channels(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_build).count());

  PointLight light;
  light.position = glm::dvec3(glm::vec3(3.1f, 1.7f, -2.3f));  // float-exact, as uploaded
  light.intensity = Rgb(1.3, 1.0, 0.7);

  const std::size_t n = 120000;
  std::mt19937_64 rng(424242);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto unit = [&] { return gpu_test::random_unit(rng, uni); };
  const double st_mean = (medium.sigma_t().r + medium.sigma_t().g + medium.sigma_t().b) / 3;
  std::vector<RayIn> rays(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double R = std::pow(10.0, -1.0 + 4.0 * uni(rng));  // eye-light distance 0.1 … 1000
    const glm::vec3 o = glm::vec3(light.position + R * unit());
    glm::dvec3 d = unit();
    if (i % 4 == 0) d = glm::normalize(light.position - glm::dvec3(o) + 0.05 * R * unit());  // near the light
    const glm::vec3 df = glm::vec3(d);
    const double tau = std::pow(10.0, -4.0 + 6.0 * uni(rng));
    const bool inf = i % 10 == 0;
    const double t_b = tau / st_mean;
    const double t_a = i % 3 == 0 ? 0.3 * uni(rng) * t_b : 0.0;
    rays[i] = RayIn{{o.x, o.y, o.z, float(t_a)}, {df.x, df.y, df.z, inf ? -1.0f : float(t_b)}};
  }

  auto img = vk::upload_medium_lut(dev, lut, VK_FILTER_LINEAR);
  POLYVOL_ASSERT_OK(img);
  auto kernel = gpu_test::make_ray_kernel(point_comp_spirv, rays, n * 16, sizeof(Block),
                                          {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, 4);
  POLYVOL_ASSERT_OK(kernel);
  gpu_test::RayKernel k = std::move(kernel).value();
  vk::ComputePipeline& p = k.pipe;
  POLYVOL_ASSERT_OK(p.bind(3, img.value()));

  std::vector<float> gpu[2];
  for (int manual = 0; manual < 2; ++manual) {
    auto g = vk::make_gpu_medium(medium, &lut, manual ? MEDIA_GPU_LUT_MANUAL_BILINEAR : 0);
    POLYVOL_ASSERT_OK(g);
    Block b{g.value(), vk::pack_gpu_light(vk::core_light(light), glm::dvec3(0.0), 0.0, false)};
    POLYVOL_ASSERT_OK(k.ubo.upload(&b, sizeof(b)));
    POLYVOL_ASSERT_OK(p.dispatch_with(uint32_t(n), uint32_t((n + 63) / 64)));
    auto v = k.out.download_vector<float>(n * 4);
    POLYVOL_ASSERT_OK(v);
    gpu[manual] = std::move(v).value();
  }

  const double bits = dev.subtexel_precision_bits();
  const double q_hw = std::ldexp(1.0, -int(bits) - 1) + 32 * eps_f * (lo.nx - 1);
  const double q_manual = 32 * eps_f * (lo.nx - 1);
  double max_err_clear[2] = {0, 0}, max_err_lookup[2] = {0, 0};
  double max_err[2] = {0, 0}, max_ratio[2] = {0, 0}, max_err_ref[3] = {0, 0, 0};
  std::size_t fails[2] = {0, 0}, n_flushed = 0, n_aimed = 0, n_direct = 0, n_ambiguous = 0, n_ref = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const RayIn& r = rays[i];
    const glm::dvec3 o(r.origin[0], r.origin[1], r.origin[2]), v(r.dir[0], r.dir[1], r.dir[2]);
    const double t_a = r.origin[3], t_b = r.dir[3] < 0 ? HUGE_VAL : double(r.dir[3]);
    const Rgb cpu = inscatter_point(lut, light, o, v, t_a, t_b);
    const bool with_ref = i % 300 == 0;
    Rgb ref(0.0);
    if (with_ref) {
      ref = compute_point_inscatter_reference(medium, light, o, v, t_a, t_b);
      ++n_ref;
    }
    for (int c = 0; c < 3; ++c) {
      const Cond q = condition(lut, light, o, v, t_a, t_b, c);
      n_direct += q.direct;
      n_ambiguous += q.ambiguous;
      for (int manual = 0; manual < 2; ++manual) {
        const double qq = manual ? q_manual : q_hw;
        double bound;
        // See the header; rays aimed within ~1° of a light (κ_h > 50) are bounded separately.
        const double geo = (q.kappa_h > 50 ? 2.0 : 1.0) * (34 * q.kappa_h + 10 * q.tau_r) * eps_f;
        if (manual == 0 && q.kappa_h > 50) ++n_aimed;
        if (q.direct) {
          bound = (220 + 8 * q.tau_a) * eps_f + 12 * eps_f * q.phase_xi + geo;
        } else {
          const double ea = (36 + 8 * q.tau_a) * eps_f + q.j_a * qq, eb = (36 + 8 * q.tau_b) * eps_f + q.j_b * qq;
          bound = (q.s_a * ea + q.s_b * eb) / (q.s_a - q.s_b) + geo;
        }
        if (q.ambiguous) bound += test::rel_err(q.l_lookup, q.l_direct) + (220 + 8 * q.tau_a) * eps_f;
        const double got = gpu[manual][i * 4 + std::size_t(c)];
        double e = test::rel_err(got, cpu[c]);
        // fp32 range: where E_a or S_a fall below 2·FLT_MIN the GPU may flush denormals (Vulkan
        // allows it): checked in absolute terms, |δL| ≤ I·2 FLT_MIN/h (as in gpu_directional_test).
        const double fmin2 = std::ldexp(1.0, -125);
        if (std::exp(-q.tau_a) < fmin2 || q.s_a < fmin2) {
          if (manual == 0) ++n_flushed;
          e = std::abs(got - cpu[c]) <= light.intensity[c] * fmin2 / q.h ? 0.0 : HUGE_VAL;
        }
        max_err[manual] = std::max(max_err[manual], e);
        if (!q.ambiguous) max_err_clear[manual] = std::max(max_err_clear[manual], e);
        if (!q.ambiguous && !q.direct) max_err_lookup[manual] = std::max(max_err_lookup[manual], e);
        max_ratio[manual] = std::max(max_ratio[manual], e / bound);
        if (!(e <= bound) || !std::isfinite(got)) {
          ++fails[manual];
          std::printf("[gpu] over the bound: ray %zu channel %d: rel err %.3g, bound %.3g (direct %d, tau_a %.3g, tau_b "
                      "%.3g, S_a %.3g, S_b %.3g, kappa_h %.3g)\n",
                      i, c, e, bound, int(q.direct), q.tau_a, q.tau_b, q.s_a, q.s_b, q.kappa_h);
        }
        if (with_ref) max_err_ref[manual] = std::max(max_err_ref[manual], test::rel_err(got, ref[c]));
      }
      if (with_ref) max_err_ref[2] = std::max(max_err_ref[2], test::rel_err(cpu[c], ref[c]));
    }
  }
  const char* names[2] = {"hardware bilinear", "manual bilinear"};
  for (int manual = 0; manual < 2; ++manual) {
    std::printf("[gpu] point LUT, %-17s: max rel err vs C++ (same table) %.3g, max err/bound %.3f; vs double "
                "reference (%zu rays) %.3g\n",
                names[manual], max_err[manual], max_ratio[manual], n_ref, max_err_ref[manual]);
    std::printf("[gpu]   excluding the %s near the kappa switch: max rel err %.3g (two-lookup path %.3g)\n",
                "evaluations", max_err_clear[manual], max_err_lookup[manual]);
    EXPECT_EQ(fails[manual], 0u) << names[manual];
  }
  std::printf("[gpu] point LUT: C++ vs double reference %.3g; %zu of %zu channel evaluations direct (kappa > 2), "
              "%zu near the switch, %zu with kappa_h > 50, %zu below FLT_MIN; subTexelPrecisionBits %g\n",
              max_err_ref[2], n_direct, 3 * n, n_ambiguous, n_aimed, n_flushed, bits);
  // The GPU adds nothing visible to the table's own error.
  EXPECT_LT(max_err_ref[1], max_err_ref[2] + 3 * max_err[1] + 1e-6);
  EXPECT_NO_VALIDATION_MESSAGES();
}

}  // namespace
}  // namespace media
