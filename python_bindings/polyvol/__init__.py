# SPDX-License-Identifier: Apache-2.0
"""polyvol — physically based single scattering in homogeneous media (Python bindings).

Everything is vectorised over numpy arrays with numpy broadcasting; results are float64.
Conventions (docs/design.md §3): μ = cos θ between the direction the light travels and the direction
towards the eye (μ = +1 forward); phase functions are normalised, ∫ p dΩ = 1 [1/sr]; coefficients
are in 1/length of the caller's world unit; colours are linear RGB, last axis of length 3.

Submodules: ``polyvol.phase`` (phase functions, samplers), ``polyvol.lut`` (point/spot tables and
their files), ``polyvol.mie`` (Lorenz–Mie), ``polyvol.fit`` (phase fitting), ``polyvol.plot``
(matplotlib figures, imported on demand), ``polyvol.presets``; ``polyvol.render`` renders a scene
(built-in or glTF) with the Vulkan renderer or the CPU reference.

Bad arguments raise :class:`ValidationError` (a ``ValueError``; ``.field``/``.value``) with the
C++ message, ``TypeError`` for wrong kinds of arguments, and ``OSError`` for I/O failures.
"""

from . import _polyvol
from ._polyvol import Medium, PhaseTerm, ValidationError, presets, __version__  # the CMake project version
from . import phase, lut, mie, fit
from ._inscatter import inscatter_directional, inscatter_point, inscatter_spot
from ._render import render, RenderResult

__all__ = [
    "Medium", "PhaseTerm", "ValidationError", "presets", "phase", "lut", "mie", "fit",
    "inscatter_directional", "inscatter_point", "inscatter_spot", "render", "RenderResult", "__version__",
]


def __getattr__(name):
    # polyvol.plot needs matplotlib; import it only when asked for.
    if name == "plot":
        import importlib
        return importlib.import_module(".plot", __name__)
    raise AttributeError(f"module 'polyvol' has no attribute {name!r}")
