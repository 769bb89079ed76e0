// SPDX-License-Identifier: Apache-2.0
// Spotlight-cone clipping (media/kernels/cone.h) against a brute-force reference.
//
// Reference.  Along each ray the forward cone is {t : g(t) ≥ 0}, g = s p − c |w × a| the signed
// distance to the surface, evaluated in long double in world coordinates (rounding ≲ 1e-19 |w|,
// far below the double kernel's error).  The reference interval is found twice:
//   (a) dense sampling: 1e5 samples of the membership predicate (double, in a Gram–Schmidt frame
//       of the axis), each membership change refined by long-double bisection to ~1e-19 relative
//       (a change the long-double g does not confirm within two samples is double rounding noise);
//   (b) g is concave (cone.h proves it), so its maximum on the segment is found by golden-section
//       search and each level set {g ≥ L} by bisection on either side of the maximum — this also
//       finds chords shorter than the sample spacing (tangent rays).
// The test checks that (a) and (b) agree wherever (a) can resolve the chord, and that (a) never
// sees more than one inside interval (the single-interval theorem, checked, not assumed).
//
// Error analysis and tolerances.  cone.h claims backward stability: the returned [t0, t1] is the
// exact answer for a cone surface displaced by at most δ = K ε S, with
//   S = |o − apex| + max(|t_min|, |t_max|) |d|   (the segment's length scale),
//   ε = 2^-53 (double) or 2^-24 (float), the unit roundoff,
//   K = 32: the re-origined point m' = m + t_c d costs ≤ 2ε|m| per coordinate (≲ 4ε|m| in g),
//       the axis normalisation ~2ε, A, B, C, Δ, P each ≤ ~4ε of their natural scales (≈ 12ε S
//       in g after the root formula's sqrt, sum and division), the bound x + y t_c another
//       ~2ε S, and the output rounding ε|t||d| — ~25 in the worst case, so 32.  (Observed: ≤ 2.1
//       here with g++ and clang++, ≤ 2 over 6e5 rays.)
// Since g is 1-Lipschitz this is checked exactly, without linearisation: the least δ that makes
// the kernel's answer exact is  max(−g(t0), −g(t1), sup of g off [t0, t1])  (g concave: the min on
// [t0, t1] is at an end, the sup off it at the maximiser or the nearest end), and it must be ≤ δ.
// In particular: g > δ somewhere forces a hit, g < −δ everywhere forces `false`.
// Forward errors implied, and checked explicitly:
//   - a transversal endpoint moves by ≤ 2δ/|g'(t*)| (asserted where g has verifiably left the band
//     [−δ, δ] within that window); for double and |g'| ≥ 1e-5 |d| that is ≤ 7e-10 S, inside the
//     required 1e-9 S; for float and |g'| ≥ 0.1 |d| it is ≤ 4e-5 S;
//   - at a tangency the endpoints are only defined to O(√δ): there the clipped length is compared
//     with the lengths of the reference sets {g ≥ δ} and {g ≥ −δ}, which bracket it; for a regular
//     tangency they differ by ≈ 4√(δ/κ), κ = −g'' at the tangent point (double: ~2e-7 S for
//     κS ~ 1; float: ~5e-3 S), and by much more for lines that hug a generator.
// Float is compared to the same long-double reference evaluated on the float-rounded inputs
// (that is the problem the float kernel was given), with ε = 2^-24.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "media/kernels/cone.h"

