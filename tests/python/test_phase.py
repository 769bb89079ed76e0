# SPDX-License-Identifier: Apache-2.0
"""polyvol.phase against independent numpy formulas; normalisation, mean cosine, sampling,
broadcasting and errors."""

import numpy as np
import pytest

import polyvol
from polyvol import phase as P
from conftest import (np_cornette_shanks, np_draine, np_hg, np_jd, np_mie_hazy, np_mie_murky, np_rayleigh,
                      mu_rule, sphere_integral)

MU = np.concatenate([[-1.0, -0.999, -0.31, 0.0, 0.27, 0.93, 0.9999, 1.0], np.linspace(-1, 1, 41)])
GS = [-0.83, -0.21, 0.0, 0.37, 0.9]

# Both sides are double; the C++ uses cancellation-free forms where numpy's textbook forms lose
# log10(1/(1 − |g|)²) ≤ 2 digits at |g| = 0.9, so 1e-12 relative covers both roundings.
REL = 1e-12


@pytest.mark.parametrize("g", GS)
def test_hg_cs_draine_match_numpy(g):
    np.testing.assert_allclose(P.henyey_greenstein(MU, g), np_hg(MU, g), rtol=REL)
    np.testing.assert_allclose(P.cornette_shanks(MU, g), np_cornette_shanks(MU, g), rtol=REL)
    for a in (0.0, 0.61, 23.0):
        np.testing.assert_allclose(P.draine(MU, g, a), np_draine(MU, g, a), rtol=REL)


def test_simple_shapes_match_numpy():
    np.testing.assert_allclose(P.isotropic(MU), np.full_like(MU, 1 / (4 * np.pi)), rtol=1e-15)
    np.testing.assert_allclose(P.rayleigh(MU), np_rayleigh(MU), rtol=1e-14)
    np.testing.assert_allclose(P.mie_hazy(MU), np_mie_hazy(MU), rtol=1e-14)
    np.testing.assert_allclose(P.mie_murky(MU), np_mie_murky(MU), rtol=1e-13)


@pytest.mark.parametrize("d", [0.07, 0.43, 2.9, 10.0, 37.0])
def test_jendersie_deon_matches_paper_formula(d):
    # Draine with α up to 250 and g_HG near 1 for large drops: the numpy form loses ≤ 3 digits.
    np.testing.assert_allclose(P.jendersie_deon(MU, d), np_jd(MU, d), rtol=1e-11)


@pytest.mark.parametrize("f", [
    P.isotropic, P.rayleigh, P.mie_hazy, P.mie_murky,
    lambda m: P.henyey_greenstein(m, 0.9), lambda m: P.henyey_greenstein(m, -0.83),
    lambda m: P.cornette_shanks(m, 0.37), lambda m: P.draine(m, -0.21, 23.0),
    lambda m: P.jendersie_deon(m, 10.0), lambda m: P.jendersie_deon(m, 0.43)])
def test_normalised(f):
    # graded composite Gauss–Legendre (conftest.mu_rule): rounding-level, 1e-12 is the bar.
    assert sphere_integral(f) == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("g", GS)
def test_mean_cosine_of_hg_is_g(g):
    x, w = mu_rule()
    assert 2 * np.pi * np.sum(w * x * P.henyey_greenstein(x, g)) == pytest.approx(g, abs=1e-12)


@pytest.mark.parametrize("g", [-0.83, -0.21, 0.37, 0.9])
def test_sample_hg_inverts_the_numpy_cdf(g):
    u = np.linspace(0, 1, 101)
    mu = P.sample_hg(u, g)
    cdf = (1 - g * g) / (2 * g) * ((1 + g * g - 2 * g * mu) ** -0.5 - 1 / (1 + g))
    # CDF'(μ) ≤ 2π max p ≈ (1+g)/(2(1−g)²) = 95 at g = 0.9: 1e-10 in u allows ~1e-12 in μ.
    np.testing.assert_allclose(cdf, u, atol=1e-10)
    np.testing.assert_allclose(P.cdf_hg(mu, g), u, atol=1e-10)


