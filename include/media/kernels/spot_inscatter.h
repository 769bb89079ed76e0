// SPDX-License-Identifier: Apache-2.0
// Spotlight in-scatter with an arbitrary falloff exponent (docs/design.md §4.4, "custom"): the
// integrand in the variable where it is analytic in a strip of fixed width, and the interval.
//
// On a ray x(t) = o + t v, a light at P passes at distance h from the ray at t = t0; with
// δ = t − t0 the light–point distance is r = √(h² + δ²).  Substitute
//     z = asinh(δ/h)      (the inverse Gudermannian of ξ = atan(δ/h): z = ln(tan ξ + sec ξ))
// so that δ = h sinh z, r = h cosh z, dt = h cosh z dz, t + r = t0 + h e^z and
//     sin ξ = tanh z,  cos ξ = sech z,  μ = −tanh z,
//     cos φ = (a·v) tanh z + (a·ŵ) sech z          (a the spot axis, ŵ the unit vector P → x(t0)).
// The in-scatter of a spotlight of intensity I over the clipped segment [t_a, t_b] becomes
//     L = I e^{−σ_t (t_a + r_a)} / h · ∫_{z_a}^{z_b} Σ_i σ_s,i p_i(−tanh z) · W(z) dz,
//     W(z) = f(cos φ)^N · e^{−u (e^z − e^{z_a})} · sech z,         u = σ_t h,
// f = (cos φ − cos θ_o)/(1 − cos θ_o).  Why z: in t the integrand has the 1/r² peak of width h;
// in ξ = atan(δ/h) the far part of a long ray (δ ≫ h) is squeezed into ξ → π/2, where the
// exponential then changes on a scale of ~2u in ξ (the cause of the old Boole rule's 3e-2 errors);
// in z every factor varies on an O(1) scale: the HG forward peak (1 − μ ≈ 2e^{2z}) is a logistic
// step of width ½, the extinction e^{−u e^z} decays smoothly, sech z ≈ 2e^{−|z|}.  Every singularity
// of the integrand lies on Im z = ±π/2 (the poles of tanh/sech and of the HG phase, at
// tanh z = −(1 + g²)/(2g)), so Gauss–Legendre converges geometrically, at a rate set by the
// interval length: the error is ≤ (64/15) M ρ^{−2n}/(ρ² − 1) for n nodes (Trefethen, ATAP Thm 19.3),
// ρ the largest Bernstein ellipse of the interval that avoids those poles and M the integrand's
// maximum on it.  A ray passing close to the light has a long z-interval (6.5 on the test set)
// whose tails carry the smooth sech z ≈ 2e^{−|z|} decay: the nodes are placed in
//     s = c asinh(z/c),  c = 3/2      (z = c sinh(s/c), dz/ds = cosh(s/c)),
// which is the identity near the light (|z| ≲ c, where the phase peak, the falloff lobe and the
// 1/r² maximum sit) and compresses the tails logarithmically, so the ellipse grows; c = 3/2 was
// chosen by measurement (c = 1 … 1.5 all meet 1e-6 at 17 nodes; c → ∞ is plain z).  Intervals
// are kept ≤ 8 long in s (more panels beyond), and cut where the extinction has fallen below
// e^{−27.6} ≈ 1e-12 of its start.
//
// Measured (tests/spot_test.cpp, N = 0…8 and non-integer N, rays passing 1e-3…1 L from the light):
// 17 nodes ≤ 3.3e-7 relative (plain z: 7.5e-6; ξ: 1.2e-4 with Gauss–Legendre, 2.9e-2 with Boole).
// Non-integer N has an (s − s_a)^N endpoint singularity at a cone edge and converges
// algebraically there; it is the worst case (N = 2.5).
//
// Use: spot_custom_interval() once per channel, then for each Gauss–Legendre node s_k (weights
// w_k, on [s_a, s_a + width]) accumulate w_k · Σσ_s,i p_i(μ_k) · spot_custom_weight(s_k, …) and multiply
// by I e^{−σ_t (t_a + r_a)}/h.  The caller supplies the phase sum (in C++ from the Medium, in GLSL
// from the generated medium functions), so this file needs no medium.
#ifndef MEDIA_KERNELS_SPOT_INSCATTER_H
#define MEDIA_KERNELS_SPOT_INSCATTER_H

