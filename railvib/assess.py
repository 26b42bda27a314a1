"""Ride-quality assessment: covariance, frequency-domain and time-domain RMS.

The three methods of thesis chapter 3, each applied to any linear model with
named track inputs ``w_front`` and ``w_rear`` (the rear input is the front one
delayed by ``p.delay``). Other inputs (actuator forces, voltages) are held at
zero, so pass a closed loop to assess a controlled vehicle.

Exact covariance with a delayed input
-------------------------------------
With ``x' = A x + B_f w(t) + B_r w(t - tau)`` and ``E[w(t) w(s)] = q
delta(t - s)``, the stationary covariance is

    P = q (P_ff + P_rr + e^{A tau} X + X^T e^{A^T tau}),

where ``A P_ff + P_ff A^T + B_f B_f^T = 0``, likewise ``P_rr``, and the cross
term solves ``A X + X A^T + B_f B_r^T = 0``: the front input at time t - s - tau
meets the rear input at time t - s, so the cross integral is
``int_0^inf e^{A(s+tau)} B_f B_r^T e^{A^T s} ds = e^{A tau} X``. Because
``e^{A tau}`` commutes with ``A``, this equals one Lyapunov equation whose
source is ``B_f B_f^T + B_r B_r^T + e^{A tau} B_f B_r^T + B_r B_f^T e^{A^T tau}``,
which is the thesis's (3.22) read with L as the front wheelset. Both routes are
implemented (``method="exact"`` and ``method="thesis"``) and agree to rounding.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from scipy.signal import lfilter

from .params import VehicleParams, GRAVITY
from .signals import indices
from .track import white_noise_intensity, velocity_psd, random_track, pulse_input

__all__ = ["UnstableSystemError", "balance", "modal_recursion", "state_covariance", "rms", "rms_frequency",
           "rms_time", "psd", "track_response", "frequency_response",
           "simulate", "pulse_response", "to_display", "TRACK_INPUTS"]

TRACK_INPUTS = ("w_front", "w_rear")
COVARIANCE_METHODS = ("exact", "thesis", "independent", "swapped")


class UnstableSystemError(ValueError):
    """Raised when a stationary RMS is asked of a system that is not stable."""


def _check_stable(A):
    if A.size == 0:
        return
    # Judge on the balanced matrix, against rounding at its scale: a stiff
    # loop (poles from -0.1 to -1e9 rad/s) is stable, an integrator is not.
    scale = _balancing_scale(A)
    Ab = A * scale[None, :] / scale[:, None]
    eig = np.linalg.eigvals(Ab)
    worst = eig.real.max()
    if not worst < -1e-13 * max(1.0, np.linalg.norm(Ab, 2)):
        raise UnstableSystemError(
            f"system is not asymptotically stable (largest real part of an "
            f"eigenvalue is {worst:.3g} 1/s): no stationary RMS exists")


def _parts(sys, outputs):
    if getattr(sys, "dt", 0) not in (0, None):
        raise ValueError("a continuous-time system is required (sys.dt must be 0)")
    outputs = list(sys.output_labels) if outputs is None else list(outputs)
    out = indices(sys.output_labels, outputs, "outputs")
    w = indices(sys.input_labels, TRACK_INPUTS, "track inputs")
    A = np.asarray(sys.A, float)
    Bw = np.asarray(sys.B, float)[:, w]
    C = np.asarray(sys.C, float)[out]
    Dw = np.asarray(sys.D, float)[np.ix_(out, w)]
    return outputs, A, Bw, C, Dw


def _balancing_scale(A: np.ndarray) -> np.ndarray:
    """Diagonal ``T`` (as a vector) with ``T^-1 A T`` balanced, no permutation."""
    if A.size == 0:
        return np.ones(0)
    _, (scale, _) = sla.matrix_balance(A, permute=False, separate=True)
    return np.asarray(scale, float)


def balance(sys):
    """``sys`` after the diagonal similarity ``x = T z`` that balances A.

    Input-output behaviour and signal names are unchanged; the states are
    rescaled, so read them only through the outputs. Stiff loops (a hydraulic
    actuator's poles near -3e6 rad/s beside body modes near -1 rad/s) need it
    before any Lyapunov solve or eigen-decomposition; :func:`rms`,
    :func:`frequency_response` and :func:`simulate` apply it themselves.
    """
    import control

    A = np.asarray(sys.A, float)
    d = _balancing_scale(A)
    if A.size == 0:
        return sys
    return control.ss(A * d[None, :] / d[:, None], np.asarray(sys.B) / d[:, None],
                      np.asarray(sys.C) * d[None, :], sys.D, inputs=sys.input_labels,
                      outputs=sys.output_labels, states=sys.state_labels, name=sys.name)


def state_covariance(sys, p: VehicleParams, method: str = "exact") -> np.ndarray:
    """Stationary state covariance under the thesis track (m, m/s, ... squared).

    ``method``:
      * ``"exact"``: self terms plus the cross term ``e^{A tau} X`` (module doc);
      * ``"thesis"``: the single Lyapunov equation of (3.22)-(3.23), L = front;
      * ``"independent"``: ignores the front/rear correlation (a common shortcut);
      * ``"swapped"``: (3.22) with the delay put on the wrong input, shown only to
        measure how much the reading of (3.22) matters.
    """
    if method not in COVARIANCE_METHODS:
        raise ValueError(f"method must be one of {COVARIANCE_METHODS}, got {method!r}")
    _, A, Bw, _, _ = _parts(sys, outputs=[])
    _check_stable(A)
    q = white_noise_intensity(p)
    # Work in balanced coordinates x = T x_b (see balance): on stiff loops the
    # Lyapunov solution otherwise loses every digit.
    scale = _balancing_scale(A)
    A = A * scale[None, :] / scale[:, None]
    Bw = Bw / scale[:, None]
    Bf, Br = Bw[:, [0]], Bw[:, [1]]
    E = sla.expm(A * p.delay)
    lyap = sla.solve_continuous_lyapunov
    if method == "exact":
        Pff = lyap(A, -Bf @ Bf.T)
        Prr = lyap(A, -Br @ Br.T)
        X = lyap(A, -Bf @ Br.T)
        cross = E @ X
        P = Pff + Prr + cross + cross.T
        source = Bf @ Bf.T + Br @ Br.T + E @ Bf @ Br.T + Br @ Bf.T @ E.T
    else:
        source = Bf @ Bf.T + Br @ Br.T
        if method == "thesis":
            source = source + E @ Bf @ Br.T + Br @ Bf.T @ E.T
        elif method == "swapped":
            source = source + E @ Br @ Bf.T + Bf @ Br.T @ E.T
        P = lyap(A, -source)
    residual = np.linalg.norm(A @ P + P @ A.T + source)
    size = np.linalg.norm(A) * np.linalg.norm(P) + np.linalg.norm(source)
    if not residual <= 1e-8 * size:
        raise ValueError(f"the Lyapunov solution is not accurate (relative residual "
                         f"{residual / size:.1e}): the system is too badly conditioned")
    P = P * scale[:, None] * scale[None, :]
    P = 0.5 * (P + P.T)
    return q * P


def rms(sys, p: VehicleParams, outputs=None, method: str = "exact") -> dict:
    """RMS of the outputs under the random track, by covariance analysis.

    Returns ``{output_name: rms}`` in the outputs' SI units (m/s^2, m, N, V).
    Raises :class:`UnstableSystemError` for an unstable system and
    ``ValueError`` when an output has direct feedthrough from the track
    (its variance under white noise is infinite).

    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> p = thesis_defaults()
    >>> r = rms(vehicle(p, flexible=False), p)
    >>> round(100 * r["acc_C"] / 9.81, 2)     # %g
    1.65
    """
    outputs, A, Bw, C, Dw = _parts(sys, outputs)
    bad = [o for o, row in zip(outputs, Dw) if np.any(row != 0)]
    if bad:
        raise ValueError(f"outputs {bad} have direct feedthrough from the track "
                         "input: the system is not strictly proper and their RMS "
                         "under white noise is infinite")
    P = state_covariance(sys, p, method)
    var = np.einsum("ij,jk,ik->i", C, P, C)
    return {o: float(np.sqrt(abs(v))) for o, v in zip(outputs, var)}


def frequency_response(sys, f, inputs, outputs=None) -> np.ndarray:
    """Complex frequency response H(j 2 pi f), shape (n_outputs, n_inputs, n_f).

    Evaluated through the eigen-decomposition of A (fast on dense grids), with
    a direct solve per frequency when A is badly conditioned for it.
    """
    outputs = list(sys.output_labels) if outputs is None else list(outputs)
    out = indices(sys.output_labels, outputs, "outputs")
    inp = indices(sys.input_labels, inputs, "inputs")
    A = np.asarray(sys.A, float)
    B = np.asarray(sys.B, float)[:, inp]
    C = np.asarray(sys.C, float)[out]
    D = np.asarray(sys.D, float)[np.ix_(out, inp)]
    s = 2j * np.pi * np.asarray(f, dtype=float)
    if A.size == 0:
        return np.repeat(D[:, :, None], s.size, axis=2).astype(complex)
    # Balancing keeps stiff loops' eigenvectors well conditioned.
    scale = _balancing_scale(A)
    A = A * scale[None, :] / scale[:, None]
    B = B / scale[:, None]
    C = C * scale[None, :]
    lam, V = np.linalg.eig(A)
    if np.linalg.cond(V) < 1e8:
        CV = C @ V
        VB = np.linalg.solve(V, B)
        H = np.einsum("ok,kf,ki->oif", CV, 1.0 / (s[None, :] - lam[:, None]), VB)
    else:
        n = A.shape[0]
        H = np.stack([C @ np.linalg.solve(sk * np.eye(n) - A, B) for sk in s], axis=2)
    return H + D[:, :, None]


def track_response(sys, p: VehicleParams, f, outputs=None) -> np.ndarray:
    """H(j w) = H_f(j w) + H_r(j w) e^{-j w tau} (3.11), shape (n_outputs, n_f)."""
    H = frequency_response(sys, f, TRACK_INPUTS, outputs)
    phase = np.exp(-2j * np.pi * np.asarray(f, float) * p.delay)
    return H[:, 0, :] + H[:, 1, :] * phase[None, :]


def psd(sys, p: VehicleParams, f, outputs=None) -> dict:
    """One-sided PSD of each output under the thesis track, (unit)^2/Hz.

    ``S_y(f) = |H(j 2 pi f)|^2 S_w(f)`` (3.10) with the flat velocity spectrum
    (3.9) and the delay of (3.11).
    """
    outputs = list(sys.output_labels) if outputs is None else list(outputs)
    H = track_response(sys, p, f, outputs)
    level = velocity_psd(np.asarray(f, float), p)
    return {o: np.abs(H[k]) ** 2 * level for k, o in enumerate(outputs)}


def rms_frequency(sys, p: VehicleParams, outputs=None, f_max: float = 200.0,
                  n_points: int = 400_001) -> dict:
    """RMS by integrating the PSD from 0 to ``f_max`` Hz (3.12), trapezoidal rule.

    An independent check of :func:`rms`: it never solves a Lyapunov equation.
    """
    outputs, A, Bw, C, Dw = _parts(sys, outputs)
    _check_stable(A)
    f = np.linspace(0.0, f_max, n_points)
    spectra = psd(sys, p, f, outputs)
    return {o: float(np.sqrt(np.trapezoid(spectra[o], f))) for o in outputs}


def modal_recursion(lam: np.ndarray, G: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Run ``z_k[j+1] = lam_k z_k[j] + G[k, j]`` for every mode k at once.

    ``lam`` (n,) are the eigenvalues of a discrete state matrix, ``G`` (n, N)
    the modal forcing, ``z`` (n,) the modal state at the first sample; it is
    updated in place to the state after the last one, so that long records
    can be run in chunks. Returns the modal states at the N samples, (n, N).
    """
    Z = np.empty(G.shape, complex)
    for k in range(G.shape[0]):
        # lfilter's r[j] = a r[j-1] + g[j], started from a z[0], gives r[j] = z[j+1].
        a = lam[k]
        r, _ = lfilter([1.0], [1.0, -a], G[k], zi=np.array([a * z[k]]))
        Z[k, 0] = z[k]
        Z[k, 1:] = r[:-1]
        z[k] = r[-1]
    return Z


class _ModalStepper:
    """Exact ZOH discretisation of ``sys`` run as one first-order recursion per
    eigenvalue of the discrete state matrix; keeps its state between calls so
    that long records can be processed in chunks."""

    def __init__(self, sys, dt: float):
        sys = balance(sys)
        A, B = np.asarray(sys.A, float), np.asarray(sys.B, float)
        self.C, self.D = np.asarray(sys.C, float), np.asarray(sys.D, float)
        n, m = B.shape
        M = np.zeros((n + m, n + m))
        M[:n, :n], M[:n, n:] = A * dt, B * dt
        E = sla.expm(M)
        self.Ad, self.Bd = E[:n, :n], E[:n, n:]
        self.lam, self.V = np.linalg.eig(self.Ad)
        self.ok = bool(n) and np.linalg.cond(self.V) < 1e8
        if self.ok:
            self.VinvBd = np.linalg.solve(self.V, self.Bd)
            self.CV = self.C @ self.V
            self.z = np.zeros(n, complex)      # modal state at the next sample

    def step(self, U: np.ndarray) -> np.ndarray:
        """Outputs for the input samples ``U`` (N, m); returns (N, p)."""
        Z = modal_recursion(self.lam, self.VinvBd @ U.T, self.z)
        return np.real(self.CV @ Z).T + U @ self.D.T


def simulate(sys, t, inputs: dict, method: str = "modal") -> dict:
    """Response of ``sys`` from rest to sampled inputs held over each step (ZOH).

    Parameters
    ----------
    t : array of shape (N,)
        Uniformly spaced sample times (s).
    inputs : dict
        ``{input_name: array of shape (N,)}``; inputs not given are zero.
    method : "modal" or "loop"
        ``"modal"`` diagonalises the exact discretisation and runs one
        first-order recursion per eigenvalue (fast); ``"loop"`` steps the state
        equation directly (slow, used as a cross-check).

    Returns ``{output_name: array of shape (N,)}``.
    """
    if method not in ("modal", "loop"):
        raise ValueError(f"method must be 'modal' or 'loop', got {method!r}")
    t = np.asarray(t, float)
    dt = t[1] - t[0]
    if not np.allclose(np.diff(t), dt, rtol=1e-6, atol=1e-12):
        raise ValueError("t must be uniformly spaced")
    U = _input_matrix(sys, t.size, inputs)
    stepper = _ModalStepper(sys, dt)
    if method == "modal" and stepper.ok:
        Y = stepper.step(U)
    else:
        n = stepper.Ad.shape[0]
        X = np.zeros((t.size, n))
        x = np.zeros(n)
        G = U @ stepper.Bd.T
        for k in range(t.size - 1):
            x = stepper.Ad @ x + G[k]
            X[k + 1] = x
        Y = X @ stepper.C.T + U @ stepper.D.T
    return {name: Y[:, k] for k, name in enumerate(sys.output_labels)}


def _input_matrix(sys, n_samples, inputs):
    unknown = set(inputs) - set(sys.input_labels)
    if unknown:
        raise KeyError(f"unknown inputs {sorted(unknown)}; available {sys.input_labels}")
    U = np.zeros((n_samples, len(sys.input_labels)))
    for name, values in inputs.items():
        values = np.asarray(values, float)
        if values.shape != (n_samples,):
            raise ValueError(f"input {name!r} has shape {values.shape}, "
                             f"expected ({n_samples},)")
        U[:, list(sys.input_labels).index(name)] = values
    return U


def rms_time(sys, p: VehicleParams, outputs=None, duration: float = 1000.0,
             dt: float = 1e-3, seed: int = 0, settle: float = 20.0,
             chunk: int = 500_000) -> dict:
    """RMS from a simulation on a seeded random track, (3.25).

    The first ``settle`` s are discarded so that the start from rest does not
    bias the estimate. The record is processed in chunks of ``chunk`` samples,
    so long runs need little memory. The statistical error falls as
    ``1/sqrt(duration)``: about 2 % on the suspension deflections at 1000 s,
    0.6 % at 10 000 s.
    """
    outputs, A, *_ = _parts(sys, outputs)
    _check_stable(A)
    out = indices(sys.output_labels, outputs, "outputs")
    t, wf, wr, _ = random_track(p, duration + settle, dt, seed)
    stepper = _ModalStepper(sys, dt)
    if not stepper.ok:
        raise ValueError("time-domain RMS needs a diagonalisable discrete model")
    first = int(round(settle / dt))
    sums = np.zeros(len(out))
    for start in range(0, t.size, chunk):
        stop = min(start + chunk, t.size)
        y = stepper.step(_input_matrix(sys, stop - start, {
            "w_front": wf[start:stop], "w_rear": wr[start:stop]}))[:, out]
        keep = slice(max(first - start, 0), None)
        sums += np.sum(y[keep] ** 2, axis=0)
    count = t.size - first
    return {o: float(np.sqrt(s / count)) for o, s in zip(outputs, sums)}


def pulse_response(sys, p: VehicleParams, duration: float = 5.0, dt: float = 1e-3,
                   width: float = 0.3) -> dict:
    """Response to the 0.3 s unit velocity pulse of Fig 4.3 at both wheelsets.

    Returns ``{"t": t, "w_front": ..., "w_rear": ..., <outputs>: ...}``.
    """
    t = np.arange(int(round(duration / dt)) + 1) * dt
    wf, wr = pulse_input(p, t, width)
    out = simulate(sys, t, {"w_front": wf, "w_rear": wr})
    return {"t": t, "w_front": wf, "w_rear": wr, **out}


def to_display(values: dict) -> dict:
    """Convert SI RMS values for display: accelerations to %g, deflections to
    mm, forces to kN; other outputs are returned unchanged."""
    shown = {}
    for name, v in values.items():
        if name.startswith("acc"):
            shown[name] = 100 * v / GRAVITY
        elif name.startswith("defl"):
            shown[name] = 1000 * v
        elif name.startswith(("u_", "force")):
            shown[name] = v / 1000
        else:
            shown[name] = v
    return shown
