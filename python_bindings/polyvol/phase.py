# SPDX-License-Identifier: Apache-2.0
"""Phase functions p(μ) [1/sr], their samplers and pdfs (include/media/kernels/phase.h,
phase_sampling.h, media/phase_sampler.h).

μ = cos θ, μ = +1 forward; every function is normalised, 2π ∫ p dμ = 1.  All functions are
vectorised (numpy broadcasting over every argument) and validate their parameters: |g| < 1,
α ≥ 0, 0 < diameter ≤ 50 µm, μ ∈ [-1, 1], u ∈ [0, 1] (ValidationError otherwise).

Samplers map uniforms u ∈ [0, 1] to μ with density 2π p(μ) in μ (the azimuth is the caller's).
Closed forms: isotropic, Rayleigh, HG, Mie-Hazy, Mie-Murky.  Cornette–Shanks, Draine and
Jendersie–d'Eon use :class:`PhaseSampler`'s tabulated inverse; their ``pdf_*`` is that sampler's
own density (equal to the phase function within the table error, ≤ 1e-5 for |g| ≤ 0.8).
"""

from functools import lru_cache

import numpy as np

from ._polyvol import phase as _core

isotropic = _core.isotropic
rayleigh = _core.rayleigh
henyey_greenstein = _core.henyey_greenstein
cornette_shanks = _core.cornette_shanks
draine = _core.draine
mie_hazy = _core.mie_hazy
mie_murky = _core.mie_murky
jendersie_deon = _core.jendersie_deon
jendersie_deon_params = _core.jendersie_deon_params

sample_isotropic = _core.sample_isotropic
sample_rayleigh = _core.sample_rayleigh
sample_hg = _core.sample_hg
sample_henyey_greenstein = _core.sample_hg
sample_mie_hazy = _core.sample_mie_hazy
sample_mie_murky = _core.sample_mie_murky
cdf_hg = _core.cdf_hg
pdf_isotropic = _core.pdf_isotropic
pdf_rayleigh = _core.pdf_rayleigh
pdf_hg = _core.pdf_hg
pdf_henyey_greenstein = _core.pdf_hg
pdf_mie_hazy = _core.pdf_mie_hazy
pdf_mie_murky = _core.pdf_mie_murky

PhaseSampler = _core.PhaseSampler


@lru_cache(maxsize=64)
def _sampler(kind, params, cells):
    return PhaseSampler(kind, cells, **dict(params))


def _grouped(kind, names, values, x, method, cells, extra=None):
    """Evaluates sampler(kind, params).method(x[, extra]) for broadcast params, one sampler per
    distinct parameter tuple."""
    arrays = [np.asarray(v, dtype=np.float64) for v in values] + [np.asarray(x, dtype=np.float64)]
    if extra is not None:
        arrays.append(np.asarray(extra, dtype=np.float64))
    b = np.broadcast_arrays(*arrays)
    out = np.empty(b[0].shape, dtype=np.float64)
    params = np.stack([a.reshape(-1) for a in b[:len(values)]], axis=1)
    flat_x = b[len(values)].reshape(-1)
    flat_e = b[-1].reshape(-1) if extra is not None else None
    flat_out = out.reshape(-1)
    uniq, inv = np.unique(params, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    for j, row in enumerate(uniq):
        s = _sampler(kind, tuple(zip(names, (float(v) for v in row))), int(cells))
        sel = inv == j
        f = getattr(s, method)
        flat_out[sel] = f(flat_x[sel], flat_e[sel]) if flat_e is not None else f(flat_x[sel])
    return out if out.ndim else float(out)


def sample_cornette_shanks(u, g, cells=8192):
    """μ ~ Cornette–Shanks(g) for uniforms u (tabulated inverse in an HG-warped variable)."""
    return _grouped("cornette_shanks", ("g",), (g,), u, "sample", cells)


def pdf_cornette_shanks(mu, g, cells=8192):
    """Solid-angle density of :func:`sample_cornette_shanks` [1/sr]."""
    return _grouped("cornette_shanks", ("g",), (g,), mu, "pdf", cells)


def sample_draine(u, g, alpha, cells=8192):
    """μ ~ Draine(g, α) for uniforms u (tabulated inverse in an HG-warped variable)."""
    return _grouped("draine", ("g", "alpha"), (g, alpha), u, "sample", cells)


def pdf_draine(mu, g, alpha, cells=8192):
    """Solid-angle density of :func:`sample_draine` [1/sr]."""
    return _grouped("draine", ("g", "alpha"), (g, alpha), mu, "pdf", cells)


def sample_jendersie_deon(u, diameter_um, u2=0.5, cells=8192):
    """μ ~ Jendersie–d'Eon(d): component chosen exactly by u2 (Draine if u2 < w_D), then u."""
    return _grouped("jendersie_deon", ("diameter_um",), (diameter_um,), u, "sample", cells, extra=u2)


def pdf_jendersie_deon(mu, diameter_um, cells=8192):
    """Solid-angle density of :func:`sample_jendersie_deon` [1/sr]."""
    return _grouped("jendersie_deon", ("diameter_um",), (diameter_um,), mu, "pdf", cells)


KINDS = ("isotropic", "rayleigh", "henyey_greenstein", "cornette_shanks", "draine", "mie_hazy", "mie_murky",
         "jendersie_deon", "tabulated")

__all__ = [n for n in dir() if not n.startswith("_") and n not in ("lru_cache", "np")]
