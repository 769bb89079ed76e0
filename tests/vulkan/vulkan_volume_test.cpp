// SPDX-License-Identifier: Apache-2.0
// VolumetricContext on a caller-created device (lavapipe or a GPU) with validation on: analytic
// scenes whose answer is known without a renderer (media/vulkan/volumetric.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "media/tables/point_light_table.h"
#include "media/spot.h"
#include "media/vulkan/volumetric.h"
#include "vulkan_caller.h"

namespace {

using namespace media;
using namespace media::vk;

using namespace media::vk::test;

// Reads the accumulation image (SHADER_READ_ONLY_OPTIMAL after end_accumulation) back.
std::vector<float> read_accumulation(Caller& c, VolumetricContext& ctx, VkExtent2D e) {
  std::vector<float> out = read_image(c, ctx.accumulation_image(), e);
  expect_radiance_rgba(out, e.width, "accumulation");
  return out;
}

const VkExtent2D kExtent{128, 72};
constexpr double kEps = 5.9604644775390625e-8;  // fp32 unit roundoff 2^-24

// The spot/omni table (3 layers).  256 × 64 is far below the default 2048 × 512: the GPU is
// compared with the CPU through this same table (fp32 bars), and the table's own error against
// the double-precision reference is measured separately (spot_lut_error below).
const MediumLut& spot_lut() {
  static const MediumLut lut = test_lut(256, 64, true);
  return lut;
}

struct Frame {
  glm::dmat4 view, proj;
  glm::dvec3 eye;
  bool reversed = false;
  double near_plane = 0.1, far_plane = 60.0;
};

Frame make_frame(bool reversed, glm::dvec3 eye = {0.3, 1.1, 6.0}, glm::dvec3 target = {0.1, 0.2, -2.0}) {
  Frame f;
  f.eye = eye;
  f.view = glm::lookAt(f.eye, target, glm::dvec3(0, 1, 0));
  f.proj = perspective_vk(glm::radians(60.0), double(kExtent.width) / kExtent.height, f.near_plane, f.far_plane,
                          reversed);
  f.reversed = reversed;
  return f;
}
// The stored depth of a plane at view distance d (parallel to the image).
float plane_depth(const Frame& f, double d) {
  const double n = f.near_plane, fa = f.far_plane;
  return f.reversed ? float(n * (fa - d) / (d * (fa - n))) : float(fa * (d - n) / (d * (fa - n)));
}

// Pixel position (x + 0.5 + jx, y + 0.5 + jy) → unit ray direction (double).
glm::dvec3 pixel_dir(const Frame& f, double px, double py) {
  const glm::dmat4 inv = glm::inverse(f.proj * f.view);
  const glm::dvec2 ndc(2.0 * px / kExtent.width - 1.0, 2.0 * py / kExtent.height - 1.0);
  glm::dvec4 p = inv * glm::dvec4(ndc, 0.5, 1.0);
  return glm::normalize(glm::dvec3(p) / p.w - f.eye);
}
// The eye–scene distance of pixel centre p with the stored (float) depth, and the fp32 error of
// the shader's reconstruction: it evaluates A·(p, z, 1) and W·(p, z, 1) in fp32 with fp32
// coefficients, so each has an absolute error ≲ 4ε Σ|terms| (κ = Σ|terms|/|sum| is the
// cancellation, large for standard Z: w ∝ 1/d is a small difference of O(1/n) terms), and
// δt/t ≲ 4ε (κ_w + κ_a).
double pixel_scene_distance(const Frame& f, double px, double py, float depth, double* dt = nullptr) {
  const glm::dmat4 inv = glm::inverse(f.proj * f.view);
  const glm::dvec4 q(2.0 * px / kExtent.width - 1.0, 2.0 * py / kExtent.height - 1.0, double(depth), 1.0);
  const glm::dvec4 p = inv * q;
  const double t = glm::length(glm::dvec3(p) / p.w - f.eye);
  if (dt) {
    // Eye-relative: rows of inv minus eye·(w row).
    double kw = 0.0, ka = 0.0;
    for (int k = 0; k < 4; ++k) kw += std::abs(inv[k][3] * q[k]);
    kw /= std::abs(p.w);
    for (int r = 0; r < 3; ++r) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += std::abs((inv[k][r] - f.eye[r] * inv[k][3]) * q[k]);
      ka = std::max(ka, s / std::max(std::abs(p[r] - f.eye[r] * p.w), 1e-300));
    }
    ka = std::min(ka, 1e6);
    *dt = 4.0 * kEps * t * (kw + ka);
  }
  return t;
}

