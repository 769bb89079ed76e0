# SPDX-License-Identifier: Apache-2.0
"""polyvol.mie against an independent numpy Bohren–Huffman (BHMIE) series, the Rayleigh limit,
size-distribution closed forms and the water index."""

import numpy as np
import pytest

import polyvol
from polyvol import mie


def np_bhmie(x, n, k, mu):
    """Bohren & Huffman 1983 Appendix A (BHMIE), written in their m = n + ik convention (the
    complex conjugate of polyvol's n − ik: efficiencies and |S|² are identical)."""
    m = complex(n, k)
    mx = m * x
    # The term count media/mie/mie.h states, so both sides truncate the series alike.
    nstop = int(x + 7 * x ** (1 / 3) + 5)
    nmx = int(max(nstop, abs(mx)) + 8 * abs(mx) ** (1 / 3) + 16)
    d = np.zeros(nmx + 1, complex)
    for j in range(nmx, 0, -1):
        d[j - 1] = j / mx - 1 / (d[j] + j / mx)
    psi0, psi1, chi0, chi1 = np.cos(x), np.sin(x), -np.sin(x), np.cos(x)
    xi1 = complex(psi1, -chi1)
    pi0, pi1 = np.zeros_like(mu), np.ones_like(mu)
    s1, s2 = np.zeros(mu.shape, complex), np.zeros(mu.shape, complex)
    qsca = qext = gsum = 0.0
    an1 = bn1 = 0
    for j in range(1, nstop + 1):
        psi = (2 * j - 1) * psi1 / x - psi0
        chi = (2 * j - 1) * chi1 / x - chi0
        xi = complex(psi, -chi)
        an = ((d[j] / m + j / x) * psi - psi1) / ((d[j] / m + j / x) * xi - xi1)
        bn = ((m * d[j] + j / x) * psi - psi1) / ((m * d[j] + j / x) * xi - xi1)
        qsca += (2 * j + 1) * (abs(an) ** 2 + abs(bn) ** 2)
        qext += (2 * j + 1) * (an + bn).real
        gsum += (2 * j + 1) / (j * (j + 1)) * (an * np.conj(bn)).real
        if j > 1:
            gsum += (j - 1) * (j + 1) / j * (an1 * np.conj(an) + bn1 * np.conj(bn)).real
        pi = pi1
        tau = j * mu * pi - (j + 1) * pi0
        f = (2 * j + 1) / (j * (j + 1))
        s1 += f * (an * pi + bn * tau)
        s2 += f * (an * tau + bn * pi)
        pi1, pi0 = ((2 * j + 1) * mu * pi - (j + 1) * pi0) / j, pi
        psi0, psi1, chi0, chi1 = psi1, psi, chi1, chi
        xi1 = complex(psi1, -chi1)
        an1, bn1 = an, bn
    qsca *= 2 / x ** 2
    qext *= 2 / x ** 2
    g = 4 * gsum / (x ** 2 * qsca)
    phase = 0.5 * (abs(s1) ** 2 + abs(s2) ** 2) / (np.pi * x * x * qsca)
    return qext, qsca, g, phase


@pytest.mark.parametrize("x,n,k", [(0.37, 1.33, 0.0), (3.7, 1.53, 0.008), (21.0, 1.334, 1e-6), (8.3, 0.93, 0.3)])
def test_sphere_matches_numpy_bhmie(x, n, k):
    mu = np.linspace(-1, 1, 37)
    qe, qs, g, p = np_bhmie(x, n, k, mu)
    s = mie.compute_sphere(complex(n, -k), x, mu)
    # Both are double-precision series of ≤ 30 terms with the same recurrences' conditioning:
    # ~1e-13; the bar allows the different D_n starting index (polyvol's is a few terms higher).
    assert s["q_ext"] == pytest.approx(qe, rel=1e-10)
    assert s["q_sca"] == pytest.approx(qs, rel=1e-10)
    assert s["g"] == pytest.approx(g, rel=1e-10, abs=1e-13)
    np.testing.assert_allclose(s["phase"], p, rtol=1e-9)
    e = mie.compute_efficiencies(mie.RefractiveIndex(n, k), [x, x])
    np.testing.assert_allclose(e["q_sca"], qs, rtol=1e-10)
    assert e["q_abs"][0] == pytest.approx(qe - qs, rel=1e-6, abs=1e-14)


