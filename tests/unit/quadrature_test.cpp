// SPDX-License-Identifier: Apache-2.0
// Tests for media/quadrature.h against independent references: exact moments, closed forms, the
// Newton–Cotes facts of docs/references.md and the a-priori error formulas.
//
// Notation for tolerances: u = DBL_EPSILON/2 (unit roundoff of double), u_f = FLT_EPSILON/2.
#include <media/quadrature.h>

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace q = media::quad;

constexpr double kPi = 3.14159265358979323846;
constexpr double u = DBL_EPSILON / 2;

// |value − exact| must not exceed the reported error estimate.  The reference `exact` is itself a
// double (a rounded closed form, <= 2 ulp), so 4u·|exact| is allowed on top of the estimate.
void expect_honest_error(const q::Result& r, double exact) {
  EXPECT_LE(std::abs(r.value - exact), r.error + 4 * u * std::abs(exact))
      << "value " << r.value << " exact " << exact << " estimate " << r.error;
}

// ∫_a^b x^k dx in long double (64-bit mantissa on x86: 2^11 times finer than double, an
// independent and more precise reference for 1e-15-level comparisons).
long double monomial_integral(int k, long double a, long double b) {
  return (std::pow(b, k + 1) - std::pow(a, k + 1)) / (k + 1);
}

// ---------------------------------------------------------------------------------------------
// Gauss–Kronrod: the rule itself.

// The tables on [−1, 1]: K15 exact for x^k, k <= 23 (22 + parity), G7 exact for k <= 13, and
// neither beyond.  Each moment is a sum of <= 15 terms of size <= 2 with weights and nodes
// rounded to u, and x^k of a node rounded by u carries k·u: bound (k + 16)·u·2 absolute.
TEST(GaussKronrodRule, TablesIntegrateMomentsOnReferenceInterval) {
  const auto& x = q::detail::kronrod15_x;
  const auto& wk = q::detail::kronrod15_w;
  const auto& wg = q::detail::gauss7_w;
  for (int k = 0; k <= 30; k += 2) {  // odd moments vanish by symmetry of the tables
    long double k15 = wk[7] * (k == 0 ? 1.0L : 0.0L), g7 = wg[3] * (k == 0 ? 1.0L : 0.0L);
    for (int j = 0; j < 7; ++j) {
      k15 += 2.0L * wk[j] * std::pow(static_cast<long double>(x[j]), k);
      if (j % 2 == 1) g7 += 2.0L * wg[j / 2] * std::pow(static_cast<long double>(x[j]), k);
    }
    const long double exact = 2.0L / (k + 1);
    const double budget = 2.0 * (k + 16) * u;
    const double e15 = static_cast<double>(std::abs(k15 - exact));
    const double e7 = static_cast<double>(std::abs(g7 - exact));
    if (k <= 22) {
      EXPECT_LE(e15, budget) << "K15, k = " << k;
    } else {
      // [−1,1] residual of x^24 is 5.7e-9 (50-digit derivation), growing with k; 1e-10 is far
      // above the rounding budget (<= 1e-14) and 57 times below the smallest residual.
      EXPECT_GT(e15, 1e-10) << "K15 must not be exact for k = " << k;
    }
    if (k <= 12) {
      EXPECT_LE(e7, budget) << "G7, k = " << k;
    } else {
      // G7 residual of x^14 on [−1,1] is 1.9e-4 (50-digit check), larger for higher k.
      EXPECT_GT(e7, 1e-6) << "G7 must not be exact for k = " << k;
    }
  }
  // The Gauss nodes are the roots of P7(x) = (429x⁷ − 693x⁵ + 315x³ − 35x)/16: |P7| <= a few u
  // times the sum of |terms| (<= 1472/16 = 92) at the rounded node.
  for (int j = 1; j < 7; j += 2) {
    const double t = x[j], t2 = t * t;
    const double p7 = t * (((429 * t2 - 693) * t2 + 315) * t2 - 35) / 16;
    EXPECT_LE(std::abs(p7), 92 * 8 * u) << "node " << j;
  }
}

// Through the public API, a single K15 (max_intervals = 1) on the non-special [0.2, 1.3].
// Budget per monomial x^k: the node c + h·ξ is rounded by <= 2u relative (ξ, product, sum), so
// x^k is off by <= 2k·u, pow adds u, the weight u, and the plain 15-term positive sum <= 15u:
// (2k + 18)·u relative (6.9e-15 at k = 22; typical errors are a few 1e-16).
TEST(GaussKronrodRule, SingleIntervalExactThroughDegree22) {
  const double a = 0.2, b = 1.3;
  for (int k = 0; k <= 22; ++k) {
    const auto r = q::gauss_kronrod([k](double x) { return std::pow(x, k); }, a, b, 1e-13, 0.0, 1);
    const double exact = static_cast<double>(monomial_integral(k, a, b));
    EXPECT_LE(std::abs(r.value - exact), (2 * k + 18) * u * exact) << "k = " << k;
    EXPECT_EQ(r.evaluations, 15);
  }
  // A dense degree-22 polynomial with non-special positive coefficients (Horner with positive
  // terms at positive x: relative error <= 2·22·u; same budget).
  std::mt19937 rng(20240613);
  std::uniform_real_distribution<double> coef(0.1, 1.0);
  std::vector<double> c(23);
  for (auto& ci : c) ci = coef(rng);
  auto p = [&c](double x) {
    double s = 0;
    for (int k = 22; k >= 0; --k) s = s * x + c[static_cast<std::size_t>(k)];
    return s;
  };
  long double exact = 0;
  for (int k = 0; k <= 22; ++k) exact += c[static_cast<std::size_t>(k)] * monomial_integral(k, a, b);
  const auto r = q::gauss_kronrod(p, a, b, 1e-13, 0.0, 1);
  EXPECT_LE(std::abs(r.value - static_cast<double>(exact)), (2 * 22 + 18) * u * static_cast<double>(exact));
}

