#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the README figures of the Python bindings into a directory:

  presets_phase_log.png    the preset media's phase functions, log p against θ
  presets_phase_polar.png  the same in polar form (log radius)
  fit_mie.png              a 2-lobe HG mixture and an HG + Draine fit to a Lorenz–Mie curve
                           (water droplets, gamma distribution r_eff = 5 µm, v_eff = 0.1, 550 nm)
  lut_fog.png              the fog preset's point-light table (layer 0)

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/make_figures.py OUT_DIR [--quick]
(--quick: smaller Mie grid and table, for tests).
"""

import argparse
import os

import numpy as np

import polyvol
from polyvol import plot


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--quick", action="store_true", help="coarser Mie curve and table")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    out = lambda name: os.path.join(a.out_dir, name)  # noqa: E731

    presets = {n: polyvol.Medium.preset(n) for n in polyvol.Medium.preset_names()}
    plot.save(plot.phase_log(presets), out("presets_phase_log.png"))
    plot.save(plot.phase_polar({n: presets[n] for n in ("clear-air", "haze", "fog", "fog-mie-murky")}),
              out("presets_phase_polar.png"))

    # Lorenz–Mie curve: dense in μ near the forward peak (uniform in θ).
    theta = np.linspace(np.pi, 0.0, 181 if a.quick else 721)
    mu = np.cos(theta)
    mu[0], mu[-1] = -1.0, 1.0
    dist = polyvol.mie.Gamma(2.0 if a.quick else 5.0, 0.1)
    m = polyvol.mie.water_refractive_index(0.55)
    bulk = polyvol.mie.compute_polydisperse(dist, m, 0.55, 1e8, mu,
                                            polyvol.mie.QuadratureOptions(max_dx=0.5 if a.quick else 0.1))
    p = bulk["phase"]
    ax = None
    if polyvol.fit.available:
        r2 = polyvol.fit.fit_phase(mu, p, lobes=2, starts=4 if a.quick else 8)
        rd = polyvol.fit.fit_phase(mu, p, hg_draine=True, starts=4 if a.quick else 8)
        ax = plot.fit_vs_data(mu, p, r2, label=f"Mie, gamma r_eff={dist.effective_radius_um} µm")
        th = np.degrees(theta)
        ax.semilogy(th, rd.evaluate(mu), color="tab:purple", lw=1.2, ls="--",
                    label=f"HG + Draine fit; rms log err {rd.rms_log_error:.3f}")
        ax.legend(fontsize="x-small")
        plot.save(ax, out("fit_mie.png"))

    fog = presets["fog"]
    table = polyvol.lut.build(fog, (128, 32) if a.quick else (512, 128), spot_layers=False)
    plot.save(plot.lut_image(table), out("lut_fog.png"))
    for name in sorted(os.listdir(a.out_dir)):
        print(out(name))


if __name__ == "__main__":
    main()
