# SPDX-License-Identifier: Apache-2.0
"""polyvol.plot and the README figure script produce PNG files."""

import os
import subprocess
import sys

import numpy as np
import pytest

import polyvol

plot = pytest.importorskip("polyvol.plot")


def test_plots_write_png(tmp_path):
    fog = polyvol.Medium.preset("fog")
    for name, ax in (("log", plot.phase_log({"fog": fog, "hg": lambda m: polyvol.phase.henyey_greenstein(m, 0.5)})),
                     ("polar", plot.phase_polar([fog]))):
        path = plot.save(ax, tmp_path / f"{name}.png")
        assert os.path.getsize(path) > 1000
    t = polyvol.lut.build(fog, (16, 8), spot_layers=False)
    assert os.path.getsize(plot.save(plot.lut_image(t), tmp_path / "lut.png")) > 1000


def test_make_figures_quick(tmp_path):
    script = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "make_figures.py")
    r = subprocess.run([sys.executable, script, str(tmp_path), "--quick"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    want = {"presets_phase_log.png", "presets_phase_polar.png", "lut_fog.png"}
    if polyvol.fit.available:
        want.add("fit_mie.png")
    assert want <= set(os.listdir(tmp_path))
