// SPDX-License-Identifier: Apache-2.0
// Cascaded shadow maps for directional lights (media::vk::ShadowMapKind::cascaded,
// scenes.h cascade_projection) against the CPU reference, which reads back the very same cascade
// maps and selects the cascade per ray point by the same view-depth slices.  Bars as in the other
// render tests (PSNR ≥ 40 dB, relative RMSE ≤ 1 %, nothing above the unshadowed in-scatter,
// validation silent), 128 × 72, the fog test medium.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "render_fixture.h"

namespace mr = media::render;
namespace fx = media::render::fixture;
namespace vk = media::vk;

namespace {

constexpr int kWidth = 128, kHeight = 72;

mr::RenderSettings settings(int cascades) {
  mr::RenderSettings s = fx::settings(mr::LightKind::directional, kWidth, kHeight);
  s.cascades = cascades;
  return s;
}

void expect_match(const std::string& what, const fx::Comparison& c) {
  std::printf("%s: %s\n", what.c_str(), fx::describe(c).c_str());
  fx::expect_matches_reference(what, c);
}

fx::Comparison render_cascaded(const mr::Scene& scene, int cascades) {
  fx::device().clear_validation_messages();
  const fx::Comparison c = fx::render_and_compare(scene, scene.directional, settings(cascades));
  EXPECT_EQ(c.frame.shadows.faces.size(), std::size_t(cascades));
  EXPECT_EQ(c.frame.shadows.cascade_splits.size(), std::size_t(cascades) + 1);
  return c;
}

// The cascades' boxes shrink towards the eye (that is what they are for): cascade 0's texels are
// smaller than the one-map box's.
double texel_area(const glm::mat4& light_view_proj, int n) {
  const glm::dmat4 m(light_view_proj);
  // Orthographic: world units per NDC unit along the light's x and y rows.
  const double sx = 1.0 / glm::length(glm::dvec3(m[0][0], m[1][0], m[2][0]));
  const double sy = 1.0 / glm::length(glm::dvec3(m[0][1], m[1][1], m[2][1]));
  return (2.0 * sx / n) * (2.0 * sy / n);
}

TEST(RenderCascades, ForestSunTwoAndFourCascadesMatchTheReference) {
  const mr::Scene scene = *mr::make_scene("forest");
  const mr::ShadowProjection whole = mr::shadow_projection(scene, scene.directional, false);
  for (int n : {2, 4}) {
    const fx::Comparison c = render_cascaded(scene, n);
    expect_match("forest sun, " + std::to_string(n) + " cascades", c);
    // The sun is low and ahead (light ≈ along the view axis), so a slice's cross-section across
    // the light is most of the far one: the near cascade gains less than in a top-down view.
    const int tex = scene.directional.shadow_size;
    const double a0 = texel_area(c.frame.shadows.faces[0].view_proj, tex), a = texel_area(glm::mat4(whole.faces[0]), tex);
    std::printf("forest, %d cascades: cascade 0 texel area %.4g of the one-map box's %.4g (%.2fx density)\n", n, a0, a,
                a / a0);
    EXPECT_LT(a0, (n == 2 ? 0.8 : 0.4) * a);
  }
}

TEST(RenderCascades, DustyRoomSunTwoAndFourCascadesMatchTheReference) {
  const mr::Scene scene = *mr::make_scene("dusty-room");
  for (int n : {2, 4}) expect_match("dusty-room sun, " + std::to_string(n) + " cascades", render_cascaded(scene, n));
}

// One cascade through ShadowMapKind::cascaded (the same box and map, splits {0, +∞}) is the
// one-map image: G_0(t) = L(0 → t) (e^{−σ_t·0} is not evaluated, min(t, ∞) = t), the same
// vertices (the array variant of the vertex pass), the same draw and resolve order.  Bar: fp32
// rounding, 4 ulps of the pixel value (measured: identical).
TEST(RenderCascades, OneCascadeReproducesTheOneMapImage) {
  for (const char* name : {"forest", "dusty-room"}) {
    const mr::Scene scene = *mr::make_scene(name);
    fx::device().clear_validation_messages();
    mr::RenderSettings one = settings(1);
    auto a = fx::renderer().render(scene, scene.directional, one);
    ASSERT_TRUE(a) << a.error().message;
    one.cascaded_api = true;
    auto b = fx::renderer().render(scene, scene.directional, one);
    ASSERT_TRUE(b) << b.error().message;
    ASSERT_EQ(b.value().shadows.cascade_splits.size(), 2u);
    EXPECT_TRUE(a.value().shadows.cascade_splits.empty());
    const mr::ImageRgb& x = a.value().inscatter;
    const mr::ImageRgb& y = b.value().inscatter;
    ASSERT_EQ(x.width, y.width);
    double worst = 0.0, peak = 0.0;
    int differing = 0;
    for (int j = 0; j < x.height; ++j) {
      for (int i = 0; i < x.width; ++i) {
        for (int ch = 0; ch < 3; ++ch) {
          const double u = x.at(i, j, ch), w = y.at(i, j, ch);
          peak = std::max(peak, std::abs(u));
          differing += u != w;
          worst = std::max(worst, std::abs(u - w) / std::max(std::abs(u), 1e-30));
          EXPECT_LE(std::abs(u - w), 4.0 * 1.2e-7 * std::abs(u)) << name << " pixel " << i << ", " << j;
        }
      }
    }
    EXPECT_GT(peak, 0.0);
    std::printf("%s: one cascade vs one map: %d differing values, max relative difference %.3g\n", name, differing,
                worst);
    const auto msgs = fx::device().validation_messages();
    EXPECT_TRUE(msgs.empty()) << msgs.size() << " validation messages, first: " << msgs[0];
  }
}

// The camera stands in the open sunlight of the forest (lit in cascade 0) and the lit region
// around it continues across the first split: the rays that start lit at the eye and stay lit
// past t_1 cross from cascade 0's mesh into cascade 1's inside one lit region.  Checked on the
// reference's own lit intervals, then the image against the reference.
TEST(RenderCascades, CameraInsideALitRegionSpanningASplit) {
  mr::Scene scene = *mr::make_scene("forest");
  scene.camera.eye = {0.3, 1.2, 1.0};
  scene.camera.target = {1.5, 1.6, -12.0};
  for (int n : {2, 4}) {
    const fx::Comparison c = render_cascaded(scene, n);
    const mr::ShadowSet& sh = c.frame.shadows;
    std::vector<mr::LitFace> faces;
    for (const mr::ShadowFace& f : sh.faces) faces.emplace_back(f, sh.reversed_z, sh.bias);
    const glm::dvec3 eye = c.frame.view.eye;
    ASSERT_TRUE(faces[0].lit(eye)) << "the eye must be lit in cascade 0";
    const glm::dmat4 vp(c.frame.view.view_proj);
    const glm::dmat4 inv = glm::inverse(vp);
    int spanning = 0;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        glm::dvec3 v;
        double len;
        mr::pixel_ray(c.frame.view, inv, x, y, v, len);
        const double t1 = mr::cascade_ray_distance(vp, v, sh.cascade_splits[1]);
        const auto ivs = mr::cascade_lit_intervals(faces, sh.cascade_splits, vp, eye, v, 0.0, len);
        if (!ivs.empty() && ivs[0].first == 0.0 && ivs[0].second > t1 + 1e-3 && t1 < len) ++spanning;
      }
    }
    std::printf("camera inside, %d cascades: split 1 at view depth %.3f, %d pixels lit from the eye across it\n", n,
                sh.cascade_splits[1], spanning);
    EXPECT_GT(spanning, kWidth * kHeight / 100);
    expect_match("camera inside a lit region across a split, " + std::to_string(n) + " cascades", c);
  }
}

