// SPDX-License-Identifier: Apache-2.0
// Phase functions: normalisation, mean cosine, identities, published values (docs/references.md).
#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "media/gpu_structs.h"
#include "media/phase.h"
#include "test_util.h"

namespace media {
namespace {

using test::rel_err;
using test::sphere_integral;

struct Case {
  std::string name;
  PhaseFunction phase;
};

std::vector<Case> all_cases() {
  std::vector<Case> c = {
      {"isotropic", PhaseFunction::isotropic()},
      {"rayleigh", PhaseFunction::rayleigh()},
      {"hg_0.37", PhaseFunction::henyey_greenstein(0.37)},
      {"hg_-0.63", PhaseFunction::henyey_greenstein(-0.63)},
      {"hg_0.95", PhaseFunction::henyey_greenstein(0.95)},
      {"hg_-0.95", PhaseFunction::henyey_greenstein(-0.95)},
      {"cs_0.8", PhaseFunction::cornette_shanks(0.8)},
      {"cs_-0.41", PhaseFunction::cornette_shanks(-0.41)},
      {"draine_0.6_5", PhaseFunction::draine(0.6, 5.0)},
      {"draine_-0.27_2.3", PhaseFunction::draine(-0.27, 2.3)},
      {"draine_0.93_250", PhaseFunction::draine(0.93, 250.0)},
      {"mie_hazy", PhaseFunction::mie_hazy()},
      {"mie_murky", PhaseFunction::mie_murky()},
  };
  for (double d : {0.05, 0.7, 2.3, 5.0, 12.5, 37.0, 50.0}) {
    c.push_back({"jd_" + std::to_string(d), PhaseFunction::jendersie_deon(d)});
  }
  return c;
}

// Adaptive GK in double with rel_tol 1e-12 on 6 sub-ranges (the QUADPACK error estimate is
// pessimistic: the true error is far below it, and compensated summation keeps rounding ≤ 1e-15).
// 1e-10 (the required bar) leaves two orders of margin over the estimate itself, so a failure
// means a wrong normalisation constant, not numerics.
TEST(Phase, NormalisedOverSphere) {
  for (const Case& c : all_cases()) {
    const double integral = sphere_integral([&](double mu) { return c.phase.evaluate(mu); });
    EXPECT_NEAR(integral, 1.0, 1e-10) << c.name;
  }
}

TEST(Phase, MeanCosineMatchesClosedForm) {
  for (const Case& c : all_cases()) {
    const double mc = sphere_integral([&](double mu) { return mu * c.phase.evaluate(mu); });
    EXPECT_NEAR(mc, c.phase.mean_cosine(), 1e-10) << c.name;
  }
}

TEST(Phase, MeanCosinePublishedValues) {
  // docs/references.md: HG mean cosine is g; Cornette–Shanks 0.8436363636 at g = 0.8; Draine
  // 0.7324137931 at g = 0.6, α = 5; Mie-Hazy 2/5 and Mie-Murky 8/17 exactly.  Published to 10
  // digits, so 1e-10 absolute.
  EXPECT_NEAR(PhaseFunction::henyey_greenstein(-0.3).mean_cosine(), -0.3, 0.0);
  EXPECT_NEAR(PhaseFunction::cornette_shanks(0.8).mean_cosine(), 0.8436363636, 1e-10);
  EXPECT_NEAR(PhaseFunction::draine(0.6, 5.0).mean_cosine(), 0.7324137931, 1e-10);
  const double hazy = sphere_integral([](double mu) { return mu * kernels::phase_mie_hazy(mu); });
  const double murky = sphere_integral([](double mu) { return mu * kernels::phase_mie_murky(mu); });
  EXPECT_NEAR(hazy, 0.4, 1e-12);
  EXPECT_NEAR(murky, 8.0 / 17.0, 1e-12);
}

TEST(Phase, PublishedValues) {
  // docs/references.md values are given to 9–10 significant digits: relative 1e-9.
  EXPECT_LT(rel_err(kernels::phase_hg(1.0, 0.8), 3.58098622), 1e-8);
  EXPECT_LT(rel_err(kernels::phase_hg(0.0, 0.8), 0.01364039242), 1e-9);
  EXPECT_LT(rel_err(kernels::phase_hg(-1.0, 0.8), 0.004912189602), 1e-9);
  EXPECT_LT(rel_err(kernels::phase_hg(1.0, -0.3), 0.03296108289), 1e-9);
  EXPECT_LT(rel_err(kernels::phase_mie_hazy(1.0), 0.3978873577), 1e-9);
  EXPECT_LT(rel_err(kernels::phase_mie_murky(1.0), 1.352817016), 1e-9);
  EXPECT_LT(rel_err(kernels::phase_isotropic(0.3), 1.0 / (4.0 * MEDIA_PI)), 1e-16);
  EXPECT_LT(rel_err(kernels::phase_rayleigh(1.0), 6.0 / (16.0 * MEDIA_PI)), 1e-15);
}

TEST(Phase, Identities) {
  // Exact algebraic identities: the only error is double rounding in a handful of operations,
  // so 1e-14 relative.
  for (double mu = -1.0; mu <= 1.0; mu += 0.0371) {
    for (double g : {-0.83, -0.2, 0.0, 0.37, 0.91}) {
      EXPECT_LT(rel_err(kernels::phase_draine(mu, g, 1.0), kernels::phase_cornette_shanks(mu, g)), 1e-14);
      EXPECT_LT(rel_err(kernels::phase_draine(mu, g, 0.0), kernels::phase_hg(mu, g)), 1e-14);
    }
    EXPECT_LT(rel_err(kernels::phase_draine(mu, 0.0, 1.0), kernels::phase_rayleigh(mu)), 1e-14);
    EXPECT_LT(rel_err(kernels::phase_hg(mu, 0.0), kernels::phase_isotropic(mu)), 1e-15);
  }
}

TEST(Phase, HgForwardPeakKeepsPrecision) {
  // At μ = 1 the stable base (1 − g)² is exact, so p(1) = (1 + g)/(4π (1 − g)²) to rounding even
  // for g = 0.9999, where the naive 1 + g² − 2g loses ~8 digits.
  for (double g : {0.9, 0.999, 0.9999}) {
    const double want = (1.0 + g) / (4.0 * MEDIA_PI * (1.0 - g) * (1.0 - g));
    EXPECT_LT(rel_err(kernels::phase_hg(1.0, g), want), 1e-14) << g;
  }
}

TEST(Phase, FloatMatchesDouble) {
  // The float instantiation of the same source: inputs are exact in float (chosen on a binary
  // grid), so only float rounding in ~10 operations and sqrt remains: ≤ 1e-6 relative for
  // |g| ≤ 0.9, where the condition number of b^{-3/2} w.r.t. its inputs is ≤ ~30.
  for (float mu = -1.0f; mu <= 1.0f; mu += 0.0625f) {
    for (float g : {-0.875f, -0.25f, 0.375f, 0.875f}) {
      EXPECT_LT(rel_err(kernels::phase_hg<float>(mu, g), kernels::phase_hg<double>(mu, g)), 2e-6);
      EXPECT_LT(rel_err(kernels::phase_draine<float>(mu, g, 2.5f), kernels::phase_draine<double>(mu, g, 2.5)), 2e-6);
    }
    EXPECT_LT(rel_err(kernels::phase_mie_murky<float>(mu), kernels::phase_mie_murky<double>(mu)), 2e-6);
  }
}

TEST(Phase, GameworksShapesHaveStatedSphereIntegrals) {
  const std::vector<PhaseFunction> five = {PhaseFunction::isotropic(), PhaseFunction::rayleigh(),
                                           PhaseFunction::henyey_greenstein(0.57),
                                           PhaseFunction::mie_hazy(), PhaseFunction::mie_murky()};
  for (const PhaseFunction& p : five) {
    ASSERT_TRUE(p.has_gameworks_shape());
    const double i = sphere_integral([&](double mu) { return p.evaluate(mu, PhaseMode::gameworks); });
    EXPECT_LT(rel_err(i, p.sphere_integral(PhaseMode::gameworks)), 1e-12) << to_string(p.type);
    EXPECT_GT(std::abs(i - 1.0), 1.0) << "gameworks shapes are not normalised";
  }
  EXPECT_FALSE(PhaseFunction::draine(0.5, 1.0).has_gameworks_shape());
}

TEST(Phase, JendersieDeonParametersInRange) {
  // The fitted parameters must stay physical across the whole (0, 50] µm domain.
  for (double d = 0.01; d <= 50.0; d *= 1.07) {
    double ghg, gd, a, w;
    kernels::jendersie_deon_params(d, ghg, gd, a, w);
    EXPECT_GT(ghg, -1.0) << d;
    EXPECT_LT(ghg, 1.0) << d;
    EXPECT_GT(gd, -1.0) << d;
    EXPECT_LT(gd, 1.0) << d;
    EXPECT_GE(a, 0.0) << d;
    EXPECT_GE(w, 0.0) << d;
    EXPECT_LE(w, 1.0) << d;
  }
  // The 5–50 µm branch is the published closed form: spot-check d = 10 against it by hand.
  double ghg, gd, a, w;
  kernels::jendersie_deon_params(10.0, ghg, gd, a, w);
  EXPECT_NEAR(ghg, std::exp(-0.0990567 / (10.0 - 1.67154)), 1e-15);
  EXPECT_NEAR(gd, std::exp(-2.20679 / (10.0 + 3.91029) - 0.428934), 1e-15);
  EXPECT_NEAR(a, std::exp(3.62489 - 8.29288 / (10.0 + 5.52825)), 1e-13);
  EXPECT_NEAR(w, std::exp(-0.599085 / (10.0 - 0.641583) - 0.665888), 1e-15);
}

TEST(Phase, Tabulated) {
  // A tabulated HG(0.41) on 401 points with an arbitrary scale: normalised exactly (for the
  // interpolant), its mean cosine equals the quadrature of the interpolant, and it approximates
  // HG within the linear-interpolation error h²/8 max|p''| (h = 0.005, |p''| ≤ ~40 → 1.3e-4).
  std::vector<double> mu, v;
  for (int j = 0; j <= 400; ++j) {
    mu.push_back(-1.0 + 2.0 * j / 400.0);
    v.push_back(7.5 * kernels::phase_hg(mu.back(), 0.41));
  }
  mu.back() = 1.0;
  const TabulatedPhase t(mu, v);
  EXPECT_NEAR(sphere_integral([&](double m) { return t.evaluate(m); }), 1.0, 1e-10);
  EXPECT_NEAR(sphere_integral([&](double m) { return m * t.evaluate(m); }), t.mean_cosine(), 1e-10);
  EXPECT_NEAR(t.mean_cosine(), 0.41, 1e-4);
  for (double m = -1.0; m <= 1.0; m += 0.013) {
    EXPECT_LT(std::abs(t.evaluate(m) - kernels::phase_hg(m, 0.41)), 2e-4) << m;
  }
}

// ---- the table of phase types (phase_types.h) -----------------------------------------------------

TEST(PhaseTypes, OneRowPerEnumeratorInOrderWithUniqueNames) {
  ASSERT_EQ(phase_types().size(), std::size_t(PhaseType::tabulated) + 1);
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < phase_types().size(); ++i) {
    const PhaseTypeInfo& r = phase_types()[i];
    EXPECT_EQ(r.type, PhaseType(i));
    EXPECT_TRUE(names.insert(r.name).second) << r.name;
    EXPECT_EQ(to_string(r.type), r.name);
    EXPECT_EQ(phase_type_from_string(r.name), r.type);
    // Each row samples one way: an exact inverse or a mixture.
    EXPECT_NE(r.sample == nullptr, r.mixture == nullptr) << r.name;
  }
  EXPECT_EQ(phase_type_from_string("hg"), std::nullopt);
  EXPECT_EQ(to_string(PhaseType(99)), "unknown");
}

// The GLSL calls, written out by hand from include/media/kernels/phase.h's signatures.
TEST(PhaseTypes, GlslCallsInBothModes) {
  const std::vector<std::pair<PhaseFunction, std::array<const char*, 2>>> want = {
      {PhaseFunction::isotropic(), {"phase_isotropic(mu)", "phase_gameworks_isotropic(mu)"}},
      {PhaseFunction::rayleigh(), {"phase_rayleigh(mu)", "phase_gameworks_rayleigh(mu)"}},
      {PhaseFunction::henyey_greenstein(0.3), {"phase_hg(mu, t_g)", "phase_gameworks_hg(mu, t_g)"}},
      {PhaseFunction::cornette_shanks(0.3), {"phase_cornette_shanks(mu, t_g)", "phase_cornette_shanks(mu, t_g)"}},
      {PhaseFunction::draine(0.3, 1.0), {"phase_draine(mu, t_g, t_alpha)", "phase_draine(mu, t_g, t_alpha)"}},
      {PhaseFunction::mie_hazy(), {"phase_mie_hazy(mu)", "phase_gameworks_mie_hazy(mu)"}},
      {PhaseFunction::mie_murky(), {"phase_mie_murky(mu)", "phase_gameworks_mie_murky(mu)"}},
      {PhaseFunction::jendersie_deon(10.0),
       {"phase_jendersie_deon(mu, t_diameter_um)", "phase_jendersie_deon(mu, t_diameter_um)"}},
  };
  for (const auto& [p, calls] : want) {
    EXPECT_EQ(glsl_phase_call(p, PhaseMode::physical, "t"), calls[0]);
    EXPECT_EQ(glsl_phase_call(p, PhaseMode::gameworks, "t"), calls[1]);
  }
  const auto tab = std::make_shared<TabulatedPhase>(std::vector<double>{-1.0, 1.0}, std::vector<double>{1.0, 1.0});
  EXPECT_EQ(glsl_phase_call(PhaseFunction::tabulated(tab), PhaseMode::physical, "t"), "");
}

// x rounded to float and back.  Through a volatile: GCC 12's SLP vectoriser (-O3) dropped the
// rounding of the pair double(float(g)), double(float(alpha)) written inline here (hg_0.37 kept
// its double g; -O0 and -fno-tree-slp-vectorize round it).
double to_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

// The GPU encoding (gpu_structs.h MEDIA_GPU_PHASE_*), evaluated by phase_term_evaluate in double,
// is the phase with its parameters rounded to float: the same kernel on the same double inputs,
// so equal to the last bit.  Jendersie–d'Eon: the four fitted parameters, fitted in double.
TEST(PhaseTypes, GpuEncodingIsThePhaseWithFloatParameters) {
  for (const Case& c : all_cases()) {
    for (PhaseMode mode : {PhaseMode::physical, PhaseMode::gameworks}) {
      if (mode == PhaseMode::gameworks && !c.phase.has_gameworks_shape()) continue;
      const auto e = gpu_phase_encoding(c.phase, mode);
      ASSERT_TRUE(e) << c.name;
      if (c.phase.type == PhaseType::jendersie_deon) {
        double ghg, gd, a, w;
        kernels::jendersie_deon_params(c.phase.diameter_um, ghg, gd, a, w);
        EXPECT_EQ(e->id, MEDIA_GPU_PHASE_HG_DRAINE_MIX);
        EXPECT_EQ(e->params, (std::array<float, 4>{float(ghg), float(gd), float(a), float(w)})) << c.name;
        continue;
      }
      PhaseFunction rounded = c.phase;
      rounded.g = to_float(c.phase.g);
      rounded.alpha = to_float(c.phase.alpha);
      for (double mu = -1.0; mu <= 1.0; mu += 0.125) {
        const double gpu = kernels::phase_term_evaluate<double>(e->id, e->params[0], e->params[1], e->params[2],
                                                                e->params[3], mu);
        EXPECT_EQ(gpu, rounded.evaluate(mu, mode)) << c.name << " mu " << mu << " mode " << int(mode);
      }
    }
  }
  const auto tab = std::make_shared<TabulatedPhase>(std::vector<double>{-1.0, 1.0}, std::vector<double>{1.0, 1.0});
  EXPECT_FALSE(gpu_phase_encoding(PhaseFunction::tabulated(tab), PhaseMode::physical));
}

// Each row's parameters are checked under their own names, with the messages of the ranges.
TEST(PhaseTypes, ValidateNamesEachParameter) {
  const auto field_of = [](const PhaseFunction& p) -> std::string {
    try {
      p.validate("t");
    } catch (const ValidationError& e) {
      return e.field() + " | " + e.what();
    }
    return "valid";
  };
  EXPECT_EQ(field_of(PhaseFunction::henyey_greenstein(0.5)), "valid");
  EXPECT_EQ(field_of(PhaseFunction::henyey_greenstein(1.0)).substr(0, 5), "t.g |");
  EXPECT_EQ(field_of(PhaseFunction::cornette_shanks(-1.0)).substr(0, 5), "t.g |");
  EXPECT_EQ(field_of(PhaseFunction::draine(2.0, -1.0)).substr(0, 5), "t.g |");  // g is checked first
  EXPECT_EQ(field_of(PhaseFunction::draine(0.2, -1.0)).substr(0, 9), "t.alpha |");
  const std::string d = field_of(PhaseFunction::jendersie_deon(0.0));
  EXPECT_EQ(d.substr(0, 15), "t.diameter_um |");
  EXPECT_NE(d.find("must lie in (0, 50] µm (the fitted range)"), std::string::npos) << d;
  EXPECT_EQ(field_of(PhaseFunction::tabulated(nullptr)).substr(0, 9), "t.table |");
  EXPECT_EQ(field_of(PhaseFunction::mie_murky()), "valid");
}

}  // namespace
}  // namespace media
