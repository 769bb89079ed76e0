# SPDX-License-Identifier: Apache-2.0
"""In-scatter integrals over a Medium: directional (closed form), point and spot lights
(medium-only table or adaptive reference quadrature).  Broadcasting happens here; the C++ batch
functions in polyvol._polyvol do the per-ray work with the GIL released."""

import numpy as np

from . import _polyvol
from . import lut as _lut


def _f64(x, name):
    try:
        return np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name} must be numeric (array-like of numbers): {e}") from None


def _vec3(x, name):
    a = _f64(x, name)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise ValueError(f"{name} must have a last axis of length 3 (got shape {a.shape})")
    return a


def _rgb(x, name):
    """A number (grey) or an array with last axis 3; returns (array with last axis 3, batch shape)."""
    a = _f64(x, name)
    if a.ndim == 0:
        return np.broadcast_to(a, (3,)), ()
    if a.shape[-1] != 3:
        raise ValueError(f"{name} must be a number or have a last axis of length 3 (got shape {a.shape})")
    return a, a.shape[:-1]


def _broadcast(shapes, names):
    try:
        return np.broadcast_shapes(*shapes)
    except ValueError:
        desc = ", ".join(f"{n} {s}" for n, s in zip(names, shapes))
        raise ValueError(f"shape mismatch: cannot broadcast {desc}") from None


def _flat(a, batch, inner=None):
    shape = batch + ((inner,) if inner else ())
    return np.ascontiguousarray(np.broadcast_to(a, shape), dtype=np.float64).reshape(-1)


def inscatter_directional(medium, mu, depth, light_travel=None):
    """Directional-light single scattering per unit irradiance [1/sr], shape broadcast(mu, depth) + (3,).

    L_c/E = Σ_i σ_s,i,c p_i(μ) (1 − e^{−σ_t,c d})/σ_t,c  over the view segment [0, depth]
    (docs/design.md §4.2), μ = −v·l for light travelling along l.  With ``light_travel`` = ℓ0 (the
    light's path length through the medium at the eye's point, ≥ 0), the light is attenuated
    along its own path ℓ(t) = ℓ0 − tμ: e^{−σ_t ℓ0}(1 − e^{−σ_t k d})/(σ_t k), k = 1 − μ
    (valid while ℓ(t) ≥ 0 on the segment).  depth may be inf when every σ_t > 0.
    """
    if not isinstance(medium, _polyvol.Medium):
        raise TypeError("medium must be a polyvol.Medium")
    mu, depth = _f64(mu, "mu"), _f64(depth, "depth")
    arrays, names = [mu, depth], ["mu", "depth"]
    if light_travel is not None:
        arrays.append(_f64(light_travel, "light_travel"))
        names.append("light_travel")
    batch = _broadcast([a.shape for a in arrays], names)
    flat = [_flat(a, batch) for a in arrays]
    ell = flat[2] if light_travel is not None else None
    out = _polyvol._directional_batch(medium, flat[0], flat[1], ell)
    return out.reshape(batch + (3,))


def _table_for(medium, lut, method, layers):
    if method not in ("lut", "reference"):
        raise ValueError(f"method = {method!r}: must be 'lut' or 'reference'")
    if lut is not None:
        if not isinstance(lut, _lut.MediumLut):
            raise TypeError("lut must be a polyvol.lut.MediumLut")
        if medium is not None and medium.to_json() != lut.medium.to_json():
            raise ValueError("lut: the table was built for a different medium than `medium`")
        if method == "reference":
            return None, lut.medium
        return lut, lut.medium
    if medium is None or not isinstance(medium, _polyvol.Medium):
        raise TypeError("medium must be a polyvol.Medium (or pass lut=)")
    if method == "reference":
        return None, medium
    return _lut.cached(medium, layers=layers), medium


def _segment(t_min, t_max):
    return _f64(t_min, "t_min"), _f64(t_max, "t_max")


