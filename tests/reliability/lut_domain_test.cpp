// SPDX-License-Identifier: Apache-2.0
// The point-light table over the whole documented phase domain: |g| up to 0.9999 for every phase
// function with a g (HG, summed HG, Cornette–Shanks, Draine, tabulated), and the fixed shapes,
// each table checked against the adaptive-quadrature reference in double
// (compute_point_inscatter_reference) on rays independent of those its bound was measured on.
//
// What is asserted, per medium, for a 256 × 64 table (small, so the test stays fast; the
// arithmetic is the default size's):
//  - the bound the bake would store (media/tables/error_model.h: its seed, its uniform and texel-targeted
//    rays) is honoured by independent rays of two classes — scene rays like the error model's, and
//    rays passing close to the light (σ_t h down to 1e-7) over long segments, where a strongly
//    backward lobe's mass lies beyond both ends (the direct path): max ≤ 1.5 bound + 1e-7.  The
//    bound is a sample maximum, so an independent sample can exceed it; but half its rays sit in
//    the table's cells (where the table's filter errs most in a cell), which pins the
//    maximum near the table's ceiling: the independent maxima measure 0.3–1.1× the bound over
//    these media.  1.5× leaves room for that and still fails a bound that misses a region (the
//    uniform-only sampler's was exceeded 1500×, the close rays' direct path once erred by 93 %);
//  - the bound itself is small: ≤ 5e-2 for one lobe (bilinear error O(Δ²); the worst, Cornette–
//    Shanks and Draine at g = −0.9999, measure 2.8e-2), ≤ 0.3 for the two-pole mixture
//    HG(0.9999) + HG(−0.9999), whose 256 columns are shared by two peaks of width 5e-5 (0.06–0.19
//    measured) — while a parameterisation that loses a lobe (as the z map once did for
//    g = −0.9999: 1.5e7) fails by orders of magnitude.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "media/tables/error_model.h"
#include "media/tables/point_light_table.h"
#include "media/tables/medium_lut.h"
#include "media/tabulated_phase.h"
#include "test_tables.h"

