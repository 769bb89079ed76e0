# SPDX-License-Identifier: Apache-2.0
"""In-scatter integrals: directional closed form vs numpy, point/spot reference vs numpy
quadrature, "lut" vs "reference", broadcasting and errors."""

import numpy as np
import pytest

import polyvol
from conftest import LUT_256x64_TOL, composite_gl, np_hg, np_rayleigh

S1, S2 = np.array([0.013, 0.021, 0.017]), np.array([0.0031, 0.0052, 0.0113])
SA = np.array([0.0023, 0.0011, 0.0007])
ST = S1 + S2 + SA


def np_sp(mu):
    """Σ σ_s,i p_i(μ) of mix_medium, shape mu.shape + (3,)."""
    mu = np.asarray(mu)[..., None]
    return S1 * np_hg(mu, 0.37) + S2 * np_rayleigh(mu)


# ---- directional ---------------------------------------------------------------------------------

def test_directional_closed_form(mix_medium):
    mu = np.array([-1.0, -0.43, 0.0, 0.61, 1.0])[:, None]
    d = np.array([0.0, 1e-3, 17.0, 2.5e3, np.inf])
    out = polyvol.inscatter_directional(mix_medium, mu, d)
    assert out.shape == (5, 5, 3)
    # (1 − e^{−σd})/σ via expm1 (exact as σd → 0; → 1/σ at d = ∞).
    ref = np_sp(mu)[:, :, :] * (-np.expm1(-ST * d[:, None]) / ST)[None, :, :]
    np.testing.assert_allclose(out, ref, rtol=1e-14, atol=0)


def test_directional_light_travel_matches_quadrature(mix_medium):
    # L/E = σ_s p(μ) ∫_0^d e^{−σ_t (ℓ0 − tμ)} e^{−σ_t t} dt (light attenuated along its own path).
    for mu, d, l0 in ((-0.37, 40.0, 3.0), (0.2, 11.0, 5.0), (0.9999, 300.0, 400.0)):
        out = polyvol.inscatter_directional(mix_medium, mu, d, light_travel=l0)
        ref = np.array([composite_gl(lambda t: np.exp(-ST[c] * (l0 - t * mu) - ST[c] * t), 0.0, d, 8)
                        for c in range(3)]) * np_sp(mu)
        np.testing.assert_allclose(out, ref, rtol=1e-13)


def test_directional_thin_limit():
    m = polyvol.Medium([polyvol.PhaseTerm("isotropic", 1e-14)], 0.0)
    np.testing.assert_allclose(polyvol.inscatter_directional(m, 0.3, 1e3), 1e-14 / (4 * np.pi) * 1e3, rtol=1e-10)
    vac = polyvol.Medium([], 0.0)
    assert np.all(polyvol.inscatter_directional(vac, 0.3, 5.0) == 0)


def test_directional_errors(mix_medium):
    with pytest.raises(ValueError, match="depth"):
        polyvol.inscatter_directional(mix_medium, 0.1, -1.0)
    with pytest.raises(ValueError, match=r"mu\[1\]"):
        polyvol.inscatter_directional(mix_medium, [0.1, 1.5], 1.0)
    with pytest.raises(ValueError, match="infinite"):
        polyvol.inscatter_directional(polyvol.Medium([], 0.0), 0.1, np.inf)
    with pytest.raises(ValueError, match="broadcast"):
        polyvol.inscatter_directional(mix_medium, np.zeros(3), np.ones(4))
    with pytest.raises(TypeError):
        polyvol.inscatter_directional("fog", 0.1, 1.0)


# ---- point lights ---------------------------------------------------------------------------------

