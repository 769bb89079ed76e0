// SPDX-License-Identifier: Apache-2.0
// Fitting analytic phase functions to a tabulated phase curve: a mixture of K
// Henyey–Greenstein lobes, or the HG + Draine family of Jendersie & d'Eon 2023, by nonlinear least
// squares (Ceres, autodiff through the same kernels as rendering: media/kernels/phase.h).
//
// What is minimised.  The curve is first normalised, p_data = value / (2π ∫ value dμ) with the
// trapezoid rule in μ over the given samples, so any normalisation of the input is accepted (the
// samples should span μ ∈ [−1, 1]; a partial range is normalised over what it covers).  Then
//
//   E = Σ_j w_j (log p_fit(μ_j) − log p_data(μ_j))²,   w_j = trapezoid weights in μ (∝ solid angle),
//
// i.e. a relative (log) error, weighted by the solid angle each sample stands for.  A log error
// treats the forward peak and the backward glory alike (a linear error would ignore everything
// outside the peak).  Samples with value 0 have no logarithm and are left out of E and of the
// error measures (they still count in the normalisation).
//
// Parameterisation (no bounds needed, no invalid state reachable): weights on the simplex by
// softmax of K logits (the first fixed at 0), g_k = tanh(a_k) so |g| < 1 smoothly; Draine's
// α = exp(b), b ≤ 8.  Multi-start from deterministic seeds; the lowest E wins.
//
// Errors: bad curves or options throw media::ValidationError naming the field ("curve.mu[3]",
// "options.lobes"); std::runtime_error if no start produced a usable solution.
#ifndef MEDIA_FIT_H
#define MEDIA_FIT_H

#include <string>
#include <vector>

#include "media/color.h"
#include "media/parallel.h"
#include "media/phase.h"
#include "media/phase_curve.h"

namespace media {

// Whether `curve` is valid (media/phase_curve.h); throws ValidationError naming the field.
void validate(const PhaseCurve& curve);

struct FitOptions {
  int lobes = 2;           // K HG lobes, 1 ≤ K ≤ 4 (ignored when hg_draine)
  bool hg_draine = false;  // fit (1 − w) HG(g_hg) + w Draine(g_d, α) instead (4 parameters)
  int starts = 8;          // multi-start count ≥ 1 (start 0 is a fixed spread, the rest seeded)
  bool robust = false;     // Cauchy loss, scale 0.25 in log p (≈ 25 % relative error)
  Rgb sigma_s_total{1.0};  // total σ_s used for medium_json_fragment / fitted_terms, ≥ 0
  // Polled before each start and after each solver iteration; once requested, fit_phase throws
  // media::Cancelled (within one iteration: milliseconds).
  const Cancel* cancel = nullptr;
};

struct FitLobe {
  PhaseType type = PhaseType::henyey_greenstein;  // henyey_greenstein or draine
  double weight = 0.0;  // mixture weight; the weights sum to 1
  double g = 0.0;
  double alpha = 0.0;  // draine only
};

struct FitResult {
  std::vector<FitLobe> lobes;  // HG lobes sorted by decreasing g; HG + Draine: HG first
  double rms_log_error = 0.0;  // sqrt(Σ w_j Δ_j² / Σ w_j), Δ_j = log p_fit − log p_data (natural log)
  // g_fit − g_data: the fit's closed-form mean cosine minus the data's (trapezoid in μ of the
  // normalised curve; this carries the curve's own quadrature error).
  double mean_cosine_error = 0.0;
  // (p_fit − p_data)/p_data at the last sample (largest μ, forward) and the first (smallest μ).
  double forward_error = 0.0;
  double backward_error = 0.0;
  double data_mean_cosine = 0.0;  // g_data as above
  double cost = 0.0;              // the winning start's final Ceres cost (½ Σ ρ(r²))
  int starts_usable = 0;          // starts whose solution Ceres reported usable
  // The lobes as a JSON array of medium terms, σ_s = weight × options.sigma_s_total; a full medium
  // is  {"polyvol_medium": 1, "absorption": [0, 0, 0], "terms": <fragment>}.
  std::string medium_json_fragment;
};

FitResult fit_phase(const PhaseCurve& curve, const FitOptions& options = {});

// The fitted lobes as medium terms, σ_s,i = weight_i × sigma_s_total.
std::vector<PhaseTerm> fitted_terms(const FitResult& result, const Rgb& sigma_s_total = Rgb(1.0));

// p_fit(μ) of a result (normalised, 1/sr).
double evaluate_fit(const FitResult& result, double mu);

}  // namespace media

#endif  // MEDIA_FIT_H
