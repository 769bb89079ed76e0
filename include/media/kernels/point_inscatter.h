// SPDX-License-Identifier: Apache-2.0
// Point-light in-scatter from the medium-only tail table: the per-segment combination shared by
// the C++ inscatter_point (media/tables/medium_lut.h) and shaders (docs/design.md §4.3; the table and its
// maps are in kernels/point_light.h).
//
// For the ray x(t) = o + t v and a light at P (closest approach t0, distance h from the line,
// clamped by kernels::light_distance_clamp), the in-scatter of channel c over [t_a, t_b] is
//   L_c = (I_c/h) [S_a − S_b],   S_e = E_e F(u, y_e) Σ_i σ_s,i,c R_i(x_e, z_e),
//   E_e = e^{−σ_t,c (t_e + r_e)},  u = σ_t,c h,  x_e = x(y_e),  z_e = z(u, y_e).
// E carries the exponents combined analytically (e^{−σ_t t0} e^{−u y} = e^{−σ_t (t + r)}): no
// overflow for t0 < 0, no difference of two large G values.  The caller does the table lookups
// (CPU: MediumLut::lookup; GPU: a sampler2DArray, hardware or manual bilinear) and passes the
// σ_s-weighted sum Σ_i σ_s,i,c R_i to point_endpoint_term.
//
// Conditioning: the difference S_a − S_b amplifies the table's relative error by
// κ = S_a/(S_a − S_b).  Where κ > MEDIA_POINT_KAPPA_LIMIT (2) — a short segment carrying a small part
// of the tail, then optically thin across (S_b ≥ S_a/2), so its integrand is smooth — the segment
// is integrated directly by point_direct_segment: composite Gauss–Legendre (panels × 8 points) in
// ξ of Σ_i σ_s,i,c p_i(−sin ξ) e^{−u (y(ξ) − y_a)}, times E_a.
//
// The segment driver point_segment_channel (below) is the whole per-channel computation, shared by
// inscatter_point and the shaders; the table lookups come in through a hook, as
// kernels/light_table_lookup.h reads its data:
//   - C++: a callable weighted(int channel, Real x, Real z) → Σ_i σ_s,i,c R_i(x, z) (layer 0);
//   - GLSL: the including shader defines
//       float media_point_lut_weighted(int channel, float x, float z);
//     (media/glsl/medium_table.glsl does, for a bound table).
// The direct path needs Σ_i σ_s,i,c p_i(μ), which depends on the medium:
//   - C++: point_direct_segment takes it as a callable sigma_s_phase(int channel, Real mu);
//   - GLSL: the including shader defines
//       float media_point_sigma_s_phase(int channel, float mu);   // channel 0, 1, 2 = r, g, b
//     anywhere in the shader (this file declares its prototype); the medium is a shader-side
//     constant (a uniform block or specialisation constants).  A shader that never calls
//     point_direct_segment need not define it (glslang drops unreachable functions).
// Only the signature line differs between the two; the body below is one source.
//
// Float precision (GLSL): e^{−σ_t (t + r)} carries the absolute rounding of its argument,
// ≈ ε σ_t (t + r) relative, plus the exp's own 3 + 2|x| ulp (Vulkan's bound); everything else is
// a few ulp times κ ≤ 2 (tests/gpu_point_test.cpp measures it).
#ifndef MEDIA_KERNELS_POINT_INSCATTER_H
#define MEDIA_KERNELS_POINT_INSCATTER_H

#include "prelude.h"
#include "point_light.h"
#include "transmittance.h"

MEDIA_BEGIN_KERNELS

