// SPDX-License-Identifier: Apache-2.0
// The medium-only point-light table: maps, sampler convention, edge limits, and the error model
// of the point-light in-scatter against adaptive quadrature in double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "media/kernels/point_tail.h"
#include "media/tables/medium_lut.h"
#include "media/presets.h"
#include "test_tables.h"
#include "test_util.h"

namespace media {
namespace {

using test::rel_err;

TEST(PointLut, MapsAreInverse) {
  const MediumLut lut = MediumLut::build(Medium({{PhaseFunction::henyey_greenstein(0.9), Rgb(0.1)},
                                                  {PhaseFunction::henyey_greenstein(-0.7), Rgb(0.1)}},
                                                 Rgb(0.0)),
                                          LutOptions{8, 8, LutPrecision::f32, false, 1, {}});
  EXPECT_LT(lut.peak_width(), 0.06);
  EXPECT_LT(lut.back_peak_width(), 0.2);
  for (double w : {1e-3, 0.026, 0.3, 1.0}) {
    for (double y : {0.0, 1e-6, 0.01, 0.5, 1.0, 3.0, 1e3, 1e7}) {
      const double x = kernels::point_lut_x_from_y(y, lut.peak_width(), lut.back_peak_width());
      EXPECT_GE(x, 0.0);
      EXPECT_LT(x, 1.0 + 1e-15);
      EXPECT_LT(std::abs(lut.y_from_x(x) - y), 1e-9 * (1.0 + y * y)) << y;
      for (double u : {0.0, 1e-6, 0.3, 10.0, 1e5}) {
        const double z = kernels::point_lut_z_from_uy(u, y, w);
        EXPECT_LT(std::abs(kernels::point_lut_u_from_zy(z, y, w) - u), 1e-9 * (1.0 + u));
      }
    }
  }
  for (double n : {8.0, 512.0}) {
    EXPECT_NEAR(kernels::lut_uv_from_unit(0.0, n), 0.5 / n, 1e-16);
    EXPECT_NEAR(kernels::lut_uv_from_unit(1.0, n), 1.0 - 0.5 / n, 1e-16);
    EXPECT_NEAR(kernels::lut_unit_from_uv(kernels::lut_uv_from_unit(0.37, n), n), 0.37, 1e-15);
  }
}

TEST(PointLut, SamplerUsesTexelCentresAndClampsToEdge) {
  const Medium m({{PhaseFunction::henyey_greenstein(0.3), Rgb(0.1)}}, Rgb(0.0));
  LutOptions o;
  o.nx = 8;
  o.nz = 8;
  o.spot_layers = false;
  const MediumLut lut = MediumLut::build(m, o);
  double v;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      lut.sample(0, (i + 0.5) / 8, (j + 0.5) / 8, &v);
      EXPECT_EQ(float(v), lut.texel(0, i, j, 0));
    }
  }
  lut.sample(0, 2.0 / 8, 0.5 / 8, &v);  // halfway between texels 1 and 2
  EXPECT_NEAR(v, 0.5 * (double(lut.texel(0, 1, 0, 0)) + lut.texel(0, 2, 0, 0)), 1e-15);
  lut.sample(0, -1.0, 2.0, &v);  // clamp to the corner texel
  EXPECT_EQ(float(v), lut.texel(0, 0, 7, 0));
}

TEST(PointLut, EdgeLimitsMatchQuadrature) {
  // The z = 1 (u → ∞) and x = 1 (y → ∞) texels hold closed-form limits; the tail computed by
  // quadrature just inside the edge must approach them (first-order corrections ~1/k and ~1/y
  // make 1e-3 the right bar at k, y = 1e4).
  const PhaseFunction p = PhaseFunction::henyey_greenstein(0.61);
  const double wp = 1.0;
  for (double y : {0.05, 0.7, 4.0}) {
    const double u = 1e4 / (wp + y);
    const double r = compute_point_tail(p, PhaseMode::physical, lut_layer_one, u, y) /
                     kernels::point_lut_envelope(u, y, wp);
    const double xi = 2.0 * std::atan(y) - 0.5 * MEDIA_PI;
    const double limit = p.evaluate(-std::sin(xi)) * (1.0 + y) * (wp + y) / (1.0 + y * y);
    EXPECT_LT(rel_err(r, limit), 1e-3) << y;
  }
  for (double k : {0.0, 0.5, 7.0}) {
    const double y = 1e4, u = k / (wp + y);
    const double r = compute_point_tail(p, PhaseMode::physical, lut_layer_one, u, y) /
                     kernels::point_lut_envelope(u, y, wp);
    const double limit = p.evaluate(-1.0) * (1.0 + k) * detail::psi(k);
    EXPECT_LT(rel_err(r, limit), 1e-3) << k;
  }
  // Closed form: isotropic, u = 0, from ξ = −π/2: T = ∫ dξ/(4π) over (−π/2, π/2) = 1/4.
  EXPECT_LT(rel_err(compute_point_tail(PhaseFunction::isotropic(), PhaseMode::physical, 0, 0.0, 0.0), 0.25), 1e-12);
  // ψ(0) = 1.
  EXPECT_LT(rel_err(detail::psi(0.0), 1.0), 1e-12);
}

