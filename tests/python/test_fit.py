# SPDX-License-Identifier: Apache-2.0
"""polyvol.fit: recovers known HG mixtures; evaluate vs numpy; errors."""

import numpy as np
import pytest

import polyvol
from conftest import np_hg

pytestmark = pytest.mark.skipif(not polyvol.fit.available, reason="built without polyvol::fit (Ceres)")


def test_recovers_hg_mixture():
    mu = np.linspace(-1, 1, 401)
    data = 0.7 * np_hg(mu, 0.83) + 0.3 * np_hg(mu, -0.27)
    r = polyvol.fit.fit_phase(mu, data * 17.0, lobes=2)  # any normalisation is accepted
    g = sorted(l.g for l in r.lobes)
    # The model contains the data, but media/fit/fit.h normalises the data by the trapezoid rule, which for
    # 401 samples of the g = 0.83 peak is off by eps = |ln(2π ∫_trap p)|; a normalised fit cannot
    # follow that constant log offset, so the rms log error is ≈ eps and g moves at that order.
    eps = abs(np.log(2 * np.pi * np.trapz(data, mu)))
    assert 1e-5 < eps < 1e-2
    assert r.rms_log_error < 1.5 * eps
    assert g == pytest.approx([-0.27, 0.83], abs=2 * eps)
    ref = sum(l.weight * np_hg(mu, l.g) for l in r.lobes)
    np.testing.assert_allclose(r.evaluate(mu), ref, rtol=1e-12)
    med = polyvol.fit.fitted_medium(r, sigma_s_total=0.05)
    np.testing.assert_allclose(med.sigma_s, 0.05, rtol=1e-12)
    assert len(polyvol.fit.fitted_terms(r)) == 2 and "henyey_greenstein" in r.medium_json_fragment


def test_errors():
    with pytest.raises(ValueError, match="curve"):
        polyvol.fit.fit_phase([0, 1], [1, 1])
    with pytest.raises(ValueError, match="lobes"):
        polyvol.fit.fit_phase(np.linspace(-1, 1, 20), np.ones(20), lobes=9)
