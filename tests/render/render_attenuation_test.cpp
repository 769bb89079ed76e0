// SPDX-License-Identifier: Apache-2.0
// Attenuation models other than inverse-square through the Vulkan renderer (the
// attenuation models through the flexible table), against the CPU reference at 128 × 72 with the
// bars of render_gpu_test.cpp (PSNR ≥ 40 dB, relative RMSE ≤ 1 %, nothing above the unshadowed
// in-scatter, validation silent).  One scene (street: the lamp behind the fire-escape grating, the
// spotlight over the street), its three lights each with a model that exercises a different path:
//   omni, inverse polynomial (clamp kink at r1 ≈ 3.3 m: a two-block table) with a range of 30 m
//        (the camera, 16 m from the lamp, is inside; rays leave the range in mid-air);
//   spot, falloff none, polynomial (cut-off r0 ≈ 10.8 m, inside the cone before the street):
//        the table's lookups at the clipped ends;
//   spot, custom falloff N = 2, inverse polynomial (kink at r1 ≈ 3.0 m): the custom rule with
//        A(r) r² at its nodes, split at the kink, clipped to the table's range (the frustum's);
//   spot, fixed falloff, no attenuation at all (A = 1) over 25 m: the rule with N = 1.
// The reference integrates A(r) itself (media/tables/point_light_table.h, media/spot.h references), over the
// range the renderer's table realised (FrameResult::light.range).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "media/kernels/cone.h"
#include "render_fixture.h"

namespace mr = media::render;
namespace fx = media::render::fixture;

