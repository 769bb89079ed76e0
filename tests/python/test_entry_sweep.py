# SPDX-License-Identifier: Apache-2.0
"""NaN, ±inf, ±1e300 and ±1e-300 through every public entry point of the medium, phase and in-scatter
API (the Python side of tests/entry_point_sweep_test.cpp): each call either raises a one-line
ValidationError whose field names the argument, or returns finite values.  Plus the overflow cases
of the normalisation: a direction of length 1e160 is the same direction."""

import numpy as np
import pytest

import polyvol

HOSTILE = [np.nan, np.inf, -np.inf, 1e300, -1e300, 1e-300, -1e-300]


def clean(call, field):
    """call() returns finite values, or raises a ValidationError naming `field` on one line."""
    try:
        out = call()
    except polyvol.ValidationError as e:
        assert field in e.field, f"error names {e.field!r}, not {field!r}: {e}"
        assert "\n" not in str(e)
        return
    assert np.all(np.isfinite(np.asarray(out, dtype=float))), out


def fog():
    return polyvol.Medium([polyvol.PhaseTerm("henyey_greenstein", 0.05, g=0.7)], 0.01)


def queries(m):
    """Every query of an accepted medium at ordinary arguments."""
    return np.concatenate([m.phase([-1, 0, 1]).ravel(), m.sigma_s_phase([-1, 1]).ravel(),
                           m.transmittance([0, 1e6]).ravel(), m.mean_cosine, m.albedo,
                           polyvol.inscatter_directional(m, [-1, 0.3, 1], 10.0).ravel()])


@pytest.mark.parametrize("x", HOSTILE)
def test_phase_parameters_and_values(x):
    for kind in ("henyey_greenstein", "cornette_shanks"):
        clean(lambda: queries(polyvol.Medium([polyvol.PhaseTerm(kind, 0.1, g=x)], 0.0)), "g")
    clean(lambda: queries(polyvol.Medium([polyvol.PhaseTerm("draine", 0.1, g=0.5, alpha=x)], 0.0)), "alpha")
    clean(lambda: queries(polyvol.Medium([polyvol.PhaseTerm("jendersie_deon", 0.1, diameter_um=x)], 0.0)),
          "diameter_um")
    clean(lambda: queries(polyvol.Medium([polyvol.PhaseTerm("tabulated", 0.1, mu=[-1, 0, 1], value=[1, x, 1])], 0)),
          "value")
    clean(lambda: polyvol.phase.henyey_greenstein(x, 0.5), "mu")
    clean(lambda: polyvol.phase.draine(0.3, 0.5, x), "alpha")
    clean(lambda: polyvol.phase.sample_hg(x, 0.5), "u")
    clean(lambda: polyvol.phase.pdf_draine(x, 0.5, 1.0, cells=64), "mu")


@pytest.mark.parametrize("x", HOSTILE)
def test_medium_coefficients_queries_and_json(x):
    clean(lambda: queries(polyvol.Medium([polyvol.PhaseTerm("henyey_greenstein", [0.1, x, 0.1], g=0.9999)], 0.01)),
          "sigma_s")
    clean(lambda: queries(polyvol.Medium([polyvol.PhaseTerm("rayleigh", 0.1)], [0.01, 0.01, x])), "absorption")
    m = fog()
    clean(lambda: m.phase(x), "mu")
    clean(lambda: m.sigma_s_phase(x), "mu")
    clean(lambda: m.transmittance(x), "distance")
    clean(lambda: polyvol.inscatter_directional(m, x, 1.0), "mu")
    clean(lambda: polyvol.inscatter_directional(m, 0.5, x), "depth")
    clean(lambda: polyvol.inscatter_directional(m, 0.5, 1.0, light_travel=x), "light_travel")
    text = repr(float(x)).replace("nan", "NaN").replace("inf", "Infinity")
    doc = ('{"polyvol_medium": 1, "absorption": [0.01, 0.01, 0.01], "terms": '
           '[{"type": "henyey_greenstein", "sigma_s": [0.1, %s, 0.1], "g": 0.5}]}' % text)
    clean(lambda: queries(polyvol.Medium.from_json(doc)), "json" if not np.isfinite(x) else "sigma_s")


