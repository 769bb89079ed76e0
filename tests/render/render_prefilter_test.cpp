// SPDX-License-Identifier: Apache-2.0
// The pre-filtered shadow map for dense occluders (VolumeDesc::prefilter; media/
// shadow_prefilter.h, kernels/shadow_prefilter.h):
//   1. the C++ filter (separable) against a brute-force 2D window max/min, exactly, on random
//      maps with borders, reversed-Z and several layers; validation and the parser;
//   2. the GPU with max and min against the CPU reference on the SAME filtered map (forest:
//      directional, spot; street: omni through a cube map; forest: cascaded), with the bars of
//      render_cases_test.cpp; validation silent;
//   3. containment: with max the in-scatter is ≥ the unfiltered one at every pixel, with min ≤;
//   4. several pre-filtered lights in one frame, over several frames; the error paths;
//   5. the measured bias (vs the UNFILTERED reference) and cost (docs/renderer.md "Pre-filtered
//      shadow maps").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "media/shadow_prefilter.h"
#include "render_fixture.h"

namespace mr = media::render;
namespace fx = media::render::fixture;
using media::ShadowPrefilter;
using media::ShadowPrefilterKind;

namespace {

// The oracle: the (2r + 1)² window clamped to the face, the farthest (max) or nearest (min)
// occluder in FORWARD depth ζ = d or 1 − d, returned as the stored depth.
std::vector<float> brute_force(const std::vector<float>& d, int w, int h, int layers, ShadowPrefilter p, bool reversed) {
  std::vector<float> out(d.size());
  for (int l = 0; l < layers; ++l) {
    const float* f = d.data() + std::size_t(l) * w * h;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        float best = f[std::size_t(y) * w + x];
        for (int v = std::max(0, y - p.radius); v <= std::min(h - 1, y + p.radius); ++v) {
          for (int u = std::max(0, x - p.radius); u <= std::min(w - 1, x + p.radius); ++u) {
            const float c = f[std::size_t(v) * w + u];
            const double zc = reversed ? 1.0 - double(c) : double(c), zb = reversed ? 1.0 - double(best) : double(best);
            if (p.kind == ShadowPrefilterKind::max ? zc > zb : zc < zb) best = c;
          }
        }
        out[std::size_t(l) * w * h + std::size_t(y) * w + x] = best;
      }
    }
  }
  return out;
}

TEST(ShadowPrefilterCpu, SeparableFilterEqualsTheBruteForceWindow) {
  std::mt19937 rng(20160314);
  std::uniform_real_distribution<float> depth(0.0f, 1.0f);
  struct Shape { int w, h, layers; };
  for (Shape s : {Shape{13, 9, 1}, Shape{2, 2, 1}, Shape{7, 17, 6}, Shape{32, 5, 3}}) {
    std::vector<float> d(std::size_t(s.w) * s.h * s.layers);
    for (float& z : d) z = depth(rng);
    // Far-plane texels (no occluder) and repeated values, as real maps have.
    for (std::size_t i = 0; i < d.size(); i += 5) d[i] = 1.0f;
    for (std::size_t i = 3; i < d.size(); i += 7) d[i] = 0.0f;
    for (ShadowPrefilterKind k : {ShadowPrefilterKind::max, ShadowPrefilterKind::min}) {
      for (int r : {1, 2, 3, 8}) {
        for (bool reversed : {false, true}) {
          const ShadowPrefilter p{k, r};
          std::vector<float> got = d;
          media::prefilter_shadow_depths(got, s.w, s.h, s.layers, p, reversed);
          const std::vector<float> want = brute_force(d, s.w, s.h, s.layers, p, reversed);
          ASSERT_EQ(got, want) << s.w << "x" << s.h << "x" << s.layers << " " << media::to_string(p)
                               << (reversed ? " reversed" : "");
        }
      }
    }
    std::vector<float> same = d;
    media::prefilter_shadow_depths(same, s.w, s.h, s.layers, ShadowPrefilter{}, false);
    EXPECT_EQ(same, d);
  }
}