namespace media {
namespace {

using LD = long double;
using glm::dvec3;
using glm::vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kK = 32.0;
constexpr double kEpsDouble = 0x1p-53;
constexpr double kEpsFloat = 0x1p-24;

// ---------------------------------------------------------------------------------------------
// Ray cases.

enum Kind {
  kInside,         // origin inside the cone
  kOutside,        // origin outside (in front of / beside the apex)
  kBehind,         // origin behind the apex (p < 0)
  kNearParallel,   // direction within 1e-9 … 1e-2 rad of a generator (A ≈ 0: linear limit)
  kTangent,        // tangent line, offset 0 or 1e-12 … 1e-9 (relative) inwards or outwards
  kThroughApex,    // the line passes through the apex
  kAxis,           // direction along or nearly along ±axis, origin on or near the axis
  kAtApex,         // origin at (or within 1e-6 relative of) the apex
  kPerpendicular,  // nearly ⊥ the axis, crossing from far away (the B² − AC cancellation case)
  kRandom,
  kKinds
};
const char* const kKindName[] = {"inside",       "outside", "behind",  "near-parallel", "tangent",
                                 "through-apex", "axis",    "at-apex", "perpendicular", "random"};

struct Case {
  dvec3 o, d, apex, axis;
  double c = 1, s = 0;  // cos θ, sin θ (the cos-only API gets c)
  double t_min = 0, t_max = 1;
  int kind = kRandom;
  bool use_cs = true;
};

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double u(double lo = 0.0, double hi = 1.0) { return std::uniform_real_distribution<double>(lo, hi)(g); }
  double log_u(double lo, double hi) { return std::exp(u(std::log(lo), std::log(hi))); }
  dvec3 unit() {
    const double z = u(-1.0, 1.0), phi = u(0.0, 2.0 * kPi), r = std::sqrt(1.0 - z * z);
    return dvec3(r * std::cos(phi), r * std::sin(phi), z);
  }
};

// e1, e2 completing the unit vector a to an orthonormal frame (Gram–Schmidt).
void frame(dvec3 a, dvec3& e1, dvec3& e2) {
  const dvec3 h = std::abs(a.x) < 0.6 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  e1 = glm::normalize(h - glm::dot(h, a) * a);
  e2 = glm::cross(a, e1);
}

Case make_case(Rng& r, int kind) {
  Case k;
  k.kind = kind;
  const double pick = r.u();
  const double theta = pick < 0.08   ? 0.01 * kDeg
                       : pick < 0.16 ? 89.9 * kDeg
                                     : r.log_u(0.01 * kDeg, 89.9 * kDeg);
  k.c = std::cos(theta);
  k.s = std::sin(theta);
  const double L = r.log_u(1e-2, 1e2);
  k.apex = L * dvec3(r.u(-10, 10), r.u(-10, 10), r.u(-10, 10));
  k.axis = r.unit();
  const dvec3 a = k.axis;
  dvec3 e1, e2;
  frame(a, e1, e2);
  auto radial = [&](double psi) { return std::cos(psi) * e1 + std::sin(psi) * e2; };
  auto cone_dir = [&](double phi, double psi) { return std::cos(phi) * a + std::sin(phi) * radial(psi); };
  auto inside_point = [&]() {
    return k.apex + L * r.u(0.05, 2.0) * cone_dir(theta * r.u(), r.u(0, 2 * kPi));
  };
  double t_far = 1.0;  // segment scale multiplier
  switch (kind) {
    case kInside:
      k.o = inside_point();
      k.d = r.unit();
      break;
    case kOutside:  // (a fifth of them on the surface)
      k.o = k.apex + L * r.u(0.05, 3.0) *
                         cone_dir(r.u() < 0.2 ? theta : theta + (kPi - theta) * r.u(), r.u(0, 2 * kPi));
      k.d = r.u() < 0.5 ? r.unit() : glm::normalize(inside_point() - k.o);
      break;
    case kBehind:
      k.o = k.apex + L * r.u(0.05, 3.0) * cone_dir(kPi - 0.5 * kPi * r.u(), r.u(0, 2 * kPi));
      k.d = r.u() < 0.7 ? glm::normalize(inside_point() - k.o) : r.unit();
      break;
    case kNearParallel: {
      double beta = (r.u() < 0.5 ? 1.0 : -1.0) * r.log_u(1e-9, 1e-2);
      if (theta + beta <= 0.0) beta = -0.5 * theta;
      const double psi = r.u(0, 2 * kPi);
      k.d = cone_dir(theta + beta, psi);
      if (r.u() < 0.5) k.d = glm::normalize(k.d + r.log_u(1e-9, 1e-3) * radial(psi + 0.5 * kPi));
      if (r.u() < 0.3) k.d = -k.d;
      k.o = r.u() < 0.5 ? inside_point() : k.apex + L * r.u(-2, 2) * dvec3(r.unit());
      t_far = r.log_u(1.0, 1e4);
      break;
    }
    case kTangent: {
      const double psi = r.u(0, 2 * kPi), rr = L * r.u(0.1, 2.0);
      const dvec3 G = cone_dir(theta, psi);
      const dvec3 E = glm::cross(a, radial(psi));
      const dvec3 n_out = std::cos(theta) * radial(psi) - std::sin(theta) * a;
      // Across the generator, or nearly along it (A ≈ 0 and Δ ≈ 0 together).
      const double chi =
          (r.u() < 0.5 ? 1.0 : -1.0) * (r.u() < 0.75 ? r.u(0.05, kPi - 0.05) : r.log_u(1e-8, 0.05)) +
          (r.u() < 0.1 ? kPi : 0.0);
      k.d = std::cos(chi) * G + std::sin(chi) * E;
      const double which = r.u();
      const double eta = which < 0.34 ? 0.0 : (which < 0.67 ? 1.0 : -1.0) * r.log_u(1e-12, 1e-9) * rr;
      const dvec3 X = k.apex + rr * G - eta * n_out;
      const double tx = L * r.u(0.2, 2.0);
      k.o = X - tx * k.d;
      k.t_min = 0.0;
      k.t_max = tx + L * r.u(0.2, 2.0);
      k.use_cs = r.u() < 0.5;
      return k;
    }
    case kThroughApex: {
      const double pd = r.u();
      if (pd < 0.35) {
        k.d = r.unit();
      } else if (pd < 0.7) {
        k.d = cone_dir(theta * r.u(), r.u(0, 2 * kPi));
      } else {  // nearly along a generator (A ≈ 0 at the kink of g)
        const double beta = (r.u() < 0.5 ? 1.0 : -1.0) * r.log_u(1e-9, 1e-2);
        k.d = cone_dir(std::max(0.5 * theta, theta + beta), r.u(0, 2 * kPi));
      }
      if (r.u() < 0.5) k.d = -k.d;
      k.o = k.apex - L * r.u(-2, 2) * k.d;
      break;
    }
    case kAxis: {
      const double tilt = r.u() < 0.33 ? 0.0 : r.log_u(1e-12, 1e-1);
      k.d = (r.u() < 0.5 ? 1.0 : -1.0) * cone_dir(tilt, r.u(0, 2 * kPi));
      const double rho = r.u() < 0.33 ? 0.0 : L * r.log_u(1e-12, 1.0) * std::min(std::tan(theta), 1e3);
      k.o = k.apex + L * r.u(-2, 2) * a + rho * radial(r.u(0, 2 * kPi));
      break;
    }
    case kAtApex:
      k.o = r.u() < 0.5 ? k.apex : k.apex + L * r.log_u(1e-15, 1e-6) * r.unit();
      k.d = r.u() < 0.7 ? r.unit()
                        : (r.u() < 0.5 ? 1.0 : -1.0) *
                              cone_dir(theta * (1.0 + (r.u() < 0.5 ? 1.0 : -1.0) * r.log_u(1e-9, 1e-2)),
                                       r.u(0, 2 * kPi));
      break;
    case kPerpendicular: {
      const double z = L * r.u(0.1, 2.0), psi = r.u(0, 2 * kPi);
      const double R = z * std::min(std::tan(theta), 1e3) * r.log_u(1.0, 1e3) + L * r.u(0, 1);
      k.o = k.apex + z * a + R * radial(psi);
      const dvec3 Y = k.apex + z * (1.0 + 0.01 * r.u(-1, 1)) * a +
                      z * std::tan(theta) * r.u(-1.2, 1.2) * radial(psi + 0.5 * kPi);
      k.d = glm::normalize(Y - k.o);
      break;
    }
    default:
      k.o = k.apex + L * dvec3(r.u(-3, 3), r.u(-3, 3), r.u(-3, 3));
      k.d = r.unit();
      break;
  }
  if (r.u() < 0.1) k.d *= r.log_u(0.1, 10.0);  // dir need not be unit
  const double T = (glm::length(k.o - k.apex) + L) / glm::length(k.d) * t_far;
  const double seg = r.u();
  if (seg < 0.6) {
    k.t_min = 0.0;
    k.t_max = T * r.log_u(0.1, 30.0);
  } else if (seg < 0.8) {
    k.t_min = -T * r.u(0, 2);
    k.t_max = T * r.log_u(0.1, 30.0);
  } else if (seg < 0.9) {
    k.t_min = T * r.u(0, 1);
    k.t_max = k.t_min + T * r.log_u(0.01, 10.0);
  } else if (seg < 0.95) {
    k.t_min = k.t_max = T * r.u(-1, 2);
  } else {
    k.t_min = T * r.u(0, 1);
    k.t_max = k.t_min - T * r.log_u(1e-6, 1.0);  // t_min > t_max: must be rejected
  }
  k.use_cs = r.u() < 0.5;
  return k;
}

Case to_float(const Case& k) {
  auto f = [](double x) { return static_cast<double>(static_cast<float>(x)); };
  auto fv = [&](dvec3 v) { return dvec3(f(v.x), f(v.y), f(v.z)); };
  Case r = k;
  r.o = fv(k.o);
  r.d = fv(k.d);
  r.apex = fv(k.apex);
  r.axis = fv(k.axis);
  r.c = f(k.c);
  r.s = f(k.s);
  r.t_min = f(k.t_min);
  r.t_max = f(k.t_max);
  return r;
}

// ---------------------------------------------------------------------------------------------
// Long-double reference along the ray of a case.

struct Reference {
  LD m[3], d[3], a[3], c, s;

