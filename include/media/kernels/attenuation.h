// SPDX-License-Identifier: Apache-2.0
// Point-light attenuation models of the original GameWorks library, A(r) [dimensionless].
//
// A point light of intensity I [power/sr] illuminates a point at distance r from it with I·A(r).
// The four models (kind constants below) are
//   none                A(r) = 1               no fall-off at all — NOT even inverse-square;
//   inverse_square      A(r) = 1/r²            [1/length²], the physical model (not clamped);
//   polynomial          A(r) = clamp(1 − (a + b r + c r²), 0, 1);
//   inverse_polynomial  A(r) = clamp(1/(a + b r + c r²) + d, 0, 1);
//   windowed_inverse_square
//                       A(r) = clamp(1 − (r/a)⁴, 0, 1)/r²   [1/length²], glTF KHR_lights_punctual's
//                       `range` (a = range > 0): the specification's recommended window, NOT
//                       squared (max(min(1 − (d/range)⁴, 1), 0)/d² in its text; a squared window
//                       is Karis's UE4 form, a different model); 0 for r ≥ a.
// Valid input: r ≥ 0 (r > 0 for inverse_square); for the two polynomial models the coefficients
// validated by media::Attenuation (a, b, c ≥ 0, d ≥ 0).  The clamp of the inverse polynomial is
// decided without dividing — 1/P + d ≥ 1 ⟺ P (1 − d) ≤ 1 for P ≥ 0 — so P = 0 (a = 0 at r = 0)
// gives 1, never Inf/NaN.  Horner form r (b + c r) costs one rounding less than b r + c r².
// The window is evaluated as ((a − r)/a)(1 + q)(1 + q²), q = r/a: a − r is exact near the range
// (Sterbenz), so the zero at r = a keeps its relative accuracy, where 1 − q⁴ would cancel.
#ifndef MEDIA_KERNELS_ATTENUATION_H
#define MEDIA_KERNELS_ATTENUATION_H

#include "prelude.h"

#define MEDIA_ATTENUATION_NONE 0
#define MEDIA_ATTENUATION_INVERSE_SQUARE 1
#define MEDIA_ATTENUATION_POLYNOMIAL 2
#define MEDIA_ATTENUATION_INVERSE_POLYNOMIAL 3
#define MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE 4

MEDIA_BEGIN_KERNELS

// 1/r², r > 0.
MEDIA_KERNEL Real attenuation_inverse_square(Real r) { return Real(1) / (r * r); }

// clamp(1 − (a + b r + c r²), 0, 1).
MEDIA_KERNEL Real attenuation_polynomial(Real r, Real a, Real b, Real c) {
  return clamp(Real(1) - (a + r * (b + c * r)), Real(0), Real(1));
}

// clamp(1/(a + b r + c r²) + d, 0, 1).
MEDIA_KERNEL Real attenuation_inverse_polynomial(Real r, Real a, Real b, Real c, Real d) {
  Real p = a + r * (b + c * r);
  return p * (Real(1) - d) <= Real(1) ? Real(1) : clamp(Real(1) / p + d, Real(0), Real(1));
}

// clamp(1 − (r/a)⁴, 0, 1), a > 0, given gap = a − r as the caller has it (a table forms it
// without cancellation from its own coordinates): ((a − r)/a)(1 + q)(1 + q²), q = r/a.
MEDIA_KERNEL Real attenuation_window_gap(Real r, Real a, Real gap) {
  Real q = r / a;
  return clamp(gap / a * (Real(1) + q) * (Real(1) + q * q), Real(0), Real(1));
}

// The window alone (what the custom spot rule needs, A(r) r²).
MEDIA_KERNEL Real attenuation_window(Real r, Real a) { return attenuation_window_gap(r, a, a - r); }

// clamp(1 − (r/a)⁴, 0, 1)/r², r > 0.
MEDIA_KERNEL Real attenuation_windowed_inverse_square(Real r, Real a) { return attenuation_window(r, a) / (r * r); }

// Dispatch on the kind constant (MEDIA_ATTENUATION_*); unused coefficients are ignored.
MEDIA_KERNEL Real attenuation(int kind, Real r, Real a, Real b, Real c, Real d) {
  if (kind == MEDIA_ATTENUATION_INVERSE_SQUARE) return attenuation_inverse_square(r);
  if (kind == MEDIA_ATTENUATION_POLYNOMIAL) return attenuation_polynomial(r, a, b, c);
  if (kind == MEDIA_ATTENUATION_INVERSE_POLYNOMIAL) return attenuation_inverse_polynomial(r, a, b, c, d);
  if (kind == MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE) return attenuation_windowed_inverse_square(r, a);
  return Real(1);
}

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_ATTENUATION_H