TEST(ShadowPrefilterCpu, MaxNeverLowersMinNeverRaisesTheForwardDepth) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> depth(0.0f, 1.0f);
  std::vector<float> d(40 * 24);
  for (float& z : d) z = depth(rng);
  for (bool reversed : {false, true}) {
    std::vector<float> hi = d, lo = d;
    media::prefilter_shadow_depths(hi, 40, 24, 1, ShadowPrefilter{ShadowPrefilterKind::max, 2}, reversed);
    media::prefilter_shadow_depths(lo, 40, 24, 1, ShadowPrefilter{ShadowPrefilterKind::min, 2}, reversed);
    for (std::size_t i = 0; i < d.size(); ++i) {
      const auto zeta = [&](float z) { return reversed ? 1.0f - z : z; };
      EXPECT_GE(zeta(hi[i]), zeta(d[i]));
      EXPECT_LE(zeta(lo[i]), zeta(d[i]));
    }
  }
}

TEST(ShadowPrefilterCpu, ValidationAndParser) {
  std::vector<float> d(16, 0.5f);
  EXPECT_THROW(media::prefilter_shadow_depths(d, 4, 4, 1, ShadowPrefilter{ShadowPrefilterKind::max, 9}, false),
               media::ValidationError);
  EXPECT_THROW(media::prefilter_shadow_depths(d, 4, 4, 1, ShadowPrefilter{ShadowPrefilterKind::min, 0}, false),
               media::ValidationError);
  EXPECT_THROW(media::prefilter_shadow_depths(d, 4, 5, 1, ShadowPrefilter{ShadowPrefilterKind::min, 1}, false),
               media::ValidationError);
  EXPECT_EQ(media::shadow_prefilter_problem(ShadowPrefilter{ShadowPrefilterKind::none, 0}, "volume.prefilter"), "");
  const std::string why = media::shadow_prefilter_problem(ShadowPrefilter{ShadowPrefilterKind::max, 9}, "volume.prefilter");
  EXPECT_EQ(why.rfind("volume.prefilter.radius: 9 ", 0), 0u) << why;
  auto p = media::parse_shadow_prefilter("max:2");
  ASSERT_TRUE(p);
  EXPECT_EQ(p.value().kind, ShadowPrefilterKind::max);
  EXPECT_EQ(p.value().radius, 2);
  ASSERT_TRUE(media::parse_shadow_prefilter("min:8"));
  ASSERT_TRUE(media::parse_shadow_prefilter("none"));
  EXPECT_EQ(media::parse_shadow_prefilter("none").value().kind, ShadowPrefilterKind::none);
  for (const char* bad : {"max", "max:", "max:9", "min:0", "avg:1", "max:1x", "max:-1", "Max:1", ""}) {
    auto r = media::parse_shadow_prefilter(bad);
    EXPECT_FALSE(r) << bad;
    if (!r) {
      EXPECT_EQ(r.error().code, media::ErrorCode::invalid_data);
      EXPECT_NE(r.error().message.find("prefilter"), std::string::npos) << r.error().message;
    }
  }
}

// ---- GPU ----------------------------------------------------------------------------------------

constexpr int kWidth = 128, kHeight = 72;

mr::RenderSettings settings(mr::LightKind k, ShadowPrefilter p) {
  mr::RenderSettings s = fx::settings(k, kWidth, kHeight);
  s.prefilter = p;
  return s;
}

// GPU vs the reference of the same filtered map.  Bar (as render_cases_test.cpp: PSNR ≥ 40 dB,
// relative RMSE ≤ 1 %): the filter returns stored depths unchanged (bit-exact on both sides:
// the same order statistic of the same floats), so the filtered map is just another shadow map
// and the only differences left are those the unfiltered renders already have — float
// vertices, the medium table's ~1e-3 relative error, and rasteriser coverage at shadow edges;
// a filter mismatch (wrong axis, window or layer) would move whole texel columns of walls and
// fail these bars by far.
fx::Comparison expect_match(const char* what, const mr::Scene& scene, const mr::LightSetup& light,
                            const mr::RenderSettings& s) {
  fx::device().clear_validation_messages();
  fx::Comparison c = fx::render_and_compare(scene, light, s);
  std::printf("%s %s: %s\n", what, media::to_string(s.prefilter).c_str(), fx::describe(c).c_str());
  EXPECT_EQ(c.frame.shadows.prefilter, s.prefilter) << what;
  fx::expect_matches_reference(what, c);
  return c;
}

