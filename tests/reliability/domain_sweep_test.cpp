// SPDX-License-Identifier: Apache-2.0
// Kernel domain sweep: every kernel over its whole valid domain, extremes included.
//
// Two checks per kernel:
//  1. finiteness — ≥ 1e7 random inputs (float and double kernels together), drawn so that the
//     edges of the domain are hit often: σ from exactly 0 to 1e4 (log-uniform, plus 0), |g| up to
//     0.9999 (1 − |g| log-uniform down to 1e-4, plus g = 0 and ±0.9999 exactly), μ = ±1 exactly
//     and within 1e-7 of ±1, depths from 0 to 1e7 (and +∞ where allowed), rays grazing and
//     exactly aligned with cone axes and generators, rays through lights and apexes, cone
//     half-angles from 1e-6 rad to exactly 90°.  A NaN or Inf for valid input is counted; the
//     count must be 0 (docs/design.md §7).
//  2. accuracy — on a random subsample (1e3–1e4 per kernel) the error against a reference in
//     higher precision (long double closed forms, long double bisection of the CDFs, adaptive
//     Gauss–Kronrod for normalisation and the table integrals) stays within the kernel's stated
//     bound, restated next to each check.  The worst case is printed.
// One TEST per kernel family, so ctest runs them as separate processes (and in parallel).
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "media/kernels/attenuation.h"
#include "media/kernels/cone.h"
#include "media/kernels/phase.h"
#include "media/kernels/phase_sampling.h"
#include "media/kernels/transmittance.h"
#include "media/medium.h"
#include "media/tables/medium_lut.h"
#include "media/spot.h"
#include "test_tables.h"
#include "test_util.h"

