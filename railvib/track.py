"""Vertical track irregularity input (thesis section 3.1).

Spectra here are **one-sided** (defined for f >= 0, integrating to the
variance), which is how (3.1)-(3.9) are meant: the velocity spectrum (3.9)
is flat at ``(2 pi)^2 Omega v`` (m/s)^2/Hz.

A flat one-sided spectrum S is white noise whose autocorrelation is
``q delta(tau)`` with ``q = S / 2``. That ``q`` is what the Lyapunov equation
needs, so :func:`white_noise_intensity` returns ``2 pi^2 Omega v``. The thesis
writes ``(2 pi)^2 Omega v`` in (3.16) and (6.39); its RMS tables are
reproduced only with the half (errata page).
"""

from __future__ import annotations

import numpy as np

from .params import VehicleParams

__all__ = ["spatial_psd", "displacement_psd", "velocity_psd",
           "white_noise_intensity", "delay", "random_track", "pulse_input"]


def spatial_psd(spatial_frequency, roughness: float, full: bool = False):
    """Spatial track displacement spectrum, m^2/(cycle/m).

    ``full=False`` gives the inverse-square form (3.2), ``Omega / f_s^2``;
    ``full=True`` the fourth-order form (3.1),
    ``Omega / (f_s^2 + 5.86 f_s^3 + 17.29 f_s^4)``. ``spatial_frequency`` in
    cycle/m (> 0).
    """
    fs = np.asarray(spatial_frequency, dtype=float)
    if np.any(fs <= 0):
        raise ValueError("spatial frequencies must be positive")
    if full:
        return roughness / (fs ** 2 + 5.86 * fs ** 3 + 17.29 * fs ** 4)
    return roughness / fs ** 2


def displacement_psd(frequency, p: VehicleParams, full: bool = False):
    """Temporal track displacement spectrum seen at speed ``p.speed``, m^2/Hz.

    ``S_T(f) = S_S(f / v) / v``, (3.3)-(3.5); for the inverse-square form this
    is ``Omega v / f^2``.
    """
    f = np.asarray(frequency, dtype=float)
    return spatial_psd(f / p.speed, p.track_roughness, full) / p.speed


def velocity_psd(frequency, p: VehicleParams, full: bool = False):
    """One-sided track velocity spectrum, (m/s)^2/Hz: (2 pi f)^2 S_T(f).

    With ``full=False`` it is flat, ``(2 pi)^2 Omega v`` (3.9).
    """
    f = np.asarray(frequency, dtype=float)
    if not full:
        return np.full(f.shape, (2 * np.pi) ** 2 * p.track_roughness * p.speed)
    return (2 * np.pi * f) ** 2 * displacement_psd(f, p, full=True)


def white_noise_intensity(p: VehicleParams) -> float:
    """Intensity q of the white track velocity, E[w(t) w(t+tau)] = q delta(tau).

    Half the one-sided level of (3.9): ``q = 2 pi^2 Omega v`` in m^2/s.
    """
    return 2 * np.pi ** 2 * p.track_roughness * p.speed


def delay(p: VehicleParams) -> float:
    """Front-to-rear wheelset delay L_bc / v (s)."""
    return p.delay


def random_track(p: VehicleParams, duration: float, dt: float, seed: int = 0):
    """A sampled random track for time-domain simulation.

    The front velocity is piecewise-constant white noise with variance
    ``q / dt`` per sample (so its spectrum is flat at the thesis level up to
    well beyond the vehicle's modes when ``dt`` is small); the rear velocity is
    the same sequence delayed by ``round(delay / dt)`` samples.

    Returns ``t`` (s), ``w_front``, ``w_rear`` (m/s), each of shape
    ``(round(duration / dt),)``, and the delay actually used (s).
    """
    if duration <= 0 or dt <= 0:
        raise ValueError("duration and dt must be positive")
    n = int(round(duration / dt))
    shift = int(round(p.delay / dt))
    rng = np.random.default_rng(seed)
    w = rng.standard_normal(n + shift) * np.sqrt(white_noise_intensity(p) / dt)
    t = np.arange(n) * dt
    return t, w[shift:], w[:n], shift * dt


def pulse_input(p: VehicleParams, t, width: float = 0.3, height: float = 1.0):
    """The deterministic test input of Fig 4.3: a velocity pulse at each wheelset.

    A pulse of ``height`` m/s lasting ``width`` s reaches the front wheelset at
    t = 0 and the rear one ``p.delay`` s later. Returns ``(w_front, w_rear)``.
    """
    t = np.asarray(t, dtype=float)
    front = np.where((t >= 0) & (t < width), height, 0.0)
    rear = np.where((t >= p.delay) & (t < p.delay + width), height, 0.0)
    return front, rear
