// SPDX-License-Identifier: Apache-2.0
// KHR_lights_punctual's `range` (the windowed inverse square, media/attenuation.h) through the
// point-light table and the spot rules, against adaptive quadrature in double; and the glTF → polyvol
// light conversion (media/khr_lights.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <glm/trigonometric.hpp>

#include "media/khr_lights.h"
#include "media/tables/point_light_table.h"
#include "media/spot.h"
#include "test_util.h"

namespace media {
namespace {

using test::rel_err;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The specification's text: max(min(1 − (d/range)⁴, 1), 0)/d², in long double (64-bit mantissa):
// its own cancellation near d = range costs 4·2^-64/(1 − q⁴) relative, ≤ 1.2e-16 for q ≤ 0.999.
double spec_window(double d, double range) {
  const long double q = static_cast<long double>(d) / range;
  const long double w = std::max(std::min(1.0L - q * q * q * q, 1.0L), 0.0L);
  return double(w / (static_cast<long double>(d) * d));
}

TEST(KhrRange, KernelIsTheSpecificationsWindow) {
  const double R = 7.5;
  const Attenuation a = Attenuation::windowed_inverse_square(R);
  EXPECT_EQ(a.cutoff_radius(), R);
  EXPECT_EQ(a.clamp_radius(), 0.0);
  // The kernel: (R − r)/R (1 + q)(1 + q²)/r², five roundings of O(1) factors plus the quotient:
  // ≤ 7 u = 7.8e-16 relative, plus the reference's 1.2e-16 (q ≤ 0.999): 1e-15.
  for (double q : {1e-6, 0.01, 0.3, 0.5, 0.9, 0.99, 0.999}) {
    const double r = q * R;
    EXPECT_LE(rel_err(a.evaluate(r), spec_window(r, R)), 1e-15) << q;
  }
  // Near the range the factored form keeps its relative accuracy, where 1 − q⁴ in double would not.
  const double r = R * (1.0 - 1e-12);
  const double exact = 4e-12 / (r * r);  // 1 − (1 − ε)⁴ = 4ε − 6ε² … , ε = 1e-12: 6e-12 relative to 4ε
  EXPECT_LE(rel_err(a.evaluate(r), exact), 1e-3);  // R(1 − 1e-12) itself rounds by u/1e-12 = 1.1e-4
  // d ≥ range: exactly 0 (the light ends there).
  EXPECT_EQ(a.evaluate(R), 0.0);
  EXPECT_EQ(a.evaluate(R * 1.0000001), 0.0);
  EXPECT_EQ(a.evaluate(1e3 * R), 0.0);
  // The fp32 kernel (the GLSL source) on fp32 inputs: the same ~7 roundings in float, 7 · 6e-8.
  for (float rf : {0.01f, 1.0f, 3.3f, 7.0f, 7.4f}) {
    const float f = kernels::attenuation<float>(MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE, rf, 7.5f, 0.f, 0.f, 0.f);
    EXPECT_LE(rel_err(f, spec_window(rf, 7.5)), 5e-7) << rf;
  }
  // The spot rule's factor A(r) r² is the window itself.
  EXPECT_EQ(kernels::attenuation_window(3.0, 7.5), kernels::attenuation_window_gap(3.0, 7.5, 4.5));
}

TEST(KhrRange, Validation) {
  for (double bad : {0.0, -1.0, kInf, std::nan("")}) {
    EXPECT_EQ(test::thrown_field([&] { Attenuation::windowed_inverse_square(bad); }), "attenuation.A") << bad;
    EXPECT_EQ(test::thrown_field([&] { khr::attenuation_from_gltf(bad); }), "KHR_lights_punctual.range") << bad;
  }
}

// A medium of fog with a forward lobe: HG 0.6 + Rayleigh, absorption; σ_t ≈ 0.05 per unit, so
// σ_t R ≈ 0.5 for the range R = 10 below (the thin-to-moderate regime of a lit room).
Medium fog() {
  return Medium({{PhaseFunction::henyey_greenstein(0.6), Rgb(0.03, 0.035, 0.04)},
                 {PhaseFunction::rayleigh(), Rgb(0.005, 0.01, 0.02)}},
                Rgb(0.01));
}

// Point light through a PointLightTable of the window, against compute_point_inscatter_reference
// (adaptive Gauss–Kronrod of A(r) in ξ, cut at the range).  Rays: h log-uniform in [h_min, 1.5R]
// (~6 % miss the range sphere: zero), eyes inside and outside the sphere (t0 ∈ [−2R, 2R]), to
// infinity or to a point of the line.  Bound (media/tables/point_light_table.h): per endpoint ε_e ≤ 5.2e-6
// measured over its generator; a segment is a difference of two endpoint terms, so
// |ΔL| ≤ ε_e (L_a + L_b), L_a, L_b the in-scatter from t = 0 and from t_max to the exit.  The bar is
// 1e-5 (L_a + L_b), i.e. 2× the measured ε_e.
TEST(KhrRange, PointLightTable) {
  const double R = 10.0;
  const Medium m = fog();
  const Attenuation att = Attenuation::windowed_inverse_square(R);
  const PointLightTable table(m, att, R);
  EXPECT_EQ(table.range(), R);
  auto g = test::rng(2020);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const glm::dvec3 P(0.5, -1.0, 2.0);
  const Rgb I(1.0, 0.8, 0.6);
  double worst = 0.0;
  int lit = 0, dark = 0;
  for (int i = 0; i < 200; ++i) {
    const double h = test::log_uniform(g, 2e-2, 1.5 * R);
    const double t0 = (4.0 * u(g) - 2.0) * R;
    const double t_max = u(g) < 0.3 ? kInf : 4.0 * R * u(g);
    // A ray with closest approach t0 at distance h from P: origin o = P − t0 v + h w.
    const glm::dvec3 v = glm::normalize(glm::dvec3(u(g) - 0.5, u(g) - 0.5, u(g) - 0.5));
    const glm::dvec3 w = glm::normalize(glm::cross(v, glm::dvec3(0.3, 1.0, -0.2)));
    const glm::dvec3 o = P - t0 * v + h * w;
    const Rgb got = table.lookup_inscatter(I, o, v, P, t_max);
    const Rgb want = compute_point_inscatter_reference(m, att, I, o, v, P, t_max, R);
    const Rgb la = compute_point_inscatter_reference(m, att, I, o, v, P, kInf, R);
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(got[c]));
      if (h >= R) {  // the line misses the range sphere: nothing
        EXPECT_EQ(got[c], 0.0);
        dark += c == 0;
        continue;
      }
      const double lb = la[c] - want[c];  // in-scatter from t_max to the exit (0 past it)
      const double bound = 1e-5 * (la[c] + std::max(lb, 0.0));
      EXPECT_LE(std::abs(got[c] - want[c]), bound + 1e-300) << i << " h/R " << h / R << " t0/R " << t0 / R;
      if (want[c] > 0.0) worst = std::max(worst, std::abs(got[c] - want[c]) / (la[c] + std::max(lb, 0.0))), ++lit;
    }
  }
  std::printf("point light, windowed range: worst |error|/(L_a + L_b) %.3g over %d lit channel values, %d rays miss\n",
              worst, lit, dark);
  EXPECT_GT(lit, 300);
  EXPECT_GT(dark, 5);
}

