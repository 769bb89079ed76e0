# SPDX-License-Identifier: Apache-2.0
"""The medium-only point/spot-light table (media/tables/medium_lut.h) and its OpenEXR file format
(media/lut/lut_file.h).

A :class:`MediumLut` stores R = T/F of the tail integral of every phase term of one medium on the
(x, z) ∈ [0, 1]² parameterisation of media/kernels/point_light.h; it serves every point light and
spotlight in that medium.  ``data`` is a read-only float32 view of shape (layers, nz, nx, terms).

Size and cost: :data:`DEFAULT_SIZE` is the C++ default (media/lut_defaults.h, the one used by
polyvol-bake, polyvol-shadergen, polyvol-render and polyvol-preview): 384 × 168 (252 KB per phase
term and layer in fp32), read through a Catmull–Rom filter (``lookup``; ``sample`` is the bilinear
texture() alone), ≤ 1e-4 relative in-scatter error in fp32 and ≤ 2e-3 in fp16, ≈ 44 ms of CPU per
layer and term.  Catmull–Rom's error is O(Δ³) in the texel size Δ, so a smaller ``size`` errs more
(docs/measurements/core.md has the measured table).
"""

from collections import OrderedDict

import numpy as np

from ._polyvol import lut as _core

MediumLut = _core.MediumLut
format_version = _core.format_version
parameterisation = _core.parameterisation
error_seed = _core.error_seed

DEFAULT_SIZE = tuple(_core.default_size)
"""(nx, nz) used by :func:`build` and by the cached tables of ``method="lut"``."""

LAYER_ONE, LAYER_SIN, LAYER_COS = 0, 1, 2


def _size(size):
    try:
        nx, nz = (int(v) for v in size)
    except (TypeError, ValueError):
        raise TypeError(f"size must be a pair (nx, nz) of integers, got {size!r}") from None
    return nx, nz


def build(medium, size=DEFAULT_SIZE, precision="f32", *, spot_layers=True, threads=0, progress=None):
    """Builds a medium's table: ``size`` = (nx, nz) texels (each ≥ 8), ``precision`` "f32" | "f16",
    ``spot_layers`` adds the sin ξ / cos ξ layers needed by the fixed spotlight falloff,
    ``threads`` = 0 uses every core, ``progress(fraction)`` is called while building.
    Returns a :class:`MediumLut` (texels in ``.data``, parameters in ``.metadata``)."""
    nx, nz = _size(size)
    return _core.build(medium, nx, nz, precision, bool(spot_layers), int(threads), progress)


def from_arrays(medium, data, precision="f32"):
    """A table adopting ``data`` of shape (layers, nz, nx, terms) for ``medium`` (validated)."""
    return _core.from_arrays(medium, data, precision)


def load(path):
    """Reads a LUT file → (MediumLut, {"error_bound": float, "error_samples": int}).

    OSError if the file cannot be opened or read as OpenEXR, ValueError if it is not a valid
    polyvol table (the message names the file and attribute)."""
    return _core.load(str(path))


def save(table, path, error_bound=0.0, error_samples=0):
    """Writes ``table`` to ``path`` atomically (temporary + rename), with its measured error bound
    (``table.measure_error(samples)`` measures one; 0 samples means "not measured")."""
    _core.save(table, str(path), float(error_bound), int(error_samples))


def _metadata(self):
    """The table's parameters as a dict (sizes, precision, peak widths, medium JSON, format tags)."""
    return {
        "nx": self.nx, "nz": self.nz, "layers": self.layers, "channels": self.channels,
        "precision": self.precision, "peak_width": self.peak_width, "back_peak_width": self.back_peak_width,
        "medium": self.medium.to_json(), "format_version": format_version, "parameterisation": parameterisation,
    }


MediumLut.metadata = property(_metadata)


# ---- the per-medium cache behind method="lut" ------------------------------------------------------

_CACHE_SIZE = 8
_cache = OrderedDict()


def cached(medium, layers=1, size=None, precision="f32"):
    """The cached table of ``medium`` (keyed by its JSON, size and precision) with at least
    ``layers`` layers, building it on first use (LRU of 8 tables).  Used by
    inscatter_point / inscatter_spot with method="lut"."""
    nx, nz = _size(size if size is not None else DEFAULT_SIZE)
    key = (medium.to_json(), nx, nz, precision)
    table = _cache.get(key)
    if table is None or table.layers < layers:
        table = build(medium, (nx, nz), precision, spot_layers=layers > 1)
        _cache[key] = table
    _cache.move_to_end(key)
    while len(_cache) > _CACHE_SIZE:
        _cache.popitem(last=False)
    return table


def clear_cache():
    """Drops every cached table."""
    _cache.clear()


__all__ = ["MediumLut", "DEFAULT_SIZE", "build", "from_arrays", "load", "save", "cached", "clear_cache",
           "format_version", "parameterisation", "error_seed", "LAYER_ONE", "LAYER_SIN", "LAYER_COS"]
