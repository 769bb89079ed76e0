# SPDX-License-Identifier: Apache-2.0
"""Fitting analytic phase functions to a tabulated curve (include/media/fit/fit.h): K HG lobes
(1 ≤ K ≤ 4) or HG + Draine (Jendersie & d'Eon 2023), by Ceres in log space with solid-angle
weights.  ``available`` is False when polyvol was built without Ceres (POLYVOL_FIT=OFF)."""

import numpy as np

from ._polyvol import fit as _core
from ._polyvol import Medium

available = bool(_core.available)
if available:
    FitLobe = _core.FitLobe
    FitResult = _core.FitResult
    validate_curve = _core.validate_curve


def fit_phase(mu, value, lobes=2, *, hg_draine=False, starts=8, robust=False, sigma_s_total=1.0):
    """Fits a curve p(μ) (any normalisation; ≥ 8 samples, μ strictly increasing in [−1, 1]).

    Minimises Σ w_j (ln p_fit − ln p_data)² with trapezoid weights w_j; ``robust`` uses a Cauchy
    loss.  Returns a FitResult: lobes, rms_log_error, mean_cosine_error, forward/backward_error,
    medium_json_fragment, evaluate(mu), terms(sigma_s_total)."""
    return _core.fit_phase(np.asarray(mu, dtype=np.float64), np.asarray(value, dtype=np.float64), int(lobes),
                           bool(hg_draine), int(starts), bool(robust), sigma_s_total)


def evaluate_fit(result, mu):
    """p_fit(μ) [1/sr] of a FitResult (vectorised)."""
    return result.evaluate(mu)


def fitted_terms(result, sigma_s_total=1.0):
    """The fitted lobes as PhaseTerms, σ_s,i = weight_i × sigma_s_total."""
    return result.terms(sigma_s_total)


def fitted_medium(result, sigma_s_total=1.0, absorption=0.0, name="fit"):
    """A Medium made of the fitted lobes."""
    return Medium(result.terms(sigma_s_total), absorption, "physical", name)


__all__ = ["available", "fit_phase", "evaluate_fit", "fitted_terms", "fitted_medium", "FitLobe", "FitResult",
           "validate_curve"]