def inscatter_point(medium, origin, direction, light_pos, intensity=1.0, t_max=np.inf, *, t_min=0.0,
                    method="lut", min_distance=0.0, lut=None):
    """Point-light single scattering along rays, shape batch + (3,) [radiance, intensity units/length²·…].

    L_c = I_c ∫_{t_min}^{t_max} Σ_i σ_s,i,c p_i(μ) e^{−σ_t,c (t + r)}/r² dt,  r = |x(t) − light|,
    μ = cos of the angle between the light's travel direction at x(t) and the direction to the eye.

    origin, direction, light_pos: (..., 3) (direction is normalised here, with scaled lengths: any
    finite non-zero vector; t is distance); intensity: a number or (..., 3); t_min, t_max: (...)
    with 0 ≤ t_min ≤ t_max (t_max = inf when every σ_t > 0).  All batch shapes broadcast.

    The light's distance h from the ray is clamped (a ray through the light diverges physically)
    to h ≥ max(min_distance, 1e-6 |light_pos − origin|): the relative term is unit-free (rays
    within 1 µrad of the light as seen from the origin); min_distance ≥ 0 is an absolute floor on
    top (default 0; needed only for a ray that starts at the light).

    t_min restricts only the lit part of the ray: the attenuation e^{−σ_t (t + r)} still runs from
    the origin.  For an eye outside the medium, pass the entry point as ``origin`` (and measure t
    from there) rather than t_min = the entry distance.

    method="lut": two lookups per channel in the medium-only table (media/tables/medium_lut.h); a table of
    polyvol.lut.DEFAULT_SIZE is built once per medium and cached, or pass a prebuilt ``lut=``.
    method="reference": adaptive Gauss–Kronrod in double (slow, ~1e-12 relative).
    """
    table, med = _table_for(medium, lut, method, layers=1)
    o, d, p = _vec3(origin, "origin"), _vec3(direction, "direction"), _vec3(light_pos, "light_pos")
    inten, ib = _rgb(intensity, "intensity")
    ta, tb = _segment(t_min, t_max)
    batch = _broadcast([o.shape[:-1], d.shape[:-1], p.shape[:-1], ib, ta.shape, tb.shape],
                       ["origin", "direction", "light_pos", "intensity", "t_min", "t_max"])
    out = _polyvol._point_batch(None if table is not None else med, table, _flat(o, batch, 3), _flat(d, batch, 3),
                                _flat(p, batch, 3), _flat(inten, batch, 3), _flat(ta, batch), _flat(tb, batch),
                                float(min_distance))
    return out.reshape(batch + (3,))


def inscatter_spot(medium, origin, direction, light_pos, axis, cos_outer, falloff="fixed", power=1.0,
                   intensity=1.0, t_max=np.inf, *, t_min=0.0, method="lut", nodes=None, min_distance=0.0, lut=None,
                   cos_inner=1.0, range=None):
    """Spotlight single scattering along rays, shape batch + (3,) (docs/design.md §4.4, media/spot.h).

    A point light restricted to the cone {cos φ ≥ cos_outer} around ``axis`` (normalised here),
    the ray clipped to it exactly, with falloff f(φ):
      "none"   f = 1;
      "fixed"  f = (cos φ − cos θ_o)/(1 − cos θ_o)  (three table lookups per segment end);
      "custom" f = ((cos φ − cos θ_o)/(1 − cos θ_o))^power, any power ≥ 0, by quadrature over
               the clipped interval; ``nodes`` is its quality knob (media::SpotLight::nodes,
               Gauss–Legendre nodes; None keeps the C++ default, see spot.h for the error);
      "smooth" glTF KHR_lights_punctual's f = clamp((cos φ − cos θ_o)/(cos_inner − cos θ_o), 0, 1)²,
               full power inside the inner cone cos_inner ∈ [cos_outer, 1] (cos_inner = cos_outer:
               a hard cone), by the point-light path there and the custom rule on the ramps.
    range (None: unbounded) is glTF's `range`: the windowed inverse square
    A(r) = clamp(1 − (r/range)⁴, 0, 1)/r² (media/attenuation.h windowed_inverse_square) instead of
    1/r², nothing lit beyond it; with method="lut" it needs a falloff other than "none".
    cos_outer ∈ [1e-4, 1) and power ≥ 0 broadcast over the batch like the other arguments
    (see inscatter_point, also for min_distance and t_min).  method="lut" uses (and caches) a 3-layer table for "fixed";
    method="reference" integrates the clipped segment adaptively in double.
    """
    if not isinstance(falloff, str):
        raise TypeError("falloff must be 'none', 'fixed', 'custom' or 'smooth'")
    table, med = _table_for(medium, lut, method, layers=3 if falloff == "fixed" else 1)
    o, d, p, a = (_vec3(origin, "origin"), _vec3(direction, "direction"), _vec3(light_pos, "light_pos"),
                  _vec3(axis, "axis"))
    co, ci, pw = _f64(cos_outer, "cos_outer"), _f64(cos_inner, "cos_inner"), _f64(power, "power")
    inten, ib = _rgb(intensity, "intensity")
    ta, tb = _segment(t_min, t_max)
    batch = _broadcast([o.shape[:-1], d.shape[:-1], p.shape[:-1], a.shape[:-1], co.shape, ci.shape, pw.shape, ib,
                        ta.shape, tb.shape],
                       ["origin", "direction", "light_pos", "axis", "cos_outer", "cos_inner", "power", "intensity",
                        "t_min", "t_max"])
    if range is not None and not isinstance(range, (int, float, np.integer, np.floating)):
        raise TypeError("range must be a number or None")
    if nodes is not None and not isinstance(nodes, (int, np.integer)):
        raise TypeError("nodes must be an integer or None")
    out = _polyvol._spot_batch(None if table is not None else med, table, _flat(o, batch, 3), _flat(d, batch, 3),
                               _flat(p, batch, 3), _flat(a, batch, 3), _flat(co, batch), _flat(ci, batch), falloff,
                               _flat(pw, batch), -1 if nodes is None else int(nodes), _flat(inten, batch, 3),
                               _flat(ta, batch), _flat(tb, batch), float(min_distance),
                               np.inf if range is None else float(range))
    return out.reshape(batch + (3,))