// The ray's segment inside the clip-space region −w ≤ x, y ≤ w, 0 ≤ ζ ≤ zmax of projection P
// (ζ = z/w, or 1 − z/w for a reversed-Z P); the entry and exit planes in *p0, *p1 (0…5), so
// a caller can tell whether nearby rays cross the same faces.
// cos0/cos1: |cos| of the angle between the ray and the entry/exit plane's normal (1 if none).
bool clip_segment(const glm::dmat4& P, bool reversed, glm::dvec3 o, glm::dvec3 v, double zmax, double& t0,
                  double& t1, int* p0 = nullptr, int* p1 = nullptr, double* cos0 = nullptr, double* cos1 = nullptr) {
  const glm::dvec4 co = P * glm::dvec4(o, 1.0), cv = P * glm::dvec4(v, 0.0);
  const glm::dmat4 Pt = glm::transpose(P);  // Pt[r] = row r of P: its xyz is that clip coordinate's gradient
  int e0 = -1, e1 = -1;
  double c0 = 1.0, c1 = 1.0;
  bool ok = true;
  auto clip = [&](int id, double a, double b) {  // a + b t ≥ 0
    if (b == 0.0) {
      ok &= a >= 0.0;
      return;
    }
    glm::dvec3 g;
    switch (id) {
      case 0: g = glm::dvec3(Pt[3] - Pt[0]); break;
      case 1: g = glm::dvec3(Pt[3] + Pt[0]); break;
      case 2: g = glm::dvec3(Pt[3] - Pt[1]); break;
      case 3: g = glm::dvec3(Pt[3] + Pt[1]); break;
      case 4: g = glm::dvec3(reversed ? Pt[3] - Pt[2] : Pt[2]); break;
      default: g = glm::dvec3(reversed ? Pt[2] - (1.0 - zmax) * Pt[3] : zmax * Pt[3] - Pt[2]); break;
    }
    const double cosine = std::abs(glm::dot(g, v)) / glm::length(g);
    const double r = -a / b;
    if (b > 0.0) {
      if (r > t0) t0 = r, e0 = id, c0 = cosine;
    } else if (r < t1) {
      t1 = r, e1 = id, c1 = cosine;
    }
  };
  clip(0, co.w - co.x, cv.w - cv.x);
  clip(1, co.w + co.x, cv.w + cv.x);
  clip(2, co.w - co.y, cv.w - cv.y);
  clip(3, co.w + co.y, cv.w + cv.y);
  // ζ ≥ 0 and ζ ≤ zmax (w > 0 inside the square's cone for a perspective P).
  if (!reversed) {
    clip(4, co.z, cv.z);
    clip(5, zmax * co.w - co.z, zmax * cv.w - cv.z);
  } else {
    clip(4, co.w - co.z, cv.w - cv.z);
    clip(5, co.z - (1.0 - zmax) * co.w, cv.z - (1.0 - zmax) * cv.w);
  }
  if (p0) *p0 = e0;
  if (p1) *p1 = e1;
  if (cos0) *cos0 = c0;
  if (cos1) *cos1 = c1;
  return ok && t1 > t0;
}

// A light as the test sees it: the GPU description, its shadow projection(s) and the CPU
// in-scatter L(eye → t) CUMULATIVE from the eye (the quantity the GPU's ± accounting sums).
struct TestLight {
  Light gpu;
  std::vector<glm::dmat4> faces;  // world → shadow clip per face
  bool shadow_reversed = false;
  double zmax = 1.0;              // forward occluder depth (uniform shadow map)
  glm::dmat4 light_view{1.0};     // omni: world → light view
  double cube_near = 0.3, cube_far = 4.0;
};


// L(eye → t) on the CPU: directional closed form (double); spot/omni through `lut` (the same
// table the GPU reads; media::inscatter_spot / inscatter_point in double).
// dco, dp: offsets added to the spot's cos θ_o and to the light's position (for the falloff and
// light-position terms of the bar).
Rgb cumulative(const TestLight& tl, const MediumLut& lut, glm::dvec3 eye, glm::dvec3 v, double t, double dco = 0.0,
               glm::dvec3 dp = glm::dvec3(0.0)) {
  const Medium& m = lut.medium();
  if (t <= 0.0) return Rgb(0.0);
  const Light& l = tl.gpu;
  if (l.type == LightType::directional) {
    const Rgb sp = m.sigma_s_phase(-glm::dot(v, glm::normalize(glm::dvec3(l.direction))));
    const Rgb st = m.sigma_t();
    Rgb out;
    for (int c = 0; c < 3; ++c) out[c] = double(l.intensity[c]) * sp[c] * -std::expm1(-st[c] * t) / st[c];
    return out;
  }
  if (l.type == LightType::omni) {
    PointLight p;
    p.position = glm::dvec3(l.position) + dp;
    p.intensity = Rgb(l.intensity[0], l.intensity[1], l.intensity[2]);
    p.min_distance = l.min_distance;
    return inscatter_point(lut, p, eye, v, 0.0, t);
  }
  SpotLight s;
  s.position = glm::dvec3(l.position) + dp;
  s.axis = glm::normalize(glm::dvec3(l.direction));
  s.cos_outer = double(l.cos_outer) + dco;
  s.intensity = Rgb(l.intensity[0], l.intensity[1], l.intensity[2]);
  s.min_distance = l.min_distance;
  s.falloff = l.falloff;
  s.power = l.power;
  s.nodes = l.nodes;
  return inscatter_spot(lut, s, eye, v, 0.0, t);
}

// The lit segments of a pixel ray, within [0, t_scene]; a topology signature (the faces crossed).
struct Segment {
  double t[2];
  double cosine[2];  // incidence of the mesh face at each end (1: not a mesh end)
  bool mesh[2];      // the end is a volume face (not the eye or the scene)
};
std::vector<Segment> lit_segments(const TestLight& tl, glm::dvec3 eye, glm::dvec3 v, double ts, int* signature) {
  std::vector<Segment> segs;
  int sig = 0;
  for (std::size_t f = 0; f < tl.faces.size(); ++f) {
    double t0 = 0.0, t1 = ts, c0, c1;
    int p0, p1;
    if (clip_segment(tl.faces[f], tl.shadow_reversed, eye, v, tl.zmax, t0, t1, &p0, &p1, &c0, &c1)) {
      segs.push_back(Segment{{t0, t1}, {c0, c1}, {p0 >= 0, p1 >= 0}});
      sig = sig * 131 + int(f) * 17 + (p0 + 1) * 8 + (p1 + 1) + 1;
    }
  }
  if (signature) *signature = sig;
  return segs;
}

