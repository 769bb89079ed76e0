// SPDX-License-Identifier: Apache-2.0
// The froxel fog baseline (src/render/froxels.h) against the CPU reference (src/render/reference.h)
// on lavapipe, at small images:
//   (a) an unshadowed omni light (the lit test off) in the homogeneous test fog: the in-scatter
//       converges to the reference's unshadowed segment integral at second order as the grid is
//       refined in x, y and depth together;
//   (b) temporal accumulation over jittered frames lowers the error of a shadowed spot light;
//   (c) bad knobs are refused with one line naming the field and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "render_fixture.h"

namespace mr = media::render;
namespace fx = media::render::fixture;

namespace {

constexpr int kW = 128, kH = 72;

// The reference of the light without shadows: its in-scatter over each pixel's whole view segment.
mr::ImageRgb unshadowed_reference(const mr::FrameResult& f) {
  const mr::ReferenceView& v = f.view;
  mr::ImageRgb out(v.width, v.height);
  mr::for_each_pixel_ray(v, [&](int x, int y, const glm::dvec3& dir, double len) {
    const media::Rgb r = mr::reference_segment(fx::test_lut().medium(), f.light, v.eye, dir, 0.0, len);
    for (int c = 0; c < 3; ++c) out.at(x, y, c) = float(r[c]);
  });
  return out;
}

// The farthest view depth of the frame's pixels (the grid's far boundary: every scene point inside).
double max_view_depth(const mr::FrameResult& f) {
  const mr::ReferenceView& v = f.view;
  const glm::dmat4 vp(v.view_proj);
  const glm::dvec3 axis(vp[0][3], vp[1][3], vp[2][3]);
  double z = 0.0;
  mr::for_each_pixel_ray(v, [&](int, int, const glm::dvec3& dir, double len) {
    z = std::max(z, glm::dot(axis, dir) * len);
  });
  return z;
}

// The composite froxels_final = froxels + noscatter · T: T recovered where the scene is bright
// enough against float noise, against the exact e^{−σ_t t} of each pixel's segment.  T is exact
// at the boundaries of each column's centre ray; what is left is the reconstruction: linear in
// depth between boundaries (≤ (σ_t Δ)²/8 for e^{−σ_t t} convex; σ_t = 0.033/m, Δ = far/N ≈
// 0.63 m here: 5e-5) and bilinear across columns at a fixed view depth z, where t = z / cos θ
// varies with the direction: ≈ σ_t z · (1/cos θ)'' h²/8 with h ≈ 0.07 rad the cell's angular size
// and z ≤ 40 m: ≤ 1e-3.  Asserted: |ΔT| ≤ 2e-3.
void expect_composite_transmittance(const mr::FrameResult& f) {
  const mr::ReferenceView& v = f.view;
  const media::Rgb st = fx::test_lut().medium().sigma_t();
  double worst = 0.0;
  int checked = 0;
  mr::for_each_pixel_ray(v, [&](int x, int y, const glm::dvec3& dir, double len) {
    for (int c = 0; c < 3; ++c) {
      const double scene = f.noscatter.at(x, y, c);
      if (!(scene > 1e-3)) continue;  // float noise of (final − froxels)/scene ≤ 1e-7 · final / 1e-3
      const double t = (double(f.froxels_final.at(x, y, c)) - f.froxels.at(x, y, c)) / scene;
      worst = std::max(worst, std::abs(t - std::exp(-st[c] * len)));
      ++checked;
    }
  });
  EXPECT_GT(checked, 100);
  EXPECT_LE(worst, 2e-3);
  std::printf("composite: worst |T - exp(-sigma_t t)| %.3g over %d channel values\n", worst, checked);
}

mr::RenderSettings froxel_settings(mr::LightKind light, int gx, int gy, int slices) {
  mr::RenderSettings s = fx::settings(light, kW, kH);
  s.volume = false;  // the froxel baseline alone
  s.froxels.enabled = true;
  s.froxels.x = gx;
  s.froxels.y = gy;
  s.froxels.slices = slices;
  return s;
}

mr::FrameResult render(const mr::Scene& scene, const mr::LightSetup& light, const mr::RenderSettings& s) {
  fx::device().clear_validation_messages();
  auto f = fx::renderer().render(scene, light, s);
  if (!f) throw std::runtime_error(f.error().message);
  EXPECT_TRUE(fx::device().validation_messages().empty()) << fx::device().validation_messages().front();
  fx::expect_radiance(f.value().froxels, "froxels");
  return std::move(f).value();
}

}  // namespace

