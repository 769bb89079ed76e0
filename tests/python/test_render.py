# SPDX-License-Identifier: Apache-2.0
"""polyvol.render: polyvol-render's frame from Python (python_bindings/src/bind_render.cpp).

The Vulkan in-scatter is checked against the CPU reference (double-precision Gauss–Kronrod over the
exact lit intervals of the same shadow maps), the composite against the transmittance written
here in numpy from the medium's σ_t and the returned distances; Sponza renders with the sun; bad
arguments raise ValueError naming the argument; a missing device says so; Ctrl-C interrupts."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import polyvol

# ctest sets POLYVOL_EXPECT_RENDER=1 where the renderer is built (python_bindings/CMakeLists.txt):
# then a module without polyvol.render fails here instead of skipping.
EXPECTED = os.environ.get("POLYVOL_EXPECT_RENDER") == "1"
pytestmark = pytest.mark.skipif(not EXPECTED and not hasattr(polyvol._polyvol, "render"),
                                reason="built without the Vulkan scene renderer")

ROOT = pathlib.Path(__file__).resolve().parents[2]
SPONZA = ROOT / "scenes" / "sponza" / "sponza.glb"
W, H = 64, 36


def rel_rmse(a, r):
    return float(np.linalg.norm((a - r).ravel()) / np.linalg.norm(r.ravel()))


@pytest.fixture(scope="module")
def dusty():
    """dusty-room's spotlight in fog at 64×36 (the spot's in-scatter reads the medium table), both
    methods, rendering with one 512×128 table (the default size takes many seconds to bake)."""
    lut = polyvol.lut.build(polyvol.Medium.preset("fog"), (512, 128))
    return {m: polyvol.render("dusty-room", lut=lut, size=(W, H), method=m) for m in ("vulkan", "reference")}


def test_render_is_built():
    assert hasattr(polyvol._polyvol, "render"), "the module lacks render although the renderer is built"


def test_builtin_scene_vulkan_matches_reference(dusty):
    vk, ref = dusty["vulkan"], dusty["reference"]
    for r in (vk, ref):
        for img in (r.noscatter, r.inscatter, r.final):
            assert img.shape == (H, W, 3) and img.dtype == np.float32
            assert np.isfinite(img).all() and (img >= 0).all()
        assert r.depth.shape == (H, W) and r.depth.dtype == np.float32
        assert np.isfinite(r.depth).all() and (r.depth > 0).all()
        assert r.light == "spot" and r.scene == "dusty-room" and r.seconds["total"] > 0
    # The same GPU frame underneath both: its no-scatter image and depth are the same.
    np.testing.assert_array_equal(vk.noscatter, ref.noscatter)
    np.testing.assert_array_equal(vk.depth, ref.depth)
    assert ref.seconds["reference"] > 0 and vk.seconds["reference"] == 0
    # The bar of the C++ render tests (render_cases_test.cpp): relative RMSE <= 1 % of the
    # reference in-scatter.  The reference integrates the GPU's own shadow maps and depth, so what
    # remains is the GPU's error alone: the medium table (<= 1e-4 relative at the default
    # 2048×512, media/lut_defaults.h; bilinear error ∝ texel size², so ~16× that, ~2e-3, at
    # 512×128), fp32 accumulation (~1e-6), and the rasterised light-volume faces at
    # the shadow edges, where a pixel is lit or not as a whole while the reference cuts the ray
    # exactly — a few edge pixels of tens of percent each, which at 64×36 stay well under 1 % of
    # the image's norm (measured 1.1e-4, PSNR 107 dB, on lavapipe).
    assert ref.inscatter.max() > 0
    e = rel_rmse(vk.inscatter, ref.inscatter)
    assert e <= 0.01, f"relative RMSE {e:.3e}"


def test_composite_is_the_scene_through_the_medium(dusty):
    """final = L_in + C_scene·e^{−σ_t s} with s the returned distance: the GPU's apply_lighting
    and the reference's CPU composite both."""
    sigma_t = np.asarray(polyvol.Medium.preset("fog").sigma_t, dtype=np.float64)
    for r in dusty.values():
        t = np.exp(-sigma_t[None, None, :] * r.depth[..., None].astype(np.float64))
        want = r.inscatter.astype(np.float64) + r.noscatter.astype(np.float64) * t
        # The composite is stored in the RGBA16F colour image (binary16: 2^-11 relative rounding)
        # and the GPU's distance and exp are fp32 (~1e-6 relative): 1e-3 relative, and 1e-6
        # absolute for the near-black pixels (binary16's subnormal spacing is 6e-8).
        np.testing.assert_allclose(r.final, want, rtol=1e-3, atol=1e-6)