// The expected pixel value: Σ_segments L(t1) − L(t0) (CPU, cumulative as the GPU), and its fp32
// tolerance, term by term (each term is an upper bound of one fp32 error source of the GPU path):
//  (1) 64ε |L(t_i)| per cumulative term: exp/expm1 and the phase sum (≲ 8 ulp), the table path's
//      fp32 bilinear weights and tail combination with κ ≤ 2 (media::MediumLut's conditioning
//      limit: ≤ 2·(8 ulp) per lookup, 4 lookups for the fixed falloff), the Gauss–Legendre sums
//      (≤ nodes·ε relative for positive terms, 17 nodes), and the fp32 blend of ≤ 4 fragments per
//      face layer into the accumulation (≤ 4ε of Σ|L_i|);
//  (2) |dL/dt| δt at each end, δt the fp32 position of that end:
//      - a mesh end: 16ε (t + 10)/cos θ, θ the incidence on the face.  volume_face.frag intersects
//        the exact pixel ray with the plane through the triangle's fp32 vertices, so δt is the
//        vertices' error normal to the face (the compute pass's fp32 ndc_to_rel · ndc: ≤ 4 terms,
//        |terms| ≲ t + 10 for eye-relative translations up to ~10, ≤ 8ε(t + 10)) plus the pixel
//        ray's direction error (≤ 4ε t: 3 fp32 terms and a normalisation) and the plane
//        dot products (≤ 4ε t), all over cos θ.  Measured (VerticesAndPlaneTIsExact): ≤ 4.2
//        of the 16, at that test's noise floor.
//      - a scene end: the depth reconstruction's fp32 error (pixel_scene_distance).
//  (3) spotlights only: the cone ends strictly inside a lit segment (the entry/exit shared by both
//      cumulative terms of a segment cancels bit for bit): |dL/dt| there times the fp32 root error
//      of clip_segment_to_cone_cs.  g(t) = (a·w)² − c²|w|², w = t v − P: its fp32 value is off by
//      δg ≤ 16ε r (r + t) (r = |w|; v ±3ε, P ±ε(r + t), a, c² ±2ε, ~10 roundings of r² terms),
//      and the root moves by the δt solving |g'| δt + |g''| δt²/2 = δg (first order, or the
//      square root at a tangent chord);
//  (4) spotlights with a falloff: cos φ − cos θ_o cancels near the cone's edge; cos φ =
//      (a·v) sin ξ + (a·ŵ) cos ξ carries ≤ 8ε in fp32, so the falloff f = ((cos φ − c)/(1 − c))^N
//      is off by N·8ε/(cos φ − c) relative, i.e. per cumulative term
//      8ε ∫ integrand · N/(cos φ − c) = 8ε (|∂L/∂c| + N L/(1 − c)) (c = cos θ_o; the cone's own
//      movement with c adds nothing: the integrand vanishes at the edge for N > 0);
//  (5) spot and omni lights: the light's position relative to the ray.  The shaders take the
//      eye-relative position P in fp32 (±ε|P|), the ray direction at the segment (±3ε t) and form
//      t0 = P·v and h = |P − t0 v| in fp32 (±4ε|P|): an effective light displacement
//      δP ≤ 8ε max(|P|, t), so per cumulative term |∇_P L(t)| · 8ε max(|P|, t) (central
//      differences).  Dominant for rays passing close to the light (small h).
// `full` = false skips (3), (4) and the tolerance altogether (neighbour rays: only the value and
// the topology signature are used).
struct Expected {
  Rgb value{0.0}, tol{0.0}, magnitude{0.0};  // magnitude: Σ|L(t_i)| (the cancellation's scale)
  int signature = 0;
};
Expected expected_pixel(const TestLight& tl, const MediumLut& lut, const Frame& f, double px, double py,
                        float scene_depth, bool full = true) {
  Expected e;
  const glm::dvec3 v = pixel_dir(f, px, py);
  double dts = 0.0;
  const double ts = pixel_scene_distance(f, px, py, scene_depth, &dts);
  const bool spot = tl.gpu.type == LightType::spot;
  const double n_fall = tl.gpu.falloff == SpotFalloff::none ? 0.0
                        : tl.gpu.falloff == SpotFalloff::fixed ? 1.0 : double(tl.gpu.power);
  const double co = tl.gpu.cos_outer;
  for (const Segment& sg : lit_segments(tl, f.eye, v, ts, &e.signature)) {
    for (int end = 0; end < 2; ++end) {
      const double t = sg.t[end];
      if (t <= 0.0) continue;
      const Rgb l = cumulative(tl, lut, f.eye, v, t);
      for (int c = 0; c < 3; ++c) {
        e.value[c] += end ? l[c] : -l[c];
        e.magnitude[c] += std::abs(l[c]);
      }
      if (!full) continue;
      const double dt = sg.mesh[end] ? 16.0 * kEps * (t + 10.0) / std::max(sg.cosine[end], 1e-3) : dts;
      const double h = std::max(1e-4 * t, 1e-6);
      const Rgb lp = cumulative(tl, lut, f.eye, v, t + h), lm = cumulative(tl, lut, f.eye, v, t - h);
      Rgb fall(0.0);
      if (spot && n_fall > 0.0) {  // (4)
        const double hc = 1e-6;
        const Rgb cp = cumulative(tl, lut, f.eye, v, t, hc), cm = cumulative(tl, lut, f.eye, v, t, -hc);
        for (int c = 0; c < 3; ++c) {
          fall[c] = 8.0 * kEps * (std::abs(cp[c] - cm[c]) / (2.0 * hc) + n_fall * std::abs(l[c]) / (1.0 - co));
        }
      }
      if (tl.gpu.type != LightType::directional) {  // (5)
        const double pr = glm::length(glm::dvec3(tl.gpu.position) - f.eye), hp = 1e-6 * std::max(pr, 1.0);
        Rgb g2(0.0);
        for (int k = 0; k < 3; ++k) {
          glm::dvec3 d(0.0);
          d[k] = hp;
          const Rgb a = cumulative(tl, lut, f.eye, v, t, 0.0, d), b = cumulative(tl, lut, f.eye, v, t, 0.0, -d);
          for (int c = 0; c < 3; ++c) g2[c] += std::pow((a[c] - b[c]) / (2.0 * hp), 2.0);
        }
        for (int c = 0; c < 3; ++c) fall[c] += std::sqrt(g2[c]) * 8.0 * kEps * std::max(pr, t);
      }
      for (int c = 0; c < 3; ++c) {
        e.tol[c] += 64.0 * kEps * std::abs(l[c]) + std::abs(lp[c] - lm[c]) / (2.0 * h) * dt + fall[c];
      }
    }
    if (!full || !spot) continue;
    // (3) cone ends inside the segment.
    const glm::dvec3 P(tl.gpu.position), a = glm::normalize(glm::dvec3(tl.gpu.direction));
    double c0, c1;
    if (!kernels::clip_segment_to_cone(f.eye, v, sg.t[0], sg.t[1], P, a, co, c0, c1) || !(c1 > c0)) continue;
    for (int end = 0; end < 2; ++end) {
      const double tc = end ? c1 : c0;
      if (!(end ? tc < sg.t[1] : tc > sg.t[0])) continue;
      const glm::dvec3 w = f.eye + tc * v - P;
      const double r = glm::length(w), aw = glm::dot(a, w), av = glm::dot(a, v);
      const double g1 = std::abs(2.0 * (aw * av - co * co * glm::dot(w, v))), g2 = std::abs(2.0 * (av * av - co * co));
      const double dg = 16.0 * kEps * r * (r + tc);
      const double dtc = g2 > 0.0 ? (std::sqrt(g1 * g1 + 2.0 * g2 * dg) - g1) / g2 : dg / std::max(g1, 1e-300);
      const double hh = std::max(1e-4 * (c1 - c0), 1e-7);
      const Rgb la = cumulative(tl, lut, f.eye, v, end ? tc - hh : tc), lb = cumulative(tl, lut, f.eye, v, end ? tc : tc + hh);
      for (int c = 0; c < 3; ++c) e.tol[c] += std::abs(lb[c] - la[c]) / hh * dtc;
    }
  }
  return e;
}

