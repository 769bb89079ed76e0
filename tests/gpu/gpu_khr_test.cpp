// SPDX-License-Identifier: Apache-2.0
// GPU (fp32 GLSL, tests/gpu/khr.comp) vs C++ (double) for KHR_lights_punctual's light model in the
// shared kernels: the smooth spot falloff, the range window, the inner-cone split of a clipped
// segment and one node of the ramp rule (falloff N = 2 up to cos θ_i, times the window's A r²),
// on the same fp32 inputs.
//
// Error analysis (ε = 2^-24; Vulkan: division within 2.5 ulp = 5ε, exp within (3 + 2|x|) ulp,
// other operations correctly rounded or better with fused multiply-adds):
//  falloff  x = (c − c_o)/(c_i − c_o): two subtractions of exact inputs (ε each), the division
//           5ε: 7ε; f = x² 2·7ε + ε = 15ε relative (the clamp adds none) → bar 16ε f.
//  window   q = r/R 5ε; (R − r)/R ε + 5ε; 1 + q ≤ 5ε q/(1 + q) + ε ≤ 3.5ε; q² 11ε, 1 + q² ≤ 6.5ε;
//           two products 2ε; then r² ε and the division 5ε: 24ε relative → bar 24ε A.
//  split    the ends are clip_segment_to_cone_cs's (tested in gpu_cone_test): checked here for the
//           wrapper's cases exactly (θ_i = θ_o: [c0, c1]; θ_i = 0 or a miss: i0 = i1 = c1) and, for a
//           proper inner cone, by backward error: the GPU's piece lies within δ of the inner cone
//           (g ≥ −2δ at its midpoint, δ = 32ε(|o − A| + |c1|), cone.h's bound), and a piece the GPU
//           drops is within 2δ of empty.
//  node     the weight W = f(cos φ)² e^{−u(e^z − e^{z_a})} sech z cosh(s/c) · window(h cosh z),
//           recomputed in double from the GPU's own a·v, a·ŵ (the geometry is the cone/point
//           tests'), per term (kernels/spot_inscatter.h): z from exp(s/c): δz = c cosh(s/c)(3 +
//           2|s|/c)ε, times |d ln W/dz| (central difference in double); sech, tanh from e^{−|z|}:
//           (12 + 4|z|)ε each, so cos φ to (|a·v| + |a·ŵ|)(13 + 4|z|)ε absolute and f² to twice
//           that over (cos φ − c_o), plus 15ε; the extinction's argument 4εx + (6 + 4|z|)ε u e^z +
//           (6 + 4|z_a|)ε u e^{z_a} and exp's own (3 + 2x)ε, x = u(e^z − e^{z_a}); sech (12 +
//           4|z|)ε, cosh(s/c) (8 + 2|s|/c)ε; the window at r = h cosh z: 24ε plus r's (12 + 4|z|)ε
//           times its log-slope 4q⁴/(1 − q⁴); five products 5ε.  Bar: that sum (per node), ×2.
#include <gtest/gtest.h>

#include <algorithm>

#include "gpu_khr_test_shaders.h"
#include "gpu_test_util.h"
#include "media/kernels/all.h"

