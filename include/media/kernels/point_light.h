// SPDX-License-Identifier: Apache-2.0
// Point-light single scattering: geometry and the medium-only table parameterisation
// (docs/design.md §4.3).
//
// Eye ray x(t) = o + t v (|v| = 1), point light of intensity I at P.  With t0 = (P − o)·v the
// closest approach, h = |(P − o) × v| the light's distance from the line, δ = t − t0 and
// r = √(h² + δ²), the single-scattering radiance over t ∈ [t_a, t_b] is
//   L_c = I Σ_i σ_s,i,c ∫ p_i(μ) e^{−σ_t,c (t + r)} / r² dt,   μ = −δ/r.
// The substitution δ = h tan ξ gives dt/r² = dξ/h and μ = −sin ξ; with
//   y = tan ξ + sec ξ = (δ + r)/h ∈ (0, ∞)  (ξ = 2 atan y − π/2),   u = σ_t h,
// the path length is t + r = t0 + h y, so e^{−σ_t (t + r)} = e^{−σ_t t0} e^{−u y}.
// The medium-only "tail"
//   T_i(u, y) = e^{u y} ∫_{ξ(y)}^{π/2} p_i(−sin ξ') e^{−u y(ξ')} dξ'
//            = ∫_0^∞ p_i(μ(y + q)) e^{−u q} 2 dq / (1 + (y + q)²),   μ(Y) = (1 − Y²)/(1 + Y²),
// gives two lookups per channel with the exponents combined analytically (no overflow of
// e^{−σ_t t0} for t0 < 0, no difference of two large G values):
//   L_c = (I/h) Σ_i σ_s,i,c [E_a T_i(u, y_a) − E_b T_i(u, y_b)],   E = e^{−σ_t,c (t + r)}.
// Spotlights (fixed falloff) use the same tails weighted by sin ξ' and cos ξ'.
//
// Table parameterisation (both axes on [0, 1], both ends included as texel centres):
//   q = y/(1 + y) ∈ [0, 1],
//   x = [ln(1 + q/w) − ln(1 + (1 − q)/w_b) + ln(1 + 1/w_b)] / [ln(1 + 1/w) + ln(1 + 1/w_b)]
//                                         (ξ = −π/2 ↔ x = 0, ξ → π/2 ↔ x → 1; logarithmic at
//                                          both ends so the forward phase peak at q → 0 and the
//                                          backward one at q → 1, of half-widths w and w_b
//                                          ((1 − |g|)/(2√|g|) for HG lobes), each get a fixed
//                                          number of texels however narrow, while the middle
//                                          stays near-uniform in q)
//   k = u (w_z + y),  √k = t²/(1 + t),  z = t/(1 + t)
//                                        (the optical scale relative to the integrand's local
//                                          feature size w_z + y, w_z = w + (1 − w_b)/√w_b
//                                          (point_lut_depth_width; = the forward peak width w
//                                          without a backward lobe, larger with one, whose mass
//                                          lies ~1/w_b further along the ray); k ≈ z⁴ near 0
//                                          turns T's non-analytic u·log u onset at u → 0 (caused
//                                          by the 1/Y² far tail, strong for a backward lobe) into
//                                          z⁴ log z, smooth enough for cubic filtering, and
//                                          1 − z ≈ k^{-1/2} keeps texels for the 1/k approach to
//                                          the u → ∞ limit)
// and the table stores R = T / F with the envelope F(u, y) = 2 / ((1 + y)(1 + k)), which
// carries T's asymptotics (T → O(1/(1 + y)) as u → 0, T → f(y)/u as u → ∞ with
// f(Y) = 2p(μ(Y)) w(Y)/(1 + Y²)).  R is smooth and O(p) on the closed square, so cubic
// (Catmull–Rom, lut_cubic_weights) and bilinear interpolation have a near-uniform relative error
// (measured by media/tables/error_model.h).
// Limits on the edges, tail weight w(ξ) ∈ {1, sin ξ, cos ξ}:
//   z = 1: R = p(μ(y)) w(y) (1 + y)(w_z + y)/(1 + y²)   (Watson's lemma, leading term)
//   x = 1: R = p(−1) w(π/2) (1 + k) ψ(k),  ψ(k) = ∫_0^∞ e^{−kq}/(1 + q)² dq.
#ifndef MEDIA_KERNELS_POINT_LIGHT_H
#define MEDIA_KERNELS_POINT_LIGHT_H