struct CheckStats {
  int lit = 0, edge = 0;
  double max_rel = 0.0;      // |gpu − cpu| / cpu over interior lit pixels
  double max_tol_rel = 0.0;  // the derived bar, relative
  double max_ratio = 0.0;    // max |gpu − cpu| / tol over interior pixels (≤ 1 passes)
};

// Every pixel: interior pixels (nearby rays, ±1/64 px, cross the same faces) must match within
// the derived tolerance (expected_pixel: no empirical floor); edge pixels anything between their
// neighbours' answers (± their own tolerance): the rasteriser's coverage decision moves a volume
// edge by at most the vertex snapping, 2^-(subPixelPrecisionBits + 1) ≤ 1/512 px on lavapipe, so
// a pixel whose ±1/64 px neighbours cross the same faces sees exactly those faces.
CheckStats check_image(const std::vector<float>& img, const TestLight& tl, const MediumLut& lut, const Frame& f,
                       float scene_depth) {
  CheckStats st;
  double peak = 0.0;
  std::vector<Expected> ex(std::size_t(kExtent.width) * kExtent.height);
  for (int y = 0; y < int(kExtent.height); ++y)
    for (int x = 0; x < int(kExtent.width); ++x) {
      Expected& e = ex[std::size_t(y) * kExtent.width + x];
      e = expected_pixel(tl, lut, f, x + 0.5, y + 0.5, scene_depth);
      peak = std::max(peak, e.value[0]);
    }
  int reported = 0;
  for (int y = 0; y < int(kExtent.height); ++y) {
    for (int x = 0; x < int(kExtent.width); ++x) {
      const Expected& e = ex[std::size_t(y) * kExtent.width + x];
      Rgb lo = e.value, hi = e.value;
      bool edge = false;
      for (auto [jx, jy] : {std::pair{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}) {
        const Expected n = expected_pixel(tl, lut, f, x + 0.5 + jx / 64.0, y + 0.5 + jy / 64.0, scene_depth, false);
        if (n.signature != e.signature) {
          edge = true;
          for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], n.value[c]);
            hi[c] = std::max(hi[c], n.value[c]);
          }
        }
      }
      if (e.value[0] > 0.0) ++st.lit;
      if (edge) ++st.edge;
      for (int c = 0; c < 3; ++c) {
        const double g = img[(std::size_t(y) * kExtent.width + x) * 4 + std::size_t(c)];
        const double tol = e.tol[c];
        const bool ok = g >= lo[c] - tol && g <= hi[c] + tol;
        if (!ok && reported++ < 20) {
          ADD_FAILURE() << "pixel " << x << "," << y << " c" << c << (edge ? " (edge)" : "") << ": gpu " << g
                        << " cpu " << e.value[c] << " [" << lo[c] << ", " << hi[c] << "] tol " << tol;
        }
        if (!edge && e.value[c] > 1e-3 * peak) {
          st.max_rel = std::max(st.max_rel, std::abs(g - e.value[c]) / e.value[c]);
          st.max_tol_rel = std::max(st.max_tol_rel, tol / e.value[c]);
        }
        if (!edge && tol > 0.0) st.max_ratio = std::max(st.max_ratio, std::abs(g - e.value[c]) / tol);
      }
    }
  }
  EXPECT_EQ(reported, 0) << "mismatching pixel channels (first 20 shown)";
  return st;
}