#include "prelude.h"
#include "attenuation.h"
#include "cone.h"
#include "spot_falloff.h"

MEDIA_BEGIN_KERNELS

// asinh(x) for any finite x without overflow of x² (|x| up to 1e30 in float); odd and exact at 0.
MEDIA_KERNEL Real spot_asinh(Real x) {
  Real ax = abs(x);
  Real r = ax > Real(1e4) ? log(ax) + Real(0.69314718055994530942) + Real(0.25) / (ax * ax)
                          : media_log1p(ax + ax * ax / (Real(1) + sqrt(Real(1) + ax * ax)));
  return x < Real(0) ? -r : r;
}

#define MEDIA_SPOT_S_SCALE 1.5

// ŵ, the unit vector from the light P to the ray's closest point, as cross(v, cross(v, P − o))/h
// rather than (o + t0 v − P)/h: the latter, in fp32 for a ray passing close to a distant light
// (κ = |P − o|/h ≫ 1), carries an error of ~4εκ ALONG v (so a·ŵ mixes in a·v), while the cross
// products keep ŵ ⊥ v to rounding and leave only the rotation about v that the inputs' own
// rounding implies.  Any unit vector ⊥ v for a ray through the light.
MEDIA_KERNEL MEDIA_VEC3 spot_w_hat(MEDIA_VEC3 o, MEDIA_VEC3 v, MEDIA_VEC3 light) {
  MEDIA_VEC3 c = cross(v, light - o);
  MEDIA_VEC3 w = cross(c, v);  // (P − o) − ((P − o)·v) v = P − x(t0) for unit v
  Real wl = length(w);
  if (wl > Real(0)) return -w / wl;
  MEDIA_VEC3 e = abs(v.x) < Real(0.9) ? MEDIA_VEC3(Real(1), Real(0), Real(0)) : MEDIA_VEC3(Real(0), Real(1), Real(0));
  return normalize(cross(v, e));
}

// The s-interval of the clipped segment, δ_a = t_a − t0 and δ_b = t_b − t0 (δ_b may be +inf:
// pass b_infinite = true), Δt = t_b − t_a as the caller has it (exact for fp32 inputs), h > 0 the
// (clamped) ray–light distance, u = σ_t h ≥ 0.  The far end is cut where u (e^z − e^{z_a}) reaches
// 27.6 (the rest is < 1e-12 of the start's weight) and at z_a + 40 (sech z < 1e-17 relative: the
// whole tail of an optically empty infinite ray).  Returns s_a and the WIDTH s_b − s_a, formed
// without subtracting the rounded ends (in fp32 those carry ε|s| each, which on a short segment
// far from the ray's closest approach is most of the width):
//   z_b − z_a = asinh((δ_b r_a − δ_a r_b)/h²), δ_b r_a − δ_a r_b = h² Δt (δ_a + δ_b)/(δ_b r_a + δ_a r_b)
//   when δ_a, δ_b have the same sign (and directly otherwise: the terms then add);
//   asinh X − asinh Y = asinh(X√(1 + Y²) − Y√(1 + X²)), rationalised the same way, X − Y = Δz/c.
// e_za = e^{z_a}.  The return value is the number of Gauss–Legendre panels, each ≤ 8 long in s.
MEDIA_KERNEL Real spot_asinh_difference(Real x, Real y, Real x_minus_y) {
  Real px = sqrt(Real(1) + x * x), py = sqrt(Real(1) + y * y);
  Real q = x * py - y * px;
  if (x * y > Real(0)) q = x_minus_y * (x + y) / (x * py + y * px);
  return spot_asinh(q);
}

