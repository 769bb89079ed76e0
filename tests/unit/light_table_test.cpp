// SPDX-License-Identifier: Apache-2.0
// The per-light point-light table (media/tables/point_light_table.h) against adaptive Gauss–Kronrod in double,
// the attenuation models (media/attenuation.h), the h clamp, the 1/r² closed form and validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "media/attenuation.h"
#include "media/tables/point_light_table.h"
#include "test_util.h"

namespace media {
namespace {

using test::rel_err;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Attenuation models ---------------------------------------------------------------------------

TEST(Attenuation, Values) {
  EXPECT_EQ(Attenuation::none().evaluate(123.4), 1.0);  // no fall-off at all, not even 1/r²
  EXPECT_DOUBLE_EQ(Attenuation::inverse_square().evaluate(4.0), 1.0 / 16.0);
  const Attenuation p = Attenuation::polynomial(0.13, 0.21, 0.037);
  EXPECT_DOUBLE_EQ(p.evaluate(1.7), 1.0 - (0.13 + 0.21 * 1.7 + 0.037 * 1.7 * 1.7));
  const double r0 = p.cutoff_radius();
  EXPECT_NEAR(0.13 + 0.21 * r0 + 0.037 * r0 * r0, 1.0, 1e-15);
  EXPECT_GT(p.evaluate(r0 * (1.0 - 1e-9)), 0.0);
  EXPECT_EQ(p.evaluate(r0 * 1.01), 0.0);  // clamped at 0 beyond the cut-off
  EXPECT_EQ(p.evaluate(0.0), 1.0 - 0.13);
  EXPECT_EQ(Attenuation::polynomial(0.2, 0.0, 0.0).cutoff_radius(), kInf);
  // Inverse polynomial: clamped to 1 below clamp_radius(), 1/P + D beyond.
  const Attenuation ip = Attenuation::inverse_polynomial(0.45, 0.3, 0.11, 0.07);
  const double r1 = ip.clamp_radius();
  EXPECT_NEAR(1.0 / (0.45 + 0.3 * r1 + 0.11 * r1 * r1) + 0.07, 1.0, 1e-14);
  EXPECT_EQ(ip.evaluate(0.0), 1.0);
  EXPECT_EQ(ip.evaluate(0.5 * r1), 1.0);
  const double r = 3.7 * r1;
  EXPECT_DOUBLE_EQ(ip.evaluate(r), 1.0 / (0.45 + 0.3 * r + 0.11 * r * r) + 0.07);
  EXPECT_EQ(Attenuation::inverse_polynomial(2.0, 0.1, 0.0, 0.0).clamp_radius(), 0.0);  // never active
  EXPECT_EQ(Attenuation::inverse_polynomial(0.5, 0.1, 0.0, 1.0).clamp_radius(), kInf);  // everywhere
  EXPECT_EQ(Attenuation::inverse_polynomial(0.0, 0.1, 0.0, 0.0).evaluate(0.0), 1.0);   // 1/0: the clamp
  // The float kernel (the GLSL source) agrees with the double one to float rounding.
  for (double rr : {0.01, 0.3, 1.0, 2.9, 40.0}) {
    const float f = kernels::attenuation<float>(MEDIA_ATTENUATION_INVERSE_POLYNOMIAL, float(rr), 0.45f, 0.3f, 0.11f, 0.07f);
    EXPECT_LE(rel_err(f, ip.evaluate(rr)), 1e-6) << rr;
  }
}

TEST(Attenuation, Validation) {
  auto field = [](auto&& f) {
    try {
      f();
    } catch (const ValidationError& e) {
      return e.field();
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(field([] { Attenuation::polynomial(1.5, 0.1, 0.1); }), "attenuation.A");
  EXPECT_EQ(field([] { Attenuation::polynomial(-0.1, 0.1, 0.1); }), "attenuation.A");
  EXPECT_EQ(field([] { Attenuation::polynomial(0.1, -1.0, 0.1); }), "attenuation.B");
  EXPECT_EQ(field([] { Attenuation::polynomial(0.1, 0.1, std::nan("")); }), "attenuation.C");
  EXPECT_EQ(field([] { Attenuation::inverse_polynomial(0.0, 0.0, 0.0, 0.1); }), "attenuation.A");
  EXPECT_EQ(field([] { Attenuation::inverse_polynomial(1.0, 0.1, 0.1, -0.1); }), "attenuation.D");
  EXPECT_EQ(field([] { Attenuation::inverse_polynomial(1.0, kInf, 0.1, 0.0); }), "attenuation.B");
  Attenuation bad;  // fields set directly are checked where the table is built
  bad.kind = AttenuationKind::polynomial;
  bad.A = 2.0;
  const Medium m({{PhaseFunction::isotropic(), Rgb(0.01)}}, Rgb(0.0));
  EXPECT_EQ(field([&] { PointLightTable(m, bad, 10.0); }), "attenuation.A");
  EXPECT_EQ(field([&] { PointLightTable(m, Attenuation::inverse_square(), 0.0); }), "light_table.range");
  EXPECT_EQ(field([&] { PointLightTable(m, Attenuation::none(), kInf); }), "light_table.range");
  EXPECT_EQ(field([&] { PointLightTable(m, Attenuation::none(), 10.0, {4, 128}); }), "light_table.xi_samples");
  EXPECT_EQ(field([&] { PointLightTable(m, Attenuation::none(), 10.0, {128, 3}); }), "light_table.h_samples");
  EXPECT_EQ(field([&] { PointLightTable(m, Attenuation::none(), 10.0, {128, 128, 10.0}); }), "light_table.h_min");
  EXPECT_EQ(field([&] { PointLightTable(m, Attenuation::none(), 10.0, {128, 128, -1.0}); }), "light_table.h_min");
  EXPECT_EQ(field([&] { PointLightTable(m, Attenuation::none(), 10.0, {128, 128, 0.0, -1.0}); }), "light_table.column_warp");
  EXPECT_EQ(field([&] { PointLightTable(m, Attenuation::none(), 10.0, {128, 128, 0.0, 1.0, 1.0}); }), "light_table.row_warp");
  // The polynomial model's own cut-off serves as the range.
  EXPECT_NO_THROW(PointLightTable(m, Attenuation::polynomial(0.1, 0.02, 0.0), kInf, {16, 16}));
}

TEST(LightTable, CoordinateMapsArePairs) {
  const Medium m({{PhaseFunction::henyey_greenstein(0.37), Rgb(0.013)}}, Rgb(0.002));
  const PointLightTable t(m, Attenuation::inverse_square(), 7.3, {16, 16});
  for (double h : {7.3e-3, 0.011, 0.9, 5.5, 7.29}) {
    EXPECT_LE(rel_err(t.h_from_eta(t.eta_from_h(h)), h), 1e-14) << h;
    for (double s : {-1.0, -0.83, -0.1, 0.0, 0.42, 0.97, 1.0}) {
      EXPECT_NEAR(t.s_from_x(h, t.x_from_s(h, s)), s, 1e-12) << h << " " << s;
    }
  }
  EXPECT_EQ(t.eta_from_h(7.3), 0.0);
}

// ---- Random configurations ----------------------------------------------------------------------

struct Config {
  Medium medium;
  Attenuation att;
  double range;     // as passed to the table (+∞ for the polynomial's own cut-off)
  double R;         // the effective range
  double tau_max;   // max_c σ_t,c R
};

// Media: 1–3 terms (HG with |g| ≤ 0.9, Rayleigh, Mie-Hazy, Draine), albedo 0.2–1, per-channel
// optical radius σ_t,c R log-uniform in [1e-4, 1e2].  Ranges log-uniform in [1, 100] world units.
Config random_config(int kind, std::mt19937_64& g) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto u = [&]() { return uni(g); };  // draws in statement order (argument order is unspecified)
  const double R = test::log_uniform(g, 1.0, 100.0);
  double k[5];
  for (double& x : k) x = u();
  Attenuation att;
  double range = R;
  switch (kind) {
    case 0: att = Attenuation::none(); break;
    case 1: att = Attenuation::inverse_square(); break;
    case 2:
      // Half the lights use the polynomial's own cut-off as their range.
      att = Attenuation::polynomial(0.3 * k[0], (0.05 + k[1]) / R, (0.05 + k[2]) / (R * R));
      if (k[3] < 0.5) range = kInf;
      break;
    default:
      // A ∈ [0.2, 1.2] and D ∈ [0, 0.2]: the clamp to 1 is active (a kink) for most lights.
      att = Attenuation::inverse_polynomial(0.2 + k[0], 3.0 * k[1] / R, 10.0 * k[2] / (R * R), 0.2 * k[3]);
      break;
  }
  const double Reff = std::isfinite(range) ? std::min(range, att.cutoff_radius()) : att.cutoff_radius();
  std::vector<PhaseTerm> terms;
  const int n = 1 + int(3.0 * u()) % 3;
  for (int i = 0; i < n; ++i) {
    double v[6];
    for (double& x : v) x = u();
    const PhaseFunction p = v[0] < 0.5    ? PhaseFunction::henyey_greenstein(-0.9 + 1.8 * v[1])
                            : v[0] < 0.7  ? PhaseFunction::rayleigh()
                            : v[0] < 0.85 ? PhaseFunction::mie_hazy()
                                          : PhaseFunction::draine(0.6 * v[1], 2.0 * v[2]);
    terms.push_back({p, Rgb(0.1 + v[3], 0.1 + v[4], 0.1 + v[5])});
  }
  Rgb total(0.0), absorption;
  for (const PhaseTerm& t : terms) total += t.sigma_s;
  double tau_max = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double tau = test::log_uniform(g, 1e-4, 1e2);
    const double albedo = 0.2 + 0.8 * u();
    for (PhaseTerm& t : terms) t.sigma_s[c] *= albedo * tau / (Reff * total[c]);
    absorption[c] = (1.0 - albedo) * tau / Reff;
    tau_max = std::max(tau_max, tau);
  }
  return {Medium(terms, absorption), att, range, Reff, tau_max};
}

// A ray of the light volume: h log-uniform in [h_min, R), the eye anywhere on the line
// (t0 ∈ [−2R, 2R]: inside or outside the range sphere, the light ahead or behind), and the segment
// to beyond the exit (30 %) or to a uniform point of the chord.
struct Ray {
  double h, t0, t_max;
};
Ray random_ray(const PointLightTable& t, std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double R = t.range();
  Ray r;
  r.h = std::min(test::log_uniform(g, t.h_min(), R), R * (1.0 - 1e-12));
  r.t0 = (4.0 * u(g) - 2.0) * R;
  const double X = std::sqrt((R - r.h) * (R + r.h));
  const double a = u(g), b = u(g);
  r.t_max = a < 0.3 ? kInf : std::max(0.0, r.t0 - X + 2.0 * X * b);
  return r;
}

Rgb reference(const Config& c, const Ray& r, double t_max) {
  return compute_point_inscatter_reference(c.medium, c.att, Rgb(1.0), glm::dvec3(0.0), glm::dvec3(0.0, 0.0, 1.0),
                                           glm::dvec3(r.h, 0.0, r.t0), t_max, c.R);
}

// The original's rule, per ray: LEFT Riemann sum of 128 uniform samples of ξ over the ray's own
// segment within the chord (no table, no interpolation, no prefix — the rule's best case; the
// original's table itself, this rule cumulated on a grid with bilinear lookups, is in the
// benchmark).
double rectangle_rule(const Config& c, const Ray& r, int ch, int samples = 128) {
  const double X = std::sqrt((c.R - r.h) * (c.R + r.h));
  const double xa = std::clamp(-r.t0, -X, X), xb = std::clamp(r.t_max - r.t0, -X, X);
  const double xi_a = std::atan(xa / r.h), xi_b = std::atan(xb / r.h);
  const double d = (xi_b - xi_a) / double(samples);
  const double st = c.medium.sigma_t()[ch];
  double sum = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double xi = xi_a + double(k) * d;
    const double rr = r.h / std::cos(xi);
    sum += c.medium.sigma_s_phase(-std::sin(xi))[ch] * c.att.evaluate(rr) * rr / std::cos(xi) *
           std::exp(-st * (r.t0 + r.h * std::tan(xi) + rr));
  }
  return sum * d;
}

// Table vs reference for one attenuation model: 25 random lights/media × 40 rays × 3 channels.
//
// The stated bound (media/tables/point_light_table.h): each of the two endpoint terms — the in-scatter from an
// endpoint to the range boundary as seen from the eye, L_a = L(0, ∞) and L_b = L(t_max, ∞) — is
// within ε_e of the truth, so |L − L_ref| ≤ ε_e (L_a + L_b) = ε_e κ L_ref, κ = (L_a + L_b)/(L_a − L_b).
// Asserted with ε_e = 1e-5 for the default table (128 samples along ξ × 160 rows) over the whole
// domain (h ∈ [1e-3 R, R), σ_t R ∈ [1e-4, 1e2] per channel);
// rays to beyond the exit have κ = 1, i.e. plain relative error ≤ 1e-5.  A segment that collects
// little of what lies beyond its start (κ ≫ 1) is a difference of two nearly equal terms, for a
// two-lookup scheme whatever the table — such rays are counted and reported, not hidden.
void check_model(int kind, std::uint64_t seed) {
  auto g = test::rng(seed);
  double worst_eps = 0.0, worst_plain_k2 = 0.0, worst_rect = 0.0;
  std::vector<double> ours, rect;  // plain relative errors, for the medians
  int rays = 0, plain_ok = 0, two_blocks = 0;
  for (int cfg = 0; cfg < 25; ++cfg) {
    const Config c = random_config(kind, g);
    const PointLightTable t(c.medium, c.att, c.range);
    ASSERT_LE(rel_err(t.range(), c.R), 1e-14);
    two_blocks += t.blocks() == 2;
    for (int k = 0; k < 40; ++k) {
      const Ray r = random_ray(t, g);
      const Rgb L = t.lookup_inscatter(Rgb(1.0), glm::dvec3(0.0), glm::dvec3(0.0, 0.0, 1.0), glm::dvec3(r.h, 0.0, r.t0), r.t_max);
      const Rgb ref = reference(c, r, r.t_max);
      const Rgb full = std::isinf(r.t_max) ? ref : reference(c, r, kInf);
      ++rays;
      bool all_ok = true;
      for (int ch = 0; ch < 3; ++ch) {
        if (!(ref[ch] > 1e-300)) {  // the segment misses the range sphere
          EXPECT_LE(L[ch], 1e-300);
          continue;
        }
        const double lb = std::max(full[ch] - ref[ch], 0.0);
        const double err = std::abs(L[ch] - ref[ch]);
        const double eps = err / (full[ch] + lb);
        const double kappa = (full[ch] + lb) / ref[ch];
        ours.push_back(err / ref[ch]);
        worst_eps = std::max(worst_eps, eps);
        if (kappa <= 2.0) worst_plain_k2 = std::max(worst_plain_k2, err / ref[ch]);
        all_ok = all_ok && err <= 1e-5 * ref[ch];
        EXPECT_LE(eps, 1e-5) << to_string(c.att.kind) << " cfg " << cfg << " h/R " << r.h / c.R << " t0/R "
                             << r.t0 / c.R << " t_max/R " << r.t_max / c.R << " sigma_t R " << c.medium.sigma_t()[ch] * c.R
                             << " kappa " << kappa;
        if (std::isinf(r.t_max)) {
          EXPECT_LE(err, 1e-5 * ref[ch]) << "kappa = 1: plain relative error";
        }
        if (k < 8) {
          rect.push_back(rel_err(rectangle_rule(c, r, ch), ref[ch]));
          worst_rect = std::max(worst_rect, rect.back());
        }
      }
      plain_ok += all_ok;
    }
  }
  const std::string m(to_string(AttenuationKind(kind)));
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::cout << "[ " << m << " ] rays " << rays << ", worst eps_e " << worst_eps << ", worst plain relative error (kappa <= 2) "
            << worst_plain_k2 << ", rays with plain relative error <= 1e-5: " << plain_ok << "/" << rays
            << ", median " << median(ours) << "; rectangle rule (128 samples on the segment itself) worst "
            << worst_rect << ", median " << median(rect)
            << (kind == 3 ? ", two-block tables " + std::to_string(two_blocks) + "/25" : "") << "\n";
  ::testing::Test::RecordProperty(m + "_worst_eps_e", std::to_string(worst_eps));
  ::testing::Test::RecordProperty(m + "_worst_rectangle_rule", std::to_string(worst_rect));
  EXPECT_GE(rays, 1000);
  // The rectangle rule errs by ~1e-2 and more on these rays even without a table; the table,
  // lookups included, is ≥ 100× better.
  EXPECT_GE(worst_rect, 100.0 * worst_plain_k2);
}

TEST(LightTable, NoneMatchesQuadrature) { check_model(0, 101); }
TEST(LightTable, InverseSquareMatchesQuadrature) { check_model(1, 202); }
TEST(LightTable, PolynomialMatchesQuadrature) { check_model(2, 303); }
TEST(LightTable, InversePolynomialMatchesQuadrature) { check_model(3, 404); }

// ---- The h clamp ----------------------------------------------------------------------------------
// Below h_min the table returns the in-scatter of the parallel ray at distance h_min (same t0,
// same extent): continuous at h_min, finite at h = 0 — where 1/r² diverges — and no NaN.
TEST(LightTable, ClampsHBelowHMin) {
  const Medium m({{PhaseFunction::henyey_greenstein(0.56), Rgb(0.011, 0.013, 0.017)}}, Rgb(0.003));
  for (const Attenuation& att : {Attenuation::inverse_square(), Attenuation::none()}) {
    const PointLightTable t(m, att, 20.0);
    const double hm = t.h_min();
    EXPECT_DOUBLE_EQ(hm, 0.02);
    for (double t0 : {-7.0, 3.0, 15.0, 31.0}) {
      for (double t_max : {5.0, 18.0, kInf}) {
        const Rgb at_min = t.lookup_segment(Rgb(1.0), hm, t0, 0.0, t_max);
        for (double h : {0.0, 1e-9, 0.3 * hm, 0.999 * hm}) {
          const Rgb L = t.lookup_segment(Rgb(1.0), h, t0, 0.0, t_max);
          for (int c = 0; c < 3; ++c) {
            EXPECT_TRUE(std::isfinite(L[c]));
            EXPECT_EQ(L[c], at_min[c]) << "h " << h;
          }
        }
        // …and that is the displaced ray's in-scatter.
        const Rgb ref = compute_point_inscatter_reference(m, att, Rgb(1.0), glm::dvec3(0.0), glm::dvec3(0.0, 0.0, 1.0),
                                                          glm::dvec3(hm, 0.0, t0), t_max, 20.0);
        for (int c = 0; c < 3; ++c) {
          if (ref[c] > 0.0) {
            EXPECT_LE(rel_err(at_min[c], ref[c]), 1e-5) << t0 << " " << t_max;
          }
        }
      }
    }
    // A ray through the light (h = 0 exactly, from the direction API): finite.
    const Rgb L = t.lookup_inscatter(Rgb(1.0), glm::dvec3(0.0), glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(4.0, 0.0, 0.0), kInf);
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(L[c]) && L[c] > 0.0);
  }
  // The reference diverges there for 1/r² (and says so).
  const Rgb inf = compute_point_inscatter_reference(m, Attenuation::inverse_square(), Rgb(1.0), glm::dvec3(0.0),
                                                    glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(4.0, 0.0, 0.0), kInf, 20.0);
  EXPECT_TRUE(std::isinf(inf.r));
}

