# SPDX-License-Identifier: Apache-2.0
"""Lorenz–Mie scattering by homogeneous spheres, size distributions, polydisperse media and their
RGB reduction, and the refractive index of water (include/media/mie/mie.h documents conventions,
numerics and validity).

Refractive index ``m``: a :class:`RefractiveIndex`, a complex number (or complex array) in the
n − i k convention (k = −Im m ≥ 0 absorbs; the convention of Wiscombe/MIEV0 and miepython), or a
real number.  Size parameter x = 2π r/λ (λ in the surrounding medium), 1e-12 ≤ x ≤ 1e4.
Radii and wavelengths in µm, cross sections in µm², coefficients in 1/m, number densities in 1/m³.
"""

import numpy as np

from ._polyvol import mie as _core

RefractiveIndex = _core.RefractiveIndex
LogNormal = _core.LogNormal
Gamma = _core.Gamma
QuadratureOptions = _core.QuadratureOptions
series_terms = _core.series_terms
number_density_pdf = _core.number_density_pdf
effective_radius = _core.effective_radius
effective_variance = _core.effective_variance
radius_quadrature = _core.radius_quadrature
water_refractive_index = _core.water_refractive_index
max_size_parameter = _core.max_size_parameter
min_size_parameter = _core.min_size_parameter

EFFICIENCY_FIELDS = ("q_ext", "q_sca", "q_abs", "q_back", "g", "n_terms")


def _nk(m):
    """(n, k) float arrays from a RefractiveIndex, complex (n − ik) or real (array) index."""
    if isinstance(m, RefractiveIndex):
        return np.float64(m.n), np.float64(m.k)
    c = np.asarray(m)
    if c.dtype == object:
        raise TypeError("m must be a RefractiveIndex, a complex number n - ik, or an array of them")
    c = c.astype(np.complex128)
    return c.real.copy(), -c.imag


def _scalar_nk(m):
    n, k = _nk(m)
    if np.ndim(n) != 0:
        raise ValueError("m must be a single refractive index here")
    return float(n), float(k)


def compute_efficiencies(m, x):
    """Efficiencies Q = C/(πr²) and g for spheres of index m and size parameter x (broadcast).

    Returns a dict of arrays of the broadcast shape: q_ext, q_sca, q_abs (without cancellation),
    q_back (radar backscatter, BH 4.82), g = <μ>, n_terms (series length)."""
    n, k = _nk(m)
    x = np.asarray(x, dtype=np.float64)
    xb, nb, kb = np.broadcast_arrays(x, n, k)
    shape = xb.shape
    out = _core._efficiencies_batch(np.ascontiguousarray(xb).reshape(-1), np.ascontiguousarray(nb).reshape(-1),
                                    np.ascontiguousarray(kb).reshape(-1))
    res = {f: out[:, j].reshape(shape) for j, f in enumerate(EFFICIENCY_FIELDS)}
    res["n_terms"] = res["n_terms"].astype(np.int64)
    if not shape:
        res = {f: v[()] for f, v in res.items()}
    return res


def compute_coefficients(m, x, n_terms=0):
    """Mie coefficients (a, b, absorption) for n = 1…N (index n − 1), n − ik convention; complex
    arrays a, b and the cancellation-free Re a_n − |a_n|² + Re b_n − |b_n|²."""
    n, k = _scalar_nk(m)
    return _core.coefficients(float(x), n, k, int(n_terms))


def compute_sphere(m, x, mu):
    """One sphere at the 1-d grid mu: dict with q_ext, q_sca, q_abs, q_back, g, n_terms, mu, the
    amplitudes s1, s2 (complex), s11 = (|S1|² + |S2|²)/2 and phase p(μ) = S11/(π x² Q_sca) [1/sr]."""
    n, k = _scalar_nk(m)
    mu = np.asarray(mu, dtype=np.float64)
    if mu.ndim > 1:
        raise ValueError(f"mu must be 1-d (got shape {mu.shape})")
    d = _core.sphere(float(x), n, k, np.atleast_1d(mu))
    if mu.ndim == 0:
        for f in ("mu", "s1", "s2", "s11", "phase"):
            d[f] = d[f][0]
    return d


def phase(m, x, mu):
    """The normalised Mie phase function p(μ) [1/sr] of one sphere (shape of mu)."""
    mu = np.asarray(mu, dtype=np.float64)
    p = compute_sphere(m, x, mu.reshape(-1))["phase"]
    return p.reshape(mu.shape) if mu.ndim else float(p[0])


def compute_polydisperse(distribution, m, wavelength_um, number_density_per_m3, mu, options=None):
    """Size-averaged scattering at one wavelength: dict with c_ext_um2, c_sca_um2, c_abs_um2,
    sigma_s, sigma_a, sigma_t [1/m], g, mu, phase [1/sr], n_nodes.  ``distribution`` is a
    LogNormal or Gamma; ``options`` a QuadratureOptions (accuracy/cost table in media/mie/mie.h)."""
    n, k = _scalar_nk(m)
    return _core.polydisperse(distribution, n, k, float(wavelength_um), float(number_density_per_m3),
                              np.asarray(mu, dtype=np.float64).reshape(-1), options or QuadratureOptions())


def compute_rgb(distribution, index=None, number_density_per_m3=1e8, mu=(-1.0, 0.0, 1.0), bands="default",
                options=None):
    """Per-channel σ_s, σ_a [1/m], g and phase (3, len(mu)) of a polydisperse medium.

    index: None (water, :func:`water_refractive_index`), a constant m, or a callable
    λ_um → m.  bands: "default" (40 nm boxes at 680/550/440 nm, 5 wavelengths each),
    "single" (one wavelength each) or three (wavelengths_um, weights) pairs."""
    return _core.rgb(distribution, index, float(number_density_per_m3),
                     np.asarray(mu, dtype=np.float64).reshape(-1), bands, options or QuadratureOptions())


efficiencies = compute_efficiencies
sphere = compute_sphere
polydisperse = compute_polydisperse
rgb = compute_rgb

__all__ = [n for n in dir() if not n.startswith("_") and n != "np"]
