// SPDX-License-Identifier: Apache-2.0
// GPU (fp32) vs C++ (double) for the exact cone clipping of kernels/cone.h
// (clip_segment_to_cone_cs and the cos-only clip_segment_to_cone), 1.2e5 random segments.
//
// Error analysis.  cone.h proves backward stability: the fp32 result is the exact clip against a
// cone whose surface is displaced by at most δ = 32 ε (|o − A| + max(|t_min|, |t_max|)|d|),
// ε = 2^-24 (the header's K = 32).  g (the signed distance) is 1-Lipschitz, so
//  - an end where the ray crosses the surface transversally moves by ≤ δ/|g'(t*)|, with
//    g' = d·∇g, ∇g = s a − c (w − p a)/q (w = x − A, p = w·a, q = |w × a|), computed in double;
//    an end that is t_min or t_max moves only if the surface is within δ of it (same bound);
//    plus the rounding of t itself (4ε(|t*| + |t_max|));
//  - where |g'| < 1e-3 |d| (the ray grazes the surface within 0.06°) the end is known only to
//    O(√δ) — the tangency regime, whose forward error has no useful relative bound.  Those
//    segments are counted separately (they must stay below 1% of the sample) and checked for
//    backward error only: the fp32 interval's points lie within δ of the cone (g ≥ −δ at its
//    midpoint) and an interval fp32 dropped is within δ of empty (g ≤ δ at the double
//    interval's midpoint); the same check covers disagreements on emptiness.
#include <gtest/gtest.h>

#include <algorithm>

#include "gpu_cone_test_shaders.h"
#include "gpu_test_util.h"
#include "media/kernels/all.h"

