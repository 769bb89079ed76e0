// SPDX-License-Identifier: Apache-2.0
// Importance sampling for every phase type.
//
// Closed-form inverse CDFs (kernels/phase_sampling.h) for isotropic, Rayleigh, HG, Mie-Hazy and
// Mie-Murky; exact inversion of the interpolant for tabulated phases; and for Cornette–Shanks and
// Draine a tabulated inverse in a warped variable: w = CDF_HG(g; μ) ∈ [0, 1].  In w the Draine
// density is q(w) = p(μ)/p_HG(μ) ∝ 1 + αμ², smooth and bounded (the HG warp absorbs the forward
// peak however large |g| is), so a piecewise-linear q on a uniform w grid of `cells` cells is
// accurate to O(cells⁻²).  The error is largest at the backward end, where w(μ) is flattest:
// there q'' ≈ 2(dμ/dw)² q-ish with dμ/dw = 1/(2π p_HG(−1)), and the linear-interpolation error
// h²/8·|q''|/q is 1.5e-4 for g = 0.8 at 1024 cells, 2.3e-6 at the default 8192 (tested ≤ 1e-5 for
// |g| ≤ 0.8; it grows like (1 + g)⁶/(1 − g²)² towards |g| → 1).
// Jendersie–d'Eon picks its HG or Draine component with probability 1 − w_D, w_D (exact).
//
// sample(u) returns μ; pdf(μ) is the density of the sampler's own distribution in solid angle,
// so sample and pdf always agree; it equals the phase function exactly for the closed-form types
// and within the stated table error for the others.
#ifndef MEDIA_PHASE_SAMPLER_H
#define MEDIA_PHASE_SAMPLER_H

#include <cmath>
#include <memory>
#include <vector>

#include "kernels/phase_sampling.h"
#include "phase.h"
#include "tabulated_phase.h"

namespace media {

// Tabulated inverse of a density given as a ratio to HG(g_warp).
class WarpedPhaseTable {
 public:
  template <class F>
  WarpedPhaseTable(F&& phase, double g_warp, int cells) : g_(g_warp), q_(std::size_t(cells) + 1) {
    for (int j = 0; j <= cells; ++j) {
      const double w = double(j) / cells;
      const double mu = kernels::sample_hg(w, g_);
      q_[std::size_t(j)] = phase(mu) / kernels::phase_hg(mu, g_);
    }
    // The table in w is a TabulatedPhase in disguise: reuse its exact sampler on the w axis
    // mapped to [-1, 1].
    std::vector<double> axis(q_.size());
    for (std::size_t j = 0; j < axis.size(); ++j) axis[j] = -1.0 + 2.0 * double(j) / cells;
    axis.front() = -1.0;
    axis.back() = 1.0;
    inner_ = std::make_unique<TabulatedPhase>(axis, q_, "warp");
  }
  double sample(double u) const {
    const double s = inner_->sample(u);  // in [-1, 1]
    return kernels::sample_hg(0.5 * (s + 1.0), g_);
  }
  // density in solid angle: q̂(w(μ)) · p_HG(μ), q̂ normalised so that ∫ q̂ dw = 1.
  double pdf(double mu) const {
    const double w = kernels::cdf_hg(mu, g_);
    // inner density in its axis s = 2w − 1 is ∫ 2π·inner ds = 1, so the w density is 4π·inner.
    return 4.0 * MEDIA_PI * inner_->evaluate(2.0 * w - 1.0) * kernels::phase_hg(mu, g_);
  }

 private:
  double g_;
  std::vector<double> q_;
  std::unique_ptr<TabulatedPhase> inner_;
};

// Samples any phase type: by its row's closed-form or exact inverse (phase_types.h `sample`), or
// by its row's mixture (1 − w)·HG(g_hg) + w·f with f tabulated in the HG(g_warp) warp.
class PhaseSampler {
 public:
  explicit PhaseSampler(PhaseFunction phase, int cells = 8192) : phase_(std::move(phase)) {
    phase_.validate();
    if (cells < 4) fail("cells", double(cells), "must be >= 4");
    const PhaseTypeInfo& row = phase_type_info(phase_.type);
    sample_ = row.sample;
    if (!sample_) {
      mix_ = row.mixture(phase_);
      warp_a_ = std::make_shared<WarpedPhaseTable>(mix_.warped, mix_.g_warp, cells);
    }
  }

  // μ for u ∈ [0, 1] (ValidationError "u" outside it, and for u2); a mixture with an HG component
  // (jendersie_deon) needs a second uniform u2 for the component choice (other types ignore it).
  double sample(double u, double u2 = 0.5) const {
    require_closed_range("u", u, 0.0, 1.0);
    require_closed_range("u2", u2, 0.0, 1.0);
    if (sample_) return sample_(phase_, u);
    if (mix_.w == 1.0) return warp_a_->sample(u);
    return u2 < mix_.w ? warp_a_->sample(u) : kernels::sample_hg(u, mix_.g_hg);
  }

  double pdf(double mu) const {
    mu = checked_mu(mu);
    if (sample_) return phase_.evaluate(mu);
    if (mix_.w == 1.0) return warp_a_->pdf(mu);
    return (1.0 - mix_.w) * kernels::phase_hg(mu, mix_.g_hg) + mix_.w * warp_a_->pdf(mu);
  }

  const PhaseFunction& phase() const { return phase_; }

 private:
  PhaseFunction phase_;
  double (*sample_)(const PhaseFunction&, double u) = nullptr;
  PhaseMixture mix_;
  std::shared_ptr<WarpedPhaseTable> warp_a_;
};

}  // namespace media

#endif  // MEDIA_PHASE_SAMPLER_H
