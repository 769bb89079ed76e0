// SPDX-License-Identifier: Apache-2.0
// The light's default distance clamp is scale-free: a scene modelled in units 1e4 times smaller
// (a 10 m room as a millimetre model, the medium's coefficients 1e4 times larger per unit)
// renders, with the default settings, the picture of the unit-scale scene; and an eye exactly at
// an omni light gives finite values.
//
// Scaling every length by s (positions, planes, 1/σ) maps each pixel ray onto the scaled one:
// L = I ∫ σ_s p e^{−σ_t (t + r)} / r² dt takes σ_s → σ_s/s, dt → s dt, r² → s² r², so the
// scaled in-scatter is the unit one times 1/s², which the intensity I·s² undoes.  An absolute
// clamp h_eff ≥ min_distance breaks this (1e-3 units is 10 m at s = 1e-4: every ray of the room
// passes closer to the light); the relative clamp h_eff ≥ 1e-6 |P − eye| scales with the scene.
#include <gtest/gtest.h>

#include <cmath>

#include "render_fixture.h"

namespace media::render {
namespace {

constexpr double kScale = 1e-4;

Medium scaled_medium(const Medium& m, double s) {
  std::vector<PhaseTerm> terms = m.terms();
  for (PhaseTerm& t : terms) t.sigma_s = t.sigma_s / s;
  return Medium(terms, m.absorption() / s, m.mode());
}

Scene scaled_scene(Scene sc, double s) {
  for (Vertex& v : sc.mesh.vertices) v.position = glm::vec3(glm::dvec3(v.position) * s);
  sc.camera.eye *= s;
  sc.camera.target *= s;
  sc.camera.near_plane *= s;
  sc.camera.far_plane *= s;
  for (LightKind k : {LightKind::directional, LightKind::spot, LightKind::omni}) {
    LightSetup& l = sc.light(k);
    l.position *= s;
    l.near_plane *= s;
    l.far_plane *= s;
    if (k != LightKind::directional) l.intensity *= s * s;  // keeps L: see the file comment
  }
  return sc;
}

LutOptions small_table() {
  LutOptions o;
  o.nx = 256;
  o.nz = 64;
  return o;
}

struct Pair {
  std::unique_ptr<fixture::CheckedRenderer> unit, scaled;
};

Pair& renderers() {
  static Pair p = [] {
    static const Medium m = fixture::test_medium();
    static const MediumLut unit_lut = MediumLut::build(m, small_table());
    static const MediumLut scaled_lut = MediumLut::build(scaled_medium(m, kScale), small_table());
    Pair q;
    q.unit = fixture::make_checked(SceneRenderer::create(fixture::device(), unit_lut, fixture::kMaxExtent));
    q.scaled = fixture::make_checked(SceneRenderer::create(fixture::device(), scaled_lut, fixture::kMaxExtent));
    return q;
  }();
  return p;
}

RenderSettings settings(LightKind k, double s) {
  RenderSettings rs;
  rs.width = 96;
  rs.height = 54;
  rs.light = k;
  rs.surface_offset *= s;  // a length
  return rs;
}

TEST(LightScale, MillimetreSceneMatchesTheUnitScene) {
  const Scene unit = make_scene("dusty-room").value();
  const Scene small = scaled_scene(unit, kScale);
  for (LightKind k : {LightKind::spot, LightKind::omni}) {
    auto a = renderers().unit->render(unit, settings(k, 1.0));
    ASSERT_TRUE(a) << a.error().message;
    auto b = renderers().scaled->render(small, settings(k, kScale));
    ASSERT_TRUE(b) << b.error().message;
    const ImageError e = compare_images(b.value().inscatter, a.value().inscatter);
    ASSERT_GT(e.peak, 0.0) << to_string(k);
    // The same rays in fp32 at another scale: every coordinate carries its own rounding (2^-24
    // relative, times the ~1e2 condition of the clipped segment ends and table coordinates near
    // the light), so lit pixels agree to ~1e-5 relative; a shadow-mesh or cone edge through a
    // pixel centre may round to the other side in one image — a few pixels out of 5184.  The
    // relative RMSE bound 2e-3 admits both (measured: 1.2e-4 spot, 2.2e-5 omni); the absolute
    // clamp of 1e-3 units gave 0.995 (every ray of the millimetre room passes within 1e-3 units
    // of the light).
    EXPECT_LT(e.relative_rmse, 2e-3) << to_string(k) << ": max |diff| " << e.max_abs << " of peak " << e.peak
                                     << " at (" << e.max_x << ", " << e.max_y << ")";
  }
}

// Every pixel ray starts at the light: the in-scatter diverges, the GPU's floor of the clamp
// (media::vk::gpu_distance_floor) keeps each value finite (CheckedRenderer checks every pixel is
// finite and ≥ 0), and the light still lights the room.
TEST(LightScale, EyeAtTheOmniLightIsFinite) {
  for (double s : {1.0, kScale}) {
    Scene sc = make_scene("dusty-room").value();
    sc.omni.position = sc.camera.eye;
    if (s != 1.0) sc = scaled_scene(sc, s);
    fixture::CheckedRenderer& r = s == 1.0 ? *renderers().unit : *renderers().scaled;
    auto f = r.render(sc, settings(LightKind::omni, s));
    ASSERT_TRUE(f) << f.error().message;
    double peak = 0.0;
    for (float v : f.value().inscatter.rgb) peak = std::max(peak, double(v));
    EXPECT_GT(peak, 0.0) << s;
    EXPECT_TRUE(std::isfinite(peak)) << s;
  }
}

}  // namespace
}  // namespace media::render