namespace media {
namespace {

namespace k = kernels;
using gpu_test::eps_f;

struct In {
  float origin[4], dir[4], apex[4], axis[4];
};

glm::dvec3 v3(const float* f) { return glm::dvec3(f[0], f[1], f[2]); }

struct Cone {
  glm::dvec3 apex, axis;
  double c, s;
  double g(glm::dvec3 x) const {
    const glm::dvec3 w = x - apex;
    return s * glm::dot(w, axis) - c * glm::length(glm::cross(w, axis));
  }
  double dg(glm::dvec3 x, glm::dvec3 d) const {
    const glm::dvec3 w = x - apex;
    const double p = glm::dot(w, axis);
    const glm::dvec3 perp = w - p * axis;
    const double q = glm::length(perp);
    const glm::dvec3 grad = q > 0 ? s * axis - c * perp / q : s * axis;
    return glm::dot(d, grad);
  }
};

TEST(GpuCone, MatchesCppDouble) {
  POLYVOL_REQUIRE_DEVICE();
  const std::size_t n = 120000;
  std::mt19937_64 rng(7331);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto unit = [&] { return gpu_test::random_unit(rng, uni); };
  std::vector<In> in(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 apex(10 * uni(rng) - 5, 10 * uni(rng) - 5, 10 * uni(rng) - 5);
    const glm::dvec3 axis = unit();
    const double theta = (3.0 + 86.0 * uni(rng)) * MEDIA_PI / 180.0;
    const glm::dvec3 o(20 * uni(rng) - 10, 20 * uni(rng) - 10, 20 * uni(rng) - 10);
    glm::dvec3 d;
    if (i % 2 == 0) {
      d = unit();
    } else {  // aim at a random point inside the cone, so most segments hit it
      const double L = 1 + 15 * uni(rng);
      glm::dvec3 perp = glm::cross(axis, unit());
      perp = glm::length(perp) > 1e-3 ? glm::normalize(perp) : glm::dvec3(0.0);
      const glm::dvec3 target = apex + L * axis + perp * (uni(rng) * L * std::tan(theta));
      d = glm::normalize(target - o);
    }
    const double t_min = i % 3 == 0 ? -5 * uni(rng) : 0.0, t_max = 5 + 35 * uni(rng);
    in[i] = In{{float(o.x), float(o.y), float(o.z), float(t_min)},
               {float(d.x), float(d.y), float(d.z), float(t_max)},
               {float(apex.x), float(apex.y), float(apex.z), float(std::cos(theta))},
               {float(axis.x), float(axis.y), float(axis.z), float(std::sin(theta))}};
  }
  std::string err;
  const std::vector<float> out = gpu_test::run_kernel(cone_comp_spirv, in, 8, &err);
  ASSERT_EQ(out.size(), n * 8) << err;

  std::size_t well = 0, ill = 0, hits = 0, fails = 0, backward_fails = 0;
  double max_err = 0, max_ratio = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const In& r = in[i];
    const glm::dvec3 o = v3(r.origin), d = v3(r.dir);
    const double t_min = r.origin[3], t_max = r.dir[3];
    for (int variant = 0; variant < 2; ++variant) {
      const double c = variant == 0 ? double(r.apex[3]) : std::clamp(double(r.apex[3]), 0.0, 1.0);
      const double s = variant == 0 ? double(r.axis[3]) : k::cone_sin_from_cos(c);
      Cone cone{v3(r.apex), glm::normalize(v3(r.axis)), c, s};
      double t0, t1;
      const bool ok = variant == 0 ? k::clip_segment_to_cone_cs(o, d, t_min, t_max, cone.apex, v3(r.axis), c, s, t0, t1)
                                   : k::clip_segment_to_cone(o, d, t_min, t_max, cone.apex, v3(r.axis), c, t0, t1);
      const float* g = &out[i * 8 + std::size_t(variant) * 4];
      const bool gok = g[0] > 0.5f;
      const double delta = 32 * eps_f * (glm::length(o - cone.apex) + std::max(std::abs(t_min), std::abs(t_max)) * glm::length(d));
      bool tangent = ok != gok;
      double bounds[2] = {0, 0};
      if (ok && gok) {
        const double ends[2] = {t0, t1};
        for (int e = 0; e < 2; ++e) {
          const glm::dvec3 x = o + ends[e] * d;
          const double slope = std::abs(cone.dg(x, d));
          const bool on_surface = std::abs(cone.g(x)) <= 2 * delta;
          if (on_surface && slope < 1e-3 * glm::length(d)) tangent = true;
          bounds[e] = (on_surface ? delta / std::max(slope, 1e-300) : 0.0) + 4 * eps_f * (std::abs(ends[e]) + t_max);
        }
      }
      if (tangent) {
        ++ill;
        // Backward error only (see the header comment).
        if (gok && cone.g(o + 0.5 * (double(g[1]) + double(g[2])) * d) < -2 * delta) ++backward_fails;
        if (ok && !gok && cone.g(o + 0.5 * (t0 + t1) * d) > 2 * delta) ++backward_fails;
        continue;
      }
      ++well;
      if (!ok) continue;  // both empty
      ++hits;
      const double errs[2] = {std::abs(g[1] - t0), std::abs(g[2] - t1)};
      for (int e = 0; e < 2; ++e) {
        max_err = std::max(max_err, errs[e] / (t_max - t_min));
        max_ratio = std::max(max_ratio, errs[e] / bounds[e]);
        if (!(errs[e] <= bounds[e])) ++fails;
      }
    }
  }
  std::printf("[gpu] cone clip: %zu well-conditioned (%zu non-empty), %zu tangent/ambiguous; max |dt|/(t_max - t_min) "
              "%.3g, max err/bound %.3f\n",
              well, hits, ill, max_err, max_ratio);
  EXPECT_EQ(fails, 0u);
  EXPECT_EQ(backward_fails, 0u);
  EXPECT_LT(double(ill), 0.01 * double(2 * n));
  EXPECT_GT(hits, n / 2);
  EXPECT_NO_VALIDATION_MESSAGES();
}

}  // namespace
}  // namespace media