// Degree 30 is outside the rule: on [0.2, 1.3] the K15 error of x^30 is ≈ 2.1e-12 relative
// (the ξ^24…ξ^30 terms of (c + hξ)^30, each damped by h^k with h = 0.55).  The threshold 1e-13 is
// 11 times the worst-case rounding budget (2·30 + 18)·u = 8.7e-15 and 20 times below the
// observed error, so neither rounding nor a small change of the rule can flip it.
TEST(GaussKronrodRule, SingleIntervalNotExactForDegree30) {
  const double a = 0.2, b = 1.3;
  const auto r = q::gauss_kronrod([](double x) { return std::pow(x, 30); }, a, b, 1e-13, 0.0, 1);
  const double exact = static_cast<double>(monomial_integral(30, a, b));
  EXPECT_GT(std::abs(r.value - exact), 1e-13 * exact);
  // …and its error estimate sees it: the estimate bounds the true error.
  expect_honest_error(r, exact);
  EXPECT_FALSE(r.converged);
  // The adaptive rule then recovers it to the requested tolerance.
  const auto ra = q::gauss_kronrod([](double x) { return std::pow(x, 30); }, a, b);
  EXPECT_TRUE(ra.converged);
  EXPECT_LE(std::abs(ra.value - exact), 1e-13 * exact);
}

// ---------------------------------------------------------------------------------------------
// Gauss–Kronrod: closed forms.  With rel_tol = 1e-13 and a converged result the true error is
// asserted <= 1e-13 relative (the estimate is an upper bound, checked separately).

TEST(GaussKronrod, ClosedForms) {
  struct Case {
    const char* name;
    std::function<double(double)> f;
    double a, b, exact;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"sin on [0, pi]", [](double x) { return std::sin(x); }, 0.0, kPi, 2.0},
      {"exp on [0, 1]", [](double x) { return std::exp(x); }, 0.0, 1.0, std::expm1(1.0)},
      {"exp(-x) on [0, inf)", [](double x) { return std::exp(-x); }, 0.0, inf, 1.0},
      {"exp(-x^2) on R", [](double x) { return std::exp(-x * x); }, -inf, inf, std::sqrt(kPi)},
      {"exp(x) on (-inf, 0.3]", [](double x) { return std::exp(x); }, -inf, 0.3, std::exp(0.3)},
      {"1/(1+x^2) on [0.37, inf)", [](double x) { return 1 / (1 + x * x); }, 0.37, inf,
       kPi / 2 - std::atan(0.37)},
      // Reversed bounds flip the sign.
      {"sin on [pi, 0]", [](double x) { return std::sin(x); }, kPi, 0.0, -2.0},
      {"exp(-x) on [inf, 0]", [](double x) { return std::exp(-x); }, inf, 0.0, -1.0},
  };
  for (const auto& c : cases) {
    const auto r = q::gauss_kronrod(c.f, c.a, c.b);
    EXPECT_TRUE(r.converged) << c.name;
    EXPECT_LE(std::abs(r.value - c.exact), 1e-13 * std::abs(c.exact)) << c.name << ": " << r.value;
    expect_honest_error(r, c.exact);
  }
}

// Peak of height 1e4 and width 1e-2 at 0: ∫_{−1}^{1} dx/(ε + x²) = 2 atan(1/√ε)/√ε, ε = 1e-4.
// The brief's bar is 1e-12 relative; rel_tol = 1e-13 leaves a factor 10.
TEST(GaussKronrod, PeakedIntegrand) {
  const double eps = 1e-4;
  const double exact = 2 * std::atan(100.0) / 1e-2;
  const auto r = q::gauss_kronrod([eps](double x) { return 1 / (eps + x * x); }, -1.0, 1.0);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(std::abs(r.value - exact), 1e-12 * exact);
  expect_honest_error(r, exact);
  EXPECT_GT(r.evaluations, 15);  // it had to adapt
}

// Oscillatory integrands.
//  ∫_0^∞ e^{−x} cos 3x dx = 1/(1 + 9) = 0.1 (infinite range, oscillating).
//  ∫_0^3 cos 40x dx = sin(120)/40 ≈ 0.0145, ∫|f| ≈ 1.9: the rounding floor 50·eps·∫|f| ≈ 2e-14
//  is 1.5e-12 of the value, so 1e-13 relative is unattainable by construction; ask for 1e-11.
TEST(GaussKronrod, OscillatoryIntegrands) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto r1 = q::gauss_kronrod([](double x) { return std::exp(-x) * std::cos(3 * x); }, 0.0, inf);
  EXPECT_TRUE(r1.converged);
  EXPECT_LE(std::abs(r1.value - 0.1), 1e-13 * 0.1);
  expect_honest_error(r1, 0.1);

  const double exact = std::sin(120.0) / 40;
  const auto r2 = q::gauss_kronrod([](double x) { return std::cos(40 * x); }, 0.0, 3.0, 1e-11);
  EXPECT_TRUE(r2.converged);
  EXPECT_LE(std::abs(r2.value - exact), 1e-11 * std::abs(exact));
  expect_honest_error(r2, exact);

  // Asking for the unattainable returns (not converged) instead of looping to max_intervals.
  const auto r3 = q::gauss_kronrod([](double x) { return std::cos(40 * x); }, 0.0, 3.0, 1e-15);
  EXPECT_FALSE(r3.converged);
  EXPECT_LT(r3.evaluations, 15 * 2 * 4000);
  EXPECT_LE(std::abs(r3.value - exact), 1e-11 * std::abs(exact));
}