def test_closed_form_samplers_invert_numpy_cdfs():
    u = np.linspace(0, 1, 101)
    mu = P.sample_rayleigh(u)
    np.testing.assert_allclose((mu ** 3 + 3 * mu + 4) / 8, u, atol=1e-13)
    np.testing.assert_allclose(P.sample_isotropic(u), 2 * u - 1, atol=0)
    for f, n in ((P.sample_mie_hazy, 9), (P.sample_mie_murky, 33)):
        x = (1 + f(u)) / 2  # CDF = (x + x^n)/2
        np.testing.assert_allclose((x + x ** n) / 2, u, atol=1e-13)


@pytest.mark.parametrize("kind,sample,pdf,params,ref", [
    ("cornette_shanks", P.sample_cornette_shanks, P.pdf_cornette_shanks, (0.37,), np_cornette_shanks),
    ("draine", P.sample_draine, P.pdf_draine, (-0.61, 1.7), np_draine),
])
def test_tabulated_samplers(kind, sample, pdf, params, ref):
    # phase_sampler.h: pdf within 1e-5 relative of the phase function for |g| ≤ 0.8 at 8192 cells.
    mu = np.linspace(-1, 1, 57)
    np.testing.assert_allclose(pdf(mu, *params), ref(mu, *params), rtol=1e-5)
    # CDF of the samples by numpy quadrature of the phase: a 1e-5 density error integrates to
    # ≤ 1e-5 in the CDF.
    u = np.linspace(0.01, 0.99, 25)
    m = sample(u, *params)
    x, w = np.polynomial.legendre.leggauss(200)
    cdf = np.array([2 * np.pi * np.sum(0.5 * (mi + 1) * w * ref(-1 + 0.5 * (mi + 1) * (x + 1), *params)) for mi in m])
    np.testing.assert_allclose(cdf, u, atol=1e-5)


def test_jendersie_deon_sampler_mixture():
    d = 10.0
    mu = np.linspace(-1, 0.99, 41)
    np.testing.assert_allclose(P.pdf_jendersie_deon(mu, d), np_jd(mu, d), rtol=1e-5)
    s = P.PhaseSampler("jendersie_deon", diameter_um=d)
    assert s.kind == "jendersie_deon"
    assert np.all(np.abs(s.sample(np.linspace(0, 1, 11), 0.99)) <= 1)


def test_broadcasting_and_dtypes():
    mu = np.linspace(-1, 1, 5)[:, None]
    g = np.array([-0.3, 0.0, 0.37])
    out = P.henyey_greenstein(mu, g)
    assert out.shape == (5, 3) and out.dtype == np.float64
    np.testing.assert_allclose(out, np_hg(mu, g), rtol=REL)
    # scalars → a 0-d result; lists; float32 input is promoted to float64; 0-d arrays
    assert np.ndim(P.rayleigh(0.3)) == 0 and isinstance(float(P.rayleigh(0.3)), float)
    assert P.rayleigh([0.1, 0.2]).shape == (2,)
    f32 = P.henyey_greenstein(np.float32([0.25, -0.5]), np.float32(0.37))
    assert f32.dtype == np.float64
    np.testing.assert_allclose(f32, np_hg(np.float32([0.25, -0.5]).astype(float), float(np.float32(0.37))), rtol=REL)
    assert np.ndim(P.mie_hazy(np.array(0.5))) == 0
    assert P.sample_cornette_shanks(np.linspace(0, 1, 6)[:, None], np.array([0.1, 0.5])).shape == (6, 2)
    assert P.draine(np.zeros((2, 3, 4)), 0.2, 1.0).shape == (2, 3, 4)


def test_errors():
    with pytest.raises(polyvol.ValidationError) as e:
        P.henyey_greenstein(0.5, 1.0)
    assert e.value.field == "henyey_greenstein.g" and "(-1, 1)" in str(e.value)
    assert isinstance(e.value, ValueError)
    for bad in (lambda: P.henyey_greenstein(0.5, np.nan), lambda: P.rayleigh(1.5), lambda: P.draine(0, 0.2, -1),
                lambda: P.jendersie_deon(0.1, 60.0), lambda: P.sample_hg(-0.1, 0.3), lambda: P.cornette_shanks(0, -1),
                lambda: P.sample_draine(0.5, 1.2, 1.0)):
        with pytest.raises(ValueError):
            bad()
    with pytest.raises(ValueError):
        P.henyey_greenstein(np.zeros(3), np.zeros(4))  # shapes do not broadcast
    with pytest.raises(TypeError):
        P.rayleigh("x")
    with pytest.raises(TypeError):
        P.PhaseSampler("henyey_greenstein")  # missing g