#include "prelude.h"

MEDIA_BEGIN_KERNELS

// t0 and h of a light P for the ray (o, v).  h from the cross product (no cancellation for rays
// passing close to the light, unlike √(|P − o|² − t0²)), as a scaled norm (no overflow of the
// squares for a light or an origin ≥ 1.3e154 away in double, ≥ 1.8e19 in float).
MEDIA_KERNEL void point_light_geometry(MEDIA_VEC3 o, MEDIA_VEC3 v, MEDIA_VEC3 light,
                                       MEDIA_OUT(Real) t0, MEDIA_OUT(Real) h) {
  MEDIA_VEC3 d = light - o;
  t0 = dot(d, v);
  h = media_length(cross(d, v));
}

// The clamp of the ray–light distance h, the one rule of every point and spot path (C++, GLSL):
//   h_eff = max(h, min_distance, κ |P − o|),   κ = MEDIA_RELATIVE_MIN_DISTANCE = 1e-6.
// The in-scatter of a ray passing a point light at distance h grows like π/h, and diverges for a
// ray through it; some clamp is needed.  A fixed length is wrong in some unit (1e-3 is a metre in
// a scene modelled in kilometres, where rays 3 cm from the light came out 33x too dark); the
// relative term is unit-free — rays within 1 µrad of the light as seen from the ray's origin, far
// inside any pixel (a 4K frame at 60° has 2.7e-4 rad pixels, so the clamp changes a pixel's
// average by < 1 %) and just above what fp32 can resolve of h anyway (h from cross(P − o, v)
// carries ≈ 2e-7 |P − o| of rounding in float).  min_distance (≥ 0, default 0) is an absolute
// floor on top, for rays starting at the light (|P − o| = 0, where only it keeps h_eff > 0).
#define MEDIA_RELATIVE_MIN_DISTANCE 1e-6
MEDIA_KERNEL Real light_distance_clamp(Real h, Real light_distance, Real min_distance) {
  return max(h, max(min_distance, Real(MEDIA_RELATIVE_MIN_DISTANCE) * light_distance));
}

// y = (δ + r)/h, evaluated without cancellation for δ < 0 as h/(r − δ) (since (r + δ)(r − δ) = h²).
MEDIA_KERNEL Real point_y(Real delta, Real r, Real h) {
  return delta >= Real(0) ? (delta + r) / h : h / (r - delta);
}

// x from y (1 − q = 1/(1 + y) is formed directly, so y → ∞ keeps full precision).
MEDIA_KERNEL Real point_lut_x_from_y(Real y, Real w, Real wb) {
  Real q = y / (Real(1) + y);
  Real p = Real(1) / (Real(1) + y);
  Real lb = media_log1p(Real(1) / wb);
  return (media_log1p(q / w) - media_log1p(p / wb) + lb) / (media_log1p(Real(1) / w) + lb);
}
// The z axis's and the envelope's length scale w_z = w + (1 − w_b)/√w_b (pass it as their w).  A
// backward lobe of half-width w_b holds its mass at Y ≈ 1/w_b, a path 1/w_b beyond the
// endpoint, so T falls by that mass over u ~ w_b, far below the forward scale u ~ 1/(w + y):
// with k = u (w_z + y) the two scales sit near k ≈ √w_b and k ≈ 1/√w_b, symmetric about k = 1
// on the √k axis, instead of the backward one vanishing inside the first row.  Without a
// backward lobe (w_b = 1) w_z = w exactly.
MEDIA_KERNEL Real point_lut_depth_width(Real w, Real wb) { return w + (Real(1) - wb) / sqrt(wb); }
// z = t/(1 + t) with t the positive root of t² = s (1 + t), s = √(u (w + y)) (formed from
// √u √(w + y)): t = (s + √(s (s + 4)))/2, for s > 1 as s (1 + √(1 + 4/s))/2, and z for t > 1 as
// 1/(1 + 1/t), so that nothing overflows: z → 1 where u (w + y) exceeds the floating-point range
// (an optically thick ray; t/(1 + t) would be ∞/∞).  The inverse: t = z/(1 − z), s = t²/(1 + t),
// u = s²/(w + y); point_lut_k_from_z gives k = s² alone (the y = ∞ column's coordinate).
MEDIA_KERNEL Real point_lut_z_from_uy(Real u, Real y, Real w) {
  Real s = sqrt(u) * sqrt(w + y);
  Real t = s > Real(1) ? Real(0.5) * s * (Real(1) + sqrt(Real(1) + Real(4) / s))
                       : Real(0.5) * (s + sqrt(s * (s + Real(4))));
  return t > Real(1) ? Real(1) / (Real(1) + Real(1) / t) : t / (Real(1) + t);
}
MEDIA_KERNEL Real point_lut_k_from_z(Real z) {
  Real t = z / (Real(1) - z);
  Real s = t * t / (Real(1) + t);
  return s * s;
}
MEDIA_KERNEL Real point_lut_u_from_zy(Real z, Real y, Real w) { return point_lut_k_from_z(z) / (w + y); }
// The envelope F(u, y) = 2/((1 + y)(1 + u(w + y))).
MEDIA_KERNEL Real point_lut_envelope(Real u, Real y, Real w) {
  return Real(2) / ((Real(1) + y) * (Real(1) + u * (w + y)));
}

