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


def bode(systems: dict, f, *, axes=None, title: str = "", inp=0, out=0):
    """Magnitude (dB) and phase (deg) of SISO channels against frequency (Hz).

    ``systems`` maps a legend label to a ``control`` LTI system; the channel
    ``(out, inp)`` of each is drawn. Returns the two axes.
    """
    import control

    if axes is None:
        _, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    w = 2 * np.pi * np.asarray(f, float)
    for label, sys in systems.items():
        resp = control.frequency_response(sys, w)
        h = np.asarray(resp.complex).reshape(sys.noutputs, sys.ninputs, -1)[out, inp]
        axes[0].semilogx(f, 20 * np.log10(np.abs(h)), label=label)
        axes[1].semilogx(f, np.degrees(np.unwrap(np.angle(h))), label=label)
    axes[0].set_ylabel("magnitude (dB)")
    axes[1].set_ylabel("phase (deg)")
    axes[1].set_xlabel("frequency (Hz)")
    axes[0].set_title(title)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend()
    return axes


def configuration(p: VehicleParams, actuators, sensors, *, ax=None, title: str = ""):
    """Draw piezo actuators (squares) and sensors (triangles) on the body."""
    ax = ax or plt.subplots(figsize=(7, 1.4))[1]
    ax.plot([0, p.body_length], [0, 0], color="0.3", lw=6, solid_capstyle="butt")
    ax.plot(list(actuators), [0.25] * len(actuators), "s", color="tab:red", ms=7, label="actuator")
    ax.plot(list(sensors), [-0.25] * len(sensors), "^", color="tab:blue", ms=7, label="sensor")
    for x in (p.front_position, p.rear_position):
        ax.plot([x], [-0.55], "o", color="k", ms=9)
    ax.set_xlim(-0.5, p.body_length + 0.5)
    ax.set_ylim(-0.9, 0.7)
    ax.set_yticks([])
    ax.set_xlabel("x (m)")
    ax.set_title(title, fontsize=9)
    return ax
