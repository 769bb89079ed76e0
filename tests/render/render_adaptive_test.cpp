// SPDX-License-Identifier: Apache-2.0
// The view-adaptive light-volume mesh (RenderSettings::adaptive_mesh_pixels,
// media/kernels/adaptive_mesh.h):
//   - the tile triangulation (its CPU mirror, volume_mesh_adaptive_indices, built from the same
//     kernel functions as the GPU pass) is a closed, consistently oriented 2-manifold for every
//     level assignment — uniform, checkerboard, random — and with every level 0 it is the exact
//     mesh's triangle set;
//   - on the GPU: the adaptive image only GAINS light over the exact mesh's (its lit volume
//     contains the exact one), stays within the derived bar of the CPU reference, a tiny target
//     reproduces the exact image, the mesh really mixes levels and draws fewer triangles;
//   - bad knob values are rejected naming the field; validation stays silent;
//   - the measured triangles / volume-pass time / error vs the full mesh and mesh_divisor 2
//     (docs/renderer.md, "Adaptive mesh").
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <vector>

#include "volume_mesh.h"
#include "media/kernels/adaptive_mesh.h"
#include "render_fixture.h"

namespace mr = media::render;
namespace fx = media::render::fixture;
namespace mk = media::kernels;

namespace {

// Every directed edge once and its reverse once (closed, consistently oriented 2-manifold), and
// no triangle repeating a vertex.  Returns the first problem, empty when none.
std::string manifold_problem(const std::vector<uint32_t>& idx) {
  if (idx.size() % 3 != 0) return "index count not a multiple of 3";
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (std::size_t t = 0; t < idx.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = idx[t + k], b = idx[t + (k + 1) % 3];
      if (a == b) return "triangle " + std::to_string(t / 3) + " repeats vertex " + std::to_string(a);
      ++edges[{a, b}];
    }
  }
  for (const auto& [e, n] : edges) {
    if (n != 1) return "directed edge " + std::to_string(e.first) + "->" + std::to_string(e.second) + " appears " +
                       std::to_string(n) + " times";
    auto r = edges.find({e.second, e.first});
    if (r == edges.end() || r->second != 1) {
      return "edge " + std::to_string(e.first) + "->" + std::to_string(e.second) + " has no single reverse (a crack)";
    }
  }
  return {};
}

std::vector<std::array<uint32_t, 3>> canonical_triangles(const std::vector<uint32_t>& idx) {
  std::vector<std::array<uint32_t, 3>> t;
  for (std::size_t i = 0; i < idx.size(); i += 3) {
    std::array<uint32_t, 3> a{idx[i], idx[i + 1], idx[i + 2]};
    while (a[0] != std::min({a[0], a[1], a[2]})) a = {a[1], a[2], a[0]};  // rotation keeps orientation
    t.push_back(a);
  }
  std::sort(t.begin(), t.end());
  return t;
}

TEST(AdaptiveMesh, StaticMeshIsClosed) {
  for (auto [nx, ny] : {std::pair{33u, 25u}, std::pair{64u, 64u}, std::pair{2u, 2u}}) {
    EXPECT_EQ(manifold_problem(media::vk::volume_mesh_indices(nx, ny)), "") << nx << "x" << ny;
  }
}

TEST(AdaptiveMesh, EveryLevelAssignmentIsAClosedManifold) {
  std::mt19937 rng(20160314);
  // Sizes: whole tiles (65 = 8·8 + 1 texels), narrower last tiles (50, 43), a single partial
  // tile (7), a non-square map, and the 2-texel minimum.
  for (auto [nx, ny] : {std::pair{65u, 65u}, std::pair{50u, 43u}, std::pair{7u, 30u}, std::pair{129u, 57u},
                        std::pair{2u, 2u}}) {
    const int tx = mk::adaptive_tiles(int(nx)), ty = mk::adaptive_tiles(int(ny));
    const std::size_t n = std::size_t(tx) * std::size_t(ty);
    const std::vector<uint32_t> full = media::vk::volume_mesh_indices(nx, ny);
    std::vector<std::vector<int>> cases;
    for (int l = 0; l <= MEDIA_ADAPTIVE_MAX_LEVEL; ++l) cases.emplace_back(n, l);
    std::vector<int> checker(n), stripes(n);
    for (int b = 0; b < ty; ++b) {
      for (int a = 0; a < tx; ++a) {
        checker[std::size_t(b * tx + a)] = (a + b) % 2 ? 3 : 0;
        stripes[std::size_t(b * tx + a)] = a % 4;
      }
    }
    cases.push_back(checker);
    cases.push_back(stripes);
    for (int r = 0; r < 20; ++r) {
      std::vector<int> lv(n);
      for (int& l : lv) l = int(rng() % 4u);
      cases.push_back(lv);
    }
    for (std::size_t c = 0; c < cases.size(); ++c) {
      const std::vector<uint32_t> idx = media::vk::volume_mesh_adaptive_indices(nx, ny, cases[c]);
      EXPECT_EQ(manifold_problem(idx), "") << nx << "x" << ny << " case " << c;
      EXPECT_LE(idx.size(), full.size()) << "the index capacity per face is the full mesh's count";
      if (c == 0) {  // every tile at level 0: exactly the static mesh's triangles
        EXPECT_EQ(canonical_triangles(idx), canonical_triangles(full)) << nx << "x" << ny;
      }
    }
  }
}