TEST(PointLut, JointTailsMatchTheScalarRule) {
  // MediumLut::build's per-texel compute_point_tails (every layer and term from one shared
  // subdivision) against compute_point_tail per layer and term, at random (u, y) over the table's
  // range (u from 0 to 1e6, y from 0 to 1e3) for a two-term medium with a sharp forward lobe.
  // Both meet 1e-9 relative per breakpoint interval, so they differ by ≤ 2e-9 of the value; where
  // a sin/cos-weighted tail nearly cancels, the relative tolerance is unreachable and both stop on
  // the rounding floor, 50ε ∫|f| per interval over ≤ 5 intervals: |sin|, |cos| ≤ 1 make that
  // ∫|f| at most the unweighted (layer-0) tail of the same term, so ≤ 250ε ≈ 6e-14 of it each;
  // the bar is 2e-9 |value| + 1e-12 |layer-0 value|.
  const Medium m({{PhaseFunction::henyey_greenstein(0.9), Rgb(0.02)}, {PhaseFunction::rayleigh(), Rgb(0.01)}},
                 Rgb(0.001));
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double tails[6];
  for (int i = 0; i < 300; ++i) {
    const double u = i % 10 == 0 ? 0.0 : std::pow(10.0, -3.0 + 9.0 * unit(rng));
    const double y = i % 7 == 0 ? 0.0 : std::pow(10.0, -3.0 + 6.0 * unit(rng));
    compute_point_tails(m, 3, u, y, tails);
    for (int c = 0; c < 2; ++c) {
      const double one = compute_point_tail(m.terms()[std::size_t(c)].phase, m.mode(), lut_layer_one, u, y);
      for (int layer = 0; layer < 3; ++layer) {
        const double s = compute_point_tail(m.terms()[std::size_t(c)].phase, m.mode(), layer, u, y);
        const double j = tails[layer * 2 + c];
        EXPECT_LE(std::abs(j - s), 2e-9 * std::abs(s) + 1e-12 * std::abs(one))
            << "u " << u << " y " << y << " term " << c << " layer " << layer;
      }
    }
  }
  // One layer and one term: the scalar rule itself, bit for bit.
  const Medium single({{PhaseFunction::henyey_greenstein(0.5), Rgb(0.02)}}, Rgb(0.0));
  double t;
  compute_point_tails(single, 1, 3.0, 0.4, &t);
  EXPECT_EQ(t, compute_point_tail(single.terms()[0].phase, single.mode(), lut_layer_one, 3.0, 0.4));
  EXPECT_THROW(compute_point_tails(single, 2, 3.0, 0.4, &t), std::invalid_argument);
}

// T(u, y) of one phase term and layer by adaptive Gauss–Kronrod in q (the q form of
// kernels/point_light.h, a variable independent of the builder's ξ offsets): geometric intervals
// (ratio 16) from q = 1e-16 (1 + y) to Q = 1e12, and beyond Q the constant far tail
// p(−1) w(π/2) ∫_Q^∞ 2 e^{−uq}/(y + q)² dq ≤ 2 p(−1) e^{−uQ}/(y + Q), whose neglected change of p
// over Y > Q is O(1/Q²).
double tail_by_q(const PhaseFunction& p, int layer, double u, double y) {
  auto f = [&](double q) {
    const double Y = y + q, mu = (1.0 - Y * Y) / (1.0 + Y * Y);
    const double w = layer == lut_layer_one ? 1.0 : layer == lut_layer_sin ? -mu : 2.0 * Y / (1.0 + Y * Y);
    return p.evaluate(mu) * w * std::exp(-u * q) * 2.0 / (1.0 + Y * Y);
  };
  double sum = 0.0, lo = 0.0;
  for (double hi = 1e-16 * (1.0 + y); lo < 1e12; lo = hi, hi *= 16.0) {
    sum += quad::gauss_kronrod(f, lo, hi, 1e-11, 1e-300, 4000).value;
  }
  const double w_end = layer == lut_layer_cos ? 0.0 : 1.0;
  return sum + 2.0 * p.evaluate(-1.0) * w_end * std::exp(-u * lo) / (y + lo);
}