// Texture coordinate of a unit-range parameter x ∈ [0, 1] on an n-texel axis, so that x = 0 and
// x = 1 fall on the first and last texel centres (texel i's centre is at (i + 0.5)/n), and the
// inverse.  Used identically by the CPU sampler and the GPU.
MEDIA_KERNEL Real lut_uv_from_unit(Real x, Real n) { return (x * (n - Real(1)) + Real(0.5)) / n; }
MEDIA_KERNEL Real lut_unit_from_uv(Real uv, Real n) { return (uv * n - Real(0.5)) / (n - Real(1)); }

// Cubic (Catmull–Rom) filtering of an n-texel axis (n ≥ 4) at texel-space position f ∈ [0, n − 1]
// (texel centres at integers; f = x (n − 1) for a unit-range x): the value is
//   w0 v[first] + w1 v[first + 1] + w2 v[first + 2] + w3 v[first + 3],
// the Catmull–Rom cubic of the cell [i0, i0 + 1] (i0 = min(⌊f⌋, n − 2)), whose outer neighbour
// beyond an edge is the cubic extrapolation v[−1] = 4v[0] − 6v[1] + 4v[2] − v[3] (folded into the
// four real texels' weights), so that the edge cells keep third order too (a linearly
// extrapolated neighbour erred 30× more there, measured on the point table).  Third-order
// accurate for a smooth function; the weights sum to 1.
MEDIA_KERNEL void lut_cubic_weights(Real f, int n, MEDIA_OUT(int) first, MEDIA_OUT(Real) w0, MEDIA_OUT(Real) w1,
                                    MEDIA_OUT(Real) w2, MEDIA_OUT(Real) w3) {
  Real fc = min(max(f, Real(0)), Real(n - 1));
  int i0 = min(int(fc), n - 2);
  Real t = fc - Real(i0);
  Real a = ((Real(2) - t) * t - Real(1)) * t * Real(0.5);
  Real b = ((Real(3) * t - Real(5)) * t * t + Real(2)) * Real(0.5);
  Real c = ((Real(4) - Real(3) * t) * t + Real(1)) * t * Real(0.5);
  Real d = (t - Real(1)) * t * t * Real(0.5);
  first = i0 - 1;
  w0 = a;
  w1 = b;
  w2 = c;
  w3 = d;
  if (i0 == 0) {  // ghost v[−1] = 4v0 − 6v1 + 4v2 − v3
    first = 0;
    w0 = b + Real(4) * a;
    w1 = c - Real(6) * a;
    w2 = d + Real(4) * a;
    w3 = -a;
  } else if (i0 == n - 2) {  // ghost v[n] = 4v[n−1] − 6v[n−2] + 4v[n−3] − v[n−4]
    first = n - 4;
    w0 = -d;
    w1 = a + Real(4) * d;
    w2 = b - Real(6) * d;
    w3 = c + Real(4) * d;
  }
}

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_POINT_LIGHT_H