# One ordinary ray and light per call; each argument in turn made hostile.
POINT_ARGS = dict(origin=[0.2, -0.1, 0.0], direction=[0.0, 0.0, 1.0], light_pos=[0.3, 0.5, 4.0],
                  intensity=2.0, t_max=12.0, t_min=0.5, min_distance=1e-3)
SPOT_ARGS = dict(POINT_ARGS, axis=[0.0, -0.6, 0.8], cos_outer=0.5, power=2.0, cos_inner=0.7)


def with_slot(args, key, index, x):
    a = dict(args)
    if isinstance(a[key], list):
        v = list(a[key])
        v[index] = x
        a[key] = v
    else:
        a[key] = x
    return a


@pytest.fixture(scope="module")
def tables():
    m = fog()
    return m, polyvol.lut.build(m, (32, 16), threads=1)


@pytest.mark.parametrize("x", HOSTILE)
def test_point_and_spot_lights(x, tables):
    m, lut = tables
    field = {"origin": "origin", "direction": "direction", "light_pos": "light_pos", "axis": "axis",
             "intensity": "intensity", "t_max": "t_", "t_min": "t_", "min_distance": "min_distance",
             "cos_outer": "cos_outer", "power": "power", "cos_inner": "cos_inner"}
    for key in SPOT_ARGS:
        for i in range(3 if isinstance(SPOT_ARGS[key], list) else 1):
            sa = with_slot(SPOT_ARGS, key, i, x)
            for method in ("lut", "reference"):
                kw = dict(lut=lut) if method == "lut" else dict(method="reference")
                if key in POINT_ARGS:
                    pa = with_slot(POINT_ARGS, key, i, x)
                    clean(lambda: polyvol.inscatter_point(None if method == "lut" else m, **pa, **kw), field[key])
                for falloff in ("none", "fixed", "custom", "smooth"):
                    clean(lambda: polyvol.inscatter_spot(None if method == "lut" else m, falloff=falloff, **sa, **kw),
                          field[key])


def test_directions_of_any_length_normalise(tables):
    # |d| = 1e160 overflows d·d: the old normalisation made it 0 and integrated along nothing
    # (0.19 instead of 1.9e-5).  Any positive multiple of a direction is that direction.
    m, lut = tables
    args = dict(origin=[0.0, 0.0, 0.0], light_pos=[0.3, 0.5, 4.0], t_max=12.0)
    want = polyvol.inscatter_point(m, direction=[0.0, 0.6, 0.8], method="reference", **args)
    for s in (1e160, 1e-160, 1e300, 1e-300):
        got = polyvol.inscatter_point(m, direction=[0.0, 0.6 * s, 0.8 * s], method="reference", **args)
        np.testing.assert_allclose(got, want, rtol=1e-14)
        spot = polyvol.inscatter_spot(m, direction=[0.0, 0.6, 0.8], axis=[0.0, -s, 0.0], cos_outer=0.5,
                                      method="reference", **args)
        np.testing.assert_allclose(spot, polyvol.inscatter_spot(m, direction=[0.0, 0.6, 0.8], axis=[0.0, -1.0, 0.0],
                                                                cos_outer=0.5, method="reference", **args),
                                   rtol=1e-14)


def test_vacuum_and_absorber_tabulate_with_no_inscatter():
    for m in (polyvol.Medium([], 0.0), polyvol.Medium([], [0.2, 0.1, 0.05])):
        lut = polyvol.lut.build(m, (16, 8), threads=1)
        out = polyvol.inscatter_point(None, [0, 0, 0], [0, 0, 1], [0.1, 0, 3], t_max=10.0, lut=lut)
        assert np.all(out == 0)
        np.testing.assert_allclose(m.transmittance(2.0), np.exp(-2.0 * m.absorption), rtol=1e-15)
