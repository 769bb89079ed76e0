// SPDX-License-Identifier: Apache-2.0
// Transmittance and the closed-form directional (parallel-light) single-scattering integral.
//
// Homogeneous medium, per colour channel: extinction σ_t = σ_s + σ_a [1/length], eye at t = 0,
// unit view direction v, segment [0, d] along the ray (docs/design.md §4.1–4.2).
#ifndef MEDIA_KERNELS_TRANSMITTANCE_H
#define MEDIA_KERNELS_TRANSMITTANCE_H

#include "prelude.h"

MEDIA_BEGIN_KERNELS

// T(d) = exp(−σ_t d), dimensionless, for σ_t ≥ 0, d ≥ 0.
MEDIA_KERNEL Real transmittance(Real sigma_t, Real d) { return exp(-sigma_t * d); }

// (1 − e^{−x})/x for x ≥ 0, the "relative" form of ∫₀¹ e^{−x s} ds.  Two regimes:
//  - x < ln 2: media_exprel_low (prelude): 1 − e^{−x} would lose all digits as x → 0 (and 0/0
//    at x = 0), so a series (float) or series + expm1 (double), ~1 ulp;
//  - x ≥ ln 2: (1 − e^{−x})/x.  Here e^{−x} ≤ 1/2, so the subtraction is exact to half an ulp
//    and plain exp — about 3× cheaper than expm1 in glibc and native on GPUs, where expm1 is
//    emulated — gives ~1.5 ulp.
// Both sides are computed and one is selected (no branch: float code vectorises, and GPUs
// prefer it); the unselected side may be Inf/NaN (x = ∞ or 0) and is discarded.
MEDIA_KERNEL Real exprel_neg(Real x) {
  Real low = media_exprel_low(x);
  Real high = (Real(1) - exp(-x)) / x;
  return x < Real(0.693147180559945309) ? low : high;
}

// ∫₀^d e^{−σ_t t} dt = (1 − e^{−σ_t d})/σ_t  [length], given the segment's transmittance
// T = e^{−σ_t d} (a renderer needs T for compositing anyway, so the exp is shared).  Same regimes
// as exprel_neg; for x ≥ ln 2 it is (1 − T)/σ_t, which is 1/σ_t at d = +∞.
// Precondition: σ_t ≥ 0, d ≥ 0, d finite if σ_t = 0, T = e^{−σ_t d}.
MEDIA_KERNEL Real optical_segment_integral_t(Real sigma_t, Real d, Real T) {
  Real x = sigma_t * d;
  Real low = d * media_exprel_low(x);
  Real high = (Real(1) - T) / sigma_t;
  return x < Real(0.693147180559945309) ? low : high;
}

// ∫₀^d e^{−σ_t t} dt = (1 − e^{−σ_t d})/σ_t  [length].  Exact as σ_t → 0 (→ d) and as d → ∞
// (→ 1/σ_t, d may be +∞ when σ_t > 0).
MEDIA_KERNEL Real optical_segment_integral(Real sigma_t, Real d) {
  return optical_segment_integral_t(sigma_t, d, exp(-sigma_t * d));
}

// Directional light, no light-path extinction (the light arrives unattenuated at every point):
//   L_s(d)/E = σ_s p(μ) · (1 − e^{−σ_t d})/σ_t,   μ = −v·l for light travelling along l.
// sigma_s_phase = Σ_i σ_s,i p_i(μ) [1/(length·sr)]; the result is radiance per unit irradiance E
// [1/sr].
MEDIA_KERNEL Real inscatter_directional(Real sigma_s_phase, Real sigma_t, Real d) {
  return sigma_s_phase * optical_segment_integral(sigma_t, d);
}

// The same with the segment transmittance T = e^{−σ_t d} supplied (shared with compositing).
MEDIA_KERNEL Real inscatter_directional_t(Real sigma_s_phase, Real sigma_t, Real d, Real T) {
  return sigma_s_phase * optical_segment_integral_t(sigma_t, d, T);
}

// Directional light with light-path extinction from the light's entry plane: the light has
// travelled ℓ(t) = ℓ0 + t(v·l) through the medium at distance t along the ray, so
//   L_s(d)/E = σ_s p(μ) e^{−σ_t ℓ0} ∫₀^d e^{−σ_t k t} dt,  k = 1 + v·l = 1 − μ ∈ [0, 2].
// Precondition: ℓ0 ≥ 0 and ℓ(t) ≥ 0 on the segment (the segment lies below the entry plane).
MEDIA_KERNEL Real inscatter_directional_extinct(Real sigma_s_phase, Real sigma_t, Real d, Real mu,
                                                Real ell0) {
  Real k = clamp(Real(1) - mu, Real(0), Real(2));
  return sigma_s_phase * exp(-sigma_t * ell0) * optical_segment_integral(sigma_t * k, d);
}

// Directional light over the segment [t_a, t_b] of the ray, no light-path extinction:
//   ∫_{t_a}^{t_b} σ_s p e^{−σ_t s} ds = σ_s p e^{−σ_t t_a} (1 − e^{−σ_t (t_b − t_a)})/σ_t.
// Cascaded shadow maps (media/vulkan/volumetric.h) use its clamped form below.
// Precondition: 0 ≤ t_a ≤ t_b, t_a finite.  e^{−σ_t t_a} is exactly 1 at t_a = 0, so the
// segment [0, d] is bit-identical to inscatter_directional(σ_s p, σ_t, d).
MEDIA_KERNEL Real inscatter_directional_segment(Real sigma_s_phase, Real sigma_t, Real t_a, Real t_b) {
  Real e = t_a > Real(0) ? exp(-sigma_t * t_a) : Real(1);
  return sigma_s_phase * e * optical_segment_integral(sigma_t, t_b - t_a);
}

// The slice form: G(t) = ∫_{t_a}^{clamp(t, t_a, t_b)} σ_s p e^{−σ_t s} ds, the in-scatter from
// the eye to t restricted to the slice [t_a, t_b] of the ray (one shadow cascade's share).  G is
// monotone in t with G(t) = 0 for t ≤ t_a, so ± sums of G over a closed volume's crossings give
// the in-scatter over (lit ∩ slice), and G(0) = 0 whenever t_a ≥ 0.  t_b may be +∞ and t_a +∞
// (an empty slice: 0); t ≥ 0 finite.
MEDIA_KERNEL Real inscatter_directional_slice(Real sigma_s_phase, Real sigma_t, Real t, Real t_a, Real t_b) {
  Real hi = min(t, t_b);
  return hi > t_a ? inscatter_directional_segment(sigma_s_phase, sigma_t, t_a, hi) : Real(0);
}

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_TRANSMITTANCE_H