  explicit Reference(const Case& k) {
    const LD an = std::sqrt(LD(k.axis.x) * k.axis.x + LD(k.axis.y) * k.axis.y + LD(k.axis.z) * k.axis.z);
    for (int i = 0; i < 3; ++i) {
      m[i] = LD(k.o[i]) - LD(k.apex[i]);
      d[i] = k.d[i];
      a[i] = LD(k.axis[i]) / an;
    }
    if (k.use_cs) {
      const LD h = std::sqrt(LD(k.c) * k.c + LD(k.s) * k.s);
      c = k.c / h;
      s = k.s / h;
    } else {  // the cone the (rounded) cosine describes
      c = std::clamp(LD(k.c), LD(0), LD(1));
      s = std::sqrt((1 - c) * (1 + c));
    }
  }
  void w_at(LD t, LD w[3]) const {
    for (int i = 0; i < 3; ++i) w[i] = m[i] + t * d[i];
  }
  static void crs(const LD x[3], const LD y[3], LD r[3]) {
    r[0] = x[1] * y[2] - x[2] * y[1];
    r[1] = x[2] * y[0] - x[0] * y[2];
    r[2] = x[0] * y[1] - x[1] * y[0];
  }
  static LD dt(const LD x[3], const LD y[3]) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }
  LD g(LD t) const {
    LD w[3], r[3];
    w_at(t, w);
    crs(w, a, r);
    return s * dt(w, a) - c * std::sqrt(dt(r, r));
  }
  // g'(t), g''(t) (where the ray is off the axis).
  void derivs(LD t, LD& g1, LD& g2) const {
    LD w[3], r[3], rp[3];
    w_at(t, w);
    crs(w, a, r);
    crs(d, a, rp);
    const LD q = std::sqrt(dt(r, r));
    if (q == 0) {
      g1 = s * dt(d, a);
      g2 = 0;
      return;
    }
    const LD q1 = dt(r, rp) / q;
    const LD q2 = std::max(LD(0), dt(rp, rp) - q1 * q1) / q;
    g1 = s * dt(d, a) - c * q1;
    g2 = -c * q2;
  }
  // Maximiser of the concave g on [lo, hi] (golden section to long-double resolution).
  LD argmax(LD lo, LD hi) const {
    const LD r = (std::sqrt(LD(5)) - 1) / 2;
    LD x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    LD g1 = g(x1), g2 = g(x2);
    for (int i = 0; i < 200 && hi - lo > 0; ++i) {
      if (g1 < g2) {
        lo = x1;
        x1 = x2;
        g1 = g2;
        x2 = lo + r * (hi - lo);
        g2 = g(x2);
      } else {
        hi = x2;
        x2 = x1;
        g2 = g1;
        x1 = hi - r * (hi - lo);
        g1 = g(x1);
      }
      if (!(x1 > lo && x1 < hi) || !(x2 > lo && x2 < hi)) break;
    }
    LD best = (lo + hi) / 2, gb = g(best);
    for (LD x : {lo, hi, x1, x2}) {
      if (g(x) > gb) {
        gb = g(x);
        best = x;
      }
    }
    return best;
  }
  // Root of g − level in [lo, hi] with sign(g(lo) − level) ≠ sign(g(hi) − level), by bisection.
  LD bisect(LD lo, LD hi, LD level) const {
    const bool lo_in = g(lo) >= level;
    for (int i = 0; i < 400; ++i) {
      const LD mid = lo + (hi - lo) / 2;
      if (!(mid > lo && mid < hi)) break;
      if ((g(mid) >= level) == lo_in) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return lo + (hi - lo) / 2;
  }
};

// ---------------------------------------------------------------------------------------------
// One ray: reference, kernel, checks.

struct Stats {
  double k_backward = 0;       // max needed δ / (ε S)
  double k_forward = 0;        // max |t − t_ref| |g'| / (ε S) at verified transversal endpoints
  double rel_transversal = 0;  // max |t − t_ref| / S at transversal endpoints with |g'| ≥ γ|d|
  double tangent_len = 0;      // max |L − L_ref| / S over tangent rays
  double tangent_ratio = 0;    // max |L − L_ref| / (4√(δ/κ))
  double ref_agree = 0;        // max |sampled − golden/bisection endpoint| / S
  long endpoints = 0, hits = 0, rays = 0, tangent_rays = 0, sampled_changes = 0;
  void merge(const Stats& o) {
    k_backward = std::max(k_backward, o.k_backward);
    k_forward = std::max(k_forward, o.k_forward);
    rel_transversal = std::max(rel_transversal, o.rel_transversal);
    tangent_len = std::max(tangent_len, o.tangent_len);
    tangent_ratio = std::max(tangent_ratio, o.tangent_ratio);
    ref_agree = std::max(ref_agree, o.ref_agree);
    endpoints += o.endpoints;
    hits += o.hits;
    rays += o.rays;
    tangent_rays += o.tangent_rays;
    sampled_changes += o.sampled_changes;
  }
};

struct Outcome {
  std::vector<std::string> failures;
  Stats stats;
};

template <typename R>
bool run_kernel(const Case& k, double& t0, double& t1) {
  using V = glm::vec<3, R>;
  auto cv = [](dvec3 x) { return V(static_cast<R>(x.x), static_cast<R>(x.y), static_cast<R>(x.z)); };
  R a0 = R(-7), a1 = R(7);
  const bool hit = k.use_cs ? kernels::clip_segment_to_cone_cs(cv(k.o), cv(k.d), R(k.t_min), R(k.t_max),
                                                               cv(k.apex), cv(k.axis), R(k.c), R(k.s), a0, a1)
                            : kernels::clip_segment_to_cone(cv(k.o), cv(k.d), R(k.t_min), R(k.t_max),
                                                            cv(k.apex), cv(k.axis), R(k.c), a0, a1);
  t0 = a0;
  t1 = a1;
  return hit;
}

std::string describe(const Case& k) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "[%s %s] o=(%.17g,%.17g,%.17g) d=(%.17g,%.17g,%.17g) apex=(%.17g,%.17g,%.17g) "
                "axis=(%.17g,%.17g,%.17g) c=%.17g s=%.17g t=[%.17g,%.17g]",
                kKindName[k.kind], k.use_cs ? "cs" : "cos", k.o.x, k.o.y, k.o.z, k.d.x, k.d.y, k.d.z,
                k.apex.x, k.apex.y, k.apex.z, k.axis.x, k.axis.y, k.axis.z, k.c, k.s, k.t_min, k.t_max);
  return buf;
}