namespace media {
namespace {

using LD = long double;
// Inputs per kernel for the finiteness sweep: 1e7 (test::scaled: fewer only in the sanitizer tree,
// see test_util.h; the printed counts say how many ran).
const long kSweep = test::scaled(10'000'000);

template <class T>
constexpr double eps() {
  return double(std::numeric_limits<T>::epsilon());
}

// Counts non-finite results; remembers the first offending input for the failure message.
struct FiniteCount {
  long bad = 0;
  long total = 0;
  std::string first;
  template <class T>
  void check(T v, const char* what, double a = 0, double b = 0, double c = 0, double d = 0) {
    ++total;
    if (!std::isfinite(double(v))) {
      if (bad++ == 0) {
        char buf[256];
        std::snprintf(buf, sizeof buf, "%s(%.17g, %.17g, %.17g, %.17g) = %g", what, a, b, c, d, double(v));
        first = buf;
      }
    }
  }
};

// The worst error of a subsample, with its input.
struct Worst {
  double err = 0.0;
  std::string where;
  void update(double e, const std::string& w) {
    if (e > err || std::isnan(e)) {
      err = std::isnan(e) ? HUGE_VAL : e;
      where = w;
    }
  }
};

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

// ---- input generators ------------------------------------------------------------------------

struct Gen {
  std::mt19937_64 r;
  explicit Gen(std::uint64_t seed) : r(seed) {}
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(r); }
  double log_uni(double lo, double hi) { return std::exp(uni(std::log(lo), std::log(hi))); }
  int pick(int n) { return int(std::uniform_int_distribution<int>(0, n - 1)(r)); }
  // μ ∈ [−1, 1]: uniform, exactly ±1 or 0, or within 1e-7…1e-1 of ±1.
  double mu() {
    switch (pick(6)) {
      case 0: return 1.0;
      case 1: return -1.0;
      case 2: return 1.0 - log_uni(1e-16, 1e-1);
      case 3: return -1.0 + log_uni(1e-16, 1e-1);
      case 4: return pick(2) ? 0.0 : uni(-1e-6, 1e-6);
      default: return uni(-1.0, 1.0);
    }
  }
  // g with |g| ≤ 0.9999: uniform, 1 − |g| log-uniform in [1e-4, 1], exactly 0 or ±0.9999.
  double g() {
    const double s = pick(2) ? 1.0 : -1.0;
    switch (pick(5)) {
      case 0: return s * 0.9999;
      case 1: return pick(2) ? 0.0 : s * log_uni(1e-12, 1e-3);
      case 2:
      case 3: return s * (1.0 - log_uni(1e-4, 1.0));
      default: return uni(-0.9999, 0.9999);
    }
  }
  // σ ∈ {0} ∪ [1e-12, 1e4] (log-uniform), the extinction range of the sweep.
  double sigma() { return pick(8) == 0 ? 0.0 : log_uni(1e-12, 1e4); }
  // A length in {0} ∪ [1e-9, 1e7].
  double depth() { return pick(10) == 0 ? 0.0 : log_uni(1e-9, 1e7); }
  double u01() {
    switch (pick(8)) {
      case 0: return 0.0;
      case 1: return 1.0;
      case 2: return log_uni(1e-18, 1e-2);
      case 3: return 1.0 - log_uni(1e-16, 1e-2);
      default: return uni(0.0, 1.0);
    }
  }
  glm::dvec3 unit() {
    glm::dvec3 v;
    do {
      v = {uni(-1, 1), uni(-1, 1), uni(-1, 1)};
    } while (glm::dot(v, v) > 1.0 || glm::dot(v, v) < 1e-6);
    return glm::normalize(v);
  }
};

// The finiteness sweeps draw each input from a pool of 2^16 values made by Gen (so the edge cases
// keep their frequencies) and combine pool entries by independent splitmix64 indices: 1e7 distinct
// tuples at the cost of the kernels, not of the distributions (exp/log per draw).
struct Pool {
  std::vector<double> v;
  template <class F>
  Pool(Gen& gen, F&& draw) : v(1u << 16) {
    for (double& x : v) x = draw(gen);
  }
  double operator()(std::uint64_t& state) const { return v[next(state) >> 48]; }
  static std::uint64_t next(std::uint64_t& x) {  // splitmix64
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
};

// ---- references in long double ----------------------------------------------------------------

// HG with b = 1 + g² − 2gμ factored per sign of g, so the reference does not cancel at the peaks.
LD hg_ref(LD mu, LD g) {
  const LD b = g >= 0 ? (1 - g) * (1 - g) + 2 * g * (1 - mu) : (1 + g) * (1 + g) - 2 * g * (1 + mu);
  return (1 - g) * (1 + g) / (4 * LD(MEDIA_PI) * b * std::sqrt(b));
}

// Bisection in long double of an increasing CDF on [−1, 1].
template <class F>
LD invert_cdf(F&& cdf, LD u) {
  LD lo = -1.0L, hi = 1.0L;
  for (int i = 0; i < 200 && hi - lo > 0; ++i) {
    const LD mid = 0.5L * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (cdf(mid) < u ? lo : hi) = mid;
  }
  return 0.5L * (lo + hi);
}

// ---- 1. phase functions ------------------------------------------------------------------------

// Float and double kernels at the same (rounded) inputs, against the long double kernel.  Bound
// (derivation): hg_base is a sum of two non-negative terms, each with ≤ 3 roundings, so it is good
// to 4ε relative; b√b adds 1.5 × 4ε + 2ε, (1 − g)(1 + g) 3ε, the division and constant 2ε: HG ≤ 13ε.
// Cornette–Shanks and Draine add ≤ 6ε for their polynomial factors (all terms non-negative);
// the Mie shapes ≤ 8ε (x⁸, x³² by repeated squaring: 5 roundings, then 1 + 9x⁸).  Bound used: 24ε.
// Jendersie–d'Eon's parameters come from exp/log/tan/cos of the diameter (a fit, not a density
// formula): its float kernel is checked against double at 1e-4 relative (the fit's own accuracy
// is ~1e-2), its double kernel at 1e-12.
TEST(DomainSweep, PhaseFunctionsFiniteAndAccurate) {
  Gen gen(0x5eed01);
  const Pool mus(gen, [](Gen& r) { return r.mu(); }), gs(gen, [](Gen& r) { return r.g(); });
  const Pool alphas(gen, [](Gen& r) { return r.pick(4) == 0 ? 0.0 : r.log_uni(1e-6, 1e3); });
  const Pool ds(gen, [](Gen& r) {
    return r.pick(10) == 0 ? (r.pick(2) ? 50.0 : r.log_uni(1e-6, 1e-3)) : r.log_uni(1e-3, 50.0);
  });
  std::uint64_t st = 1;
  FiniteCount fc;
  Worst worst_f, worst_d, worst_jd;
  for (long i = 0; i < 8 * kSweep; ++i) {  // 8 kernel groups, 1e7 inputs each
    const double mu = mus(st), g = gs(st), alpha = alphas(st), d = ds(st);
    const float mf = float(mu), gf = float(std::clamp(g, -0.9999, 0.9999)), af = float(alpha), df = float(d);
    using namespace kernels;
    switch (i % 8) {
      case 0:
        fc.check(phase_hg(mf, gf), "phase_hg<float>", mf, gf);
        fc.check(phase_hg(mu, g), "phase_hg", mu, g);
        fc.check(phase_gameworks_hg(mf, gf), "phase_gameworks_hg<float>", mf, gf);
        break;
      case 1:
        fc.check(phase_cornette_shanks(mf, gf), "phase_cs<float>", mf, gf);
        fc.check(phase_cornette_shanks(mu, g), "phase_cs", mu, g);
        break;
      case 2:
        fc.check(phase_draine(mf, gf, af), "phase_draine<float>", mf, gf, af);
        fc.check(phase_draine(mu, g, alpha), "phase_draine", mu, g, alpha);
        break;
      case 3:
        fc.check(phase_jendersie_deon(mf, df), "phase_jd<float>", mf, df);
        fc.check(phase_jendersie_deon(mu, d), "phase_jd", mu, d);
        break;
      case 4:
        fc.check(phase_mie_hazy(mf), "mie_hazy<float>", mf);
        fc.check(phase_mie_murky(mf), "mie_murky<float>", mf);
        fc.check(phase_gameworks_mie_murky(mf), "gw_mie_murky<float>", mf);
        break;
      case 5:
        fc.check(phase_rayleigh(mf), "rayleigh<float>", mf);
        fc.check(phase_mie_hazy(mu), "mie_hazy", mu);
        fc.check(phase_mie_murky(mu), "mie_murky", mu);
        break;
      case 6: fc.check(phase_gameworks_hg(mu, g), "phase_gameworks_hg", mu, g); break;
      default: fc.check(phase_isotropic(mf) + phase_gameworks_rayleigh(mf) + phase_gameworks_mie_hazy(mf), "misc", mf);
    }
    if (i % 8000 == 0) {  // 1e4 accuracy samples
      const LD ml = mf, gl = gf, al = af;
      const double want_hg = double(hg_ref(ml, gl));
      worst_f.update(test::rel_err(double(phase_hg(mf, gf)), want_hg), fmt("hg<float>(mu=%.9g, g=%.9g)", mf, gf));
      worst_f.update(test::rel_err(double(phase_draine(mf, gf, af)),
                                   double(hg_ref(ml, gl) * (1 + al * ml * ml) / (1 + al * (1 + 2 * gl * gl) / 3))),
                     fmt("draine<float>(mu=%.9g, g=%.9g, a=%.9g)", mf, gf, af));
      worst_f.update(test::rel_err(double(phase_mie_murky(mf)), double(phase_mie_murky<LD>(ml))),
                     fmt("mie_murky<float>(mu=%.9g)", mf));
      worst_d.update(test::rel_err(phase_hg(mu, g), double(hg_ref(mu, g))), fmt("hg(mu=%.17g, g=%.17g)", mu, g));
      // Cornette–Shanks = HG · 3(1 + μ²)/(2(2 + g²)).
      worst_d.update(test::rel_err(phase_cornette_shanks(mu, g),
                                   double(hg_ref(mu, g) * 1.5L * (1 + LD(mu) * mu) / (2 + LD(g) * g))),
                     fmt("cs(mu=%.17g, g=%.17g)", mu, g));
      worst_jd.update(test::rel_err(double(phase_jendersie_deon(mf, df)), phase_jendersie_deon(double(mf), double(df))),
                      fmt("jd<float>(mu=%.9g, d=%.9g)", mf, df));
    }
  }
  EXPECT_EQ(fc.bad, 0) << "non-finite phase values, first: " << fc.first;
  std::printf("[phase] %ld evaluations, %ld non-finite; worst float %.3g at %s; worst double %.3g at %s; "
              "worst JD float %.3g at %s\n",
              fc.total, fc.bad, worst_f.err, worst_f.where.c_str(), worst_d.err, worst_d.where.c_str(), worst_jd.err,
              worst_jd.where.c_str());
  EXPECT_LE(worst_f.err, 24 * eps<float>()) << worst_f.where;
  EXPECT_LE(worst_d.err, 24 * eps<double>()) << worst_d.where;
  EXPECT_LE(worst_jd.err, 1e-4) << worst_jd.where;
}

// 2π ∫ f dμ for f with a forward peak of width ~w = (1 − ag)² in 1 − μ (an HG-like lobe of
// |g| = ag): in t = 1 − μ, ∫₀² f(1 − t) dt = ∫₀^{t₀} f dt + ∫_{ln t₀}^{ln 2} f(1 − eˣ) eˣ dx with
// t₀ = 1e-6 w (f is flat below it), the second in 32 equal pieces of x where the integrand is
// smooth on every scale; GK at 1e-12 per piece.  Floor: the kernel takes μ, and μ = 1 − t rounds
// by ε/2 absolute, which perturbs b ≈ (1 − ag)² + 2t at the peak by ~ε/w relative (1e-8 at
// |g| = 0.9999); averaged over the nodes this leaves ~5e-11 on the integral at |g| → 0.9999.  (test::sphere_integral's fixed breakpoints stop at
// μ = 0.9999, too coarse for |g| → 0.9999: there QUADPACK's estimate let 2e-10 through.)
template <class F>
double peaked_sphere_integral(F&& f, double ag) {
  const double w = std::max((1 - ag) * (1 - ag), 1e-12);
  const double t0 = 1e-6 * w;
  double s = quad::gauss_kronrod([&](double t) { return f(1.0 - t); }, 0.0, t0, 1e-13, 1e-300, 2000).value;
  const double x0 = std::log(t0), x1 = std::log(2.0);
  const int pieces = 32;
  for (int i = 0; i < pieces; ++i) {
    const double a = x0 + (x1 - x0) * i / pieces, b = i + 1 == pieces ? x1 : x0 + (x1 - x0) * (i + 1) / pieces;
    s += quad::gauss_kronrod([&](double x) { const double t = std::exp(x); return f(1.0 - t) * t; }, a, b, 1e-12,
                             1e-300, 2000).value;
  }
  return 2.0 * MEDIA_PI * s;
}

// Normalisation at random parameters over the whole domain (phase_test.cpp checks a few chosen
// ones): 2π ∫ p dμ = 1 within 1e-10 (the required bar), 100 random g / α / d
// per function, |g| up to 0.9999.  Backward peaks (g < 0) are integrated as p(−μ; −g) so the
// quadrature's breakpoints near μ = 1 serve both signs.
TEST(DomainSweep, PhaseNormalisationAtRandomParameters) {
  Gen gen(0x5eed02);
  Worst worst;
  for (int i = 0; i < 100; ++i) {
    const double g = gen.g(), alpha = gen.pick(3) == 0 ? 0.0 : gen.log_uni(1e-3, 1e3);
    const double d = gen.log_uni(1e-3, 50.0);
    const double sg = g < 0 ? -1.0 : 1.0;
    const PhaseFunction fs[] = {PhaseFunction::henyey_greenstein(g), PhaseFunction::cornette_shanks(g),
                                PhaseFunction::draine(g, alpha)};
    for (const PhaseFunction& p : fs) {
      const double integral = peaked_sphere_integral([&](double mu) { return p.evaluate(sg * mu); }, std::abs(g));
      worst.update(std::abs(integral - 1.0), fmt("type %g, g = %.17g, alpha = %.17g", double(int(p.type)), g, alpha));
    }
    const PhaseFunction jd = PhaseFunction::jendersie_deon(d);
    double jg_hg, jg_d, ja, jw;
    kernels::jendersie_deon_params(d, jg_hg, jg_d, ja, jw);
    worst.update(std::abs(peaked_sphere_integral([&](double mu) { return jd.evaluate(mu); }, jg_hg) - 1.0),
                 fmt("jendersie_deon d = %.17g", d));
  }
  std::printf("[phase normalisation] 400 integrals, worst |2pi int p - 1| = %.3g at %s\n", worst.err,
              worst.where.c_str());
  EXPECT_LE(worst.err, 1e-10) << worst.where;
}

// ---- 2. samplers -------------------------------------------------------------------------------

// Finiteness and range (μ ∈ [−1, 1]) for 1e7 u per sampler (float and double); accuracy on 1e4:
// |μ − μ_ref| against bisection of the long double CDF at the same u.  Stated bound
// (kernels/phase_sampling.h): a few ulp absolute for the closed forms and the Newton roots —
// checked as 16 ε(Real) + 4 ε(Real)/(2π p(μ)) (the second term: u itself carries ε/2 relative
// rounding in Real, which moves μ by that over the density; it matters only where p is tiny).
TEST(DomainSweep, SamplersFiniteInRangeAndAccurate) {
  Gen gen(0x5eed03);
  const Pool us(gen, [](Gen& r) { return r.u01(); }), gs(gen, [](Gen& r) { return r.g(); });
  std::uint64_t st = 3;
  FiniteCount fc;
  long out_of_range = 0;
  Worst worst_f, worst_d;
  auto in_range = [&](double m) {
    if (!(m >= -1.0 && m <= 1.0) && std::isfinite(m)) ++out_of_range;
  };
  for (long i = 0; i < 5 * kSweep; ++i) {  // 5 samplers, 1e7 u each
    const double u = us(st), g = gs(st);
    const float uf = float(u), gf = float(g);
    using namespace kernels;
    double m[2];
    switch (i % 5) {
      case 0: m[0] = sample_hg(uf, gf), m[1] = sample_hg(u, g); break;
      case 1: m[0] = sample_rayleigh(uf), m[1] = sample_rayleigh(u); break;
      case 2: m[0] = sample_mie_hazy(uf), m[1] = sample_mie_hazy(u); break;
      case 3: m[0] = sample_mie_murky(uf), m[1] = sample_mie_murky(u); break;
      default: m[0] = sample_isotropic(uf), m[1] = cdf_hg(u * 2 - 1, g); break;
    }
    fc.check(m[0], "sampler<float>", u, g, double(i % 5));
    fc.check(m[1], "sampler", u, g, double(i % 5));
    in_range(m[0]);
    if (i % 5 != 4) in_range(m[1]);
    if (i % 25000 < 5) {  // 1e4 accuracy samples (2e3 per sampler)
      const int k = int(i % 5);
      const LD ul = u, ulf = uf, gl = g, glf = gf;
      auto cdf_of = [&](LD gg) {
        return [k, gg](LD mu) -> LD {
          switch (k) {
            case 0: return kernels::cdf_hg<LD>(mu, gg);
            case 1: return (mu * mu * mu + 3 * mu + 4) / 8;
            case 2: { const LD x = (1 + mu) / 2; return (x + std::pow(x, 9.0L)) / 2; }
            case 3: { const LD x = (1 + mu) / 2; return (x + std::pow(x, 33.0L)) / 2; }
            default: return (mu + 1) / 2;
          }
        };
      };
      auto pdf_of = [&](LD gg, LD mu) -> double {
        switch (k) {
          case 0: return double(2 * LD(MEDIA_PI) * hg_ref(mu, gg));
          case 1: return double((3 + 3 * mu * mu) / 8);
          case 2: return double((1 + 9 * std::pow((1 + mu) / 2, 8.0L)) / 4);
          case 3: return double((1 + 33 * std::pow((1 + mu) / 2, 32.0L)) / 4);
          default: return 0.5;
        }
      };
      const double ref_d = double(invert_cdf(cdf_of(gl), ul)), ref_f = double(invert_cdf(cdf_of(glf), ulf));
      const double tol_d = 16 * eps<double>() + 4 * eps<double>() / pdf_of(gl, ref_d);
      const double tol_f = 16 * eps<float>() + 4 * eps<float>() / pdf_of(glf, ref_f);
      if (k != 4) {
        worst_d.update(std::abs(m[1] - ref_d) / tol_d, fmt("sampler %g (u=%.17g, g=%.17g) vs %.17g", k, u, g, ref_d));
      }
      worst_f.update(std::abs(m[0] - ref_f) / tol_f, fmt("sampler<float> %g (u=%.9g, g=%.9g) vs %.9g", k, uf, gf, ref_f));
    }
  }
  EXPECT_EQ(fc.bad, 0) << fc.first;
  EXPECT_EQ(out_of_range, 0);
  std::printf("[samplers] %ld samples, %ld non-finite, %ld outside [-1, 1]; worst error / bound: float %.3g at %s; "
              "double %.3g at %s\n",
              fc.total, fc.bad, out_of_range, worst_f.err, worst_f.where.c_str(), worst_d.err, worst_d.where.c_str());
  EXPECT_LE(worst_f.err, 1.0) << worst_f.where;
  EXPECT_LE(worst_d.err, 1.0) << worst_d.where;
}

// ---- 3. transmittance and directional in-scatter ------------------------------------------------

// ∫₀^d e^{−σt} dt in long double (expm1l), the reference for optical_segment_integral.
LD segment_ref(LD s, LD d) {
  if (s == 0) return d;
  if (std::isinf(d)) return 1 / s;
  return -std::expm1(-s * d) / s;
}

// Stated bounds (kernels/transmittance.h): exprel_neg / optical_segment_integral ~1 ulp (double
// series + expm1) or ~1.5 ulp (plain exp above ln 2), float series truncation 1.1e-8: checked as
// 8ε relative.  inscatter_directional adds one product (9ε).  The extinct form multiplies by
// e^{−σℓ0}, whose relative error is the rounding of its argument, ε σℓ0, plus the exp's ulp: checked
// as (12 + 2σℓ0 + 2σkd)ε.  In float, results below 1e-30 (deep in the exp's underflow) are
// compared absolutely at 1e-30 × the bound.  Domain: σ ∈ {0} ∪ [1e-12, 1e4], d ∈ [0, 1e7] or +∞
// (σ > 0), μ ∈ [−1, 1], ℓ0 ∈ [0, 1e7]; in float σ ≥ 1e-30 where d = ∞ (1/σ must be representable).
TEST(DomainSweep, TransmittanceAndDirectionalFiniteAndAccurate) {
  Gen gen(0x5eed04);
  const Pool sigmas(gen, [](Gen& r) { return r.sigma(); }), mus(gen, [](Gen& r) { return r.mu(); });
  const Pool depths(gen, [](Gen& r) { return r.depth(); });
  const Pool depths_inf(gen, [](Gen& r) { return r.pick(10) == 0 ? HUGE_VAL : r.depth(); });
  std::uint64_t st = 4;
  FiniteCount fc;
  Worst worst_f, worst_d;
  for (long i = 0; i < 4 * kSweep; ++i) {  // 4 kernel groups, 1e7 inputs each
    const double s = sigmas(st), mu = mus(st), ell0 = depths(st);
    double d = depths_inf(st);
    if (s == 0 || (s < 1e-30 && i % 4 != 0)) d = depths(st);  // d = ∞ needs σ > 0 (1/σ finite)
    const double sp = sigmas(st) * 3.0;  // σ_s p, ≤ 3e4 [1/(length sr)]
    const float sf = float(s), df = float(d), mf = float(mu), lf = float(ell0), spf = float(sp);
    using namespace kernels;
    switch (i % 4) {
      case 0:
        fc.check(transmittance(sf, df), "transmittance<float>", s, d);
        fc.check(exprel_neg(sf * df), "exprel_neg<float>", s * d);
        fc.check(exprel_neg(s * d), "exprel_neg", s * d);
        break;
      case 1:
        fc.check(optical_segment_integral(sf, df), "osi<float>", sf, df);
        fc.check(optical_segment_integral(s, d), "osi", s, d);
        break;
      case 2:
        fc.check(inscatter_directional(spf, sf, df), "dir<float>", spf, sf, df);
        fc.check(inscatter_directional(sp, s, d), "dir", sp, s, d);
        break;
      default:
        if (std::isinf(d)) break;
        fc.check(inscatter_directional_extinct(spf, sf, df, mf, lf), "dir_extinct<float>", sf, df, mf, lf);
        fc.check(inscatter_directional_extinct(sp, s, d, mu, ell0), "dir_extinct", s, d, mu, ell0);
    }
    if (i % 4000 == 0) {
      // double at double inputs, float at float inputs.
      const LD ref_d = segment_ref(s, d), ref_f = segment_ref(sf, df);
      worst_d.update(test::rel_err(optical_segment_integral(s, d), double(ref_d)) / (8 * eps<double>()),
                     fmt("osi(s=%.17g, d=%.17g)", s, d));
      worst_f.update(test::rel_err(double(optical_segment_integral(sf, df)), double(ref_f)) / (8 * eps<float>()),
                     fmt("osi<float>(s=%.9g, d=%.9g)", sf, df));
      if (!std::isinf(d)) {
        const LD k_d = std::clamp(1.0L - mu, 0.0L, 2.0L), k_f = std::clamp(1.0L - mf, 0.0L, 2.0L);
        const LD ext_d = sp * std::exp(-LD(s) * ell0) * segment_ref(LD(s) * k_d, d);
        const LD ext_f = LD(spf) * std::exp(-LD(sf) * lf) * segment_ref(LD(sf) * k_f, df);
        const double bd = (12 + 2 * s * ell0 + 2 * s * double(k_d) * d) * eps<double>();
        const double bf = (12 + 2 * double(sf) * lf + 2 * double(sf) * double(k_f) * df) * eps<float>();
        const double gd = inscatter_directional_extinct(sp, s, d, mu, ell0);
        const double gfl = inscatter_directional_extinct(spf, sf, df, mf, lf);
        worst_d.update(std::abs(gd - double(ext_d)) / std::max(std::abs(double(ext_d)), 1e-290) / bd,
                       fmt("extinct(s=%.17g, d=%.17g, mu=%.17g, l0=%.17g)", s, d, mu, ell0));
        worst_f.update(std::abs(gfl - double(ext_f)) / std::max(std::abs(double(ext_f)), 1e-30) / bf,
                       fmt("extinct<float>(s=%.9g, d=%.9g, mu=%.9g, l0=%.9g)", sf, df, mf, lf));
      }
    }
  }
  EXPECT_EQ(fc.bad, 0) << fc.first;
  std::printf("[transmittance] %ld evaluations, %ld non-finite; worst error / bound: float %.3g at %s; double %.3g "
              "at %s\n",
              fc.total, fc.bad, worst_f.err, worst_f.where.c_str(), worst_d.err, worst_d.where.c_str());
  EXPECT_LE(worst_f.err, 1.0) << worst_f.where;
  EXPECT_LE(worst_d.err, 1.0) << worst_d.where;
}

// ---- 4. attenuation -----------------------------------------------------------------------------

// The four models over r ∈ [0, 1e7] (r > 0 for inverse-square: r ∈ [1e-9, 1e7], where 1/r² ≤ 1e18
// is representable in float), coefficients over the validated ranges (media/attenuation.h):
// finite and, for the clamped models, within [0, 1].  Accuracy: against long double, 4ε relative
// for 1/r², 8ε absolute for the clamped polynomials (their outputs lie in [0, 1]; 1 − P cancels,
// so only an absolute bound is meaningful), 8ε absolute + 4ε relative for the inverse polynomial.
TEST(DomainSweep, AttenuationFiniteAndBounded) {
  Gen gen(0x5eed05);
  const Pool rs(gen, [](Gen& g) { return g.pick(10) == 0 ? 0.0 : g.log_uni(1e-9, 1e7); });
  const Pool as(gen, [](Gen& g) { return g.pick(4) == 0 ? 0.0 : g.uni(0.0, 0.999999); });
  const Pool bcs(gen, [](Gen& g) { return g.pick(4) == 0 ? 0.0 : g.log_uni(1e-9, 1e3); });
  const Pool dds(gen, [](Gen& g) { return g.pick(3) == 0 ? 0.0 : g.log_uni(1e-9, 10.0); });
  std::uint64_t st = 5;
  FiniteCount fc;
  long out_of_range = 0;
  Worst worst;
  for (long i = 0; i < 3 * kSweep; ++i) {  // 3 models, 1e7 inputs each
    const double r = rs(st), a = as(st), b = bcs(st), c = bcs(st), dd = dds(st);
    const double ai = (a == 0 && b == 0 && c == 0) ? 1e-3 : a;  // inverse polynomial: not all 0
    using namespace kernels;
    double v[4];
    switch (i % 3) {
      case 0:
        v[0] = attenuation_inverse_square(std::max(r, 1e-9));
        v[1] = attenuation_inverse_square(float(std::max(r, 1e-9)));
        fc.check(v[0], "inverse_square", r);
        fc.check(v[1], "inverse_square<float>", r);
        break;
      case 1:
        v[0] = attenuation_polynomial(r, a, b, c);
        v[1] = attenuation_polynomial(float(r), float(a), float(b), float(c));
        fc.check(v[0], "polynomial", r, a, b, c);
        fc.check(v[1], "polynomial<float>", r, a, b, c);
        if (!(v[0] >= 0 && v[0] <= 1 && v[1] >= 0 && v[1] <= 1)) ++out_of_range;
        break;
      default:
        v[0] = attenuation_inverse_polynomial(r, ai, b, c, dd);
        v[1] = attenuation_inverse_polynomial(float(r), float(ai), float(b), float(c), float(dd));
        v[2] = attenuation(MEDIA_ATTENUATION_INVERSE_POLYNOMIAL, r, ai, b, c, dd);
        fc.check(v[0], "inverse_polynomial", r, ai, b, c);
        fc.check(v[1], "inverse_polynomial<float>", r, ai, b, c);
        fc.check(v[2], "attenuation", r, ai, b, c);
        if (!(v[0] >= 0 && v[0] <= 1 && v[1] >= 0 && v[1] <= 1)) ++out_of_range;
    }
    if (i % 3000 < 3) {
      const LD rl = r;
      if (i % 3 == 0) {
        const LD rr = std::max(rl, 1e-9L);
        worst.update(test::rel_err(v[0], double(1 / (rr * rr))) / (4 * eps<double>()), fmt("inv_sq(%.17g)", r));
      } else if (i % 3 == 1) {
        const LD want = std::clamp(1 - (LD(a) + LD(b) * rl + LD(c) * rl * rl), 0.0L, 1.0L);
        worst.update(std::abs(v[0] - double(want)) / (8 * eps<double>()), fmt("poly(r=%.17g, a=%.17g, b=%.17g, c=%.17g)", r, a, b, c));
      } else {
        const LD p = LD(ai) + LD(b) * rl + LD(c) * rl * rl;
        const LD want = std::clamp(1 / p + LD(dd), 0.0L, 1.0L);
        worst.update(std::abs(v[0] - double(want)) / (8 * eps<double>() + 4 * eps<double>() * double(want)),
                     fmt("inv_poly(r=%.17g, a=%.17g, b=%.17g, c=%.17g)", r, ai, b, c));
      }
    }
  }
  EXPECT_EQ(fc.bad, 0) << fc.first;
  EXPECT_EQ(out_of_range, 0);
  std::printf("[attenuation] %ld evaluations, %ld non-finite, %ld outside [0, 1]; worst error / bound %.3g at %s\n",
              fc.total, fc.bad, out_of_range, worst.err, worst.where.c_str());
  EXPECT_LE(worst.err, 1.0) << worst.where;
}

// ---- 5. cone clipping ---------------------------------------------------------------------------

// Random cones (half-angle θ from 1e-6 rad to exactly 90°, log-uniform in θ and in π/2 − θ) and
// segments: origins anywhere within 1e3 of the apex (or exactly at it), directions random, exactly
// along ±axis, along a generator, through the apex, or perpendicular; t ranges [t_min, t_max] ⊂
// [−1e4, 1e4] (or t_max = t_min).  Finiteness sweep: outputs finite with t_min ≤ t0 ≤ t1 ≤ t_max
// (kernels/cone.h guarantees it for any finite input).  Accuracy (the stated backward-error bound,
// K = 32): δ = 32 ε (|o − A| + max(|t_min|, |t_max|)|d|); every point of [t0, t1] is inside the
// cone up to δ (g ≥ −δ, g the signed distance in long double for the cone the given (c, s)
// describe), every point of the segment outside [t0, t1] is outside up to δ (g ≤ δ), and a
// clipped endpoint strictly inside (t_min, t_max) lies on the surface up to δ.
template <class Real>
struct ConeCase {
  glm::vec<3, Real> o, d, apex, axis;
  Real c, s, tmin, tmax;
};

template <class Real>
ConeCase<Real> make_cone_case(Gen& gen) {
  ConeCase<double> k;
  double theta;
  switch (gen.pick(5)) {
    case 0: theta = gen.log_uni(1e-6, 1e-2); break;
    case 1: theta = MEDIA_PI / 2 - gen.log_uni(1e-9, 1e-2); break;
    case 2: theta = MEDIA_PI / 2; break;
    default: theta = gen.uni(1e-2, MEDIA_PI / 2);
  }
  k.c = theta == MEDIA_PI / 2 ? 0.0 : std::cos(theta);
  k.s = theta == MEDIA_PI / 2 ? 1.0 : std::sin(theta);
  k.apex = gen.pick(4) == 0 ? glm::dvec3(0.0) : glm::dvec3(gen.uni(-1e3, 1e3), gen.uni(-1e3, 1e3), gen.uni(-1e3, 1e3));
  k.axis = gen.pick(4) == 0 ? glm::dvec3(0, 0, gen.pick(2) ? 1.0 : -1.0) : gen.unit();
  const double dist = gen.pick(8) == 0 ? 0.0 : gen.log_uni(1e-6, 1e3);
  k.o = k.apex + dist * gen.unit();
  // A unit vector ⊥ axis, for generators and perpendicular rays.
  glm::dvec3 perp = glm::cross(k.axis, gen.unit());
  perp = glm::length(perp) > 1e-9 ? glm::normalize(perp) : glm::dvec3(1, 0, 0);
  switch (gen.pick(7)) {
    case 0: k.d = k.axis; break;
    case 1: k.d = -k.axis; break;
    case 2: k.d = k.c * k.axis + k.s * perp; break;  // along a generator
    case 3: k.d = glm::length(k.apex - k.o) > 0 ? glm::normalize(k.apex - k.o) : gen.unit(); break;  // through the apex
    case 4: k.d = perp; break;
    default: k.d = gen.unit();
  }
  k.d *= gen.pick(4) == 0 ? 1.0 : gen.log_uni(1e-3, 1e3);
  k.tmin = gen.pick(3) == 0 ? 0.0 : gen.uni(-1e4, 1e4) / glm::length(k.d);
  k.tmax = gen.pick(10) == 0 ? k.tmin : k.tmin + gen.log_uni(1e-6, 2e4) / glm::length(k.d);
  ConeCase<Real> r;
  r.o = glm::vec<3, Real>(k.o);
  r.d = glm::vec<3, Real>(k.d);
  r.apex = glm::vec<3, Real>(k.apex);
  r.axis = glm::vec<3, Real>(k.axis);
  r.c = Real(k.c);
  r.s = Real(k.s);
  r.tmin = Real(k.tmin);
  r.tmax = Real(k.tmax);
  return r;
}

// g at o + t d in long double for the cone (apex, unit axis, c, s) as given.
template <class Real>
LD cone_g(const ConeCase<Real>& k, LD t) {
  LD w[3], a[3];
  LD al = 0;
  for (int i = 0; i < 3; ++i) {
    w[i] = (LD(k.o[i]) - LD(k.apex[i])) + t * LD(k.d[i]);  // o − A first: exact for nearby o, A
    a[i] = k.axis[i];
    al += a[i] * a[i];
  }
  al = std::sqrt(al);
  for (LD& x : a) x /= al;
  const LD p = w[0] * a[0] + w[1] * a[1] + w[2] * a[2];
  const LD cx = w[1] * a[2] - w[2] * a[1], cy = w[2] * a[0] - w[0] * a[2], cz = w[0] * a[1] - w[1] * a[0];
  const LD q = std::sqrt(cx * cx + cy * cy + cz * cz);
  return (LD(k.s) * p - LD(k.c) * q) / std::sqrt(LD(k.s) * k.s + LD(k.c) * k.c);
}

template <class Real>
void cone_sweep(std::uint64_t seed, long n, long n_acc, FiniteCount& fc, long& order_bad, Worst& worst) {
  Gen gen(seed);
  for (long i = 0; i < n; ++i) {
    const ConeCase<Real> k = make_cone_case<Real>(gen);
    Real t0, t1;
    const bool cs = i % 2 == 0;
    const bool hit = cs ? kernels::clip_segment_to_cone_cs(k.o, k.d, k.tmin, k.tmax, k.apex, k.axis, k.c, k.s, t0, t1)
                        : kernels::clip_segment_to_cone(k.o, k.d, k.tmin, k.tmax, k.apex, k.axis, k.c, t0, t1);
    fc.check(t0, "clip.t0", double(k.c), double(k.tmin), double(k.tmax));
    fc.check(t1, "clip.t1", double(k.c), double(k.tmin), double(k.tmax));
    if (!(k.tmin <= t0 && t0 <= t1 && t1 <= k.tmax)) ++order_bad;
    if (i % (n / n_acc) != 0 || !cs) continue;
    const LD dl = std::sqrt(LD(k.d.x) * k.d.x + LD(k.d.y) * k.d.y + LD(k.d.z) * k.d.z);
    const LD om = std::sqrt(LD(k.o.x - k.apex.x) * (k.o.x - k.apex.x) + LD(k.o.y - k.apex.y) * (k.o.y - k.apex.y) +
                            LD(k.o.z - k.apex.z) * (k.o.z - k.apex.z));
    const double delta = 32 * eps<Real>() * double(om + std::max(std::abs(LD(k.tmin)), std::abs(LD(k.tmax))) * dl);
    auto note = [&](double e, const char* what, LD t) {
      if (e > 0 && !(e / delta <= worst.err)) {  // (e = 0 also covers δ = 0: a point segment at the apex)
        worst.update(e / delta, std::string(what) + fmt(": c=%.17g, s=%.17g, t=%.17g, delta=%.3g", double(k.c),
                                                         double(k.s), double(t), delta));
      }
    };
    for (int j = 0; j <= 16; ++j) {
      const LD t = LD(k.tmin) + (LD(k.tmax) - LD(k.tmin)) * j / 16;
      const LD g = cone_g(k, t);
      const bool in = hit && t >= LD(t0) && t <= LD(t1);
      if (in) note(double(std::max(-g, 0.0L)), "inside point outside the cone", t);
      if (!in) note(double(std::max(g, 0.0L)), "outside point inside the cone", t);
    }
    if (hit) {
      if (t0 > k.tmin) note(double(std::abs(cone_g(k, t0))), "t0 off the surface", t0);
      if (t1 < k.tmax) note(double(std::abs(cone_g(k, t1))), "t1 off the surface", t1);
    }
  }
}

TEST(DomainSweep, ConeClipFiniteOrderedAndBackwardStable) {
  FiniteCount fc;
  long order_bad = 0;
  Worst worst_f, worst_d;
  cone_sweep<float>(0x5eed06, kSweep / 2, 5000, fc, order_bad, worst_f);
  cone_sweep<double>(0x5eed07, kSweep / 2, 5000, fc, order_bad, worst_d);
  EXPECT_EQ(fc.bad, 0) << fc.first;
  EXPECT_EQ(order_bad, 0) << "t_min <= t0 <= t1 <= t_max violated";
  std::printf("[cone] %ld clips, %ld non-finite, %ld misordered; worst error / delta(K = 32): float %.3g at %s; "
              "double %.3g at %s\n",
              fc.total / 2, fc.bad, order_bad, worst_f.err, worst_f.where.c_str(), worst_d.err, worst_d.where.c_str());
  EXPECT_LE(worst_f.err, 1.0) << worst_f.where;
  EXPECT_LE(worst_d.err, 1.0) << worst_d.where;
}

// ---- 6. point and spot lights through the table ---------------------------------------------------

// Media spanning the domain: σ_t per channel from 0 to 1e4, HG lobes to |g| = 0.9999, Draine,
// Jendersie–d'Eon, the Mie shapes, a vacuum channel with scattering elsewhere, GameWorks mode.
std::vector<Medium> sweep_media() {
  using P = PhaseFunction;
  return {
      Medium({{P::henyey_greenstein(0.9999), Rgb(1e-4, 1.0, 1e4)}}, Rgb(0.0, 0.0, 0.0)),
      Medium({{P::henyey_greenstein(-0.9999), Rgb(0.013, 0.0, 2.0)}}, Rgb(0.0, 0.0, 1e-3)),
      Medium({{P::draine(0.87, 250.0), Rgb(0.3)}, {P::rayleigh(), Rgb(1e-6, 2e-6, 3e-6)}}, Rgb(1e-5)),
      Medium({{P::jendersie_deon(10.0), Rgb(0.015648)}}, Rgb(0.0)),
      Medium({{P::mie_murky(), Rgb(1e3)}, {P::isotropic(), Rgb(1.0)}}, Rgb(9e3), PhaseMode::gameworks),
      Medium({{P::cornette_shanks(-0.41), Rgb(0.0, 0.5, 0.0)}}, Rgb(0.0)),
  };
}

struct RayCase {
  glm::dvec3 o, v;
  double ta, tb;
};

// Rays: random, through the light (exactly or within 1e-12), grazing it, starting at it; depths
// from 0 to 1e7 or +∞ (only when every σ_t > 0); the light anywhere within 1e4.
RayCase make_ray(Gen& gen, const glm::dvec3& light, bool allow_inf) {
  RayCase r;
  r.o = light + gen.log_uni(1e-6, 1e4) * gen.unit();
  if (gen.pick(10) == 0) r.o = light;
  const glm::dvec3 to = light - r.o;
  switch (gen.pick(5)) {
    case 0: r.v = glm::length(to) > 0 ? glm::normalize(to) : gen.unit(); break;  // through the light
    case 1: {
      const glm::dvec3 target = light + gen.log_uni(1e-12, 1e-2) * gen.unit();
      r.v = glm::length(target - r.o) > 0 ? glm::normalize(target - r.o) : gen.unit();
      break;
    }
    case 2: r.v = glm::length(to) > 0 ? -glm::normalize(to) : gen.unit(); break;  // away from it
    default: r.v = gen.unit();
  }
  r.ta = gen.pick(3) == 0 ? 0.0 : gen.log_uni(1e-9, 1e7);
  r.tb = allow_inf && gen.pick(5) == 0 ? HUGE_VAL : r.ta + (gen.pick(10) == 0 ? 0.0 : gen.log_uni(1e-9, 1e7));
  return r;
}

bool all_sigma_t_positive(const Medium& m) {
  const Rgb st = m.sigma_t();
  return st.r > 0 && st.g > 0 && st.b > 0;
}

// Finiteness through a small table (32 × 16 texels, all three layers: the error is large, the
// arithmetic is the same as at the default size): inscatter_point for every medium, 2e6 rays
// (6e6 channel values) in all, two TESTs splitting the media.  (A full evaluation costs ~1–10 µs
// — two lookups, or the 64-point direct path with one phase evaluation and one exp per point and
// channel — so 1e7 rays would take minutes; the cheap kernels above get 1e7 inputs each.)
const long kPointRays = test::scaled(1'000'000);  // per TEST
void point_sweep(int first, int last, std::uint64_t seed) {
  const std::vector<Medium> media = sweep_media();
  FiniteCount fc;
  long negative = 0;
  for (int mi = first; mi < last; ++mi) {
    LutOptions o;
    o.nx = 32;
    o.nz = 16;
    o.threads = 1;
    const MediumLut lut = MediumLut::build(media[std::size_t(mi)], o);
    Gen gen(seed + std::uint64_t(mi));
    const long n = kPointRays / long(last - first);
    for (long i = 0; i < n; ++i) {
      PointLight L;
      L.position = {gen.uni(-1e4, 1e4), gen.uni(-1e4, 1e4), gen.uni(-1e4, 1e4)};
      L.intensity = Rgb(gen.log_uni(1e-3, 1e6));
      L.min_distance = gen.log_uni(1e-9, 1.0);
      const RayCase r = make_ray(gen, L.position, all_sigma_t_positive(lut.medium()));
      const Rgb l = inscatter_point(lut, L, r.o, r.v, r.ta, r.tb);
      for (int c = 0; c < 3; ++c) {
        fc.check(l[c], "inscatter_point", double(mi), r.ta, r.tb, L.min_distance);
        if (l[c] < 0) ++negative;
      }
    }
  }
  EXPECT_EQ(fc.bad, 0) << fc.first;
  EXPECT_EQ(negative, 0);
  std::printf("[point, media %d..%d] %ld channel values, %ld non-finite, %ld negative\n", first, last - 1, fc.total,
              fc.bad, negative);
}

TEST(DomainSweep, PointLightFiniteMediaA) { point_sweep(0, 3, 0x5eed10); }
TEST(DomainSweep, PointLightFiniteMediaB) { point_sweep(3, 6, 0x5eed20); }

// Spotlights, custom and fixed falloff, through the same small tables: cone half-angles from
// 0.01° to just under 90° (cos θ_o ∈ [1e-4, 1 − 1e-8]), powers N ∈ [0, 64], nodes 1…64, rays as
// above (through the apex, along the axis).  Custom falloff costs `nodes` phase evaluations per
// channel, so this sweep uses 1e6 rays (half custom, half fixed).
TEST(DomainSweep, SpotLightFinite) {
  const std::vector<Medium> media = sweep_media();
  FiniteCount fc;
  long negative = 0;
  Gen gen(0x5eed30);
  const long per_medium = std::max(1L, test::scaled(1'000'000) / long(media.size()));
  for (const Medium& m : media) {
    LutOptions o;
    o.nx = 32;
    o.nz = 16;
    o.threads = 1;
    const MediumLut lut = MediumLut::build(m, o);
    for (long i = 0; i < per_medium; ++i) {
      SpotLight s;
      s.position = {gen.uni(-1e3, 1e3), gen.uni(-1e3, 1e3), gen.uni(-1e3, 1e3)};
      s.axis = gen.unit();
      s.cos_outer = gen.pick(4) == 0 ? (gen.pick(2) ? 1e-4 : 1.0 - gen.log_uni(1e-8, 1e-4)) : gen.uni(1e-4, 0.9999);
      s.intensity = Rgb(gen.log_uni(1e-3, 1e6));
      s.min_distance = gen.log_uni(1e-9, 1.0);
      s.falloff = i % 2 ? SpotFalloff::fixed : SpotFalloff::custom;
      s.power = gen.pick(4) == 0 ? 0.0 : gen.log_uni(1e-3, 64.0);
      s.nodes = 1 + gen.pick(64);
      RayCase r = make_ray(gen, s.position, all_sigma_t_positive(m));
      if (gen.pick(6) == 0) r.v = gen.pick(2) ? s.axis : -s.axis;
      const Rgb l = inscatter_spot(lut, s, r.o, r.v, r.ta, r.tb);
      for (int c = 0; c < 3; ++c) {
        fc.check(l[c], s.falloff == SpotFalloff::fixed ? "inscatter_spot fixed" : "inscatter_spot custom",
                 s.cos_outer, r.ta, r.tb, s.power);
        if (l[c] < 0) ++negative;
      }
    }
  }
  EXPECT_EQ(fc.bad, 0) << fc.first;
  EXPECT_EQ(negative, 0);
  std::printf("[spot] %ld channel values, %ld non-finite, %ld negative\n", fc.total, fc.bad, negative);
}

// Accuracy through the DEFAULT table (2048 × 512, fp32, point layer), where media/tables/medium_lut.h states
// ≤ 1e-4 relative: 1000 random rays and lights in the stated domain (σ_t L log-uniform in
// [1e-4, 1e2], min_distance 1e-3 L, HG g = 0.83 with absorption), against the adaptive GK
// reference.
TEST(DomainSweep, PointLightDefaultTableWithinStatedBound) {
  // One term (the bake costs ~20 s per term and layer on two cores; point_lut_test.cpp covers
  // five media at this size).
  // (tests/test_tables.h's point-hg083, baked once per ctest run by the test_tables fixture.)
  const MediumLut& lut = test::table("point-hg083");
  const Medium& m = lut.medium();
  ASSERT_EQ(lut.nx(), LutOptions{}.nx);
  ASSERT_EQ(lut.nz(), LutOptions{}.nz);
  Gen gen(0x5eed40);
  Worst worst;
  const double st = luminance(m.sigma_t());
  for (int i = 0; i < 1000; ++i) {
    const double L = gen.log_uni(1e-4, 1e2) / st;  // the scene scale
    PointLight light;
    light.position = L * gen.unit() * gen.uni(0.0, 1.0);
    light.min_distance = 1e-3 * L;
    const glm::dvec3 o = L * gen.unit() * gen.uni(0.0, 1.0);
    const glm::dvec3 v = gen.unit();
    const double ta = gen.uni(0.0, L), tb = ta + gen.log_uni(1e-3, 3.0) * L;
    const Rgb got = inscatter_point(lut, light, o, v, ta, tb);
    const Rgb want = compute_point_inscatter_reference(m, light, o, v, ta, tb);
    for (int c = 0; c < 3; ++c) {
      worst.update(test::rel_err(got[c], want[c]), fmt("ray %g, channel %g, L = %.6g", i, c, L));
    }
  }
  std::printf("[point, default table] 3000 channel values, worst relative error %.3g at %s (bound 1e-4)\n", worst.err,
              worst.where.c_str());
  EXPECT_LE(worst.err, 1e-4) << worst.where;
}

}  // namespace
}  // namespace media
