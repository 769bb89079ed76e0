// SPDX-License-Identifier: Apache-2.0
// polyvol kernel prelude: lets one source compile as C++ (float, double, ceres::Jet) and GLSL.
//
// Every file in include/media/kernels/ is written in the common subset of C++20 and GLSL 4.50
// (the model is Bruneton's precomputed_atmospheric_scattering: one math source, a tiny macro
// prelude).  Rules for kernel code:
//   - declare functions with MEDIA_KERNEL and the scalar type `Real` (a template parameter in
//     C++, `float` in GLSL); vectors as MEDIA_VEC3;
//   - write constants as Real(…) (a functional cast in C++, a constructor in GLSL), never bare
//     double literals (they would silently promote float code to double in C++);
//   - no `const` locals (GLSL requires constant initialisers), no references (use MEDIA_OUT),
//     no std::, no recursion, no pointers; unqualified math functions only (ADL picks the
//     ceres::Jet overloads, GLSL its built-ins);
//   - GLSL lacks expm1/log1p/cbrt: use media_expm1 / media_log1p / media_cbrt from here.
// In GLSL, include this file first (with GL_GOOGLE_include_directive).
#ifndef MEDIA_KERNELS_PRELUDE_H
#define MEDIA_KERNELS_PRELUDE_H

#define MEDIA_PI 3.14159265358979323846
#define MEDIA_INV_PI 0.31830988618379067154
#define MEDIA_INV_4PI 0.07957747154594766788

#ifdef __cplusplus
#include <cmath>
#include <type_traits>
#include <glm/vec3.hpp>
#include <glm/geometric.hpp>

#define MEDIA_KERNEL template <typename Real> inline
#define MEDIA_VEC3 glm::vec<3, Real>
#define MEDIA_OUT(T) T&
#define MEDIA_INOUT(T) T&
#define MEDIA_UNUSED(x) (void)(x)
#define MEDIA_BEGIN_KERNELS namespace media { namespace kernels {
#define MEDIA_END_KERNELS } }

MEDIA_BEGIN_KERNELS
using std::abs;
using std::acos;
using std::asin;
using std::atan;
using std::atan2;
using std::cos;
using std::exp;
using std::expm1;
using std::floor;
using std::log;
using std::log1p;
using std::pow;
using std::sin;
using std::sqrt;
using std::tan;

template <typename T> inline T max(T a, T b) { return a < b ? b : a; }
template <typename T> inline T min(T a, T b) { return b < a ? b : a; }
template <typename T> inline T clamp(T x, T lo, T hi) { return min(max(x, lo), hi); }
template <typename T> inline T mix(T a, T b, T t) { return a + (b - a) * t; }
template <typename T> inline T media_expm1(T x) { return expm1(x); }
template <typename T> inline T media_log1p(T x) { return log1p(x); }
// (1 − e^{−x})/x on [0, ln 2), the lower range of kernels::exprel_neg, where 1 − e^{−x} cancels.
// Float (C++ and GLSL): the Maclaurin series Σ_{n=0}^{8} (−x)ⁿ/(n + 1)! in Horner form, truncation
// error ≤ x⁹/10! < 1.1e-8 relative (the result is ≥ 0.72) — under one float ulp, branch-free
// (it vectorises) and ~3× cheaper than expm1f.  Double and ceres::Jet: below x = 1e-3 the series
// to x⁴/120 (truncation x⁵/720 < 1.4e-18), above it −expm1(−x)/x (~1 ulp).
template <typename T> inline T media_exprel_low(T x) {
  if constexpr (std::is_same_v<T, float>) {
    return 1.0f - x * (1.0f / 2 - x * (1.0f / 6 - x * (1.0f / 24 - x * (1.0f / 120 - x * (1.0f / 720 -
           x * (1.0f / 5040 - x * (1.0f / 40320 - x * (1.0f / 362880))))))));
  } else {
    if (x < T(1e-3)) return T(1) - x * (T(0.5) - x * (T(1.0 / 6.0) - x * (T(1.0 / 24.0) - x * T(1.0 / 120.0))));
    return -expm1(-x) / x;
  }
}
// Real cube root for x >= 0 (pow is exact enough: ≤ 2 ulp; std::cbrt has no Jet overload).
template <typename T> inline T media_cbrt(T x) { return pow(x, T(1) / T(3)); }
// Magnitudes whose squares (and sums of three) stay finite and normal: 2^±500 in double (and
// ceres::Jet), 1e±18 in float (max 3.4e38, smallest normal 1.2e-38).  The argument only selects
// the precision.
template <typename T> inline T media_square_safe_max(T) {
  if constexpr (std::is_same_v<T, float>) return T(1e18f);
  else return T(0x1p500);
}
template <typename T> inline T media_square_safe_min(T) {
  if constexpr (std::is_same_v<T, float>) return T(1e-18f);
  else return T(0x1p-500);
}
MEDIA_END_KERNELS

