# SPDX-License-Identifier: Apache-2.0
"""Figures with matplotlib (Agg backend unless one is already chosen): phase functions in log and
polar form, fit-vs-data, LUT images.  Every function takes an optional ``ax`` and returns the
Axes it drew into; :func:`save` writes a figure to PNG."""

import matplotlib

if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
    try:
        matplotlib.use("Agg")
    except Exception:  # a backend is already in use: leave it
        pass
import matplotlib.pyplot as plt
import numpy as np

from ._polyvol import Medium

_CHANNEL_COLOURS = ("tab:red", "tab:green", "tab:blue")


def _curves(items, mu):
    """(label, p(μ)) pairs from a dict/list of Media (green channel unless the channels differ),
    callables p(mu) or (mu, p) pairs."""
    if isinstance(items, dict):
        items = list(items.items())
    out = []
    for item in items:
        label, obj = item if isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], str) else (None, item)
        if isinstance(obj, Medium):
            p = obj.phase(mu)
            label = label or obj.name or "medium"
            if np.allclose(p[:, 0], p[:, 2], rtol=1e-9):
                out.append((label, mu, p[:, 1]))
            else:
                for c, name in enumerate("rgb"):
                    out.append((f"{label} ({name})", mu, p[:, c]))
        elif callable(obj):
            out.append((label or getattr(obj, "__name__", "p"), mu, np.asarray(obj(mu), dtype=float)))
        else:
            m, p = obj
            out.append((label or "data", np.asarray(m, dtype=float), np.asarray(p, dtype=float)))
    return out


def phase_log(items, ax=None, n=721, degrees=True):
    """p(θ) [1/sr] on a log axis against the scattering angle θ (0 = forward)."""
    ax = ax or plt.figure(figsize=(6.4, 4.0)).gca()
    theta = np.linspace(0.0, np.pi, n)
    for label, mu, p in _curves(items, np.cos(theta)):
        th = np.arccos(np.clip(mu, -1, 1))
        ax.semilogy(np.degrees(th) if degrees else th, p, label=label)
    ax.set_xlabel("scattering angle θ [deg]" if degrees else "θ [rad]")
    ax.set_ylabel("p(θ) [1/sr]")
    ax.set_xlim(0, 180 if degrees else np.pi)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def phase_polar(items, ax=None, n=721, decades=4):
    """Polar plot of log10 p(θ), clipped to ``decades`` decades below the largest value (forward
    scattering points right; the lower half mirrors the upper)."""
    if ax is None:
        ax = plt.figure(figsize=(5.5, 5.5)).add_subplot(projection="polar")
    theta = np.linspace(0.0, np.pi, n)
    curves = _curves(items, np.cos(theta))
    top = max(np.log10(np.max(p)) for _, _, p in curves)
    for label, mu, p in curves:
        th = np.arccos(np.clip(mu, -1, 1))
        r = np.clip(np.log10(np.maximum(p, 1e-300)) - (top - decades), 0.0, None)
        (line,) = ax.plot(th, r, label=label)
        ax.plot(-th, r, color=line.get_color())
    ax.set_rlabel_position(90)
    ticks = np.arange(0, decades + 1)
    ax.set_rticks(ticks)
    ax.set_yticklabels([f"1e{int(round(top - decades + t))}" for t in ticks], fontsize="x-small")
    ax.legend(fontsize="small", loc="lower left", bbox_to_anchor=(-0.1, -0.15))
    return ax


def fit_vs_data(mu, value, result, ax=None, label="data"):
    """A fitted phase function (FitResult) against its data curve, both normalised, on a log
    axis against θ, with the fit's rms log error in the legend."""
    ax = ax or plt.figure(figsize=(6.4, 4.0)).gca()
    mu = np.asarray(mu, dtype=float)
    value = np.asarray(value, dtype=float)
    norm = 2 * np.pi * np.trapz(value, mu)
    th = np.degrees(np.arccos(np.clip(mu, -1, 1)))
    ax.semilogy(th, value / norm, color="0.3", lw=1.0, label=label)
    kinds = ", ".join(f"{l.type.split('_')[0]} g={l.g:.3f} w={l.weight:.2f}" for l in result.lobes)
    ax.semilogy(th, result.evaluate(mu), color="tab:orange", lw=1.6,
                label=f"fit ({kinds}); rms log err {result.rms_log_error:.3f}")
    ax.set_xlabel("scattering angle θ [deg]")
    ax.set_ylabel("p(θ) [1/sr]")
    ax.set_xlim(0, 180)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="x-small")
    return ax


def lut_image(table, layer=0, channel=0, ax=None, log=True):
    """A table layer as an image over its (x, z) ∈ [0, 1]² parameters (log10 |R| by default)."""
    ax = ax or plt.figure(figsize=(7.0, 3.2)).gca()
    d = np.asarray(table.data[layer, :, :, channel], dtype=float)
    img = np.log10(np.maximum(np.abs(d), 1e-30)) if log else d
    im = ax.imshow(img, origin="lower", aspect="auto", extent=(0, 1, 0, 1), cmap="magma")
    ax.set_xlabel("x (ξ, phase-peak warped)")
    ax.set_ylabel("z (optical scale)")
    ax.set_title(f"MediumLut {table.nx}×{table.nz}, layer {layer}, term {channel}", fontsize="small")
    ax.figure.colorbar(im, ax=ax, label="log10 R" if log else "R")
    return ax


def save(ax_or_fig, path, dpi=120):
    """Writes the figure of an Axes (or a Figure) to ``path`` and closes it."""
    fig = getattr(ax_or_fig, "figure", ax_or_fig)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


__all__ = ["phase_log", "phase_polar", "fit_vs_data", "lut_image", "save"]
