// SPDX-License-Identifier: Apache-2.0
// media/vulkan/volume_bounds.h: the screen rectangle render_volume scissors each light volume to.
// It must CONTAIN every pixel any point of the light's frustum box projects to (else the scissor
// would cut lit pixels), be the full screen when the box reaches the eye plane, and be no larger
// than the projected corners' box plus the margin (else it would buy nothing).  Checked with
// dense random points of random spot (perspective), directional (orthographic) and cube-face
// frusta seen by random perspective viewers, standard and reversed-Z, jittered viewports.
#define GLM_FORCE_DEPTH_ZERO_TO_ONE
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "media/vulkan/shadow_faces.h"
#include "media/vulkan/volume_bounds.h"

namespace vk = media::vk;

namespace {

glm::dmat4 viewer_matrix(std::mt19937_64& rng, glm::dvec3& eye, bool reversed) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  eye = glm::dvec3(6.0 * u(rng), 2.0 + u(rng), 6.0 * u(rng));
  const glm::dvec3 at(2.0 * u(rng), 0.5 * u(rng), 2.0 * u(rng));
  glm::dmat4 proj = glm::perspective(1.0 + 0.3 * u(rng), 16.0 / 9.0, 0.1, 200.0);
  if (reversed) {  // z' = 1 − z
    glm::dmat4 flip(1.0);
    flip[2][2] = -1.0;
    flip[3][2] = 1.0;
    proj = flip * proj;
  }
  return proj * glm::lookAt(eye, at, glm::dvec3(0, 1, 0));
}

glm::dmat4 light_matrix(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const glm::dvec3 pos(3.0 * u(rng), 5.0 + u(rng), 3.0 * u(rng));
  const glm::dvec3 at(u(rng), 0.0, u(rng));
  const glm::dvec3 up = std::abs(glm::normalize(at - pos).y) > 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dmat4 view = glm::lookAt(pos, at, up);
  if (kind == 0) return glm::perspective(0.2 + 1.2 * (u(rng) + 1.0) / 2.0, 1.0, 0.05, 15.0) * view;  // spot
  if (kind == 1) {                                                                                      // directional
    const double r = 1.0 + 3.0 * (u(rng) + 1.0);
    return glm::ortho(-r, r, -r, r, 0.1, 20.0) * view;
  }
  const int face = int((u(rng) + 1.0) * 2.999);  // omni: one cube face around pos
  return vk::cube_face_projection(face, 0.05, 8.0, false) * glm::translate(glm::dmat4(1.0), -pos);
}

}  // namespace