TEST(PointLut, BakedTexelsMatchIndependentQuadrature) {
  // Texels of small tables (rows from u = 0 to the k ≈ 6e4 next to the u = ∞
  // edge, columns from the forward pole to y ≈ 1e5) against tail_by_q, for near-delta lobes both
  // ways, a Draine α = 250 lobe and a two-term medium on all three layers.  The builder's
  // composite 8-point rule on ratio-3 panels errs ≲ 1e-10 per panel (compute_point_column_tails);
  // the reference meets 1e-11 per interval; both sum ≤ 100 positive parts, and the few-ε·p_max
  // rounding of the phase near its peak (|g| = 0.9999: p spans 13 decades) is what is left:
  // 1e-8 relative is 1e4× below the table's own 1e-4 bound and 1e4× above that rounding.  The sin
  // and cos layers change sign, so they are held to 1e-8 of the layer-0 tail (|w| ≤ 1).  Before
  // the shared-node builder, the per-texel adaptive rule missed up to 3.4e-4 of HG 0.9999's tail
  // next to the u = ∞ edge.
  const Medium media[] = {Medium({{PhaseFunction::henyey_greenstein(0.9999), Rgb(0.05)}}, Rgb(0.0)),
                          Medium({{PhaseFunction::henyey_greenstein(-0.9999), Rgb(0.05)}}, Rgb(0.0)),
                          Medium({{PhaseFunction::draine(0.8, 250.0), Rgb(0.05)}}, Rgb(0.0)),
                          Medium({{PhaseFunction::henyey_greenstein(0.9), Rgb(0.02)}, {PhaseFunction::rayleigh(), Rgb(0.01)}},
                                 Rgb(0.001))};
  for (std::size_t mi = 0; mi < std::size(media); ++mi) {
    const Medium& m = media[mi];
    const bool spot = m.terms().size() > 1;
    LutOptions o;
    o.nx = 8;
    o.nz = 256;
    o.spot_layers = spot;
    o.threads = 1;
    const MediumLut lut = MediumLut::build(m, o);
    double worst = 0.0;
    for (int ix = 0; ix + 1 < o.nx; ++ix) {
      const double y = lut.y_from_x(double(ix) / (o.nx - 1));
      for (int iz : {0, 128, 254}) {
        const double u = kernels::point_lut_u_from_zy(double(iz) / (o.nz - 1), y, lut.depth_width());
        const double env = kernels::point_lut_envelope(u, y, lut.depth_width());
        for (int c = 0; c < lut.channels(); ++c) {
          const PhaseFunction& p = m.terms()[std::size_t(c)].phase;
          const double one = tail_by_q(p, lut_layer_one, u, y);
          for (int layer = 0; layer < lut.layers(); ++layer) {
            const double want = layer == 0 ? one : tail_by_q(p, layer, u, y);
            const double got = double(lut.texel(layer, ix, iz, c)) * env;
            // fp32 storage adds 2^-24 of the texel.
            const double e = std::abs(got - want) / std::abs(one);
            worst = std::max(worst, e);
            EXPECT_LE(e, 1e-8 + 0x1p-24 * std::abs(want / one))
                << "medium " << mi << " ix " << ix << " iz " << iz << " layer " << layer << " y " << y << " u " << u;
          }
        }
      }
    }
    std::printf("medium %zu: worst texel error %.3g\n", mi, worst);
  }
}

// The per-texel tail kernel of the GPU bake (kernels/point_tail.h: each texel's own panels) in
// double and in float, against MediumLut::build's texels (each column's shared panels), on every
// texel and layer of small tables: 64 columns from the forward pole to y ≈ 1e5 and 24 rows from
// u = 0 to the u = ∞ edge, both edges included.
struct KernelBakeMedium {
  Medium m;
  double kappa;  // max |d ln p/dμ| over μ ∈ [−1, 1] (for the fp32 bound below)
};