// Orthographic light box of a directional light; reversed: z → 1 − z.
TestLight directional_light(bool shadow_reversed, double zmax) {
  TestLight tl;
  const glm::dvec3 l = glm::normalize(glm::dvec3(0.31, -0.87, -0.22));
  const glm::dvec3 c(0.2, 0.4, -1.5);
  const glm::dmat4 view = glm::lookAt(c - 6.0 * l, c, glm::dvec3(0, 0, 1));
  glm::dmat4 P = glm::orthoRH_ZO(-2.3, 2.1, -1.9, 2.6, 1.0, 11.0) * view;
  if (shadow_reversed) {
    glm::dmat4 flip(1.0);
    flip[2][2] = -1.0;
    flip[3][2] = 1.0;
    P = flip * P;
  }
  tl.faces = {P};
  tl.shadow_reversed = shadow_reversed;
  tl.zmax = zmax;
  tl.gpu.type = LightType::directional;
  tl.gpu.direction = glm::vec3(l);
  tl.gpu.intensity = glm::vec3(2.0f, 1.5f, 1.2f);
  return tl;
}

// A spotlight whose shadow frustum (square, slightly wider than the cone) is the mesh.
TestLight spot_light(glm::dvec3 pos, glm::dvec3 axis, double half_angle, SpotFalloff falloff, float power = 1.0f) {
  TestLight tl;
  axis = glm::normalize(axis);
  const glm::dvec3 up = std::abs(axis.y) > 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dmat4 view = glm::lookAt(pos, pos + axis, up);
  const glm::dmat4 proj = glm::perspectiveRH_ZO(2.0 * half_angle * 1.08, 1.0, 0.2, 14.0);
  tl.faces = {proj * view};
  tl.gpu.type = LightType::spot;
  tl.gpu.position = glm::vec3(pos);
  tl.gpu.direction = glm::vec3(axis);
  tl.gpu.cos_outer = float(std::cos(half_angle));
  tl.gpu.intensity = glm::vec3(30.0f, 24.0f, 18.0f);
  tl.gpu.falloff = falloff;
  tl.gpu.power = power;
  return tl;
}

TestLight omni_light(glm::dvec3 pos) {
  TestLight tl;
  tl.light_view = glm::lookAt(pos, pos + glm::dvec3(0.3, -0.2, -1.0), glm::dvec3(0, 1, 0));
  for (int f = 0; f < 6; ++f) tl.faces.push_back(cube_face_view_proj(f, tl.light_view, tl.cube_near, tl.cube_far, false));
  tl.gpu.type = LightType::omni;
  tl.gpu.position = glm::vec3(pos);
  tl.gpu.intensity = glm::vec3(20.0f, 16.0f, 12.0f);
  return tl;
}

// Renders one frame with `tl` (shadow maps filled with the forward depth tl.zmax) and a flat
// scene depth; returns the accumulation image.
std::vector<float> render(VolumetricContext& ctx, const std::shared_ptr<DeviceMedium>& dm, const Frame& f,
                          float scene_depth, const TestLight& tl, VkExtent2D shadow_extent = {48, 40}) {
  Caller& c = caller();
  const bool cube = tl.gpu.type == LightType::omni;
  DepthImage depth(c, kExtent, 1, scene_depth, VK_IMAGE_USAGE_SAMPLED_BIT);
  const float stored = float(tl.shadow_reversed ? 1.0 - tl.zmax : tl.zmax);
  DepthImage shadow(c, shadow_extent, cube ? 6 : 1, stored, VK_IMAGE_USAGE_SAMPLED_BIT);
  Viewer viewer;
  viewer.view_proj = glm::mat4(f.proj * f.view);
  viewer.eye = glm::vec3(f.eye);
  viewer.extent = kExtent;
  viewer.reversed_z = f.reversed;
  ShadowMap sm;
  sm.kind = cube ? ShadowMapKind::cube : ShadowMapKind::simple;
  sm.image = shadow.image;
  sm.view = shadow.view;
  sm.extent = shadow_extent;
  sm.light_view_proj = glm::mat4(cube ? tl.light_view : tl.faces[0]);
  sm.near_plane = float(tl.cube_near);
  sm.far_plane = float(tl.cube_far);
  sm.reversed_z = tl.shadow_reversed;
  bool ok = true;
  c.submit([&](VkCommandBuffer cmd) {
    SceneDepth sd{depth.image, depth.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_FORMAT_D32_SFLOAT};
    auto r1 = ctx.begin_accumulation(cmd, sd, viewer, dm);
    auto r2 = r1 ? ctx.render_volume(cmd, sm, tl.gpu) : r1;
    auto r3 = r2 ? ctx.end_accumulation(cmd) : r2;
    ok = r3.ok();
    if (!ok) ADD_FAILURE() << r3.error().message;
  });
  return ok ? read_accumulation(c, ctx, kExtent) : std::vector<float>();
}

class VulkanVolume : public CallerTest {};

