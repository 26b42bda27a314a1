"""Bending modes of a free-free Euler-Bernoulli beam (thesis section 4.3).

The car body is a uniform beam of length ``l`` with free ends. Its bending
modes are

    phi_r(x) = cosh(b x) + cos(b x) - s_r (sinh(b x) + sin(b x)),
    b = beta_r / l,   s_r = (cosh beta_r - cos beta_r) / (sinh beta_r - sin beta_r),

where ``beta_r = lambda_r l`` is the r-th positive root of
``cos(beta) cosh(beta) = 1`` (4.31).

Normalisation. With this form, ``integral_0^l phi_r phi_p dx = l delta_rp``:
each mode has a mean square of one over the beam. That is the normalisation
under which the modal equation (4.35) has the *total* body mass as its modal
mass, which is how (4.35) and (4.40) divide the forcing by the mass. The
unit-integral statement (4.33) is inconsistent with that division (errata
page).

For high modes the textbook form loses every digit to the cancellation of
``cosh`` and ``s_r sinh``; the functions below evaluate the equivalent
exponentially balanced form instead, so they stay accurate for any mode number.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

__all__ = ["frequency_parameters", "mode_shape", "psi", "mode_frequencies"]


def _characteristic(beta: float) -> float:
    # cos(beta) cosh(beta) - 1 = 0 divided by cosh(beta): no overflow.
    return np.cos(beta) - 1.0 / np.cosh(beta)


def frequency_parameters(n_modes: int) -> np.ndarray:
    """First ``n_modes`` roots ``beta_r = lambda_r l`` of cos(beta) cosh(beta) = 1.

    The rigid-body root beta = 0 is excluded. Returns a float array of shape
    ``(n_modes,)``: 4.7300, 7.8532, 10.9956, ...

    >>> frequency_parameters(2).round(4)
    array([4.73  , 7.8532])
    """
    if not (isinstance(n_modes, (int, np.integer)) and n_modes >= 0):
        raise ValueError(f"n_modes must be a non-negative integer, got {n_modes!r}")
    roots = []
    for r in range(1, n_modes + 1):
        centre = (r + 0.5) * np.pi      # asymptote of the r-th root
        roots.append(brentq(_characteristic, centre - 0.4, centre + 0.4, xtol=1e-15))
    return np.asarray(roots, dtype=float)


def mode_frequencies(first_frequency: float, n_modes: int) -> np.ndarray:
    """Natural frequencies of the first ``n_modes`` bending modes (Hz).

    They scale with ``beta_r**2`` (4.32), so the first frequency fixes all.
    """
    beta = frequency_parameters(n_modes)
    if n_modes == 0:
        return beta
    return first_frequency * (beta / beta[0]) ** 2


def _shape_terms(beta: float, xi: np.ndarray, derivative: int) -> np.ndarray:
    """phi^(d)(x) * (l/beta)^d as a function of xi = x/l, stably."""
    z = beta * xi
    # s = (cosh B - cos B)/(sinh B - sin B); write 1 - s accurately.
    eB = np.exp(-beta)
    sinh_minus_sin = 0.5 * (1.0 - eB * eB) - np.sin(beta) * eB   # (sinh B - sin B) e^{-B}
    one_minus_s = (-eB * eB - (np.sin(beta) - np.cos(beta)) * eB) / sinh_minus_sin
    one_plus_s = 2.0 - one_minus_s
    # cosh z - s sinh z = (1-s) e^z / 2 + (1+s) e^-z / 2 ; sinh z - s cosh z similarly.
    # (1-s) e^z is bounded: (1-s) ~ e^{-B}, z <= B.
    ez_small = one_minus_s * np.exp(z) / 2.0
    emz = np.exp(-z) / 2.0
    s = 1.0 - one_minus_s
    hyp_even = ez_small + one_plus_s * emz          # cosh z - s sinh z
    hyp_odd = ez_small - one_plus_s * emz           # sinh z - s cosh z
    c, sn = np.cos(z), np.sin(z)
    if derivative == 0:
        return hyp_even + c - s * sn
    if derivative == 1:
        return hyp_odd - sn - s * c
    if derivative == 2:
        return hyp_even - c + s * sn
    if derivative == 3:
        return hyp_odd + sn + s * c
    raise ValueError(f"derivative must be 0, 1, 2 or 3, got {derivative!r}")


def mode_shape(r: int, x, length: float, derivative: int = 0) -> np.ndarray:
    """Mode shape ``phi_r`` of the free-free beam or one of its derivatives.

    Parameters
    ----------
    r : int
        Mode number, 1 for the first bending mode.
    x : float or array
        Position from the front end of the beam, 0 <= x <= length (m).
    length : float
        Beam length l (m).
    derivative : int
        0 for phi_r (dimensionless), 1 for dphi/dx (1/m), 2 for the
        curvature d2phi/dx2 (1/m^2), 3 for the third derivative.

    The shapes satisfy integral phi_r^2 dx = l (see the module docstring) and
    phi_r(0) = 2 at the front end for every r.
    """
    if not (isinstance(r, (int, np.integer)) and r >= 1):
        raise ValueError(f"mode number r must be an integer >= 1, got {r!r}")
    if length <= 0:
        raise ValueError(f"length must be positive, got {length!r}")
    x = np.asarray(x, dtype=float)
    if np.any(x < -1e-9 * length) or np.any(x > length * (1 + 1e-9)):
        raise ValueError(f"positions must lie on the beam [0, {length}] m")
    beta = frequency_parameters(r)[-1]
    return _shape_terms(beta, x / length, derivative) * (beta / length) ** derivative


def psi(r: int, centre, patch_length: float, length: float) -> np.ndarray:
    """Actuator/sensor coefficient Psi (4.36): slope difference across a patch.

    ``Psi_r = phi_r'(x_2) - phi_r'(x_1)`` with ``x_1, x_2 = centre -/+
    patch_length/2`` (1/m). A piezo element of that length placed at
    ``centre`` couples to mode r in proportion to Psi_r.
    """
    centre = np.asarray(centre, dtype=float)
    if patch_length <= 0:
        raise ValueError(f"patch_length must be positive, got {patch_length!r}")
    x1 = centre - patch_length / 2
    x2 = centre + patch_length / 2
    if np.any(x1 < 0) or np.any(x2 > length):
        raise ValueError("the patch must lie entirely on the beam")
    return mode_shape(r, x2, length, 1) - mode_shape(r, x1, length, 1)
