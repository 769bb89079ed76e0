# SPDX-License-Identifier: Apache-2.0
"""polyvol.lut and the table in-scatter against hostile input, failing callbacks and Ctrl-C.

What could kill the interpreter (an out-of-bounds read, std::terminate) runs in a subprocess, so
that a regression fails this test instead of the whole session."""

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import polyvol

HOSTILE = [math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300, -1e-300]


def _python(code, timeout=120):
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=timeout, env=dict(os.environ))


@pytest.fixture(scope="module")
def fog_lut():
    return polyvol.lut.build(polyvol.Medium.preset("fog"), (16, 8))


def test_nan_coordinates_are_refused_not_read_out_of_bounds():
    r = _python("""
        import math, polyvol
        L = polyvol.lut.build(polyvol.Medium.preset('fog'), (16, 8))
        for f in (lambda: L.sample(0, math.nan, 0.5), lambda: L.sample(0, 0.5, math.nan),
                  lambda: L.lookup(0, math.nan, 0.5), lambda: L.lookup(2, [0.5, 0.5], [0.1, math.nan])):
            try:
                f()
                print('accepted')
            except polyvol.ValidationError as e:
                print('refused', e.field)
    """)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split("\n")[:4] == ["refused lut.sample.s", "refused lut.sample.t", "refused lut.lookup.x",
                                        "refused lut.lookup.z"]


def test_infinite_and_huge_coordinates_clamp_to_the_edge(fog_lut):
    # clamp-to-edge: beyond the edge reads exactly what the edge coordinate (0 or 1) reads
    for layer in range(fog_lut.layers):
        for other in (0.0, 0.4, 1.0):
            for v in HOSTILE[1:]:
                edge = 1.0 if v > 0.5 else 0.0
                assert np.array_equal(fog_lut.sample(layer, v, other), fog_lut.sample(layer, edge, other))
                assert np.array_equal(fog_lut.sample(layer, other, v), fog_lut.sample(layer, other, edge))
                assert np.array_equal(fog_lut.lookup(layer, v, other), fog_lut.lookup(layer, edge, other))
                assert np.array_equal(fog_lut.lookup(layer, other, v), fog_lut.lookup(layer, other, edge))


def test_inscatter_sweep_refuses_or_stays_finite(fog_lut):
    m = fog_lut.medium
    base = dict(origin=[0.0, 0.0, 0.0], direction=[1.0, 0.0, 0.0], light_pos=[2.0, 0.5, 0.0], t_max=6.0,
                t_min=0.0, min_distance=1e-3)
    for method in ("lut", "reference"):
        for key in ("origin", "direction", "light_pos", "t_max", "t_min", "min_distance"):
            for v in HOSTILE:
                for k in range(3 if isinstance(base[key], list) else 1):
                    args = {a: (list(b) if isinstance(b, list) else b) for a, b in base.items()}
                    if isinstance(args[key], list):
                        args[key][k] = v
                    else:
                        args[key] = v
                    must_refuse = math.isnan(v) or (math.isinf(v) and key not in ("t_max",))
                    try:
                        out = polyvol.inscatter_point(None if method == "lut" else m, method=method,
                                                      lut=fog_lut if method == "lut" else None, **args)
                    except ValueError:
                        continue
                    assert not must_refuse, (method, key, k, v)
                    assert np.all(np.isfinite(out)) and np.all(out >= 0.0), (method, key, k, v, out)


def test_far_geometry_scales_like_the_unit_scale_one():
    # Every length × λ, σ × 1/λ: L scales by I/λ² (tests/lut_robustness_test.cpp derives the 1e-12).
    def hg(scale):
        return polyvol.Medium([polyvol.PhaseTerm("henyey_greenstein", [0.05 / scale, 0.04 / scale, 0.03 / scale],
                                                 g=0.6)], 0.01 / scale)
    unit_lut = polyvol.lut.build(hg(1.0), (32, 16), spot_layers=False)
    for lam in (1e154, 1e160, 1e200):
        far_lut = polyvol.lut.from_arrays(hg(lam), unit_lut.data)
        want = polyvol.inscatter_point(None, [0, 0, 0], [1, 0, 0], [2, 0.5, 0], t_max=6.0, lut=unit_lut)
        got = polyvol.inscatter_point(None, [0, 0, 0], [1, 0, 0], [2 * lam, 0.5 * lam, 0], intensity=1e300,
                                      t_max=6.0 * lam, min_distance=1e-3 * lam, lut=far_lut)
        scaled = want * (1e300 / lam) / lam
        np.testing.assert_allclose(got, scaled, rtol=1e-12)