std::vector<KernelBakeMedium> kernel_bake_media() {
  // d ln HG/dμ = 3g/(1 + g² − 2gμ) ≤ 3|g|/(1 − |g|)²; Rayleigh 2μ/(1 + μ²) ≤ 1; Mie-Hazy's
  // 72x⁷/(2(1 + 9x⁸)) ≤ 3.6.
  return {{Medium({{PhaseFunction::henyey_greenstein(0.9), Rgb(0.02)}, {PhaseFunction::rayleigh(), Rgb(0.01)}},
                  Rgb(0.001)),
           3 * 0.9 / (0.1 * 0.1)},
          {Medium({{PhaseFunction::henyey_greenstein(-0.7), Rgb(0.05)}}, Rgb(0.0)), 3 * 0.7 / (0.3 * 0.3)},
          {Medium({{PhaseFunction::mie_hazy(), Rgb(0.03)}, {PhaseFunction::isotropic(), Rgb(0.01)}}, Rgb(0.0)), 3.6}};
}

TEST(PointLut, TailKernelMatchesTheBuild) {
  for (const KernelBakeMedium& km : kernel_bake_media()) {
    const Medium& m = km.m;
    LutOptions o;
    o.nx = 64;
    o.nz = 24;
    o.threads = 1;
    const MediumLut lut = MediumLut::build(m, o);
    const double w = lut.peak_width(), wb = lut.back_peak_width();
    double worst_d = 0.0, worst_f = 0.0;
    for (int ix = 0; ix < o.nx; ++ix) {
      const double y = ix + 1 < o.nx ? lut.y_from_x(double(ix) / (o.nx - 1)) : 0.0;
      for (int iz = 0; iz < o.nz; ++iz) {
        for (int c = 0; c < lut.channels(); ++c) {
          const PhaseFunction& p = m.terms()[std::size_t(c)].phase;
          double rd[3];
          kernels::point_tail_texel_r([&](double mu) { return p.evaluate(mu, m.mode()); }, ix, iz, o.nx, o.nz, y, w,
                                      wb, rd[0], rd[1], rd[2]);
          float rf[3];
          kernels::point_tail_texel_r([&](float mu) { return float(p.evaluate(double(mu), m.mode())); }, ix, iz, o.nx,
                                      o.nz, float(y), float(w), float(wb), rf[0], rf[1], rf[2]);
          const double scale = std::abs(double(lut.texel(0, ix, iz, c)));
          for (int layer = 0; layer < 3; ++layer) {
            const double want = lut.texel(layer, ix, iz, c);
            // Double: both rules are within 1e-8 of the tail (BakedTexelsMatchIndependentQuadrature;
            // ψ to 1e-13), and the table's fp32 storage adds 2^-24 of the texel.  The sin and cos
            // layers change sign: held to the layer-0 texel (|w| ≤ 1), as there.
            const double ed = std::abs(rd[layer] - want) / scale;
            worst_d = std::max(worst_d, ed);
            EXPECT_LE(ed, 2e-8 + 0x1p-24) << "ix " << ix << " iz " << iz << " layer " << layer;
            const double ef = std::abs(double(rf[layer]) - want) / scale;
            worst_f = std::max(worst_f, ef);
            EXPECT_LE(ef, kernels::point_tail_fp32_bound(km.kappa)) << "fp32 ix " << ix << " iz " << iz << " layer " << layer;
          }
        }
      }
    }
    std::printf("kernel vs build: double %.3g, float %.3g (bound %.3g)\n", worst_d, worst_f,
                kernels::point_tail_fp32_bound(km.kappa));
  }
}

