// SPDX-License-Identifier: Apache-2.0
// Reference quadrature in double (docs/design.md §4.5) and composite Newton–Cotes rules used by the
// spotlight's custom falloff (docs/design.md §4.4).
//
// Every closed form and every LUT of polyvol is tested against gauss_kronrod / tanh_sinh; the
// Newton–Cotes rules are the quality knob of the custom spotlight integral, so their a-priori error
// bounds and the panel counts that meet a tolerance are part of the API.
//
// Header-only, standard library plus media/errors.h.  Bad parameters throw media::ValidationError
// (an std::invalid_argument) whose message names the function, the parameter and the value, e.g.
// "simpson.panels = 0: must be >= 1".
#ifndef MEDIA_QUADRATURE_H
#define MEDIA_QUADRATURE_H

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "errors.h"

namespace media::quad {

// value: the estimate of ∫_a^b f; error: an estimate of |value − ∫_a^b f| that is meant to be an
// upper bound (pessimistic by design); evaluations: calls of f; converged: error <= the requested
// tolerance.  A non-finite integrand value anywhere gives value = NaN, error = +inf,
// converged = false.
struct Result {
  double value;
  double error;
  int evaluations;
  bool converged;
};

namespace detail {

// ---- Gauss–Kronrod 7–15 on [−1, 1] ---------------------------------------------------------------
//
// G7 nodes are the zeros of the Legendre polynomial P7; the 8 Kronrod nodes are the zeros of the
// Stieltjes polynomial E8 (even, monic, ∫ P7 E8 x^k dx = 0 for k < 8).  With both node sets the
// 15 weights make the rule exact for polynomials of degree 3·7 + 1 = 22 (23 by parity), G7 alone
// for degree 13.  The values below were derived (not copied) with 50-digit arithmetic: E8 from the
// orthogonality conditions, its roots, then the weights from the moment equations
// Σ w_i x_i^k = ∫_{−1}^{1} x^k dx for k < 15; the degree-22 moment residual was 3e-51 and the
// degree-24 residual 5.7e-9 (so the rule is not exact beyond its degree, as it must be).
// Order: descending node; index 7 is the centre.  Odd indices (1, 3, 5) are the G7 nodes.
inline constexpr double kronrod15_x[8] = {
    0.991455371120812639206854697526328517, 0.949107912342758524526189684047851262,
    0.864864423359769072789712788640926201, 0.741531185599394439863864773280788407,
    0.586087235467691130294144838258729598, 0.405845151377397166906606412076961463,
    0.207784955007898467600689403773244913, 0.0};
inline constexpr double kronrod15_w[8] = {
    0.022935322010529224963732008058969592, 0.0630920926299785532907006631892042867,
    0.104790010322250183839876322541518017, 0.14065325971552591874518959051023792,
    0.169004726639267902826583426598550284, 0.190350578064785409913256402421013683,
    0.204432940075298892414161999234649085, 0.209482141084727828012999174891714264};
// G7 weights for the nodes kronrod15_x[1], [3], [5], [7].
inline constexpr double gauss7_w[4] = {
    0.129484966168869693270611432679082018, 0.279705391489276667901467771423779582,
    0.381830050505118944950369775488975134, 0.417959183673469387755102040816326531};

// Neumaier's compensated sum: the error of a sum of N terms stays O(eps · Σ|x_i|) instead of
// O(N · eps · Σ|x_i|), which matters for float Newton–Cotes with many panels and for the long
// tanh-sinh sums.  Templated on the scalar so the float rules accumulate in float.
template <class Real>
struct CompensatedSum {
  Real sum = Real(0);
  Real carry = Real(0);
  void add(Real x) {
    using std::abs;
    Real t = sum + x;
    if (abs(sum) >= abs(x)) {
      carry += (sum - t) + x;
    } else {
      carry += (x - t) + sum;
    }
    sum = t;
  }
  Real value() const { return sum + carry; }
};

// One K15 application on [lo, hi] (lo < hi), with QUADPACK's (Piessens et al. 1983, QK15) error
// estimate:
//   raw = |K15 − G7|; resasc ≈ ∫|f − mean f|; err = resasc · min(1, (200 raw / resasc)^{3/2}),
// which is ~raw^{3/2}-scaled because |K15 − G7| mostly measures the G7 error, far larger than the
// K15 error once the integrand is resolved.  The estimate is floored at 50 eps ∫|f| (resabs), the
// rounding level of the 15-term sum; `floored` records that the floor was active, i.e. bisecting
// this interval cannot lower its estimate.
struct Segment {
  double lo, hi, value, error;
  bool floored;
};

// The K15 estimate, its G7-based error model and the rounding floor from the 15 values on an
// interval of half-width `half`: fc at the centre, f1[j·stride] / f2[j·stride] at centre ∓ half·x_j
// (stride: the layout of gauss_kronrod_n's components).  Returns whether the error sits on the
// floor.  One formula for the scalar and the vector rule.
inline bool kronrod15_rule(double fc, const double* f1, const double* f2, std::size_t stride, double half,
                           double& value, double& error) {
  double resg = fc * gauss7_w[3];
  double resk = fc * kronrod15_w[7];
  double resabs = std::abs(resk);
  for (std::size_t j = 0; j < 7; ++j) {
    const double a1 = f1[j * stride], a2 = f2[j * stride];
    resk += kronrod15_w[j] * (a1 + a2);
    resabs += kronrod15_w[j] * (std::abs(a1) + std::abs(a2));
    if (j % 2 == 1) resg += gauss7_w[j / 2] * (a1 + a2);
  }
  const double mean = 0.5 * resk;
  double resasc = kronrod15_w[7] * std::abs(fc - mean);
  for (std::size_t j = 0; j < 7; ++j) {
    resasc += kronrod15_w[j] * (std::abs(f1[j * stride] - mean) + std::abs(f2[j * stride] - mean));
  }
  const double scale = std::abs(half);
  resasc *= scale;
  resabs *= scale;
  double err = std::abs((resk - resg) * half);
  if (resasc != 0.0 && err != 0.0) err = resasc * std::min(1.0, std::pow(200.0 * err / resasc, 1.5));
  const double floor = 50.0 * DBL_EPSILON * resabs;
  const bool floored = !(err > floor);
  value = resk * half;
  error = floored ? floor : err;
  return floored;
}

template <class G>
Segment kronrod15(G& g, double lo, double hi) {
  const double centre = 0.5 * lo + 0.5 * hi;
  const double half = 0.5 * hi - 0.5 * lo;
  double fv1[7], fv2[7];
  const double fc = g(centre);
  for (int j = 0; j < 7; ++j) {
    const double dx = half * kronrod15_x[j];
    fv1[j] = g(centre - dx);
    fv2[j] = g(centre + dx);
  }
  Segment s{lo, hi, 0.0, 0.0, false};
  s.floored = kronrod15_rule(fc, fv1, fv2, 1, half, s.value, s.error);
  return s;
}

inline void check_bound(const char* field, double v) {
  if (std::isnan(v)) fail(field, v, "must not be NaN");
}
inline void check_finite_bound(const char* field, double v) {
  if (!std::isfinite(v)) fail(field, v, "must be finite");
}
// Orders the limits a <= b and returns the integral's sign: -1 when they were swapped.
inline double ascending(double& a, double& b) {
  if (!(a > b)) return 1.0;
  std::swap(a, b);
  return -1.0;
}
inline void check_tolerances(const char* func, double rel_tol, double abs_tol) {
  const std::string f(func);
  if (!(rel_tol >= 0.0) || !std::isfinite(rel_tol)) fail(f + ".rel_tol", rel_tol, "must be finite and >= 0");
  if (!(abs_tol >= 0.0) || !std::isfinite(abs_tol)) fail(f + ".abs_tol", abs_tol, "must be finite and >= 0");
  if (rel_tol == 0.0 && abs_tol == 0.0) {
    fail(f + ".rel_tol", rel_tol, "rel_tol and abs_tol must not both be 0");
  }
}
template <class Real>
void check_nc_input(const char* func, Real a, Real b, int panels) {
  using std::isfinite;
  const std::string f(func);
  if (!isfinite(a)) fail(f + ".a", static_cast<double>(a), "must be finite");
  if (!isfinite(b)) fail(f + ".b", static_cast<double>(b), "must be finite");
  if (panels < 1) fail(f + ".panels", static_cast<double>(panels), "must be >= 1");
}
inline void check_bound_input(const char* func, double a, double b, int panels, double max_abs_d,
                              const char* d_name) {
  check_nc_input(func, a, b, panels);
  const std::string f(func);
  if (!(max_abs_d >= 0.0)) fail(f + "." + d_name, max_abs_d, "must be >= 0 (a bound on |f^(k)|)");
}

}  // namespace detail

// ---- Adaptive Gauss–Kronrod ---------------------------------------------------------------------
//
// ∫_a^b f(x) dx by globally adaptive G7–K15 (QUADPACK QAG without extrapolation): keep a max-heap
// of subintervals keyed by error estimate, bisect the worst one, stop when the summed estimate is
// <= max(abs_tol, rel_tol·|value|) (converged) or when max_intervals subintervals exist
// (converged = false).  max_intervals = 1 is a single K15 rule (exact for degree <= 22).
//
// Infinite bounds are mapped to [0, 1) or (−1, 1), where the integrand stays bounded for any f that
// decays at least like 1/x²:
//   [a, ∞):  x = a + t/(1−t),        dx = dt/(1−t)²
//   (−∞, b]: x = b − t/(1−t),        dx = dt/(1−t)²
//   (−∞, ∞): x = t/((1−t)(1+t)),     dx = (1+t²)/((1−t)(1+t))² dt
// (1−t and 1+t are exact in double for t in [½, 1] and [−1, −½], so no digits are lost near the
// point at infinity).  The nodes of K15 are interior, so t = ±1 is never evaluated; a point that
// still rounds onto t = ±1 contributes 0 (the limit of an integrable f·dx/dt).  a > b flips the
// sign; a == b gives 0.
//
// Limits: the per-interval floor 50 eps ∫|f| means a request below ~50 eps ∫|f| / |∫f| (strongly
// oscillating or cancelling integrands) cannot be met; once every interval sits on its floor (or
// is too narrow to bisect) the routine returns with converged = false instead of looping.
// Integrable endpoint singularities converge by bisection, but tanh_sinh is far cheaper for them.
template <class F>
Result gauss_kronrod(F&& f, double a, double b, double rel_tol = 1e-13, double abs_tol = 0.0,
                     int max_intervals = 4000) {
  detail::check_bound("gauss_kronrod.a", a);
  detail::check_bound("gauss_kronrod.b", b);
  detail::check_tolerances("gauss_kronrod", rel_tol, abs_tol);
  if (max_intervals < 1) {
    fail("gauss_kronrod.max_intervals", static_cast<double>(max_intervals), "must be >= 1");
  }
  if (a == b) return {0.0, 0.0, 0, true};
  const double sign = detail::ascending(a, b);

  bool bad = false;  // a non-finite integrand value was seen
  int evaluations = 0;
  const bool lo_inf = std::isinf(a), hi_inf = std::isinf(b);
  auto g = [&](double t) -> double {
    ++evaluations;
    double x, jac;
    if (lo_inf && hi_inf) {
      const double p = (1.0 - t) * (1.0 + t);
      if (!(p > 0.0)) return 0.0;
      x = t / p;
      jac = (1.0 + t * t) / (p * p);
    } else if (hi_inf) {
      const double q = 1.0 - t;
      if (!(q > 0.0)) return 0.0;
      x = a + t / q;
      jac = 1.0 / (q * q);
    } else if (lo_inf) {
      const double q = 1.0 - t;
      if (!(q > 0.0)) return 0.0;
      x = b - t / q;
      jac = 1.0 / (q * q);
    } else {
      x = t;
      jac = 1.0;
    }
    const double fx = static_cast<double>(f(x));
    if (!std::isfinite(fx)) bad = true;
    return fx * jac;
  };
  // Integration variable range: [a, b] itself, or t in [0, 1] / [−1, 1] for the maps above.
  const bool mapped = lo_inf || hi_inf;
  const double t_lo = mapped ? (lo_inf && hi_inf ? -1.0 : 0.0) : a;
  const double t_hi = mapped ? 1.0 : b;

  auto by_error = [](const detail::Segment& x, const detail::Segment& y) { return x.error < y.error; };
  std::vector<detail::Segment> heap;  // intervals that bisection can still improve
  std::vector<detail::Segment> done;  // on their rounding floor, or too narrow to bisect
  auto add = [&](const detail::Segment& s) {
    const double mid = 0.5 * s.lo + 0.5 * s.hi;
    if (s.floored || !(s.lo < mid && mid < s.hi) ||
        (s.hi - s.lo) <= 128.0 * DBL_EPSILON * std::max(std::abs(s.lo), std::abs(s.hi))) {
      done.push_back(s);
    } else {
      heap.push_back(s);
      std::push_heap(heap.begin(), heap.end(), by_error);
    }
  };
  auto fail_nan = [&]() {
    return Result{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                  evaluations, false};
  };
  // Totals are re-summed from the segments after every bisection (compensated, O(n)); running
  // sums with subtraction would drift by more than the tolerances asked for near convergence.
  auto totals = [&](double& value, double& error) {
    detail::CompensatedSum<double> v, e;
    for (const auto& s : heap) v.add(s.value), e.add(s.error);
    for (const auto& s : done) v.add(s.value), e.add(s.error);
    value = v.value();
    error = e.value();
  };

  add(detail::kronrod15(g, t_lo, t_hi));
  if (bad) return fail_nan();
  int intervals = 1;
  double value = 0.0, error = 0.0;
  totals(value, error);
  while (error > std::max(abs_tol, rel_tol * std::abs(value)) && intervals < max_intervals &&
         !heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), by_error);
    const detail::Segment s = heap.back();
    heap.pop_back();
    const double mid = 0.5 * s.lo + 0.5 * s.hi;
    add(detail::kronrod15(g, s.lo, mid));
    add(detail::kronrod15(g, mid, s.hi));
    if (bad) return fail_nan();
    ++intervals;
    totals(value, error);
  }
  if (!std::isfinite(value) || !std::isfinite(error)) return fail_nan();
  return {sign * value, error, evaluations, error <= std::max(abs_tol, rel_tol * std::abs(value))};
}