constexpr int kSamples = 100000;

template <typename R>
Outcome check_ray(const Case& k) {
  Outcome out;
  Stats& st = out.stats;
  st.rays = 1;
  const double eps = std::is_same_v<R, float> ? kEpsFloat : kEpsDouble;
  auto fail = [&](const std::string& what) { out.failures.push_back(what + "  " + describe(k)); };

  double k0 = 0, k1 = 0;
  const bool hit = run_kernel<R>(k, k0, k1);
  if (!std::isfinite(k0) || !std::isfinite(k1)) fail("non-finite output");
  if (!(k0 <= k1)) fail("t0 > t1");
  if (k.t_min > k.t_max) {
    if (hit) fail("hit on an empty segment (t_min > t_max)");
    return out;
  }
  if (hit && !(k.t_min <= k0 && k1 <= k.t_max)) fail("result outside [t_min, t_max]");
  if (hit) st.hits = 1;

  const Reference ref(k);
  const double dn = glm::length(k.d);
  const double S = glm::length(k.o - k.apex) + std::max(std::abs(k.t_min), std::abs(k.t_max)) * dn;
  const double delta = kK * eps * S;
  const LD tmin = k.t_min, tmax = k.t_max;

  // (b) maximum and level-0 interval by golden section + bisection.
  const LD tp = ref.argmax(tmin, tmax);
  const LD gp = ref.g(tp);
  const bool hit0 = gp >= 0;
  LD r0 = 0, r1 = 0;
  if (hit0) {
    r0 = ref.g(tmin) >= 0 ? tmin : ref.bisect(tmin, tp, 0);
    r1 = ref.g(tmax) >= 0 ? tmax : ref.bisect(tp, tmax, 0);
  }

  // (a) dense sampling in double (in a Gram–Schmidt frame of the axis, a formulation independent
  // of the kernel's) with long-double confirmation and bisection of each membership change.
  if (k.t_max > k.t_min) {
    dvec3 an = glm::normalize(k.axis), e1, e2;
    frame(an, e1, e2);
    const dvec3 md = k.o - k.apex;
    const double mx = glm::dot(md, e1), my = glm::dot(md, e2), mz = glm::dot(md, an);
    const double dx = glm::dot(k.d, e1), dy = glm::dot(k.d, e2), dz = glm::dot(k.d, an);
    const double c = static_cast<double>(ref.c), s = static_cast<double>(ref.s);
    auto inside_d = [&](double t) {
      const double x = mx + t * dx, y = my + t * dy, z = mz + t * dz;
      return s * z >= c * std::sqrt(x * x + y * y);
    };
    const double h = (k.t_max - k.t_min) / (kSamples - 1);
    auto ts = [&](int i) { return i == kSamples - 1 ? k.t_max : k.t_min + h * i; };
    std::vector<int> flips;
    bool prev = inside_d(ts(0));
    for (int i = 1; i < kSamples; ++i) {
      const bool cur = inside_d(ts(i));
      if (cur != prev && flips.size() < 4096) flips.push_back(i);
      prev = cur;
    }
    // Confirm in long double within ±2 samples; de-duplicate brackets.
    std::vector<int> brackets;
    for (int i : flips) {
      for (int j = std::max(1, i - 2); j <= std::min(kSamples - 1, i + 2); ++j) {
        if ((ref.g(ts(j - 1)) >= 0) != (ref.g(ts(j)) >= 0) &&
            std::find(brackets.begin(), brackets.end(), j) == brackets.end()) {
          brackets.push_back(j);
        }
      }
    }
    std::sort(brackets.begin(), brackets.end());
    st.sampled_changes = static_cast<long>(brackets.size());
    if (brackets.size() > 2) fail("reference: more than one inside interval along the line");
    for (std::size_t b = 0; b < brackets.size() && b < 2; ++b) {
      const int j = brackets[b];
      const bool entering = ref.g(ts(j)) >= 0;
      if (brackets.size() == 2 && entering != (b == 0)) fail("reference: inside interval not contiguous");
      const LD e = ref.bisect(ts(j - 1), ts(j), 0);
      if (!hit0) {
        fail("reference: sampling found a crossing, the maximum search none");
        continue;
      }
      const LD rr = entering ? r0 : r1;
      LD g1, g2;
      ref.derivs(rr, g1, g2);
      const double diff = static_cast<double>(std::abs(e - rr));
      const double tol = 1e-12 * S + 1e3 * 5.5e-20 * S / std::max(1e-300, static_cast<double>(std::abs(g1)));
      st.ref_agree = std::max(st.ref_agree, diff / S);
      if (diff > tol)
        fail("reference: sampled and golden-section endpoints disagree by " + std::to_string(diff / S));
    }
    // A chord that (a) can resolve (three samples inside, g there far above the double
    // predicate's rounding) must be found.
    // (Crossings within two samples of the segment's ends are not counted: there the sampled
    // predicate starts or ends on the crossing.)
    if (hit0 && gp > 1e-12 * S) {
      const int inside_samples = static_cast<int>(std::floor(static_cast<double>((r1 - r0) / h)));
      const int expected = (r0 > tmin + 2 * h) + (r1 < tmax - 2 * h);
      const int found = static_cast<int>(
          std::count_if(brackets.begin(), brackets.end(), [](int j) { return j > 2 && j < kSamples - 2; }));
      if (inside_samples >= 3 && found != expected) {
        fail("reference: sampling missed a crossing (" + std::to_string(found) + " vs " +
             std::to_string(expected) + ")");
      }
    }
  }

  // Backward error: the least surface displacement that makes the kernel's answer exact.
  double need = 0;
  if (hit) {
    need = static_cast<double>(std::max(-ref.g(k0), -ref.g(k1)));
    if (k0 > k.t_min) need = std::max(need, static_cast<double>(ref.g(std::min(tp, LD(k0)))));
    if (k1 < k.t_max) need = std::max(need, static_cast<double>(ref.g(std::max(tp, LD(k1)))));
  } else {
    need = std::max(0.0, static_cast<double>(gp));
  }
  st.k_backward = need / (eps * S);
  if (need > delta) {
    fail("backward error " + std::to_string(need / (eps * S)) + " ε S > K = 32 (hit " + std::to_string(hit) +
         ", ref " + std::to_string(hit0) + ")");
  }

  // Forward error at transversal endpoints (where g leaves [−δ, δ] within 2δ/|g'|).
  if (hit && hit0) {
    for (int side = 0; side < 2; ++side) {
      const LD r = side == 0 ? r0 : r1;
      const double kt = side == 0 ? k0 : k1;
      if (!(r > tmin && r < tmax)) continue;
      LD g1, g2;
      ref.derivs(r, g1, g2);
      const LD ag = std::abs(g1);
      if (ag == 0) continue;
      const LD win = 2 * LD(delta) / ag;
      const LD out_t = side == 0 ? r - win : r + win;  // outside the cone
      const LD in_t = side == 0 ? r + win : r - win;
      const bool out_ok = (out_t < tmin || out_t > tmax) || ref.g(out_t) <= -LD(delta);
      const bool in_ok = (in_t < tmin || in_t > tmax) || ref.g(in_t) >= LD(delta);
      if (!out_ok || !in_ok) continue;  // not in the linear regime (near tangency)
      const double err = std::abs(kt - static_cast<double>(r));
      ++st.endpoints;
      st.k_forward = std::max(st.k_forward, err * static_cast<double>(ag) / (eps * S));
      const double gamma = std::is_same_v<R, float> ? 0.1 : 1e-5;
      if (ag >= gamma * dn) st.rel_transversal = std::max(st.rel_transversal, err / S);
      if (err > static_cast<double>(win)) {
        fail("transversal endpoint off by " + std::to_string(err / S) +
             " S > 2δ/|g'| = " + std::to_string(static_cast<double>(win) / S) + " S");
      }
    }
  }

  // Tangent rays: the clipped length, not the (ill-conditioned) endpoints.  The length must lie
  // between those of the reference intervals {g ≥ δ} and {g ≥ −δ} (rounding of t0, t1 aside);
  // for a regular tangency their difference is ≈ 4√(δ/κ), κ = −g'' at the tangent point.
  if (k.kind == kTangent) {
    auto level_length = [&](LD level) -> double {
      if (gp < level) return 0.0;
      const LD a0 = ref.g(tmin) >= level ? tmin : ref.bisect(tmin, tp, level);
      const LD a1 = ref.g(tmax) >= level ? tmax : ref.bisect(tp, tmax, level);
      return static_cast<double>(a1 - a0);
    };
    const double l_in = level_length(LD(delta)), l_out = level_length(-LD(delta));
    const double lr = hit0 ? static_cast<double>(r1 - r0) : 0.0;
    const double lk = hit ? k1 - k0 : 0.0;
    const double slack = 4.0 * eps * S / dn;  // rounding of the two outputs
    st.tangent_rays = 1;
    st.tangent_len = std::abs(lk - lr) / S;
    LD g1, g2;
    ref.derivs(tp, g1, g2);
    if (g2 < 0) st.tangent_ratio = std::abs(lk - lr) / (4.0 * std::sqrt(delta / static_cast<double>(-g2)));
    if (lk < l_in - slack || lk > l_out + slack) {
      fail("tangent length " + std::to_string(lk / S) + " S outside [" + std::to_string(l_in / S) + ", " +
           std::to_string(l_out / S) + "] S");
    }
  }
  return out;
}