def np_point(o, v, p, intensity, ta, tb):
    """I ∫ Σσ_s p(μ) e^{−σ_t (t + r)}/r² dt in ξ = atan((t − t0)/h): dt/r² = dξ/h, μ = −sin ξ,
    composite Gauss–Legendre (400 panels × 16 points: converged to rounding for these rays)."""
    v = v / np.linalg.norm(v)
    t0 = np.dot(p - o, v)
    h = np.linalg.norm(np.cross(p - o, v))
    xa, xb = np.arctan((ta - t0) / h), np.arctan((tb - t0) / h) if np.isfinite(tb) else np.pi / 2

    def f(xi):
        t = t0 + h * np.tan(xi)
        r = h / np.cos(xi)
        return np_sp(-np.sin(xi)) * np.exp(-ST * (t + r)[..., None]) / h

    return intensity * np.array([composite_gl(lambda x: f(x)[..., c], xa, xb, 400) for c in range(3)])


RAYS = [  # origin, direction, light, t_max
    ([0, 0, 0], [0, 0, -1], [1.0, 2.0, -30.0], 80.0),
    ([0.3, -1.0, 2.0], [0.6, 0.0, -0.8], [-3.0, 1.0, 10.0], 250.0),   # light behind the eye
    ([0, 0, 0], [1, 1, 0], [40.0, 40.7, 0.1], 500.0),                  # grazing the light
    ([0, 0, 0], [0, 1, 0], [0.0, 900.0, 20.0], np.inf),               # optically thick, to ∞
]


@pytest.mark.parametrize("o,v,p,tb", RAYS)
def test_point_reference_matches_numpy(mix_medium, o, v, p, tb):
    o, v, p = np.array(o, float), np.array(v, float), np.array(p, float)
    out = polyvol.inscatter_point(mix_medium, o, v, p, [3.0, 5.0, 7.0], tb, method="reference")
    # Reference: adaptive Gauss–Kronrod at 1e-12 relative; numpy side converged to ~1e-14.
    np.testing.assert_allclose(out, np_point(o, v, p, np.array([3.0, 5.0, 7.0]), 0.0, tb), rtol=1e-9)


def test_point_lut_vs_reference_batch(mix_medium, small_lut):
    rng = np.random.default_rng(7)
    n = 64
    d = rng.normal(size=(n, 3))
    light = rng.uniform(-60, 60, size=(n, 3))
    tb = rng.uniform(1.0, 300.0, size=n)
    ta = tb * rng.uniform(0, 0.5, size=n)
    lut = polyvol.inscatter_point(mix_medium, 0.0 * d, d, light, 2.0, tb, t_min=ta, lut=small_lut)
    ref = polyvol.inscatter_point(mix_medium, np.zeros(3), d, light, 2.0, tb, t_min=ta, method="reference")
    assert lut.shape == ref.shape == (n, 3)
    np.testing.assert_allclose(lut, ref, rtol=LUT_256x64_TOL)


def test_point_broadcasting(mix_medium, small_lut):
    # (N, 1) lights against (M,) segment ends → (N, M, 3); float32 and list inputs.
    lights = np.array([[1.0, 2.0, -30.0], [0.0, 5.0, -3.0]], np.float32)[:, None, :]
    tb = [10.0, 50.0, 80.0]
    out = polyvol.inscatter_point(None, [0, 0, 0], [0, 0, -1], lights, 1.0, tb, lut=small_lut)
    assert out.shape == (2, 3, 3) and out.dtype == np.float64
    one = polyvol.inscatter_point(mix_medium, [0, 0, 0], [0, 0, -1], lights[1, 0], 1.0, 50.0, lut=small_lut)
    assert one.shape == (3,)
    np.testing.assert_array_equal(out[1, 1], one)
    # intensity scales linearly per channel
    rgb = polyvol.inscatter_point(mix_medium, [0, 0, 0], [0, 0, -1], lights[1, 0], [1.0, 2.0, 3.0], 50.0, lut=small_lut)
    np.testing.assert_allclose(rgb, one * [1, 2, 3], rtol=1e-15)


