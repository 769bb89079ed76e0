// SPDX-License-Identifier: Apache-2.0
// VolumetricContext's refusals on a caller-created device (validation on): a create info without
// the features or extent it needs, and frames, shadow maps and lights it cannot render (bad
// extents, layouts, cone, quality, attenuation tables of another attenuation, range, medium or
// context) are errors naming the field, never a crash, and the frame stays usable.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "media/tables/point_light_table.h"
#include "media/vulkan/volumetric.h"
#include "vulkan_caller.h"

namespace {

using namespace media;
using namespace media::vk;
using namespace media::vk::test;

const VkExtent2D kExtent{128, 72};

// A perspective viewer over kExtent (the volume tests' default frame).
Viewer test_viewer() {
  const glm::dvec3 eye{0.3, 1.1, 6.0};
  const glm::dmat4 view = glm::lookAt(eye, glm::dvec3(0.1, 0.2, -2.0), glm::dvec3(0, 1, 0));
  const glm::dmat4 proj = perspective_vk(glm::radians(60.0), double(kExtent.width) / kExtent.height, 0.1, 60.0);
  Viewer v;
  v.view_proj = glm::mat4(proj * view);
  v.eye = glm::vec3(eye);
  v.extent = kExtent;
  return v;
}

class VulkanErrors : public CallerTest {};

TEST_F(VulkanErrors, ErrorsNameTheField) {
  Caller& c = caller();
  ContextCreateInfo ci = c.context_info(kExtent);
  ci.enabled_features = nullptr;
  auto r = VolumetricContext::create(ci);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("enabled_features"), std::string::npos);
  VkPhysicalDeviceFeatures2 f2 = c.f2;
  f2.features.depthClamp = VK_FALSE;
  ci.enabled_features = &f2;
  r = VolumetricContext::create(ci);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("depthClamp"), std::string::npos);
  ci = c.context_info({0, 0});
  EXPECT_NE(VolumetricContext::create(ci).error().message.find("max_extent"), std::string::npos);

  auto ctx = VolumetricContext::create(c.context_info(kExtent));
  ASSERT_TRUE(ctx);
  auto dm = ctx.value()->create_medium(small_lut());
  ASSERT_TRUE(dm);
  DepthImage depth(c, kExtent, 1, 0.5f, VK_IMAGE_USAGE_SAMPLED_BIT);
  const Viewer viewer = test_viewer();
  c.submit([&](VkCommandBuffer cmd) {
    SceneDepth sd{depth.image, depth.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_FORMAT_D32_SFLOAT};
    ShadowMap sm;
    sm.image = depth.image;
    sm.view = depth.view;
    sm.extent = {1, 64};
    Light light;
    EXPECT_NE(ctx.value()->render_volume(cmd, sm, light).error().message.find("render_volume"), std::string::npos);
    Viewer big = viewer;
    big.extent = {4096, 4096};
    EXPECT_NE(ctx.value()->begin_accumulation(cmd, sd, big, dm.value()).error().message.find("viewer.extent"),
              std::string::npos);
    SceneDepth bad = sd;
    bad.layout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    EXPECT_NE(ctx.value()->begin_accumulation(cmd, bad, viewer, dm.value()).error().message.find("scene_depth.layout"),
              std::string::npos);
    ASSERT_TRUE(ctx.value()->begin_accumulation(cmd, sd, viewer, dm.value()));
    EXPECT_NE(ctx.value()->render_volume(cmd, sm, light).error().message.find("shadow_map.extent"), std::string::npos);
    sm.extent = {64, 64};
    light.cos_outer = 1.5f;
    EXPECT_NE(ctx.value()->render_volume(cmd, sm, light).error().message.find("light.cos_outer"), std::string::npos);
    light.cos_outer = 0.9f;
    light.falloff = SpotFalloff::custom;
    light.nodes = 65;
    EXPECT_NE(ctx.value()->render_volume(cmd, sm, light).error().message.find("light.nodes"), std::string::npos);
    light.nodes = 17;
    // Attenuation models other than inverse-square need the light's table: errors, never a crash
    // (the frame stays usable), for a missing table, one built for another attenuation, for
    // another medium, or by another context.
    light.attenuation = Attenuation::polynomial(0.2, 0.1, 0.01);
    auto expect_table_error = [&](const char* what, const char* detail) {
      const Result<void> e = ctx.value()->render_volume(cmd, sm, light);
      ASSERT_FALSE(e) << what;
      EXPECT_EQ(e.error().code, ErrorCode::invalid_data) << what;
      EXPECT_NE(e.error().message.find("light.attenuation_table"), std::string::npos) << what << ": " << e.error().message;
      EXPECT_NE(e.error().message.find(detail), std::string::npos) << what << ": " << e.error().message;
    };
    expect_table_error("missing table", "is null");
    const PointLightTableOptions tiny{16, 16};
    auto other_att = ctx.value()->create_light_table(
        PointLightTable(small_lut().medium(), Attenuation::inverse_polynomial(1.0, 0.1, 0.01, 0.0), 20.0, tiny));
    ASSERT_TRUE(other_att) << other_att.error().message;
    light.attenuation_table = other_att.value();
    expect_table_error("table of another attenuation", "inverse_polynomial");
    {  // two range windows differ by their range A alone
      const Attenuation light_att = light.attenuation;
      light.attenuation = Attenuation::windowed_inverse_square(10.0);
      auto other_range = ctx.value()->create_light_table(
          PointLightTable(small_lut().medium(), Attenuation::windowed_inverse_square(20.0), 20.0, tiny));
      ASSERT_TRUE(other_range) << other_range.error().message;
      light.attenuation_table = other_range.value();
      expect_table_error("window of another range", "windowed_inverse_square(20), the light has windowed_inverse_square(10)");
      light.attenuation = light_att;
    }
    const Medium& lm = small_lut().medium();
    std::vector<PhaseTerm> terms = lm.terms();
    for (PhaseTerm& t : terms) t.sigma_s = t.sigma_s * 2.0;
    auto other_medium = ctx.value()->create_light_table(
        PointLightTable(Medium(terms, lm.absorption(), lm.mode()), light.attenuation, 20.0, tiny));
    ASSERT_TRUE(other_medium) << other_medium.error().message;
    light.attenuation_table = other_medium.value();
    expect_table_error("table of another medium", "different medium");
    auto ctx2 = VolumetricContext::create(c.context_info(kExtent));
    ASSERT_TRUE(ctx2);
    auto other_ctx = ctx2.value()->create_light_table(PointLightTable(lm, light.attenuation, 20.0, tiny));
    ASSERT_TRUE(other_ctx) << other_ctx.error().message;
    light.attenuation_table = other_ctx.value();
    expect_table_error("table of another context", "another VolumetricContext");
    light.attenuation_table.reset();
    light.attenuation.B = -1.0;  // invalid coefficients: the validation error, not a throw
    {
      const Result<void> e = ctx.value()->render_volume(cmd, sm, light);
      ASSERT_FALSE(e);
      EXPECT_NE(e.error().message.find("light.attenuation.B"), std::string::npos) << e.error().message;
    }
    light.attenuation = Attenuation::inverse_square();
    light.falloff = SpotFalloff::fixed;  // the small table has 1 layer
    EXPECT_NE(ctx.value()->render_volume(cmd, sm, light).error().message.find("light.falloff"), std::string::npos);
    light.type = LightType::omni;
    EXPECT_NE(ctx.value()->render_volume(cmd, sm, light).error().message.find("shadow_map.kind"), std::string::npos);
    EXPECT_TRUE(ctx.value()->end_accumulation(cmd));
  });
}

}  // namespace