std::vector<Case> make_cases(std::uint64_t seed, int n, bool to_f) {
  Rng r(seed);
  std::vector<Case> cases;
  cases.reserve(n);
  for (int i = 0; i < n; ++i) {
    const Case k = make_case(r, i % kKinds);
    cases.push_back(to_f ? to_float(k) : k);
  }
  return cases;
}

template <typename R>
void run_suite(const std::vector<Case>& cases, const char* label) {
  std::vector<Outcome> outcomes(cases.size());
  std::atomic<std::size_t> next{0};
  const unsigned n_threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < n_threads; ++w) {
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < cases.size(); i = next++) outcomes[i] = check_ray<R>(cases[i]);
    });
  }
  for (auto& t : pool) t.join();
  Stats all;
  Stats per_kind[kKinds];
  std::size_t n_fail = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    all.merge(outcomes[i].stats);
    per_kind[cases[i].kind].merge(outcomes[i].stats);
    for (const auto& f : outcomes[i].failures) {
      if (++n_fail <= 20) ADD_FAILURE() << label << " ray " << i << ": " << f;
    }
  }
  EXPECT_EQ(n_fail, 0u) << label << ": failures in total";
  std::printf("%s: %ld rays, %ld hits, %ld checked endpoints, %ld tangent rays, %ld sampled crossings\n",
              label, all.rays, all.hits, all.endpoints, all.tangent_rays, all.sampled_changes);
  std::printf(
      "  max backward error %.3g eps S (bound 32); forward |dt||g'| %.3g eps S; transversal |dt|/S %.3g\n",
      all.k_backward, all.k_forward, all.rel_transversal);
  std::printf("  tangent |dL|/S %.3g (%.3g of 4 sqrt(delta/kappa)); reference agreement %.3g S\n",
              all.tangent_len, all.tangent_ratio, all.ref_agree);
  for (int kd = 0; kd < kKinds; ++kd) {
    std::printf("  %-14s hits %5ld/%5ld  backward %6.3g  forward %6.3g\n", kKindName[kd], per_kind[kd].hits,
                per_kind[kd].rays, per_kind[kd].k_backward, per_kind[kd].k_forward);
  }
}

