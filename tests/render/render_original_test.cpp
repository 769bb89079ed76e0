// SPDX-License-Identifier: Apache-2.0
// The original library's in-scatter path as a baseline (VolumeDesc::inscatter_table =
// original_per_light, RenderSettings::original_table; media/vulkan/volumetric.h):
//   1. the table itself: every entry of the GPU's 128 × 512 fp16 table (omni: layer 0; the fixed
//      spot: layers 0–2) against the same left Riemann sum evaluated in double, within its fp16
//      and fp32 rounding (derived below);
//   2. the images: on dusty-room's spot (fixed falloff) and omni at 96 × 54, the original path's
//      relative RMSE against the CPU reference is LARGER than polygonal volumes' (the medium table)
//      and within the rectangle rule's O(Δ/N) bound, computed per pixel (derived below), over all
//      pixels and over those where the rule resolves the light's peak;
//   3. the falloffs and attenuations it cannot carry are refused by name; directional lights are
//      unchanged (the closed form, bit for bit).
// Validation silent throughout.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

#include "media/gpu_medium.h"
#include "media/kernels/cone.h"
#include "original_table_pass.h"
#include "render_fixture.h"

namespace mr = media::render;
namespace fx = media::render::fixture;
using media::Rgb;

namespace {

constexpr int kN = 128, kRows = 512, kLayers = 3;
// fp16 storage: Vulkan lets a conversion to a narrower float round to nearest OR toward zero
// (lavapipe's imageStore truncates), so a stored value is within one ulp, 2^-10 relative.
constexpr double kU16 = 1.0 / 1024.0;
constexpr double kU32 = 1.0 / 16777216.0;    // fp32 unit roundoff 2^-24

// The light as the GPU saw it: eye-relative position, intensity, the range sphere's radius.
struct TableLight {
  glm::dvec3 P{0.0};  // light − eye
  double D = 0.0, R = 0.0;
  Rgb I{0.0};
};

TableLight table_light(const mr::FrameResult& f) {
  TableLight t;
  t.P = glm::dvec3(glm::vec3(f.light.position)) - glm::dvec3(glm::vec3(f.view.eye));
  t.D = glm::length(t.P);
  t.I = f.light.intensity;
  std::vector<glm::dmat4> faces;
  for (const mr::ShadowFace& s : f.shadows.faces) faces.emplace_back(glm::dmat4(s.view_proj));
  auto r = media::vk::original_table_radius(faces.data(), int(faces.size()), glm::dvec3(f.light.position));
  if (!r) throw std::runtime_error(r.error().message);
  t.R = r.value();
  return t;
}

// One sample of the integrand on the ray at (t0, h) from the light: f_c = Σ σ_s p(μ)
// e^{−σ_t (t + r)} I_c / r², μ = −δ/r, and the fp32 error model of its GPU evaluation (relative):
//   position:  δ = t − t0 from fp32 t = t_a + jΔ/(N − 1) and t0 = D cos θ carries an absolute
//              error ε_δ ≤ 4u (t + D); it moves 1/r² by 2|δ| ε_δ / r² and μ by ε_δ h²/r³;
//   angle:     μ from fp32 δ and r carries ≤ 4 ulp more; |Δ ln p| ≤ |∂ ln(σ_s p)/∂μ| |Δμ|
//              (the forward peak's slope, by a central difference in double);
//   exp:       its argument σ_t (t + r) to ≤ 4 ulp relative → 4u σ_t (t + r) absolute;
//   the rest:  r², the products, the phase sum's terms: ≤ 16u.
struct Sample {
  Rgb f{0.0};
  double dl = 0.0, r = 0.0, rel_err = 0.0;
};

// Σ_i σ_s,i p_i(μ) of the medium's GPU encoding (gpu_medium_from: the σ_s and phase parameters the
// shaders read, in fp32), evaluated in double by the shared kernel phase_term_evaluate.
Rgb sigma_s_phase(const media::gpu::GpuMedium& g, double mu) {
  Rgb s(0.0);
  for (int i = 0; i < g.lut_layout.x; ++i) {
    const glm::vec4 ss = g.term_sigma_s[i], p = g.term_params[i];
    const double ph = media::kernels::phase_term_evaluate(int(ss.w), double(p.x), double(p.y), double(p.z), double(p.w), mu);
    for (int c = 0; c < 3; ++c) s[c] += double(ss[c]) * ph;
  }
  return s;
}

const media::gpu::GpuMedium& gpu_medium() {
  static const media::gpu::GpuMedium g = *media::gpu_medium_from(fx::test_lut().medium(), std::nullopt, 0);
  return g;
}

Sample integrand(const TableLight& L, double t0, double h, double t, bool error_model = false) {
  Sample s;
  s.dl = t - t0;
  s.r = std::sqrt(h * h + s.dl * s.dl);
  const double mu = std::clamp(-s.dl / s.r, -1.0, 1.0);
  const media::gpu::GpuMedium& g = gpu_medium();
  const Rgb sp = sigma_s_phase(g, mu);
  Rgb st;
  for (int c = 0; c < 3; ++c) st[c] = double(g.sigma_t[c]);
  for (int c = 0; c < 3; ++c) s.f[c] = sp[c] * std::exp(-st[c] * (t + s.r)) * L.I[c] / (s.r * s.r);
  if (!error_model) return s;
  const double e = 1e-6;
  const Rgb hi = sigma_s_phase(g, std::min(mu + e, 1.0)), lo = sigma_s_phase(g, std::max(mu - e, -1.0));
  double slope = 0.0, tau = 0.0;
  for (int c = 0; c < 3; ++c) {
    if (sp[c] > 0.0) slope = std::max(slope, std::abs(hi[c] - lo[c]) / ((std::min(mu + e, 1.0) - std::max(mu - e, -1.0)) * sp[c]));
    tau = std::max(tau, st[c] * (t + s.r));
  }
  const double eps_delta = 4.0 * kU32 * (std::abs(t) + std::abs(t0) + h);
  const double dmu = 4.0 * kU32 + eps_delta * h * h / (s.r * s.r * s.r);
  s.rel_err = kU32 * (4.0 * tau + 16.0) + 2.0 * std::abs(s.dl) * eps_delta / (s.r * s.r) + slope * dmu;
  return s;
}

// The span of a ray in the range sphere (original_table_common.glsl's original_span, in double).
void span(double t0, double h, double R, double& ta, double& delta) {
  const double disc = R * R - h * h;
  ta = delta = 0.0;
  if (!(disc > 0.0)) return;
  const double s = std::sqrt(disc);
  ta = std::max(t0 - s, 0.0);
  delta = std::max(t0 + s, 0.0) - ta;
}

// Row y of the table in double: the left sums S[l][k] = Σ_{j<k} w_l(t_j) f(t_j) Δ/N (w = 1, δ/r,
// h/r) and the error budget A[l][k] = Σ_{j<k} |w_l f_j Δ/N| ε_j of the GPU's fp32 evaluation.
struct Row {
  double ta = 0.0, delta = 0.0;
  std::array<std::array<Rgb, kN>, kLayers> S{}, A{};
};

Row table_row(const TableLight& L, int y, bool error_model) {
  const double theta = M_PI * (y + 0.5) / kRows;
  const double t0 = L.D * std::cos(theta), h = std::max(L.D * std::sin(theta), 1e-6 * L.D);
  Row row;
  span(t0, h, L.R, row.ta, row.delta);
  std::array<Rgb, kLayers> sum{}, abs_sum{};
  for (int k = 0; k < kN; ++k) {
    for (int l = 0; l < kLayers; ++l) {
      row.S[l][k] = sum[l];
      row.A[l][k] = abs_sum[l];
    }
    const Sample s = integrand(L, t0, h, row.ta + k * row.delta / (kN - 1), error_model);
    const double w[kLayers] = {1.0, s.dl / s.r, h / s.r};
    for (int l = 0; l < kLayers; ++l) {
      for (int c = 0; c < 3; ++c) {
        const double term = w[l] * s.f[c] * row.delta / kN;
        sum[l][c] += term;
        // The scan adds ≤ 7 levels of fp32 rounding: 7u of the absolute sum (in rel_err's 16u).
        abs_sum[l][c] += std::abs(term) * s.rel_err;
      }
    }
  }
  return row;
}

float half_at(const std::vector<std::uint16_t>& t, int layer, int y, int k, int c) {
  return glm::unpackHalf1x16(t[((std::size_t(layer) * kRows + y) * kN + k) * 4 + c]);
}

mr::RenderSettings small(mr::LightKind kind, bool original) {
  mr::RenderSettings s = fx::settings(kind, 96, 54);
  s.original_table = original;
  return s;
}

const mr::Scene& dusty_room() {
  static const mr::Scene scene = *mr::make_scene("dusty-room");
  return scene;
}

// The original path's frame of dusty-room's `kind` light (rendered once per process: both tests
// read it).
const mr::FrameResult& original_frame(mr::LightKind kind) {
  static std::map<mr::LightKind, mr::FrameResult> frames;
  auto it = frames.find(kind);
  if (it == frames.end()) {
    auto f = fx::renderer().render(dusty_room(), small(kind, true));
    if (!f) throw std::runtime_error(f.error().message);
    it = frames.emplace(kind, std::move(f).value()).first;
  }
  return it->second;
}

}  // namespace