// An endpoint singularity converges by bisection alone (slowly), and a small interval budget
// reports converged = false with an honest estimate.
TEST(GaussKronrod, EndpointSingularityAndIntervalBudget) {
  auto f = [](double x) { return 1 / std::sqrt(x); };
  const auto r = q::gauss_kronrod(f, 0.0, 1.0, 1e-10);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(std::abs(r.value - 2.0), 1e-10 * 2.0);
  expect_honest_error(r, 2.0);

  const auto rb = q::gauss_kronrod(f, 0.0, 1.0, 1e-13, 0.0, 5);
  EXPECT_FALSE(rb.converged);
  EXPECT_LE(rb.evaluations, 15 * (2 * 5 - 1));
  expect_honest_error(rb, 2.0);
}

TEST(GaussKronrod, NanIntegrandIsReportedNotLooped) {
  auto f = [](double x) { return x > 0.61 ? std::numeric_limits<double>::quiet_NaN() : x; };
  const auto r = q::gauss_kronrod(f, 0.0, 1.0);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(std::isnan(r.value));
  EXPECT_LE(r.evaluations, 15);
  auto g = [](double x) { return 1 / (x - 0.5); };  // a pole, hit exactly at the K15 centre
  const auto rg = q::gauss_kronrod(g, 0.0, 1.0);
  EXPECT_FALSE(rg.converged);
}

TEST(GaussKronrod, EmptyInterval) {
  const auto r = q::gauss_kronrod([](double x) { return x; }, 0.7, 0.7);
  EXPECT_EQ(r.value, 0.0);
  EXPECT_TRUE(r.converged);
}

// ---------------------------------------------------------------------------------------------
// Tanh-sinh.  Brief's bar: 1e-12 relative on the singular cases; rel_tol = 1e-13 gives a
// factor 10 of margin over the (pessimistic) stopping criterion.

TEST(TanhSinh, EndpointSingularities) {
  struct Case {
    const char* name;
    std::function<double(double)> f;
    double exact;
  };
  const std::vector<Case> cases = {
      {"1/sqrt(x)", [](double x) { return 1 / std::sqrt(x); }, 2.0},
      {"log(x)", [](double x) { return std::log(x); }, -1.0},
      // Truncation below DBL_MIN costs 10·DBL_MIN^0.1 ≈ 2e-30: negligible.
      {"x^-0.9", [](double x) { return std::pow(x, -0.9); }, 10.0},
      {"log(x)/sqrt(x)", [](double x) { return std::log(x) / std::sqrt(x); }, -4.0},
  };
  for (const auto& c : cases) {
    const auto r = q::tanh_sinh(c.f, 0.0, 1.0);
    EXPECT_TRUE(r.converged) << c.name;
    EXPECT_LE(std::abs(r.value - c.exact), 1e-12 * std::abs(c.exact)) << c.name << ": " << r.value;
    expect_honest_error(r, c.exact);
  }
}

// Singularities at endpoints other than 0: the three-argument form receives x − a and b − x
// exactly, which x alone cannot resolve below ulp(1) ≈ 2.2e-16.
TEST(TanhSinh, ThreeArgumentFormResolvesNonzeroEndpoints) {
  const auto left = q::tanh_sinh([](double, double xa, double) { return 1 / std::sqrt(xa); }, 1.0, 2.0);
  EXPECT_TRUE(left.converged);
  EXPECT_LE(std::abs(left.value - 2.0), 1e-12 * 2.0);
  expect_honest_error(left, 2.0);
  // ∫_1^2 (2 − x)^{−1/2} log(2 − x) dx = −4.
  const auto right = q::tanh_sinh([](double, double, double xb) { return std::log(xb) / std::sqrt(xb); },
                                  1.0, 2.0);
  EXPECT_TRUE(right.converged);
  EXPECT_LE(std::abs(right.value + 4.0), 1e-12 * 4.0);
  expect_honest_error(right, -4.0);
}

TEST(TanhSinh, NeverEvaluatesAtTheEndpoints) {
  const double a = 0.3, b = 1.7;
  bool inside = true, distances_ok = true;
  auto f = [&](double x) {
    inside = inside && a < x && x < b;
    return 1 / std::sqrt(x - a) + 1 / std::sqrt(b - x);
  };
  q::tanh_sinh(f, a, b);
  EXPECT_TRUE(inside);
  auto g = [&](double, double xa, double xb) {
    distances_ok = distances_ok && xa > 0 && xb > 0 && std::abs(xa + xb - (b - a)) <= 4 * u;
    return 1.0;
  };
  const auto r = q::tanh_sinh(g, a, b);
  EXPECT_TRUE(distances_ok);
  EXPECT_LE(std::abs(r.value - (b - a)), 8 * u);
}

