// SPDX-License-Identifier: Apache-2.0
// Spotlight angular falloff (docs/design.md §4.4), for φ the angle between the spot axis and the
// direction from the light to the point, θ_o the cone half-angle:
//   f(φ) = ((cos φ − cos θ_o)/(1 − cos θ_o))^N inside the cone (cos φ ≥ cos θ_o), 0 outside.
// N = 1 is the "fixed" falloff (linear in cos φ, integrable with the sin/cos tail tables); any
// N ≥ 0 is the "custom" one.  N = 0 is a hard-edged cone (GLSL's pow(0, 0) is undefined, so it
// is special-cased).  Valid range: cos θ_o ∈ [1e-4, 1), N ≥ 0.
#ifndef MEDIA_KERNELS_SPOT_FALLOFF_H
#define MEDIA_KERNELS_SPOT_FALLOFF_H

#include "prelude.h"

MEDIA_BEGIN_KERNELS

// For points known to lie in the (clipped) cone: the linear falloff is clamped to [0, 1] instead
// of tested again, so rounding at the clipped ends cannot switch an N = 0 cone off.
MEDIA_KERNEL Real spot_falloff_inside(Real cos_phi, Real cos_outer, Real n) {
  Real f = clamp((cos_phi - cos_outer) / (Real(1) - cos_outer), Real(0), Real(1));
  return n == Real(0) ? Real(1) : pow(f, n);
}

// Anywhere: 0 outside the cone.
MEDIA_KERNEL Real spot_falloff(Real cos_phi, Real cos_outer, Real n) {
  return cos_phi < cos_outer ? Real(0) : spot_falloff_inside(cos_phi, cos_outer, n);
}

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_SPOT_FALLOFF_H