namespace media {
namespace {

double unit(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

// HG(g) tabulated on a mesh geometric towards both poles (its peak of width (1 − |g|)² in μ needs
// nodes at that scale): 1 ∓ μ from 1e-10 to 1, 51 nodes per side (a factor 1.6 apart: each node is a
// kink of the interpolated phase that the adaptive quadratures must bisect, so few keep it fast).
std::shared_ptr<const TabulatedPhase> tabulated_hg(double g) {
  std::vector<double> mu, v;
  const PhaseFunction hg = PhaseFunction::henyey_greenstein(g);
  for (int i = 0; i < 51; ++i) mu.push_back(-1.0 + std::pow(10.0, -10.0 + 10.0 * i / 50.0) - 1e-10);
  for (int i = 49; i >= 0; --i) mu.push_back(1.0 - std::pow(10.0, -10.0 + 10.0 * i / 50.0) + 1e-10);
  mu.front() = -1.0;
  mu.back() = 1.0;
  for (double m : mu) v.push_back(hg.evaluate(m));
  return std::make_shared<const TabulatedPhase>(mu, v);
}

// Independent rays: even ones like the error model's scene rays (eye at the origin, light in the
// cube [−L, L]³, σ_t L log-uniform in [1e-4, 1e2]); odd ones with the light close to the line
// (h/L log-uniform in [1e-3, 1]) and σ_t h log-uniform in [1e-7, 1e-1], the region where the
// backward mass and the forward scale are far apart.
struct Independent {
  double scene = 0.0, close = 0.0;  // max relative error of the even and the odd rays
};
Independent independent_error(const MediumLut& lut, int n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  const Medium& m = lut.medium();
  const double st = std::max({m.sigma_t().r, m.sigma_t().g, m.sigma_t().b});
  Independent worst;
  for (int i = 0; i < n; ++i) {
    PointLight light;
    glm::dvec3 dir;
    double tb;
    if (i % 2 == 0) {
      const double L = std::pow(10.0, -4.0 + 6.0 * unit(g)) / st;
      light.position = L * glm::dvec3(2.0 * unit(g) - 1.0, 2.0 * unit(g) - 1.0, 2.0 * unit(g) - 1.0);
      light.min_distance = 1e-3 * L;
      const double cz = 2.0 * unit(g) - 1.0, phi = 2.0 * MEDIA_PI * unit(g), sz = std::sqrt(1.0 - cz * cz);
      dir = glm::dvec3(sz * std::cos(phi), sz * std::sin(phi), cz);
      tb = 2.0 * L * unit(g);
    } else {
      const double h = std::pow(10.0, -7.0 + 6.0 * unit(g)) / st;
      const double L = h * std::pow(10.0, 3.0 * unit(g));
      light.position = glm::dvec3(L * (2.0 * unit(g) - 1.0), h, 0.0);
      light.min_distance = 1e-3 * h;
      dir = glm::dvec3(1.0, 0.0, 0.0);
      tb = 3.0 * L * unit(g);
    }
    const Rgb got = inscatter_point(lut, light, glm::dvec3(0.0), dir, 0.0, tb);
    const Rgb want = compute_point_inscatter_reference(m, light, glm::dvec3(0.0), dir, 0.0, tb);
    for (int c = 0; c < 3; ++c) {
      double& w = i % 2 == 0 ? worst.scene : worst.close;
      if (want[c] > 1e-250) w = std::max(w, std::abs(got[c] - want[c]) / want[c]);
    }
  }
  return worst;
}

// The bound from 320 rays (a bake measures 2000): the Catmull–Rom table's worst cells are narrow
// (its interpolation error peaks at ½ ± √3/6 of a cell, not over it), so 80 rays' maximum moved by
// 1.8× with the compiler's rounding alone (HG −0.99: 1.2e-4 under clang, 2.2e-4 under gcc; close
// rays 2.5e-4 in both), which is the sampling noise of the bound, not of the table.
void check_medium(const std::string& name, const Medium& m, double max_bound, std::uint64_t seed, int bound_rays = 320) {
  const MediumLut lut = test::small_lut(m, LutPrecision::f32, false, 256, 64);
  const double bound = measure_point_lut_error(lut, bound_rays, lut_error_seed, 2);
  const Independent seen = independent_error(lut, 60, seed);
  std::printf("[%s] bound %.3g, independent scene rays %.3g, close rays %.3g\n", name.c_str(), bound, seen.scene,
              seen.close);
  EXPECT_LE(bound, max_bound) << name;
  EXPECT_LE(seen.scene, 1.5 * bound + 1e-7) << name;
  EXPECT_LE(seen.close, 1.5 * bound + 1e-7) << name;
}

void check_media(const std::vector<std::pair<std::string, PhaseFunction>>& phases) {
  std::uint64_t seed = 0x5eed50;
  for (const auto& [name, p] : phases) check_medium(name, Medium({{p, Rgb(0.05)}}, Rgb(0.0)), 5e-2, seed++);
}

TEST(LutDomain, HenyeyGreensteinToPointNineNineNineNine) {
  check_media({{"HG -0.9999", PhaseFunction::henyey_greenstein(-0.9999)},
               {"HG -0.99", PhaseFunction::henyey_greenstein(-0.99)},
               {"HG 0.9999", PhaseFunction::henyey_greenstein(0.9999)}});
}

TEST(LutDomain, OtherLobesToPointNineNineNineNine) {
  check_media({{"CS -0.9999", PhaseFunction::cornette_shanks(-0.9999)},
               {"Draine -0.9999, 1", PhaseFunction::draine(-0.9999, 1.0)},
               {"Draine 0.9999, 1", PhaseFunction::draine(0.9999, 1.0)}});
}

TEST(LutDomain, SummedHenyeyGreenstein) {
  // Summed HG: one medium of two terms (each term is its own channel of the table).  Its worst
  // cells are few (two peaks of width 5e-5 share the columns): 80 rays bound it at 0.020 while
  // independent rays find 0.063, so its bound takes 320 rays (a bake takes 2000).
  check_medium("HG 0.9999 + HG -0.9999",
               Medium({{PhaseFunction::henyey_greenstein(0.9999), Rgb(0.03)},
                       {PhaseFunction::henyey_greenstein(-0.9999), Rgb(0.02)}},
                      Rgb(0.0)),
               0.3, 0x5eed60, 320);
}

TEST(LutDomain, TabulatedToPointNineNineNineNine) {
  check_media({{"tabulated HG -0.9999", PhaseFunction::tabulated(tabulated_hg(-0.9999))}});
}

TEST(LutDomain, FixedShapes) {
  check_media({{"Rayleigh", PhaseFunction::rayleigh()},
               {"Mie murky", PhaseFunction::mie_murky()},
               {"Jendersie-d'Eon 10 um", PhaseFunction::jendersie_deon(10.0)}});
}

// The per-light table (media/tables/point_light_table.h, any attenuation) at the same extremes: its stated
// bound is on each endpoint term, |L − L_ref| ≤ ε_e (L_a + L_b) with ε_e = 1e-5 for the default
// table; its columns are uniform in q = asinh(x/h), i.e. logarithmic in the distance to either
// pole, so a near-delta lobe gets columns without a width parameter.  Rays as light_table_test's
// (h ∈ [1e-3 R, R), t0 ∈ [−2R, 2R], t_max to 4R or ∞).  Measured worst ε_e: 4e-7 here (3.1e-6 over 200
// other rays, HG −0.9999).
TEST(LutDomain, LightTableToPointNineNineNineNine) {
  const double R = 100.0;
  for (const PhaseFunction& p : {PhaseFunction::henyey_greenstein(-0.9999), PhaseFunction::henyey_greenstein(0.9999),
                                 PhaseFunction::cornette_shanks(-0.9999), PhaseFunction::draine(-0.9999, 1.0)}) {
    const Medium m({{p, Rgb(0.05)}}, Rgb(0.0));
    const Attenuation att = Attenuation::inverse_square();
    const PointLightTable t(m, att, R);
    std::mt19937_64 g(0x5eed70);
    double worst = 0.0;
    for (int i = 0; i < 60; ++i) {
      const double h = std::min(R * std::pow(10.0, -3.0 * unit(g)), 0.99 * R);
      const double t0 = R * (4.0 * unit(g) - 2.0), t_max = unit(g) < 0.3 ? HUGE_VAL : 4.0 * R * unit(g);
      const glm::dvec3 light(h, 0.0, t0), o(0.0), v(0.0, 0.0, 1.0);
      const Rgb got = t.lookup_inscatter(Rgb(1.0), o, v, light, t_max);
      const Rgb want = compute_point_inscatter_reference(m, att, Rgb(1.0), o, v, light, t_max, R);
      const Rgb full = std::isinf(t_max) ? want : compute_point_inscatter_reference(m, att, Rgb(1.0), o, v, light, HUGE_VAL, R);
      if (!(want[0] > 1e-300)) continue;  // the segment misses the range sphere
      worst = std::max(worst, std::abs(got[0] - want[0]) / (full[0] + std::max(full[0] - want[0], 0.0)));
    }
    std::printf("[light table, %s g = %g] worst eps_e %.3g (bound 1e-5)\n", std::string(to_string(p.type)).c_str(), p.g,
                worst);
    EXPECT_LE(worst, 1e-5);
  }
}

}  // namespace
}  // namespace media