#else  // GLSL

#define MEDIA_KERNEL
#define Real float
#define MEDIA_VEC3 vec3
#define MEDIA_OUT(T) out T
#define MEDIA_INOUT(T) inout T
#define MEDIA_UNUSED(x)
#define MEDIA_BEGIN_KERNELS
#define MEDIA_END_KERNELS

// expm1 with Kahan's correction: u = e^x rounded, then (u − 1)·x / log(u) cancels the rounding
// error of u to first order.  Relative error ≤ a few ulp of the GPU's exp/log for all x.
float media_expm1(float x) {
  float u = exp(x);
  if (u == 1.0) return x;
  float um1 = u - 1.0;
  if (um1 == -1.0) return -1.0;
  return um1 * x / log(u);
}
// log1p with the same trick: log(u)·x/(u − 1) for u = 1 + x rounded.
float media_log1p(float x) {
  float u = 1.0 + x;
  if (u == 1.0) return x;
  return log(u) * x / (u - 1.0);
}
float media_cbrt(float x) { return pow(x, 1.0 / 3.0); }
float media_square_safe_max(float x) { return 1e18; }
float media_square_safe_min(float x) { return 1e-18; }
// See the C++ definition above (float branch).
float media_exprel_low(float x) {
  return 1.0 - x * (1.0 / 2.0 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x * (1.0 / 120.0 - x * (1.0 / 720.0 -
         x * (1.0 / 5040.0 - x * (1.0 / 40320.0 - x * (1.0 / 362880.0))))))));
}
#endif

// Scaled norms, one source for C++ and GLSL: √(a² + b²), |v| and v/|v|.  Where the largest magnitude m
// lies in (media_square_safe_min, media_square_safe_max) — every scene's scale — the plain formula
// (so the bits are the plain formula's); outside, the components are divided by m first, so the
// squares neither overflow (|a| above √max: 1.3e154 in double, 1.8e19 in float) nor underflow
// (≤ 2.5 ulp more error there: one division per component).  Arguments must be finite.
// media_normalize returns 0 for the zero vector (callers refuse it: media_length(v) > 0 is the test).
MEDIA_BEGIN_KERNELS
MEDIA_KERNEL Real media_hypot(Real a, Real b) {
  Real m = max(abs(a), abs(b));
  if (m > media_square_safe_min(m) && m < media_square_safe_max(m)) return sqrt(a * a + b * b);
  if (m == Real(0)) return Real(0);
  Real ra = a / m;
  Real rb = b / m;
  return m * sqrt(ra * ra + rb * rb);
}
MEDIA_KERNEL Real media_length(MEDIA_VEC3 v) {
  Real m = max(max(abs(v.x), abs(v.y)), abs(v.z));
  if (m > media_square_safe_min(m) && m < media_square_safe_max(m)) return length(v);
  if (m == Real(0)) return Real(0);
  MEDIA_VEC3 s = v / m;
  return m * sqrt(dot(s, s));
}
MEDIA_KERNEL MEDIA_VEC3 media_normalize(MEDIA_VEC3 v) {
  Real m = max(max(abs(v.x), abs(v.y)), abs(v.z));
  if (m > media_square_safe_min(m) && m < media_square_safe_max(m)) return normalize(v);
  if (m == Real(0)) return v * Real(0);
  return normalize(v / m);
}
MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_PRELUDE_H