// Per-ray geometry of the segment [t_a, t_b] (t_b = ∞ when b_inf; then y_b, path_b, dy are 0 and
// unused).  h is clamped by light_distance_clamp (kernels/point_light.h); r_e = √(h² + δ_e²) by
// media_hypot (no overflow of the squares); y_e = (δ_e + r_e)/h (kernels::point_y),
// path_e = t_e + r_e (the light's path length to the eye via x(t_e)), and dy = y_b − y_a formed
// without cancellation: since r_b − r_a = (δ_b − δ_a)(δ_a + δ_b)/(r_a + r_b),
//   y_b − y_a = (t_b − t_a)(1 + (δ_a + δ_b)/(r_a + r_b))/h = (t_b − t_a)(y_a + y_b)/(r_a + r_b),
// a product of positive terms (the subtraction y_b − y_a loses everything for a short segment far
// from the light, exactly where the direct path below is used).
MEDIA_KERNEL void point_segment_geometry(MEDIA_VEC3 o, MEDIA_VEC3 v, MEDIA_VEC3 light, Real min_distance,
                                         Real t_a, Real t_b, bool b_inf, MEDIA_OUT(Real) h,
                                         MEDIA_OUT(Real) y_a, MEDIA_OUT(Real) y_b,
                                         MEDIA_OUT(Real) path_a, MEDIA_OUT(Real) path_b, MEDIA_OUT(Real) dy) {
  Real t0 = Real(0);
  point_light_geometry(o, v, light, t0, h);
  h = light_distance_clamp(h, media_length(light - o), min_distance);
  Real da = t_a - t0;
  Real ra = media_hypot(h, da);
  y_a = point_y(da, ra, h);
  path_a = t_a + ra;
  y_b = Real(0);
  path_b = Real(0);
  dy = Real(0);
  if (!b_inf) {
    Real db = t_b - t0;
    Real rb = media_hypot(h, db);
    y_b = point_y(db, rb, h);
    path_b = t_b + rb;
    dy = ((t_b - t_a) / (ra + rb)) * (y_a + y_b);  // the ratio is ≤ 1: no overflow before y_a + y_b
  }
}

// The segment's width ξ_b − ξ_a in ξ = 2 atan y − π/2, without cancellation:
// 2 atan(dy/(1 + y_a y_b)) (the atan subtraction formula), and for t_b = ∞ (ξ_b = π/2)
// π − 2 atan y_a = 2 atan(1/y_a).  The direct path needs the width to full RELATIVE precision,
// and Vulkan allows GLSL's atan 4096 ulp: below 1/8 the argument goes through the odd series
// z − z³/3 + … + z⁹/9 instead (truncation z¹¹/11 < 2.3e-11 relative).
MEDIA_KERNEL Real point_atan_small(Real z) {
  Real z2 = z * z;
  Real series = z * (Real(1) - z2 * (Real(1.0 / 3.0) - z2 * (Real(0.2) - z2 * (Real(1.0 / 7.0) - z2 * Real(1.0 / 9.0)))));
  return abs(z) < Real(0.125) ? series : atan(z);
}
MEDIA_KERNEL Real point_xi_width(Real y_a, Real y_b, Real dy, bool b_inf) {
  Real w_inf = y_a >= Real(1) ? Real(2) * point_atan_small(Real(1) / y_a) : Real(MEDIA_PI) - Real(2) * atan(y_a);
  return b_inf ? w_inf : Real(2) * point_atan_small(dy / (Real(1) + y_a * y_b));
}

// ξ = 2 atan y − π/2 ∈ [−π/2, π/2) for finite y ≥ 0.
MEDIA_KERNEL Real point_xi_from_y(Real y) { return Real(2) * atan(y) - Real(0.5 * MEDIA_PI); }

// One endpoint's term S = E F(u, y) Σ_i σ_s,i R_i, given E = e^{−σ_t path} and the weighted sum.
MEDIA_KERNEL Real point_endpoint_term(Real e, Real u, Real y, Real w, Real weighted_r) {
  return weighted_r * (e * point_lut_envelope(u, y, w));
}

// l = S_a − S_b when it is positive and κ = S_a/(S_a − S_b) ≤ kappa_limit; returns false (l = 0)
// when the direct path must be used instead.
MEDIA_KERNEL bool point_combine(Real s_a, Real s_b, Real kappa_limit, MEDIA_OUT(Real) l) {
  Real diff = s_a - s_b;
  bool ok = diff > Real(0) && !(s_a > kappa_limit * diff);
  l = ok ? diff : Real(0);
  return ok;
}

// y(ξ_a + φ) − y(ξ_a) with y = tan A, A = π/4 + ξ/2, as sin(φ/2)/(cos(A_a + φ/2) cos A_a): no
// cancellation, and φ ≥ 0 enters as the offset itself (not as a difference of two ξ).  Valid for
// ξ_a, ξ_a + φ ∈ [−π/2, π/2) (the cosines stay positive; guarded against 0).
MEDIA_KERNEL Real point_y_offset(Real xi_a, Real phi) {
  Real a0 = Real(0.25 * MEDIA_PI) + Real(0.5) * xi_a;
  Real c = max(cos(a0 + Real(0.5) * phi) * cos(a0), Real(1e-30));
  return sin(Real(0.5) * phi) / c;
}