// Smooth integrand on a non-special, reversed interval: ∫_{1.7}^{0.3} e^x = e^{0.3} − e^{1.7}.
TEST(TanhSinh, SmoothAndReversed) {
  const double exact = std::exp(0.3) - std::exp(1.7);
  const auto r = q::tanh_sinh([](double x) { return std::exp(x); }, 1.7, 0.3);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(std::abs(r.value - exact), 1e-13 * std::abs(exact));
  expect_honest_error(r, exact);
}

TEST(TanhSinh, NanIntegrandAndLevelBudget) {
  const auto r = q::tanh_sinh([](double x) { return x > 0.8 ? std::nan("") : x; }, 0.0, 1.0);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(std::isnan(r.value));
  // x^{-1.5} is not integrable: f overflows near 0, reported as non-finite.
  const auto rn = q::tanh_sinh([](double x) { return std::pow(x, -1.5); }, 0.0, 1.0);
  EXPECT_FALSE(rn.converged);
  // Two levels are not enough for 1e-13 on log(x).
  const auto rb = q::tanh_sinh([](double x) { return std::log(x); }, 0.0, 1.0, 1e-13, 0.0, 2);
  EXPECT_FALSE(rb.converged);
  expect_honest_error(rb, -1.0);
}

// ---------------------------------------------------------------------------------------------
// Newton–Cotes: docs/references.md facts.

// Simpson, one panel, ∫_0^1 x⁴: S = (1/6)(0 + 4/16 + 1) = 5/24, error 5/24 − 1/5 = 1/120.
// S is h/3·1.25 with h/3 rounded: <= 2 ulp of 0.21, i.e. 4u·0.21.
TEST(NewtonCotes, SimpsonOnePanelQuarticErrsByOneOver120) {
  const double s = q::simpson([](double x) { return x * x * x * x; }, 0.0, 1.0, 1);
  EXPECT_NEAR(s - 0.2, 1.0 / 120.0, 4 * u);
}

// Boole, one panel (5 points), ∫_0^1 x⁶: error = 2·(1/4)⁶/945·720 = 1/2688 = 3.720238095e-4
// (docs/references.md quotes 10 digits: half a unit of the last digit is 5e-14).
TEST(NewtonCotes, BooleOnePanelSexticErrorMatchesReference) {
  const double bval = q::boole([](double x) { return std::pow(x, 6); }, 0.0, 1.0, 1);
  EXPECT_NEAR(bval - 1.0 / 7.0, 3.720238095e-4, 5e-14);
  EXPECT_NEAR(bval - 1.0 / 7.0, 1.0 / 2688.0, 8 * u);
}

// Polynomial with coefficients c_k, evaluated by Horner; majorant p̃(X) = Σ|c_k| X^k.
struct Poly {
  std::vector<double> c;
  double operator()(double x) const {
    double s = 0;
    for (std::size_t k = c.size(); k-- > 0;) s = s * x + c[k];
    return s;
  }
  double integral(double a, double b) const {
    long double s = 0;
    for (std::size_t k = 0; k < c.size(); ++k) s += c[k] * monomial_integral(static_cast<int>(k), a, b);
    return static_cast<double>(s);
  }
  double majorant(double X) const {
    double s = 0;
    for (std::size_t k = c.size(); k-- > 0;) s = s * X + std::abs(c[k]);
    return s;
  }
  double majorant_d1(double X) const {
    double s = 0;
    for (std::size_t k = c.size(); k-- > 1;) s = s * X + static_cast<double>(k) * std::abs(c[k]);
    return s;
  }
};

// Rounding budget of a composite rule on p over [a, b], X = max(|a|, |b|), degree d:
// Horner <= 2d·u·p̃(X) per value; nodes a + i·h rounded by <= 2u·X move p by <= 2u·X·p̃'(X);
// positive weights summing to L with a compensated sum and the final scaling add <= 4u·p̃(X)·L.
// Total L·u·((2d + 4)·p̃(X) + 2X·p̃'(X)), doubled for the rounding of the reference.
double rounding_budget(const Poly& p, double a, double b) {
  const double X = std::max(std::abs(a), std::abs(b)), L = std::abs(b - a);
  const double d = static_cast<double>(p.c.size() - 1);
  return 2 * L * u * ((2 * d + 4) * p.majorant(X) + 2 * X * p.majorant_d1(X));
}

Poly random_poly(std::mt19937& rng, int degree) {
  std::uniform_real_distribution<double> coef(-1.7, 2.3);
  Poly p;
  for (int k = 0; k <= degree; ++k) p.c.push_back(coef(rng));
  return p;
}

TEST(NewtonCotes, SimpsonExactForCubicsBooleForQuintics) {
  std::mt19937 rng(7331);
  const double intervals[][2] = {{-0.83, 2.41}, {1.37, 0.29}, {0.113, 0.517}};
  for (int trial = 0; trial < 5; ++trial) {
    const Poly p3 = random_poly(rng, 3), p5 = random_poly(rng, 5);
    for (const auto& iv : intervals) {
      for (int n : {1, 2, 7}) {
        const double a = iv[0], b = iv[1];
        EXPECT_NEAR(q::simpson(p3, a, b, n), p3.integral(a, b), rounding_budget(p3, a, b))
            << "simpson n=" << n << " [" << a << "," << b << "]";
        EXPECT_NEAR(q::boole(p5, a, b, n), p5.integral(a, b), rounding_budget(p5, a, b))
            << "boole n=" << n << " [" << a << "," << b << "]";
      }
    }
  }
  // Degree + 1 is not exact (the one-panel facts above quantify it); the trapezoid is exact for
  // lines only.
  const Poly line{{0.37, -1.21}};
  EXPECT_NEAR(q::trapezoid(line, -0.83, 2.41, 3), line.integral(-0.83, 2.41),
              rounding_budget(line, -0.83, 2.41));
}

