// SPDX-License-Identifier: Apache-2.0
// Hard cases of the light-volume accounting against the CPU reference (bars as in
// render_gpu_test.cpp: PSNR ≥ 40 dB, relative RMSE ≤ 1 %, validation silent): the camera inside
// a spot cone and inside an omni light's volume, looking straight into the sun and at a light
// from behind, a shadow map full of far-plane texels, reversed-Z camera and shadow maps, and the
// ray-marching baseline converging to the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render_fixture.h"

namespace mr = media::render;
namespace fx = media::render::fixture;

namespace {

constexpr int kWidth = 96, kHeight = 64;

mr::RenderSettings settings(mr::LightKind k) { return fx::settings(k, kWidth, kHeight); }

void expect_match(const char* what, const mr::Scene& scene, const mr::LightSetup& light, const mr::RenderSettings& s) {
  fx::device().clear_validation_messages();
  const fx::Comparison c = fx::render_and_compare(scene, light, s);
  std::printf("%s: %s\n", what, fx::describe(c).c_str());
  fx::expect_matches_reference(what, c);
}

TEST(RenderCases, CameraInsideTheSpotCone) {
  mr::Scene scene = *mr::make_scene("dusty-room");
  const mr::LightSetup& l = scene.spot;
  // Halfway between the light and the hole, on the axis, looking down the beam at the floor.
  scene.camera.eye = l.position + 0.3 * 6.0 * l.direction + glm::dvec3(0.05, 0.0, 0.03);
  scene.camera.target = scene.camera.eye + l.direction + glm::dvec3(0.2, 0.0, 0.1);
  expect_match("camera inside the spot cone", scene, l, settings(mr::LightKind::spot));
}

TEST(RenderCases, CameraInsideTheOmniVolume) {
  // The street camera is lit by the lamp (inside its volume) — make sure, then look around it.
  mr::Scene scene = *mr::make_scene("street");
  scene.camera.eye = {2.0, 2.5, -9.0};
  scene.camera.target = {3.6, 4.3, -11.0};
  expect_match("camera inside the omni volume", scene, scene.omni, settings(mr::LightKind::omni));
}

TEST(RenderCases, LookingStraightAtTheSun) {
  mr::Scene scene = *mr::make_scene("forest");
  scene.camera.target = scene.camera.eye - 10.0 * glm::normalize(scene.directional.direction);
  expect_match("looking into the sun", scene, scene.directional, settings(mr::LightKind::directional));
}

TEST(RenderCases, DirectionalThroughTheRoofHoleAtASilhouettePixel) {
  // The dusty room's sun as first designed (direction (−0.22, −0.85, 0.48)), 128 × 72: pixel
  // (65, 20) sees the side of a roof beam (unlit, t = 6.006) with the lit volume continuing
  // behind it through the hole — a regression case for the volume's depth/stencil accounting.
  mr::Scene scene = *mr::make_scene("dusty-room");
  mr::LightSetup l = scene.directional;
  l.direction = glm::normalize(glm::dvec3(-0.22, -0.85, 0.48));
  mr::RenderSettings s = settings(mr::LightKind::directional);
  s.width = 128;
  s.height = 72;
  expect_match("dusty-room sun, beam silhouette", scene, l, s);
}

// A pixel where depth rounding leaves a stencil count of +2 (street, omni lamp, 176 × 99: pixel
// (52, 19); the six cube faces' volumes share one count, and two of them count the scene point
// as inside — measured: resolving bit 1 alone restores it): a resolve of only ±1 counts left it at
// −2 L_s(eye → scene) of the right value (GPU −0.025 against the reference's +0.016 with the
// tool's medium; gpu < 0 here).  Bars: the image bars of expect_match, and at that pixel the
// reference to 1 % + 1e-6·peak — the pixel's own error budget: the table's ~1e-3 relative and
// fp32 cancellation ≲ 1e-4 of the pixel's largest term, 10× below 1 % (the −2 L_s defect is a
// 200 % error).
TEST(RenderCases, StencilCountOfTwoWithTheOmniCubeFaces) {
  const mr::Scene scene = *mr::make_scene("street");
  mr::RenderSettings s = settings(mr::LightKind::omni);
  s.width = 176;
  s.height = 99;
  fx::device().clear_validation_messages();
  const fx::Comparison c = fx::render_and_compare(scene, scene.omni, s);
  std::printf("street omni 176x99: %s\n", fx::describe(c).c_str());
  EXPECT_GE(c.error.psnr_db, 40.0) << fx::describe(c);
  EXPECT_LE(c.error.relative_rmse, 0.01) << fx::describe(c);
  for (int ch = 0; ch < 3; ++ch) {
    const double g = c.frame.inscatter.at(52, 19, ch), r = c.reference.at(52, 19, ch);
    EXPECT_GT(r, 0.0);
    EXPECT_NEAR(g, r, 0.01 * r + 1e-6 * c.error.peak) << "pixel (52, 19) channel " << ch;
  }
  EXPECT_TRUE(fx::device().validation_messages().empty());
}

// Media without phase terms (a vacuum, a pure absorber): no table, no light volume — the
// in-scatter is exactly 0, as the CPU reference's, and the composite is the lit scene times
// T = e^{−σ_t s} with s the eye–scene distance of the read-back depth (the far plane for the
// sky).  Tolerance 2e-3 relative: the scene colour and the composite are RGBA16F (2^-11 relative
// rounding each, 1e-3 together) and fp32 σ_t·s (≤ 13 here) and exp add ≲ 1e-5.
TEST(RenderCases, PhaseFreeMediaRenderTransmittanceOnly) {
  const mr::Scene scene = *mr::make_scene("street");
  const media::Medium absorber({}, media::Rgb(0.05, 0.08, 0.12), media::PhaseMode::physical, "soot");
  for (const media::Medium& medium : {media::Medium(), absorber}) {
    for (mr::LightKind k : {mr::LightKind::spot, mr::LightKind::omni}) {
      fx::device().clear_validation_messages();
      auto r = fx::make_checked(mr::SceneRenderer::create(fx::device(), medium, {kWidth, kHeight}));
      auto f = r->render(scene, scene.light(k), settings(k));
      ASSERT_TRUE(f) << f.error().message;
      const mr::FrameResult& fr = f.value();
      const mr::ImageRgb ref = mr::render_reference(medium, fr.light, fr.shadows, fr.view);
      const glm::dmat4 inv = glm::inverse(glm::dmat4(fr.view.view_proj));
      const media::Rgb st = medium.sigma_t();
      double worst = 0.0;
      for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
          glm::dvec3 dir;
          double len;
          mr::pixel_ray(fr.view, inv, x, y, dir, len);
          for (int c = 0; c < 3; ++c) {
            ASSERT_EQ(fr.inscatter.at(x, y, c), 0.0f) << medium.name() << " (" << x << ", " << y << ")";
            ASSERT_EQ(ref.at(x, y, c), 0.0f);
            const double want = fr.noscatter.at(x, y, c) * std::exp(-st[c] * len);
            const double err = std::abs(fr.final_image.at(x, y, c) - want);
            if (want >= 1e-3) worst = std::max(worst, err / want);
            EXPECT_LE(err, 2e-3 * want + 1e-7) << medium.name() << " pixel (" << x << ", " << y << ") channel " << c;
          }
        }
      }
      std::printf("%s, light %d: composite vs scene * T, worst relative %.2e\n",
                  medium.name().empty() ? "vacuum" : medium.name().c_str(), int(k), worst);
      EXPECT_TRUE(fx::device().validation_messages().empty());
    }
  }
  // A medium with phase terms still needs its table.
  auto bad = mr::SceneRenderer::create(fx::device(), fx::test_medium(), {kWidth, kHeight});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("medium.terms"), std::string::npos) << bad.error().message;
}