// ---- Adaptive Gauss–Kronrod of a vector-valued integrand, one shared subdivision ----------------
//
// gauss_kronrod_n(f, n, points, rel_tol, abs_tol, max_intervals, value, error) integrates the n
// components of f over [points.front(), points.back()] at once — the breakpoints, finite and
// non-decreasing, give the first intervals (equal neighbours are skipped) — where f(x, out) writes
// f_0(x) … f_{n−1}(x) to out[0..n).
// For integrands that share their expensive part (MediumLut::build: one exponential and the phase
// terms feed every layer and term of a texel) this evaluates it once per node instead of once per
// component.  Every component gets the same K15 estimate and the same error model per interval as
// gauss_kronrod; the interval bisected next is the one with the largest error relative to its
// component's current tolerance, max_k err_k / max(abs_tol, rel_tol |V_k|); the rule stops when
// every component meets  E_k ≤ max(abs_tol, rel_tol |V_k|)  (V_k, E_k: the sums over the
// intervals), or when no interval can improve, or at max_intervals.  A component's result is
// therefore at least as well converged as gauss_kronrod alone would leave it (the shared
// subdivision is a refinement of what that component needs), not bit-identical to it.
// value[k], error[k] (error may be null) receive V_k and E_k.  Returns whether every component
// converged; a non-finite value anywhere gives NaN values, +inf errors and false.  Bad arguments
// (n < 1, fewer than 2 points, a point NaN or infinite or below its predecessor, tolerances as
// gauss_kronrod) throw media::ValidationError naming the field.  max_intervals counts the
// bisections plus the first intervals.
template <class F>
bool gauss_kronrod_n(F&& f, int n, std::span<const double> points, double rel_tol, double abs_tol,
                     int max_intervals, double* value, double* error = nullptr) {
  if (n < 1) fail("gauss_kronrod_n.n", static_cast<double>(n), "must be >= 1");
  if (points.size() < 2) fail("gauss_kronrod_n.points.size", static_cast<double>(points.size()), "must be >= 2");
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto field = [i] { return "gauss_kronrod_n.points[" + std::to_string(i) + "]"; };
    if (!std::isfinite(points[i])) fail(field(), points[i], "must be finite");
    if (i > 0 && points[i] < points[i - 1]) fail(field(), points[i], "must be >= the point before it");
  }
  detail::check_tolerances("gauss_kronrod_n", rel_tol, abs_tol);
  if (max_intervals < 1) fail("gauss_kronrod_n.max_intervals", static_cast<double>(max_intervals), "must be >= 1");
  const std::size_t un = static_cast<std::size_t>(n);
  auto finish = [&](const double* v, const double* e, bool ok) {
    for (std::size_t k = 0; k < un; ++k) {
      value[k] = v[k];
      if (error) error[k] = e[k];
    }
    return ok;
  };
  // Per interval: [lo, hi], then n values, n errors and a floored flag per component.
  struct Interval {
    double lo, hi, key;
    std::size_t slot;  // index of its values/errors in the flat arrays
  };
  std::vector<double> vals, errs;
  std::vector<char> floored;
  std::vector<std::size_t> free_slots;
  std::vector<double> fc(un), f1(7 * un), f2(7 * un);
  bool bad = false;
  auto eval = [&](double x, double* out) {
    f(x, out);
    for (std::size_t k = 0; k < un; ++k) {
      if (!std::isfinite(out[k])) bad = true;
    }
  };
  // K15 on [lo, hi] for every component (the arithmetic of detail::kronrod15, per component).
  auto kronrod = [&](double lo, double hi) -> std::size_t {
    std::size_t slot;
    if (!free_slots.empty()) {
      slot = free_slots.back();
      free_slots.pop_back();
    } else {
      slot = floored.size();
      vals.resize(vals.size() + un);
      errs.resize(errs.size() + un);
      floored.resize(floored.size() + 1);
    }
    const double centre = 0.5 * lo + 0.5 * hi, half_width = 0.5 * hi - 0.5 * lo;
    eval(centre, fc.data());
    for (int j = 0; j < 7; ++j) {
      const double dx = half_width * detail::kronrod15_x[j];
      eval(centre - dx, &f1[static_cast<std::size_t>(j) * un]);
      eval(centre + dx, &f2[static_cast<std::size_t>(j) * un]);
    }
    bool all_floored = true;
    for (std::size_t k = 0; k < un; ++k) {
      if (!detail::kronrod15_rule(fc[k], &f1[k], &f2[k], un, half_width, vals[slot * un + k], errs[slot * un + k])) {
        all_floored = false;
      }
    }
    floored[slot] = all_floored;
    return slot;
  };
  std::vector<double> total_v(un), total_e(un);
  std::vector<Interval> heap, done;
  auto by_key = [](const Interval& x, const Interval& y) { return x.key < y.key; };
  auto tol = [&](std::size_t k) { return std::max(abs_tol, rel_tol * std::abs(total_v[k])); };
  auto totals = [&]() {
    for (std::size_t k = 0; k < un; ++k) {
      detail::CompensatedSum<double> v, e;
      for (const auto& s : heap) v.add(vals[s.slot * un + k]), e.add(errs[s.slot * un + k]);
      for (const auto& s : done) v.add(vals[s.slot * un + k]), e.add(errs[s.slot * un + k]);
      total_v[k] = v.value();
      total_e[k] = e.value();
    }
  };
  auto key_of = [&](std::size_t slot) {
    double key = 0.0;
    for (std::size_t k = 0; k < un; ++k) key = std::max(key, errs[slot * un + k] / tol(k));
    return key;
  };
  auto add = [&](double lo, double hi, std::size_t slot) {
    const double mid = 0.5 * lo + 0.5 * hi;
    const Interval s{lo, hi, key_of(slot), slot};
    if (floored[slot] || !(lo < mid && mid < hi) ||
        (hi - lo) <= 128.0 * DBL_EPSILON * std::max(std::abs(lo), std::abs(hi))) {
      done.push_back(s);
    } else {
      heap.push_back(s);
      std::push_heap(heap.begin(), heap.end(), by_key);
    }
  };
  auto converged = [&]() {
    for (std::size_t k = 0; k < un; ++k) {
      if (total_e[k] > tol(k)) return false;
    }
    return true;
  };
  auto fail_nan = [&]() {
    std::vector<double> nan(un, std::numeric_limits<double>::quiet_NaN()),
        inf(un, std::numeric_limits<double>::infinity());
    return finish(nan.data(), inf.data(), false);
  };

  int intervals = 0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    if (!(points[i + 1] > points[i])) continue;
    add(points[i], points[i + 1], kronrod(points[i], points[i + 1]));
    if (bad) return fail_nan();
    ++intervals;
  }
  totals();
  // The first intervals were keyed before any total existed: key them against the totals.
  for (Interval& s : heap) s.key = key_of(s.slot);
  std::make_heap(heap.begin(), heap.end(), by_key);
  while (!converged() && intervals < max_intervals && !heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), by_key);
    const Interval s = heap.back();
    heap.pop_back();
    free_slots.push_back(s.slot);
    const double mid = 0.5 * s.lo + 0.5 * s.hi;
    // The left half may reuse the parent's slot: the parent's numbers are no longer needed.
    const std::size_t left = kronrod(s.lo, mid);
    add(s.lo, mid, left);
    const std::size_t right = kronrod(mid, s.hi);
    add(mid, s.hi, right);
    if (bad) return fail_nan();
    ++intervals;
    totals();
  }
  for (std::size_t k = 0; k < un; ++k) {
    if (!std::isfinite(total_v[k]) || !std::isfinite(total_e[k])) return fail_nan();
  }
  return finish(total_v.data(), total_e.data(), converged());
}