// 1. The table against its definition.  Each entry is the fp16 rounding of the GPU's fp32 sum:
//   |T − S| ≤ u16 |S| + A + 2^-24,
// u16 = 2^-10 (one ulp: round to nearest or toward zero), A the fp32 evaluation budget of the summed terms (integrand's
// error model above, the scan's 7 levels inside its 16u), 2^-24 the absolute floor of fp16
// subnormals (half their spacing 2^-24 is 2^-25).  The eye lies well inside the range sphere
// (D < 0.9 R): every span starts at the eye and the R the GPU got (float, ≤ 2^-23 off) moves
// Δ by ≤ 2^-23 R²/(R² − D²) relative — inside the 16u.
TEST(OriginalTable, EntriesMatchTheLeftSumInDouble) {
  POLYVOL_REQUIRE_DEVICE();
  for (mr::LightKind kind : {mr::LightKind::omni, mr::LightKind::spot}) {
    const mr::FrameResult& fr = original_frame(kind);
    ASSERT_EQ(fr.original_table.size(), std::size_t(kLayers) * kRows * kN * 4);
    const TableLight L = table_light(fr);
    ASSERT_LT(L.D, 0.9 * L.R);
    const int layers = kind == mr::LightKind::omni ? 1 : 3;  // falloff none / omni: 1; fixed: 3
    double worst = 0.0, peak = 0.0;
    for (int y = 0; y < kRows; ++y) {
      const Row row = table_row(L, y, true);
      for (int l = 0; l < layers; ++l) {
        for (int k = 0; k < kN; ++k) {
          for (int c = 0; c < 3; ++c) {
            const double got = half_at(fr.original_table, l, y, k, c), want = row.S[l][k][c];
            const double bound = kU16 * std::abs(want) + row.A[l][k][c] + kU32;
            ASSERT_LE(std::abs(got - want), bound)
                << "layer " << l << " row " << y << " column " << k << " channel " << c << ": gpu " << got
                << " double " << want;
            worst = std::max(worst, std::abs(got - want) / bound);
            peak = std::max(peak, std::abs(want));
          }
        }
      }
    }
    EXPECT_GT(peak, 0.0);
    std::printf("[original table] %s: worst |gpu - double| / bound = %.3f (peak %.4g, R %.4g)\n",
                kind == mr::LightKind::omni ? "omni" : "spot", worst, peak, L.R);
  }
  EXPECT_NO_VALIDATION_MESSAGES();
}