// The 8-point Gauss–Legendre rule on a panel of half-width hw: node k at hw·x_k from the
// panel's centre (nodes ascending) and its weight hw·w_k, k ∈ [0, 8).
MEDIA_KERNEL void gauss_legendre8(Real hw, int k, MEDIA_OUT(Real) node, MEDIA_OUT(Real) weight) {
  int j = k < 4 ? 3 - k : k - 4;
  Real x = Real(0.18343464249564980494), w = Real(0.36268378337836198297);
  if (j == 1) {
    x = Real(0.52553240991632898582);
    w = Real(0.31370664587788728734);
  }
  if (j == 2) {
    x = Real(0.79666647741362673959);
    w = Real(0.22238103445337447054);
  }
  if (j == 3) {
    x = Real(0.96028985649753623168);
    w = Real(0.10122853629037625915);
  }
  node = k < 4 ? -hw * x : hw * x;
  weight = hw * w;
}

// E_a ∫_0^{Δξ} Σ_i σ_s,i,c p_i(−sin(ξ_a + φ)) e^{−u (y(ξ_a + φ) − y(ξ_a))} dφ by composite 8-point
// Gauss–Legendre over `panels` panels (polyvol uses 8), for ξ_a ∈ [−π/2, π/2) and the width
// Δξ = point_xi_width(…) ≥ 0.  The integration runs over the offset φ from ξ_a, so a short
// segment keeps full relative precision in fp32 (ξ_b − ξ_a would cancel).  Used where κ > limit:
// a short segment, optically thin across; or a long one whose two tails are nearly equal because
// a strongly backward lobe's mass lies beyond both ends.  The panels are equal, except where the
// segment runs close to a pole of ξ, where a near-delta lobe (|g| → 1: width ~ (1 − |g|) in ξ)
// sits in a sliver at that end: a segment reaching within 1/8 of its own distance of ξ = π/2
// (μ = −1, the backward pole) or starting that close to ξ = −π/2 (μ = +1) gets panels uniform in
// the logarithm of the distance to the pole instead, down to 1e-10 of it (below, a lobe of peak
// p ≤ 2/(4π (1 − |g|)²) holds ≤ 1e-10·π·p: < 1e-5 of its mass for |g| ≤ 0.9999); a segment near
// both poles is split at ξ = 0 into two such pieces.
#ifdef __cplusplus
#define MEDIA_POINT_SIGMA_S_PHASE(c, mu) sigma_s_phase(c, mu)
template <typename Real, typename SigmaSPhase>
inline Real point_direct_segment(SigmaSPhase&& sigma_s_phase, int channel, Real u, Real xi_a, Real width, Real e_a,
                                 int panels)
#else
#define MEDIA_POINT_SIGMA_S_PHASE(c, mu) media_point_sigma_s_phase(c, mu)
float media_point_sigma_s_phase(int channel, float mu);
float point_direct_segment(int channel, float u, float xi_a, float width, float e_a, int panels)
#endif
{
  // Distances of the ends from the poles: α = ξ + π/2 (forward), θ = π/2 − ξ (backward).
  Real alpha_a = xi_a + Real(0.5 * MEDIA_PI), theta_a = Real(0.5 * MEDIA_PI) - xi_a;
  // Graded only where the pole distance is resolved (≥ 1e-6: ξ carries ~1e-16 absolute in double;
  // closer, the segment lies inside any lobe's core, where equal panels do).
  bool grade_a = alpha_a < Real(0.125) * (alpha_a + width) && alpha_a + width > Real(1e-6);
  bool grade_b = theta_a - width < Real(0.125) * theta_a && theta_a > Real(1e-6);
  Real split = grade_b ? (grade_a ? -xi_a : Real(0)) : width;  // piece 0: [0, split], piece 1: [split, width]
  Real total = Real(0);
  for (int piece = 0; piece < 2; ++piece) {
    Real lo = piece == 0 ? Real(0) : split, hi = piece == 0 ? split : width;
    if (!(hi > lo)) continue;
    int mode = piece == 0 ? (grade_a ? 2 : 0) : 1;  // 0 equal panels, 1 graded to the end, 2 to the start
    Real d0 = Real(1), lr = Real(0);                // graded: distance d = d0 e^{s lr}, s ∈ [0, 1]
    if (mode == 1) {
      d0 = theta_a - lo;
      lr = log(max(theta_a - hi, Real(1e-10) * d0) / d0);
    }
    if (mode == 2) {
      d0 = max(alpha_a + lo, Real(1e-10) * (alpha_a + hi));
      lr = log((alpha_a + hi) / d0);
    }
    Real panel = (mode == 0 ? hi - lo : Real(1)) / Real(panels);
    Real half_width = Real(0.5) * panel;
    for (int j = 0; j < panels; ++j) {
      Real mid = (Real(j) + Real(0.5)) * panel;
      for (int k = 0; k < 8; ++k) {
        Real node, weight;
        gauss_legendre8(half_width, k, node, weight);
        Real s = mid + node;
        Real phi = lo + s;
        if (mode != 0) {
          Real d = d0 * exp(s * lr);
          phi = mode == 1 ? theta_a - d : d - alpha_a;
          weight *= d * abs(lr);
        }
        Real f = MEDIA_POINT_SIGMA_S_PHASE(channel, -sin(xi_a + phi)) * exp(-u * point_y_offset(xi_a, phi));
        total += weight * f;
      }
    }
  }
  return e_a * total;
}
#undef MEDIA_POINT_SIGMA_S_PHASE