// Smooth non-polynomial test integrand: f = e^{αx} cos x, α = 0.7, on [0.2, 1.9].  With
// λ = α + i, f = Re e^{λx}, so f^(k) = |λ|^k e^{αx} cos(x + kφ) and |f^(k)| <= |λ|^k e^{α·1.9};
// ∫f = Re[e^{λx}/λ] = e^{αx}(α cos x + sin x)/(α² + 1).
constexpr double kAlpha = 0.7, kA = 0.2, kB = 1.9;
double smooth_f(double x) { return std::exp(kAlpha * x) * std::cos(x); }
double smooth_F(double x) {
  return std::exp(kAlpha * x) * (kAlpha * std::cos(x) + std::sin(x)) / (kAlpha * kAlpha + 1);
}
double smooth_exact() { return smooth_F(kB) - smooth_F(kA); }
double smooth_dk_bound(int k) { return std::pow(std::hypot(kAlpha, 1.0), k) * std::exp(kAlpha * kB); }

// Error ratio on doubling the panels: E(h) = C h^p (1 + O((|λ| h)²)), so E(n)/E(2n) = 2^p up to
// a relative O(|λ|² h²) ≈ 1.5·0.05² ≈ 4e-3 (times an Euler–Maclaurin constant of order one):
// assert within 5%.  The errors (>= 1e-10) dwarf rounding (~1e-15).
TEST(NewtonCotes, ConvergenceOrders) {
  const double exact = smooth_exact();
  auto ratio = [&](auto rule, int n) {
    const double e1 = rule(n) - exact, e2 = rule(2 * n) - exact;
    return e1 / e2;
  };
  const double rt = ratio([](int n) { return q::trapezoid(smooth_f, kA, kB, n); }, 16);
  const double rs = ratio([](int n) { return q::simpson(smooth_f, kA, kB, n); }, 8);
  const double rb = ratio([](int n) { return q::boole(smooth_f, kA, kB, n); }, 4);
  EXPECT_NEAR(rt, 4.0, 0.05 * 4.0);
  EXPECT_NEAR(rs, 16.0, 0.05 * 16.0);
  EXPECT_NEAR(rb, 64.0, 0.05 * 64.0);
}

// The a-priori bounds hold for the smooth integrand at every panel count (rounding ~1e-15 is
// far below the smallest bound tested, so no slack is needed beyond 1e-14).
TEST(NewtonCotes, AprioriBoundsHold) {
  const double exact = smooth_exact();
  for (int n : {1, 2, 3, 5, 8, 13, 21}) {
    EXPECT_LE(std::abs(q::trapezoid(smooth_f, kA, kB, n) - exact),
              q::trapezoid_error_bound(kA, kB, n, smooth_dk_bound(2)) + 1e-14) << n;
    EXPECT_LE(std::abs(q::simpson(smooth_f, kA, kB, n) - exact),
              q::simpson_error_bound(kA, kB, n, smooth_dk_bound(4)) + 1e-14) << n;
    EXPECT_LE(std::abs(q::boole(smooth_f, kA, kB, n) - exact),
              q::boole_error_bound(kA, kB, n, smooth_dk_bound(6)) + 1e-14) << n;
  }
}

// For x², x⁴, x⁶ the derivative in the error term is constant (2, 24, 720), so the error equals
// the bound exactly (the "modest factor" is 1) and has the sign of the bound (rules overestimate
// convex monomials).  Allowed slack: the rounding budget of rule and reference.
TEST(NewtonCotes, BoundsAreSharpForMonomials) {
  const double a = 0.3, b = 1.9;
  for (int n : {1, 2, 3, 7}) {
    const Poly x2{{0, 0, 1}}, x4{{0, 0, 0, 0, 1}}, x6{{0, 0, 0, 0, 0, 0, 1}};
    const double et = q::trapezoid(x2, a, b, n) - x2.integral(a, b);
    const double es = q::simpson(x4, a, b, n) - x4.integral(a, b);
    const double eb = q::boole(x6, a, b, n) - x6.integral(a, b);
    EXPECT_NEAR(et, q::trapezoid_error_bound(a, b, n, 2.0), rounding_budget(x2, a, b)) << n;
    EXPECT_NEAR(es, q::simpson_error_bound(a, b, n, 24.0), rounding_budget(x4, a, b)) << n;
    EXPECT_NEAR(eb, q::boole_error_bound(a, b, n, 720.0), rounding_budget(x6, a, b)) << n;
  }
  // Independent arithmetic for the conventions (h = L/(2n), L/(4n)): L = 1.6, n = 2.
  EXPECT_NEAR(q::simpson_error_bound(a, b, 2, 1.0), 1.6 * std::pow(0.4, 4) / 180, 1e-17);
  EXPECT_NEAR(q::boole_error_bound(a, b, 2, 1.0), 2 * 1.6 * std::pow(0.2, 6) / 945, 1e-19);
  EXPECT_NEAR(q::trapezoid_error_bound(a, b, 2, 1.0), 1.6 * 0.64 / 12, 1e-16);
  EXPECT_EQ(q::simpson_error_bound(b, a, 3, 2.5), q::simpson_error_bound(a, b, 3, 2.5));
}