TEST(RenderCases, LookingAtTheSpotFromBehind) {
  // Behind the spotlight (open forest, above the trunks), looking along its axis: the eye is
  // outside the cone, behind the apex, and sees the whole beam in front of it.
  mr::Scene scene = *mr::make_scene("forest");
  const mr::LightSetup& l = scene.spot;
  scene.camera.eye = l.position - 3.0 * l.direction + glm::dvec3(0.0, 0.5, 0.0);
  scene.camera.target = l.position + 6.0 * l.direction;
  expect_match("spot from behind", scene, l, settings(mr::LightKind::spot));
}

TEST(RenderCases, LookingAtTheOmniLightFromBehindAnOccluder) {
  mr::Scene scene = *mr::make_scene("street");
  scene.camera.eye = {3.6, 2.0, -16.0};  // under the grating, looking up at the lamp through it
  scene.camera.target = scene.omni.position;
  expect_match("omni through the grating", scene, scene.omni, settings(mr::LightKind::omni));
}

TEST(RenderCases, ShadowMapFullOfFarPlaneTexels) {
  // A spotlight aimed at the open sky: nothing in its frustum, every texel holds the far plane,
  // the volume is the whole frustum up to the far plane.
  mr::Scene scene = *mr::make_scene("forest");
  mr::LightSetup l = scene.spot;
  l.position = {0.0, 30.0, -20.0};
  l.direction = glm::normalize(glm::dvec3(0.1, 1.0, 0.3));
  l.far_plane = 40.0;
  scene.camera.eye = {0.0, 25.0, 5.0};
  scene.camera.target = {0.0, 45.0, -20.0};
  auto f = fx::renderer().render(scene, l, settings(mr::LightKind::spot));
  ASSERT_TRUE(f) << f.error().message;
  for (float d : f.value().shadows.faces[0].depth) ASSERT_EQ(d, 1.0f);
  expect_match("all-far spot shadow map", scene, l, settings(mr::LightKind::spot));
}