TEST(VolumeBounds, ContainsEveryProjectedPointAndIsTight) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const glm::ivec2 extent(128, 72);
  int partial = 0, full = 0, empty = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const bool reversed = trial % 2 == 1;
    glm::dvec3 eye;
    glm::dmat4 vp = viewer_matrix(rng, eye, reversed);
    // A sub-pixel jitter of the viewport (the temporal knob's), as an NDC shift.
    glm::dmat4 jit(1.0);
    jit[3][0] = (u01(rng) - 0.5) * 2.0 / extent.x;
    jit[3][1] = (u01(rng) - 0.5) * 2.0 / extent.y;
    vp = jit * vp;
    const glm::dmat4 light = light_matrix(rng, trial % 3);
    const vk::PixelRect r = vk::light_volume_screen_rect(vp, glm::dvec2(extent), extent, light);
    ASSERT_GE(r.x0, 0);
    ASSERT_GE(r.y0, 0);
    ASSERT_LE(r.x1, extent.x);
    ASSERT_LE(r.y1, extent.y);
    const glm::dmat4 inv = glm::inverse(light);
    bool crosses = false;
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (int k = 0; k < 8; ++k) {
      const glm::dvec4 h = inv * glm::dvec4(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : 0, 1);
      const glm::dvec4 c = vp * glm::dvec4(glm::dvec3(h) / h.w, 1.0);
      if (c.w <= 0.0) crosses = true;
      lo_x = std::min(lo_x, (c.x / c.w + 1) * 0.5 * extent.x), hi_x = std::max(hi_x, (c.x / c.w + 1) * 0.5 * extent.x);
      lo_y = std::min(lo_y, (c.y / c.w + 1) * 0.5 * extent.y), hi_y = std::max(hi_y, (c.y / c.w + 1) * 0.5 * extent.y);
    }
    if (crosses) {  // the box reaches the eye plane: the whole screen
      EXPECT_EQ(r.x0, 0);
      EXPECT_EQ(r.y0, 0);
      EXPECT_EQ(r.x1, extent.x);
      EXPECT_EQ(r.y1, extent.y);
      ++full;
      continue;
    }
    // Tight: within the projected corners' box plus the margin (2) and one pixel of rounding.
    EXPECT_GE(r.x0, int(std::floor(lo_x)) - 3);
    EXPECT_LE(r.x1, std::max(0, int(std::ceil(hi_x)) + 3));
    EXPECT_GE(r.y0, int(std::floor(lo_y)) - 3);
    EXPECT_LE(r.y1, std::max(0, int(std::ceil(hi_y)) + 3));
    if (r.empty()) ++empty;
    else if (r.x1 - r.x0 < extent.x || r.y1 - r.y0 < extent.y) ++partial;
    // Contains: the pixel of every sampled point of the box that lands on screen (its centre's
    // pixel index floor(x_fb)).
    for (int n = 0; n < 2000; ++n) {
      const glm::dvec4 h = inv * glm::dvec4(2 * u01(rng) - 1, 2 * u01(rng) - 1, n % 10 == 0 ? 1.0 : u01(rng), 1);
      const glm::dvec4 c = vp * glm::dvec4(glm::dvec3(h) / h.w, 1.0);
      ASSERT_GT(c.w, 0.0);
      const double x = (c.x / c.w + 1) * 0.5 * extent.x, y = (c.y / c.w + 1) * 0.5 * extent.y;
      if (x < 0 || y < 0 || x >= extent.x || y >= extent.y) continue;
      const int px = int(std::floor(x)), py = int(std::floor(y));
      ASSERT_TRUE(px >= r.x0 && px < r.x1 && py >= r.y0 && py < r.y1)
          << "trial " << trial << ": pixel (" << px << ", " << py << ") outside [" << r.x0 << ", " << r.x1 << ") x ["
          << r.y0 << ", " << r.y1 << ")";
    }
  }
  // The random set exercises both outcomes (an off-screen box: the next test).
  std::printf("[bounds] 600 frusta: %d partial, %d whole screen, %d empty\n", partial, full, empty);
  EXPECT_GT(partial, 50);
  EXPECT_GT(full, 20);
}

TEST(VolumeBounds, NonFiniteOrDegenerateMatricesGiveTheWholeScreen) {
  const glm::ivec2 extent(64, 32);
  const glm::dmat4 vp = glm::perspective(1.0, 2.0, 0.1, 100.0) * glm::lookAt(glm::dvec3(0, 0, 5), glm::dvec3(0),
                                                                          glm::dvec3(0, 1, 0));
  glm::dmat4 bad(1.0);
  bad[0][0] = NAN;
  const vk::PixelRect r = vk::light_volume_screen_rect(vp, glm::dvec2(extent), extent, bad);
  EXPECT_EQ(r.x0, 0);
  EXPECT_EQ(r.x1, extent.x);
  EXPECT_EQ(r.y1, extent.y);
  // A small box in front of the camera: a small rectangle around its centre.
  const glm::dmat4 box = glm::ortho(-0.1, 0.1, -0.1, 0.1, 0.0, 0.2) * glm::lookAt(glm::dvec3(0, 0, 0.1), glm::dvec3(0),
                                                                               glm::dvec3(0, 1, 0));
  const vk::PixelRect s = vk::light_volume_screen_rect(vp, glm::dvec2(extent), extent, box);
  EXPECT_FALSE(s.empty());
  EXPECT_LT(s.x1 - s.x0, 12);
  EXPECT_LT(s.y1 - s.y0, 12);
  EXPECT_LE(s.x0, 32);
  EXPECT_GE(s.x1, 32);
  // The same box far to the side (in front of the eye plane, outside the view): empty.
  const glm::dmat4 side = glm::ortho(-0.1, 0.1, -0.1, 0.1, 0.0, 0.2) *
                          glm::lookAt(glm::dvec3(30, 0, 0.1), glm::dvec3(30, 0, 0), glm::dvec3(0, 1, 0));
  EXPECT_TRUE(vk::light_volume_screen_rect(vp, glm::dvec2(extent), extent, side).empty());
}