// κ above which a segment is integrated directly (MediumLut::conditioning_limit), and the direct
// path's panel count: the one definition for C++ and the shaders.
#define MEDIA_POINT_KAPPA_LIMIT 2.0
#define MEDIA_POINT_DIRECT_PANELS 8

// The segment driver: the in-scatter of channel c over [t_a, t_b] divided by I_c/h, i.e.
// S_a − S_b from two lookups, or the direct path where κ > MEDIA_POINT_KAPPA_LIMIT; 0 where the
// transmittance to the start underflows (the integrand is ≤ E_a).  Inputs are the geometry of
// point_segment_geometry (h, y_e, path_e, dy; b_inf for t_b = ∞), x_e = point_lut_x_from_y(y_e)
// (x_b = 1 when b_inf), the channel's σ_t and the table's w_z (point_lut_depth_width).  A channel
// without extinction has E = 1 (also where a path overflowed to ∞).
#ifdef __cplusplus
#define MEDIA_POINT_LUT_WEIGHTED(c, x, z) weighted(c, x, z)
#define MEDIA_POINT_DIRECT_HOOK sigma_s_phase,
template <typename Real, typename Weighted, typename SigmaSPhase>
inline Real point_segment_channel(Weighted&& weighted, SigmaSPhase&& sigma_s_phase, int channel, Real sigma_t, Real h,
                                  Real y_a, Real y_b, Real x_a, Real x_b, Real path_a, Real path_b, Real dy,
                                  bool b_inf, Real wz)
#else
#define MEDIA_POINT_LUT_WEIGHTED(c, x, z) media_point_lut_weighted(c, x, z)
#define MEDIA_POINT_DIRECT_HOOK
float media_point_lut_weighted(int channel, float x, float z);
float point_segment_channel(int channel, float sigma_t, float h, float y_a, float y_b, float x_a, float x_b,
                            float path_a, float path_b, float dy, bool b_inf, float wz)
#endif
{
  Real u = sigma_t * h;
  Real e_a = sigma_t > Real(0) ? transmittance(sigma_t, path_a) : Real(1);
  if (e_a == Real(0)) return Real(0);
  Real e_b = b_inf ? Real(0) : (sigma_t > Real(0) ? transmittance(sigma_t, path_b) : Real(1));
  Real first = point_endpoint_term(e_a, u, y_a, wz, MEDIA_POINT_LUT_WEIGHTED(channel, x_a, point_lut_z_from_uy(u, y_a, wz)));
  Real second = Real(0);
  if (e_b > Real(0)) {
    second = point_endpoint_term(e_b, u, y_b, wz, MEDIA_POINT_LUT_WEIGHTED(channel, x_b, point_lut_z_from_uy(u, y_b, wz)));
  }
  Real l = Real(0);
  if (!point_combine(first, second, Real(MEDIA_POINT_KAPPA_LIMIT), l)) {
    l = point_direct_segment(MEDIA_POINT_DIRECT_HOOK channel, u, point_xi_from_y(y_a),
                             point_xi_width(y_a, y_b, dy, b_inf), e_a, MEDIA_POINT_DIRECT_PANELS);
  }
  return l;
}
#undef MEDIA_POINT_LUT_WEIGHTED
#undef MEDIA_POINT_DIRECT_HOOK

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_POINT_INSCATTER_H