// panels_for returns the minimal count: bound(n) <= tol < bound(n − 1), and the rule with that
// count meets tol on the smooth integrand.
TEST(NewtonCotes, PanelsForIsMinimal) {
  const double m4 = smooth_dk_bound(4), m6 = smooth_dk_bound(6), exact = smooth_exact();
  // One rule at one tol: its count n, bound(n) <= tol < bound(n − 1), and the rule with n panels.
  const auto check = [&](double tol, int n, double (*bound)(double, double, int, double), double m, double value) {
    ASSERT_GE(n, 1);
    EXPECT_LE(bound(kA, kB, n, m), tol);
    if (n > 1) {
      EXPECT_GT(bound(kA, kB, n - 1, m), tol);
    }
    EXPECT_LE(std::abs(value - exact), tol + 1e-14);
  };
  for (double tol : {1e-2, 3.7e-5, 1e-8, 2.9e-11, 1e-13}) {
    SCOPED_TRACE(tol);
    const int ns = q::simpson_panels_for(kA, kB, m4, tol), nb = q::boole_panels_for(kA, kB, m6, tol);
    ASSERT_GE(ns, 1);  // (before the rules run with these counts)
    ASSERT_GE(nb, 1);
    check(tol, ns, q::simpson_error_bound, m4, q::simpson(smooth_f, kA, kB, ns));
    check(tol, nb, q::boole_error_bound, m6, q::boole(smooth_f, kA, kB, nb));
  }
  EXPECT_EQ(q::simpson_panels_for(kA, kB, 0.0, 1e-9), 1);  // cubic: f⁗ = 0
  EXPECT_EQ(q::boole_panels_for(kA, kA, m6, 1e-9), 1);     // empty interval
  // Independent count: Simpson bound L⁵M/(2880 n⁴) <= tol ⇔ n >= (L⁵M/(2880 tol))^{1/4}.
  const double L = kB - kA, tol = 1e-9;
  const int expected = static_cast<int>(std::ceil(std::pow(std::pow(L, 5) * m4 / (2880 * tol), 0.25)));
  EXPECT_NEAR(q::simpson_panels_for(kA, kB, m4, tol), expected, 1);
}

// float instantiation: same integrand in float on [0.2f, 1.9f] (reference in double on the same
// float bounds).  Budget: the discretisation bound (computed in double) plus rounding
// L·u_f·(8·max|f| + 2X·max|f'|): expf/cosf <= 2 ulp each and the product 1 (≈ 4u_f·|f|, doubled
// for safety), node rounding 2u_f·X·|f'|, compensated sum and scaling a few u_f.  ≈ 6e-6 total,
// i.e. a few float ulps of the integral ≈ 1.14.
TEST(NewtonCotes, FloatInstantiation) {
  const float af = 0.2f, bf = 1.9f;
  const double a = af, b = bf;
  const double exact = smooth_F(b) - smooth_F(a);
  auto ff = [](float x) { return std::exp(0.7f * x) * std::cos(x); };
  const double uf = FLT_EPSILON / 2;
  const double rounding = (b - a) * uf * (8 * smooth_dk_bound(0) + 2 * b * smooth_dk_bound(1));
  const float s = q::simpson(ff, af, bf, 64);
  const float bo = q::boole(ff, af, bf, 16);
  const float t = q::trapezoid(ff, af, bf, 4096);
  static_assert(std::is_same_v<decltype(s), const float>);
  EXPECT_NEAR(s, exact, q::simpson_error_bound(a, b, 64, smooth_dk_bound(4)) + rounding);
  EXPECT_NEAR(bo, exact, q::boole_error_bound(a, b, 16, smooth_dk_bound(6)) + rounding);
  EXPECT_NEAR(t, exact, q::trapezoid_error_bound(a, b, 4096, smooth_dk_bound(2)) + rounding);
  // "Float precision": within 8 float ulps of the integral.
  EXPECT_NEAR(s, exact, 8 * FLT_EPSILON * std::abs(exact));
  EXPECT_NEAR(bo, exact, 8 * FLT_EPSILON * std::abs(exact));
}

// ---------------------------------------------------------------------------------------------
// Bad input: std::invalid_argument (media::ValidationError) naming the parameter and value.

template <class Fn>
void expect_rejects(Fn&& fn, const std::string& field, const std::string& value) {
  try {
    fn();
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(field), std::string::npos) << msg;
    EXPECT_NE(msg.find(value), std::string::npos) << msg;
  }
}

