// SPDX-License-Identifier: Apache-2.0
// Inputs at the edges of their domains: overflow-free normalisation, results that would not be
// finite refused naming the input, the unit-free clamp of the ray–light distance, media without
// phase terms, attenuations that validate, and the spot falloff conventions of other renderers.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "media/attenuation.h"
#include "media/inscatter.h"
#include "media/tables/point_light_table.h"
#include "media/medium.h"
#include "media/tables/medium_lut.h"
#include "media/quadrature.h"
#include "media/spot.h"
#include "test_util.h"

namespace media {
namespace {

using test::rel_err;

template <class F>
std::string error_field(F&& f) {
  return test::thrown_field(f);
}

MediumLut small_lut(const Medium& m, bool spot_layers = true) {
  LutOptions o;
  o.nx = 256;
  o.nz = 64;
  o.spot_layers = spot_layers;
  o.threads = 1;
  return MediumLut::build(m, o);
}

TEST(InputDomain, VectorsOfAnyLengthNormalise) {
  // |v| = 1e160 overflows v·v (1e320): the plain normalisation gives 0 (and NaN for 1e-160's
  // underflow); the scaled one is exact to rounding (≤ 2 ulp per component).
  for (double s : {1e160, 1e-160, 1e300, 1e-300, 1.0}) {
    const glm::dvec3 v = s * glm::dvec3(3.0, -4.0, 12.0);
    const glm::dvec3 u = kernels::media_normalize(v);
    EXPECT_LT(rel_err(kernels::media_length(v), 13.0 * s), 4e-16) << s;
    EXPECT_LT(std::abs(u.x - 3.0 / 13.0), 1e-15) << s;
    EXPECT_LT(std::abs(u.y + 4.0 / 13.0), 1e-15) << s;
    EXPECT_LT(std::abs(u.z - 12.0 / 13.0), 1e-15) << s;
  }
  const glm::vec3 f = kernels::media_normalize(glm::vec3(1e30f, 0.0f, 1e30f));
  EXPECT_NEAR(f.x, 0.70710678f, 1e-6f);
  EXPECT_EQ(kernels::media_length(glm::dvec3(0.0)), 0.0);
  // A C++ entry point given such a direction refuses it instead of integrating along garbage.
  const Medium m({{PhaseFunction::isotropic(), Rgb(0.1)}}, Rgb(0.0));
  EXPECT_EQ(error_field([&] { compute_point_inscatter_reference(m, PointLight{}, {0, 0, -5}, {0, 0, 1e160}, 0, 10); }),
            "dir.length");
}

TEST(InputDomain, TabulatedPhaseOfAnyScaleNormalises) {
  // Constant values integrate to 4π·v: whatever v, the normalised phase is 1/(4π) exactly
  // (rounding only: ≤ 1e-15).  Values near 1e308 used to overflow the mass to ∞ (p = 0);
  // subnormal ones lose their digits.
  for (double v : {1e308, 1.7e308, 1e-310, 5e-324, 1.0}) {
    const TabulatedPhase t({-1.0, 0.0, 1.0}, {v, v, v});
    for (double mu : {-1.0, 0.3, 1.0}) EXPECT_LT(rel_err(t.evaluate(mu), MEDIA_INV_4PI), 1e-15) << v;
    EXPECT_NEAR(t.mean_cosine(), 0.0, 1e-16) << v;
  }
}

TEST(InputDomain, ResultsThatWouldNotBeFiniteAreRefusedNamingTheInput) {
  const Medium m({{PhaseFunction::henyey_greenstein(0.5), Rgb(0.1)}}, Rgb(0.01));
  const MediumLut lut = small_lut(m);
  PointLight pl;
  pl.position = {0.0, 1e-3, 5.0};  // the ray passes 1e-3 from the light: L/I ≈ σ_s p π/h ≈ 30
  pl.intensity = Rgb(1e308);
  const glm::dvec3 o(0.0), v(0.0, 0.0, 1.0);
  EXPECT_EQ(error_field([&] { inscatter_point(lut, pl, o, v, 0, 10); }), "light.intensity");
  EXPECT_EQ(error_field([&] { compute_point_inscatter_reference(m, pl, o, v, 0, 10); }), "light.intensity");
  SpotLight s;
  s.position = pl.position;
  s.axis = {0.0, -1.0, 0.0};
  s.cos_outer = 1e-4;  // a half-space: the fixed falloff's cos φ ≈ 1 near the light too
  s.intensity = Rgb(1e308);
  for (SpotFalloff f : {SpotFalloff::none, SpotFalloff::fixed, SpotFalloff::custom}) {
    s.falloff = f;
    EXPECT_EQ(error_field([&] { inscatter_spot(lut, s, o, v, 0, 10); }), f == SpotFalloff::none ? "light.intensity" : "spot.intensity");
  }
  // min_distance = 1e300 squares past the double range: the distances are formed scaled, and the
  // result (a ray passing 1e300 from the light: L/I ~ σ_s/h ≈ 1e-301) is finite and tiny.
  pl.intensity = Rgb(1.0);
  pl.min_distance = 1e300;
  for (const Rgb& c : {inscatter_point(lut, pl, o, v, 0, 10), compute_point_inscatter_reference(m, pl, o, v, 0, 10)}) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(std::isfinite(c[k]));
      EXPECT_LE(c[k], 1e-290);
    }
  }
}