// A channel without scattering (σ_s,c = 0, here blue) gives exactly 0 and leaves the others alone;
// a vacuum medium gives 0 everywhere.  GameWorks-mode (un-normalised) phases go through unchanged.
TEST(LightTable, ChannelsWithoutScattering) {
  const Medium m({{PhaseFunction::henyey_greenstein(0.61), Rgb(0.021, 0.017, 0.0)}}, Rgb(0.004, 0.0, 0.009),
                 PhaseMode::gameworks);
  const PointLightTable t(m, Attenuation::inverse_polynomial(0.7, 0.05, 0.01, 0.02), 30.0);
  const Config c{m, Attenuation::inverse_polynomial(0.7, 0.05, 0.01, 0.02), 30.0, 30.0, 0.0};
  for (const Ray r : {Ray{0.7, 12.0, kInf}, Ray{5.0, -3.0, 20.0}, Ray{29.0, 40.0, kInf}}) {
    const Rgb L = t.lookup_segment(Rgb(1.0), r.h, r.t0, 0.0, r.t_max);
    const Rgb ref = reference(c, r, r.t_max);
    EXPECT_EQ(L.b, 0.0);
    EXPECT_EQ(ref.b, 0.0);
    EXPECT_LE(rel_err(L.r, ref.r), 1e-5);
    EXPECT_LE(rel_err(L.g, ref.g), 1e-5);
  }
  const PointLightTable vacuum(Medium(), Attenuation::none(), 10.0, {16, 16});
  const Rgb L = vacuum.lookup_segment(Rgb(1.0), 1.0, 3.0, 0.0, kInf);
  EXPECT_EQ(L.r + L.g + L.b, 0.0);
}