// Spot lights with the window: custom (N = 2.5) and smooth falloffs, through the MediumLut overload
// (everything by the custom rule with A r² = the window at its nodes, the segment clipped to the
// range: ≤ 1e-6 at 17 nodes, the custom rule's bar in tests/spot_test.cpp) and the PointLightTable
// overload (the smooth falloff's full-power piece by the table: its ε_e bound, ≤ 1e-4 as
// tests/spot_test.cpp's AttenuationModels none).  Eyes inside and outside the range sphere, rays
// crossing it, missing it, and ending before it (d > range along the whole segment: zero).
TEST(KhrRange, SpotLights) {
  const double R = 10.0;
  const Medium m = fog();
  const MediumLut tiny = MediumLut::build(m, LutOptions{16, 16, LutPrecision::f32, false, 0, {}});
  const Attenuation att = Attenuation::windowed_inverse_square(R);
  const PointLightTable table(m, att, R);
  auto g = test::rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_rule = 0.0, worst_table = 0.0;
  int lit = 0, outside = 0;
  for (int i = 0; i < 300; ++i) {
    SpotLight s;
    s.position = glm::dvec3(8.0 * u(g) - 4.0, 8.0 * u(g) - 4.0, 8.0 * u(g) - 4.0);
    s.axis = glm::normalize(glm::dvec3(u(g) - 0.5, u(g) - 0.5, u(g) - 0.5));
    const double outer = glm::radians(10.0 + 60.0 * u(g));
    s.cos_outer = std::cos(outer);
    s.cos_inner = std::cos(outer * u(g));
    s.attenuation = att;
    s.range = R;
    s.min_distance = 1e-2;  // the table's h clamp is 1e-3 R: keep rays beyond both
    // The eye at up to 2.5R from the light, aimed into the cone (most rays cross it).
    const glm::dvec3 eye = s.position + 2.5 * R * u(g) * glm::normalize(glm::dvec3(u(g) - 0.5, u(g) - 0.5, u(g) - 0.5));
    const glm::dvec3 target = s.position + R * u(g) * glm::normalize(s.axis + 0.5 * std::tan(outer) *
                                                                    glm::dvec3(u(g) - 0.5, u(g) - 0.5, u(g) - 0.5));
    const glm::dvec3 v = glm::normalize(target - eye);
    const double t_b = u(g) < 0.2 ? kInf : 3.0 * R * u(g);
    outside += glm::length(eye - s.position) > R;
    for (SpotFalloff f : {SpotFalloff::custom, SpotFalloff::smooth}) {
      s.falloff = f;
      s.power = 2.5;
      const Rgb want = compute_spot_inscatter_reference(m, s, eye, v, 0.0, std::isinf(t_b) ? 1e6 : t_b);
      const Rgb rule = inscatter_spot(tiny, s, eye, v, 0.0, t_b);
      const Rgb tab = inscatter_spot(table, s, eye, v, 0.0, t_b);
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(std::isfinite(rule[c]) && std::isfinite(tab[c]));
        if (want[c] > 1e-300) {
          worst_rule = std::max(worst_rule, rel_err(rule[c], want[c]));
          worst_table = std::max(worst_table, rel_err(tab[c], want[c]));
          lit += c == 0;
        } else {
          EXPECT_EQ(rule[c], 0.0);
          EXPECT_LE(tab[c], 1e-300);
        }
      }
    }
  }
  std::printf("spot lights, windowed range: worst relative error %.3g (custom rule), %.3g (table); %d lit, %d eyes "
              "outside the range\n",
              worst_rule, worst_table, lit, outside);
  EXPECT_GT(lit, 200);
  EXPECT_GT(outside, 50);
  EXPECT_LE(worst_rule, 1e-6);
  EXPECT_LE(worst_table, 1e-4);
  // A segment that ends before the range sphere begins: exactly 0.
  SpotLight s;
  s.position = glm::dvec3(0.0, 0.0, -30.0);
  s.axis = glm::dvec3(0.0, 0.0, 1.0);
  s.falloff = SpotFalloff::smooth;
  s.cos_inner = 0.95;
  s.attenuation = att;
  s.range = R;
  const glm::dvec3 v(0.0, 0.0, -1.0);
  EXPECT_EQ(inscatter_spot(tiny, s, glm::dvec3(0.0), v, 0.0, 19.0)[0], 0.0);  // d > 11 > range
  EXPECT_GT(inscatter_spot(tiny, s, glm::dvec3(0.0), v, 0.0, 25.0)[0], 0.0);
}