// 2. The images.  Per pixel the original path reads, at each end e of each lit segment [a, b]
// (the shadow-map intervals, clipped to the spot's cone), the table's cumulative sum
// G_o(t) ≈ ∫_{t_a}^{t} g with g = f (omni) or f W (fixed spot: the three layers' combination
// equals the rectangle rule applied to f W pointwise).  With h = Δ/(N − 1) the node spacing:
//   - nodes: Σ_{j<k} g_j h − ∫_{t_a}^{t_k} g is a sum of per-interval errors, each ≤ h V_j(g)
//     (V_j the variation on interval j); over disjoint segments each interval counts once:
//     ≤ h V(g) over the lit part;
//   - the weight Δ/N instead of h: (1/(N − 1)) of the nodes' sum, ≤ ∫ |g| / (N − 1) + h V(g);
//   - between columns (linear interpolation of a cumulative sum at fraction s of a column
//     interval): |G − lerp| ≤ min(s, 1 − s) h max |g| over that interval, per end;
//   - between rows (Δθ = π/512): |G − lerp| ≤ 2 s(1 − s) |∂G/∂θ| Δθ ≤ |G_{y+1} − G_y|/2 for a
//     G linear on the row interval; taken as |G_{y+1} − G_y| (×2 for its curvature) per end;
//   - fp16: ≤ u16 (|a·v| |F1| + |a·ŵ| |F2| + cos θ_o |F0|)/(1 − cos θ_o) per end for the fixed
//     spot (u16 |F0| else), the F the four texels the end reads.
// So |L_o − L_mesh| ≤ B = h V(g) + ∫|g|/(N − 1) + Σ_ends [h max|g| + |ΔG_θ| + fp16], with L_mesh
// the exact in-scatter over the GPU's lit set.  Then ‖L_o − ref‖ ≤ ‖B‖ + ‖L_mesh − ref‖ and
// ‖L_mesh − ref‖ ≤ 2 ‖L_p − ref‖ (L_p polygonal's image: its own table error is part of its
// total, measured below 1e-3): rel RMSE_o ≤ (‖B‖ + 2 ‖L_p − ref‖)/‖ref‖.  V, max |g| and ∫|g|
// are sampled in double at 8 points per table interval along the pixel's lit segments.
// Near the light the variation term is worst case and vacuous: a ray passing at h ≪ Δ/(N − 1)
// has V ≈ 2 g_max ∝ 1/h², so h V / ∫g ≈ 2Δ/((N − 1) π h) ≫ 1 (the all-pixel bound lands at
// 4–11, the measured error at 0.008–0.05).  So the bound is also checked on the pixels whose ray
// stays ≥ 2 node spacings from the light (where the rule resolves the peak; > 50 % of them),
// where it is 0.4–0.6 against 0.008–0.054 measured.
namespace {

struct Bound {
  double sq = 0.0;  // Σ B² over pixels and channels
};

// G of the row table in double at normalised distance x ∈ [0, 1] (the column lerp), combined
// with the pixel's spot frame for the fixed falloff.
Rgb row_value(const Row& row, double x, bool fixed, double av, double aw, double co) {
  const double u = std::clamp(x, 0.0, 1.0) * (kN - 1);
  const int k = std::min(int(u), kN - 2);
  const double s = u - k;
  Rgb g[kLayers];
  for (int l = 0; l < kLayers; ++l) {
    for (int c = 0; c < 3; ++c) g[l][c] = (1.0 - s) * row.S[l][k][c] + s * row.S[l][k + 1][c];
  }
  if (!fixed) return g[0];
  Rgb out;
  for (int c = 0; c < 3; ++c) out[c] = (av * g[1][c] + aw * g[2][c] - co * g[0][c]) / (1.0 - co);
  return out;
}

// Σ B² over the pixels, and over the pixels whose ray stays ≥ 2 node spacings from the light
// (`resolved`: where the rectangle rule resolves the 1/r² peak); mask[p] marks those.
struct Bounds {
  double all = 0.0, resolved = 0.0;
  std::vector<bool> mask;
};

// One pixel ray's geometry against the light and the table: (t0, h) from the light, its span,
// the node spacing, the spot frame (ŵ from the light to the closest point), the rows about θ.
struct PixelRay {
  double t0 = 0.0, h = 0.0, ta = 0.0, delta = 0.0, step = 0.0, av = 0.0, aw = 0.0;
  int y0 = 0;
  bool fixed = false;
  double co = 0.0;
};

// |g| = |f W| at t (W = 1 without the fixed falloff).
Rgb abs_g(const TableLight& L, const PixelRay& p, double t) {
  const Sample s = integrand(L, p.t0, p.h, t);
  const double W = p.fixed ? std::abs(((p.av * s.dl + p.aw * p.h) / s.r - p.co) / (1.0 - p.co)) : 1.0;
  return s.f * W;
}

// The end terms at t: between columns min(s, 1 − s) h max |g| over the column interval (9
// points), and fp16's u16 of the four texels' combination.
Rgb end_bound(const TableLight& L, const PixelRay& p, const std::vector<Row>& rows, double t) {
  const double k = std::min(std::floor((t - p.ta) / p.step), double(kN - 2));
  Rgb gm(0.0), q(0.0);
  for (int i = 0; i <= 8; ++i) {
    const Rgb g = abs_g(L, p, p.ta + (k + i / 8.0) * p.step);
    for (int c = 0; c < 3; ++c) gm[c] = std::max(gm[c], g[c]);
  }
  const double frac = (t - p.ta) / p.step - k, lerp = std::min(frac, 1.0 - frac);
  const double u = std::clamp((t - p.ta) / p.delta, 0.0, 1.0) * (kN - 1);
  const int kk = std::min(int(u), kN - 2);
  for (int yy : {p.y0, p.y0 + 1}) {
    for (int j : {kk, kk + 1}) {
      for (int c = 0; c < 3; ++c) {
        const Row& rw = rows[std::size_t(yy)];
        const double v0 = std::abs(rw.S[0][j][c]), v1 = std::abs(rw.S[1][j][c]), v2 = std::abs(rw.S[2][j][c]);
        q[c] = std::max(q[c], p.fixed ? (std::abs(p.av) * v1 + std::abs(p.aw) * v2 + p.co * v0) / (1.0 - p.co) : v0);
      }
    }
  }
  Rgb b;
  for (int c = 0; c < 3; ++c) b[c] = lerp * p.step * gm[c] + kU16 * q[c];
  return b;
}

// B of one lit segment [a, e] within the span: nodes and weight from V(g) and ∫|g| (8 points per
// node interval), between rows from the segment's value D = G(x_e) − G(x_a) in the two rows
// (both ends share the pixel's row weights, so their interpolation errors are those of D), and
// the end terms.
Rgb segment_bound(const TableLight& L, const PixelRay& p, const std::vector<Row>& rows, double a, double e) {
  const int n = std::max(2, int(std::ceil(8.0 * (e - a) / p.step)) + 1);
  Rgb prev(0.0), var(0.0), integral(0.0), b(0.0);
  for (int i = 0; i < n; ++i) {
    const double t = a + (e - a) * i / (n - 1);
    const Sample s = integrand(L, p.t0, p.h, t);
    const double W = p.fixed ? ((p.av * s.dl + p.aw * p.h) / s.r - p.co) / (1.0 - p.co) : 1.0;
    for (int c = 0; c < 3; ++c) {
      const double g = s.f[c] * W;
      if (i > 0) var[c] += std::abs(g - prev[c]);
      integral[c] += std::abs(g) * (e - a) / (n - 1);
      prev[c] = g;
    }
  }
  const double xa = (a - p.ta) / p.delta, xe = (e - p.ta) / p.delta;
  auto D = [&](int y) {
    const Rgb ge = row_value(rows[std::size_t(y)], xe, p.fixed, p.av, p.aw, p.co);
    const Rgb ga = row_value(rows[std::size_t(y)], xa, p.fixed, p.av, p.aw, p.co);
    return ge - ga;
  };
  const Rgb d0 = D(p.y0), d1 = D(p.y0 + 1), ea = end_bound(L, p, rows, a), ee = end_bound(L, p, rows, e);
  for (int c = 0; c < 3; ++c) {
    b[c] = 2.0 * p.step * var[c] + integral[c] / (kN - 1) + std::abs(d1[c] - d0[c]) + ea[c] + ee[c];
  }
  return b;
}

Bounds pixel_bounds(const mr::FrameResult& fr, const TableLight& L, const std::vector<Row>& rows) {
  const mr::LightSetup& light = fr.light;
  const bool spot = light.kind == mr::LightKind::spot;
  const glm::dvec3 axis = glm::normalize(light.direction);
  std::vector<mr::LitFace> faces;
  for (const mr::ShadowFace& f : fr.shadows.faces) faces.emplace_back(f, fr.shadows.reversed_z, fr.shadows.bias);
  const mr::ReferenceView& view = fr.view;
  const glm::dmat4 inv = glm::inverse(glm::dmat4(view.view_proj));
  const glm::dvec3 eye = glm::dvec3(glm::vec3(view.eye));
  Bounds out;
  out.mask.assign(std::size_t(view.width) * view.height, false);
  for (int py = 0; py < view.height; ++py) {
    for (int px = 0; px < view.width; ++px) {
      glm::dvec3 v;
      double len;
      mr::pixel_ray(view, inv, px, py, v, len);
      PixelRay p;
      p.fixed = spot && light.falloff == media::SpotFalloff::fixed;
      p.co = light.cos_outer;
      p.t0 = glm::dot(L.P, v);
      const double h_raw = glm::length(glm::cross(L.P, v));
      p.h = std::max(h_raw, 1e-6 * L.D);
      span(p.t0, p.h, L.R, p.ta, p.delta);
      if (!(p.delta > 0.0)) continue;
      p.step = p.delta / (kN - 1);
      const bool resolved = h_raw >= 2.0 * p.step;
      out.mask[std::size_t(py) * view.width + px] = resolved;
      p.av = glm::dot(axis, v);
      p.aw = h_raw > 0.0 ? glm::dot(axis, p.t0 * v - L.P) / h_raw : 0.0;
      p.y0 = std::clamp(int(std::floor(std::atan2(h_raw, p.t0) / M_PI * kRows - 0.5)), 0, kRows - 2);
      Rgb b(0.0);
      for (auto [a, e] : mr::lit_intervals(faces, eye, v, 0.0, len)) {
        if (spot && !media::kernels::clip_segment_to_cone_cs(eye, v, a, e, glm::dvec3(light.position), axis, p.co,
                                                             std::sqrt(1.0 - p.co * p.co), a, e)) {
          continue;
        }
        a = std::max(a, p.ta);
        e = std::min(e, p.ta + p.delta);
        if (e > a) b += segment_bound(L, p, rows, a, e);
      }
      for (int c = 0; c < 3; ++c) {
        out.all += b[c] * b[c];
        if (resolved) out.resolved += b[c] * b[c];
      }
    }
  }
  return out;
}

double norm_sq(const mr::ImageRgb& a, const mr::ImageRgb* b, const std::vector<bool>* mask = nullptr) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    if (mask && !(*mask)[i / 3]) continue;
    const double d = double(a.rgb[i]) - (b ? double(b->rgb[i]) : 0.0);
    s += d * d;
  }
  return s;
}

}  // namespace