TEST(PointLut, CubicFilterIsExactForQuadraticsAndThirdOrder) {
  // kernels::lut_cubic_weights (shared with the shaders): Catmull–Rom reproduces quadratics
  // exactly, and the cubic extrapolation beyond an edge keeps that in the edge cells; a smooth
  // function converges at third order (the error falls ≥ 6× per halving of the spacing; 8× in
  // the limit).  Bilinear (the filter before) errs on the quadratic by h²/4 · |f''|/2 per cell.
  const Medium m({{PhaseFunction::isotropic(), Rgb(0.1)}}, Rgb(0.0));
  auto quad2 = [](double i, double j) { return 3.0 + 0.5 * i - 0.25 * j + 0.125 * i * i - 0.0625 * i * j + j * j; };
  std::vector<float> d;
  for (int j = 0; j < 8; ++j) {
    for (int i = 0; i < 8; ++i) d.push_back(float(quad2(i, j)));  // exact in float (multiples of 1/16 < 2^8)
  }
  const MediumLut lut(m, 8, 8, 1, LutPrecision::f32, d);
  ASSERT_EQ(lut.filter(), LutFilter::catmull_rom);
  for (double x : {0.0, 0.03, 0.1, 0.5, 0.77, 0.95, 1.0}) {
    for (double z : {0.0, 0.07, 0.42, 0.9, 0.99, 1.0}) {
      double v;
      lut.lookup(0, x, z, &v);
      EXPECT_NEAR(v, quad2(7 * x, 7 * z), 1e-12) << x << " " << z;
    }
  }
  auto f = [](double x, double z) { return std::exp(std::sin(3.0 * x) + z * z); };
  double prev = 0.0;
  for (int n : {16, 32, 64}) {
    std::vector<float> dd;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) dd.push_back(float(f(double(i) / (n - 1), double(j) / (n - 1))));
    }
    const MediumLut t(m, n, n, 1, LutPrecision::f32, dd);
    double worst = 0.0;
    for (int k = 0; k < 400; ++k) {
      const double x = (k % 20 + 0.5) / 20.0, z = (k / 20 + 0.5) / 20.0;
      double v;
      t.lookup(0, x, z, &v);
      worst = std::max(worst, std::abs(v - f(x, z)));
    }
    if (prev > 0.0) {
      EXPECT_GT(prev / worst, 6.0) << n;
    }
    prev = worst;
  }
}

TEST(PointLut, InfiniteLineWithoutExtinction) {
  // docs/references.md: no extinction, inverse square, infinite line at distance h: ∫ dt/r² = π/h.
  // Isotropic phase with σ_s → 0 (σ_t = 1e-12): L = I σ_s/(4π) · π/h.
  const Medium m({{PhaseFunction::isotropic(), Rgb(1e-12)}}, Rgb(0.0));
  LutOptions o;  // isotropic and u ≈ 0: R is linear-ish in x, a small table suffices
  o.nx = 256;
  o.nz = 64;
  o.spot_layers = false;
  const MediumLut lut = MediumLut::build(m, o);
  PointLight light;
  light.position = glm::dvec3(0.0, 2.0, 0.0);
  // The ray passes the light at h = 2 and runs from far behind to far ahead (t ∈ [0, ∞) from an
  // eye at −1e6 along x): the segment covers ξ ∈ (−π/2, π/2) up to 2e-6 (relative 6e-7), and
  // the extinction over the 2e6 path is e^{−2e-6}.
  const Rgb l = inscatter_point(lut, light, glm::dvec3(-1e6, 0, 0), glm::dvec3(1, 0, 0), 0.0, HUGE_VAL);
  const double want = 1e-12 / (4.0 * MEDIA_PI) * MEDIA_PI / 2.0;
  EXPECT_LT(rel_err(l.g, want), 1e-5);
}

struct ErrorStats {
  double worst = 0.0;
  int direct = 0;
};

// Random rays, lights and optical depths for one medium: eye at the origin, light uniform in the
// cube [−L, L]³, direction uniform, t_b uniform in [0, 2L] (10 % of rays: ∞), L chosen so that
// σ_t,g·L is log-uniform in [1e-4, 1e2]; min_distance = 1e-3 L.
ErrorStats measure(const MediumLut& lut, int n, std::uint64_t seed) {
  auto g = test::rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ErrorStats s;
  const double st = lut.medium().sigma_t().g;
  for (int i = 0; i < n; ++i) {
    const double L = std::pow(10.0, -4.0 + 6.0 * u01(g)) / st;
    PointLight light;
    light.position = L * glm::dvec3(2 * u01(g) - 1, 2 * u01(g) - 1, 2 * u01(g) - 1);
    light.min_distance = 1e-3 * L;
    light.intensity = Rgb(1.0, 2.0, 0.5);
    glm::dvec3 v(0.0);
    while (glm::length(v) < 0.1 || glm::length(v) > 1.0) v = glm::dvec3(2 * u01(g) - 1, 2 * u01(g) - 1, 2 * u01(g) - 1);
    v = glm::normalize(v);
    const double tb = (i % 10 == 0) ? HUGE_VAL : 2.0 * L * u01(g);
    const Rgb got = inscatter_point(lut, light, glm::dvec3(0.0), v, 0.0, tb);
    const Rgb want = compute_point_inscatter_reference(lut.medium(), light, glm::dvec3(0.0), v, 0.0, tb);
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(std::isfinite(got[c]));
      if (want[c] > 0.0) s.worst = std::max(s.worst, rel_err(got[c], want[c]));
    }
  }
  return s;
}