// ---- glTF → polyvol ---------------------------------------------------------------------------------

TEST(KhrLights, UnitsAndMapping) {
  const glm::dvec3 color(1.0, 0.5, 0.25);
  const SpotLight s = khr::spot_from_gltf(color, 683.0, 12.0, 0.2, 0.6, glm::dvec3(1, 2, 3), glm::dvec3(0, 0, -2));
  EXPECT_EQ(s.falloff, SpotFalloff::smooth);
  EXPECT_DOUBLE_EQ(s.intensity.r, 1.0);  // 683 cd of white = 1 W/sr
  EXPECT_DOUBLE_EQ(s.intensity.b, 0.25);
  EXPECT_DOUBLE_EQ(s.cos_inner, std::cos(0.2));
  EXPECT_DOUBLE_EQ(s.cos_outer, std::cos(0.6));
  EXPECT_EQ(s.axis, glm::dvec3(0, 0, -1));
  EXPECT_EQ(s.attenuation.kind, AttenuationKind::windowed_inverse_square);
  EXPECT_EQ(s.attenuation.A, 12.0);
  EXPECT_EQ(s.range, 12.0);
  const SpotLight u = khr::spot_from_gltf(color, 1.0, std::nullopt, 0.0, 1.5707963267948966, glm::dvec3(0),
                                          glm::dvec3(1, 0, 0));
  EXPECT_EQ(u.attenuation.kind, AttenuationKind::inverse_square);
  EXPECT_TRUE(std::isinf(u.range));
  EXPECT_EQ(u.cos_outer, 1e-4);  // π/2 narrowed to polyvol's widest cone
  EXPECT_EQ(u.cos_inner, 1.0);
  const khr::GltfPointLight p = khr::point_from_gltf(color, 6.83, 5.0, glm::dvec3(0));
  EXPECT_DOUBLE_EQ(p.light.intensity.g, 0.005);
  EXPECT_EQ(p.attenuation.cutoff_radius(), 5.0);
  const khr::GltfDirectionalLight d = khr::directional_from_gltf(color, 68300.0, glm::dvec3(0, -3, 0));
  EXPECT_DOUBLE_EQ(d.irradiance.r, 100.0);  // 68 300 lx of white = 100 W/m²
  EXPECT_EQ(d.direction, glm::dvec3(0, -1, 0));
}