def test_point_errors(mix_medium, small_lut):
    call = lambda **kw: polyvol.inscatter_point(mix_medium, kw.pop("o", [0, 0, 0]), kw.pop("v", [0, 0, -1]),  # noqa
                                                kw.pop("p", [0, 1, -5]), lut=small_lut, **kw)
    with pytest.raises(ValueError, match="t_max"):
        call(t_max=-1.0)
    with pytest.raises(ValueError, match="t_max"):
        call(t_min=5.0, t_max=1.0)
    with pytest.raises(ValueError, match="direction"):
        call(v=[0, 0, 0], t_max=1.0)
    with pytest.raises(ValueError, match="last axis"):
        call(v=[0, 0], t_max=1.0)
    with pytest.raises(ValueError, match="intensity"):
        call(intensity=-1.0, t_max=1.0)
    with pytest.raises(ValueError, match="method"):
        call(method="fast", t_max=1.0)
    with pytest.raises(ValueError, match="broadcast"):
        call(p=np.zeros((2, 3)), t_max=np.ones(3))
    with pytest.raises(ValueError, match="different medium"):
        polyvol.inscatter_point(polyvol.Medium.preset("fog"), [0, 0, 0], [0, 0, -1], [0, 1, -5], 1.0, 1.0,
                                lut=small_lut)


# ---- spotlights ------------------------------------------------------------------------------------

def np_spot(o, v, p, a, cos_o, power, intensity, tb):
    """Spot in-scatter by numpy: the ξ integrand of np_point times the falloff
    ((cos φ − cos θ_o)/(1 − cos θ_o))^N inside the cone; the cone's boundary crossings are found
    on a 20001-point grid in ξ and refined by 80 bisections, each inside interval integrated by
    composite Gauss–Legendre (200 panels × 16)."""
    v = v / np.linalg.norm(v)
    a = a / np.linalg.norm(a)
    t0 = np.dot(p - o, v)
    w = o + t0 * v - p
    h = np.linalg.norm(w)
    xb = np.arctan((tb - t0) / h) if np.isfinite(tb) else np.pi / 2
    xa = np.arctan((0.0 - t0) / h)
    cphi = lambda xi: (np.dot(a, v) * np.sin(xi) + np.dot(a, w / h) * np.cos(xi))  # noqa: E731
    g = lambda xi: cphi(xi) - cos_o  # noqa: E731
    grid = np.linspace(xa, xb, 20001)
    s = g(grid) > 0
    cuts = [xa]
    for i in np.nonzero(s[1:] != s[:-1])[0]:
        lo, hi = grid[i], grid[i + 1]
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if (g(mid) > 0) == s[i] else (lo, mid)
        cuts.append(0.5 * (lo + hi))
    cuts.append(xb)

    def f(xi):
        t = t0 + h * np.tan(xi)
        r = h / np.cos(xi)
        fall = np.clip((cphi(xi) - cos_o) / (1 - cos_o), 0, None) ** power
        return (np_sp(-np.sin(xi)) * (fall * np.exp(-0.0 * t))[..., None] * np.exp(-ST * (t + r)[..., None]) / h)

    total = np.zeros(3)
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        if g(0.5 * (lo + hi)) > 0:
            total += [composite_gl(lambda x: f(x)[..., c], lo, hi, 200) for c in range(3)]
    return intensity * total


SPOTS = [  # origin, direction, light, axis, cos_outer, t_max
    ([0, 0, 0], [0, 0, -1], [1.0, 2.0, -30.0], [0.0, -1.0, -0.2], 0.8, 80.0),
    ([0, 0, 0], [0.3, 0.1, -1.0], [5.0, 0.0, -20.0], [-0.4, 0.0, 1.0], 0.93, 120.0),   # cone towards the eye
    ([0, 0, 0], [1.0, 0.0, 0.0], [30.0, 3.0, 0.0], [0.1, -1.0, 0.05], 0.2, np.inf),    # wide cone, ray to ∞
]