TEST(Cone, RandomRaysDoubleMatchBruteForce) {
  run_suite<double>(make_cases(0xC0DE5EED, 12000, false), "double");
}

TEST(Cone, RandomRaysFloatMatchBruteForce) { run_suite<float>(make_cases(0xF10A7, 12000, true), "float"); }

// ---------------------------------------------------------------------------------------------
// Analytic special cases.

template <typename R>
struct ConeCase {
  using V = glm::vec<3, R>;
  static bool clip(V o, V d, R tmin, R tmax, V apex, V axis, double theta, R& t0, R& t1) {
    return kernels::clip_segment_to_cone_cs(o, d, tmin, tmax, apex, axis, R(std::cos(theta)),
                                            R(std::sin(theta)), t0, t1);
  }
};

// Tolerance of each endpoint: 2δ/|g'| with δ = K ε S (file comment), g' = d·∇g there from the
// geometry (at the apex, the one-sided slope on the inside).
template <typename R>
void analytic_cases(double eps) {
  using V = glm::vec<3, R>;
  using C = ConeCase<R>;
  auto tol = [&](V o, V d, R tmin, R tmax, V apex, double gprime) {
    const double S =
        glm::length(dvec3(o - apex)) + std::max(std::abs(tmin), std::abs(tmax)) * glm::length(dvec3(d));
    return 2.0 * kK * eps * S / gprime;
  };
  R t0 = 0, t1 = 0;
  const double th = 0.37;  // ≈ 21.2°
  const V apex(R(0.3), R(-1.1), R(2.0));
  const V ax(R(0), R(0), R(1));
  // ⊥ the axis at depth z, lateral distance R from it, heading for the axis: chord R ± z tan θ,
  // crossed at g' = cos θ.
  for (double z : {0.5, 3.0, 40.0}) {
    const double Rd = 100.0;
    const V o = apex + V(R(Rd), R(0), R(z)), d(R(-1), R(0), R(0));
    ASSERT_TRUE(C::clip(o, d, R(0), R(300), apex, ax, th, t0, t1));
    EXPECT_NEAR(t0, Rd - z * std::tan(th), tol(o, d, R(0), R(300), apex, std::cos(th)));
    EXPECT_NEAR(t1, Rd + z * std::tan(th), tol(o, d, R(0), R(300), apex, std::cos(th)));
  }
  // Inside, looking along the axis: the whole segment; looking back: it leaves at the apex
  // (one-sided slope g' = −sin θ).
  const V inside = apex + V(R(0.1), R(0), R(5));
  ASSERT_TRUE(C::clip(inside, ax, R(0), R(50), apex, ax, th, t0, t1));
  EXPECT_EQ(t0, R(0));
  EXPECT_EQ(t1, R(50));
  const V on_axis = apex + V(R(0), R(0), R(5));
  ASSERT_TRUE(C::clip(on_axis, -ax, R(-3), R(50), apex, ax, th, t0, t1));
  EXPECT_EQ(t0, R(-3));
  EXPECT_NEAR(t1, 5.0, tol(on_axis, -ax, R(-3), R(50), apex, std::sin(th)));
  // From behind the apex along the axis: enters at the apex; the back nappe is not lit.
  const V behind = apex - V(R(0), R(0), R(4));
  ASSERT_TRUE(C::clip(behind, ax, R(0), R(10), apex, ax, th, t0, t1));
  EXPECT_NEAR(t0, 4.0, tol(behind, ax, R(0), R(10), apex, std::sin(th)));
  EXPECT_EQ(t1, R(10));
  // A chord of the back nappe only: empty.
  EXPECT_FALSE(
      C::clip(apex + V(R(100), R(0), R(-3)), V(R(-1), R(0), R(0)), R(0), R(1000), apex, ax, th, t0, t1));
  EXPECT_EQ(t0, R(0));
  EXPECT_EQ(t1, R(0));
  // Through the apex from the back nappe into the forward cone, direction 0.2 rad off the axis:
  // g' = sin(θ − 0.2) on the inside.
  const V dir = glm::normalize(V(R(std::sin(0.2)), R(0), R(std::cos(0.2))));
  const V thru = apex - R(7) * dir;
  ASSERT_TRUE(C::clip(thru, dir, R(0), R(20), apex, ax, th, t0, t1));
  EXPECT_NEAR(t0, 7.0, tol(thru, dir, R(0), R(20), apex, std::sin(th - 0.2)));
  EXPECT_EQ(t1, R(20));
  // Parallel to a generator at θ = 45° (A = 0, the linear case): o = apex + (−1, 0, 0),
  // d = (1, 0, 1)/√2, so x − apex = (t/√2 − 1, 0, t/√2): inside iff |t/√2 − 1| ≤ t/√2 ⟺ t ≥ 1/√2,
  // entering through the opposite generator at right angles (g' = 1); the far end is open.
  const double q45 = 0.25 * kPi;
  const V g45 = V(R(std::sqrt(0.5)), R(0), R(std::sqrt(0.5)));
  const V par = apex + V(R(-1), R(0), R(0));
  ASSERT_TRUE(C::clip(par, g45, R(0), R(100), apex, ax, q45, t0, t1));
  EXPECT_NEAR(t0, std::sqrt(0.5), tol(par, g45, R(0), R(100), apex, 1.0));
  EXPECT_EQ(t1, R(100));
  // Same line from the other side of the generator: never inside.
  EXPECT_FALSE(C::clip(apex + V(R(1), R(0), R(0)), g45, R(0), R(1e6), apex, ax, q45, t0, t1));
  // Origin at the apex.
  ASSERT_TRUE(C::clip(apex, dir, R(-5), R(5), apex, ax, th, t0, t1));
  EXPECT_EQ(t0, R(0));
  EXPECT_EQ(t1, R(5));
  ASSERT_TRUE(C::clip(apex, -dir, R(-5), R(5), apex, ax, th, t0, t1));
  EXPECT_EQ(t0, R(-5));
  EXPECT_EQ(t1, R(0));
  EXPECT_FALSE(C::clip(apex, V(R(1), R(0), R(0)), R(-5), R(5), apex, ax, th, t0, t1));
  // Half-space limit θ = 90°: the plane z = apex.z, crossed at g' = d_z = 2/3.
  const V hs = apex + V(R(3), R(1), R(-2)), dh = glm::normalize(V(R(1), R(2), R(2)));
  ASSERT_TRUE(C::clip(hs, dh, R(0), R(10), apex, ax, 0.5 * kPi, t0, t1));
  EXPECT_NEAR(t0, 3.0, tol(hs, dh, R(0), R(10), apex, 2.0 / 3.0));
  EXPECT_EQ(t1, R(10));
}