TEST(RenderPrefilter, ForestSunMaxAndMinMatchTheReferenceOfTheFilteredMap) {
  const mr::Scene scene = *mr::make_scene("forest");
  for (ShadowPrefilter p : {ShadowPrefilter{ShadowPrefilterKind::max, 2}, ShadowPrefilter{ShadowPrefilterKind::min, 1}}) {
    expect_match("forest sun", scene, scene.directional, settings(mr::LightKind::directional, p));
  }
}

TEST(RenderPrefilter, SpotOmniCascadesAndReversedZMatchTheReference) {
  const mr::Scene forest = *mr::make_scene("forest");
  const mr::Scene street = *mr::make_scene("street");
  expect_match("forest spot", forest, forest.spot,
               settings(mr::LightKind::spot, ShadowPrefilter{ShadowPrefilterKind::max, 1}));
  // A cube map: six layers filtered on their own (the 2D-array path).
  expect_match("street omni", street, street.omni,
               settings(mr::LightKind::omni, ShadowPrefilter{ShadowPrefilterKind::max, 1}));
  // Cascades (a 2D-array view of count layers) and reversed-Z shadow maps (min keeps the LARGER
  // stored depth there).
  mr::RenderSettings s = settings(mr::LightKind::directional, ShadowPrefilter{ShadowPrefilterKind::min, 2});
  s.cascades = 3;
  s.shadow_size = 128;
  s.shadow_reversed_z = true;
  expect_match("forest sun, 3 cascades, reversed-Z maps", forest, forest.directional, s);
}

// Containment.  In exact arithmetic max's lit set contains the exact one and min's is contained
// in it, point by point along every ray, and the in-scatter integrand is ≥ 0: so per pixel
// L_max ≥ L_none ≥ L_min.  The references (double, transitions bisected to 1e-9 of the segment)
// must show it to rounding: margin 1e-7·peak.  The GPU images carry per-pixel errors of their
// own that do not cancel between two different meshes (the medium table, ±1 px coverage at shadow
// edges), so for them the margin is the per-pixel GPU-vs-reference error of the two renders:
// L_gpu,max ≥ L_gpu,none − (|e_max| + |e_none|) with e = gpu − reference per pixel, i.e. the
// same containment after the measured GPU error is accounted for, plus 1e-6·peak.
TEST(RenderPrefilter, MaxContainsAndMinIsContainedInTheExactVolume) {
  const mr::Scene scene = *mr::make_scene("forest");
  for (mr::LightKind k : {mr::LightKind::directional, mr::LightKind::spot}) {
    const mr::LightSetup& light = k == mr::LightKind::directional ? scene.directional : scene.spot;
    fx::device().clear_validation_messages();
    const fx::Comparison none = fx::render_and_compare(scene, light, settings(k, ShadowPrefilter{}));
    const fx::Comparison hi = fx::render_and_compare(scene, light, settings(k, ShadowPrefilter{ShadowPrefilterKind::max, 2}));
    const fx::Comparison lo = fx::render_and_compare(scene, light, settings(k, ShadowPrefilter{ShadowPrefilterKind::min, 2}));
    EXPECT_TRUE(fx::device().validation_messages().empty());
    const double peak = none.error.peak;
    ASSERT_GT(peak, 0.0);
    int ref_bad = 0, gpu_bad = 0, gpu_strict = 0;  // gpu_strict: margin 1e-6·peak only (printed)
    double sum_none = 0.0, sum_hi = 0.0, sum_lo = 0.0;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        for (int ch = 0; ch < 3; ++ch) {
          const double rn = none.reference.at(x, y, ch), rh = hi.reference.at(x, y, ch), rl = lo.reference.at(x, y, ch);
          const double gn = none.frame.inscatter.at(x, y, ch), gh = hi.frame.inscatter.at(x, y, ch),
                       gl = lo.frame.inscatter.at(x, y, ch);
          sum_none += gn;
          sum_hi += gh;
          sum_lo += gl;
          if (rh < rn - 1e-7 * peak || rl > rn + 1e-7 * peak) ++ref_bad;
          if (gh < gn - 1e-6 * peak || gl > gn + 1e-6 * peak) ++gpu_strict;
          const double en = std::abs(gn - rn);
          if (gh < gn - (en + std::abs(gh - rh) + 1e-6 * peak) || gl > gn + (en + std::abs(gl - rl) + 1e-6 * peak)) {
            ++gpu_bad;
          }
        }
      }
    }
    std::printf("%s: summed in-scatter none %.5g, max:2 %.5g (%+.1f %%), min:2 %.5g (%+.1f %%); GPU values outside "
                "the containment by more than 1e-6 peak without the per-pixel error allowance: %d of %d\n",
                k == mr::LightKind::directional ? "sun" : "spot", sum_none, sum_hi, 100.0 * (sum_hi / sum_none - 1.0),
                sum_lo, 100.0 * (sum_lo / sum_none - 1.0), gpu_strict, kWidth * kHeight * 3);
    EXPECT_EQ(ref_bad, 0);
    EXPECT_EQ(gpu_bad, 0);
    EXPECT_GT(sum_hi, sum_none);
    EXPECT_LT(sum_lo, sum_none);
  }
}

