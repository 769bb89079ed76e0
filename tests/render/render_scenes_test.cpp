// SPDX-License-Identifier: Apache-2.0
// The demo scenes, the CPU reference's lit-interval search and the image metrics (no GPU).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "media/inscatter.h"
#include "media/kernels/cone.h"
#include "media/presets.h"
#include "metrics.h"
#include "reference.h"
#include "scenes.h"

namespace mr = media::render;

namespace {

glm::dvec3 project(const glm::dmat4& m, glm::dvec3 x, double* w = nullptr) {
  const glm::dvec4 c = m * glm::dvec4(x, 1.0);
  if (w) *w = c.w;
  return glm::dvec3(c) / c.w;
}

}  // namespace

TEST(RenderScenes, EveryNamedSceneBuildsWithModestTriangleCounts) {
  ASSERT_EQ(mr::scene_names().size(), 3u);
  for (const std::string& name : mr::scene_names()) {
    const auto s = mr::make_scene(name);
    ASSERT_TRUE(s) << name;
    EXPECT_EQ(s->name, name);
    EXPECT_GT(s->mesh.triangle_count(), 10u) << name;
    EXPECT_LT(s->mesh.triangle_count(), 4000u) << name;  // lavapipe ~70 ns per triangle
    EXPECT_EQ(s->mesh.indices.size() % 3, 0u);
    for (std::uint32_t i : s->mesh.indices) ASSERT_LT(i, s->mesh.vertices.size());
    for (mr::LightKind k : {mr::LightKind::directional, mr::LightKind::spot, mr::LightKind::omni}) {
      EXPECT_EQ(s->light(k).kind, k) << name;
    }
  }
  EXPECT_FALSE(mr::make_scene("kitchen"));
}

TEST(RenderScenes, DirectionalBoxContainsTheWholeMesh) {
  for (const std::string& name : mr::scene_names()) {
    const mr::Scene s = *mr::make_scene(name);
    for (bool rev : {false, true}) {
      const mr::ShadowProjection p = mr::shadow_projection(s, s.directional, rev);
      ASSERT_EQ(p.faces.size(), 1u);
      for (const mr::Vertex& v : s.mesh.vertices) {
        const glm::dvec3 n = project(p.faces[0], glm::dvec3(v.position));
        ASSERT_LT(std::abs(n.x), 1.0) << name;
        ASSERT_LT(std::abs(n.y), 1.0) << name;
        ASSERT_GT(n.z, 0.0) << name;
        ASSERT_LT(n.z, 1.0) << name;
      }
    }
  }
}

TEST(RenderScenes, SpotFrustumContainsTheCone) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const std::string& name : mr::scene_names()) {
    const mr::Scene s = *mr::make_scene(name);
    const mr::LightSetup& l = s.spot;
    const mr::ShadowProjection p = mr::shadow_projection(s, l, false);
    const glm::dvec3 a = glm::normalize(l.direction);
    const glm::dvec3 b1 = glm::normalize(glm::cross(a, std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 b2 = glm::cross(a, b1);
    const double sin_o = std::sqrt(1.0 - l.cos_outer * l.cos_outer);
    for (int i = 0; i < 2000; ++i) {
      // A point on the cone's surface (the extreme case) between near and far.
      const double phi = 2.0 * MEDIA_PI * u(rng);
      const glm::dvec3 dir = l.cos_outer * a + sin_o * (std::cos(phi) * b1 + std::sin(phi) * b2);
      const double dist = l.near_plane / l.cos_outer * 1.01 + u(rng) * (l.far_plane - l.near_plane) * 0.98;
      const glm::dvec3 n = project(p.faces[0], l.position + dist * dir);
      ASSERT_LT(std::abs(n.x), 1.0) << name;
      ASSERT_LT(std::abs(n.y), 1.0) << name;
    }
  }
}

TEST(RenderScenes, CubeFacesCoverEveryDirectionOnce) {
  const mr::Scene s = *mr::make_scene("street");
  const mr::ShadowProjection p = mr::shadow_projection(s, s.omni, false);
  ASSERT_EQ(p.faces.size(), 6u);
  ASSERT_TRUE(p.cube);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 5000; ++i) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    int inside = 0;
    for (const glm::dmat4& f : p.faces) {
      double w;
      const glm::dvec3 n = project(f, s.omni.position + 3.0 * d, &w);
      if (w > 0.0 && std::abs(n.x) <= 1.0 && std::abs(n.y) <= 1.0) {
        ++inside;
        EXPECT_GT(n.z, 0.0);
        EXPECT_LT(n.z, 1.0);
      }
    }
    ASSERT_EQ(inside, 1) << "direction " << d.x << " " << d.y << " " << d.z;
  }
}