MediumLut to_f16(const MediumLut& f32) {
  std::vector<float> d = f32.data();
  for (float& v : d) v = round_to_half(v);
  return MediumLut(f32.medium(), f32.nx(), f32.nz(), f32.layers(), LutPrecision::f16, std::move(d));
}

// The error model: 2 × 1e4 random rays over media with forward lobes up to g = 0.9999, backward
// lobes to g = −0.9999, Draine α = 250, Jendersie–d'Eon fog of 2, 12 and 20 µm, and optical
// depths 1e-4 to 1e2, at the default size (media/lut_defaults.h) with the default Catmull–Rom
// filter.  The bars are the stated bounds (fp32 1e-4, fp16 2e-3); the measured worst cases are
// printed.
TEST(PointLut, ErrorModelAtDefaultSize) {
  // The five original media (forward lobes to g = 0.95, backward to −0.9, Draine α = 250 fog,
  // absorption) and the five of the whole documented domain's extremes are tests/test_tables.h's
  // point-* tables, baked once per ctest run (the test_tables fixture).
  const char* keys[] = {"point-hg095",   "point-hgm09",    "point-hg-rayleigh", "point-fog", "point-draine-murky",
                        "point-hg09999", "point-hgm09999", "point-draine250",   "point-jd2", "point-jd20"};
  double worst32 = 0.0, worst16 = 0.0;
  std::uint64_t seed = 100;
  for (const char* key : keys) {
    const MediumLut& lut = test::table(key);
    ASSERT_EQ(lut.nx(), LutOptions{}.nx);
    ASSERT_EQ(lut.nz(), LutOptions{}.nz);
    // 2000 rays per medium, the first scaled(2000) of them in the sanitizer tree (test_util.h).
    const int rays = int(test::scaled(2000));
    const ErrorStats e32 = measure(lut, rays, seed);
    worst32 = std::max(worst32, e32.worst);
    EXPECT_LE(e32.worst, 1e-4) << key;
    // fp16 holds R to 2^-11 only in its normal range [2^-14, 65504]: the near-delta lobes' R spans
    // 13 decades (p(1)/p(−1) ≈ 8e12 at |g| = 0.9999) and leaves it, so their fp16 tables are
    // measured only where every texel is a normal half (printed otherwise).
    const auto [lo, hi] = std::minmax_element(lut.data().begin(), lut.data().end());
    if (*lo >= 0x1p-14f && *hi <= 65504.0f) {
      const ErrorStats e16 = measure(to_f16(lut), rays, seed);
      worst16 = std::max(worst16, e16.worst);
      EXPECT_LE(e16.worst, 2e-3) << key;
    } else {
      std::printf("%s: R spans [%.3g, %.3g], outside fp16's normal range: fp16 not measured\n", key, double(*lo),
                  double(*hi));
    }
    ++seed;
  }
  std::printf("point LUT %dx%d: worst relative error fp32 %.3g, fp16 %.3g over %d rays\n", LutOptions{}.nx,
              LutOptions{}.nz, worst32, worst16, int(test::scaled(2000)) * int(std::size(keys)));
}

TEST(PointLut, RejectsBadInput) {
  const Medium m({{PhaseFunction::isotropic(), Rgb(0.1)}}, Rgb(0.0));
  LutOptions o;
  o.nx = 4;
  EXPECT_THROW(MediumLut::build(m, o), ValidationError);
  // A medium without phase terms is valid (a pure absorber): it tabulates to no channels
  // (tests/input_domain_test.cpp checks its in-scatter is 0); it used to be refused here.
  o.nx = 16;
  EXPECT_EQ(MediumLut::build(Medium({}, Rgb(0.1)), o).channels(), 0);
  o.nx = 4;
  EXPECT_THROW(MediumLut(m, 8, 8, 1, LutPrecision::f32, std::vector<float>(63)), ValidationError);
  std::vector<float> bad(64, 1.0f);
  bad[5] = std::nanf("");
  try {
    MediumLut(m, 8, 8, 1, LutPrecision::f32, bad);
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "lut.data[5]");
  }
}

}  // namespace
}  // namespace media