TEST(OriginalTable, ErrorAbovePolygonalAndWithinTheRectangleRuleBound) {
  POLYVOL_REQUIRE_DEVICE();
  const media::Medium& m = fx::test_lut().medium();
  for (mr::LightKind kind : {mr::LightKind::spot, mr::LightKind::omni}) {
    const char* name = kind == mr::LightKind::spot ? "spot" : "omni";
    auto p = fx::renderer().render(dusty_room(), small(kind, false));
    ASSERT_TRUE(p.ok()) << p.error().message;
    EXPECT_TRUE(p.value().original_table.empty());
    const mr::FrameResult& fo = original_frame(kind);
    const mr::ImageRgb ref = mr::render_reference(m, fo.light, fo.shadows, fo.view);
    const mr::ImageError eo = mr::compare_images(fo.inscatter, ref), ep = mr::compare_images(p.value().inscatter, ref);
    const TableLight L = table_light(fo);
    std::vector<Row> rows;
    rows.reserve(kRows);
    for (int y = 0; y < kRows; ++y) rows.push_back(table_row(L, y, false));
    const Bounds b = pixel_bounds(fo, L, rows);
    const mr::ImageRgb& pi = p.value().inscatter;
    const double bound = (std::sqrt(b.all) + 2.0 * std::sqrt(norm_sq(pi, &ref))) / std::sqrt(norm_sq(ref, nullptr));
    const std::vector<bool>* k = &b.mask;
    const double ref_k = std::sqrt(norm_sq(ref, nullptr, k));
    const double rel_k = std::sqrt(norm_sq(fo.inscatter, &ref, k)) / ref_k;
    const double bound_k = (std::sqrt(b.resolved) + 2.0 * std::sqrt(norm_sq(pi, &ref, k))) / ref_k;
    const double share = double(std::count(k->begin(), k->end(), true)) / double(k->size());
    std::printf("[original path] dusty-room %s 96x54: rel RMSE original %.4g, polygonal %.4g, bound %.4g; "
                "resolved pixels (%.0f %%): original %.4g, bound %.4g\n",
                name, eo.relative_rmse, ep.relative_rmse, bound, 100.0 * share, rel_k, bound_k);
    EXPECT_GT(eo.relative_rmse, ep.relative_rmse) << name;
    EXPECT_LE(eo.relative_rmse, bound) << name;
    EXPECT_GT(share, 0.5) << name;
    EXPECT_LE(rel_k, bound_k) << name;
  }
  EXPECT_NO_VALIDATION_MESSAGES();
}