// ---- The 1/r² closed form (docs/references.md) -----------------------------------------------
// No extinction (σ = 1e-13 per unit: e^{−σ(t + r)} = 1 to 4e-10 over the chord), isotropic phase:
// L = I σ_s/(4π) ∫ dt/r² = I σ_s/(4π) · 2 atan(X/h)/h over the chord |x| ≤ X = √(R² − h²), half of it
// from the closest approach on; and for the infinite line ∫ dt/r² = π/h — at h = R/1e5 the chord
// misses 2h/(πR) = 6.4e-6 of it.  h_min = 1e-5 R here (η_max = 12.2; the default 1e-3 R gives 7.6).
TEST(LightTable, InverseSquareClosedForm) {
  const double sigma = 1e-13;
  const Medium m({{PhaseFunction::isotropic(), Rgb(sigma)}}, Rgb(0.0));
  const double R = 1e3;
  const PointLightTable t(m, Attenuation::inverse_square(), R, {128, 128, 1e-5 * R});
  const double k = sigma / (4.0 * MEDIA_PI);
  for (double h : {1e-2, 0.037, 0.37, 11.0, 250.0, 900.0, 999.0}) {
    const double X = std::sqrt(R * R - h * h);
    const double L = t.lookup_segment(Rgb(1.0), h, 2.0 * R, 0.0, kInf).g;  // eye outside, whole chord
    EXPECT_LE(rel_err(L / k, 2.0 * std::atan(X / h) / h), 1e-5) << h;
    const double half = t.lookup_segment(Rgb(1.0), h, 0.0, 0.0, kInf).g;  // eye at the closest approach
    EXPECT_LE(rel_err(half / k, std::atan(X / h) / h), 1e-5) << h;
  }
  const double h = 1e-5 * R;
  EXPECT_LE(rel_err(t.lookup_segment(Rgb(1.0), h, 2.0 * R, 0.0, kInf).g / k, MEDIA_PI / h), 1e-5);
}