struct Rig {
  std::unique_ptr<VolumetricContext> ctx;
  std::shared_ptr<DeviceMedium> dm;
};
Rig make_setup(const MediumLut& lut) {
  Rig s;
  auto ctx = VolumetricContext::create(caller().context_info(kExtent));
  EXPECT_TRUE(ctx) << ctx.error().message;
  if (!ctx) return s;
  s.ctx = std::move(ctx).value();
  auto dm = s.ctx->create_medium(lut);
  EXPECT_TRUE(dm) << dm.error().message;
  if (dm) s.dm = dm.value();
  return s;
}

void report(const char* what, const CheckStats& s) {
  std::printf("%s: %d lit pixels (%d edge), max relative error %.3g (derived bar up to %.3g), max error/bar %.3g\n",
              what, s.lit, s.edge, s.max_rel, s.max_tol_rel, s.max_ratio);
}

// (a) + (e): the all-far shadow map's volume is the light's box; reversed-Z viewer and shadow map
// give the same image.  Bar: the per-pixel fp32 error model of expected_pixel.  There is no
// global relative bar: a short segment (Δt) seen at incidence θ has a relative error
// ≈ δt/Δt ≈ 16ε (t + 10)/(Δt cos θ), which is 1e-4 already at Δt cos θ ≈ 0.2 (measured max
// relative 4e-4 on the shortest lit segments, all within their per-pixel bars).
TEST_F(VulkanVolume, DirectionalAllFarShadowMapIsTheLightBox) {
  Rig s = make_setup(small_lut());
  ASSERT_TRUE(s.ctx && s.dm);
  std::vector<float> images[2];
  for (bool reversed : {false, true}) {
    const Frame f = make_frame(reversed);
    const float z = plane_depth(f, 7.5);  // a plane parallel to the image cutting through the box
    const TestLight tl = directional_light(reversed, 1.0);
    images[reversed] = render(*s.ctx, s.dm, f, z, tl);
    ASSERT_FALSE(images[reversed].empty());
    const CheckStats st = check_image(images[reversed], tl, small_lut(), f, z);
    EXPECT_GT(st.lit, 500);
    EXPECT_LE(st.max_ratio, 1.0);  // the per-pixel derived bar (check_image also flags each pixel)
    report(reversed ? "directional all-far, reversed Z" : "directional all-far, standard Z", st);
  }
  // (e) pixel by pixel, reversed vs standard: both within their bars of the same exact value.
  double max_rel = 0.0;
  for (std::size_t i = 0; i < images[0].size(); ++i) {
    const double a = images[0][i], b = images[1][i];
    if (std::abs(a) > 1e-3) max_rel = std::max(max_rel, std::abs(a - b) / std::abs(a));
  }
  std::printf("directional reversed vs standard: max relative difference %.3g (edge pixels included)\n", max_rel);
}

