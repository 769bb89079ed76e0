// SPDX-License-Identifier: Apache-2.0
// Shared set-up of the render tests (tests/render/render_*_test.cpp): the process-wide validated
// HeadlessDevice (gpu_test_util.h's), one medium table (cached on disk between the per-test
// processes) and one SceneRenderer per process, the GPU-vs-reference comparison, and the radiance
// check every rendered frame passes (CheckedRenderer).  Header-only.
#ifndef POLYVOL_TESTS_RENDER_FIXTURE_H
#define POLYVOL_TESTS_RENDER_FIXTURE_H

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpu_test_util.h"
#include "headless.h"
#include "media/lut/lut_file.h"
#include "media/presets.h"
#include "metrics.h"
#include "radiance_check.h"
#include "reference.h"
#include "scene_renderer.h"

namespace media::render::fixture {

// The test medium: radiation fog of 120 m visibility (σ_t = 0.0326/m), 10 µm droplets — forward
// peaked (Jendersie–d'Eon), optical depths 0.1–3 across the scenes.  Table 512 × 128 (fp32):
// its interpolation error (~1e-3 relative, docs/measurements/core.md) is 40× below the 1 % bar.
inline Medium test_medium() { return presets::fog(120.0, 10.0); }

inline const MediumLut& test_lut() {
  static const MediumLut lut = [] {
#ifdef POLYVOL_RENDER_TEST_CACHE
    const std::string path = std::string(POLYVOL_RENDER_TEST_CACHE) + "/render_test_fog120_512x128.exr";
    if (auto loaded = load_lut(path); loaded) return std::move(loaded).value().lut;
#endif
    LutOptions o;
    o.nx = 512;
    o.nz = 128;
    MediumLut built = MediumLut::build(test_medium(), o);
#ifdef POLYVOL_RENDER_TEST_CACHE
    (void)save_lut(built, path, LutFileInfo{});  // atomic; a concurrent writer is harmless
#endif
    return built;
  }();
  return lut;
}

using ::media::gpu_test::device;  // throws when there is none

inline constexpr VkExtent2D kMaxExtent{256, 256};

// A frame of width × height lit by `light`, the other settings at their defaults.
inline RenderSettings settings(LightKind light, int width, int height) {
  RenderSettings s;
  s.width = width;
  s.height = height;
  s.light = light;
  return s;
}

// Every read-back image of a frame holds radiance (radiance_check.h).
inline void expect_radiance(const ImageRgb& img, const char* name) {
  ::media::test::expect_radiance(img.rgb.data(), img.rgb.size(), 3, 3, std::size_t(std::max(img.width, 1)), name);
}

inline void expect_radiance(const FrameResult& f) {
  expect_radiance(f.noscatter, "noscatter");
  expect_radiance(f.inscatter, "inscatter");
  expect_radiance(f.final_image, "final");
  expect_radiance(f.raymarch, "raymarch");
}

// A SceneRenderer whose every frame passes expect_radiance: the one way the render tests render
// (fixture::renderer() and make_checked for renderers with other quality knobs).
class CheckedRenderer {
 public:
  explicit CheckedRenderer(std::unique_ptr<SceneRenderer> r) : r_(std::move(r)) {}
  template <class... Args>
  Result<FrameResult> render(const Args&... args) {
    Result<FrameResult> f = r_->render(args...);
    if (f) expect_radiance(f.value());
    return f;
  }

 private:
  std::unique_ptr<SceneRenderer> r_;
};

inline std::unique_ptr<CheckedRenderer> make_checked(Result<std::unique_ptr<SceneRenderer>> created) {
  if (!created) throw std::runtime_error(created.error().message);
  return std::make_unique<CheckedRenderer>(std::move(created).value());
}

inline CheckedRenderer& renderer() {
  static std::unique_ptr<CheckedRenderer> r = make_checked(SceneRenderer::create(device(), test_lut(), kMaxExtent));
  return *r;
}

struct Comparison {
  FrameResult frame;
  ImageRgb reference;
  ImageError error;
  ReferenceStats stats;
  // Pixels whose GPU in-scatter exceeds the UNSHADOWED in-scatter of the whole view segment
  // (an upper bound: the integrand is ≥ 0 and the lit set a subset) by more than 1 % + 1e-6·peak
  // — non-physical values the image metrics could average away.
  int over_bound = 0;
  std::string over_bound_first;  // the worst one, described
};

inline Comparison render_and_compare(const Scene& scene, const LightSetup& light, const RenderSettings& s) {
  auto f = renderer().render(scene, light, s);
  if (!f) throw std::runtime_error(f.error().message);
  Comparison c;
  c.frame = std::move(f).value();
  c.reference = render_reference(test_lut().medium(), c.frame.light, c.frame.shadows, c.frame.view, 0, &c.stats);
  c.error = compare_images(c.frame.inscatter, c.reference);
  const ReferenceView& v = c.frame.view;
  double worst = 0.0;
  for_each_pixel_ray(v, [&](int x, int y, const glm::dvec3& dir, double len) {
    const Rgb full = reference_segment(test_lut().medium(), c.frame.light, v.eye, dir, 0.0, len);
    for (int ch = 0; ch < 3; ++ch) {
      const double g = c.frame.inscatter.at(x, y, ch), excess = g - (1.01 * full[ch] + 1e-6 * c.error.peak);
      if (excess > 0.0) {
        ++c.over_bound;
        if (excess > worst) {
          worst = excess;
          char buf[200];
          std::snprintf(buf, sizeof buf, "pixel (%d, %d) channel %d: gpu %.6g, reference %.6g, unshadowed bound %.6g",
                        x, y, ch, g, double(c.reference.at(x, y, ch)), full[ch]);
          c.over_bound_first = buf;
        }
      }
    }
  });
  return c;
}

inline std::string describe(const Comparison& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "PSNR %.2f dB, relative RMSE %.3e, peak %.4g, max |err| %.3g at (%d, %d) (gpu %.4g, ref %.4g); "
                "reference %.2f s, %llu lit intervals",
                c.error.psnr_db, c.error.relative_rmse, c.error.peak, c.error.max_abs, c.error.max_x, c.error.max_y,
                double(c.frame.inscatter.at(c.error.max_x, c.error.max_y, 1)),
                double(c.reference.at(c.error.max_x, c.error.max_y, 1)), c.stats.seconds,
                static_cast<unsigned long long>(c.stats.lit_intervals));
  return buf;
}

// The bar of a GPU render against the reference (the error budget behind it: render_gpu_test.cpp):
// in-scatter in the reference (else the comparison proves nothing), PSNR ≥ 40 dB, relative RMSE
// ≤ 1 %, no pixel above the unshadowed in-scatter, and the validation layer silent since the last
// clear_validation_messages().
inline void expect_matches_reference(const std::string& what, const Comparison& c) {
  EXPECT_GT(c.error.peak, 0.0) << what << ": no in-scatter in the reference";
  EXPECT_GE(c.error.psnr_db, 40.0) << what << ": " << describe(c);
  EXPECT_LE(c.error.relative_rmse, 0.01) << what << ": " << describe(c);
  EXPECT_EQ(c.over_bound, 0) << what << ": values above the unshadowed in-scatter, worst " << c.over_bound_first;
  const std::vector<std::string> msgs = device().validation_messages();
  EXPECT_TRUE(msgs.empty()) << what << ": " << msgs.size() << " validation messages, first: "
                            << (msgs.empty() ? "" : msgs.front());
}

}  // namespace media::render::fixture

#endif  // POLYVOL_TESTS_RENDER_FIXTURE_H
