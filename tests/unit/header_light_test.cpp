// SPDX-License-Identifier: Apache-2.0
// The renderer's light (media/vulkan/light.h) stands on the core light types alone
// (media/point_light.h, media/spot_light.h): a translation unit that includes it gets PointLight,
// SpotLight with their rules and the falloff's ramp parameters, and neither table builder
// (media/tables/medium_lut.h: MediumLut; media/tables/point_light_table.h: PointLightTable) nor the table-based spot
// in-scatter (media/spot.h).  scripts/check-structure.py checks the same of volumetric.h's closure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "media/vulkan/light.h"
#include "test_util.h"

namespace media::vk {
namespace {

#ifdef MEDIA_POINT_LUT_H
constexpr bool kMediumLutPulled = true;
#else
constexpr bool kMediumLutPulled = false;
#endif
#ifdef MEDIA_LIGHT_TABLE_H
constexpr bool kPointLightTablePulled = true;
#else
constexpr bool kPointLightTablePulled = false;
#endif
#ifdef MEDIA_SPOT_H
constexpr bool kSpotInscatterPulled = true;
#else
constexpr bool kSpotInscatterPulled = false;
#endif

TEST(HeaderLight, PullsNoTableBuilder) {
  EXPECT_FALSE(kMediumLutPulled) << "media/vulkan/light.h includes media/tables/medium_lut.h (MediumLut and its build)";
  EXPECT_FALSE(kPointLightTablePulled) << "media/vulkan/light.h includes media/tables/point_light_table.h (PointLightTable)";
  EXPECT_FALSE(kSpotInscatterPulled) << "media/vulkan/light.h includes media/spot.h (the table-based in-scatter)";
}

// The rules come with the types: the renderer's light is checked by SpotLight / PointLight's own
// validate, naming the field.
TEST(HeaderLight, CoreRulesWithoutTables) {
  Light spot;
  spot.type = LightType::spot;
  spot.cos_outer = 1.5f;
  EXPECT_EQ(test::thrown_field([&] { core_light(spot); }), "light.cos_outer");
  Light omni;
  omni.type = LightType::omni;
  omni.min_distance = -1.0f;
  EXPECT_EQ(test::thrown_field([&] { core_light(omni); }), "light.min_distance");
  PointLight p;
  p.intensity = Rgb(1.0, NAN, 1.0);
  EXPECT_EQ(test::thrown_field([&] { p.validate("point"); }), "point.intensity");
}

// The falloff's ramp parameters (detail::spot_rule_falloff, the C++ face of
// kernels/spot_falloff.h) against the falloffs' definitions (media/spot.h): none f = 1, fixed
// f = c, custom f = c^N with c = (cos φ − cos θ_o)/(1 − cos θ_o), smooth
// f = clamp((cos φ − cos θ_o)/(cos θ_i − cos θ_o), 0, 1)².  The kernel forms the same quotient
// and one pow (or none): a few ulps, so 1e-14 relative is ample and any wrong parameter
// (exponent or ramp top) is off by O(1).
TEST(HeaderLight, FalloffRampParametersMatchTheDefinitions) {
  SpotLight s;
  s.cos_outer = 0.8;
  s.cos_inner = 0.9;
  s.power = 2.5;
  for (double cphi : {0.81, 0.85, 0.89, 0.93, 0.999}) {
    const double c = (cphi - s.cos_outer) / (1.0 - s.cos_outer);
    const double ramp = std::min(std::max((cphi - s.cos_outer) / (s.cos_inner - s.cos_outer), 0.0), 1.0);
    const std::pair<SpotFalloff, double> cases[] = {{SpotFalloff::none, 1.0},
                                                    {SpotFalloff::fixed, c},
                                                    {SpotFalloff::custom, std::pow(c, s.power)},
                                                    {SpotFalloff::smooth, ramp * ramp}};
    for (const auto& [falloff, want] : cases) {
      s.falloff = falloff;
      const detail::RuleFalloff rf = detail::spot_rule_falloff(s);
      const double got = kernels::spot_falloff_ramp(cphi, s.cos_outer, rf.cos_full, rf.n);
      EXPECT_NEAR(got, want, 1e-14 * want) << to_string(falloff) << " at cos phi = " << cphi;
    }
  }
}

}  // namespace
}  // namespace media::vk