namespace {

// Pixels above the unshadowed in-scatter by more than the fixture's 1 % + 1e-6 peak AND more than
// a hard cone edge allows.  A spotlight without falloff has an in-scatter that jumps at the cone:
// the fp32 clip is backward stable (kernels/cone.h: the exact clip of a cone displaced by
// δ = 32ε(|o − A| + t|d|)), so an end where the ray crosses the surface at slope g' = d·∇g moves by
// δ/|g'| — at the silhouette pixels (|g'| small) a visible part of a short segment — and the value
// by I(t_e) δ/|g'| (I: the integrand there).  Measured here: 3 such pixels of 9216 in the
// polynomial case, +1.8 % on a 0.17 m lit chord, the same pixels and excess as with inverse-square.
int over_bound_beyond_cone_edges(const fx::Comparison& c, std::string& worst_pixel) {
  const mr::LightSetup& l = c.frame.light;
  const bool hard_edge = l.kind == mr::LightKind::spot && l.falloff == media::SpotFalloff::none;
  const media::SpotLight sp = mr::to_spot(l);
  const double co = sp.cos_outer, so = std::sqrt((1.0 - co) * (1.0 + co));
  const media::Medium& m = fx::test_lut().medium();
  const mr::ReferenceView& v = c.frame.view;
  int n = 0;
  double worst = 0.0;
  mr::for_each_pixel_ray(v, [&](int x, int y, const glm::dvec3& dir, double len) {
    const media::Rgb full = mr::reference_segment(m, l, v.eye, dir, 0.0, len);
    double edge[3] = {0.0, 0.0, 0.0};
    double c0, c1;
    if (hard_edge && media::kernels::clip_segment_to_cone(v.eye, dir, 0.0, len, sp.position, sp.axis, co, c0, c1)) {
      for (double te : {c0, c1}) {
        const double hs = 1e-6 * (1.0 + te);
        auto g = [&](double t) {
          return media::kernels::cone_signed_distance_cs(v.eye + t * dir, sp.position, sp.axis, co, so);
        };
        const double gp = std::abs(g(te + hs) - g(te - hs)) / (2.0 * hs);
        const double delta = 32.0 * 5.96e-8 * (glm::length(v.eye - sp.position) + te);
        const glm::dvec3 w = v.eye + te * dir - sp.position;
        const double r = glm::length(w);
        const media::Rgb sps = m.sigma_s_phase(-glm::dot(w, dir) / r);
        const double a = r <= l.range ? l.attenuation.evaluate(r) : 0.0;
        for (int ch = 0; ch < 3; ++ch) {
          edge[ch] += sp.intensity[ch] * sps[ch] * a * std::exp(-m.sigma_t()[ch] * (te + r)) * delta / std::max(gp, 1e-12);
        }
      }
    }
    for (int ch = 0; ch < 3; ++ch) {
      const double g = c.frame.inscatter.at(x, y, ch);
      const double excess = g - (1.01 * full[ch] + 1e-6 * c.error.peak + edge[ch]);
      if (excess > 0.0) {
        ++n;
        if (excess > worst) {
          worst = excess;
          char buf[200];
          std::snprintf(buf, sizeof buf, "pixel (%d, %d) channel %d: gpu %.6g, unshadowed %.6g, cone-edge allowance %.3g", x,
                        y, ch, g, full[ch], edge[ch]);
          worst_pixel = buf;
        }
      }
    }
  });
  return n;
}

void expect_match(const char* what, const mr::Scene& scene, const mr::LightSetup& light) {
  const auto start = std::chrono::steady_clock::now();
  const mr::RenderSettings s = fx::settings(light.kind, 128, 72);
  fx::device().clear_validation_messages();
  const fx::Comparison c = fx::render_and_compare(scene, light, s);
  std::printf("%s (range %.4g): %s; %d pixel channels above the unshadowed bound by > 1 %%; %.1f s\n", what,
              c.frame.light.range, fx::describe(c).c_str(), c.over_bound,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  EXPECT_GT(c.error.peak, 0.0) << what << ": no in-scatter in the reference";
  EXPECT_GE(c.error.psnr_db, 40.0) << what << ": " << fx::describe(c);
  EXPECT_LE(c.error.relative_rmse, 0.01) << what << ": " << fx::describe(c);
  if (c.over_bound > 0) {
    std::string worst;
    EXPECT_EQ(over_bound_beyond_cone_edges(c, worst), 0)
        << what << ": values above the unshadowed in-scatter beyond a cone edge's fp32 allowance, worst " << worst;
  }
  EXPECT_TRUE(std::isfinite(c.frame.light.range)) << what << ": the table's range is written back";
  const auto msgs = fx::device().validation_messages();
  EXPECT_TRUE(msgs.empty()) << what << ": " << msgs.size() << " validation messages, first: " << msgs[0];
}

TEST(RenderAttenuation, OmniInversePolynomialWithRange) {
  const mr::Scene scene = *mr::make_scene("street");
  mr::LightSetup l = scene.omni;
  l.attenuation = media::Attenuation::inverse_polynomial(0.5, 0.1, 0.02, 0.05);
  l.range = 30.0;
  l.intensity = l.intensity * 0.05;
  expect_match("street omni, inverse polynomial", scene, l);
}

TEST(RenderAttenuation, SpotNoFalloffPolynomial) {
  const mr::Scene scene = *mr::make_scene("street");
  mr::LightSetup l = scene.spot;
  l.falloff = media::SpotFalloff::none;
  l.attenuation = media::Attenuation::polynomial(0.0, 0.06, 0.003);
  expect_match("street spot, no falloff, polynomial", scene, l);
}

TEST(RenderAttenuation, SpotCustomFalloffInversePolynomial) {
  const mr::Scene scene = *mr::make_scene("street");
  mr::LightSetup l = scene.spot;
  l.falloff = media::SpotFalloff::custom;
  l.power = 2.0;
  l.attenuation = media::Attenuation::inverse_polynomial(0.3, 0.2, 0.01, 0.0);
  expect_match("street spot, custom falloff N = 2, inverse polynomial", scene, l);
}

TEST(RenderAttenuation, SpotFixedFalloffNoAttenuation) {
  const mr::Scene scene = *mr::make_scene("street");
  mr::LightSetup l = scene.spot;
  l.falloff = media::SpotFalloff::fixed;
  l.attenuation = media::Attenuation::none();
  l.range = 25.0;
  l.intensity = l.intensity * 0.01;
  expect_match("street spot, fixed falloff, no attenuation", scene, l);
}

// The distances from the light of the surface points that the light reaches in `lit` (the
// noscatter image differs from `dark`, the same light at intensity 0), and r per pixel.
std::vector<double> surface_distances(const mr::FrameResult& f, const glm::dvec3& light, std::vector<double>& lit_r,
                                      const mr::FrameResult* lit, const mr::FrameResult* dark) {
  const mr::ReferenceView& v = f.view;
  std::vector<double> r(std::size_t(v.width) * std::size_t(v.height));
  mr::for_each_pixel_ray(v, [&](int x, int y, const glm::dvec3& dir, double len) {
    const double d = glm::length(v.eye + len * dir - light);
    r[std::size_t(y) * std::size_t(v.width) + std::size_t(x)] = d;
    if (lit && dark && lit->noscatter.at(x, y, 1) != dark->noscatter.at(x, y, 1)) lit_r.push_back(d);
  });
  return r;
}

mr::FrameResult render_frame(const mr::Scene& scene, const mr::LightSetup& l) {
  const mr::RenderSettings s = fx::settings(l.kind, 96, 54);
  auto f = fx::renderer().render(scene, l, s);
  if (!f) throw std::runtime_error(f.error().message);
  return std::move(f).value();
}

// glTF's spot: the smooth falloff between a distinct inner cone and the outer one, with a range
// window that cuts the lit floor (half-way through the lit surfaces' distances).  The in-scatter
// matches the reference (expect_match), and the surfaces are lit by the same A(r): nothing at all
// beyond the range (the noscatter image there is the unlit one, bit for bit), the light inside.
TEST(RenderAttenuation, SpotSmoothFalloffWindowedRange) {
  const mr::Scene scene = *mr::make_scene("street");
  mr::LightSetup l = scene.spot;
  l.falloff = media::SpotFalloff::smooth;
  l.cos_inner = std::cos(0.5 * std::acos(l.cos_outer));
  mr::LightSetup dark_light = l;
  dark_light.intensity = media::Rgb(0.0);
  const mr::FrameResult plain = render_frame(scene, l), dark = render_frame(scene, dark_light);
  std::vector<double> lit_r;
  surface_distances(plain, l.position, lit_r, &plain, &dark);
  ASSERT_GT(lit_r.size(), 50u);
  std::sort(lit_r.begin(), lit_r.end());
  const double range = lit_r[lit_r.size() / 2];
  l.attenuation = media::Attenuation::windowed_inverse_square(range);
  l.range = range;
  expect_match("street spot, smooth falloff, range window", scene, l);
  const mr::FrameResult windowed = render_frame(scene, l);
  std::vector<double> unused;
  const std::vector<double> r = surface_distances(windowed, l.position, unused, nullptr, nullptr);
  int beyond = 0, inside = 0, lit_beyond = 0, lit_inside = 0;
  for (int y = 0; y < windowed.view.height; ++y) {
    for (int x = 0; x < windowed.view.width; ++x) {
      const double d = r[std::size_t(y) * std::size_t(windowed.view.width) + std::size_t(x)];
      const bool was_lit = plain.noscatter.at(x, y, 1) != dark.noscatter.at(x, y, 1);
      const bool is_lit = windowed.noscatter.at(x, y, 1) != dark.noscatter.at(x, y, 1);
      // 1 % either side of the range: the fp32 depth's reconstruction of the surface point.
      if (was_lit && d > 1.01 * range) ++beyond, lit_beyond += is_lit;
      // Inside: where the window is ≥ 0.34 (r ≤ 0.9 R) and the light is more than rounding on the
      // surface (≥ 1e-3 of its radiance: the smooth falloff goes to 0 at the outer cone).
      const double gain = double(plain.noscatter.at(x, y, 1)) - double(dark.noscatter.at(x, y, 1));
      if (d < 0.9 * range && gain > 1e-3 * double(plain.noscatter.at(x, y, 1))) ++inside, lit_inside += is_lit;
    }
  }
  EXPECT_GT(beyond, 20);
  EXPECT_EQ(lit_beyond, 0) << "surface pixels lit beyond the range " << range << " of " << beyond;
  EXPECT_GT(inside, 20);
  EXPECT_EQ(lit_inside, inside) << "surface pixels within the range left dark";
}

// θ_i = θ_o is the hard-edged cone: the smooth spot's split leaves the full-power piece whole and
// the ramps empty, so its image is the falloff-free spot's bit for bit (volume and surfaces).
TEST(RenderAttenuation, SmoothSpotWithEqualConesIsTheHardCone) {
  const mr::Scene scene = *mr::make_scene("street");
  mr::LightSetup hard = scene.spot;
  hard.falloff = media::SpotFalloff::none;
  mr::LightSetup smooth = hard;
  smooth.falloff = media::SpotFalloff::smooth;
  smooth.cos_inner = smooth.cos_outer;
  const mr::FrameResult a = render_frame(scene, hard), b = render_frame(scene, smooth);
  double peak = 0.0;
  int differ = 0;
  for (int y = 0; y < a.view.height; ++y) {
    for (int x = 0; x < a.view.width; ++x) {
      for (int ch = 0; ch < 3; ++ch) {
        peak = std::max(peak, double(a.inscatter.at(x, y, ch)));
        differ += a.inscatter.at(x, y, ch) != b.inscatter.at(x, y, ch);
        differ += a.noscatter.at(x, y, ch) != b.noscatter.at(x, y, ch);
      }
    }
  }
  EXPECT_GT(peak, 0.0);
  EXPECT_EQ(differ, 0);
}

}  // namespace