MEDIA_KERNEL int spot_custom_interval(Real delta_a, Real delta_b, Real dt, bool b_infinite, Real h, Real u,
                                      MEDIA_OUT(Real) s_a, MEDIA_OUT(Real) width, MEDIA_OUT(Real) e_za) {
  Real z_a = spot_asinh(delta_a / h);
  Real cap = Real(40);
  if (u > Real(0)) cap = min(cap, log(exp(min(z_a, Real(60))) + Real(27.6) / u) - z_a);
  Real dz = cap;
  if (!b_infinite) {
    // r_e/h (media_hypot: no overflow of h² for any finite h), so q is formed without h².
    Real ra = media_hypot(delta_a, h) / h, rb = media_hypot(delta_b, h) / h;
    Real q = (delta_b * ra - delta_a * rb) / h;
    if (delta_a * delta_b > Real(0)) q = dt * (delta_a + delta_b) / (h * (delta_b * ra + delta_a * rb));
    dz = min(spot_asinh(q), cap);
  }
  dz = max(dz, Real(0));
  e_za = exp(z_a);
  Real c = Real(MEDIA_SPOT_S_SCALE);
  s_a = c * spot_asinh(z_a / c);
  width = c * spot_asinh_difference((z_a + dz) / c, z_a / c, dz / c);
  return max(1, int(ceil(width / Real(8))));
}

// The integrand in s, W(z(s)) dz/ds, and the phase argument μ = −tanh z.  sech and tanh come
// from e^{−|z|}, which cannot overflow (cosh and tanh would, in float, beyond |z| ≈ 44).
// cos_full: where the falloff's ramp reaches 1 (kernels/spot_falloff.h spot_falloff_ramp: 1 for
// the fixed and custom falloffs, cos θ_i for the smooth one).
MEDIA_KERNEL Real spot_custom_weight_ramp(Real s, Real e_za, Real u, Real a_dot_v, Real a_dot_w, Real cos_outer,
                                          Real cos_full, Real n, MEDIA_OUT(Real) mu) {
  Real q = exp(s / Real(MEDIA_SPOT_S_SCALE));
  Real z = Real(0.5 * MEDIA_SPOT_S_SCALE) * (q - Real(1) / q);  // c sinh(s/c)
  Real dz_ds = Real(0.5) * (q + Real(1) / q);                    // cosh(s/c)
  Real e = exp(-abs(z));
  Real e2 = e * e;
  Real sech = Real(2) * e / (Real(1) + e2);
  Real th = (Real(1) - e2) / (Real(1) + e2);
  if (z < Real(0)) th = -th;
  mu = -th;
  Real cos_phi = a_dot_v * th + a_dot_w * sech;
  Real f = spot_falloff_ramp(cos_phi, cos_outer, cos_full, n);
  // u (e^z − e^{z_a}) ≥ 0 on the interval; z ≤ z_a + 40 keeps e^z finite in float for z_a ≤ 48.
  // (c sinh(s/c) near s = 0 loses only absolute accuracy ~1e-7, harmless for the integrand.)
  return f * exp(-u * (exp(z) - e_za)) * sech * dz_ds;
}

// The fixed and custom falloffs' weight: the ramp up to the axis.
MEDIA_KERNEL Real spot_custom_weight(Real s, Real e_za, Real u, Real a_dot_v, Real a_dot_w, Real cos_outer,
                                     Real n, MEDIA_OUT(Real) mu) {
  return spot_custom_weight_ramp(s, e_za, u, a_dot_v, a_dot_w, cos_outer, Real(1), n, mu);
}