// Optically thick, the light behind the eye (docs/design.md §4.3's trap: e^{−σ_t t0} would overflow
// and the prefix difference cancel): σ_t R = 1e2 and 3e2, t0 down to −5R; the values underflow
// gracefully to tiny positive numbers, never Inf/NaN, and stay within the bound.
TEST(LightTable, ThickMediaAndLightBehind) {
  for (double tau : {1e2, 3e2}) {
    const double R = 4.0;
    const Medium m({{PhaseFunction::henyey_greenstein(-0.43), Rgb(0.7 * tau / R)}}, Rgb(0.3 * tau / R));
    const PointLightTable t(m, Attenuation::inverse_square(), R);
    for (double t0 : {-5.0 * R, -0.99 * R, -0.5 * R, 0.2 * R}) {
      for (double h : {0.01, 0.5, 3.9}) {
        const Ray r{h, t0, kInf};
        const Rgb L = t.lookup_segment(Rgb(1.0), h, t0, 0.0, kInf);
        const Config c{m, Attenuation::inverse_square(), R, R, tau};
        const Rgb ref = reference(c, r, kInf);
        for (int ch = 0; ch < 3; ++ch) {
          EXPECT_TRUE(std::isfinite(L[ch]));
          if (ref[ch] > 1e-290) {
            EXPECT_LE(rel_err(L[ch], ref[ch]), 1e-5) << tau << " " << t0 << " " << h;
          }
        }
      }
    }
  }
}