TEST(Cone, AnalyticCasesDouble) { analytic_cases<double>(kEpsDouble); }
TEST(Cone, AnalyticCasesFloat) { analytic_cases<float>(kEpsFloat); }

// Narrow cones and the cos-only API: at 0.01° cos θ rounds to exactly 1 in float, so the cone
// the cosine describes is a line (trap 5 of cone.h); with sin θ given it is resolved.
TEST(Cone, NarrowConeNeedsSineInFloat) {
  const double th = 0.01 * kDeg;
  const vec3 apex(0.0f), ax(0.0f, 0.0f, 1.0f);
  const float c = static_cast<float>(std::cos(th)), s = static_cast<float>(std::sin(th));
  EXPECT_EQ(c, 1.0f);
  float t0 = 0, t1 = 0;
  // Heading ⊥ the axis at depth 1000: chord 2·1000·tan θ ≈ 0.349 about t = 10.
  const vec3 o(10.0f, 0.0f, 1000.0f), d(-1.0f, 0.0f, 0.0f);
  ASSERT_TRUE(kernels::clip_segment_to_cone_cs(o, d, 0.0f, 100.0f, apex, ax, c, s, t0, t1));
  const double delta = kK * kEpsFloat * (glm::length(o - apex) + 100.0);  // ≈ 2e-3: 2δ/|g'| per end
  EXPECT_NEAR(t1 - t0, 2000.0 * std::tan(th), 4.0 * delta);
  EXPECT_FALSE(kernels::clip_segment_to_cone(o, d, 0.0f, 100.0f, apex, ax, c, t0, t1) && t1 > t0);
  EXPECT_TRUE(kernels::inside_cone_cs(vec3(0.15f, 0.0f, 1000.0f), apex, ax, c, s));
  EXPECT_FALSE(kernels::inside_cone_cs(vec3(0.2f, 0.0f, 1000.0f), apex, ax, c, s));
}

