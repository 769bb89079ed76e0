// SPDX-License-Identifier: Apache-2.0
// Spotlight cone: membership and exact clipping of a ray segment (docs/design.md §4.4).
//
// Cone: apex A, unit axis a, half-angle θ ∈ (0, π/2], c = cos θ, s = sin θ.  For a point x let
// w = x − A, p = w·a (axial) and q = |w × a| (radial).  The FORWARD cone (the lit one) is
//   K = {x : w·a ≥ |w| cos θ}
//     = {x : g(x) ≥ 0},   g(x) = s p − c q = |w| sin(θ − φ),   φ = angle(w, a),
// since for s > 0, c ≥ 0:  p ≥ |w|c ⟺ p ≥ 0 ∧ p² ≥ c²(p² + q²) ⟺ p ≥ 0 ∧ s p ≥ c q ⟺ s p ≥ c q.
// g is the signed Euclidean distance to the surface (positive inside) wherever φ ≤ θ + π/2, and
// |g| ≤ |w| = the distance to the apex elsewhere; it is 1-Lipschitz (|∇g| = √(s² + c²) = 1).
//
// Convexity (the single-interval theorem).  p is linear in w and q = |w × a| is a norm of a
// linear map of w, hence convex; with c ≥ 0, g is concave.  The superlevel set {g ≥ 0} of a
// concave function is convex, and so is its intersection with any line: along x(t) = o + t d the
// cone occupies ONE interval I = [t_a, t_b] (t_a may be −∞, t_b +∞, I may be empty or a point).
// (For θ > π/2 the cone is the complement of a convex cone and a line can meet it twice; not
// supported.)  Moreover K − A is a convex cone, so x ∈ K and d ∈ K − A ⇒ x + λd ∈ K for λ ≥ 0:
// I is unbounded above exactly when d points into the cone (angle(d, a) ≤ θ) and I ≠ ∅.
//
// The quadratic.  Re-origin the line at its point closest to the apex (trap 2): with m = o − A,
// t = t_c + τ, t_c = −(m·d)/(d·d), m' = m + t_c d (|m'| = the line's distance from the apex).
// g = 0 on the forward nappe and s p + c q = 0 on the back one, so both nappes are the zero set of
//   f(τ) = (s p)² − (c q)² = g·(s p + c q) = A τ² + 2B τ + C,
//   A = s² p_d² − c² |d⊥|²,   B = s² p_m p_d − c² (m⊥·d⊥),   C = s² p_m² − c² |m⊥|²
// (p_m = m'·a, m⊥ = m' − p_m a, likewise for d; A = (d·a)² − cos²θ (d·d) for unit a).  f ≥ 0 is
// the double cone; a root of f bounds the forward cone iff p ≥ 0 there.  The discriminant follows
// from the quadric matrix M = s² aaᵀ − c² (I − aaᵀ) and the identity
//   (xᵀMy)² − (xᵀMx)(yᵀMy) = −(x × y)ᵀ adj(M) (x × y),   adj(M) = c⁴ aaᵀ − s²c² (I − aaᵀ):
//   Δ = B² − AC = c² (s² |n × a|² − c² (n·a)²),   n = m' × d = m × d  (the line's moment about A).
// Δ ≥ 0 iff the plane through the apex and the line meets the double cone (n at least 90° − θ
// from a); Δ = 0 for tangent lines and for lines through the apex (n = 0).
//
// Which nappe (decided from the signs of quantities that stay well conditioned at the apex):
//  - A ≥ 0 (d or −d within θ of the axis): f → +∞ at both ends and the line passes from one
//    nappe to the other.  By the remark above I = [τ_hi, ∞) if d·a ≥ 0 and (−∞, τ_lo] if d·a < 0.
//    (A = 0: the ray is parallel to a generator; the root q/A below is at infinity, which the
//    division-free comparisons handle without a special case: then I = [−C/2B, ∞) or ∅.)
//  - A < 0: f ≥ 0 only on [τ_lo, τ_hi] (Δ ≥ 0), a chord inside one nappe: a forward chord
//    lies in the half-space p ≥ 0, a back one in p ≤ 0.  Every result is finally intersected
//    with the half-space p ≥ 0 (which contains K): the dot(x − A, a) ≥ 0 test applied to the
//    whole interval, which removes a back chord and leaves a forward one untouched.  (Testing p
//    at each root instead fails near the apex, where both roots have p ≈ 0 within rounding; the
//    half-space clip also removes any piece of a chord or half-line that rounding pushed across
//    the apex, trap 3.)
//
// Roots without cancellation: q = −(B + sgn(B) √Δ) adds numbers of one sign; the roots are C/q
// (the smaller in magnitude) and q/A.  They are never divided out blindly: a root τ = x/y is
// applied to [t_min, t_max] as the comparison y t ≥ x + y t_c (or ≤; cone_clip_lower/upper), and
// the division happens only when the bound falls inside the current interval, so A → 0
// (q/A → ∞), q = 0 and huge roots cannot overflow or produce NaN.
//
// Numerical traps, and what is done about each:
//  1. Narrow cone seen from afar (the "small sphere far away" of ray/sphere tests): B² − AC
//     cancels catastrophically (e.g. a ray ⊥ the axis at distance R from it and depth z from the
//     apex: B² ≈ AC ≈ c⁴R², Δ = c²s²z², so the chord loses a factor R²/(θz)² of precision).
//     Δ is evaluated from the moment n instead, a sum of terms of its own size.
//  2. Expanded about the ray's own origin, f's coefficients and n carry rounding errors of order
//     ε|m|² and ε|m||d|, large wherever the geometry that matters is small against |m|: roots
//     near the apex (f = g·(s p + c q) only varies like |w| g there, so a root at distance |w|
//     from the apex moves by ~ε|m|²/|w|: rays through the apex, rays along a generator passing
//     close to it — 1e-7 relative in double in the tests), and narrow cones seen along the axis
//     (the triple product n·a ~ θ²|m| would carry ε|m|, relative ε/θ²).  About the closest point
//     m' every coefficient scales with the line's distance from the apex; the rounding of m'
//     itself (≲ 2ε|m| per coordinate) merely displaces the line, i.e. it is backward error, and
//     the absolute errors left in the perpendicular parts (ε|d| in d⊥ when d ≈ ±a, ε|m'| in m'⊥)
//     amount to distances of at most ε × the chord length.
//  3. Back-nappe leak: for a line within rounding of the apex, Δ ≈ 0 ± rounding, and a spurious
//     chord or half-line can straddle the apex.  The final clip to the half-space p ≥ 0, which
//     contains K (redundant in exact arithmetic), removes the part behind the apex, where g
//     falls steeply.
//  4. The textbook (−B ± √Δ)/A cancels for one root: the q form above.
//  5. A → 0 (ray parallel to the surface, linear case) and q → 0 (line through the apex, origin
//     at the apex): see "Roots without cancellation"; the exactly degenerate A = B = Δ = 0 (dir
//     = 0, or a ray along a generator of the tangent plane) keeps the whole segment iff the
//     origin is inside.
//  6. cos θ alone does not determine a narrow cone in float: c rounded to float moves θ by up to
//     ulp(1)/(2 sin θ) ≈ 3e-8/sin θ (17% of θ at 0.01°, 3% at 0.06°).  The *_cs variants take
//     sin θ as well (both are then good to ~ε relative in θ); the cos-only forms compute
//     s = √((1 − c)(1 + c)) (1 − c exact), accurate for the cone that the rounded c
//     describes.  For the same reason membership is tested as s p ≥ c q, not p ≥ |w| c (whose
//     two sides agree to 1 − θ²/2 and whose margin is lost at small θ).
//
// Error bound (what tests/cone_test.cpp checks).  The result is the exact answer for a cone whose
// surface is displaced by at most δ = K ε (|o − A| + max(|t_min|, |t_max|) |d|), ε the unit
// roundoff of Real (backward stability; g is 1-Lipschitz, so δ is a distance).  The tests assert
// K = 32 (a worst-case sum of the roundings of m', the coefficients and the roots) and observe
// K ≤ 2.1 (24000 rays, double and float, g++ and clang++; ≤ 2 over 6e5 more).  Forward errors:
// ≤ δ/|g'(t*)| at a transversal endpoint (g' = d·∇g = |d| × sine of the angle between the ray and
// the surface), ≤ 2√(2δ/κ) at a tangency (κ = −g'' along the ray), where the endpoints, and the
// clipped length (to ≈ 4√(δ/κ)), are only known to O(√δ).
//
// Valid range: 0 < θ ≤ π/2 (c ∈ [0, 1), s ∈ (0, 1]; θ ≤ π/2 is where the cone is convex); axis
// non-zero (the clip normalises it; inside_cone expects it unit); dir arbitrary (t is in units
// of |dir|; dir = 0 is allowed); |o − A|·|d|, |t_min|·|d|, |t_max|·|d| below ~1e18 in float,
// ~1e150 in double (the coefficients are quadratic).  Outside that range, and for any finite
// input whatsoever, the outputs are still finite with t_min ≤ t0 ≤ t1 ≤ t_max (they are only
// ever replaced by values strictly inside the current interval).  Shaders compiled with
// fast-math assumptions lose that guarantee for NaN/Inf intermediates only.
#ifndef MEDIA_KERNELS_CONE_H
#define MEDIA_KERNELS_CONE_H