// Every rejected input names its field and value (ErrorCode::invalid_data), nothing is recorded
// for it, and the renderer stays usable.
TEST(RenderCascades, ErrorsNameTheFieldAndValue) {
  const mr::Scene scene = *mr::make_scene("forest");
  struct Case {
    const char* what;
    std::function<void(vk::ShadowMap&, vk::Light&)> edit;
    const char* expect;  // substrings of the message
    const char* value;
  };
  const float inf = HUGE_VALF;
  const std::vector<Case> cases = {
      {"count 0", [](vk::ShadowMap& m, vk::Light&) { m.cascades.count = 0; }, "shadow_map.cascades.count", "0"},
      {"count 7", [](vk::ShadowMap& m, vk::Light&) { m.cascades.count = 7; }, "shadow_map.cascades.count", "7"},
      {"splits not increasing",
       [](vk::ShadowMap& m, vk::Light&) { m.cascades.splits[2] = m.cascades.splits[1]; },
       "shadow_map.cascades.splits[2]", "strictly increasing"},
      {"negative first split", [](vk::ShadowMap& m, vk::Light&) { m.cascades.splits[0] = -1.0f; },
       "shadow_map.cascades.splits[0]", "-1"},
      {"NaN split", [](vk::ShadowMap& m, vk::Light&) { m.cascades.splits[1] = std::nanf(""); },
       "shadow_map.cascades.splits[1]", "nan"},
      {"infinite inner split", [inf](vk::ShadowMap& m, vk::Light&) { m.cascades.splits[1] = inf; },
       "shadow_map.cascades.splits[1]", "inf"},
      {"singular cascade matrix", [](vk::ShadowMap& m, vk::Light&) { m.cascades.light_view_proj[1] = glm::mat4(0.0f); },
       "shadow_map.cascades.light_view_proj[1]", "singular"},
      {"spot light with a cascaded map",
       [](vk::ShadowMap&, vk::Light& l) {
         l.type = vk::LightType::spot;
         l.position = glm::vec3(0.0f, 20.0f, 0.0f);
       },
       "shadow_map.kind", "cascaded"},
  };
  for (const Case& k : cases) {
    fx::device().clear_validation_messages();
    mr::RenderSettings s = settings(3);
    s.edit_volume = k.edit;
    auto r = fx::renderer().render(scene, scene.directional, s);
    ASSERT_FALSE(r) << k.what;
    EXPECT_EQ(r.error().code, media::ErrorCode::invalid_data) << k.what;
    EXPECT_NE(r.error().message.find(k.expect), std::string::npos) << k.what << ": " << r.error().message;
    EXPECT_NE(r.error().message.find(k.value), std::string::npos) << k.what << ": " << r.error().message;
    std::printf("%s: %s\n", k.what, r.error().message.c_str());
    const auto msgs = fx::device().validation_messages();
    EXPECT_TRUE(msgs.empty()) << k.what << ": " << msgs.size() << " validation messages, first: " << msgs[0];
  }
  // The scene renderer's own settings.
  for (int n : {0, 7}) {
    auto r = fx::renderer().render(scene, scene.directional, settings(n));
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("cascades " + std::to_string(n)), std::string::npos) << r.error().message;
  }
  mr::RenderSettings bad_lambda = settings(2);
  bad_lambda.cascade_lambda = 1.5;
  auto r = fx::renderer().render(scene, scene.directional, bad_lambda);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("cascade_lambda"), std::string::npos) << r.error().message;
  // Still usable after the rejections.
  fx::device().clear_validation_messages();
  auto ok = fx::renderer().render(scene, scene.directional, settings(2));
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_TRUE(fx::device().validation_messages().empty());
}