TEST(RenderCases, ReversedZCameraAndShadowMaps) {
  const mr::Scene scene = *mr::make_scene("street");
  for (mr::LightKind k : {mr::LightKind::directional, mr::LightKind::spot, mr::LightKind::omni}) {
    mr::RenderSettings s = settings(k);
    s.reversed_z = true;
    s.shadow_reversed_z = true;
    expect_match(k == mr::LightKind::directional ? "reversed-Z directional"
                                                 : (k == mr::LightKind::spot ? "reversed-Z spot" : "reversed-Z omni"),
                 scene, scene.light(k), s);
  }
}

TEST(RenderCases, RayMarchingBaselineConvergesToTheReference) {
  // Midpoint rule with N samples: O(1/N) at every lit/unlit jump.  Error must fall with N and be
  // small at N = 512 (the baseline must be correct up to its sampling error).
  const mr::Scene scene = *mr::make_scene("dusty-room");
  double prev = 1e9;
  for (int n : {16, 128, 1024}) {
    mr::RenderSettings s = settings(mr::LightKind::spot);
    s.raymarch_samples = n;
    fx::device().clear_validation_messages();
    auto f = fx::renderer().render(scene, scene.spot, s);
    ASSERT_TRUE(f) << f.error().message;
    const mr::FrameResult& fr = f.value();
    const mr::ImageRgb ref = mr::render_reference(fx::test_lut().medium(), fr.light, fr.shadows, fr.view);
    const mr::ImageError e = mr::compare_images(fr.raymarch, ref);
    std::printf("ray march N = %d: PSNR %.2f dB, relative RMSE %.3e\n", n, e.psnr_db, e.relative_rmse);
    EXPECT_LT(e.relative_rmse, prev);
    prev = e.relative_rmse;
    if (n == 1024) {
      EXPECT_LT(e.relative_rmse, 0.01);
    }
    EXPECT_TRUE(fx::device().validation_messages().empty());
  }
}

}  // namespace
