# SPDX-License-Identifier: Apache-2.0
"""polyvol.PhaseTerm / Medium / presets / JSON against numpy formulas and error behaviour."""

import pickle

import numpy as np
import pytest

import polyvol
from conftest import np_hg, np_rayleigh, sphere_integral


def test_coefficients_and_phase(mix_medium):
    s1, s2 = np.array([0.013, 0.021, 0.017]), np.array([0.0031, 0.0052, 0.0113])
    sa = np.array([0.0023, 0.0011, 0.0007])
    np.testing.assert_allclose(mix_medium.sigma_s, s1 + s2, rtol=1e-15)
    np.testing.assert_allclose(mix_medium.sigma_t, s1 + s2 + sa, rtol=1e-15)
    np.testing.assert_allclose(mix_medium.albedo, (s1 + s2) / (s1 + s2 + sa), rtol=1e-15)
    mu = np.linspace(-1, 1, 9)
    ref = (s1 * np_hg(mu, 0.37)[:, None] + s2 * np_rayleigh(mu)[:, None]) / (s1 + s2)
    np.testing.assert_allclose(mix_medium.phase(mu), ref, rtol=1e-13)
    np.testing.assert_allclose(mix_medium.sigma_s_phase(mu), ref * (s1 + s2), rtol=1e-13)
    np.testing.assert_allclose(mix_medium.mean_cosine, s1 * 0.37 / (s1 + s2), rtol=1e-14)
    assert mix_medium.phase(0.3).shape == (3,)
    assert mix_medium.phase(np.zeros((4, 2))).shape == (4, 2, 3)
    np.testing.assert_allclose(mix_medium.transmittance([0.0, 7.3]),
                               np.exp(-np.outer([0.0, 7.3], s1 + s2 + sa)), rtol=1e-15)
    t = mix_medium.terms
    assert [x.kind for x in t] == ["henyey_greenstein", "rayleigh"] and t[0].params == {"g": 0.37}


@pytest.mark.parametrize("name", polyvol.Medium.preset_names())
def test_presets_are_normalised(name):
    m = polyvol.Medium.preset(name)
    assert m.name == name and np.all(m.sigma_t > 0)
    for c in range(3):
        assert sphere_integral(lambda x: m.phase(x)[..., c]) == pytest.approx(1.0, abs=1e-9)


def test_clear_air_is_rayleigh_from_wavelengths():
    m = polyvol.presets.clear_air()
    lam = np.array([680.0, 550.0, 440.0]) * 1e-3
    np.testing.assert_allclose(m.sigma_s, 1.24062e-6 / lam ** 4, rtol=1e-14)
    # Koschmieder: fog visibility 250 m → σ_t = 3.912/250.
    np.testing.assert_allclose(polyvol.presets.fog(250.0).sigma_t, 3.912 / 250.0, rtol=1e-15)


def test_json_round_trip_and_pickle(mix_medium, tmp_path):
    j = mix_medium.to_json()
    m2 = polyvol.Medium.from_json(j)
    assert m2.to_json() == j
    assert pickle.loads(pickle.dumps(mix_medium)).to_json() == j
    path = tmp_path / "m.json"
    mix_medium.save(str(path))
    assert polyvol.Medium.load(str(path)).to_json() == j
    tab = polyvol.PhaseTerm("tabulated", 0.5, mu=[-1, 0, 1], value=[1, 2, 3])
    m3 = polyvol.Medium([tab], 0.0)
    assert polyvol.Medium.from_json(m3.to_json()).terms[0].kind == "tabulated"
    # tabulated interpolant normalised: trapezoid mass of (1, 2, 3) on [-1, 0, 1] is 4 → p = v/(8π)
    np.testing.assert_allclose(m3.phase(0.5)[1], 2.5 / (8 * np.pi), rtol=1e-14)


def test_gameworks_mode():
    m = polyvol.Medium([polyvol.PhaseTerm("rayleigh", 1.0)], 0.0, mode="gameworks")
    np.testing.assert_allclose(m.phase(0.4)[0], 0.75 * (1 + 0.16), rtol=1e-15)
    with pytest.raises(ValueError, match="GameWorks"):
        polyvol.Medium([polyvol.PhaseTerm("draine", 1.0, g=0.2, alpha=1.0)], 0.0, mode="gameworks")


def test_errors(tmp_path):
    with pytest.raises(ValueError, match="unknown preset"):
        polyvol.Medium.preset("no-such-medium")
    with pytest.raises(ValueError, match="parse error"):
        polyvol.Medium.from_json("{not json")
    with pytest.raises(polyvol.ValidationError) as e:
        polyvol.Medium.from_json('{"polyvol_medium": 1, "absorption": [0, 0, 0], "terms": [{"type": "henyey_greenstein", "sigma_s": [1, 1, 1], "g": 1.5}]}')
    assert "terms[0].g" in e.value.field
    with pytest.raises(polyvol.ValidationError) as e:
        polyvol.PhaseTerm("henyey_greenstein", [0.1, -0.2, 0.1], g=0.3)
    assert e.value.field == "term.sigma_s.g" and e.value.value == "-0.20000000000000001"
    with pytest.raises(ValueError, match="unknown phase type"):
        polyvol.PhaseTerm("hg", 1.0)
    with pytest.raises(ValueError, match="3 numbers"):
        polyvol.PhaseTerm("rayleigh", [1.0, 2.0])
    with pytest.raises(TypeError):
        polyvol.PhaseTerm("rayleigh", 1.0, g=0.3)  # no such parameter
    with pytest.raises(TypeError):
        polyvol.PhaseTerm("draine", 1.0, g=0.3)  # alpha missing
    with pytest.raises(ValueError, match="absorption"):
        polyvol.Medium([], [0, 0, -1])
    with pytest.raises(ValueError, match="mode"):
        polyvol.Medium([], 0.0, mode="fancy")
    with pytest.raises(OSError):
        polyvol.Medium.load(str(tmp_path / "missing.json"))
    with pytest.raises(ValueError):
        polyvol.Medium.preset("fog").phase(1.01)