#include "prelude.h"

MEDIA_BEGIN_KERNELS

// sin θ from cos θ for c ∈ [0, 1]: √((1 − c)(1 + c)), where 1 − c is exact for c ≥ 1/2 (Sterbenz),
// so the result has ~1.5 ulp relative error, against ε/θ² for √(1 − c²).  Out-of-range c is
// clamped (c > 1 gives 0).
MEDIA_KERNEL Real cone_sin_from_cos(Real cos_half_angle) {
  Real c = clamp(cos_half_angle, Real(0), Real(1));
  return sqrt((Real(1) - c) * (Real(1) + c));
}

// g(x) = s (w·a) − c |w × a| [length], w = x − apex, unit axis a: the signed distance from the
// cone's surface, positive inside the forward cone (exact where angle(w, a) ≤ θ + π/2, a lower
// bound on the distance elsewhere).  Error ≲ 4ε|w|: for a single point the world-frame products
// are already backward stable (g is 1-Lipschitz in w).
MEDIA_KERNEL Real cone_signed_distance_cs(MEDIA_VEC3 x, MEDIA_VEC3 apex, MEDIA_VEC3 axis,
                                          Real cos_half_angle, Real sin_half_angle) {
  MEDIA_VEC3 w = x - apex;
  return sin_half_angle * dot(w, axis) - cos_half_angle * length(cross(w, axis));
}