namespace media {
namespace {

namespace k = kernels;
using gpu_test::eps_f;

struct Item {
  float origin[4], dir[4], apex[4], axis[4], extra[4], rule[4];
};

glm::dvec3 v3(const float* f) { return glm::dvec3(f[0], f[1], f[2]); }

// The inner cone's signed distance (kernels/cone.h: g = s p − c q, positive inside).
double cone_g(glm::dvec3 x, glm::dvec3 apex, glm::dvec3 axis, double c, double s) {
  const glm::dvec3 w = x - apex;
  return s * glm::dot(w, axis) - c * glm::length(glm::cross(w, axis));
}

double node_weight(double s, double eza, double u, double av, double aw, double co, double ci, double h, double R) {
  double mu;
  return k::spot_custom_weight_ramp(s, eza, u, av, aw, co, ci, 2.0, mu) *
         k::spot_custom_attenuation_factor(s, h, MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE, R, 0.0, 0.0, 0.0);
}

TEST(GpuKhr, LightModelMatchesCppDouble) {
  POLYVOL_REQUIRE_DEVICE();
  const std::size_t n = 20000;
  std::mt19937_64 rng(2020);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);  // a normalised Gaussian triple is uniform on the sphere
  auto unit = [&] { return glm::normalize(glm::dvec3(gauss(rng), gauss(rng), gauss(rng))); };
  std::vector<Item> in(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 apex(10 * uni(rng) - 5, 10 * uni(rng) - 5, 10 * uni(rng) - 5), axis = unit();
    const double th_o = (5.0 + 80.0 * uni(rng)) * MEDIA_PI / 180.0;
    // A quarter hard-edged (θ_i = θ_o), an eighth θ_i = 0, the rest in between.
    const int kind = int(i % 8);
    const double th_i = kind < 2 ? th_o : (kind == 2 ? 0.0 : th_o * uni(rng));
    const glm::dvec3 o(20 * uni(rng) - 10, 20 * uni(rng) - 10, 20 * uni(rng) - 10);
    const double L = 1 + 15 * uni(rng);
    glm::dvec3 perp = glm::normalize(glm::cross(axis, unit()));
    const glm::dvec3 d = glm::normalize(apex + L * axis + perp * (uni(rng) * L * std::tan(th_o)) - o);
    const float co = float(std::cos(th_o)), ci = std::max(float(std::cos(th_i)), co);
    float c0 = 0.0f, c1 = 0.0f;
    double dc0, dc1;
    if (k::clip_segment_to_cone(o, d, 0.0, 40.0, apex, axis, double(co), dc0, dc1)) c0 = float(dc0), c1 = float(dc1);
    const double R = 2.0 + 20.0 * uni(rng);
    const double h = std::pow(10.0, -2.0 + 3.0 * uni(rng));
    const double za = 4.0 * uni(rng) - 3.0;
    const double z = za + 4.0 * uni(rng);
    const double s = 1.5 * std::asinh(z / 1.5);
    in[i] = Item{{float(o.x), float(o.y), float(o.z), c0},
                 {float(d.x), float(d.y), float(d.z), c1},
                 {float(apex.x), float(apex.y), float(apex.z), co},
                 {float(axis.x), float(axis.y), float(axis.z), ci},
                 {float(std::sin(th_i)), float(co + (1.2 * uni(rng) - 0.1) * (1.0 - co)), float(1.3 * R * uni(rng)),
                  float(R)},
                 {float(s), float(std::exp(za)), float(0.05 * h * uni(rng)), float(h)}};
  }
  std::string err;
  const std::vector<float> out = gpu_test::run_kernel(khr_comp_spirv, in, 8, &err);
  ASSERT_EQ(out.size(), n * 8) << err;