// ---- Tanh-sinh (double-exponential) quadrature ----------------------------------------------------
//
// Takahasi & Mori (1974).  With c = (a+b)/2, r = (b−a)/2 and u(t) = (π/2) sinh t,
//   x(t) = c + r tanh u,   ∫_a^b f dx = ∫_{−∞}^{∞} f(x(t)) x'(t) dt,   x'(t) = r (π/2) cosh t / cosh² u,
// and the trapezoid rule in t with step h converges like exp(−c/h) even when f has integrable
// algebraic or logarithmic endpoint singularities, because x'(t) decays doubly exponentially.
// Level 0 uses h = 1; each level halves h and adds only the new (odd) nodes; level l is accepted
// when l >= 2 and |S_l − S_{l−1}| + 2 eps ∫|f| <= max(abs_tol, rel_tol·|S_l|).  Since S_l's own
// error is ~|S_l − S_{l−1}|², the reported error is a pessimistic bound.
//
// Endpoint precision: near b, x = b − δ with δ = r (1 − tanh u) = 2r e/(1+e), e = exp(−2u), and
// symmetrically x = a + δ near a; δ is computed directly (never as the difference of two numbers
// close to b) and the weight as x' = r (π/2) cosh t · 4e/(1+e)², which neither overflows nor
// cancels.  The t-range ends where δ < DBL_MIN, so truncation costs ∫ over a DBL_MIN-wide end strip
// (for x^{−α}: DBL_MIN^{1−α}/(1−α), negligible unless α is within ~0.03 of 1).
// f may be called as f(x) or, if it accepts three doubles, as f(x, x − a, b − x) with both
// distances computed exactly from δ: use that form when f is singular at an endpoint that is not 0,
// e.g. 1/sqrt(x − 1) on [1, 2], where x itself cannot resolve distances below ulp(1).  With f(x)
// only, nodes whose x rounds onto a or b are skipped, so f never sees x = a or x = b; but such an f
// (e.g. 1/sqrt(x − 1) written in x) sees distances quantised to ulp(b), loses ~1e-8 of the integral
// of a 1/sqrt singularity, and neither the levels nor the error estimate can recover that.
// Cost: ~2·6/h evaluations at level l (h = 2^−l, |t| <= ~6); smooth or x^α-singular integrands
// typically stop at level 2–3 (< 200 evaluations).
// Bounds must be finite (map infinite ranges first, or use gauss_kronrod); a > b flips the sign.
// max_levels in [2, 30] (level 2 is the first that may be accepted; 30 is far past the ~1e-16
// resolution of h = 2^−30 and would take ~2^34 evaluations).  The estimate includes 2 eps ∫|f| for
// rounding, so rel_tol below ~2 eps ∫|f| / |∫f| cannot be met (converged = false at max_levels).
template <class F>
Result tanh_sinh(F&& f, double a, double b, double rel_tol = 1e-13, double abs_tol = 0.0,
                 int max_levels = 12) {
  detail::check_finite_bound("tanh_sinh.a", a);
  detail::check_finite_bound("tanh_sinh.b", b);
  detail::check_tolerances("tanh_sinh", rel_tol, abs_tol);
  if (max_levels < 2 || max_levels > 30) {
    fail("tanh_sinh.max_levels", static_cast<double>(max_levels), "must lie in [2, 30]");
  }
  if (a == b) return {0.0, 0.0, 0, true};
  const double sign = detail::ascending(a, b);
  const double r = 0.5 * b - 0.5 * a;
  const double width = 2.0 * r;
  constexpr double half_pi = 1.5707963267948966;
  constexpr bool three_args = std::is_invocable_v<F&, double, double, double>;

  int evaluations = 0;
  bool bad = false;
  // f at distance d > 0 from the endpoint `left ? a : b`.  Returns false if the node is skipped.
  auto eval = [&](double d, bool left, double& out) -> bool {
    const double x = left ? a + d : b - d;
    if constexpr (three_args) {
      ++evaluations;
      out = left ? static_cast<double>(f(x, d, width - d)) : static_cast<double>(f(x, width - d, d));
    } else {
      if (!(a < x && x < b)) return false;
      ++evaluations;
      out = static_cast<double>(f(x));
    }
    if (!std::isfinite(out)) bad = true;
    return true;
  };
  detail::CompensatedSum<double> sum, l1;
  // Adds the node pair ±t (t > 0); returns false once δ has left the representable range.
  auto add_pair = [&](double t) -> bool {
    const double u = half_pi * std::sinh(t);
    const double e = std::exp(-2.0 * u);
    const double d = 2.0 * r * e / (1.0 + e);
    if (!(d >= DBL_MIN)) return false;
    const double w = r * half_pi * std::cosh(t) * 4.0 * e / ((1.0 + e) * (1.0 + e));
    double fl = 0.0, fr = 0.0;
    if (eval(d, true, fl)) sum.add(w * fl), l1.add(std::abs(w * fl));
    if (eval(d, false, fr)) sum.add(w * fr), l1.add(std::abs(w * fr));
    return true;
  };
  auto nan_result = [&]() {
    return Result{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                  evaluations, false};
  };

  // Level 0: h = 1, nodes t = 0, ±1, ±2, …
  {
    double fc = 0.0;
    ++evaluations;
    if constexpr (three_args) {
      fc = static_cast<double>(f(a + r, r, width - r));
    } else {
      fc = static_cast<double>(f(a + r));
    }
    if (!std::isfinite(fc)) bad = true;
    sum.add(r * half_pi * fc);
    l1.add(std::abs(r * half_pi * fc));
    for (int k = 1; add_pair(double(k)); ++k) {
    }
  }
  if (bad) return nan_result();
  double h = 1.0;
  double previous = sum.value();
  double error = std::numeric_limits<double>::infinity();
  double estimate = previous;
  for (int level = 1; level <= max_levels; ++level) {
    h *= 0.5;
    for (long k = 1;; k += 2) {
      if (!add_pair(double(k) * h)) break;
    }
    if (bad) return nan_result();
    estimate = h * sum.value();
    error = std::abs(estimate - previous) + 2.0 * DBL_EPSILON * h * l1.value();
    previous = estimate;
    if (level >= 2 && error <= std::max(abs_tol, rel_tol * std::abs(estimate))) {
      return {sign * estimate, error, evaluations, true};
    }
  }
  return {sign * estimate, error, evaluations, false};
}