// Rays passing just inside the inverse polynomial's clamp radius r1 (the two-block table's inner
// rows next to h = r1, where the middle piece |x| < √(r1² − h²) is a sliver): the inner block's
// first row (ρ = 0) once carried NaN coefficients there (a 0/0 of the degenerate piece) that every
// such ray's row stencil read.  Finite and within the table's accuracy now.
TEST(LightTable, RaysGrazingTheClampRadius) {
  const Medium m({{PhaseFunction::henyey_greenstein(0.9), Rgb(0.03, 0.15, 0.6)},
                  {PhaseFunction::mie_hazy(), Rgb(0.01, 0.02, 0.2)}},
                 Rgb(0.01, 0.03, 0.2));
  const Attenuation att = Attenuation::inverse_polynomial(0.2, 0.3, 0.1, 0.05);
  const PointLightTable t(m, att, 16.0);
  ASSERT_EQ(t.blocks(), 2);
  const double r1 = t.kink_radius();
  int n = 0;
  double worst = 0.0;
  for (double f : {1e-6, 1e-4, 1e-3, 4e-3, 1e-2}) {
    const double h = r1 * (1.0 - f), K = std::sqrt((r1 - h) * (r1 + h));
    for (double t0 : {-3.0, 0.5, 9.0}) {
      for (double xa : {-1.5 * K, -0.5 * K, 0.0, 0.7 * K}) {
        for (double xb : {0.9 * K, 3.0 * K, 20.0}) {
          if (!(xb > xa)) continue;
          const Rgb L = t.lookup_segment(Rgb(1.0), h, t0, t0 + xa, t0 + xb);
          const glm::dvec3 o(0.0), v(1.0, 0.0, 0.0), P(t0, h, 0.0);
          const Rgb ref = compute_point_inscatter_reference(m, att, Rgb(1.0), o + (t0 + xa) * v, v, P, xb - xa, 16.0);
          for (int c = 0; c < 3; ++c) {
            // The reference starts its weights e^{−σ_t t} at t0 + x_a: shift them back.
            const double r = ref[c] * std::exp(-m.sigma_t()[c] * (t0 + xa));
            ASSERT_TRUE(std::isfinite(L[c])) << f << " " << t0 << " " << xa << " " << xb;
            // Relative to L_a, the in-scatter from x_a to the exit (the endpoint term's scale).
            // Measured ≤ 3.8e-5 (above the table's 5.2e-6 elsewhere: x_a just before the kink
            // in the thicker channels, where T(kink) is interpolated across rows whose
            // log T(kink) turns fast as h → r1) — a limit of the table, not of the lookup.
            const Rgb la = t.lookup_segment(Rgb(1.0), h, t0, t0 + xa, HUGE_VAL);
            const double e = std::abs(L[c] - r) / la[c];
            worst = std::max(worst, e);
            EXPECT_LE(e, 1e-4) << f << " " << t0 << " " << xa << " " << xb << " c" << c;
            ++n;
          }
        }
      }
    }
  }
  EXPECT_GT(n, 300);
  std::printf("[ grazing r1 ] %d channel values, worst |L - ref| / L_a %.3g\n", n, worst);
}

}  // namespace
}  // namespace media