def test_rayleigh_limit_and_broadcast():
    x = np.array([1e-4, 1e-3])
    m = 1.5 - 0.0j
    e = mie.compute_efficiencies(m, x)
    lorentz = abs((m * m - 1) / (m * m + 2)) ** 2
    # Q_sca = (8/3) x⁴ |(m² − 1)/(m² + 2)|² (1 + O(x²)): relative error ≲ x².
    np.testing.assert_allclose(e["q_sca"], 8 / 3 * x ** 4 * lorentz, rtol=1e-5)
    out = mie.compute_efficiencies(np.array([1.33, 1.5])[:, None], np.array([0.5, 1.0, 2.0]))
    assert out["q_ext"].shape == (2, 3) and out["n_terms"].dtype == np.int64
    assert np.ndim(mie.compute_efficiencies(1.33, 1.0)["g"]) == 0


def test_phase_normalised():
    x, w = np.polynomial.legendre.leggauss(400)
    p = mie.phase(1.33, 5.0, x)
    assert 2 * np.pi * np.sum(w * p) == pytest.approx(1.0, abs=1e-10)


def test_size_distributions():
    ln = mie.LogNormal(0.5, 1.6)
    r = np.array([0.1, 0.5, 1.7])
    s = np.log(1.6)
    ref = np.exp(-(np.log(r) - np.log(0.5)) ** 2 / (2 * s * s)) / (np.sqrt(2 * np.pi) * r * s)
    np.testing.assert_allclose(mie.number_density_pdf(ln, r), ref, rtol=1e-14)
    assert mie.effective_radius(ln) == pytest.approx(0.5 * np.exp(2.5 * s * s), rel=1e-14)
    assert mie.effective_variance(ln) == pytest.approx(np.expm1(s * s), rel=1e-14)
    gm = mie.Gamma(10.0, 0.1)
    assert mie.effective_radius(gm) == pytest.approx(10.0, rel=1e-14)
    nodes, weights = mie.radius_quadrature(gm, 0.55)
    assert weights.sum() == pytest.approx(1.0, abs=1e-11)  # 1 − 2·tail_mass to ~1e-13
    with pytest.raises(ValueError):
        mie.LogNormal(0.5, 0.9) and mie.effective_radius(mie.LogNormal(0.5, 0.9))


def test_polydisperse_and_water():
    m = mie.water_refractive_index(0.55)
    assert 1.333 < m.real < 1.336 and -1e-8 < m.imag < 0
    assert mie.water_refractive_index([0.44, 0.68]).shape == (2,)
    mu = np.linspace(-1, 1, 9)
    b = mie.compute_polydisperse(mie.LogNormal(0.2, 1.5), m, 0.55, 1e9, mu, mie.QuadratureOptions(max_dx=0.5))
    assert b["sigma_t"] == pytest.approx(b["sigma_s"] + b["sigma_a"], rel=1e-14)
    assert b["sigma_s"] == pytest.approx(1e9 * b["c_sca_um2"] * 1e-12, rel=1e-14)
    rgb = mie.compute_rgb(mie.LogNormal(0.2, 1.5), None, 1e9, mu, "single", mie.QuadratureOptions(max_dx=0.5))
    assert rgb["phase"].shape == (3, 9) and rgb["sigma_s"].shape == (3,)
    with pytest.raises(ValueError):
        mie.compute_efficiencies(1.33, -1.0)
    with pytest.raises(ValueError):
        mie.water_refractive_index(2.0)


def test_index_matched_sphere_is_exactly_invisible():
    # m = 1: every coefficient is exactly 0 (media/mie/mie.h), so Q = 0, g = 0 and p = 1/(4π) by the
    # documented convention; rounding noise in a_n once gave g = 0.5 at x = 1 and p = 770 at x = 100.
    e = mie.compute_efficiencies(1.0, [1.0, 100.0, 1e4])
    for f in ("q_ext", "q_sca", "q_abs", "q_back", "g"):
        assert np.all(e[f] == 0.0), f
    assert mie.phase(1.0, 100.0, 1.0) == 1.0 / (4 * np.pi)
    assert np.all(mie.phase(1.0, 7.0, np.linspace(-1, 1, 9)) == 1.0 / (4 * np.pi))