// 3. What the table cannot carry is refused by name (no frame recorded half-way); directional
// lights keep their closed form: the same image bit for bit.
TEST(OriginalTable, RefusesWhatItCannotCarryAndLeavesDirectionalUnchanged) {
  POLYVOL_REQUIRE_DEVICE();
  for (media::SpotFalloff falloff : {media::SpotFalloff::custom, media::SpotFalloff::smooth}) {
    mr::LightSetup l = dusty_room().spot;
    l.falloff = falloff;
    if (falloff == media::SpotFalloff::smooth) l.cos_inner = 0.5 * (1.0 + l.cos_outer);
    auto r = fx::renderer().render(dusty_room(), l, small(mr::LightKind::spot, true));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, media::ErrorCode::unsupported);
    EXPECT_NE(r.error().message.find("volume.inscatter_table"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(media::to_string(falloff)), std::string::npos) << r.error().message;
  }
  auto o = fx::renderer().render(dusty_room(), small(mr::LightKind::directional, true));
  auto p = fx::renderer().render(dusty_room(), small(mr::LightKind::directional, false));
  ASSERT_TRUE(o.ok() && p.ok());
  EXPECT_EQ(o.value().inscatter.rgb, p.value().inscatter.rgb);
  EXPECT_TRUE(o.value().original_table.empty());
  EXPECT_NO_VALIDATION_MESSAGES();
}