// (a) The error sources in a smooth integrand are all second order in the cell size h (the
// midpoint rule of the depth taps per slice, e = O(Δ²) summed over O(1/Δ) slices; linear
// interpolation of the cumulative integral between boundaries; bilinear interpolation across
// columns), so halving h in x, y and depth at once divides the error by 4 asymptotically.  We
// assert an observed order log2(e_coarse/e_fine) ≥ 1.5: halfway between a first-order scheme
// (1, what any lit/unlit or cone-edge leak would give) and the asymptotic 2, leaving room for the
// pre-asymptotic terms of the coarse grid.  The fine grid's error must also stay above the float
// floor (so the ratio measures discretisation, not round-off): 1e-5 relative is ~100× fp32 ε.
TEST(RenderFroxels, UnshadowedOmniConvergesAtSecondOrder) {
  const mr::Scene scene = *mr::make_scene("dusty-room");
  mr::RenderSettings probe = froxel_settings(mr::LightKind::omni, 8, 4, 4);
  probe.froxels.shadowed = false;
  // The omni light 3 m behind and 0.5 m above the eye: out of view, so that the integrand is
  // smooth along every view ray (a light inside the frustum has an in-scatter peaked like 1/b at
  // impact distance b, which no fixed grid resolves: the froxels' known weakness, not measured here).
  mr::LightSetup light = scene.light(mr::LightKind::omni);
  const glm::dvec3 fwd = glm::normalize(scene.camera.target - scene.camera.eye);
  light.position = scene.camera.eye - 3.0 * fwd + glm::dvec3(0.0, 0.5, 0.0);
  const mr::FrameResult first = render(scene, light, probe);
  const mr::ImageRgb ref = unshadowed_reference(first);
  const double far = 1.001 * max_view_depth(first);
  double err[2] = {0.0, 0.0};
  for (int level = 0; level < 2; ++level) {
    const int k = 1 << level;
    mr::RenderSettings s = froxel_settings(mr::LightKind::omni, 16 * k, 9 * k, 32 * k);
    s.froxels.shadowed = false;
    s.froxels.exponential = false;  // uniform slices Δ = far/N (the eye's slice [0, near] included)
    s.froxels.far = far;
    s.froxels.near = far / s.froxels.slices;
    s.froxels.taps = 1;
    const mr::FrameResult fr = render(scene, light, s);
    err[level] = mr::compare_images(fr.froxels, ref).relative_rmse;
    if (level == 1) expect_composite_transmittance(fr);
  }
  const double order = std::log2(err[0] / err[1]);
  std::printf("unshadowed omni: relative RMSE %.4g (16x9x32), %.4g (32x18x64), observed order %.2f\n", err[0], err[1],
              order);
  EXPECT_GT(err[1], 1e-5);
  EXPECT_GE(order, 1.5);
}

