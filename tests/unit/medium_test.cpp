// SPDX-License-Identifier: Apache-2.0
// Medium construction and validation, presets, the artist mapping, the GPU form (gpu_medium.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "media/artist.h"
#include "media/gpu_medium.h"
#include "media/medium.h"
#include "media/tables/medium_lut.h"
#include "media/presets.h"
#include "test_util.h"

namespace media {
namespace {

using test::rel_err;

// Expects `f` to throw ValidationError whose field() is `field`.
template <class F>
void expect_field(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no error for " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Medium, CoefficientsAndEffectivePhase) {
  const Medium m({{PhaseFunction::henyey_greenstein(0.6), Rgb(0.01, 0.02, 0.0)},
                  {PhaseFunction::rayleigh(), Rgb(0.03, 0.0, 0.0)}},
                 Rgb(0.005, 0.001, 0.0));
  EXPECT_EQ(m.sigma_s(), Rgb(0.04, 0.02, 0.0));
  EXPECT_EQ(m.sigma_t(), Rgb(0.045, 0.021, 0.0));
  EXPECT_LT(rel_err(m.albedo().r, 0.04 / 0.045), 1e-15);
  EXPECT_EQ(m.albedo().b, 0.0);
  const double mu = -0.37;
  const Rgb p = m.phase(mu);
  EXPECT_LT(rel_err(p.r, (0.01 * kernels::phase_hg(mu, 0.6) + 0.03 * kernels::phase_rayleigh(mu)) / 0.04), 1e-15);
  EXPECT_LT(rel_err(p.g, kernels::phase_hg(mu, 0.6)), 1e-15);
  // σ_s,b = 0: equal-weight average of the shapes, finite.
  EXPECT_TRUE(std::isfinite(p.b));
  EXPECT_LT(rel_err(m.mean_cosine().r, 0.01 * 0.6 / 0.04), 1e-15);
  // Any number of terms.
  std::vector<PhaseTerm> many;
  for (int i = 0; i < 9; ++i) many.push_back({PhaseFunction::henyey_greenstein(-0.8 + 0.2 * i), Rgb(0.001)});
  EXPECT_EQ(Medium(many, Rgb(0.0)).terms().size(), 9u);
}

TEST(Medium, RejectsBadParametersNamingTheField) {
  const double nan = std::nan("");
  auto hg = [](double g, Rgb s) { return PhaseTerm{PhaseFunction::henyey_greenstein(g), s}; };
  expect_field([&] { Medium({hg(0.5, Rgb(nan, 0, 0))}, Rgb(0)); }, "terms[0].sigma_s.r");
  expect_field([&] { Medium({hg(0.5, Rgb(0.1)), hg(0.5, Rgb(0, -1e-3, 0))}, Rgb(0)); }, "terms[1].sigma_s.g");
  expect_field([&] { Medium({hg(1.0, Rgb(0.1))}, Rgb(0)); }, "terms[0].g");
  expect_field([&] { Medium({hg(-1.0, Rgb(0.1))}, Rgb(0)); }, "terms[0].g");
  expect_field([&] { Medium({hg(nan, Rgb(0.1))}, Rgb(0)); }, "terms[0].g");
  expect_field([&] { Medium({}, Rgb(0, 0, -1)); }, "absorption.b");
  expect_field([&] { Medium({}, Rgb(0, HUGE_VAL, 0)); }, "absorption.g");
  expect_field([&] { Medium({{PhaseFunction::draine(0.2, -1.0), Rgb(0.1)}}, Rgb(0)); }, "terms[0].alpha");
  expect_field([&] { Medium({{PhaseFunction::cornette_shanks(1.5), Rgb(0.1)}}, Rgb(0)); }, "terms[0].g");
  expect_field([&] { Medium({{PhaseFunction::jendersie_deon(0.0), Rgb(0.1)}}, Rgb(0)); }, "terms[0].diameter_um");
  expect_field([&] { Medium({{PhaseFunction::jendersie_deon(60.0), Rgb(0.1)}}, Rgb(0)); }, "terms[0].diameter_um");
  expect_field([&] { Medium({{PhaseFunction::tabulated(nullptr), Rgb(0.1)}}, Rgb(0)); }, "terms[0].table");
  expect_field([&] { Medium({{PhaseFunction::draine(0.2, 1.0), Rgb(0.1)}}, Rgb(0), PhaseMode::gameworks); },
               "terms[0].type");
}

TEST(Medium, RejectsBadTables) {
  expect_field([] { TabulatedPhase({-1.0}, {1.0}); }, "table.mu.size");
  expect_field([] { TabulatedPhase({-1.0, 1.0}, {1.0}); }, "table.value.size");
  expect_field([] { TabulatedPhase({-0.9, 1.0}, {1.0, 1.0}); }, "table.mu[0]");
  expect_field([] { TabulatedPhase({-1.0, 0.9}, {1.0, 1.0}); }, "table.mu[last]");
  expect_field([] { TabulatedPhase({-1.0, 0.2, 0.1, 1.0}, {1, 1, 1, 1}); }, "table.mu[2]");
  expect_field([] { TabulatedPhase({-1.0, 0.0, 1.0}, {1, -1, 1}); }, "table.value[1]");
  expect_field([] { TabulatedPhase({-1.0, 0.0, 1.0}, {1, std::nan(""), 1}); }, "table.value[1]");
  expect_field([] { TabulatedPhase({-1.0, 0.0, 1.0}, {0, 0, 0}); }, "table.value");
}

TEST(Presets, PublishedRayleighCoefficients) {
  // docs/references.md (Bruneton 2017): 5.802339e-6, 1.355776e-5, 3.310001e-5 m⁻¹, 680/550/440 nm,
  // given to 7 digits.
  const Medium air = presets::clear_air();
  EXPECT_LT(rel_err(air.sigma_s().r, 5.802339e-6), 1e-6);
  EXPECT_LT(rel_err(air.sigma_s().g, 1.355776e-5), 1e-6);
  EXPECT_LT(rel_err(air.sigma_s().b, 3.310001e-5), 1e-6);
  EXPECT_EQ(air.absorption(), Rgb(0.0));
  // Length units: kilometres multiply the per-metre coefficients by 1000.
  EXPECT_LT(rel_err(presets::clear_air(1.0, 1000.0).sigma_s().g, 1.355776e-2), 1e-6);
  // The GameWorks ratios 0.596 : 1.324 : 3.310.
  const Rgb gw = presets::gameworks_air().sigma_s();
  EXPECT_LT(rel_err(gw.r / gw.b, 0.596 / 3.310), 1e-14);
  EXPECT_LT(rel_err(gw.g / gw.b, 1.324 / 3.310), 1e-14);
}

TEST(Presets, VisibilityFollowsKoschmieder) {
  for (double v : {120.0, 250.0, 1000.0}) {
    const Medium f = presets::fog(v, 15.0);
    EXPECT_LT(rel_err(3.912 / f.sigma_t().g, v), 1e-14);
    EXPECT_EQ(f.albedo(), Rgb(1.0));
  }
  const Medium h = presets::haze(8000.0);
  // Aerosol extinction 3.912/V plus Rayleigh air.
  EXPECT_LT(rel_err(h.sigma_t().g, 3.912 / 8000.0 + presets::rayleigh_sea_level_per_m(550.0)), 1e-14);
  for (const std::string& n : presets::names()) {
    const auto m = presets::by_name(n);
    ASSERT_TRUE(m.has_value()) << n;
    EXPECT_EQ(m->name(), n);
    EXPECT_GT(m->sigma_t().g, 0.0) << n;
  }
  EXPECT_FALSE(presets::by_name("nope").has_value());
  expect_field([] { presets::fog(-1.0); }, "visibility_m");
}

TEST(Artist, RoundTripIsExact) {
  // medium → artist → medium reproduces every coefficient to rounding (a few ulp).
  std::vector<Medium> media = {presets::haze(), presets::fog(), presets::clear_air(),
                               presets::gameworks_murky()};
  for (const Medium& m : media) {
    const Medium back = medium_from_artist(artist_from_medium(m));
    ASSERT_EQ(back.terms().size(), m.terms().size());
    for (int c = 0; c < 3; ++c) {
      EXPECT_LT(rel_err(back.sigma_t()[c], m.sigma_t()[c]), 1e-14) << m.name();
      EXPECT_LT(rel_err(back.sigma_s()[c], m.sigma_s()[c]), 1e-14) << m.name();
      for (std::size_t i = 0; i < m.terms().size(); ++i) {
        EXPECT_LT(rel_err(back.terms()[i].sigma_s[c], m.terms()[i].sigma_s[c]), 1e-14) << m.name();
      }
    }
  }
}

TEST(Artist, VisibilityTintAlbedo) {
  ArtistMedium a;
  a.visibility = 300.0;
  a.tint = Rgb(1.0, 1.1, 1.3);
  a.albedo = Rgb(0.95, 0.9, 0.8);
  const Medium m = medium_from_artist(a);
  EXPECT_LT(rel_err(presets::koschmieder_constant / luminance(m.sigma_t()), 300.0), 1e-14);
  EXPECT_LT(rel_err(m.sigma_t().b / m.sigma_t().r, 1.3), 1e-14);
  EXPECT_LT(rel_err(m.albedo().b, 0.8), 1e-14);
  a.albedo = Rgb(0.5, 1.2, 0.5);
  expect_field([&] { medium_from_artist(a); }, "albedo.g");
  a.albedo = Rgb(0.5);
  a.visibility = 0.0;
  expect_field([&] { medium_from_artist(a); }, "visibility");
}

// ---- Medium -> GpuMedium (gpu_medium.h) ----------------------------------------------------------

glm::vec4 v4(const Rgb& c, float w) { return {float(c.r), float(c.g), float(c.b), w}; }

// Every GPU type id and parameter slot, written out from gpu_structs.h's MEDIA_GPU_PHASE_* comments.
TEST(GpuMedium, EncodesEveryTermAndTheTable) {
  const double d = 10.0;
  double ghg, gd, a, w;
  kernels::jendersie_deon_params(d, ghg, gd, a, w);
  const Medium m({{PhaseFunction::isotropic(), Rgb(1e-3)},
                  {PhaseFunction::rayleigh(), Rgb(2e-3, 3e-3, 4e-3)},
                  {PhaseFunction::henyey_greenstein(0.6), Rgb(5e-3)},
                  {PhaseFunction::cornette_shanks(-0.3), Rgb(6e-3)},
                  {PhaseFunction::draine(0.3, 0.7), Rgb(7e-3)},
                  {PhaseFunction::mie_hazy(), Rgb(8e-3)},
                  {PhaseFunction::mie_murky(), Rgb(9e-3)},
                  {PhaseFunction::jendersie_deon(d), Rgb(1e-2)}},
                 Rgb(1e-4, 2e-4, 3e-4));
  const std::array<int, 8> ids = {0, 1, 2, 3, 4, 5, 6, 7};
  const std::array<glm::vec4, 8> params = {glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(0.6f, 0, 0, 0),
                                           glm::vec4(-0.3f, 0, 0, 0), glm::vec4(0.3f, 0.7f, 0, 0), glm::vec4(0.0f),
                                           glm::vec4(0.0f), glm::vec4(float(ghg), float(gd), float(a), float(w))};
  const auto g = gpu_medium_from(m, std::nullopt, 0);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g.value().sigma_t, v4(m.sigma_t(), 0.0f));
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(g.value().term_sigma_s[i], v4(m.terms()[i].sigma_s, float(ids[i]))) << i;
    EXPECT_EQ(g.value().term_params[i], params[i]) << i;
  }
  // No table: zero shape, no table layers; terms and RGBA groups as the kernels count them.
  EXPECT_EQ(g.value().lut_shape, glm::vec4(0.0f));
  EXPECT_EQ(g.value().lut_layout, glm::ivec4(8, 0, 2, 0));
  const auto t = gpu_medium_from(m, GpuTableShape{0.25, 0.5, 64, 32, 3}, MEDIA_GPU_LUT_MANUAL_BILINEAR);
  ASSERT_TRUE(t);
  EXPECT_EQ(t.value().lut_shape, glm::vec4(0.25f, 0.5f, 64.0f, 32.0f));
  EXPECT_EQ(t.value().lut_layout, glm::ivec4(8, 3, 2, MEDIA_GPU_LUT_MANUAL_BILINEAR));
}