// gauss_kronrod_n: the components of a vector integrand, one shared subdivision.
TEST(GaussKronrodN, ComponentsMatchClosedFormsAndScalarRule) {
  // Components that need very different subdivisions: smooth, a narrow peak (Lorentzian of width
  // 1e-3 at 0.3), an oscillation, one that is zero.  Each must meet the requested 1e-11 relative
  // to its own value (the bar: the tolerance, plus 1e-14 for rounding of sums over ≲ 100
  // intervals), whatever the others need, and agree with the scalar rule to the same tolerance.
  const double w = 1e-3;
  auto f = [w](double x, double* o) {
    o[0] = std::exp(x);
    o[1] = w / ((x - 0.3) * (x - 0.3) + w * w);
    o[2] = std::cos(40.0 * x);
    o[3] = 0.0;
  };
  const double pts[] = {0.0, 1.0};
  double v[4], e[4];
  const bool ok = q::gauss_kronrod_n(f, 4, pts, 1e-11, 1e-300, 4000, v, e);
  EXPECT_TRUE(ok);
  const double exact[4] = {std::exp(1.0) - 1.0, std::atan(0.7 / w) + std::atan(0.3 / w), std::sin(40.0) / 40.0, 0.0};
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::abs(v[k] - exact[k]), 1e-11 * std::abs(exact[k]) + 1e-14) << k;
    EXPECT_LE(e[k], 1e-11 * std::abs(v[k])) << k;  // converged: the estimate meets the tolerance
    std::function<double(double)> g = [&, k](double x) { double o[4]; f(x, o); return o[k]; };
    const q::Result r = q::gauss_kronrod(g, 0.0, 1.0, 1e-11, 1e-300, 4000);
    EXPECT_LE(std::abs(v[k] - r.value), 2e-11 * std::abs(exact[k]) + 1e-14) << k;
  }
  EXPECT_EQ(v[3], 0.0);
  EXPECT_EQ(e[3], 0.0);
}

TEST(GaussKronrodN, BreakpointsSplitTheRangeAndEqualNeighboursAreSkipped) {
  // ∫_0^3 of e^{−x}, |x − 1| (a kink at the breakpoint 1): exact with breakpoints, equal
  // neighbours (1, 1) contribute nothing; one component (n = 1) is the scalar case.
  auto f = [](double x, double* o) {
    o[0] = std::exp(-x);
    o[1] = std::abs(x - 1.0);
  };
  const double pts[] = {0.0, 1.0, 1.0, 3.0};
  double v[2];
  EXPECT_TRUE(q::gauss_kronrod_n(f, 2, pts, 1e-13, 1e-300, 100, v));
  EXPECT_NEAR(v[0], 1.0 - std::exp(-3.0), 1e-13);
  EXPECT_NEAR(v[1], 0.5 + 2.0, 1e-13);  // K15 is exact for the linear pieces
  const double one[] = {2.0, 2.0};
  EXPECT_TRUE(q::gauss_kronrod_n(f, 2, one, 1e-13, 1e-300, 100, v));  // empty range
  EXPECT_EQ(v[0], 0.0);
  EXPECT_EQ(v[1], 0.0);
}

TEST(GaussKronrodN, NonFiniteIntegrandAndBudget) {
  const double pts[] = {0.0, 1.0};
  double v[2], e[2];
  auto bad = [](double x, double* o) {
    o[0] = 1.0;
    o[1] = x > 0.5 ? std::numeric_limits<double>::infinity() : 1.0;
  };
  EXPECT_FALSE(q::gauss_kronrod_n(bad, 2, pts, 1e-10, 1e-300, 100, v, e));
  EXPECT_TRUE(std::isnan(v[0]) && std::isnan(v[1]));
  EXPECT_TRUE(std::isinf(e[0]) && std::isinf(e[1]));
  // An integrable singularity with one bisection allowed: not converged, finite, reported.
  auto sing = [](double x, double* o) { o[0] = 1.0 / std::sqrt(x); };
  EXPECT_FALSE(q::gauss_kronrod_n(sing, 1, pts, 1e-12, 1e-300, 2, v, e));
  EXPECT_TRUE(std::isfinite(v[0]));
  EXPECT_GT(e[0], 1e-12 * v[0]);
}

TEST(GaussKronrodN, RejectsBadInput) {
  auto f = [](double, double* o) { o[0] = 1.0; };
  double v[1];
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double good[] = {0.0, 1.0}, one[] = {0.0}, back[] = {0.0, 2.0, 1.0}, inf[] = {0.0, HUGE_VAL};
  const double with_nan[] = {0.0, nan};
  expect_rejects([&] { q::gauss_kronrod_n(f, 0, good, 1e-10, 0.0, 10, v); }, "gauss_kronrod_n.n", "0");
  expect_rejects([&] { q::gauss_kronrod_n(f, 1, one, 1e-10, 0.0, 10, v); }, "gauss_kronrod_n.points.size", "1");
  expect_rejects([&] { q::gauss_kronrod_n(f, 1, back, 1e-10, 0.0, 10, v); }, "gauss_kronrod_n.points[2]", "1");
  expect_rejects([&] { q::gauss_kronrod_n(f, 1, inf, 1e-10, 0.0, 10, v); }, "gauss_kronrod_n.points[1]", "inf");
  expect_rejects([&] { q::gauss_kronrod_n(f, 1, with_nan, 1e-10, 0.0, 10, v); }, "gauss_kronrod_n.points[1]", "nan");
  expect_rejects([&] { q::gauss_kronrod_n(f, 1, good, 0.0, 0.0, 10, v); }, "gauss_kronrod_n.rel_tol", "0");
  expect_rejects([&] { q::gauss_kronrod_n(f, 1, good, 1e-10, 0.0, 0, v); }, "gauss_kronrod_n.max_intervals", "0");
}