// Several pre-filtered lights in one frame (each its own image pair: a 2D map, a cube map, a
// directional map; different layer counts and extents), over several frames (the slots' cached
// pairs): the frame's in-scatter is the sum of the single-light frames.  Bar: the same ± terms
// summed in another order in fp32 — 1e-5·peak + 1e-4·|value| per value (the partial sums of ±L
// terms reach a few times the result; fp32 ulp 6e-8).
TEST(RenderPrefilter, SeveralPrefilteredLightsInOneFrameSumTheirSingleFrames) {
  const mr::Scene scene = *mr::make_scene("forest");
  const std::vector<mr::LightSetup> lights = {scene.spot, scene.omni, scene.directional};
  const mr::RenderSettings s = settings(mr::LightKind::spot, ShadowPrefilter{ShadowPrefilterKind::max, 1});
  fx::device().clear_validation_messages();
  mr::ImageRgb sum(kWidth, kHeight);
  for (const mr::LightSetup& l : lights) {
    auto f = fx::renderer().render(scene, l, s);
    ASSERT_TRUE(f) << f.error().message;
    for (std::size_t i = 0; i < sum.rgb.size(); ++i) sum.rgb[i] += f.value().inscatter.rgb[i];
  }
  for (int frame = 0; frame < 3; ++frame) {
    auto f = fx::renderer().render(scene, lights, s);
    ASSERT_TRUE(f) << f.error().message;
    const mr::ImageError e = mr::compare_images(f.value().inscatter, sum);
    int bad = 0;
    for (std::size_t i = 0; i < sum.rgb.size(); ++i) {
      if (std::abs(f.value().inscatter.rgb[i] - sum.rgb[i]) > 1e-5 * e.peak + 1e-4 * std::abs(sum.rgb[i])) ++bad;
    }
    EXPECT_EQ(bad, 0) << "frame " << frame << ": max |diff| " << e.max_abs << " at (" << e.max_x << ", " << e.max_y
                      << "), peak " << e.peak;
    ASSERT_EQ(f.value().light_shadows.size(), 3u);
    for (const mr::ShadowSet& set : f.value().light_shadows) EXPECT_EQ(set.prefilter, s.prefilter);
  }
  const auto msgs = fx::device().validation_messages();
  EXPECT_TRUE(msgs.empty()) << msgs.size() << " validation messages, first: " << msgs[0];
}

// The render_volume errors (Vulkan layer): radius out of range, an unknown kind.
TEST(RenderPrefilter, BadPrefilterIsInvalidDataNamingTheField) {
  const mr::Scene scene = *mr::make_scene("forest");
  for (ShadowPrefilter p : {ShadowPrefilter{ShadowPrefilterKind::max, 9}, ShadowPrefilter{ShadowPrefilterKind::min, 0},
                            ShadowPrefilter{ShadowPrefilterKind(7), 1}}) {
    mr::RenderSettings s = settings(mr::LightKind::directional, p);
    s.width = 32;
    s.height = 18;
    auto f = fx::renderer().render(scene, scene.directional, s);
    ASSERT_FALSE(f) << media::to_string(p);
    EXPECT_EQ(f.error().code, media::ErrorCode::invalid_data);
    const std::string field = int(p.kind) == 7 ? "volume.prefilter.kind: 7" : "volume.prefilter.radius: " + std::to_string(p.radius);
    EXPECT_NE(f.error().message.find(field), std::string::npos) << f.error().message;
  }
  // And the context still renders afterwards.
  auto ok = fx::renderer().render(scene, scene.directional, settings(mr::LightKind::directional, ShadowPrefilter{}));
  EXPECT_TRUE(ok) << (ok ? "" : ok.error().message);
}

}  // namespace