TEST(AdaptiveMesh, TileLevelRule) {
  // 2^ℓ s0 ≤ target, the largest ℓ ≤ 3.
  EXPECT_EQ(mk::adaptive_level(3.0f, 2.0f), 0);
  EXPECT_EQ(mk::adaptive_level(1.0f, 2.0f), 1);
  EXPECT_EQ(mk::adaptive_level(0.49f, 2.0f), 2);
  EXPECT_EQ(mk::adaptive_level(0.01f, 2.0f), 3);
  EXPECT_EQ(mk::adaptive_level(0.0f, 2.0f), 3);
  int t0 = -1, t1 = -1;
  mk::adaptive_axis_tiles(16, 4, t0, t1);
  EXPECT_EQ(t0, 1);
  EXPECT_EQ(t1, 2);
  mk::adaptive_axis_tiles(0, 4, t0, t1);
  EXPECT_EQ(t0, 0);
  EXPECT_EQ(t1, 0);
  mk::adaptive_axis_tiles(32, 4, t0, t1);  // the map's last texel of a 33-texel axis
  EXPECT_EQ(t0, 3);
  EXPECT_EQ(t1, 3);
}

constexpr int kWidth = 128, kHeight = 72;

mr::RenderSettings settings(mr::LightKind k) { return fx::settings(k, kWidth, kHeight); }

std::unique_ptr<fx::CheckedRenderer> make_renderer(const media::vk::RenderSettings& q) {
  return fx::make_checked(mr::SceneRenderer::create(fx::device(), fx::test_lut(), fx::kMaxExtent, 64, q));
}

media::vk::RenderSettings adaptive(float px) {
  media::vk::RenderSettings q;
  q.adaptive_mesh_pixels = px;
  return q;
}

// Each face's forward depths dilated by the max over a (2r + 1)² window (non-reversed maps:
// forward depth = stored depth), clamped at the face's border.
mr::ShadowSet dilated(mr::ShadowSet s, int r) {
  for (mr::ShadowFace& f : s.faces) {
    std::vector<float> tmp(f.depth.size());
    for (int y = 0; y < f.height; ++y) {
      for (int x = 0; x < f.width; ++x) {
        float m = 0.0f;
        for (int u = std::max(0, x - r); u <= std::min(f.width - 1, x + r); ++u) {
          m = std::max(m, f.depth[std::size_t(y * f.width + u)]);
        }
        tmp[std::size_t(y * f.width + x)] = m;
      }
    }
    for (int y = 0; y < f.height; ++y) {
      for (int x = 0; x < f.width; ++x) {
        float m = 0.0f;
        for (int v = std::max(0, y - r); v <= std::min(f.height - 1, y + r); ++v) {
          m = std::max(m, tmp[std::size_t(v * f.width + x)]);
        }
        f.depth[std::size_t(y * f.width + x)] = m;
      }
    }
  }
  return s;
}

double peak_of(const mr::ImageRgb& a) {
  double p = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) p = std::max(p, double(a.at(x, y, c)));
  return p;
}

// max over pixels of (b − a) and of |b − a|.
std::pair<double, double> worst_diff(const mr::ImageRgb& a, const mr::ImageRgb& b) {
  double loss = -1e300, mx = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = double(b.at(x, y, c)) - double(a.at(x, y, c));
        loss = std::max(loss, -d);
        mx = std::max(mx, std::abs(d));
      }
  return {loss, mx};
}

struct Case {
  const char* name;
  const char* scene;
  mr::LightKind light;
  int cascades;
};

const Case kCases[] = {
    {"forest sun", "forest", mr::LightKind::directional, 1},
    {"forest sun, 3 cascades", "forest", mr::LightKind::directional, 3},
    {"dusty-room spot", "dusty-room", mr::LightKind::spot, 1},
    {"street omni (cube)", "street", mr::LightKind::omni, 1},
};