// x ∈ forward cone (boundary included): dot(x − apex, axis) ≥ |x − apex| cos θ, evaluated as
// s p ≥ c q (trap 6).  Unit axis.
MEDIA_KERNEL bool inside_cone_cs(MEDIA_VEC3 x, MEDIA_VEC3 apex, MEDIA_VEC3 axis, Real cos_half_angle,
                                 Real sin_half_angle) {
  return cone_signed_distance_cs(x, apex, axis, cos_half_angle, sin_half_angle) >= Real(0);
}

MEDIA_KERNEL bool inside_cone(MEDIA_VEC3 x, MEDIA_VEC3 apex, MEDIA_VEC3 axis, Real cos_half_angle) {
  return inside_cone_cs(x, apex, axis, cos_half_angle, cone_sin_from_cos(cos_half_angle));
}

// Clips [t0, t1] to {t : y t ≥ x} for y ≥ 0; false if that leaves nothing.  Divides only when
// y t0 < x ≤ y t1, i.e. y > 0 and x/y ∈ (t0, t1] (re-clamped against rounding).
MEDIA_KERNEL bool cone_clip_lower(Real x, Real y, MEDIA_INOUT(Real) t0, MEDIA_INOUT(Real) t1) {
  if (!(y * t1 >= x)) return false;
  if (y * t0 < x) {
    Real r = x / y;
    t0 = r < t1 ? r : t1;
  }
  return true;
}

// Clips [t0, t1] to {t : y t ≤ x} for y ≥ 0; false if that leaves nothing.
MEDIA_KERNEL bool cone_clip_upper(Real x, Real y, MEDIA_INOUT(Real) t0, MEDIA_INOUT(Real) t1) {
  if (!(y * t0 <= x)) return false;
  if (y * t1 > x) {
    Real r = x / y;
    t1 = r > t0 ? r : t0;
  }
  return true;
}