  double worst[4] = {0, 0, 0, 0};  // error/bar: falloff, window, node; split backward failures
  std::size_t split_fails = 0, ramps = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Item& it = in[i];
    const float* g = &out[i * 8];
    const double co = it.apex[3], ci = it.axis[3], cphi = it.extra[1], r = it.extra[2], R = it.extra[3];
    const double f = k::spot_falloff_smooth(cphi, co, ci);
    worst[0] = std::max(worst[0], std::abs(g[0] - f) / (16 * eps_f * f + 1e-300));
    const double a = k::attenuation(MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE, r, R, 0.0, 0.0, 0.0);
    worst[1] = std::max(worst[1], std::abs(g[1] - a) / (24 * eps_f * a + 1e-300));
    // The split.
    const double c0 = it.origin[3], c1 = it.dir[3];
    if (c1 > c0) {
      if (ci <= co) {
        EXPECT_TRUE(g[2] == it.origin[3] && g[3] == it.dir[3]) << i;  // the hard cone: [c0, c1] whole
      } else if (ci >= 1.0) {
        EXPECT_TRUE(g[2] == it.dir[3] && g[3] == it.dir[3]) << i;  // θ_i = 0: no full-power piece
      } else {
        ++ramps;
        const glm::dvec3 o = v3(it.origin), d = v3(it.dir), A = v3(it.apex), ax = glm::normalize(v3(it.axis));
        const double si = it.extra[0];
        const double delta = 32 * eps_f * (glm::length(o - A) + std::abs(c1));
        double i0, i1;
        const bool hit = k::clip_segment_to_cone_cs(o, d, c0, c1, A, ax, ci, si, i0, i1) && i1 > i0;
        const bool ghit = g[3] > g[2];
        EXPECT_TRUE(g[2] >= c0 && g[3] <= c1 && g[2] <= g[3]) << i;
        if (ghit && cone_g(o + 0.5 * (double(g[2]) + double(g[3])) * d, A, ax, ci, si) < -2 * delta) ++split_fails;
        if (hit && !ghit && cone_g(o + 0.5 * (i0 + i1) * d, A, ax, ci, si) > 2 * delta) ++split_fails;
        if (!ghit) EXPECT_TRUE(g[2] == it.dir[3] && g[3] == it.dir[3]) << i;
      }
    }
    // One node of the ramp rule, from the GPU's own a·v, a·ŵ.
    const double s = it.rule[0], eza = it.rule[1], u = it.rule[2], h = it.rule[3], av = g[6], aw = g[7];
    const double W = node_weight(s, eza, u, av, aw, co, ci, h, R);
    const double cs = 1.5;
    const double z = cs * std::sinh(s / cs), az = std::abs(z), za = std::log(eza);
    const double dz = 1e-5;
    auto wz = [&](double zz) { return node_weight(cs * std::asinh(zz / cs), eza, u, av, aw, co, ci, h, R); };
    const double wp = wz(z + dz), wm = wz(z - dz);
    if (!(W > 0.0 && wp > 0.0 && wm > 0.0)) continue;  // at a cone or range edge: W = 0 there
    const double dlnw = std::abs(std::log(wp) - std::log(wm)) / (2 * dz);
    const double th = std::tanh(z), sech = 1.0 / std::cosh(z);
    const double cph = av * th + aw * sech;
    const double x = u * (std::exp(z) - eza);
    const double q = h * std::cosh(z) / R, q4 = q * q * q * q;
    double eta = dlnw * cs * std::cosh(s / cs) * (3 + 2 * std::abs(s) / cs) * eps_f;          // z from s
    eta += 2 * (std::abs(av) + std::abs(aw)) * (13 + 4 * az) * eps_f / std::max(cph - co, 1e-300) + 15 * eps_f;  // f²
    eta += (4 * x + (6 + 4 * az) * u * std::exp(z) + (6 + 4 * std::abs(za)) * u * eza + 3 + 2 * x) * eps_f;  // extinction
    eta += (12 + 4 * az) * eps_f + (8 + 2 * std::abs(s) / cs) * eps_f;                        // sech, cosh(s/c)
    eta += (24 + (12 + 4 * az) * 4 * q4 / std::max(1 - q4, 1e-300)) * eps_f + 5 * eps_f;    // window, products
    worst[2] = std::max(worst[2], std::abs(g[4] - W) / (2 * eta * W));
  }
  std::printf("[gpu] khr: max error/bar: falloff %.3f, window %.3f, ramp node %.3f; %zu proper inner-cone splits, %zu "
              "backward failures\n",
              worst[0], worst[1], worst[2], ramps, split_fails);
  EXPECT_LE(worst[0], 1.0);
  EXPECT_LE(worst[1], 1.0);
  EXPECT_LE(worst[2], 1.0);
  EXPECT_GT(ramps, n / 4);
  EXPECT_EQ(split_fails, 0u);
  EXPECT_NO_VALIDATION_MESSAGES();
}

}  // namespace
}  // namespace media