// ---- Composite closed Newton–Cotes rules ----------------------------------------------------------
//
// Panels of equal width on [a, b] (a > b gives the negated integral); nodes x_i = a + i·h are
// formed by one multiply-add from a (no accumulated drift), with f(a) and f(b) evaluated at the
// exact bounds, and the weighted sum is compensated (Neumaier) so that rounding stays at a few
// ulps of ∫|f| in float as in double.  Real is the working type (float, double); f(x) is called with
// Real and its result converted to Real.

// Trapezoid, n = panels, h = (b−a)/n, n+1 points:
//   T = h [f0/2 + f1 + … + f_{n−1} + fn/2],   T − ∫ = (b−a) h²/12 · f''(ξ),  exact for degree 1.
template <class Real, class F>
Real trapezoid(F&& f, Real a, Real b, int panels) {
  detail::check_nc_input("trapezoid", a, b, panels);
  const Real h = (b - a) / Real(panels);
  detail::CompensatedSum<Real> s;
  s.add(Real(0.5) * static_cast<Real>(f(a)));
  for (int i = 1; i < panels; ++i) s.add(static_cast<Real>(f(a + Real(i) * h)));
  s.add(Real(0.5) * static_cast<Real>(f(b)));
  return h * s.value();
}

// Simpson 1/3, n = panels, h = (b−a)/(2n) (h is the spacing of the 2n+1 points, half a panel):
//   S = h/3 [f0 + 4 f1 + 2 f2 + 4 f3 + … + 4 f_{2n−1} + f_{2n}],
//   S − ∫ = (b−a) h⁴/180 · f⁗(ξ),  exact for degree 3 (the odd-symmetric x³ term cancels).
template <class Real, class F>
Real simpson(F&& f, Real a, Real b, int panels) {
  detail::check_nc_input("simpson", a, b, panels);
  const int m = 2 * panels;
  const Real h = (b - a) / Real(m);
  detail::CompensatedSum<Real> s;
  s.add(static_cast<Real>(f(a)));
  for (int i = 1; i < m; ++i) {
    s.add(Real(i % 2 == 1 ? 4 : 2) * static_cast<Real>(f(a + Real(i) * h)));
  }
  s.add(static_cast<Real>(f(b)));
  return h / Real(3) * s.value();
}

