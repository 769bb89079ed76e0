# SPDX-License-Identifier: Apache-2.0
"""polyvol.render: one frame of polyvol-render (src/render) as numpy arrays."""

import os
import warnings
from dataclasses import dataclass, field

import numpy as np

from . import _polyvol


@dataclass
class RenderResult:
    """What :func:`render` returns: float32 linear-RGB images (H×W×3, row 0 at the top), the
    eye–surface distance (H×W, metres: the ``s`` of the transmittance e^{−σ_t s}; the far plane's
    distance where no surface is hit) and the timings."""
    noscatter: np.ndarray  # the lit scene alone
    inscatter: np.ndarray  # the single-scattered light L_in
    final: np.ndarray      # L_in + noscatter · e^{−σ_t s}
    depth: np.ndarray      # eye–surface distance s [m]
    seconds: dict          # lut_bake, frame (the GPU frame's wall time), reference, total
    gpu_ms: dict           # per pass, from timestamp queries (empty where unsupported)
    scene: str
    light: str             # the light's kind as rendered: directional, spot or omni
    medium: str
    device: str            # the Vulkan device's name
    method: str
    notes: list = field(default_factory=list)  # what the glTF loader skipped


def _text(value, name, count, what):
    """A str as given, or a sequence of `count` numbers joined with commas (the CLI's syntax)."""
    if value is None or isinstance(value, str):
        return "" if value is None else value
    try:
        items = [float(v) for v in value]
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a str or {what}, not {type(value).__name__}") from None
    if len(items) not in count:
        raise ValueError(f"{name}: expected {what}, got {len(items)} numbers")
    return ",".join(repr(v) for v in items)


def _size(size, name):
    """(w, h) from a pair of whole numbers or "WxH"."""
    if isinstance(size, str):
        w, sep, h = size.partition("x")
        if not (sep and w.isdigit() and h.isdigit()):
            raise ValueError(f"{name}: '{size}' is not WxH")
        return int(w), int(h)
    try:
        w, h = size
        whole = all(not isinstance(v, bool) and float(v) == int(v) for v in (w, h))
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name}: expected (width, height) or 'WxH', not {size!r}") from None
    if not whole:
        raise ValueError(f"{name}: {size!r} is not two whole numbers")
    return int(w), int(h)


def render(scene, *, medium=None, light=None, camera=None, sun=None, size=(640, 360), method="vulkan",
           lut_size=None, lut=None, threads=0, progress=None):
    """Renders one frame of a scene with polyvol-render's renderer; returns a :class:`RenderResult`.

    scene   a built-in scene name (``"dusty-room"``, ``"street"``, ``"forest"``) or a glTF 2.0 file
            (``.gltf``/``.glb``, str or path).
    medium  a :class:`polyvol.Medium`, a preset name or a medium JSON file; ``None``: the file's
            ``extras`` medium, else ``"fog"`` (polyvol-render's default).
    light   as polyvol-render's ``--light``: ``"directional"``, ``"spot"`` or ``"omni"``; for a
            glTF file also a KHR light's index or name.  ``None``: ``"spot"`` for a built-in scene,
            the file's first light (else a default sun) for a file.
    camera  as ``--camera``: a glTF camera's name or index, or ``(ex, ey, ez, tx, ty, tz, fov_deg)``
            (or that as a comma-separated string).  ``None``: the scene's camera.
    sun     as ``--sun``: ``(dx, dy, dz)`` or ``(dx, dy, dz, E)`` — a directional light travelling
            along d with irradiance E [W/m², default 3] instead of ``light``.
    size    ``(width, height)`` or ``"WxH"``, each in 1..8192.
    method  ``"vulkan"``: the volume layer's in-scatter and composite; ``"reference"``: the CPU
            reference's in-scatter (double precision, from the same frame's shadow maps and depth),
            composited as the GPU does.  Both need a Vulkan 1.3 device (lavapipe will do).
    lut_size  ``(nx, nz)`` of the medium table baked for the frame (default polyvol-render's).
    lut     a :class:`polyvol.lut.MediumLut` (``polyvol.lut.build(medium, size)``, with its spot
            layers) to render with instead of baking one: frames of one medium then share one bake.
            Its medium is the medium (``medium``, if given too, must be the same).
    threads   CPU threads of the table bake and the reference (0: all).
    progress  ``progress(stage, fraction)`` with stage ``"table"``, ``"frame"`` or ``"reference"``,
            called as the work advances (from a worker thread); an exception it raises stops the
            render and is raised by it.

    Bad arguments raise ``ValueError`` (polyvol-render's one-line message, naming the option),
    files that do not load ``ValueError`` or ``OSError``, a missing Vulkan device ``RuntimeError``.
    Ctrl-C interrupts the table bake and the reference (``KeyboardInterrupt``).
    """
    if not hasattr(_polyvol, "render"):
        raise NotImplementedError("polyvol.render: this polyvol was built without the Vulkan scene renderer "
                                  "(configure with POLYVOL_VULKAN=ON and the tools or tests)")
    if isinstance(scene, os.PathLike):
        scene = os.fspath(scene)
    if not isinstance(scene, str):
        raise TypeError(f"scene: expected a scene name or a .gltf/.glb path, not {type(scene).__name__}")
    if light is not None and not isinstance(light, (str, int)) or isinstance(light, bool):
        raise TypeError(f"light: expected a str or an index, not {type(light).__name__}")
    if not isinstance(method, str):
        raise TypeError(f"method: expected \"vulkan\" or \"reference\", not {type(method).__name__}")
    width, height = _size(size, "size")
    nx, nz = (None, None) if lut_size is None else _size(lut_size, "lut_size")
    if isinstance(camera, int) and not isinstance(camera, bool):
        camera = str(camera)  # a glTF camera's index
    kw = {} if lut_size is None else {"lut_nx": nx, "lut_nz": nz}
    r = _polyvol.render(scene, medium, None if light is None else str(light),
                        _text(camera, "camera", (7,), "(ex, ey, ez, tx, ty, tz, fov_deg)"),
                        _text(sun, "sun", (3, 4), "(dx, dy, dz) or (dx, dy, dz, E)"),
                        width, height, method, threads=threads, lut=lut, progress=progress, **kw)
    for note in r["notes"]:
        warnings.warn(f"polyvol.render: {note}", stacklevel=2)
    return RenderResult(method=method, **r)