TEST(Quadrature, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto id = [](double x) { return x; };
  auto idf = [](float x) { return x; };

  expect_rejects([&] { q::trapezoid(id, 0.0, 1.0, 0); }, "trapezoid.panels", "0");
  expect_rejects([&] { q::simpson(id, 0.0, 1.0, 0); }, "simpson.panels", "0");
  expect_rejects([&] { q::boole(id, 0.0, 1.0, -3); }, "boole.panels", "-3");
  expect_rejects([&] { q::simpson(idf, 0.0f, 1.0f, 0); }, "simpson.panels", "0");
  expect_rejects([&] { q::simpson(id, nan, 1.0, 4); }, "simpson.a", "nan");
  expect_rejects([&] { q::boole(id, 0.0, inf, 4); }, "boole.b", "inf");
  expect_rejects([&] { q::trapezoid(idf, 0.0f, std::nanf(""), 4); }, "trapezoid.b", "nan");

  expect_rejects([&] { q::gauss_kronrod(id, nan, 1.0); }, "gauss_kronrod.a", "nan");
  expect_rejects([&] { q::gauss_kronrod(id, 0.0, nan); }, "gauss_kronrod.b", "nan");
  expect_rejects([&] { q::gauss_kronrod(id, 0.0, 1.0, -0.25); }, "gauss_kronrod.rel_tol", "-0.25");
  expect_rejects([&] { q::gauss_kronrod(id, 0.0, 1.0, 1e-10, -2.5); }, "gauss_kronrod.abs_tol", "-2.5");
  expect_rejects([&] { q::gauss_kronrod(id, 0.0, 1.0, 0.0, 0.0); }, "gauss_kronrod.rel_tol", "0");
  expect_rejects([&] { q::gauss_kronrod(id, 0.0, 1.0, nan); }, "gauss_kronrod.rel_tol", "nan");
  expect_rejects([&] { q::gauss_kronrod(id, 0.0, 1.0, 1e-10, 0.0, 0); }, "gauss_kronrod.max_intervals", "0");

  expect_rejects([&] { q::tanh_sinh(id, nan, 1.0); }, "tanh_sinh.a", "nan");
  expect_rejects([&] { q::tanh_sinh(id, 0.0, inf); }, "tanh_sinh.b", "inf");
  expect_rejects([&] { q::tanh_sinh(id, 0.0, 1.0, -0.125); }, "tanh_sinh.rel_tol", "-0.125");
  expect_rejects([&] { q::tanh_sinh(id, 0.0, 1.0, 1e-12, -1.0); }, "tanh_sinh.abs_tol", "-1");
  expect_rejects([&] { q::tanh_sinh(id, 0.0, 1.0, 1e-12, 0.0, 1); }, "tanh_sinh.max_levels", "1");

  expect_rejects([&] { q::trapezoid_error_bound(0.0, 1.0, 0, 1.0); }, "trapezoid_error_bound.panels", "0");
  expect_rejects([&] { q::simpson_error_bound(nan, 1.0, 2, 1.0); }, "simpson_error_bound.a", "nan");
  expect_rejects([&] { q::boole_error_bound(0.0, 1.0, 2, -4.0); }, "boole_error_bound.max_abs_d6", "-4");
  expect_rejects([&] { q::simpson_panels_for(0.0, 1.0, 1.0, 0.0); }, "simpson_panels_for.tol", "0");
  expect_rejects([&] { q::boole_panels_for(0.0, 1.0, 1.0, -0.5); }, "boole_panels_for.tol", "-0.5");
  expect_rejects([&] { q::boole_panels_for(0.0, 1.0, nan, 1e-6); }, "boole_panels_for.max_abs_d6", "nan");
  expect_rejects([&] { q::simpson_panels_for(0.0, inf, 1.0, 1e-6); }, "simpson_panels_for.b", "inf");
}

}  // namespace

// Gauss–Legendre: n points integrate x^k exactly on [−1, 1] for k ≤ 2n − 1 (∫ x^k = 2/(k + 1) for
// even k, 0 for odd), and x^{2n} with exactly the classical error
// ∫ − Q = 2^{2n+1} (n!)⁴ / ((2n + 1) ((2n)!)²) (the rule is real, not a lucky fit); nodes ascending
// and symmetric.  The sum of n products of O(1) terms rounds to ≤ ~n ulp: 1e-14 absolute.
TEST(GaussLegendre, ExactToDegreeTwoNMinusOne) {
  for (int n : {1, 2, 3, 5, 8, 13, 24}) {
    const media::quad::GaussLegendreRule r = media::quad::gauss_legendre(n);
    ASSERT_EQ(r.x.size(), std::size_t(n));
    for (int i = 0; i + 1 < n; ++i) EXPECT_LT(r.x[std::size_t(i)], r.x[std::size_t(i + 1)]);
    for (int i = 0; i < n; ++i) EXPECT_NEAR(r.x[std::size_t(i)], -r.x[std::size_t(n - 1 - i)], 1e-15);
    for (int k = 0; k <= 2 * n; ++k) {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += r.w[std::size_t(i)] * std::pow(r.x[std::size_t(i)], k);
      const double exact = (k % 2 == 1) ? 0.0 : 2.0 / (k + 1);
      if (k <= 2 * n - 1) {
        EXPECT_NEAR(s, exact, 1e-14) << n << " " << k;
      } else {
        const double err = std::exp((2 * n + 1) * std::log(2.0) + 4 * std::lgamma(n + 1.0) -
                                    std::log(2.0 * n + 1) - 2 * std::lgamma(2 * n + 1.0));
        EXPECT_NEAR(exact - s, err, 1e-9 * err + 1e-14) << n << " " << k;
      }
    }
  }
  EXPECT_THROW(media::quad::gauss_legendre(0), media::ValidationError);
}