@pytest.mark.parametrize("falloff,power", [("none", 0.0), ("fixed", 1.0), ("custom", 2.0), ("custom", 4.7)])
@pytest.mark.parametrize("o,v,p,a,co,tb", SPOTS)
def test_spot_reference_matches_numpy(mix_medium, o, v, p, a, co, tb, falloff, power):
    o, v, p, a = (np.array(x, float) for x in (o, v, p, a))
    out = polyvol.inscatter_spot(mix_medium, o, v, p, a, co, falloff, power, intensity=2.5, t_max=tb,
                                 method="reference")
    ref = np_spot(o, v, p, a, co, power, 2.5, tb)
    assert np.all(ref > 0)
    # Reference: adaptive Gauss–Kronrod at 1e-12.  numpy: the cone edge is located to 1e-15 in ξ
    # and f^N with N < 1 is never used, so the panels see a smooth integrand: ~1e-12.
    np.testing.assert_allclose(out, ref, rtol=1e-8)


@pytest.mark.parametrize("falloff,power,tol", [
    ("none", 0.0, LUT_256x64_TOL),      # point-light table lookups at the clipped ends
    ("fixed", 1.0, LUT_256x64_TOL),     # 3-layer tails, same parameterisation and builder
    # custom: Gauss–Legendre over the clipped interval that reads no texels; spot.h states
    # ≤ 3.3e-7 at the default 17 nodes (tests/spot_test.cpp), so the required 1e-6 is the bar.
    ("custom", 2.0, 1e-6),
])
def test_spot_lut_vs_reference(mix_medium, small_lut, falloff, power, tol):
    o, v, p, a, co, tb = (np.array(x, float) if isinstance(x, list) else x for x in zip(*SPOTS))
    o, v, p, a = (np.stack(x) for x in (o, v, p, a))
    co, tb = np.array(co), np.array(tb)
    lut = polyvol.inscatter_spot(mix_medium, o, v, p, a, co, falloff, power, 1.0, tb, lut=small_lut)
    ref = polyvol.inscatter_spot(mix_medium, o, v, p, a, co, falloff, power, 1.0, tb, method="reference")
    assert lut.shape == (3, 3)
    np.testing.assert_allclose(lut, ref, rtol=tol)


def np_spot_smooth(o, v, p, a, cos_o, cos_i, rng, intensity, tb, panels=20000):
    """glTF's spot (smooth falloff, range window) directly in t: I Σσ_s p(μ) f(φ) A(r) e^{−σ_t (t + r)}
    with f = clamp((cos φ − cos θ_o)/(cos θ_i − cos θ_o), 0, 1)², A = clamp(1 − (r/range)⁴, 0, 1)/r²."""
    def f(t):
        x = o + t[..., None] * v - p
        r = np.linalg.norm(x, axis=-1)  # ω = x/r, μ = −v·ω
        cphi = (x @ a) / r
        fall = np.clip((cphi - cos_o) / (cos_i - cos_o), 0, 1) ** 2
        att = np.clip(1 - (r / rng) ** 4, 0, 1) / r**2
        return np_sp(-(x @ v) / r) * (fall * att)[..., None] * np.exp(-ST * (t + r)[..., None])
    return intensity * np.array([composite_gl(lambda t: f(t)[..., c], 0.0, tb, panels) for c in range(3)])


