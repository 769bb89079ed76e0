// SPDX-License-Identifier: Apache-2.0
// Every KHR_lights_punctual type of a glTF scene this test writes (tests/gltf_test_scene.h
// write_room: a spot with a distinct inner cone and a range that cuts its footprint, a point
// light with a range that cuts the room, a sun under a two-level node hierarchy) — so the smooth
// falloff (SpotFalloff::smooth: the inner piece by the table, the ramps by the custom rule) and the
// range window (windowed_inverse_square, through the light's PointLightTable) are on the GPU path —
// loaded and turned into render lights by the CLI's own path (gltf_scene.h scene_from_gltf,
// light_from_khr), rendered by the Vulkan scene renderer and integrated by the CPU reference from
// the same read-back shadow map and depth: PSNR ≥ 40 dB and relative RMSE ≤ 1 % each (the GPU's
// own error; the 512 × 128 fog table's interpolation error is ~1e-3 relative, 10× below the bar).
// The light model is what light_from_khr maps the extension onto (gltf_loader.h).
#include <gtest/gtest.h>

#include <cmath>

#include "gltf_loader.h"
#include "gltf_scene.h"
#include "gltf_test_scene.h"
#include "headless.h"
#include "media/presets.h"
#include "metrics.h"
#include "reference.h"
#include "scene_renderer.h"

namespace {

namespace gltf = media::render::gltf;

TEST(GltfLightsReference, EveryKhrLightTypeMatchesTheReference) {
  const auto dir = polyvol_test::fresh_dir("gltf_lights");
  auto g = gltf::load_gltf(polyvol_test::write_room(dir));
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(g) << g.error().message;
  ASSERT_EQ(g.value().lights.size(), 3u);
  const media::Medium medium = media::presets::fog(120.0, 10.0);
  media::LutOptions lo;
  lo.nx = 512;
  lo.nz = 128;
  const media::MediumLut lut = media::MediumLut::build(medium, lo);
  auto dev_r = media::vk::HeadlessDevice::create();
  ASSERT_TRUE(dev_r) << dev_r.error().message;
  auto dev = std::move(dev_r).value();
  const int w = 64, h = 36;
  auto renderer_r = media::render::SceneRenderer::create(*dev, lut, VkExtent2D{uint32_t(w), uint32_t(h)});
  ASSERT_TRUE(renderer_r) << renderer_r.error().message;
  auto renderer = std::move(renderer_r).value();
  for (const char* name : {"lamp", "bulb", "sun"}) {
    SCOPED_TRACE(name);
    const gltf::SceneChoice c = gltf::scene_from_gltf(g.value(), name, "view");
    const auto kind = media::render::light_kind_from_string(c.light);
    ASSERT_TRUE(kind);
    const media::render::LightSetup& l = c.scene.light(*kind);
    if (*kind != media::render::LightKind::directional) {  // the extension's model, not a stand-in
      EXPECT_EQ(l.attenuation.kind, media::AttenuationKind::windowed_inverse_square);
      EXPECT_EQ(l.attenuation.A, l.range);
    }
    if (*kind == media::render::LightKind::spot) {
      EXPECT_EQ(l.falloff, media::SpotFalloff::smooth);
      EXPECT_NEAR(l.cos_inner, std::cos(0.3), 1e-15);
      EXPECT_NEAR(l.cos_outer, std::cos(0.6), 1e-15);
    }
    media::render::RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.light = *kind;
    auto f = renderer->render(c.scene, rs);
    ASSERT_TRUE(f) << f.error().message;
    const media::render::FrameResult& frame = f.value();
    const media::render::ImageRgb ref = media::render::render_reference(medium, frame.light, frame.shadows, frame.view);
    const media::render::ImageError e = media::render::compare_images(frame.inscatter, ref);
    std::printf("%s (%s): PSNR %.2f dB, relative RMSE %.3e, peak %.3g\n", name, c.light.c_str(), e.psnr_db,
                e.relative_rmse, e.peak);
    // The bar of the issue (40 dB, 1 %) for each type.  What the GPU's image may differ by: fp32
    // evaluation of the same closed forms and rules (~1e-6), the 512 × 128 fog table's
    // interpolation (~1e-3 relative, the full-power pieces and the point light's table lookups),
    // the custom rule's 17 nodes on the ramps and windowed pieces (≤ ~1e-6, spot.h / spot_test),
    // the depth and shadow faces being the same read-back values for both — all ≥ 10× below 1 %.
    EXPECT_GT(e.peak, 0.0);
    EXPECT_GE(e.psnr_db, 40.0);
    EXPECT_LE(e.relative_rmse, 0.01);
  }
}

}  // namespace