// Boole (Newton–Cotes 5-point), n = panels, h = (b−a)/(4n) (spacing of the 4n+1 points):
//   per panel 2h/45 [7 f0 + 32 f1 + 12 f2 + 32 f3 + 7 f4], shared panel ends weigh 14,
//   B − ∫ = 2(b−a) h⁶/945 · f⁽⁶⁾(ξ)  (= n · 8h⁷/945 · f⁽⁶⁾), exact for degree 5.
template <class Real, class F>
Real boole(F&& f, Real a, Real b, int panels) {
  detail::check_nc_input("boole", a, b, panels);
  const int m = 4 * panels;
  const Real h = (b - a) / Real(m);
  detail::CompensatedSum<Real> s;
  s.add(Real(7) * static_cast<Real>(f(a)));
  for (int i = 1; i < m; ++i) {
    const int w = (i % 2 == 1) ? 32 : (i % 4 == 2 ? 12 : 14);
    s.add(Real(w) * static_cast<Real>(f(a + Real(i) * h)));
  }
  s.add(Real(7) * static_cast<Real>(f(b)));
  return Real(2) * h / Real(45) * s.value();
}

// ---- Gauss–Legendre nodes ----------------------------------------------------------------------
//
// The n-point rule on [−1, 1]: nodes are the roots of P_n, found by Newton's method from
// Tricomi's guess cos(π(i + 3/4)/(n + 1/2)) with P_n and P_n' from the three-term recurrence;
// weights 2/((1 − x²) P_n'(x)²).  Exact for polynomials of degree ≤ 2n − 1.  Nodes ascending.
struct GaussLegendreRule {
  std::vector<double> x, w;
};