// inside_cone against the definition dot(x − apex, axis) ≥ |x − apex| cos θ in long double,
// away from the surface (|g| > 64 ε |w|), and against the sign of the clipped interval.
TEST(Cone, InsideConeMatchesDefinition) {
  Rng r(77);
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const double theta = r.log_u(0.01 * kDeg, 89.9 * kDeg);
    const dvec3 apex = r.u(0, 10) * r.unit(), ax = r.unit();
    const dvec3 x = apex + r.log_u(1e-3, 1e3) * r.unit() + r.u(0, 5) * ax;
    const LD c = std::cos(LD(theta));
    LD w[3], a[3];
    for (int j = 0; j < 3; ++j) {
      w[j] = LD(x[j]) - LD(apex[j]);
      a[j] = ax[j];
    }
    const LD wn = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    const LD margin = (w[0] * a[0] + w[1] * a[1] + w[2] * a[2]) - wn * c;  // = |w| (cos φ − cos θ)
    // Near the surface margin ≈ sin θ × distance, and inside_cone's g is good to ~4ε|w| in distance.
    if (std::abs(static_cast<double>(margin)) < 64 * kEpsDouble * static_cast<double>(wn) * std::sin(theta))
      continue;
    ++checked;
    const bool want = margin >= 0;
    EXPECT_EQ(kernels::inside_cone_cs(x, apex, ax, std::cos(theta), std::sin(theta)), want) << i;
    EXPECT_EQ(kernels::inside_cone(x, apex, ax, std::cos(theta)), want) << i;
  }
  EXPECT_GT(checked, 150000);
}

// Finite, ordered output for arbitrary finite input: random exponents over the whole range,
// zero and non-unit vectors, out-of-range cosines, t_min > t_max.
template <typename R>
void garbage_inputs() {
  using V = glm::vec<3, R>;
  Rng r(4242);
  const int emax = std::numeric_limits<R>::max_exponent - 2;
  auto any = [&]() -> R {
    const double p = r.u();
    if (p < 0.1) return R(0);
    if (p < 0.2) return R(r.u() < 0.5 ? 1 : -1);
    const R v = std::ldexp(R(r.u(0.5, 1.0)), static_cast<int>(r.u(-emax, emax)));
    return r.u() < 0.5 ? -v : v;
  };
  auto vec = [&]() { return V(any(), any(), any()); };
  for (int i = 0; i < 200000; ++i) {
    const V o = vec(), d = vec(), apex = vec(), ax = vec();
    const R c = r.u() < 0.5 ? any() : R(r.u(-0.5, 1.5)), s = r.u() < 0.5 ? any() : R(r.u(-0.5, 1.5));
    R tmin = any(), tmax = any();
    if (r.u() < 0.5 && tmin > tmax) std::swap(tmin, tmax);
    R t0 = R(-3), t1 = R(3);
    const bool hit = r.u() < 0.5 ? kernels::clip_segment_to_cone_cs(o, d, tmin, tmax, apex, ax, c, s, t0, t1)
                                 : kernels::clip_segment_to_cone(o, d, tmin, tmax, apex, ax, c, t0, t1);
    ASSERT_TRUE(std::isfinite(t0) && std::isfinite(t1)) << i;
    ASSERT_LE(t0, t1) << i;
    if (tmin <= tmax) {
      ASSERT_GE(t0, tmin) << i;
      ASSERT_LE(t1, tmax) << i;
    } else {
      ASSERT_FALSE(hit) << i;
    }
  }
}

TEST(Cone, FiniteOrderedForAnyFiniteInputDouble) { garbage_inputs<double>(); }
TEST(Cone, FiniteOrderedForAnyFiniteInputFloat) { garbage_inputs<float>(); }

}  // namespace
}  // namespace media
