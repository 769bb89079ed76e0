// SPDX-License-Identifier: Apache-2.0
// Spotlight angular falloff (docs/design.md §4.4), for φ the angle between the spot axis and the
// direction from the light to the point, θ_o the cone half-angle:
//   f(φ) = ((cos φ − cos θ_o)/(1 − cos θ_o))^N inside the cone (cos φ ≥ cos θ_o), 0 outside.
// N = 1 is the "fixed" falloff (linear in cos φ, integrable with the sin/cos tail tables); any
// N ≥ 0 is the "custom" one.  N = 0 is a hard-edged cone (GLSL's pow(0, 0) is undefined, so it
// is special-cased).  Valid range: cos θ_o ∈ [1e-4, 1), N ≥ 0.
//
// The smooth falloff of glTF's KHR_lights_punctual (the specification's recommended spot model,
// "smooth" here): full power inside an inner cone θ_i ≤ θ_o and a squared linear ramp in cos φ
// between the cones,
//   f(φ) = clamp((cos φ − cos θ_o)/(cos θ_i − cos θ_o), 0, 1)²,
// which is spot_falloff_ramp with cos_full = cos θ_i and N = 2 (the existing falloff is the same
// ramp with cos_full = 1).  θ_i = θ_o (cos_full ≤ cos θ_o) is a hard-edged cone; θ_i = 0 is the
// ramp over the whole cone.  (The specification's sample code divides by max(1e-3, cos θ_i −
// cos θ_o); that is a guard of its own, not part of the model, and is not reproduced.)
#ifndef MEDIA_KERNELS_SPOT_FALLOFF_H
#define MEDIA_KERNELS_SPOT_FALLOFF_H

#include "prelude.h"

MEDIA_BEGIN_KERNELS

// For points known to lie in the (clipped) cone: clamp((cos φ − cos θ_o)/(cos_full − cos θ_o),
// 0, 1)^N, the ramp clamped to [0, 1] instead of tested again, so rounding at the clipped ends
// cannot switch an N = 0 cone off.  cos_full ≤ cos θ_o (a ramp of zero width) gives 1.
MEDIA_KERNEL Real spot_falloff_ramp(Real cos_phi, Real cos_outer, Real cos_full, Real n) {
  Real width = cos_full - cos_outer;
  if (!(width > Real(0))) return Real(1);
  Real f = clamp((cos_phi - cos_outer) / width, Real(0), Real(1));
  return n == Real(0) ? Real(1) : pow(f, n);
}

// The existing falloff: the ramp up to the axis (cos_full = 1).
MEDIA_KERNEL Real spot_falloff_inside(Real cos_phi, Real cos_outer, Real n) {
  return spot_falloff_ramp(cos_phi, cos_outer, Real(1), n);
}

// Anywhere: 0 outside the cone.
MEDIA_KERNEL Real spot_falloff(Real cos_phi, Real cos_outer, Real n) {
  return cos_phi < cos_outer ? Real(0) : spot_falloff_inside(cos_phi, cos_outer, n);
}

// The smooth (KHR_lights_punctual) falloff anywhere: 0 outside the outer cone.  The ramp is
// squared as a product (exact, and no pow for GLSL).
MEDIA_KERNEL Real spot_falloff_smooth(Real cos_phi, Real cos_outer, Real cos_inner) {
  if (cos_phi < cos_outer) return Real(0);
  Real f = spot_falloff_ramp(cos_phi, cos_outer, cos_inner, Real(1));
  return f * f;
}

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_SPOT_FALLOFF_H