// The practical split scheme: λ = 0 uniform, λ = 1 logarithmic, d_0 = 0, d_N = +∞; every
// cascade box contains its frustum slice (within the one-map box's rectangle) and is snapped.
TEST(RenderCascades, SplitsAndBoxesFollowTheDocumentedFit) {
  const auto u = mr::practical_splits(1.0, 101.0, 4, 0.0);
  const auto l = mr::practical_splits(1.0, 100.0, 4, 1.0);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_NEAR(u[1], 26.0, 1e-12);
  EXPECT_NEAR(u[2], 51.0, 1e-12);
  EXPECT_NEAR(l[2], 10.0, 1e-12);
  EXPECT_TRUE(std::isinf(u[4]) && std::isinf(l[4]));
  for (const char* name : {"forest", "dusty-room", "street"}) {
    const mr::Scene scene = *mr::make_scene(name);
    const double aspect = double(kWidth) / kHeight;
    const mr::ShadowProjection whole = mr::shadow_projection(scene, scene.directional, false);
    for (int n = 1; n <= int(vk::max_cascades); ++n) {
      const mr::ShadowProjection p = mr::cascade_projection(scene, scene.directional, aspect, false, n, 0.5);
      ASSERT_EQ(p.faces.size(), std::size_t(n));
      ASSERT_EQ(p.splits.size(), std::size_t(n) + 1);
      for (int i = 0; i + 1 <= n; ++i) EXPECT_LT(p.splits[i], p.splits[i + 1]);
      if (n == 1) {
        EXPECT_EQ(p.faces[0], whole.faces[0]);
        continue;
      }
      // Sample the frustum slices: each point inside the one-map box lies inside its cascade's box.
      const mr::Camera& cam = scene.camera;
      const glm::dmat4 vp = cam.view_proj(aspect, false);
      const glm::dmat4 inv = glm::inverse(vp);
      int checked = 0;
      for (int k = 0; k < 2000; ++k) {
        const double sx = 2.0 * ((k * 37) % 101) / 100.0 - 1.0, sy = 2.0 * ((k * 53) % 97) / 96.0 - 1.0;
        const double z = (k % 89) / 88.0;
        glm::dvec4 h = inv * glm::dvec4(sx, sy, z * z * z, 1.0);
        glm::dvec3 x = glm::dvec3(h) / h.w;
        const glm::dvec4 cw = whole.faces[0] * glm::dvec4(x, 1.0);
        if (std::abs(cw.x) > cw.w || std::abs(cw.y) > cw.w) continue;  // outside the one-map box: unlit anyway
        const double d = (vp * glm::dvec4(x, 1.0)).w;
        for (int i = 0; i < n; ++i) {
          if (d >= p.splits[i] && d < p.splits[i + 1]) {
            const glm::dvec4 c = p.faces[i] * glm::dvec4(x, 1.0);
            EXPECT_LE(std::abs(c.x), c.w * (1.0 + 1e-9)) << name << " cascade " << i << " of " << n;
            EXPECT_LE(std::abs(c.y), c.w * (1.0 + 1e-9)) << name << " cascade " << i << " of " << n;
            ++checked;
          }
        }
      }
      EXPECT_GT(checked, 200) << name;
    }
  }
}

}  // namespace