inline GaussLegendreRule gauss_legendre(int n) {
  if (n < 1) fail("gauss_legendre.n", double(n), "must be >= 1");
  GaussLegendreRule r;
  r.x.resize(std::size_t(n));
  r.w.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    double z = std::cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    // Tricomi's guesses descend from near +1; store ascending.
    r.x[std::size_t(n - 1 - i)] = z;
    r.w[std::size_t(n - 1 - i)] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
  if (n % 2 == 1) r.x[std::size_t(n / 2)] = 0.0;  // the middle root, exactly
  return r;
}

// ---- A-priori error bounds ---------------------------------------------------------------------
//
// From the error terms above with |f^(k)(ξ)| <= max_abs_dk on [a, b]; L = |b − a|.  They are exact
// (equalities) when f^(k) is constant, i.e. for x², x⁴, x⁶ respectively.  Rounding is not included.

// trapezoid: L h²/12 · max|f''|, h = L/panels.
inline double trapezoid_error_bound(double a, double b, int panels, double max_abs_d2) {
  detail::check_bound_input("trapezoid_error_bound", a, b, panels, max_abs_d2, "max_abs_d2");
  const double L = std::abs(b - a), h = L / panels;
  return L * h * h / 12.0 * max_abs_d2;
}

// simpson: L h⁴/180 · max|f⁗|, h = L/(2 panels) (point spacing).
inline double simpson_error_bound(double a, double b, int panels, double max_abs_d4) {
  detail::check_bound_input("simpson_error_bound", a, b, panels, max_abs_d4, "max_abs_d4");
  const double L = std::abs(b - a), h = L / (2.0 * panels);
  const double h2 = h * h;
  return L * h2 * h2 / 180.0 * max_abs_d4;
}