// The distance t the face shader uses, pixel by pixel, against the exact ray–box intersection
// (directional light: L(t) = E σ_s p (1 − e^{−σ_t t})/σ_t is invertible).  A scene plane at view
// distance d between a pixel's front and back face leaves P_d = L(t_s) − L(t_f) (the back face
// fails the depth test and the stencil pass adds L(t_s)), so t_f = L⁻¹(L(t_s) − P_d); a far scene
// leaves P_∞ = L(t_b) − L(t_f), so t_b = L⁻¹(P_∞ + L(t_f)).  Reversed-Z viewer (its depth
// reconstruction error is ~1e-6, so it does not drown the measurement).  Bar per pixel: the mesh-
// end model of expected_pixel, 16ε (t + 10)/cos θ, plus the measurement's own noise (the fp32
// error of the pixel values and of L(t_s): expected_pixel's tolerance over dL/dt).  Interior
// pixels only (whole-pixel neighbours cross the same faces).  Before the exact intersection
// (interpolated positions) this measured |δt| up to ~1e-4.
TEST_F(VulkanVolume, FaceDistanceIsTheExactRayPlaneIntersection) {
  Rig s = make_setup(small_lut());
  ASSERT_TRUE(s.ctx && s.dm);
  for (double zmax : {1.0, 0.43}) {
    const Frame f = make_frame(true);
    const TestLight tl = directional_light(false, zmax);
    const int W = int(kExtent.width), H = int(kExtent.height);
    const Medium& med = small_lut().medium();
    const double st = med.sigma_t()[0];
    auto sp = [&](glm::dvec3 v) {
      return double(tl.gpu.intensity[0]) * med.sigma_s_phase(-glm::dot(v, glm::normalize(glm::dvec3(tl.gpu.direction))))[0];
    };
    auto inv = [&](glm::dvec3 v, double l) { return -std::log1p(-l * st / sp(v)) / st; };
    auto slope = [&](glm::dvec3 v, double t) { return sp(v) * std::exp(-st * t); };  // dL/dt
    const float zfar = 0.0005f;  // reversed Z: far scene
    std::vector<float> far_img = render(*s.ctx, s.dm, f, zfar, tl);
    ASSERT_FALSE(far_img.empty());
    std::vector<double> tf(std::size_t(W * H), -1.0), noise(std::size_t(W * H), 0.0);
    for (double d = 3.0; d <= 12.0; d += 0.5) {
      const float z = plane_depth(f, d);
      std::vector<float> img = render(*s.ctx, s.dm, f, z, tl);
      ASSERT_FALSE(img.empty());
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          const std::size_t i = std::size_t(y * W + x);
          if (tf[i] >= 0.0) continue;
          const glm::dvec3 v = pixel_dir(f, x + 0.5, y + 0.5);
          double dts;
          const double ts = pixel_scene_distance(f, x + 0.5, y + 0.5, z, &dts);
          const std::vector<Segment> segs = lit_segments(tl, f.eye, v, 1e9, nullptr);
          if (segs.size() != 1 || !(ts > segs[0].t[0] + 0.1 && ts < segs[0].t[1] - 0.1)) continue;
          const double ls = cumulative(tl, small_lut(), f.eye, v, ts)[0];
          tf[i] = inv(v, ls - img[i * 4]);
          const double lf = cumulative(tl, small_lut(), f.eye, v, tf[i])[0];
          noise[i] = (64.0 * kEps * (ls + lf) + slope(v, ts) * dts) / slope(v, tf[i]);
        }
    }
    int n = 0;
    double worst[2] = {0.0, 0.0}, coef[2] = {0.0, 0.0}, ratio = 0.0;
    for (int y = 1; y + 1 < H; ++y)
      for (int x = 1; x + 1 < W; ++x) {
        const std::size_t i = std::size_t(y * W + x);
        if (tf[i] < 0.0) continue;
        const glm::dvec3 v = pixel_dir(f, x + 0.5, y + 0.5);
        int sig, sn;
        const std::vector<Segment> segs = lit_segments(tl, f.eye, v, 1e9, &sig);
        bool edge = false;
        for (auto [jx, jy] : {std::pair{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}) {
          lit_segments(tl, f.eye, pixel_dir(f, x + 0.5 + jx, y + 0.5 + jy), 1e9, &sn);
          edge |= sn != sig;
        }
        if (edge) continue;
        ++n;
        const Segment& sg = segs[0];
        const double lf = cumulative(tl, small_lut(), f.eye, v, tf[i])[0];
        const double tb = inv(v, far_img[i * 4] + lf);
        const double meas[2] = {tf[i], tb};
        const double nz[2] = {noise[i], noise[i] * slope(v, tf[i]) / slope(v, tb) +
                                            64.0 * kEps * (lf + cumulative(tl, small_lut(), f.eye, v, tb)[0]) / slope(v, tb)};
        for (int e = 0; e < 2; ++e) {
          const double err = std::abs(meas[e] - sg.t[e]);
          const double model = 16.0 * kEps * (sg.t[e] + 10.0) / std::max(sg.cosine[e], 1e-3);
          worst[e] = std::max(worst[e], err);
          coef[e] = std::max(coef[e], err / model * 16.0);
          ratio = std::max(ratio, err / (model + nz[e]));
          if (err > model + nz[e]) {
            ADD_FAILURE() << "pixel " << x << "," << y << (e ? " back" : " front") << ": t " << meas[e] << " exact "
                          << sg.t[e] << " |dt| " << err << " bar " << model << " + noise " << nz[e];
          }
        }
      }
    EXPECT_GT(n, 1000);
    std::printf("face t, zmax %.2f: %d pixels, max |dt| front %.3g back %.3g; as k in k eps (t + 10)/cos: %.3g, %.3g "
                "(bar 16 + noise); max error/bar %.3g\n", zmax, n, worst[0], worst[1], coef[0], coef[1], ratio);
  }
}

// (c) an occluder plane at forward depth 0.43 ends every lit segment.
TEST_F(VulkanVolume, DirectionalOccluderPlaneEndsTheLitSegment) {
  Rig s = make_setup(small_lut());
  ASSERT_TRUE(s.ctx && s.dm);
  const Frame f = make_frame(false);
  const float z = 0.9995f;  // far scene
  const TestLight tl = directional_light(false, 0.43);
  std::vector<float> img = render(*s.ctx, s.dm, f, z, tl);
  ASSERT_FALSE(img.empty());
  const CheckStats st = check_image(img, tl, small_lut(), f, z);
  EXPECT_GT(st.lit, 500);
  EXPECT_LE(st.max_ratio, 1.0);
  report("directional occluder plane", st);
}

