// SPDX-License-Identifier: Apache-2.0
// A phase function given as values on a μ grid (measured or computed curves).
//
// The function is the piecewise-linear interpolant of (μ_j, p_j) on a strictly increasing grid
// from μ = -1 to μ = +1, rescaled on construction so that 2π ∫ p dμ = 1 exactly (for the
// interpolant, the trapezoid rule is exact).  Sampling inverts the piecewise-quadratic CDF in
// closed form, so samples follow the interpolant exactly, and pdf() is that same interpolant.
#ifndef MEDIA_TABULATED_PHASE_H
#define MEDIA_TABULATED_PHASE_H

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "errors.h"
#include "kernels/prelude.h"

namespace media {

class TabulatedPhase {
 public:
  // mu: strictly increasing, mu.front() == -1, mu.back() == +1, at least 2 points.
  // value: same size, finite, >= 0, not all zero; any normalisation and any scale (it is
  // rescaled without overflow: values near 1e308 or subnormal ones normalise like any other).
  // `field` prefixes the error messages (e.g. "terms[2]").
  TabulatedPhase(std::vector<double> mu, std::vector<double> value, std::string_view field = "table")
      : mu_(std::move(mu)), p_(std::move(value)), raw_(p_) {
    const std::string f(field);
    if (mu_.size() < 2) fail(f + ".mu.size", double(mu_.size()), "needs at least 2 points");
    if (p_.size() != mu_.size()) {
      fail(f + ".value.size", double(p_.size()), "must equal mu.size = " + std::to_string(mu_.size()));
    }
    if (mu_.front() != -1.0) fail(f + ".mu[0]", mu_.front(), "must be exactly -1");
    if (mu_.back() != 1.0) fail(f + ".mu[last]", mu_.back(), "must be exactly +1");
    double peak = 0.0;
    for (std::size_t j = 0; j < mu_.size(); ++j) {
      require_closed_range(f + ".mu[" + std::to_string(j) + "]", mu_[j], -1.0, 1.0);
      require_nonnegative(f + ".value[" + std::to_string(j) + "]", p_[j]);
      if (j > 0 && !(mu_[j] > mu_[j - 1])) {
        fail(f + ".mu[" + std::to_string(j) + "]", mu_[j], "must be strictly increasing");
      }
      peak = std::max(peak, p_[j]);
    }
    // Normalised in two steps so that no intermediate overflows or underflows whatever the
    // values' scale (1e308 or 1e-320 alike): first by the peak (values in [0, 1]), then by the
    // mass of those, which lies in [Δμ_min · 2π/2, 4π].
    if (!(peak > 0.0)) fail(f + ".value", 0.0, "integrates to zero over the sphere");
    for (double& v : p_) v /= peak;
    double mass = 0.0;
    for (std::size_t j = 0; j + 1 < mu_.size(); ++j) mass += 0.5 * (mu_[j + 1] - mu_[j]) * (p_[j] + p_[j + 1]);
    mass *= 2.0 * MEDIA_PI;
    for (double& v : p_) v /= mass;
    cdf_.assign(mu_.size(), 0.0);
    double first = 0.0;
    for (std::size_t j = 0; j + 1 < mu_.size(); ++j) {
      const double h = mu_[j + 1] - mu_[j];
      cdf_[j + 1] = cdf_[j] + 2.0 * MEDIA_PI * 0.5 * h * (p_[j] + p_[j + 1]);
      // ∫ μ p over the cell for the linear interpolant, exactly.
      first += h * (p_[j] * (2.0 * mu_[j] + mu_[j + 1]) + p_[j + 1] * (mu_[j] + 2.0 * mu_[j + 1])) / 6.0;
    }
    mean_cosine_ = 2.0 * MEDIA_PI * first / cdf_.back();
  }

  // p(μ) of the normalised interpolant, 1/sr (μ through checked_mu, media/errors.h).
  double evaluate(double mu) const {
    mu = checked_mu(mu);
    const std::size_t j = cell(mu);
    const double t = (mu - mu_[j]) / (mu_[j + 1] - mu_[j]);
    return p_[j] + (p_[j + 1] - p_[j]) * t;
  }
  double pdf(double mu) const { return evaluate(mu); }

  // μ with density 2π p(μ), for u ∈ [0, 1] (ValidationError "u" otherwise).  Within a cell with end values a, b the fraction f of
  // its mass is reached at t solving (b − a)t²/2 + a t = f(a + b)/2; the rationalised root
  // t = f(a + b)/(a + √(a² + (b − a) f (a + b))) is stable for a = b, a = 0 and b = 0.
  double sample(double u) const {
    require_closed_range("u", u, 0.0, 1.0);
    const double target = u * cdf_.back();
    auto it = std::upper_bound(cdf_.begin(), cdf_.end(), target);
    std::size_t j = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - cdf_.begin() - 1, 0), mu_.size() - 2);
    const double m = cdf_[j + 1] - cdf_[j];
    const double frac = m > 0.0 ? std::clamp((target - cdf_[j]) / m, 0.0, 1.0) : 0.0;
    const double a = p_[j], b = p_[j + 1];
    const double den = a + std::sqrt(std::max(a * a + (b - a) * frac * (a + b), 0.0));
    const double t = den > 0.0 ? frac * (a + b) / den : frac;
    return mu_[j] + t * (mu_[j + 1] - mu_[j]);
  }

  double mean_cosine() const { return mean_cosine_; }
  const std::vector<double>& mu() const { return mu_; }
  const std::vector<double>& values() const { return p_; }  // normalised
  // The values as given (what a file stores, so that reading it back is bit-exact).
  const std::vector<double>& raw_values() const { return raw_; }

 private:
  std::size_t cell(double mu) const {
    auto it = std::upper_bound(mu_.begin(), mu_.end(), mu);
    const std::ptrdiff_t j = (it - mu_.begin()) - 1;
    return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(j, 0, std::ptrdiff_t(mu_.size()) - 2));
  }
  std::vector<double> mu_, p_, raw_, cdf_;
  double mean_cosine_ = 0.0;
};

}  // namespace media

#endif  // MEDIA_TABULATED_PHASE_H