// L/I of a point light over [t_a, t_b] with the TRUE distance h (no clamp), independently of the
// library's integrals: δ = h tan ξ, dt/r² = dξ/h, μ = −sin ξ, path t + r = t0 + h (tan ξ + sec ξ),
// by adaptive Gauss–Kronrod in ξ with breakpoints at the closest approach.
double unclamped_point(const Medium& m, int c, double h, double t0, double t_a, double t_b) {
  const double st = m.sigma_t()[c];
  auto f = [&](double xi) {
    const double y = (std::sin(xi) + 1.0) / std::cos(xi);
    return m.sigma_s_phase(-std::sin(xi))[c] * std::exp(-st * (t0 + h * y));
  };
  const double xa = std::atan((t_a - t0) / h), xb = std::atan((t_b - t0) / h);
  double sum = 0.0;
  const double cuts[] = {xa, -1e-3, 0.0, 1e-3, xb};
  for (int i = 0; i + 1 < 5; ++i) sum += quad::gauss_kronrod(f, cuts[i], cuts[i + 1], 1e-13, 1e-300, 4000).value;
  return sum / h;
}

TEST(InputDomain, DefaultDistanceClampIsUnitFree) {
  // A scene modelled in kilometres: fog of visibility 250 m (σ_t = 3.912/0.25 km⁻¹), a light 1 km
  // ahead, the ray passing it at h = 3e-5 km (3 cm).  The old default clamp (1e-3 world units =
  // 1 m) made this 33x too dark; the default now is 1e-6 |P − o| = 1e-6 km < h, so the result is
  // the unclamped integral.
  const double st = 3.912 / 0.25;
  const Medium fog({{PhaseFunction::henyey_greenstein(0.8), Rgb(0.95 * st)}}, Rgb(0.05 * st));
  PointLight pl;
  pl.position = {3e-5, 0.0, 1.0};
  const double want = unclamped_point(fog, 1, 3e-5, 1.0, 0.0, 2.0);
  // Reference against reference: both adaptive to ≤ 1e-12 relative; 1e-9 leaves room for the
  // different substitutions' rounding.
  const Rgb ref = compute_point_inscatter_reference(fog, pl, {0, 0, 0}, {0, 0, 1}, 0.0, 2.0);
  EXPECT_LT(rel_err(ref.g, want), 1e-9) << ref.g << " vs " << want;
  // The table path shares the clamp (kernels::point_segment_geometry).  Its error at 256×64:
  // bilinear O(Δ²), the default 2048×512 table's bound 1e-4 (media/tables/medium_lut.h) times
  // (2048/256)² = 64 → 6.4e-3; 1e-2 allows for it (the old clamp was off by 97 %).
  const Rgb lut = inscatter_point(small_lut(fog, false), pl, {0, 0, 0}, {0, 0, 1}, 0.0, 2.0);
  EXPECT_LT(rel_err(lut.g, want), 1e-2) << lut.g << " vs " << want;
  // A ray starting at the light, through it, needs an absolute floor: refused without one.
  EXPECT_EQ(error_field([&] { compute_point_inscatter_reference(fog, pl, pl.position, {0, 0, 1}, 0.0, 1.0); }),
            "light.min_distance");
  pl.min_distance = 1e-4;
  EXPECT_TRUE(std::isfinite(compute_point_inscatter_reference(fog, pl, pl.position, {0, 0, 1}, 0.0, 1.0).g));
}