// ---- The smooth (KHR_lights_punctual) falloff -------------------------------------------------
// f = clamp((cos φ − cos θ_o)/(cos θ_i − cos θ_o), 0, 1)² is 1 inside the inner cone and a
// polynomial in cos φ between the cones; along the ray it has a kink (a jump of df/dt) where the
// ray crosses the inner cone, which Gauss–Legendre across it would resolve only like n⁻².  The
// inner cone is convex like the outer (kernels/cone.h), so it cuts the segment [c0, c1] already
// clipped to the outer cone into at most three pieces
//   [c0, i0]   ramp: the custom rule with spot_custom_weight_ramp(…, cos θ_i, N = 2) — analytic
//              there (cos φ = (a·v) tanh z + (a·ŵ) sech z), so it converges geometrically;
//   [i0, i1]   full power: the point-light path (its table lookups at i0 and i1);
//   [i1, c1]   ramp again,
// each possibly empty.  spot_smooth_split returns i0 ≤ i1 in [c0, c1]: the full-power piece, or
// i0 = i1 = c1 (none: θ_i = 0, or the ray misses the inner cone).  θ_i = θ_o (cos_inner ≤
// cos_outer) gives [c0, c1] whole: the hard-edged cone, exactly the falloff-free path.
MEDIA_KERNEL void spot_smooth_split(MEDIA_VEC3 origin, MEDIA_VEC3 dir, Real c0, Real c1, MEDIA_VEC3 apex,
                                    MEDIA_VEC3 axis, Real cos_outer, Real cos_inner, Real sin_inner,
                                    MEDIA_OUT(Real) i0, MEDIA_OUT(Real) i1) {
  i0 = c0;
  i1 = c1;
  if (cos_inner <= cos_outer) return;
  bool hit = cos_inner < Real(1) && sin_inner > Real(0) &&
             clip_segment_to_cone_cs(origin, dir, c0, c1, apex, axis, cos_inner, sin_inner, i0, i1) && i1 > i0;
  if (!hit) {
    i0 = c1;
    i1 = c1;
  }
}

// ---- Attenuation models other than inverse-square (media/attenuation.h) -----------------------
// The custom rule integrates W(z) above, whose sech z is dt/r² in z (dt = h cosh z dz, r = h cosh z,
// over h).  A light of attenuation A(r) has the integrand σsp f A(r) e^{−σ_t(t + r)} dt instead, i.e.
// the inverse-square one times A(r) r²: the rule is unchanged but for that factor at its nodes
// (spot_custom_attenuation_factor; 1 for inverse-square).  The factor is analytic in z except where
// A has kinks — the inverse polynomial's clamp radius r_k, the polynomial's cut-off (which bounds
// the light's range) — and the light's range R cuts the segment (r ≤ R): spot_range_pieces clips
// δ = t − t0 to |δ| ≤ √(R² − h²) and splits it at |δ| = √(r_k² − h²), so that every piece the rule
// sees is analytic again (Gauss–Legendre across a kink would converge only like n⁻²).  The growth
// of A r² (r² for A = 1: the z-integrand grows like e^{|z|} instead of decaying like e^{−|z|}) costs
// geometric convergence nothing, but a long piece needs more nodes for the same error
// (tests/spot_test.cpp measures it).
MEDIA_KERNEL Real spot_custom_attenuation_factor(Real s, Real h, int kind, Real a, Real b, Real c, Real d) {
  if (kind == MEDIA_ATTENUATION_INVERSE_SQUARE) return Real(1);
  Real q = exp(s / Real(MEDIA_SPOT_S_SCALE));
  Real z = Real(0.5 * MEDIA_SPOT_S_SCALE) * (q - Real(1) / q);
  Real e = exp(-abs(z));
  Real r = h * Real(0.5) * (Real(1) / e + e);  // h cosh z
  if (kind == MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE) return attenuation_window(r, a);  // A r² = the window
  return attenuation(kind, r, a, b, c, d) * r * r;
}

