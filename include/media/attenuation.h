// SPDX-License-Identifier: Apache-2.0
// Point-light attenuation models (the original GameWorks library's), validated: the C++ API over
// kernels/attenuation.h.
//
// A point light of intensity I illuminates a point at distance r with I·A(r):
//   none                A(r) = 1                           (no fall-off: not even 1/r²)
//   inverse_square      A(r) = 1/r²                        (physical; the default; not clamped)
//   polynomial          A(r) = clamp(1 − (A + B r + C r²), 0, 1)
//   inverse_polynomial  A(r) = clamp(1/(A + B r + C r²) + D, 0, 1)
//   windowed_inverse_square
//                       A(r) = clamp(1 − (r/A)⁴, 0, 1)/r²   (glTF KHR_lights_punctual's `range`
//                       A: the specification's window, unsquared; docs/lights.md)
// A, B, C, D are the original's "attenuation factors" (B in 1/length, C in 1/length², A and D
// dimensionless).  Only the polynomial models read them, and the windowed model A (a length, the
// range); the others ignore them.
//
// Accepted ranges (checked by validate(), which every constructor here, SpotLight, PointLightTable
// and the GPU renderer run — the one place: an attenuation it accepts builds a PointLightTable for
// every range > 0; ValidationError names the field, e.g. "attenuation.B").  Every coefficient is
// at most kMaxCoefficient = 1e30 (media/errors.h), so that the radii below are finite and > 0:
//   polynomial:          0 ≤ A < 1, B ≥ 0, C ≥ 0 — so A(r) is non-increasing, ≤ 1 without the
//                        upper clamp, and not identically 0; it reaches 0 at cutoff_radius() if
//                        B or C > 0 and stays 0 beyond.
//   inverse_polynomial:  A, B, C ≥ 0 and not all 0, D ≥ 0 — so A(r) ≥ 0 needs no lower clamp;
//                        the clamp to 1 is active for r < clamp_radius().
//   windowed_inverse_square: 0 < A ≤ 1e30 (the range; B, C, D ignored) — A(r) reaches 0 at
//                        cutoff_radius() = A and stays 0 beyond, like the polynomial's.
// Negative coefficients (an attenuation that grows with r, or a second zero crossing) are
// rejected rather than given a meaning the original never documented.
#ifndef MEDIA_ATTENUATION_H
#define MEDIA_ATTENUATION_H

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "errors.h"
#include "kernels/attenuation.h"

namespace media {

enum class AttenuationKind {
  none = MEDIA_ATTENUATION_NONE,
  inverse_square = MEDIA_ATTENUATION_INVERSE_SQUARE,
  polynomial = MEDIA_ATTENUATION_POLYNOMIAL,
  inverse_polynomial = MEDIA_ATTENUATION_INVERSE_POLYNOMIAL,
  windowed_inverse_square = MEDIA_ATTENUATION_WINDOWED_INVERSE_SQUARE,
};

inline std::string_view to_string(AttenuationKind k) {
  switch (k) {
    case AttenuationKind::none: return "none";
    case AttenuationKind::inverse_square: return "inverse_square";
    case AttenuationKind::polynomial: return "polynomial";
    case AttenuationKind::inverse_polynomial: return "inverse_polynomial";
    case AttenuationKind::windowed_inverse_square: return "windowed_inverse_square";
  }
  return "unknown";
}

struct Attenuation {
  AttenuationKind kind = AttenuationKind::inverse_square;
  double A = 0.0, B = 0.0, C = 0.0, D = 0.0;

  static Attenuation none() { return make(AttenuationKind::none, 0, 0, 0, 0); }
  static Attenuation inverse_square() { return make(AttenuationKind::inverse_square, 0, 0, 0, 0); }
  static Attenuation polynomial(double a, double b, double c) {
    return make(AttenuationKind::polynomial, a, b, c, 0.0);
  }
  static Attenuation inverse_polynomial(double a, double b, double c, double d) {
    return make(AttenuationKind::inverse_polynomial, a, b, c, d);
  }
  // glTF's `range` window over inverse-square: A(r) = clamp(1 − (r/range)⁴, 0, 1)/r².
  static Attenuation windowed_inverse_square(double range) {
    return make(AttenuationKind::windowed_inverse_square, range, 0, 0, 0);
  }

