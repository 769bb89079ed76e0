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
// See the C++ definition above (float branch).
float media_exprel_low(float x) {
  return 1.0 - x * (1.0 / 2.0 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x * (1.0 / 120.0 - x * (1.0 / 720.0 -
         x * (1.0 / 5040.0 - x * (1.0 / 40320.0 - x * (1.0 / 362880.0))))))));
}
#endif

// Lengths and unit vectors of user vectors without overflow or underflow: the components are
// scaled by the largest magnitude m first, so |v| = m |v/m| is finite for every finite v (the
// plain √(x² + y² + z²) overflows from |v| ≈ 1.3e154 in double, 1.8e19 in float, and underflows
// below 1e-154 / 1e-19).  scaled_normalize returns 0 for the zero vector (callers refuse it:
// scaled_length(v) > 0 is the test).  One definition for C++ (any Real) and GLSL.
MEDIA_BEGIN_KERNELS
MEDIA_KERNEL Real scaled_length(MEDIA_VEC3 v) {
  Real m = max(abs(v.x), max(abs(v.y), abs(v.z)));
  return m > Real(0) ? m * length(v / m) : m;
}
MEDIA_KERNEL MEDIA_VEC3 scaled_normalize(MEDIA_VEC3 v) {
  Real m = max(abs(v.x), max(abs(v.y), abs(v.z)));
  return m > Real(0) ? normalize(v / m) : v * Real(0);
}
// √(a² + b²) with the same scaling (the distance of a point at offset a along a ray passing at b).
MEDIA_KERNEL Real scaled_hypot(Real a, Real b) {
  Real m = max(abs(a), abs(b));
  if (!(m > Real(0))) return abs(a) + abs(b);
  Real x = a / m;
  Real y = b / m;
  return m * sqrt(x * x + y * y);
}
MEDIA_END_KERNELS

#endif  // MEDIA_KERNELS_PRELUDE_H