# glTF's light model through Python: the smooth falloff with a distinct inner cone and a range
# that cuts the cone, against a numpy quadrature written from the specification's formulas.
# The ray passes 12 m below the light: range 14 cuts the cone's chord, 40 only weights it.
@pytest.mark.parametrize("cos_i,rng", [(0.97, 14.0), (0.9, 40.0), (0.9, np.inf)])
def test_spot_smooth_range_matches_numpy(mix_medium, small_lut, cos_i, rng):
    o, v = np.zeros(3), np.array([0.0, 0.0, -1.0])
    p, a = np.array([1.0, 12.0, -30.0]), np.array([0.0, -1.0, -0.05])
    a = a / np.linalg.norm(a)
    tb = 80.0
    kw = dict(intensity=2.5, t_max=tb, cos_inner=cos_i, range=None if np.isinf(rng) else rng)
    ref = polyvol.inscatter_spot(mix_medium, o, v, p, a, 0.8, "smooth", method="reference", **kw)
    num = np_spot_smooth(o, v, p, a, 0.8, cos_i, rng, 2.5, tb)
    assert np.all(ref > 0)
    # numpy: composite 16-point Gauss–Legendre on 20 000 panels (h = 4 mm) over an integrand smooth
    # but for ≤ 4 kinks (the inner cone's crossings, the outer cone's, the window's zero at
    # r = range), each costing O(h²) of one panel; measured 3.7e-10 relative, falling ~16× when h
    # halves (so it is numpy's error, the reference's adaptive rule runs at 1e-12): 1e-8.
    np.testing.assert_allclose(ref, num, rtol=1e-8)
    lut = polyvol.inscatter_spot(mix_medium, o, v, p, a, 0.8, "smooth", lut=small_lut, **kw)
    # The table path: ramps by the custom rule (≤ 3.3e-7 at 17 nodes, spot.h) and the full-power
    # piece by the table (LUT_256x64_TOL; measured 1.2e-4 without a range) or, with a range, by the
    # rule with N = 0 (measured 1e-15 here).
    np.testing.assert_allclose(lut, ref, rtol=max(1e-5, LUT_256x64_TOL))
    # cos_inner = cos_outer: the hard-edged cone, the falloff-free spot's integrand exactly.
    hard = dict(kw, cos_inner=0.8)
    np.testing.assert_allclose(polyvol.inscatter_spot(mix_medium, o, v, p, a, 0.8, "smooth", method="reference", **hard),
                               polyvol.inscatter_spot(mix_medium, o, v, p, a, 0.8, "none", method="reference", **hard),
                               rtol=1e-12)


def test_spot_outside_cone_is_zero_and_errors(mix_medium, small_lut):
    # the ray runs away from a cone pointing the other way
    out = polyvol.inscatter_spot(mix_medium, [0, 0, 0], [0, 0, -1], [0, 0, 5], [0, 0, 1], 0.9, t_max=50.0,
                                 lut=small_lut)
    np.testing.assert_array_equal(out, 0.0)
    with pytest.raises(ValueError, match="cos_outer"):
        polyvol.inscatter_spot(mix_medium, [0, 0, 0], [0, 0, -1], [0, 1, -5], [0, -1, 0], 1.0, t_max=5.0,
                               lut=small_lut)
    with pytest.raises(ValueError, match="falloff"):
        polyvol.inscatter_spot(mix_medium, [0, 0, 0], [0, 0, -1], [0, 1, -5], [0, -1, 0], 0.5, "soft",
                               t_max=5.0, lut=small_lut)
    with pytest.raises(ValueError, match="cos_inner"):  # the inner cone outside the outer one
        polyvol.inscatter_spot(mix_medium, [0, 0, 0], [0, 0, -1], [0, 1, -5], [0, -1, 0], 0.5, "smooth",
                               t_max=5.0, lut=small_lut, cos_inner=0.4)
    with pytest.raises(ValueError, match="range"):
        polyvol.inscatter_spot(mix_medium, [0, 0, 0], [0, 0, -1], [0, 1, -5], [0, -1, 0], 0.5, "smooth",
                               t_max=5.0, lut=small_lut, range=-2.0)
    with pytest.raises(ValueError, match="power"):
        polyvol.inscatter_spot(mix_medium, [0, 0, 0], [0, 0, -1], [0, 1, -5], [0, -1, 0], 0.5, "custom", -1.0,
                               t_max=5.0, lut=small_lut)
    one_layer = polyvol.lut.build(polyvol.Medium([polyvol.PhaseTerm("isotropic", 0.01)], 0.0), (16, 16),
                                  spot_layers=False)
    with pytest.raises(ValueError, match="3-layer"):
        polyvol.inscatter_spot(None, [0, 0, 0], [0, 0, -1], [0, 1, -5], [0, -1, 0], 0.5, "fixed", t_max=5.0,
                               lut=one_layer)