TEST(GpuMedium, GameworksIdsAndTheVacuumsNeutralTable) {
  const Medium gw({{PhaseFunction::isotropic(), Rgb(1e-3)},
                   {PhaseFunction::rayleigh(), Rgb(1e-3)},
                   {PhaseFunction::henyey_greenstein(-0.5), Rgb(1e-3)},
                   {PhaseFunction::mie_hazy(), Rgb(1e-3)},
                   {PhaseFunction::mie_murky(), Rgb(1e-3)}},
                  Rgb(0.0), PhaseMode::gameworks);
  const auto g = gpu_medium_from(gw, std::nullopt, 0);
  ASSERT_TRUE(g);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(g.value().term_sigma_s[i].w, float(8 + i)) << i;
  EXPECT_EQ(g.value().term_params[2], glm::vec4(-0.5f, 0, 0, 0));
  // A medium uploaded without a table gets the neutral shape (one texel, one layer).
  const auto v = gpu_medium_from(Medium({}, Rgb(0.5)), GpuTableShape{}, MEDIA_GPU_LUT_MANUAL_BILINEAR);
  ASSERT_TRUE(v);
  EXPECT_EQ(v.value().sigma_t, glm::vec4(0.5f, 0.5f, 0.5f, 0.0f));
  EXPECT_EQ(v.value().lut_shape, glm::vec4(1.0f));
  EXPECT_EQ(v.value().lut_layout, glm::ivec4(0, 1, 0, MEDIA_GPU_LUT_MANUAL_BILINEAR));
}