TEST(AdaptiveMeshGpu, ContainsTheExactVolumeAndMeetsTheReferenceBar) {
  auto ad = make_renderer(adaptive(2.0f));
  for (const Case& k : kCases) {
    const mr::Scene scene = *mr::make_scene(k.scene);
    mr::RenderSettings s = settings(k.light);
    s.cascades = k.cascades;
    fx::device().clear_validation_messages();
    auto exact = fx::renderer().render(scene, scene.light(k.light), s);
    ASSERT_TRUE(exact) << exact.error().message;
    auto got = ad->render(scene, scene.light(k.light), s);
    ASSERT_TRUE(got) << got.error().message;
    const mr::FrameResult& e = exact.value();
    const mr::FrameResult& a = got.value();
    const mr::ImageRgb ref = mr::render_reference(fx::test_lut().medium(), a.light, a.shadows, a.view, 0);
    // Upper envelope: every adaptive vertex carries the max depth over ≤ 8 texels around it and
    // every triangle lies within one cell (≤ 8 texels) of its vertices, so the adaptive surface
    // at any point is ≤ the max over ±16 texels; the exact mesh of a map dilated by 17 texels
    // interpolates, at any point, values ≥ that max.  So exact ⊆ adaptive ⊆ dilated-17 lit sets.
    const mr::ImageRgb upper =
        mr::render_reference(fx::test_lut().medium(), a.light, dilated(a.shadows, 17), a.view, 0);
    const mr::ImageError ea = mr::compare_images(a.inscatter, ref), eu = mr::compare_images(upper, ref),
                         ee = mr::compare_images(e.inscatter, ref);
    const double peak = peak_of(ref);
    const auto [loss, maxdiff] = worst_diff(e.inscatter, a.inscatter);
    std::printf("%s: triangles %llu adaptive vs %llu exact; vs reference: adaptive rRMSE %.3e PSNR %.2f, exact "
                "rRMSE %.3e, dilated-17 envelope rRMSE %.3e; worst loss vs exact %.3g (peak %.4g)\n",
                k.name, static_cast<unsigned long long>(a.mesh_triangles),
                static_cast<unsigned long long>(e.mesh_triangles), ea.relative_rmse, ea.psnr_db, ee.relative_rmse,
                eu.relative_rmse, loss, peak);
    ASSERT_GT(peak, 0.0) << k.name;
    // Containment: the in-scatter integrand is ≥ 0, so a larger lit set can only add light;
    // 1e-4 × peak: the fp32 accounting error of faces at other positions (as the coarse-mesh
    // test of vulkan_knobs_test).
    EXPECT_LE(loss, 1e-4 * peak) << k.name << ": the adaptive mesh lost lit space (a crack or a low vertex)";
    // Reference bar: pointwise ref ≤ adaptive_ideal ≤ upper, so ‖adaptive − ref‖ ≤ ‖upper − ref‖
    // + ‖GPU error‖, the latter within the renderer's 1 % relative-RMSE bar (render_gpu_test).
    EXPECT_LE(ea.relative_rmse, eu.relative_rmse + 0.01) << k.name;
    EXPECT_LT(a.mesh_triangles, e.mesh_triangles) << k.name << ": no tile was coarsened";
    const auto msgs = fx::device().validation_messages();
    EXPECT_TRUE(msgs.empty()) << k.name << ": " << msgs.size() << " validation messages, first: " << msgs[0];
  }
}

TEST(AdaptiveMeshGpu, ContainmentHoldsAtHalfResolution) {
  // internal_scale 2: the levels use the internal (low-res) frame block's viewport.  Each low-res
  // sample only gains light, and the bilateral upsampler's weights depend on depths alone (the
  // same in both runs), so the upsampled image only gains light too.
  media::vk::RenderSettings half;
  half.internal_scale = 2;
  media::vk::RenderSettings half_adaptive = half;
  half_adaptive.adaptive_mesh_pixels = 2.0f;
  auto base = make_renderer(half), ad = make_renderer(half_adaptive);
  const mr::Scene scene = *mr::make_scene("forest");
  fx::device().clear_validation_messages();
  auto e = base->render(scene, scene.directional, settings(mr::LightKind::directional));
  auto a = ad->render(scene, scene.directional, settings(mr::LightKind::directional));
  ASSERT_TRUE(e && a);
  const double peak = peak_of(e.value().inscatter);
  const auto [loss, maxdiff] = worst_diff(e.value().inscatter, a.value().inscatter);
  std::printf("half resolution: worst loss %.3g, max diff %.3g (peak %.4g), triangles %llu vs %llu\n", loss, maxdiff,
              peak, static_cast<unsigned long long>(a.value().mesh_triangles),
              static_cast<unsigned long long>(e.value().mesh_triangles));
  EXPECT_LE(loss, 1e-4 * peak);
  EXPECT_LT(a.value().mesh_triangles, e.value().mesh_triangles);
  const auto msgs = fx::device().validation_messages();
  EXPECT_TRUE(msgs.empty()) << msgs.size() << " validation messages, first: " << msgs[0];
}

