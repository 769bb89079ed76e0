# SPDX-License-Identifier: Apache-2.0
"""Shared fixtures and the independent numpy references of the polyvol binding tests.

The references are written from the formulas (docs/design.md, the papers cited in the C++ headers),
never by calling polyvol, so that a binding or kernel bug cannot cancel out."""

import numpy as np
import pytest

import polyvol

FOUR_PI = 4.0 * np.pi


# ---- phase functions (numpy, textbook forms) ---------------------------------------------------

def np_hg(mu, g):
    return (1 - g * g) / (FOUR_PI * (1 + g * g - 2 * g * mu) ** 1.5)


def np_rayleigh(mu):
    return 3.0 / (16 * np.pi) * (1 + mu * mu)


def np_cornette_shanks(mu, g):
    return 3 * (1 - g * g) * (1 + mu * mu) / (8 * np.pi * (2 + g * g) * (1 + g * g - 2 * g * mu) ** 1.5)


def np_draine(mu, g, a):
    return np_hg(mu, g) * (1 + a * mu * mu) / (1 + a * (1 + 2 * g * g) / 3)


def np_mie_hazy(mu):
    return (1 + 9 * ((1 + mu) / 2) ** 8) / (8 * np.pi)


def np_mie_murky(mu):
    return (1 + 33 * ((1 + mu) / 2) ** 32) / (8 * np.pi)


def np_jd_params(d):
    """Jendersie & d'Eon 2023, eqs. for the four diameter ranges (d in µm)."""
    if d >= 5:
        return (np.exp(-0.0990567 / (d - 1.67154)), np.exp(-2.20679 / (d + 3.91029) - 0.428934),
                np.exp(3.62489 - 8.29288 / (d + 5.52825)), np.exp(-0.599085 / (d - 0.641583) - 0.665888))
    if d >= 1.5:
        ld = np.log(d); lld = np.log(ld)
        return (0.0604931 * lld + 0.940256, 0.500411 - 0.081287 / (-2 * ld + np.tan(ld) + 1.27551),
                7.30354 * ld + 6.31675, 0.026914 * (ld - np.cos(5.68947 * (lld - 0.0292149))) + 0.376475)
    if d > 0.1:
        ld = np.log(d)
        return (0.862 - 0.143 * ld * ld,
                0.379685 * np.cos(1.19692 * np.cos((ld - 0.238604) * (ld + 1.00667) / (0.507522 - 0.15677 * ld))
                                  + 1.37932 * ld + 0.0625835) + 0.344213,
                250.0, 0.146209 * np.cos(3.38707 * ld + 2.11193) + 0.316072 + 0.0778917 * ld)
    return 13.8 * d * d, 1.1456 * d * np.sin(9.29044 * d), 250.0, 0.252977 - 312.983 * d ** 4.3


def np_jd(mu, d):
    ghg, gd, a, w = np_jd_params(d)
    return (1 - w) * np_hg(mu, ghg) + w * np_draine(mu, gd, a)


def mu_rule():
    """Nodes and weights on [-1, 1]: 20-point Gauss–Legendre on 80 panels graded geometrically
    towards both ends (widths down to 1e-8), so forward/backward peaks of width (1 − |g|)² ≥ 1e-4
    are resolved by many panels.  Error on the peaked test integrands < 1e-13 (checked by halving)."""
    x, w = np.polynomial.legendre.leggauss(20)
    half = 1 - np.geomspace(1.0, 1e-8, 40)
    edges = np.unique(np.concatenate([-half, half, [-1.0, 1.0]]))
    a, b = edges[:-1, None], edges[1:, None]
    return (0.5 * (a + b) + 0.5 * (b - a) * x).ravel(), (0.5 * (b - a) * w).ravel()


def sphere_integral(p):
    """2π ∫_{-1}^{1} p(μ) dμ with mu_rule()."""
    x, w = mu_rule()
    return 2 * np.pi * np.sum(w * p(x))


def composite_gl(f, a, b, panels, order=16):
    """∫_a^b f by composite Gauss–Legendre (vectorised f), `panels` equal panels."""
    x, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(a, b, panels + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])[:, None]
    half = 0.5 * (edges[1:] - edges[:-1])[:, None]
    t = mid + half * x[None, :]
    return np.sum(half * w[None, :] * f(t))


# ---- media used across tests ---------------------------------------------------------------------

@pytest.fixture(scope="session")
def mix_medium():
    """HG g = 0.37 + Rayleigh, non-special per-channel coefficients (docs/style.md practice 5)."""
    return polyvol.Medium([polyvol.PhaseTerm("henyey_greenstein", [0.013, 0.021, 0.017], g=0.37),
                           polyvol.PhaseTerm("rayleigh", [0.0031, 0.0052, 0.0113])],
                          [0.0023, 0.0011, 0.0007], name="mix")


@pytest.fixture(scope="session")
def small_lut(mix_medium):
    """A 256 × 64 three-layer table of mix_medium (≈ 1 s)."""
    return polyvol.lut.build(mix_medium, (256, 64), spot_layers=True)


# Table error bar at 256 × 64: the default 2048 × 512 table is within 1e-4 (fp32,
# docs/measurements/core.md, measured over harsh media); bilinear error scales with the squared
# texel size, so 8× coarser on both axes gives 64 × 1e-4.
LUT_256x64_TOL = 64 * 1e-4