// A random shadow face: the lit intervals of random rays agree with the point predicate (every
// interval's interior lit, every gap's interior unlit) and with dense brute-force sampling.
TEST(RenderReference, LitIntervalsMatchThePointPredicate) {
  std::mt19937_64 rng(1234);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int variant = 0; variant < 3; ++variant) {
    const bool rev = variant == 2;
    mr::ShadowFace face;
    face.width = 24;
    face.height = 17;
    if (variant == 0) {
      face.view_proj = glm::mat4(mr::orthographic(-5, 5, -5, 5, 0.5, 20.0, rev) *
                                 mr::look_at({0, 12, 0}, {0, 0, 0}, {0, 0, 1}));
    } else {
      face.view_proj = glm::mat4(mr::perspective(1.1, 1.0, 0.5, 20.0, rev) * mr::look_at({1, 10, -2}, {0, 0, 0}, {0, 0, 1}));
    }
    face.depth.resize(std::size_t(face.width * face.height));
    for (float& d : face.depth) {
      const double z = u(rng) < 0.3 ? 1.0 : 0.3 + 0.7 * u(rng);  // 30 % far-plane texels
      d = float(rev ? 1.0 - z : z);
    }
    const mr::LitFace lit(face, rev, 0.0);
    const std::vector<mr::LitFace> faces = {lit};
    for (int ray = 0; ray < 300; ++ray) {
      const glm::dvec3 o(-8.0 + 16.0 * u(rng), 0.5 + 8.0 * u(rng), -8.0 + 16.0 * u(rng));
      const glm::dvec3 target(-4.0 + 8.0 * u(rng), 0.0, -4.0 + 8.0 * u(rng));
      const glm::dvec3 v = glm::normalize(target - o);
      const double len = glm::length(target - o) * 1.3;
      const auto iv = mr::lit_intervals(faces, o, v, 0.0, len);
      double prev = 0.0, lit_total = 0.0;
      for (const auto& [a, b] : iv) {
        ASSERT_LE(prev, a);
        ASSERT_LT(a, b);
        if (a - prev > 1e-6 * len) {
          EXPECT_FALSE(lit.lit(o + 0.5 * (prev + a) * v)) << "gap before " << a;
        }
        if (b - a > 1e-6 * len) {
          EXPECT_TRUE(lit.lit(o + 0.5 * (a + b) * v)) << "interval " << a << " " << b;
        }
        lit_total += b - a;
        prev = b;
      }
      // Dense sampling: 20000 midpoints; the lit fraction agrees within the sampling error.
      const int n = 20000;
      int count = 0;
      for (int k = 0; k < n; ++k) count += lit.lit(o + (k + 0.5) * len / n * v) ? 1 : 0;
      EXPECT_NEAR(lit_total, count * len / n, 2.0 * double(2 * iv.size() + 1) * len / n) << "ray " << ray;
    }
  }
}

TEST(RenderReference, DirectionalSegmentIsTheClosedForm) {
  const media::Medium m = media::presets::fog(300.0);
  mr::LightSetup l;
  l.kind = mr::LightKind::directional;
  l.direction = glm::normalize(glm::dvec3(0.3, -0.8, 0.2));
  l.intensity = media::Rgb(2.0);
  const glm::dvec3 v = glm::normalize(glm::dvec3(0.1, 0.2, -1.0));
  const glm::dvec3 lf = glm::normalize(glm::dvec3(glm::vec3(l.direction)));  // as the GPU gets it
  // Additivity: [0, 7] = [0, 3] + [3, 7], and [0, d] is inscatter_directional.
  const media::Rgb whole = mr::reference_segment(m, l, {}, v, 0.0, 7.0);
  const media::Rgb parts = mr::reference_segment(m, l, {}, v, 0.0, 3.0) + mr::reference_segment(m, l, {}, v, 3.0, 7.0);
  const media::Rgb direct = media::inscatter_directional(m, -glm::dot(v, lf), 7.0) * 2.0;
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(whole[c], parts[c], 1e-14 * whole[c]);
    EXPECT_NEAR(whole[c], direct[c], 1e-13 * whole[c]);
  }
}

TEST(RenderMetrics, PsnrAndRelativeRmseOfAKnownError) {
  mr::ImageRgb r(4, 2), a(4, 2);
  for (std::size_t i = 0; i < r.rgb.size(); ++i) r.rgb[i] = float(1 + i % 5);  // peak 5
  a = r;
  a.rgb[7] += 0.5f;
  const mr::ImageError e = mr::compare_images(a, r);
  double sr = 0.0;
  for (float x : r.rgb) sr += double(x) * x;
  EXPECT_DOUBLE_EQ(e.peak, 5.0);
  EXPECT_NEAR(e.psnr_db, 10.0 * std::log10(25.0 / (0.25 / 24.0)), 1e-9);
  EXPECT_NEAR(e.relative_rmse, 0.5 / std::sqrt(sr), 1e-12);
  EXPECT_EQ(e.max_x, 2);
  EXPECT_EQ(e.max_y, 0);
  EXPECT_TRUE(std::isinf(mr::compare_images(r, r).psnr_db));
  EXPECT_THROW(mr::compare_images(mr::ImageRgb(3, 2), r), media::ValidationError);
}