TEST(KhrLights, BadValuesNameTheField) {
  const glm::dvec3 c(1.0), o(0.0), dn(0, 0, -1);
  EXPECT_EQ(test::thrown_field([&] { khr::spot_from_gltf(c, 1.0, {}, 0.7, 0.5, o, dn); }),
            "KHR_lights_punctual.spot.innerConeAngle");
  EXPECT_EQ(test::thrown_field([&] { khr::spot_from_gltf(c, 1.0, {}, -0.1, 0.5, o, dn); }),
            "KHR_lights_punctual.spot.innerConeAngle");
  EXPECT_EQ(test::thrown_field([&] { khr::spot_from_gltf(c, 1.0, {}, 0.0, 2.0, o, dn); }),
            "KHR_lights_punctual.spot.outerConeAngle");
  EXPECT_EQ(test::thrown_field([&] { khr::spot_from_gltf(c, 1.0, {}, 0.0, 0.0, o, dn); }),
            "KHR_lights_punctual.spot.outerConeAngle");
  EXPECT_EQ(test::thrown_field([&] { khr::spot_from_gltf(c, -1.0, {}, 0.1, 0.5, o, dn); }), "KHR_lights_punctual.intensity");
  EXPECT_EQ(test::thrown_field([&] { khr::spot_from_gltf(glm::dvec3(1, std::nan(""), 1), 1.0, {}, 0.1, 0.5, o, dn); }),
            "KHR_lights_punctual.color");
  EXPECT_EQ(test::thrown_field([&] { khr::spot_from_gltf(c, 1.0, 0.0, 0.1, 0.5, o, dn); }), "KHR_lights_punctual.range");
  EXPECT_EQ(test::thrown_field([&] { khr::spot_from_gltf(c, 1.0, {}, 0.1, 0.5, o, glm::dvec3(0)); }),
            "KHR_lights_punctual.direction.length");
  EXPECT_EQ(test::thrown_field([&] { khr::point_from_gltf(c, 1.0, {}, glm::dvec3(kInf, 0, 0)); }),
            "KHR_lights_punctual.position");
  EXPECT_EQ(test::thrown_field([&] { khr::directional_from_gltf(c, kInf, dn); }), "KHR_lights_punctual.intensity");
  // θ_i = θ_o (the specification asks inner < outer): accepted as the hard-edged cone.
  EXPECT_EQ(khr::spot_from_gltf(c, 1.0, {}, 0.5, 0.5, o, dn).cos_inner, std::cos(0.5));
}

}  // namespace
}  // namespace media