def test_a_raising_progress_callback_propagates_from_a_threaded_build():
    r = _python("""
        import polyvol
        m = polyvol.Medium.preset('fog')
        def boom(f):
            raise ZeroDivisionError('from progress')
        for threads in (1, 2, 4):
            try:
                polyvol.lut.build(m, (64, 64), threads=threads, progress=boom)
                print('no error')
            except ZeroDivisionError as e:
                print('raised', e)
    """)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split("\n")[:3] == ["raised from progress"] * 3


def test_a_non_callable_progress_is_refused():
    with pytest.raises(TypeError, match="progress"):
        polyvol.lut.build(polyvol.Medium.preset("fog"), (16, 8), progress=5)


def test_limits_are_checked_before_any_work():
    m = polyvol.Medium.preset("fog")
    with pytest.raises(polyvol.ValidationError, match="GiB") as e:
        polyvol.lut.build(m, (16384, 16384), progress=lambda f: pytest.fail("the build started"))
    assert e.value.field == "lut.size"
    with pytest.raises(polyvol.ValidationError) as e:
        polyvol.lut.build(m, (16385, 8))
    assert e.value.field == "lut.nx"
    many = polyvol.Medium([polyvol.PhaseTerm("isotropic", 1e-3)] * 257, 0.0)
    with pytest.raises(polyvol.ValidationError) as e:
        polyvol.lut.build(many, (8, 8), progress=lambda f: pytest.fail("the build started"))
    assert e.value.field == "medium.terms"


# ---- Ctrl-C ------------------------------------------------------------------------------------------

# A subprocess sends itself SIGINT 0.3 s into a call that would run for many seconds and reports how
# long the KeyboardInterrupt took to arrive.  The requirement is 0.5 s; the bindings poll for signals
# every 20 ms and the work polls its cancellation once per texel, solver iteration or ray (µs … ms).
_INTERRUPT = """
import os, signal, threading, time
import numpy as np
import polyvol
m = polyvol.Medium.preset('fog')
sent = []
def fire():
    sent.append(time.perf_counter())
    os.kill(os.getpid(), signal.SIGINT)
threading.Timer(0.3, fire).start()
start = time.perf_counter()
try:
    {work}
    print('finished after', time.perf_counter() - start)
except KeyboardInterrupt:
    print('latency', time.perf_counter() - sent[0])
"""


def _interrupt_latency(work):
    r = _python(_INTERRUPT.format(work=work))
    assert r.returncode == 0, r.stderr
    words = r.stdout.split()
    assert words[0] == "latency", r.stdout
    return float(words[1])


@pytest.mark.parametrize("work", [
    "polyvol.lut.build(m, (2048, 512), progress=lambda f: None)",  # every core, with a callback
    "polyvol.lut.build(m, (2048, 512), threads=1)",
    "polyvol.inscatter_point(m, np.zeros((200000, 3)), [1, 0, 0], [2, 0.5, 0], t_max=50.0, method='reference')",
    "polyvol.inscatter_spot(m, np.zeros((200000, 3)), [1, 0, 0], [2, 0.5, 0], [0, -1, 0], 0.5, method='reference')",
])
def test_ctrl_c_interrupts_long_calls(work):
    assert _interrupt_latency(work) < 0.5


@pytest.mark.skipif(not polyvol.fit.available, reason="built without polyvol::fit")
def test_ctrl_c_interrupts_fit_phase():
    work = ("mu = np.linspace(-1, 1, 2001); "
            "polyvol.fit.fit_phase(mu, polyvol.phase.henyey_greenstein(mu, 0.8) + 0.1, lobes=4, starts=100000)")
    assert _interrupt_latency(work) < 0.5