// The pieces of the clipped segment δ ∈ [δ_a, δ_b] (δ_b may be +∞ in C++; pass b_infinite) within
// the range R (r ≤ R; R = +∞ or 0: no clip) split at the kink radius r_k (0: none): the count
// (0 … 3) and the cut points d0 ≤ … ≤ d3, piece i = [d_i, d_{i+1}].  h > 0 is the (clamped)
// ray–light distance.  A piece's end that is not a cut of the original segment is exact in
// δ (±√(r² − h²), formed as √((r − h)(r + h))).
MEDIA_KERNEL int spot_range_pieces(Real h, Real range, Real kink, Real da, Real db, bool b_infinite, MEDIA_OUT(Real) d0,
                                   MEDIA_OUT(Real) d1, MEDIA_OUT(Real) d2, MEDIA_OUT(Real) d3) {
  d0 = da;
  d1 = db;
  d2 = db;
  d3 = db;
  bool bounded = range > Real(0) && range < Real(3.0e38);
  Real lo = da, hi = db;
  bool hi_inf = b_infinite;
  if (bounded) {
    if (!(h < range)) return 0;
    Real X = sqrt((range - h) * (range + h));
    lo = max(lo, -X);
    hi = hi_inf ? X : min(hi, X);
    hi_inf = false;
  }
  if (!hi_inf && !(hi > lo)) return 0;
  d0 = lo;
  int n = 1;
  if (kink > h && (!bounded || kink < range)) {
    Real K = sqrt((kink - h) * (kink + h));
    if (-K > lo && (hi_inf || -K < hi)) {
      d1 = -K;
      n = 2;
    }
    if (K > lo && (hi_inf || K < hi)) {
      if (n == 2) d2 = K;
      else d1 = K;
      n = n + 1;
    }
  }
  if (n == 1) d1 = hi;
  if (n == 2) d2 = hi;
  if (n == 3) d3 = hi;
  return n;
}

// The fixed falloff (N = 1, linear in cos φ) from the three table tails at one segment end
// (docs/design.md §4.4): with S_w = Σ_i σ_s,i R_w,i the σ_s-weighted scaled tails of table layers
// w = 1, sin ξ, cos ξ at that end and A_w = Σ_i σ_s,i |R_w,i| their magnitudes, and fe the end's
// e^{−σ_t(t + r)} · envelope / (1 − cos θ_o),
//   value     = fe ((a·v) S_sin + (a·ŵ) S_cos − cos θ_o S_1),
//   magnitude = fe (|a·v| A_sin + |a·ŵ| A_cos + cos θ_o A_1)   (the sum the value cancels from).
MEDIA_KERNEL Real spot_fixed_endpoint(Real fe, Real a_dot_v, Real a_dot_w, Real cos_outer, Real s_one, Real s_sin,
                                      Real s_cos, Real a_one, Real a_sin, Real a_cos, MEDIA_OUT(Real) magnitude) {
  magnitude = fe * (abs(a_dot_v) * a_sin + abs(a_dot_w) * a_cos + cos_outer * a_one);
  return fe * (a_dot_v * s_sin + a_dot_w * s_cos - cos_outer * s_one);
}

// The segment's fixed-falloff integral value_a − value_b, accepted (true) when it is positive and
// the table error cannot be amplified more than kappa_limit-fold by the cancellation: the tail
// values carry relative errors ≤ the table bound on magnitudes, so the difference's relative
// error is ≤ (magnitude_a + magnitude_b)/(value_a − value_b) × that bound; 4·kappa_limit because
// the magnitudes also absorb the sign changes of the sin/cos weights.  Otherwise (false) the
// caller integrates directly (the custom rule with N = 1).
MEDIA_KERNEL bool spot_fixed_combine(Real value_a, Real magnitude_a, Real value_b, Real magnitude_b, Real kappa_limit,
                                     MEDIA_OUT(Real) l) {
  l = value_a - value_b;
  return l > Real(0) && !(magnitude_a + magnitude_b > Real(4) * kappa_limit * l);
}

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_SPOT_INSCATTER_H
