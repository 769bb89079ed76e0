# SPDX-License-Identifier: Apache-2.0
"""polyvol.lut: table layout, texture() filtering vs a numpy bilinear sampler, files, errors."""

import numpy as np
import pytest

import polyvol


@pytest.fixture(scope="module")
def tiny():
    m = polyvol.Medium([polyvol.PhaseTerm("henyey_greenstein", 0.02, g=-0.43),
                        polyvol.PhaseTerm("mie_hazy", [0.01, 0.011, 0.012])], 0.003)
    return polyvol.lut.build(m, (32, 16), spot_layers=True)


def np_bilinear(data, s, t):
    """GPU texture(): texel centres at (i + 0.5)/n, clamp-to-edge, bilinear; data (nz, nx, c)."""
    nz, nx = data.shape[:2]
    fs = np.clip(s * nx - 0.5, 0, nx - 1)
    ft = np.clip(t * nz - 0.5, 0, nz - 1)
    i0 = np.minimum(fs.astype(int), nx - 2)
    j0 = np.minimum(ft.astype(int), nz - 2)
    a, b = (fs - i0)[..., None], (ft - j0)[..., None]
    d = data.astype(np.float64)
    return ((1 - b) * ((1 - a) * d[j0, i0] + a * d[j0, i0 + 1]) + b * ((1 - a) * d[j0 + 1, i0] + a * d[j0 + 1, i0 + 1]))


def test_layout_and_metadata(tiny):
    assert tiny.data.shape == (3, 16, 32, 2) and tiny.data.dtype == np.float32
    assert not tiny.data.flags.writeable
    assert np.all(np.isfinite(tiny.data)) and np.all(tiny.data[0] > 0)
    md = tiny.metadata
    assert (md["nx"], md["nz"], md["layers"], md["channels"], md["precision"]) == (32, 16, 3, 2, "f32")
    assert polyvol.Medium.from_json(md["medium"]).to_json() == tiny.medium.to_json()
    assert 0 < tiny.peak_width <= 1 and 0 < tiny.back_peak_width <= 1


def test_sample_matches_numpy_bilinear(tiny):
    rng = np.random.default_rng(3)
    s, t = rng.uniform(-0.1, 1.1, 200), rng.uniform(-0.1, 1.1, 200)
    for layer in range(3):
        # same float32 texels combined in double on both sides: rounding only
        np.testing.assert_allclose(tiny.sample(layer, s, t), np_bilinear(tiny.data[layer], s, t), rtol=1e-14,
                                   atol=1e-300)
    # unit-range lookups at x = i/(nx − 1), z = j/(nz − 1) hit texel centres exactly
    i, j = np.arange(32), 5
    np.testing.assert_allclose(tiny.lookup(0, i / 31, np.full(32, j / 15)), tiny.data[0, j], rtol=1e-12)
    assert tiny.sample(1, np.zeros((4, 5)), np.zeros((4, 5))).shape == (4, 5, 2)


def test_save_load_round_trip(tiny, tmp_path):
    path = tmp_path / "t.exr"
    polyvol.lut.save(tiny, path, error_bound=1.5e-3, error_samples=10)
    back, info = polyvol.lut.load(path)
    assert info == {"error_bound": 1.5e-3, "error_samples": 10}
    np.testing.assert_array_equal(back.data, tiny.data)
    assert back.medium.to_json() == tiny.medium.to_json()
    again = polyvol.lut.from_arrays(tiny.medium, np.array(tiny.data))
    np.testing.assert_array_equal(again.data, tiny.data)


def test_f16_is_exact_half(tmp_path):
    m = polyvol.Medium([polyvol.PhaseTerm("rayleigh", 0.01)], 0.0)
    t = polyvol.lut.build(m, (16, 8), "f16", spot_layers=False)
    assert t.precision == "f16" and t.layers == 1
    np.testing.assert_array_equal(t.data.astype(np.float16).astype(np.float32), t.data)
    err = t.measure_error(20)
    assert 0 <= err < 0.5


def test_errors(tiny, tmp_path):
    with pytest.raises(OSError):
        polyvol.lut.load(tmp_path / "missing.exr")
    junk = tmp_path / "junk.exr"
    junk.write_bytes(b"not an exr file at all")
    with pytest.raises(OSError):
        polyvol.lut.load(junk)
    with pytest.raises(OSError):
        polyvol.lut.save(tiny, tmp_path / "no_such_dir" / "x.exr")
    with pytest.raises(ValueError, match="lut.nx"):
        polyvol.lut.build(tiny.medium, (4, 16))
    with pytest.raises(ValueError, match="precision"):
        polyvol.lut.build(tiny.medium, (16, 16), "f64")
    # A medium without phase terms (a vacuum, a pure absorber) tabulates to a table of no
    # channels (its in-scatter is 0; it used to be refused); a file of no channels is refused.
    empty = polyvol.lut.build(polyvol.Medium([], 0.1), (16, 16))
    assert empty.channels == 0
    with pytest.raises(ValueError, match="empty table"):
        polyvol.lut.save(empty, tmp_path / "empty.exr")
    with pytest.raises(TypeError):
        polyvol.lut.build(tiny.medium, 16)
    with pytest.raises(ValueError, match="layer"):
        tiny.sample(3, 0.5, 0.5)
    with pytest.raises(ValueError, match="shape"):
        polyvol.lut.from_arrays(tiny.medium, np.zeros((1, 8, 8, 3), np.float32))
    with pytest.raises(ValueError, match="finite"):
        polyvol.lut.from_arrays(tiny.medium, np.full((1, 8, 8, 2), np.nan, np.float32))


def test_default_size_is_the_libraries():
    # One default table size everywhere (media/lut_defaults.h): what lut.build and the cached tables
    # use is the C++ LutOptions default that polyvol-bake and polyvol-shadergen use.
    import inspect
    assert polyvol.lut.DEFAULT_SIZE == tuple(polyvol.lut._core.default_size)
    assert inspect.signature(polyvol.lut.build).parameters["size"].default == polyvol.lut.DEFAULT_SIZE
    assert polyvol.lut.DEFAULT_SIZE == (384, 168)