// The part [t0, t1] of the segment {origin + t dir : t_min ≤ t ≤ t_max} inside the forward cone
// (apex, axis, half-angle θ given as cos θ and sin θ).  Returns false — with t0 = t1 = t_min —
// when the intersection is empty (or t_min > t_max); true otherwise, with
// t_min ≤ t0 ≤ t1 ≤ t_max (t0 = t1 for a single point: a tangency, or a zero-length segment).
// See the file comment for the derivation, the range and the error bound.
MEDIA_KERNEL bool clip_segment_to_cone_cs(MEDIA_VEC3 origin, MEDIA_VEC3 dir, Real t_min, Real t_max,
                                          MEDIA_VEC3 apex, MEDIA_VEC3 axis, Real cos_half_angle,
                                          Real sin_half_angle, MEDIA_OUT(Real) t0, MEDIA_OUT(Real) t1) {
  t0 = t_min;
  t1 = t_max;
  bool ok = t_min <= t_max;
  MEDIA_VEC3 a = normalize(axis);
  MEDIA_VEC3 m = origin - apex;
  Real c2 = cos_half_angle * cos_half_angle;
  Real s2 = sin_half_angle * sin_half_angle;
  // Re-origin the line at its point closest to the apex (trap 2): t = t_c + τ, m' = m + t_c d,
  // |m'| = the line's distance from the apex.  A, B, C, n below are those of (m', d); a root
  // τ = x/y becomes the bound y t ≥ x + y t_c (or ≤) on t itself.
  Real d2 = dot(dir, dir);
  Real tc = d2 > Real(0) ? -dot(m, dir) / d2 : Real(0);
  MEDIA_VEC3 h = m + tc * dir;
  Real hz = dot(h, a);
  Real dz = dot(dir, a);
  MEDIA_VEC3 hp = h - hz * a;    // m'⊥
  MEDIA_VEC3 dp = dir - dz * a;  // d⊥
  Real md = dot(hp, dp);
  Real dd = dot(dp, dp);
  Real A = s2 * dz * dz - c2 * dd;
  Real B = s2 * hz * dz - c2 * md;
  Real C = s2 * hz * hz - c2 * dot(hp, hp);
  // Δ = B² − AC from the moment n = m' × d (trap 1); |n⊥| = |n × a|.
  MEDIA_VEC3 n = cross(h, dir);
  MEDIA_VEC3 na = cross(n, a);
  Real nz = dot(n, a);
  Real disc = c2 * (s2 * dot(na, na) - c2 * nz * nz);
  if (ok) {
    if (A < Real(0)) {
      // A chord [τ_lo, τ_hi] of one nappe (a back one is removed by the half-space clip below).
      if (disc < Real(0)) {
        ok = false;
      } else if (B >= Real(0)) {
        Real q = -(B + sqrt(disc));  // ≤ 0; τ_lo = C/q, τ_hi = q/A
        ok = q < Real(0) && cone_clip_lower(-C - q * tc, -q, t0, t1) &&
             cone_clip_upper(-q - A * tc, -A, t0, t1);
      } else {
        Real q = sqrt(disc) - B;  // > 0; τ_lo = q/A, τ_hi = C/q
        ok = cone_clip_lower(-q - A * tc, -A, t0, t1) && cone_clip_upper(C + q * tc, q, t0, t1);
      }
      // (q = 0 in the chord case: B = Δ = 0 and so C = 0, a single point — empty.)
    } else {
      // A ≥ 0: Δ ≥ 0 in exact arithmetic (a negative value is rounding at a line through the
      // apex).  d·a ≥ 0: I = [τ_hi, ∞); d·a < 0: I = (−∞, τ_lo].
      Real sq = sqrt(max(disc, Real(0)));
      if (dz >= Real(0)) {
        if (B >= Real(0)) {
          Real q = -(B + sq);  // ≤ 0; τ_hi = C/q
          if (q < Real(0)) {
            ok = cone_clip_lower(-C - q * tc, -q, t0, t1);
          } else if (A > Real(0)) {
            ok = cone_clip_lower(tc, Real(1), t0, t1);  // double root at τ = 0 (C = 0)
          } else {
            ok = hz >= Real(0) && C >= Real(0);  // f ≡ C: all or nothing
          }
        } else {
          Real q = sq - B;  // > 0; τ_hi = q/A
          ok = cone_clip_lower(q + A * tc, A, t0, t1);
        }
      } else {
        if (B > Real(0)) {
          Real q = -(B + sq);  // < 0; τ_lo = q/A
          ok = cone_clip_upper(q + A * tc, A, t0, t1);
        } else {
          Real q = sq - B;  // ≥ 0; τ_lo = C/q
          if (q > Real(0)) {
            ok = cone_clip_upper(C + q * tc, q, t0, t1);
          } else if (A > Real(0)) {
            ok = cone_clip_upper(tc, Real(1), t0, t1);
          } else {
            ok = hz >= Real(0) && C >= Real(0);
          }
        }
      }
    }
  }
  // K lies in the half-space p ≥ 0 in front of the apex: removes a back-nappe chord (and trap 3).
  if (ok) {
    Real mz = dot(m, a);
    ok = dz >= Real(0) ? cone_clip_lower(-mz, dz, t0, t1) : cone_clip_upper(mz, -dz, t0, t1);
  }
  if (!ok) {
    t0 = t_min;
    t1 = t_min;
  }
  return ok;
}

// The same with the half-angle given by cos θ only (trap 6: in float, prefer the _cs form for
// half-angles below ~1°).
MEDIA_KERNEL bool clip_segment_to_cone(MEDIA_VEC3 origin, MEDIA_VEC3 dir, Real t_min, Real t_max,
                                       MEDIA_VEC3 apex, MEDIA_VEC3 axis, Real cos_half_angle,
                                       MEDIA_OUT(Real) t0, MEDIA_OUT(Real) t1) {
  Real c = clamp(cos_half_angle, Real(0), Real(1));
  return clip_segment_to_cone_cs(origin, dir, t_min, t_max, apex, axis, c, cone_sin_from_cos(c), t0, t1);
}

MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_CONE_H
