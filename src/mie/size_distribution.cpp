// SPDX-License-Identifier: Apache-2.0
// Number size distributions (log-normal, Hansen & Travis gamma) and the radius quadrature that
// integrates Mie cross sections over them.  The rules and their error are stated in media/mie/mie.h.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "media/errors.h"
#include "media/mie/mie.h"
#include "media/quadrature.h"

namespace media::mie {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kGaussOrder = 8;

// ---- The radius rule: 8-point Gauss–Legendre (media::quad) per panel in ln r --------------------
struct GaussRule {
  std::array<double, kGaussOrder> x{};
  std::array<double, kGaussOrder> w{};
  double max_gap = 0.0;  // largest gap between adjacent nodes, as a fraction of the interval (2)
};

const GaussRule& gauss_rule() {
  static const GaussRule rule = [] {
    GaussRule r;
    const quad::GaussLegendreRule gl = quad::gauss_legendre(static_cast<int>(kGaussOrder));
    std::copy(gl.x.begin(), gl.x.end(), r.x.begin());
    std::copy(gl.w.begin(), gl.w.end(), r.w.begin());
    const int n = static_cast<int>(kGaussOrder);
    double gap = 1.0 + r.x[0];
    for (int i = 1; i < n; ++i) gap = std::max(gap, r.x[i] - r.x[i - 1]);
    r.max_gap = std::max(gap, 1.0 - r.x[n - 1]) / 2.0;
    return r;
  }();
  return rule;
}

// log1p(d) − d without the cancellation of the naive form near d = 0.
double log1p_minus(double d) {
  if (std::abs(d) < 1e-2) {
    // −d²/2 + d³/3 − d⁴/4 + …, truncated where the next term is < 1e-20 relative.
    double term = -d * d / 2.0, sum = term;
    for (int k = 3; k < 14; ++k) {
      term *= -d * (k - 1.0) / k;
      sum += term;
    }
    return sum;
  }
  return std::log1p(d) - d;
}

// R(κ) = ln Γ(κ) − (κ ln κ − κ + ½ ln(2π/κ)), the Stirling remainder, accurate for all κ > 0
// (direct lgamma below 10, the asymptotic series above, where the direct difference cancels).
double stirling_remainder(double kappa) {
  if (kappa < 10.0) {
    return std::lgamma(kappa) - (kappa * std::log(kappa) - kappa + 0.5 * std::log(2.0 * kPi / kappa));
  }
  const double r = 1.0 / kappa, r2 = r * r;
  return r * (1.0 / 12.0 - r2 * (1.0 / 360.0 - r2 * (1.0 / 1260.0 - r2 / 1680.0)));
}

// Trigamma ψ1(κ) = Var(ln T) for T ~ Gamma(κ): recurrence up to 6, then the asymptotic series.
double trigamma(double kappa) {
  double acc = 0.0;
  while (kappa < 6.0) {
    acc += 1.0 / (kappa * kappa);
    kappa += 1.0;
  }
  const double r = 1.0 / kappa, r2 = r * r;
  return acc + r + r2 / 2.0 + r * r2 * (1.0 / 6.0 - r2 * (1.0 / 30.0 - r2 * (1.0 / 42.0 - r2 / 30.0)));
}

// Roots of h(y) = y − 1 − ln y = c (c > 0): below 1 and above 1.  Newton, monotone branches.
double chernoff_root_below(double c) {
  // In v = −ln y: v + e^{−v} − 1 = c, increasing in v > 0.
  double v = c > 1.0 ? c + 1.0 : std::sqrt(2.0 * c);
  for (int it = 0; it < 100; ++it) {
    const double f = v + std::exp(-v) - 1.0 - c;
    const double df = 1.0 - std::exp(-v);
    const double dv = f / df;
    v = std::max(v - dv, v / 2.0);
    if (std::abs(dv) <= 1e-15 * v) break;
  }
  return std::exp(-v);
}
double chernoff_root_above(double c) {
  double y = 1.0 + std::sqrt(2.0 * c) + c;
  for (int it = 0; it < 100; ++it) {
    const double f = y - 1.0 - std::log(y) - c;
    const double dy = f / (1.0 - 1.0 / y);
    y = std::max(y - dy, 1.0 + (y - 1.0) / 2.0);
    if (std::abs(dy) <= 1e-15 * y) break;
  }
  return y;
}

// t such that ½ erfc(t/√2) = p (the upper-tail standard normal quantile), by bisection.
double normal_upper_quantile(double p) {
  double lo = 0.0, hi = 40.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(mid / std::sqrt(2.0)) > p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// The distribution as seen by the quadrature, in u = ln r.
struct Shape {
  bool lognormal = true;
  double mu = 0.0;     // log-normal: ln r_g
  double s = 0.0;      // log-normal: ln σ_g
  double kappa = 0.0;  // gamma shape (1 − 2b)/b
  double theta = 0.0;  // gamma scale a b (µm)
};

Shape shape_of(const SizeDistribution& d) {
  Shape sh;
  if (const auto* ln = std::get_if<LogNormal>(&d)) {
    require_positive("log_normal.median_radius_um", ln->median_radius_um);
    require_finite("log_normal.geometric_std_dev", ln->geometric_std_dev);
    if (!(ln->geometric_std_dev > 1.0)) {
      fail("log_normal.geometric_std_dev", ln->geometric_std_dev, "must be > 1");
    }
    sh.lognormal = true;
    sh.mu = std::log(ln->median_radius_um);
    sh.s = std::log(ln->geometric_std_dev);
  } else {
    const auto& ga = std::get<Gamma>(d);
    require_positive("gamma.effective_radius_um", ga.effective_radius_um);
    require_open_range("gamma.effective_variance", ga.effective_variance, 0.0, 0.5);
    const double b = ga.effective_variance;
    sh.lognormal = false;
    sh.kappa = (1.0 - 2.0 * b) / b;
    sh.theta = ga.effective_radius_um * b;
  }
  return sh;
}

// Density of u = ln r: f(u) = n(r) r, ∫ f du = 1.
//  log-normal: exp(−(u − μ)²/(2s²)) / (√(2π) s);
//  gamma:      t^κ e^{−t} / Γ(κ), t = r/θ, as exp(κ(ln y − y + 1) + ½ ln(κ/2π) − R(κ)) with
//              y = t/κ and R the Stirling remainder, so a narrow gamma (κ = 1e8) keeps full
//              precision where the naive κ ln t − t − ln Γ(κ) would cancel ~9 digits.
double density_u(const Shape& sh, double u) {
  if (sh.lognormal) {
    const double z = (u - sh.mu) / sh.s;
    return std::exp(-0.5 * z * z) / (std::sqrt(2.0 * kPi) * sh.s);
  }
  const double y = std::exp(u) / (sh.theta * sh.kappa);
  const double e = sh.kappa * log1p_minus(y - 1.0) + 0.5 * std::log(sh.kappa / (2.0 * kPi)) -
                   stirling_remainder(sh.kappa);
  return std::exp(e);
}

// [u_lo, u_hi] of the j-weighted distribution r^j n(r) cut at tail mass ε on each side.
void weighted_quantiles(const Shape& sh, double j, double eps, double& u_lo, double& u_hi) {
  if (sh.lognormal) {
    const double t = normal_upper_quantile(eps);
    const double centre = sh.mu + j * sh.s * sh.s;
    u_lo = centre - t * sh.s;
    u_hi = centre + t * sh.s;
    return;
  }
  const double k = sh.kappa + j;
  const double c = std::log(1.0 / eps) / k;
  u_lo = std::log(sh.theta * k) + std::log(chernoff_root_below(c));
  u_hi = std::log(sh.theta * k * chernoff_root_above(c));
}

// Relative (to its peak) density of the area-weighted distribution r² n(r) in u, and the band
// where it exceeds δ.
void resolved_band(const Shape& sh, double delta, double& u_a, double& u_b) {
  if (sh.lognormal) {
    const double centre = sh.mu + 2.0 * sh.s * sh.s;
    const double w = sh.s * std::sqrt(2.0 * std::log(1.0 / delta));
    u_a = centre - w;
    u_b = centre + w;
    return;
  }
  // r² n(r) r ∝ t^{κ+2} e^{−t}: relative density exp(−(κ+2) h(y)), y = t/(κ+2).
  const double k = sh.kappa + 2.0;
  const double c = std::log(1.0 / delta) / k;
  u_a = std::log(sh.theta * k * chernoff_root_below(c));
  u_b = std::log(sh.theta * k * chernoff_root_above(c));
}

double sd_u(const Shape& sh) { return sh.lognormal ? sh.s : std::sqrt(trigamma(sh.kappa)); }

}  // namespace

double number_density_pdf(const SizeDistribution& d, double radius_um) {
  const Shape sh = shape_of(d);
  require_nonnegative("size_distribution.radius_um", radius_um);
  if (radius_um == 0.0) return 0.0;
  return density_u(sh, std::log(radius_um)) / radius_um;
}

double effective_radius(const SizeDistribution& d) {
  const Shape sh = shape_of(d);
  if (sh.lognormal) return std::exp(sh.mu + 2.5 * sh.s * sh.s);
  return std::get<Gamma>(d).effective_radius_um;
}

double effective_variance(const SizeDistribution& d) {
  const Shape sh = shape_of(d);
  if (sh.lognormal) return std::expm1(sh.s * sh.s);
  return std::get<Gamma>(d).effective_variance;
}

std::vector<RadiusNode> radius_quadrature(const SizeDistribution& d, double wavelength_um,
                                          const QuadratureOptions& options) {
  const Shape sh = shape_of(d);
  require_positive("radius_quadrature.wavelength_um", wavelength_um);
  require_open_range("quadrature.tail_mass", options.tail_mass, 0.0, 1e-3);
  require_positive("quadrature.max_dx", options.max_dx);
  require_open_range("quadrature.resolve_threshold", options.resolve_threshold, 0.0, 1.0);
  if (options.max_nodes < kGaussOrder) {
    fail("quadrature.max_nodes", static_cast<double>(options.max_nodes), "must be >= 8");
  }
  const double k = 2.0 * kPi / wavelength_um;  // x = k r
  const double u_x1 = std::log(1.0 / k);       // x = 1

  // Truncation (media/mie/mie.h): number-weighted lower tail; upper tail of r⁴ n (the forward diffraction
  // peak S11(0)/k² ∝ r⁴ is the most steeply weighted quantity once x > 1), extended to the
  // r⁶-weighted upper tail while that stays in the Rayleigh regime x < 1.
  double lo0 = 0.0, hi0 = 0.0, lo4 = 0.0, hi4 = 0.0, lo6 = 0.0, hi6 = 0.0;
  weighted_quantiles(sh, 0.0, options.tail_mass, lo0, hi0);
  weighted_quantiles(sh, 4.0, options.tail_mass, lo4, hi4);
  weighted_quantiles(sh, 6.0, options.tail_mass, lo6, hi6);
  double u_lo = lo0;
  const double u_hi = std::max(hi4, std::min(hi6, u_x1));
  u_lo = std::max(u_lo, std::log(kMinSizeParameter / k));
  if (std::exp(u_hi) * k > kMaxSizeParameter) {
    fail("radius_quadrature.upper_radius_um", std::exp(u_hi),
         "the size distribution reaches x = " + format_value(std::exp(u_hi) * k) +
             " > 1e4 at wavelength " + format_value(wavelength_um) + " µm");
  }

  double u_a = 0.0, u_b = 0.0;
  resolved_band(sh, options.resolve_threshold, u_a, u_b);
  const double h_shape = std::min(0.25, 0.5 * sd_u(sh));
  const GaussRule& gr = gauss_rule();

  // Walk the panels.
  std::vector<double> edges{u_lo};
  for (double u = u_lo; u < u_hi;) {
    double h = h_shape;
    if (u + h > u_a && u < u_b) {
      // The largest node gap in x on [u, u + h] is ≤ max_gap·h·x(u + h) = max_gap·h·x(u)e^h;
      // require h e^h ≤ c.  h = c e^{−c} satisfies it (c e^{−c} ≤ the root) and is within
      // e^{−c + root} ≈ 1 − O(c²) of the root for the small c where it applies.
      const double c = options.max_dx / (gr.max_gap * k * std::exp(u));
      if (h * std::exp(h) > c) h = std::min(h, c * std::exp(-c));
    }
    const double next = std::min(u + h, u_hi);
    edges.push_back(next);
    u = next;
    if (edges.size() * kGaussOrder > options.max_nodes) {
      fail("quadrature.max_nodes", static_cast<double>(options.max_nodes),
           "is too small for this distribution at max_dx = " + format_value(options.max_dx) +
               " (raise max_nodes or max_dx)");
    }
  }

  std::vector<RadiusNode> nodes;
  nodes.reserve((edges.size() - 1) * kGaussOrder);
  for (std::size_t p = 0; p + 1 < edges.size(); ++p) {
    const double a = edges[p], b = edges[p + 1];
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    for (std::size_t i = 0; i < kGaussOrder; ++i) {
      const double u = mid + half * gr.x[i];
      const double w = half * gr.w[i] * density_u(sh, u);
      if (w > 0.0) nodes.push_back({std::exp(u), w});
    }
  }
  return nodes;
}

}  // namespace media::mie