// (b) spot, all-far shadow map, fixed falloff: GPU = CPU inscatter_spot (same table) within
// fp32; and the table against the double-precision reference (compute_spot_inscatter_reference).
void spot_case(const char* what, const Frame& f, double scene_distance, const TestLight& tl) {
  Rig s = make_setup(spot_lut());
  ASSERT_TRUE(s.ctx && s.dm);
  const float z = plane_depth(f, scene_distance);
  std::vector<float> img = render(*s.ctx, s.dm, f, z, tl);
  ASSERT_FALSE(img.empty());
  const CheckStats st = check_image(img, tl, spot_lut(), f, z);
  EXPECT_GT(st.lit, 300);
  report(what, st);
  // The table's own error on these rays: CPU table vs reference over each pixel's lit segments,
  // relative to the cumulative magnitudes the ± accounting differences (the LUT error model).
  if (tl.gpu.type != LightType::spot) return;
  SpotLight sl;
  sl.position = glm::dvec3(tl.gpu.position);
  sl.axis = glm::normalize(glm::dvec3(tl.gpu.direction));
  sl.cos_outer = tl.gpu.cos_outer;
  sl.intensity = Rgb(tl.gpu.intensity[0], tl.gpu.intensity[1], tl.gpu.intensity[2]);
  sl.falloff = tl.gpu.falloff;
  sl.power = tl.gpu.power;
  sl.nodes = tl.gpu.nodes;
  // Bars (triangle inequality): |GPU − ref| ≤ tol (GPU vs CPU through the same table, derived in
  // expected_pixel) + |CPU − ref| (the table's own error), and the table's error ≤ 1e-3 of the
  // cumulative magnitudes Σ|L(t_i)| it differences: the table error is O(Δ²) in the texel size,
  // ≤ 1e-4 at 2048 × 512 (docs/measurements/core.md), so ≤ 64 × 1e-4 at this 8× coarser 256 × 64
  // table in the worst medium; 1e-3 is the measured-with-margin bar for this mild medium
  // (measured ≤ 1.2e-4).
  // (The previous single bar |GPU − ref| / Σ|L| ≤ 1e-3 failed at 9.4e-3 on the occluder case at
  // ONE pixel whose value is 1e-9 (1e-8 of the peak): a segment grazing the cone edge, where
  // the falloff cancellation and the t error are large relative to the pixel and the table plays
  // no part — GPU and CPU agree there within the derived bar.)
  double worst = 0.0, worst_table = 0.0;
  int over = 0;
  for (int y = 0; y < int(kExtent.height); y += 3) {
    for (int x = 0; x < int(kExtent.width); x += 3) {
      const Expected e = expected_pixel(tl, spot_lut(), f, x + 0.5, y + 0.5, z);
      if (!(e.magnitude[0] > 0.0)) continue;
      const glm::dvec3 v = pixel_dir(f, x + 0.5, y + 0.5);
      Rgb ref(0.0);
      for (const Segment& sg : lit_segments(tl, f.eye, v, pixel_scene_distance(f, x + 0.5, y + 0.5, z), nullptr)) {
        const Rgb r = compute_spot_inscatter_reference(test_medium(), sl, f.eye, v, sg.t[0], sg.t[1]);
        for (int c = 0; c < 3; ++c) ref[c] += r[c];
      }
      const double g = img[(std::size_t(y) * kExtent.width + x) * 4];
      worst = std::max(worst, std::abs(g - ref[0]) / e.magnitude[0]);
      worst_table = std::max(worst_table, std::abs(e.value[0] - ref[0]) / e.magnitude[0]);
      if (std::abs(g - ref[0]) > e.tol[0] + 1e-3 * e.magnitude[0]) ++over;
    }
  }
  std::printf("%s: CPU table vs double reference, max |error| / sum |L(t_i)| = %.3g; GPU vs reference %.3g\n", what,
              worst_table, worst);
  EXPECT_LE(worst_table, 1e-3);
  EXPECT_EQ(over, 0) << "pixels with |GPU - ref| > tol + 1e-3 sum |L(t_i)|";
}

TEST_F(VulkanVolume, SpotAllFarFixedFalloff) {
  const Frame f = make_frame(false);
  spot_case("spot fixed, all-far", f, 9.0,
            spot_light({1.2, 3.1, -1.0}, {-0.25, -1.0, -0.35}, glm::radians(34.0), SpotFalloff::fixed));
}

TEST_F(VulkanVolume, SpotAllFarNoFalloffAndCustom) {
  const Frame f = make_frame(false);
  spot_case("spot none, all-far", f, 9.0,
            spot_light({1.2, 3.1, -1.0}, {-0.25, -1.0, -0.35}, glm::radians(34.0), SpotFalloff::none));
  spot_case("spot custom N=2.6, all-far", f, 9.0,
            spot_light({1.2, 3.1, -1.0}, {-0.25, -1.0, -0.35}, glm::radians(34.0), SpotFalloff::custom, 2.6f));
}

TEST_F(VulkanVolume, SpotOccluderPlane) {
  const Frame f = make_frame(false);
  TestLight tl = spot_light({1.2, 3.1, -1.0}, {-0.25, -1.0, -0.35}, glm::radians(34.0), SpotFalloff::fixed);
  tl.zmax = 0.97;  // forward depth of a plane of constant light-view depth inside the frustum
  spot_case("spot fixed, occluder plane", f, 9.0, tl);
}

// (d) the camera inside the lit volume: depth clamp keeps the mesh closed, nothing special.
TEST_F(VulkanVolume, CameraInsideSpotVolume) {
  const glm::dvec3 pos(1.2, 3.1, -1.0), axis = glm::normalize(glm::dvec3(-0.25, -1.0, -0.35));
  const glm::dvec3 eye = pos + 2.6 * axis + glm::dvec3(0.1, 0.0, 0.05);
  const Frame f = make_frame(false, eye, eye + glm::dvec3(0.4, -0.3, -1.0));
  spot_case("camera inside spot", f, 6.0, spot_light(pos, axis, glm::radians(34.0), SpotFalloff::fixed));
}

TEST_F(VulkanVolume, CameraInsideOmniVolume) {
  const glm::dvec3 pos(0.4, 1.5, 0.8);
  const glm::dvec3 eye = pos + glm::dvec3(0.9, 0.35, 1.1);
  const Frame f = make_frame(false, eye, pos + glm::dvec3(-0.5, -0.2, -1.0));
  spot_case("camera inside omni", f, 7.5, omni_light(pos));
}

// (f) the caller's device and command buffers; two contexts coexist and agree bit for bit.
TEST_F(VulkanVolume, TwoContextsCoexistOnTheCallersDevice) {
  Rig a = make_setup(small_lut()), b = make_setup(small_lut());
  ASSERT_TRUE(a.ctx && a.dm && b.ctx && b.dm);
  const Frame f = make_frame(false);
  const TestLight tl = directional_light(false, 1.0);
  std::vector<float> ia = render(*a.ctx, a.dm, f, 0.999f, tl);
  std::vector<float> ib = render(*b.ctx, b.dm, f, 0.999f, tl);
  ASSERT_EQ(ia.size(), ib.size());
  EXPECT_EQ(ia, ib);
  double sum = 0.0;
  for (float v : ia) sum += v;
  EXPECT_GT(sum, 0.0);
}

}  // namespace