// boole: 2L h⁶/945 · max|f⁽⁶⁾|, h = L/(4 panels) (point spacing).
inline double boole_error_bound(double a, double b, int panels, double max_abs_d6) {
  detail::check_bound_input("boole_error_bound", a, b, panels, max_abs_d6, "max_abs_d6");
  const double L = std::abs(b - a), h = L / (4.0 * panels);
  const double h3 = h * h * h;
  return 2.0 * L * h3 * h3 / 945.0 * max_abs_d6;
}

namespace detail {
// Smallest n >= 1 with bound(n) <= tol.  bound(n) = C n^{−p}, so n ≈ ceil((C/tol)^{1/p}); the
// estimate is then corrected by ±1 steps against the public bound function itself, so the answer
// is minimal with respect to exactly the value callers will compute.
template <class Bound>
int panels_for(const char* func, double a, double b, double max_abs_d, const char* d_name, double tol,
               int order, Bound bound) {
  const std::string fn(func);
  check_finite_bound((fn + ".a").c_str(), a);
  check_finite_bound((fn + ".b").c_str(), b);
  if (!(max_abs_d >= 0.0) || !std::isfinite(max_abs_d)) {
    fail(fn + "." + d_name, max_abs_d, "must be finite and >= 0");
  }
  if (!(tol > 0.0) || !std::isfinite(tol)) fail(fn + ".tol", tol, "must be finite and > 0");
  const double c1 = bound(a, b, 1, max_abs_d);  // C
  if (c1 <= tol) return 1;
  const double guess = std::ceil(std::pow(c1 / tol, 1.0 / order));
  if (!(guess < double(INT_MAX) / 2)) fail(fn + ".tol", tol, "needs more than INT_MAX/2 panels");
  int n = std::max(1, static_cast<int>(guess));
  while (n > 1 && bound(a, b, n - 1, max_abs_d) <= tol) --n;
  while (bound(a, b, n, max_abs_d) > tol) ++n;
  return n;
}
}  // namespace detail

// Smallest panel count with simpson_error_bound <= tol (tol > 0; the spotlight's quality knob).
inline int simpson_panels_for(double a, double b, double max_abs_d4, double tol) {
  return detail::panels_for("simpson_panels_for", a, b, max_abs_d4, "max_abs_d4", tol, 4,
                            simpson_error_bound);
}

// Smallest panel count with boole_error_bound <= tol.
inline int boole_panels_for(double a, double b, double max_abs_d6, double tol) {
  return detail::panels_for("boole_panels_for", a, b, max_abs_d6, "max_abs_d6", tol, 6,
                            boole_error_bound);
}

}  // namespace media::quad

#endif  // MEDIA_QUADRATURE_H
