// SPDX-License-Identifier: Apache-2.0
// Medium construction and validation, presets, the artist mapping.
#include <gtest/gtest.h>

#include "media/artist.h"
#include "media/medium.h"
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

}  // namespace
}  // namespace media
