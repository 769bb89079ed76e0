// SPDX-License-Identifier: Apache-2.0
// The volume renderer's light rules and GPU packing (media/vulkan/light.h) as pure functions,
// without a Vulkan device: render_volume's light checks are the core types' validate(), and the
// GpuLight it uploads is the one the GPU kernel tests read (tests/gpu_spot_test.cpp,
// gpu_point_test.cpp pack theirs with the same pack_gpu_light).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "media/kernels/point_light.h"
#include "media/vulkan/light.h"

namespace media::vk {
namespace {

// The field a ValidationError names, or "" when `f` does not throw.
std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ValidationError& e) {
    return e.field();
  }
  return "";
}

Light valid_spot() {
  Light l;
  l.type = LightType::spot;
  l.position = {1.0f, 2.0f, 3.0f};
  l.direction = {0.0f, -2.0f, 0.0f};  // normalised by core_light
  l.intensity = {3.0f, 2.0f, 1.0f};
  l.cos_outer = 0.8f;
  l.falloff = SpotFalloff::custom;
  l.power = 2.5f;
  l.nodes = 9;
  return l;
}

// Each rule of the GPU light is the core type's, under the name "light.<field>".
TEST(LightRules, RefusalsNameTheCoreField) {
  const float nan = std::nanf(""), inf = HUGE_VALF;
  struct Case {
    const char* what;
    LightType type;
    std::function<void(Light&)> edit;
    const char* field;
  };
  const Case cases[] = {
      {"cos_outer 1.5", LightType::spot, [](Light& l) { l.cos_outer = 1.5f; }, "light.cos_outer"},
      {"cos_outer 0", LightType::spot, [](Light& l) { l.cos_outer = 0.0f; }, "light.cos_outer"},
      {"cos_inner 1.5", LightType::spot, [](Light& l) { l.cos_inner = 1.5f; }, "light.cos_inner"},
      {"cos_inner below cos_outer", LightType::spot, [](Light& l) { l.cos_inner = 0.7f; }, "light.cos_inner"},
      {"cos_inner nan", LightType::spot, [nan](Light& l) { l.cos_inner = nan; }, "light.cos_inner"},
      {"nodes 65", LightType::spot, [](Light& l) { l.nodes = 65; }, "light.nodes"},
      {"nodes 0", LightType::spot, [](Light& l) { l.nodes = 0; }, "light.nodes"},
      {"power -1", LightType::spot, [](Light& l) { l.power = -1.0f; }, "light.power"},
      {"power nan", LightType::spot, [nan](Light& l) { l.power = nan; }, "light.power"},
      {"spot intensity nan", LightType::spot, [nan](Light& l) { l.intensity.g = nan; }, "light.intensity"},
      {"spot intensity -1", LightType::spot, [](Light& l) { l.intensity.b = -1.0f; }, "light.intensity"},
      {"spot position inf", LightType::spot, [inf](Light& l) { l.position.x = inf; }, "light.position"},
      {"spot axis zero", LightType::spot, [](Light& l) { l.direction = glm::vec3(0.0f); }, "light.direction"},
      {"spot axis nan", LightType::spot, [nan](Light& l) { l.direction.y = nan; }, "light.direction"},
      {"spot min_distance -1", LightType::spot, [](Light& l) { l.min_distance = -1.0f; }, "light.min_distance"},
      {"spot attenuation B < 0", LightType::spot, [](Light& l) {
         l.attenuation = Attenuation::polynomial(0.5, 0.1, 0);
         l.attenuation.B = -1;
       },
       "light.attenuation.B"},
      {"omni intensity inf", LightType::omni, [inf](Light& l) { l.intensity.r = inf; }, "light.intensity"},
      {"omni position nan", LightType::omni, [nan](Light& l) { l.position.z = nan; }, "light.position"},
      {"omni min_distance nan", LightType::omni, [nan](Light& l) { l.min_distance = nan; }, "light.min_distance"},
      {"omni attenuation B < 0", LightType::omni, [](Light& l) {
         l.attenuation = Attenuation::polynomial(0.5, 0.1, 0);
         l.attenuation.B = -1;
       },
       "light.attenuation.B"},
      {"directional zero", LightType::directional, [](Light& l) { l.direction = glm::vec3(0.0f); }, "light.direction"},
      {"directional inf", LightType::directional, [inf](Light& l) { l.direction.x = inf; }, "light.direction"},
      {"directional E < 0", LightType::directional, [](Light& l) { l.intensity.r = -2.0f; }, "light.intensity"},
  };
  for (const Case& c : cases) {
    Light l = valid_spot();
    l.type = c.type;
    EXPECT_EQ(field_of([&] { core_light(l); }), "") << c.what << " (unedited)";
    c.edit(l);
    EXPECT_EQ(field_of([&] { core_light(l); }), c.field) << c.what;
  }
}

