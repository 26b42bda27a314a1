"""Figures shared by several chapters (matplotlib).

Each function draws on an Axes (a new one when ``ax`` is None) and returns
it; labels carry units. Values are converted for display here only.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from . import beam
from .params import GRAVITY, VehicleParams

__all__ = ["psd_comparison", "time_responses", "mode_shapes", "body_outline"]



def psd_comparison(f, curves: dict, *, ax=None, title: str = "",
                   ylabel: str = "PSD ((m/s$^2$)$^2$/Hz)", xlim=(0.1, 30.0)):
    """Semilog-y PSDs on one axes: ``curves`` maps a legend label to an array."""
    ax = ax or plt.subplots(figsize=(7, 3.6))[1]
    for label, values in curves.items():
        ax.semilogy(f, values, label=label, lw=1.2)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(ylabel)
    ax.set_xlim(*xlim)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return ax


def time_responses(t, series: dict, *, ax=None, title: str = "", ylabel: str = "",
                   scale: float = 1.0):
    """Time histories on one axes; ``series`` maps a legend label to an array,
    multiplied by ``scale`` for display (e.g. 1000 for mm)."""
    ax = ax or plt.subplots(figsize=(7, 3.2))[1]
    for label, values in series.items():
        ax.plot(t, np.asarray(values) * scale, label=label, lw=1.1)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


def body_outline(p: VehicleParams, ax, y: float = 0.0):
    """Mark the bogie and centre positions on an axes whose x is along the body (m)."""
    for x, name in ((p.front_position, "$x_L$"), (p.centre_position, "$x_C$"),
                    (p.rear_position, "$x_R$")):
        ax.axvline(x, color="0.6", lw=0.8, ls="--")
        ax.annotate(name, (x, y), xytext=(3, 3), textcoords="offset points", color="0.3")
    return ax


def mode_shapes(p: VehicleParams, n_modes: int = 2, *, ax=None):
    """The first ``n_modes`` free-free bending modes along the body (Fig 4.2)."""
    ax = ax or plt.subplots(figsize=(7, 3.2))[1]
    x = np.linspace(0.0, p.body_length, 541)
    for r in range(1, n_modes + 1):
        ax.plot(x, beam.mode_shape(r, x, p.body_length), label=f"mode {r}")
    ax.axhline(0.0, color="k", lw=0.6)
    body_outline(p, ax, y=-2.0)
    ax.set_xlabel("position along the body from the front end, x (m)")
    ax.set_ylabel(r"mode shape $\phi_r(x)$ (-)")
    ax.set_xlim(0, p.body_length)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


def percent_g(values):
    """Accelerations (m/s^2) in %g."""
    return 100 * np.asarray(values) / GRAVITY