TEST(GpuMedium, RefusesWhatTheGpuCannotHoldNamingTheField) {
  const auto nine = gpu_medium_from(Medium(std::vector<PhaseTerm>(9, {PhaseFunction::isotropic(), Rgb(1e-3)}), Rgb(0.0)),
                                    std::nullopt, 0, "lut.medium");
  ASSERT_FALSE(nine);
  EXPECT_EQ(nine.error().code, ErrorCode::unsupported);
  EXPECT_EQ(nine.error().message, "lut.medium.terms: 9 terms (at most 8 on the GPU)");
  const auto tab = std::make_shared<TabulatedPhase>(std::vector<double>{-1.0, 1.0}, std::vector<double>{1.0, 2.0});
  const auto t = gpu_medium_from(
      Medium({{PhaseFunction::rayleigh(), Rgb(1e-3)}, {PhaseFunction::tabulated(tab), Rgb(1e-3)}}, Rgb(0.0)),
      std::nullopt, 0);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().code, ErrorCode::unsupported);
  EXPECT_EQ(t.error().message, "medium.terms[1].phase: tabulated has no GPU form");
}

// phase_peak_width is MediumLut's peak-sizing rule per term: the least over a medium's terms,
// clamped as MediumLut clamps it, is MediumLut's width for every type, both directions.
TEST(PhaseTypes, PeakWidthPerTermIsMediumLutsRule) {
  const auto tab = std::make_shared<TabulatedPhase>(std::vector<double>{-1.0, 0.0, 1.0}, std::vector<double>{1.0, 2.0, 9.0});
  const std::vector<PhaseFunction> phases = {
      PhaseFunction::isotropic(),       PhaseFunction::rayleigh(),         PhaseFunction::henyey_greenstein(0.7),
      PhaseFunction::henyey_greenstein(-0.9), PhaseFunction::cornette_shanks(0.4), PhaseFunction::draine(-0.6, 3.0),
      PhaseFunction::mie_hazy(),        PhaseFunction::mie_murky(),        PhaseFunction::jendersie_deon(0.05),
      PhaseFunction::jendersie_deon(20.0), PhaseFunction::tabulated(tab)};
  std::vector<PhaseTerm> all;
  const auto check = [](const std::vector<PhaseTerm>& terms) {
    const Medium m(terms, Rgb(0.0));
    for (bool forward : {true, false}) {
      double w = 1.0;
      for (const PhaseTerm& t : terms) w = std::min(w, phase_peak_width(t.phase, forward));
      EXPECT_EQ(std::clamp(w, 1e-5, 1.0), forward ? MediumLut::peak_width_for(m) : MediumLut::back_peak_width_for(m))
          << to_string(terms.front().phase.type) << " forward " << forward;
    }
  };
  for (const PhaseFunction& p : phases) {
    check({{p, Rgb(1e-3)}});
    all.push_back({p, Rgb(1e-3)});
  }
  check(all);
}

}  // namespace
}  // namespace media