// (b) The shadowed sun of the dusty room (shafts through the roof hole; a directional light has
// no source in view, so the error is the shadow edges'), one tap per cell as engines sample: a
// cell straddling a shadow edge in depth sees the step at its one tap only, an O(Δ) error per
// such cell.  The jittered frames offset the tap by the van der Corput sequence and the first
// 1/blend frames are their plain mean, so K = 8 frames are 8 stratified samples per slice: that
// depth error falls by up to 8×, while the transverse (x, y) reconstruction error, which the depth
// jitter does not touch, stays.  So no fixed ratio follows; we assert a decrease of at least 5 %
// (above the frame-to-frame float noise, < 1e-4 relative; measured here: 0.278 → 0.190).
TEST(RenderFroxels, TemporalAccumulationLowersTheShadowedError) {
  const mr::Scene scene = *mr::make_scene("dusty-room");
  mr::RenderSettings s = froxel_settings(mr::LightKind::directional, 32, 18, 16);
  s.froxels.temporal = true;
  s.froxels.blend = 0.05;
  s.froxels.taps = 1;  // the engines' one jittered sample per cell
  s.reset_history = true;
  const mr::LightSetup sun = scene.light(mr::LightKind::directional);
  const mr::FrameResult f1 = render(scene, sun, s);
  const mr::ImageRgb ref = mr::render_reference(fx::test_lut().medium(), f1.light, f1.shadows, f1.view);
  const double e1 = mr::compare_images(f1.froxels, ref).relative_rmse;
  s.reset_history = false;
  mr::FrameResult fk;
  constexpr int kFrames = 8;
  for (int i = 1; i < kFrames; ++i) fk = render(scene, sun, s);
  const double ek = mr::compare_images(fk.froxels, ref).relative_rmse;
  std::printf("shadowed sun 32x18x16, 1 tap: relative RMSE %.4g (1 frame), %.4g (%d frames)\n", e1, ek, kFrames);
  EXPECT_LT(ek, 0.95 * e1);
}

// (c) Bad knobs: one line naming the field and the value, before any work is recorded.
TEST(RenderFroxels, BadKnobsAreRefusedWithTheFieldAndValue) {
  const mr::Scene scene = *mr::make_scene("dusty-room");
  struct Case {
    std::function<void(mr::FroxelSettings&)> edit;
    const char* expect;
  };
  const Case cases[] = {
      {[](mr::FroxelSettings& f) { f.slices = 0; }, "froxels: slices 0 must lie in [2, 1024]"},
      {[](mr::FroxelSettings& f) { f.x = -3; }, "froxels: x -3 must lie in [1, 4096]"},
      {[](mr::FroxelSettings& f) { f.taps = 0; }, "froxels: taps 0 must lie in [1, 64]"},
      {[](mr::FroxelSettings& f) { f.x = 4096; f.y = 2048; f.slices = 1024; },
       "froxels: grid 4096x2048x1024 needs"},
      {[](mr::FroxelSettings& f) { f.near = std::nan(""); }, "froxels: near nan must be positive and finite"},
      {[](mr::FroxelSettings& f) { f.far = 0.25; }, "froxels: far 0.25 must exceed near 0.5"},
      {[](mr::FroxelSettings& f) { f.blend = 0.0; }, "froxels: blend 0 must lie in (0, 1]"},
  };
  for (const Case& c : cases) {
    mr::RenderSettings s = froxel_settings(mr::LightKind::spot, 16, 9, 16);
    c.edit(s.froxels);
    auto f = fx::renderer().render(scene, s);
    ASSERT_FALSE(f.ok()) << c.expect;
    EXPECT_EQ(f.error().message.rfind(c.expect, 0), 0u) << f.error().message;
    EXPECT_EQ(f.error().message.find('\n'), std::string::npos) << f.error().message;
  }
  // The memory cap is the documented one.
  mr::FroxelSettings big;
  big.x = 4096;
  big.y = 2048;
  big.slices = 1024;
  EXPECT_GT(mr::froxel_grid_bytes(big), mr::kFroxelMemoryCapMiB * 1024 * 1024);
  // The renderer stays usable after the refusals.
  const mr::FrameResult ok = render(scene, scene.light(mr::LightKind::spot), froxel_settings(mr::LightKind::spot, 16, 9, 16));
  EXPECT_EQ(ok.froxels.width, kW);
}