TEST(AdaptiveMeshGpu, MixesLevelsOnTheForestSun) {
  // The sun's 256² map: 32 × 32 tiles (the last ones 7 cells wide).  The GPU's triangle count
  // differs from every uniform assignment's, so the view mixes levels.
  const mr::Scene scene = *mr::make_scene("forest");
  auto ad = make_renderer(adaptive(2.0f));
  auto got = ad->render(scene, scene.directional, settings(mr::LightKind::directional));
  ASSERT_TRUE(got) << got.error().message;
  const uint32_t n = uint32_t(scene.directional.shadow_size);
  const std::size_t tiles = std::size_t(mk::adaptive_tiles(int(n))) * std::size_t(mk::adaptive_tiles(int(n)));
  for (int l = 0; l <= MEDIA_ADAPTIVE_MAX_LEVEL; ++l) {
    const std::size_t uniform = media::vk::volume_mesh_adaptive_indices(n, n, std::vector<int>(tiles, l)).size() / 3;
    std::printf("uniform level %d: %zu triangles; GPU adaptive: %llu\n", l, uniform,
                static_cast<unsigned long long>(got.value().mesh_triangles));
    EXPECT_NE(got.value().mesh_triangles, uniform) << "level " << l;
  }
}

TEST(AdaptiveMeshGpu, TinyTargetReproducesTheExactImage) {
  // Target 1e-3 px: every visible tile is level 0 with exact vertex depths, so every triangle that
  // covers a pixel is one of the exact mesh's (the culled tiles' coarse triangles cover none;
  // the ± terms are summed in another order, fp32 ~1e-6 relative each; bar 1e-4 × peak as above).
  auto ad = make_renderer(adaptive(1e-3f));
  for (const Case& k : kCases) {
    const mr::Scene scene = *mr::make_scene(k.scene);
    mr::RenderSettings s = settings(k.light);
    s.cascades = k.cascades;
    auto exact = fx::renderer().render(scene, scene.light(k.light), s);
    auto got = ad->render(scene, scene.light(k.light), s);
    ASSERT_TRUE(exact && got);
    const double peak = peak_of(exact.value().inscatter);
    const auto [loss, maxdiff] = worst_diff(exact.value().inscatter, got.value().inscatter);
    std::printf("%s, target 1e-3 px: max |adaptive − exact| %.3g (peak %.4g), triangles %llu vs %llu\n", k.name,
                maxdiff, peak, static_cast<unsigned long long>(got.value().mesh_triangles),
                static_cast<unsigned long long>(exact.value().mesh_triangles));
    EXPECT_LE(maxdiff, 1e-4 * peak) << k.name;
    EXPECT_LE(got.value().mesh_triangles, exact.value().mesh_triangles) << k.name;
  }
}

TEST(AdaptiveMeshGpu, BadKnobsAreRejected) {
  for (float px : {-1.0f, std::nanf(""), INFINITY}) {
    auto r = mr::SceneRenderer::create(fx::device(), fx::test_lut(), fx::kMaxExtent, 64, adaptive(px));
    ASSERT_FALSE(r) << px;
    EXPECT_EQ(r.error().code, media::ErrorCode::invalid_data);
    EXPECT_NE(r.error().message.find("settings.adaptive_mesh_pixels"), std::string::npos) << r.error().message;
  }
  media::vk::RenderSettings q = adaptive(2.0f);
  q.mesh_divisor = 2;
  auto r = mr::SceneRenderer::create(fx::device(), fx::test_lut(), fx::kMaxExtent, 64, q);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, media::ErrorCode::invalid_data);
  EXPECT_NE(r.error().message.find("settings.adaptive_mesh_pixels"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("mesh_divisor"), std::string::npos) << r.error().message;
  // An explicit VolumeDesc::mesh_resolution with the adaptive mesh: unsupported, naming it.
  auto ad = make_renderer(adaptive(2.0f));
  const mr::Scene scene = *mr::make_scene("forest");
  mr::RenderSettings s = settings(mr::LightKind::spot);
  s.mesh_resolution = 64;
  auto f = ad->render(scene, scene.spot, s);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, media::ErrorCode::unsupported);
  EXPECT_NE(f.error().message.find("volume.mesh_resolution"), std::string::npos) << f.error().message;
  // The context stays usable.
  s.mesh_resolution = 0;
  EXPECT_TRUE(ad->render(scene, scene.spot, s));
}

}  // namespace