// The GPU light accepts exactly what SpotLight::validate accepts (one rulebook): random lights
// with one field drawn from a range straddling its limit, compared refusal for refusal.
TEST(LightRules, SpotAcceptsWhatTheCoreAccepts) {
  std::mt19937 g(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int refused = 0;
  for (int i = 0; i < 2000; ++i) {
    Light l = valid_spot();
    l.falloff = SpotFalloff(i % 4);
    switch (i % 6) {
      case 0: l.cos_outer = float(2.2 * u(g) - 1.1); break;
      case 1: l.nodes = int(80 * u(g)) - 8; break;
      case 2: l.power = float(4 * u(g) - 1); break;
      case 3: l.min_distance = float(2 * u(g) - 1); break;
      case 4: l.cos_inner = float(0.4 * u(g) + 0.7); break;  // straddles cos_outer = 0.8 and 1
      default: l.intensity.g = float(2 * u(g) - 1); break;
    }
    SpotLight s;
    s.position = glm::dvec3(l.position);
    s.axis = kernels::media_normalize(glm::dvec3(l.direction));
    s.cos_outer = l.cos_outer;
    s.cos_inner = l.cos_inner;
    s.intensity = Rgb(glm::dvec3(l.intensity));
    s.min_distance = l.min_distance;
    s.falloff = l.falloff;
    s.power = l.power;
    s.nodes = l.nodes;
    const std::string core = field_of([&] { s.validate("light"); });
    EXPECT_EQ(field_of([&] { core_light(l); }), core) << "case " << i;
    refused += !core.empty();
  }
  EXPECT_GT(refused, 300);  // both outcomes exercised
  EXPECT_LT(refused, 1700);
}

// Every old light keeps its default: cos_inner is the core's (1: SpotLight's), and a light that
// is not smooth packs nothing of it (the built-in scenes' GPU lights are unchanged).
TEST(LightRules, DefaultCosInnerIsTheCores) {
  EXPECT_EQ(double(Light{}.cos_inner), SpotLight{}.cos_inner);
}

// The GPU default clamp is the core's: min_distance 0, the relative clamp only.
TEST(LightRules, DefaultMinDistanceIsTheCores) {
  EXPECT_EQ(double(Light{}.min_distance), PointLight{}.min_distance);
  EXPECT_EQ(double(Light{}.min_distance), SpotLight{}.min_distance);
  EXPECT_EQ(Light{}.min_distance, 0.0f);
}

// The packed layout, field by field against values formed here independently.
TEST(LightPacking, SpotLayout) {
  Light l = valid_spot();
  l.position = {1.0e6f + 0.5f, -3.0f, 2.0f};
  l.min_distance = 0.25f;
  const glm::dvec3 eye(1.0e6, -1.0, 2.0);  // eye-relative in double: (0.5, −2, 0) exactly
  const gpu::GpuLight g = pack_gpu_light(core_light(l), eye, 0.0, false);
  EXPECT_EQ(g.position, glm::vec4(0.5f, -2.0f, 0.0f, 0.25f));
  EXPECT_EQ(g.axis, glm::vec4(0.0f, -1.0f, 0.0f, 0.8f));
  // sin θ_o = √(1 − cos²θ_o) of the float cos_outer, in double, then rounded once.
  const double co = double(0.8f);
  EXPECT_EQ(g.intensity, glm::vec4(3.0f, 2.0f, 1.0f, float(std::sqrt(1.0 - co * co))));
  EXPECT_EQ(g.spot, glm::vec4(2.5f, 0.0f, 0.0f, 0.0f));  // custom: N
  EXPECT_EQ(g.params, glm::ivec4(MEDIA_GPU_LIGHT_SPOT, MEDIA_GPU_FALLOFF_CUSTOM, 1, 9));
  l.falloff = SpotFalloff::fixed;
  const gpu::GpuLight f = pack_gpu_light(core_light(l), eye, 0.0, true);
  EXPECT_EQ(f.spot, glm::vec4(1.0f, 1.0f, 0.0f, 0.0f));  // fixed: N = 1; the table flag
  EXPECT_EQ(f.params.y, MEDIA_GPU_FALLOFF_FIXED);
  l.falloff = SpotFalloff::none;
  EXPECT_EQ(pack_gpu_light(core_light(l), eye, 0.0, false).params.y, MEDIA_GPU_FALLOFF_NONE);
}

// The smooth falloff: its id, and the inner cone as the outer one is packed (cos as given, sin
// = √((1 − c)(1 + c)) of the float cos in double, rounded once); N and the table flag as before.
TEST(LightPacking, SmoothSpotLayout) {
  Light l = valid_spot();
  l.falloff = SpotFalloff::smooth;
  l.cos_inner = 0.95f;
  const gpu::GpuLight g = pack_gpu_light(core_light(l), glm::dvec3(0.0), 0.0, true);
  const double ci = double(0.95f);
  EXPECT_EQ(g.params, glm::ivec4(MEDIA_GPU_LIGHT_SPOT, MEDIA_GPU_FALLOFF_SMOOTH, 1, 9));
  EXPECT_EQ(g.spot, glm::vec4(1.0f, 1.0f, 0.95f, float(std::sqrt((1.0 - ci) * (1.0 + ci)))));
  EXPECT_EQ(g.axis.w, 0.8f);
  // The hard-edged cone (cos_inner = cos_outer) packs the outer cone's own pair.
  l.cos_inner = l.cos_outer;
  const gpu::GpuLight hard = pack_gpu_light(core_light(l), glm::dvec3(0.0), 0.0, false);
  EXPECT_EQ(hard.spot.z, hard.axis.w);
  EXPECT_EQ(hard.spot.w, hard.intensity.a);
  // A light of another falloff packs zw = 0 whatever its cos_inner.
  l.falloff = SpotFalloff::fixed;
  l.cos_inner = 0.9f;
  EXPECT_EQ(pack_gpu_light(core_light(l), glm::dvec3(0.0), 0.0, false).spot, glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
}

TEST(LightPacking, OmniAndDirectionalLayout) {
  Light o;
  o.type = LightType::omni;
  o.position = {4.0f, 5.0f, 6.0f};
  o.intensity = {7.0f, 8.0f, 9.0f};
  const gpu::GpuLight g = pack_gpu_light(core_light(o), glm::dvec3(1.0, 1.0, 1.0), 0.0, true);
  EXPECT_EQ(g.position, glm::vec4(3.0f, 4.0f, 5.0f, 0.0f));
  EXPECT_EQ(g.intensity, glm::vec4(7.0f, 8.0f, 9.0f, 0.0f));
  EXPECT_EQ(g.axis, glm::vec4(0.0f));
  EXPECT_EQ(g.spot, glm::vec4(0.0f, 1.0f, 0.0f, 0.0f));
  EXPECT_EQ(g.params, glm::ivec4(MEDIA_GPU_LIGHT_OMNI, 0, 1, 0));
  Light d;
  d.type = LightType::directional;
  d.direction = {0.0f, 0.0f, -4.0f};
  d.intensity = {0.5f, 0.25f, 0.125f};
  const gpu::GpuLight dg = pack_gpu_light(core_light(d), glm::dvec3(9.0), 1.0, true);
  EXPECT_EQ(dg.axis, glm::vec4(0.0f, 0.0f, -1.0f, 0.0f));
  EXPECT_EQ(dg.intensity, glm::vec4(0.5f, 0.25f, 0.125f, 0.0f));
  EXPECT_EQ(dg.position, glm::vec4(0.0f));  // no position, no clamp, no table
  EXPECT_EQ(dg.spot, glm::vec4(0.0f));
  EXPECT_EQ(dg.params, glm::ivec4(MEDIA_GPU_LIGHT_DIRECTIONAL, 0, 1, 0));
}

// The GPU floor of the h clamp: for an eye exactly at the light with min_distance 0 the core's
// clamp is 0 for every pixel ray; the packed floor keeps it positive with h² a normal fp32
// number (finite 1/h, 1/h²), scales with the medium (a scene scaled by s, σ_t by 1/s, gets the
// floor scaled by s) and never lowers a larger min_distance.
TEST(LightPacking, DistanceFloorAtTheEye) {
  Light o;
  o.type = LightType::omni;
  o.position = {2.0f, 3.0f, 4.0f};
  for (double sigma_t : {0.0, 1e-3, 0.0156, 1.0, 1e4, 1e30}) {
    const gpu::GpuLight g = pack_gpu_light(core_light(o), glm::dvec3(glm::vec3(o.position)), gpu_distance_floor(sigma_t),
                                           false);
    EXPECT_EQ(glm::vec3(g.position), glm::vec3(0.0f)) << sigma_t;
    const float h = kernels::light_distance_clamp(0.0f, 0.0f, g.position.w);
    EXPECT_GE(h * h, FLT_MIN) << sigma_t;
    EXPECT_TRUE(std::isfinite(1.0f / (h * h))) << sigma_t;
  }
  // Scale covariance, exact to rounding: 1e-6 mean free paths.
  EXPECT_DOUBLE_EQ(gpu_distance_floor(0.0156 * 1e4), gpu_distance_floor(0.0156) * 1e-4);
  EXPECT_DOUBLE_EQ(gpu_distance_floor(0.0156), 1e-6 / 0.0156);
  o.min_distance = 0.5f;
  EXPECT_EQ(pack_gpu_light(core_light(o), glm::dvec3(0.0), gpu_distance_floor(0.0156), false).position.w, 0.5f);
}

}  // namespace
}  // namespace media::vk