TEST(InputDomain, MediaWithoutPhaseTermsHaveNoInscatter) {
  // A vacuum and a pure absorber (no terms; the JSON schema allows them): the tables build (no
  // channels; the GPU packing keeps one zero RGBA layer per table layer), every in-scatter is 0,
  // and the transmittance is e^{−σ_a d}.
  for (const Medium& m : {Medium({}, Rgb(0.0)), Medium({}, Rgb(0.2, 0.1, 0.05))}) {
    const MediumLut lut = small_lut(m);
    EXPECT_EQ(lut.channels(), 0);
    EXPECT_EQ(lut.rgba_array_layers(), 3);
    const std::vector<float> packed = lut.pack_rgba();
    EXPECT_EQ(packed.size(), std::size_t(3 * 64 * 256 * 4));
    for (float x : packed) ASSERT_EQ(x, 0.0f);
    const glm::dvec3 o(0.0), v(0.0, 0.0, 1.0);
    PointLight pl;
    pl.position = {0.1, 0.0, 3.0};
    EXPECT_EQ(inscatter_point(lut, pl, o, v, 0.0, 10.0), Rgb(0.0));
    EXPECT_EQ(compute_point_inscatter_reference(m, pl, o, v, 0.0, 10.0), Rgb(0.0));
    SpotLight s;
    s.position = pl.position;
    s.axis = {0.0, 0.0, -1.0};
    for (SpotFalloff f : {SpotFalloff::none, SpotFalloff::fixed, SpotFalloff::custom}) {
      s.falloff = f;
      EXPECT_EQ(inscatter_spot(lut, s, o, v, 0.0, 10.0), Rgb(0.0));
      EXPECT_EQ(compute_spot_inscatter_reference(m, s, o, v, 0.0, 10.0), Rgb(0.0));
    }
    PointLightTableOptions to;
    to.xi_samples = 16;
    to.h_samples = 16;
    const PointLightTable table(m, Attenuation::inverse_polynomial(1.0, 0.5, 0.1, 0.0), 20.0, to);
    EXPECT_EQ(table.lookup_segment(Rgb(1.0), 0.1, 3.0, 0.0, 10.0), Rgb(0.0));
    EXPECT_EQ(inscatter_directional(m, 0.5, 10.0), Rgb(0.0));
    const Rgb t = transmittance(m, 2.0);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(t[c], std::exp(-2.0 * m.absorption()[c]));
  }
}

TEST(InputDomain, AttenuationsThatValidateBuildTables) {
  // validate() is the one check: what it accepts builds a PointLightTable for every range, with
  // the h clamp a renderer derives (min(min_distance, 1e-3 min(range, cut-off))).  B = 1e300 used
  // to pass it and then fail in the table as "light_table.h_min" (B² overflowed the cut-off radius
  // to 0); it is refused as attenuation.B now.
  EXPECT_EQ(error_field([] { Attenuation::polynomial(0.0, 1e300, 0.0); }), "attenuation.B");
  EXPECT_EQ(error_field([] { Attenuation::inverse_polynomial(1e300, 0.0, 0.0, 0.0); }), "attenuation.A");
  const Medium m({{PhaseFunction::henyey_greenstein(0.3), Rgb(0.05)}}, Rgb(0.01));
  PointLightTableOptions to;
  to.xi_samples = 16;
  to.h_samples = 16;
  for (const Attenuation& a :
       {Attenuation::polynomial(0.0, 1e30, 0.0), Attenuation::polynomial(0.5, 1e-300, 0.0),
        Attenuation::polynomial(0.0, 0.0, 1e30), Attenuation::polynomial(0.999999, 1.0, 1.0),
        Attenuation::inverse_polynomial(1e-300, 0.0, 1e-300, 0.0), Attenuation::inverse_polynomial(1e30, 1e30, 1e30, 1e30),
        Attenuation::inverse_polynomial(0.0, 0.0, 1.0, 0.9)}) {
    for (double range : {1e-3, 1.0, 1e3}) {
      to.h_min = std::min(1e-3, 1e-3 * std::min(range, a.cutoff_radius()));
      SCOPED_TRACE(std::string(to_string(a.kind)) + " B=" + format_value(a.B) + " range=" + format_value(range));
      const PointLightTable t(m, a, range, to);
      const Rgb l = t.lookup_segment(Rgb(1.0), 0.3 * t.range(), 0.0, 0.0, 2.0 * t.range());
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(l[c]) && l[c] >= 0.0);
    }
  }
}

