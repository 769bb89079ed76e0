// SPDX-License-Identifier: Apache-2.0
// Spotlights: the four falloff modes against adaptive quadrature in double.
#include <gtest/gtest.h>

#include <glm/trigonometric.hpp>

#include "media/spot.h"
#include "test_tables.h"
#include "test_util.h"

namespace media {
namespace {

using test::rel_err;

struct SpotCase {
  SpotLight spot;
  glm::dvec3 dir;
  double t_b;
};

// Random spotlights lit by an eye at the origin: light in [−L, L]³, axis random, half-angle
// 5°…80°, the eye ray aimed at a random point inside the cone (so most rays cross it), t_b up to
// 3L.  σ_t·L log-uniform in [1e-3, 3] (fog to thick fog over the light's reach).
std::vector<SpotCase> cases(int n, std::uint64_t seed, double sigma_t, double fixed_L = 0.0) {
  auto g = test::rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto unit = [&]() {
    glm::dvec3 v(0.0);
    while (glm::length(v) < 0.1 || glm::length(v) > 1.0) v = glm::dvec3(2 * u(g) - 1, 2 * u(g) - 1, 2 * u(g) - 1);
    return glm::normalize(v);
  };
  std::vector<SpotCase> out;
  for (int i = 0; i < n; ++i) {
    const double L0 = std::pow(10.0, -3.0 + std::log10(3000.0) * u(g)) / sigma_t;
    const double L = fixed_L > 0.0 ? fixed_L : L0;
    SpotCase c;
    c.spot.position = L * glm::dvec3(2 * u(g) - 1, 2 * u(g) - 1, 2 * u(g) - 1);
    c.spot.axis = unit();
    const double half = (5.0 + 75.0 * u(g)) * MEDIA_PI / 180.0;
    c.spot.cos_outer = std::cos(half);
    // Rays closer to the light than min_distance are regularised (treated as passing at
    // min_distance) while the cone clip uses the true geometry, which puts a kink into the
    // custom-falloff integrand; keep that zone negligible here (it has its own test below).
    c.spot.min_distance = 1e-6 * L;
    c.spot.intensity = Rgb(1.0, 0.7, 0.4);
    // A target inside the cone at distance up to 2L from the light.
    glm::dvec3 t_dir = glm::normalize(c.spot.axis + std::tan(half) * 0.9 * u(g) * glm::normalize(glm::cross(c.spot.axis, unit())));
    const glm::dvec3 target = c.spot.position + 2.0 * L * u(g) * t_dir;
    c.dir = glm::length(target) > 0.0 ? glm::normalize(target) : unit();
    c.t_b = 3.0 * L * u(g);
    out.push_back(c);
  }
  return out;
}

// The spotlight medium is tests/test_tables.h's spot-hg072-rayleigh: HG 0.72 + Rayleigh with
// absorption, its default-size 3-layer table baked once per ctest run (the test_tables fixture).
// The fixed falloff reads all three layers, no falloff layer 0 (the point layer, the same texels
// a 1-layer table holds), and the custom falloff only the table's peak width (a tiny one).
const Medium& medium() { return test::table_spec("spot-hg072-rayleigh").medium; }

const MediumLut& table_for(SpotFalloff mode) {
  if (mode == SpotFalloff::fixed || mode == SpotFalloff::none) {
    const MediumLut& lut = test::table("spot-hg072-rayleigh");
    EXPECT_EQ(lut.nx(), LutOptions{}.nx);
    EXPECT_EQ(lut.layers(), 3);
    return lut;
  }
  static const MediumLut tiny = MediumLut::build(medium(), LutOptions{16, 16, LutPrecision::f32, false, 0, {}});
  return tiny;
}

double worst_error(SpotFalloff mode, double power, int nodes, int n, std::uint64_t seed) {
  double worst = 0.0;
  int lit = 0;
  for (SpotCase c : cases(n, seed, medium().sigma_t().g)) {
    c.spot.falloff = mode;
    c.spot.power = power;
    c.spot.nodes = nodes;
    const Rgb got = inscatter_spot(table_for(mode), c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
    const Rgb want = compute_spot_inscatter_reference(medium(), c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_TRUE(std::isfinite(got[ch]));
      if (want[ch] > 0.0) {
        worst = std::max(worst, rel_err(got[ch], want[ch]));
        ++lit;
      } else {
        EXPECT_EQ(got[ch], 0.0);
      }
    }
  }
  EXPECT_GT(lit, n);  // most rays cross the cone
  return worst;
}

TEST(Spot, FixedFalloffWithinBoundAndAgreesWithCustomN1) {
  const double e = worst_error(SpotFalloff::fixed, 1.0, 17, 1500, 1);
  std::printf("spot fixed falloff: worst relative error %.3g\n", e);
  EXPECT_LE(e, 1e-4);
  // Fixed (three table layers) and custom with N = 1 (Gauss–Legendre in z, 64 nodes) are two
  // evaluations of the same integral: they agree within fixed's bound.
  for (SpotCase c : cases(300, 5, medium().sigma_t().g)) {
    c.spot.falloff = SpotFalloff::fixed;
    const Rgb a = inscatter_spot(table_for(SpotFalloff::fixed), c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
    c.spot.falloff = SpotFalloff::custom;
    c.spot.power = 1.0;
    c.spot.nodes = 64;
    const Rgb b = inscatter_spot(table_for(SpotFalloff::fixed), c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
    for (int ch = 0; ch < 3; ++ch) {
      if (b[ch] > 0.0) {
        EXPECT_LT(rel_err(a[ch], b[ch]), 1.1e-4);  // fixed ≤ 1e-4 of truth; custom (64 nodes) ≤ 1e-10
      }
    }
  }
}

TEST(Spot, NoFalloffWithinBound) {
  const double e = worst_error(SpotFalloff::none, 0.0, 17, 1000, 2);
  std::printf("spot without falloff: worst relative error %.3g\n", e);
  EXPECT_LE(e, 1e-4);
}

// Custom falloff, N = 0…8 and non-integer N, on this (deliberately harsh) test set — rays
// passing within 1e-3…1 L of the light, so clipped segments can subtend nearly π in ξ (up to 6.5
// in z = asinh((t − t0)/h)), contain the forward phase peak and a narrow f^N lobe.
// Bar: the required 1e-6 at the default 17 nodes (measured ≤ 3.3e-7, N = 2.5 the worst).
// Gauss–Legendre's error for an integrand analytic inside the Bernstein ellipse E_ρ falls like
// ρ^{−2n}: the convergence check asserts that going from 9 to 17 nodes gains ≥ 100× for every N
// (ρ ≥ 1.4 gives ρ^{−16} < 5e-3), which a rule with an algebraic error (a kink, a missed
// singularity) would not.
TEST(Spot, CustomFalloffWithinBound) {
  double worst = 0.0;
  for (double n : {0.0, 1.0, 2.0, 2.5, 4.0, 8.0}) {
    const std::uint64_t seed = 10 + std::uint64_t(n * 2);
    const double e9 = worst_error(SpotFalloff::custom, n, 9, 300, seed);
    const double e13 = worst_error(SpotFalloff::custom, n, 13, 300, seed);
    const double e17 = worst_error(SpotFalloff::custom, n, 17, 300, seed);
    std::printf("spot custom falloff N = %g: worst relative error %.3g (9 nodes), %.3g (13), %.3g (17)\n", n, e9,
                e13, e17);
    EXPECT_LT(e17, 0.01 * e9) << n;
    worst = std::max(worst, e17);
  }
  EXPECT_LE(worst, 1e-6);
}

// A ray to infinity (t_b = ∞) through a wide cone in a thin medium: the interval is cut where the
// extinction or sech z has decayed, with panels of ≤ 8 in z; still within the bound.
TEST(Spot, CustomFalloffInfiniteRay) {
  const Medium m({{PhaseFunction::henyey_greenstein(-0.37), Rgb(1e-4, 2e-4, 3e-4)}}, Rgb(0.0));
  const MediumLut tiny = MediumLut::build(m, LutOptions{16, 16, LutPrecision::f32, false, 0, {}});
  SpotLight s;
  s.position = glm::dvec3(0.3, -0.2, 5.0);
  s.axis = glm::normalize(glm::dvec3(0.1, 0.05, 1.0));
  s.cos_outer = std::cos(1.2);
  s.falloff = SpotFalloff::custom;
  s.min_distance = 1e-6;
  for (double n : {0.0, 3.0}) {
    s.power = n;
    const glm::dvec3 dir = glm::normalize(glm::dvec3(0.02, 0.01, 1.0));
    const Rgb got = inscatter_spot(tiny, s, glm::dvec3(0.0), dir, 0.0, HUGE_VAL);
    const Rgb want = compute_spot_inscatter_reference(m, s, glm::dvec3(0.0), dir, 0.0, 1e9);
    for (int c = 0; c < 3; ++c) EXPECT_LT(rel_err(got[c], want[c]), 1e-6) << n << " " << c;
  }
}

// Attenuation models other than inverse-square, and a finite range (media/spot.h): fixed and custom
// by the custom rule with A(r) r² at its nodes, the segment clipped to the range and split at the
// inverse polynomial's clamp radius; none through a PointLightTable (its lookups at the clipped
// ends) — all against the reference, which integrates A(r) in t directly.  Lights of reach L = 10
// in the fog medium (σ_t L ≈ 0.1 … 0.3), the coefficients on the scale of L.
TEST(Spot, AttenuationModels) {
  const double L = 10.0;
  struct Model {
    const char* name;
    Attenuation att;
    double range;
  };
  const Model models[] = {{"none, range 2L", Attenuation::none(), 2.0 * L},
                          {"inverse_square, range 1.5L", Attenuation::inverse_square(), 1.5 * L},
                          {"polynomial (cut-off 1.2L)", Attenuation::polynomial(0.05, 0.3 / L, 0.5 / (L * L)), HUGE_VAL},
                          {"inverse_polynomial (kink 0.6L)", Attenuation::inverse_polynomial(0.2, 0.5 / L, 1.0 / (L * L), 0.05),
                           2.0 * L}};
  for (const Model& md : models) {
    const PointLightTable table(medium(), md.att, md.range);
    for (int mode = 0; mode < 4; ++mode) {
      const SpotFalloff f = mode == 0 ? SpotFalloff::none : (mode == 1 ? SpotFalloff::fixed : SpotFalloff::custom);
      const double power = mode == 3 ? 2.5 : 1.0;
      double worst[2] = {0.0, 0.0};
      int lit = 0;
      for (int ni = 0; ni < 2; ++ni) {
        for (SpotCase c : cases(300, 70 + std::uint64_t(mode), medium().sigma_t().g, L)) {
          c.spot.falloff = f;
          c.spot.power = power;
          c.spot.nodes = ni == 0 ? 17 : 33;
          c.spot.attenuation = md.att;
          c.spot.range = table.range();
          c.spot.min_distance = 1e-3;  // the table's h clamp is 1e-3 R: keep rays beyond both
          const Rgb got = inscatter_spot(table, c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
          const Rgb want = compute_spot_inscatter_reference(medium(), c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
          for (int ch = 0; ch < 3; ++ch) {
            ASSERT_TRUE(std::isfinite(got[ch]));
            if (want[ch] > 1e-300) {
              worst[ni] = std::max(worst[ni], rel_err(got[ch], want[ch]));
              lit += ni == 0;
            } else {
              EXPECT_LE(got[ch], 1e-300);
            }
          }
        }
      }
      const char* fname = mode == 0 ? "none" : (mode == 1 ? "fixed" : (mode == 2 ? "custom N=1" : "custom N=2.5"));
      std::printf("spot %-32s %-12s worst relative error %.3g (17 nodes), %.3g (33 nodes); %d lit channel values\n",
                  md.name, fname, worst[0], worst[1], lit);
      EXPECT_GT(lit, 150) << md.name << " " << fname;
      // none: the table's two-lookup bound ε_e κ (measured ≤ 1.2e-5); the rule: the custom
      // falloff's 1e-6 at 17 nodes (measured ≤ 7.6e-7), and 33 nodes converge geometrically.
      EXPECT_LE(worst[0], mode == 0 ? 1e-4 : 1e-6) << md.name << " " << fname;
      if (mode > 0) {
        EXPECT_LE(worst[1], 1e-8) << md.name << " " << fname;
      }
    }
  }
}

// The range pieces of the attenuated custom rule: clipped to the range, split at the kink.
TEST(Spot, RangePieces) {
  double d[4];
  // h = 3, range 5 (X = 4), kink 4 (K = √7).
  EXPECT_EQ(kernels::spot_range_pieces(3.0, 5.0, 4.0, -10.0, 10.0, false, d[0], d[1], d[2], d[3]), 3);
  EXPECT_DOUBLE_EQ(d[0], -4.0);
  EXPECT_DOUBLE_EQ(d[1], -std::sqrt(7.0));
  EXPECT_DOUBLE_EQ(d[2], std::sqrt(7.0));
  EXPECT_DOUBLE_EQ(d[3], 4.0);
  EXPECT_EQ(kernels::spot_range_pieces(3.0, 5.0, 4.0, 0.0, HUGE_VAL, true, d[0], d[1], d[2], d[3]), 2);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
  EXPECT_DOUBLE_EQ(d[1], std::sqrt(7.0));
  EXPECT_DOUBLE_EQ(d[2], 4.0);
  EXPECT_EQ(kernels::spot_range_pieces(3.0, 5.0, 0.0, 1.0, 2.0, false, d[0], d[1], d[2], d[3]), 1);
  EXPECT_DOUBLE_EQ(d[0], 1.0);
  EXPECT_DOUBLE_EQ(d[1], 2.0);
  EXPECT_EQ(kernels::spot_range_pieces(6.0, 5.0, 0.0, 1.0, 2.0, false, d[0], d[1], d[2], d[3]), 0);
  EXPECT_EQ(kernels::spot_range_pieces(3.0, 5.0, 0.0, 4.5, 9.0, false, d[0], d[1], d[2], d[3]), 0);
  EXPECT_EQ(kernels::spot_range_pieces(3.0, HUGE_VAL, 4.0, -1.0, 1.0, false, d[0], d[1], d[2], d[3]), 1);
}

TEST(Spot, FalloffKernel) {
  // f = ((cos φ − cos θ_o)/(1 − cos θ_o))^N inside, 0 outside; N = 0 is a hard edge.
  EXPECT_EQ(kernels::spot_falloff(0.5, 0.6, 2.0), 0.0);
  EXPECT_EQ(kernels::spot_falloff(0.5, 0.6, 0.0), 0.0);
  EXPECT_EQ(kernels::spot_falloff(0.6, 0.6, 0.0), 1.0);
  EXPECT_EQ(kernels::spot_falloff_inside(0.5999999, 0.6, 0.0), 1.0);  // rounding at a clipped end
  EXPECT_NEAR(kernels::spot_falloff(0.8, 0.6, 1.0), 0.5, 1e-15);
  EXPECT_NEAR(kernels::spot_falloff(0.8, 0.6, 2.5), std::pow(0.5, 2.5), 1e-15);
  EXPECT_EQ(kernels::spot_falloff(1.0, 0.6, 8.0), 1.0);
  EXPECT_NEAR(kernels::spot_falloff<float>(0.8f, 0.6f, 2.5f), std::pow(0.5, 2.5), 1e-6);
}

// ---- The smooth falloff of KHR_lights_punctual ---------------------------------------------------
// f = clamp((cos φ − cos θ_o)/(cos θ_i − cos θ_o), 0, 1)² (the specification's lightAngleScale =
// 1/(cos θ_i − cos θ_o), lightAngleOffset = −cos θ_o · lightAngleScale, the saturated value squared).
TEST(Spot, SmoothFalloffKernel) {
  const double co = 0.6, ci = 0.8;
  const double scale = 1.0 / (ci - co), offset = -co * scale;  // the specification's form
  for (double cd : {0.0, 0.55, 0.6, 0.61, 0.65, 0.7, 0.75, 0.79, 0.8, 0.85, 1.0}) {
    const double want = cd < co ? 0.0 : std::pow(std::clamp(cd * scale + offset, 0.0, 1.0), 2.0);
    EXPECT_NEAR(kernels::spot_falloff_smooth(cd, co, ci), want, 4e-16) << cd;  // a few roundings of O(1) terms
  }
  // θ_i = θ_o: a hard edge (1 inside, 0 outside); θ_i = 0: the ramp over the whole cone.
  EXPECT_EQ(kernels::spot_falloff_smooth(0.6, co, co), 1.0);
  EXPECT_EQ(kernels::spot_falloff_smooth(0.5999, co, co), 0.0);
  EXPECT_EQ(kernels::spot_falloff_smooth(0.8, co, 1.0), kernels::spot_falloff(0.8, co, 2.0));
  EXPECT_NEAR(kernels::spot_falloff_smooth<float>(0.7f, 0.6f, 0.8f), 0.25, 3e-7);  // fp32: the ramp's ε/(0.2)
}

// Random smooth spotlights (the cases above, inner half-angle uniform in (0, θ_o)): against the
// reference, which integrates f(φ) from the geometry by adaptive Gauss–Kronrod in t (no inner-cone
// clip: the kink is left to the adaptive bisection).  The result is the sum of up to three positive
// pieces, so its relative error is at most the worst piece's: the full-power piece is the
// falloff-free path (NoFalloffWithinBound: ≤ 1e-4, the table's ε_e κ), the ramp pieces the custom
// rule (≤ 1e-6 at 17 nodes; the ramp is analytic in z on each piece).  The bar is therefore 1e-4;
// rays that miss the inner cone (pure ramp) must meet the custom rule's 1e-6.
TEST(Spot, SmoothFalloffWithinBound) {
  auto g = test::rng(91);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0, worst_ramp = 0.0;
  int lit = 0, ramp_only = 0, with_full = 0;
  for (SpotCase c : cases(600, 90, medium().sigma_t().g)) {
    c.spot.falloff = SpotFalloff::smooth;
    c.spot.cos_inner = std::cos(u(g) * std::acos(c.spot.cos_outer));
    const Rgb got = inscatter_spot(table_for(SpotFalloff::fixed), c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
    const Rgb want = compute_spot_inscatter_reference(medium(), c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
    double c0, c1, i0, i1;
    bool full = false;
    if (kernels::clip_segment_to_cone(glm::dvec3(0.0), c.dir, 0.0, c.t_b, c.spot.position, c.spot.axis,
                                      c.spot.cos_outer, c0, c1) && c1 > c0) {
      kernels::spot_smooth_split(glm::dvec3(0.0), c.dir, c0, c1, c.spot.position, c.spot.axis, c.spot.cos_outer,
                                 c.spot.cos_inner, kernels::cone_sin_from_cos(c.spot.cos_inner), i0, i1);
      full = i1 > i0;
    }
    for (int ch = 0; ch < 3; ++ch) {
      ASSERT_TRUE(std::isfinite(got[ch]));
      if (want[ch] > 0.0) {
        const double e = rel_err(got[ch], want[ch]);
        worst = std::max(worst, e);
        if (!full) worst_ramp = std::max(worst_ramp, e);
        ++lit;
        (full ? with_full : ramp_only) += ch == 0;
      } else {
        EXPECT_EQ(got[ch], 0.0);
      }
    }
  }
  std::printf("spot smooth falloff: worst relative error %.3g (%d rays through the inner cone), %.3g ramp only (%d rays)\n",
              worst, with_full, worst_ramp, ramp_only);
  EXPECT_GT(with_full, 100);
  EXPECT_GT(ramp_only, 50);
  EXPECT_LE(worst, 1e-4);
  EXPECT_LE(worst_ramp, 1e-6);
}

// The edge cases, each against the reference and its exact relations to the other falloffs.
TEST(Spot, SmoothFalloffEdgeCases) {
  const MediumLut& lut = table_for(SpotFalloff::fixed);
  SpotLight s;
  s.position = glm::dvec3(0.0, 0.0, 8.0);
  s.axis = glm::dvec3(0.0, 0.0, -1.0);
  s.cos_outer = std::cos(glm::radians(30.0));
  s.falloff = SpotFalloff::smooth;
  s.intensity = Rgb(2.0, 1.0, 0.5);
  const double th_i = glm::radians(15.0);
  // Eyes on the axis (inside the inner cone), at 22.5° from it (in the ramp), at 45° (outside);
  // rays along the axis, across the cone and grazing it, to t_b = 20 (beyond the light's depth).
  const glm::dvec3 eyes[3] = {{0.0, 0.0, 0.0}, {8.0 * std::tan(glm::radians(22.5)), 0.0, 0.0},
                              {8.0 * std::tan(glm::radians(45.0)), 0.0, 0.0}};
  const glm::dvec3 dirs[4] = {glm::normalize(glm::dvec3(0.0, 0.05, 1.0)), glm::normalize(glm::dvec3(1.0, 0.2, 0.1)),
                              glm::normalize(glm::dvec3(-1.0, 0.1, 0.6)), glm::normalize(glm::dvec3(0.1, 1.0, 0.3))};
  for (int e = 0; e < 3; ++e) {
    for (const glm::dvec3& d : dirs) {
      for (double ci : {std::cos(th_i), s.cos_outer, 1.0}) {
        SpotLight k = s;
        k.cos_inner = ci;
        const Rgb got = inscatter_spot(lut, k, eyes[e], d, 0.0, 20.0);
        const Rgb want = compute_spot_inscatter_reference(medium(), k, eyes[e], d, 0.0, 20.0);
        for (int ch = 0; ch < 3; ++ch) {
          if (want[ch] > 0.0) {
            EXPECT_LE(rel_err(got[ch], want[ch]), 1e-4) << e << " " << ci;  // SmoothFalloffWithinBound's bar
          } else {
            EXPECT_EQ(got[ch], 0.0);
          }
        }
        // θ_i = θ_o is the hard-edged cone: bit-identical to the falloff-free path.  θ_i = 0 is the
        // ramp over the whole cone: the custom falloff with N = 2, bit-identical too.
        SpotLight other = s;
        other.falloff = ci == s.cos_outer ? SpotFalloff::none : SpotFalloff::custom;
        other.power = 2.0;
        if (ci == s.cos_outer || ci == 1.0) {
          const Rgb same = inscatter_spot(lut, other, eyes[e], d, 0.0, 20.0);
          for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(got[ch], same[ch]) << e << " " << ci;
        }
      }
    }
  }
  // The eye inside the inner cone looking along the axis sees the full-power piece first.
  double c0, c1, i0, i1;
  s.cos_inner = std::cos(th_i);
  ASSERT_TRUE(kernels::clip_segment_to_cone(eyes[0], dirs[0], 0.0, 20.0, s.position, s.axis, s.cos_outer, c0, c1));
  kernels::spot_smooth_split(eyes[0], dirs[0], c0, c1, s.position, s.axis, s.cos_outer, s.cos_inner,
                             std::sin(th_i), i0, i1);
  EXPECT_EQ(c0, 0.0);
  EXPECT_EQ(i0, 0.0);
  EXPECT_GT(i1, 0.0);
  EXPECT_LT(i1, c1);
}

// With an attenuation (a PointLightTable): the full-power piece by the table's lookups, the ramps by
// the custom rule with A(r) r²; the bar is the table's (AttenuationModels: none ≤ 1e-4).
TEST(Spot, SmoothFalloffWithAttenuation) {
  const double L = 10.0;
  const Attenuation att = Attenuation::inverse_polynomial(0.2, 0.5 / L, 1.0 / (L * L), 0.05);
  const PointLightTable table(medium(), att, 2.0 * L);
  auto g = test::rng(95);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  int lit = 0;
  for (SpotCase c : cases(200, 96, medium().sigma_t().g, L)) {
    c.spot.falloff = SpotFalloff::smooth;
    c.spot.cos_inner = std::cos(u(g) * std::acos(c.spot.cos_outer));
    c.spot.attenuation = att;
    c.spot.range = table.range();
    c.spot.min_distance = 1e-3;
    const Rgb got = inscatter_spot(table, c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
    const Rgb want = compute_spot_inscatter_reference(medium(), c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
    // The MediumLut overload: the full-power piece by the custom rule with N = 0 (≤ 1e-6).
    const Rgb rule = inscatter_spot(table_for(SpotFalloff::fixed), c.spot, glm::dvec3(0.0), c.dir, 0.0, c.t_b);
    for (int ch = 0; ch < 3; ++ch) {
      if (want[ch] > 1e-300) {
        worst = std::max(worst, rel_err(got[ch], want[ch]));
        EXPECT_LE(rel_err(rule[ch], want[ch]), 1e-6);
        ++lit;
      }
    }
  }
  std::printf("spot smooth falloff, inverse polynomial, range 2L: worst relative error %.3g (%d lit)\n", worst, lit);
  EXPECT_GT(lit, 100);
  EXPECT_LE(worst, 1e-4);
}

TEST(Spot, RejectsBadParameters) {
  SpotLight s;
  s.cos_outer = 1.0;
  EXPECT_THROW(s.validate(), ValidationError);
  s.cos_outer = 0.5;
  s.axis = glm::dvec3(0, 0, 2);
  EXPECT_THROW(s.validate(), ValidationError);
  s.axis = glm::dvec3(0, 0, 1);
  s.power = -1.0;
  EXPECT_THROW(s.validate(), ValidationError);
  s.power = 2.0;
  s.nodes = 0;
  try {
    s.validate();
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "spot.nodes");
  }
  s.nodes = 17;
  s.cos_inner = 0.4;  // an inner cone wider than the outer
  try {
    s.validate();
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "spot.cos_inner");
  }
}

}  // namespace
}  // namespace media