  // Throws ValidationError naming `field`.A/B/C/D (see the ranges above).
  void validate(std::string_view field = "attenuation") const {
    const std::string f(field);
    switch (kind) {
      case AttenuationKind::none:
      case AttenuationKind::inverse_square: return;
      case AttenuationKind::polynomial:
        if (!(A >= 0.0 && A < 1.0)) {
          fail(f + ".A", A, "must lie in [0, 1) (A >= 1 makes the polynomial attenuation zero everywhere)");
        }
        require_coefficient(f + ".B", B);
        require_coefficient(f + ".C", C);
        return;
      case AttenuationKind::inverse_polynomial:
        require_coefficient(f + ".A", A);
        require_coefficient(f + ".B", B);
        require_coefficient(f + ".C", C);
        require_coefficient(f + ".D", D);
        if (A == 0.0 && B == 0.0 && C == 0.0) fail(f + ".A", A, "A, B and C must not all be 0");
        return;
      case AttenuationKind::windowed_inverse_square:
        require_coefficient(f + ".A", A);
        if (!(A > 0.0)) fail(f + ".A", A, "is the window's range and must be > 0");
        return;
    }
    fail(f + ".kind", double(static_cast<int>(kind)), "is not an attenuation model");
  }

  // A(r) for finite r ≥ 0 (r > 0 for inverse_square); ValidationError "r" otherwise, and where
  // 1/r² overflows (r < 1e-154).
  double evaluate(double r) const {
    if (!(r >= 0.0) || !std::isfinite(r)) fail("r", r, "must be finite and >= 0");
    const double a = kernels::attenuation(static_cast<int>(kind), r, A, B, C, D);
    if (!std::isfinite(a)) fail("r", r, "is too small: A(r) = 1/r^2 overflows");
    return a;
  }

  // Polynomial model: the radius r0 > 0 where A + B r + C r² = 1, i.e. A(r) = 0 for r ≥ r0;
  // written 2(1 − A)/(B + √(B² + 4C(1 − A))) so that C → 0 loses nothing.  The windowed model: its
  // range A.  +∞ when B = C = 0 and for the other models (they never reach 0).
  double cutoff_radius() const {
    if (kind == AttenuationKind::windowed_inverse_square) return A;
    if (kind != AttenuationKind::polynomial || (B == 0.0 && C == 0.0)) {
      return std::numeric_limits<double>::infinity();
    }
    const double k = 1.0 - A;
    return 2.0 * k / (B + kernels::media_hypot(B, 2.0 * std::sqrt(C * k)));  // √(B² + 4Ck), no overflow
  }

  // Inverse polynomial: the radius r1 below which the clamp to 1 is active (1/P(r) + D > 1),
  // i.e. P(r1) = K = 1/(1 − D).  0 when never active (A ≥ K), +∞ when active everywhere (D ≥ 1, or
  // B = C = 0 with A < K).  0 for the other models.
  double clamp_radius() const {
    if (kind != AttenuationKind::inverse_polynomial) return 0.0;
    if (D >= 1.0) return std::numeric_limits<double>::infinity();
    const double k = 1.0 / (1.0 - D) - A;  // P(r) − A must reach k
    if (!(k > 0.0)) return 0.0;
    if (B == 0.0 && C == 0.0) return std::numeric_limits<double>::infinity();
    return 2.0 * k / (B + kernels::media_hypot(B, 2.0 * std::sqrt(C * k)));
  }

 private:
  static Attenuation make(AttenuationKind k, double a, double b, double c, double d) {
    const Attenuation x{k, a, b, c, d};
    x.validate();
    return x;
  }
};

}  // namespace media

#endif  // MEDIA_ATTENUATION_H