TEST(InputDomain, SpotFalloffsAndTheCosineSpotOfCycles) {
  // Blender Cycles 3.4's spot lamp emits I cos φ inside the cone (φ from the axis); polyvol's
  // falloffs give I (none) and I (cos φ − cos θ_o)/(1 − cos θ_o) (fixed), so
  //   L_cycles = cos θ_o L_none + (1 − cos θ_o) L_fixed.
  // Checked against an independent reference: adaptive Gauss–Kronrod in t of
  // I cos φ σ_s p(μ) e^{−σ_t (t + r)}/r² over the part of the ray inside the cone (found by
  // bisection of cos φ(t) = cos θ_o around the light's closest approach, which lies inside).
  const Medium m({{PhaseFunction::henyey_greenstein(0.6), Rgb(0.08)}}, Rgb(0.02));
  SpotLight s;
  s.position = {0.3, 2.0, 4.0};
  s.axis = glm::normalize(glm::dvec3(-0.1, -1.0, 0.2));
  s.cos_outer = 0.8;
  const glm::dvec3 o(0.0), v(0.0, 0.0, 1.0);
  const double t_b = 20.0;
  auto cos_phi = [&](double t) { return glm::dot(glm::normalize(o + t * v - s.position), s.axis); };
  auto edge = [&](double in, double out) {  // bisection to double precision
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (in + out);
      (cos_phi(mid) >= s.cos_outer ? in : out) = mid;
    }
    return in;
  };
  const double t_in = 4.0;  // inside the cone (the axis points down through z ≈ 4)
  ASSERT_GT(cos_phi(t_in), s.cos_outer);
  const double c0 = cos_phi(0.0) >= s.cos_outer ? 0.0 : edge(t_in, 0.0);
  const double c1 = cos_phi(t_b) >= s.cos_outer ? t_b : edge(t_in, t_b);
  ASSERT_TRUE(c0 < 3.5 && c1 > 4.5) << c0 << " " << c1;  // the breakpoints below lie inside
  const Rgb st = m.sigma_t();
  auto f = [&](double t) {
    const glm::dvec3 d = o + t * v - s.position;
    const double r2 = glm::dot(d, d), r = std::sqrt(r2);
    return cos_phi(t) * m.sigma_s_phase(-glm::dot(d, v) / r)[1] * std::exp(-st[1] * (t + r)) / r2;
  };
  double want = 0.0;
  const double cuts[] = {c0, 3.5, 4.0, 4.5, c1};  // around the closest approach (t ≈ 4)
  for (int i = 0; i + 1 < 5; ++i) want += quad::gauss_kronrod(f, cuts[i], cuts[i + 1], 1e-13, 1e-300, 4000).value;
  s.falloff = SpotFalloff::none;
  const double none = compute_spot_inscatter_reference(m, s, o, v, 0.0, t_b).g;
  s.falloff = SpotFalloff::fixed;
  const double fixed = compute_spot_inscatter_reference(m, s, o, v, 0.0, t_b).g;
  // Both references converge to 1e-12 relative; the cone ends found to 1e-15: 1e-9 is ample.
  EXPECT_LT(rel_err(s.cos_outer * none + (1.0 - s.cos_outer) * fixed, want), 1e-9);
}

}  // namespace
}  // namespace media