def test_sponza_with_the_sun():
    r = polyvol.render(SPONZA, medium=str(SPONZA.parent / "dust.json"), sun=(0, -1, 0.57),
                       camera=(-10, 5, 3.3, 6, 4.4, 2.4, 70), size=(96, 54), lut_size=(64, 16))  # the sun's in-scatter is closed form: no table lookups
    for img in (r.noscatter, r.inscatter, r.final):
        assert img.shape == (54, 96, 3) and img.dtype == np.float32 and np.isfinite(img).all()
    assert r.depth.shape == (54, 96) and np.isfinite(r.depth).all() and (r.depth > 0).all()
    assert r.light == "directional" and r.inscatter.max() > 0
    # Shafts, not a uniform glow: the lit fraction of the gallery is small (the README's ~10 arches).
    lum = r.inscatter.sum(axis=2)
    assert np.percentile(lum, 50) < 0.5 * lum.max()


@pytest.mark.parametrize("kwargs, name", [
    ({"method": "cuda"}, "method"),
    ({"size": (0, 36)}, "size"),
    ({"size": "64by36"}, "size"),
    ({"size": (64.5, 36)}, "size"),
    ({"light": "laser"}, "light"),
    ({"camera": "1,2,3"}, "camera"),
    ({"camera": (0, 0, 0, 0, 0, 0, 60)}, "camera"),
    ({"sun": (0, 0, 0)}, "sun"),
    ({"sun": (0, -1, 0, -3)}, "sun"),
    ({"medium": "no-such-medium"}, "medium"),
    ({"lut_size": (4, 4)}, "lut_size"),
    ({"sun": (0, -1, 0), "light": "spot"}, "light"),
])
def test_bad_arguments_raise_value_error_naming_them(kwargs, name):
    args = {"size": (W, H), **kwargs}
    with pytest.raises(ValueError, match=name) as e:
        polyvol.render("dusty-room", **args)
    assert "\n" not in str(e.value)


def test_unknown_medium_is_named_as_the_cli_names_it():
    """medium= resolves as polyvol-render's --medium does (media::medium_by_name_or_file, the one
    resolver): a name that is neither a preset nor a file lists the presets, in the CLI's words."""
    with pytest.raises(ValueError, match=r"unknown medium 'no-such-medium': not a preset \(.*fog.*\) and ") as e:
        polyvol.render("dusty-room", size=(W, H), medium="no-such-medium")
    assert "\n" not in str(e.value)


def test_bad_scenes():
    with pytest.raises(ValueError, match="scene"):
        polyvol.render("no-such-scene", size=(W, H))
    with pytest.raises((ValueError, OSError), match="missing.glb"):
        polyvol.render("missing.glb", size=(W, H))
    with pytest.raises(ValueError, match="light"):
        polyvol.render(SPONZA, light="spot", size=(W, H))  # Sponza has no lights of its own


def test_no_vulkan_device_says_so(monkeypatch):
    monkeypatch.setenv("POLYVOL_VK_DEVICE", "no-such-device")  # HeadlessOptions::device_name
    with pytest.raises(RuntimeError, match="Vulkan"):
        polyvol.render("dusty-room", size=(W, H))


# SIGINT is sent from the progress callback once the stage under test has begun (so the test does
# not depend on how long the stages before it take on a busy machine); the subprocess reports how
# long the KeyboardInterrupt took to arrive.
_INTERRUPT = """
import os, signal, time
import polyvol
sent = []
def progress(stage, fraction):
    if stage == {stage!r} and not sent:
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)
try:
    r = polyvol.render({args}, progress=progress)
    print('finished', r.seconds)
except KeyboardInterrupt:
    print('latency', time.perf_counter() - sent[0])
"""


@pytest.mark.parametrize("stage, args", [
    ("table", "'dusty-room', lut_size=(4096, 1024), size=(64, 36)"),  # ~20 s to bake uninterrupted
    ("reference", "'dusty-room', lut_size=(64, 16), size=(256, 144), method='reference'"),  # ~1 s of reference
])
def test_ctrl_c_interrupts_render(stage, args):
    """KeyboardInterrupt within 0.5 s of SIGINT in the table bake and in the reference (the
    bindings poll for signals every 20 ms; the bake polls per texel, the reference per row, ~ms)."""
    r = subprocess.run([sys.executable, "-c", _INTERRUPT.format(stage=stage, args=args)], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    words = r.stdout.split()
    assert words[0] == "latency", r.stdout
    assert float(words[1]) < 0.5


def test_progress_callback_exception_stops_the_render():
    stages = []

    def progress(stage, fraction):
        stages.append(stage)
        if stage == "reference":
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        polyvol.render("dusty-room", lut_size=(64, 16), size=(W, H), method="reference", progress=progress)
    assert stages[0] == "table" and "frame" in stages and stages[-1] == "reference"


def test_a_module_without_the_renderer_says_so(monkeypatch):
    monkeypatch.delattr(polyvol._polyvol, "render")  # what a build without Vulkan looks like
    with pytest.raises(NotImplementedError, match="built without the Vulkan scene renderer"):
        polyvol.render("dusty-room")
