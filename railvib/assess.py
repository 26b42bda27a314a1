r"""Ride-quality assessment: covariance, frequency-domain and time-domain RMS.

The three methods of thesis chapter 3, each applied to any linear model with
named track inputs ``w_front`` and ``w_rear`` (the rear input is the front one
delayed by ``p.delay``). Other inputs (actuator forces, voltages) are held at
zero, so pass a closed loop to assess a controlled vehicle.

Notes
-----
**Exact covariance with a delayed input.** With

.. math::

    \dot x = A x + B_f w(t) + B_r w(t - \tau), \qquad
    E[w(t)\, w(s)] = q\, \delta(t - s),

the stationary covariance is

.. math::

    P = q \left(P_{ff} + P_{rr} + e^{A\tau} X + X^T e^{A^T\tau}\right),

where :math:`A P_{ff} + P_{ff} A^T + B_f B_f^T = 0`, likewise
:math:`P_{rr}`, and the cross term solves
:math:`A X + X A^T + B_f B_r^T = 0`: the front input at time
:math:`t - s - \tau` meets the rear input at time :math:`t - s`, so the cross
integral is

.. math::

    \int_0^\infty e^{A(s+\tau)} B_f B_r^T e^{A^T s}\, ds = e^{A\tau} X .

Because :math:`e^{A\tau}` commutes with :math:`A`, this equals one Lyapunov
equation whose source is

.. math::

    B_f B_f^T + B_r B_r^T + e^{A\tau} B_f B_r^T + B_r B_f^T e^{A^T\tau},

which is the thesis's (3.22) read with L as the front wheelset. Both routes are
implemented (``method="exact"`` and ``method="thesis"``) and agree to rounding.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from scipy.signal import lfilter

from .params import VehicleParams, GRAVITY
from .signals import display_factor, indices
from .track import white_noise_intensity, velocity_psd, random_track, pulse_input

__all__ = ["UnstableSystemError", "balance", "modal_recursion", "state_covariance", "rms", "rms_frequency",
           "rms_time", "psd", "track_response", "frequency_response",
           "simulate", "pulse_response", "to_display", "TRACK_INPUTS"]

#: Names of the front and rear track-velocity inputs (m/s) every assessed
#: model must have.
TRACK_INPUTS = ("w_front", "w_rear")
COVARIANCE_METHODS = ("exact", "thesis", "independent", "swapped")


class UnstableSystemError(ValueError):
    """Raised when a stationary RMS is asked of a system that is not stable.

    A subclass of :class:`ValueError`. Stability is judged on the balanced
    state matrix: the largest real part of its eigenvalues must be negative
    beyond rounding at the matrix's scale, so an integrator (a zero
    eigenvalue) is rejected while a stiff but stable loop is accepted.

    See Also
    --------
    rms, rms_frequency, rms_time, state_covariance

    Examples
    --------
    >>> import control
    >>> from railvib.params import thesis_defaults
    >>> drift = control.ss([[0.0]], [[1.0, 1.0]], [[1.0]], [[0.0, 0.0]],
    ...                    inputs=["w_front", "w_rear"], outputs=["z"])
    >>> rms(drift, thesis_defaults())
    Traceback (most recent call last):
    ...
    railvib.assess.UnstableSystemError: system is not asymptotically stable (largest real part of an eigenvalue is 0 1/s): no stationary RMS exists
    """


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
    r"""Rescale the states of a system so that its state matrix is balanced.

    Applies the diagonal similarity :math:`x = T z` that balances A (no
    permutation). Input-output behaviour and signal names are unchanged; the
    states are rescaled, so read them only through the outputs. Stiff loops (a
    hydraulic actuator's poles near -3e6 rad/s beside body modes near -1
    rad/s) need it before any Lyapunov solve or eigen-decomposition;
    :func:`rms`, :func:`frequency_response` and :func:`simulate` apply it
    themselves.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system.

    Returns
    -------
    control.StateSpace
        :math:`(T^{-1} A T,\ T^{-1} B,\ C T,\ D)` with the labels and name of
        `sys`; `sys` itself when it has no states.

    See Also
    --------
    state_covariance, frequency_response, simulate

    Notes
    -----
    T is the diagonal scaling of ``scipy.linalg.matrix_balance``, which makes
    the row and column norms of :math:`T^{-1} A T` comparable.

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> sys = vehicle(thesis_defaults())
    >>> b = balance(sys)
    >>> b.output_labels == sys.output_labels, b.nstates
    (True, 14)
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
    r"""Stationary state covariance of a model driven by the random track.

    Solves Lyapunov equations for the covariance of the states when the front
    and rear track velocities are the same white noise, the rear one delayed
    by ``p.delay``. The work is done in balanced coordinates and transformed
    back.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time, asymptotically stable system with inputs
        ``w_front`` and ``w_rear`` (m/s); other inputs are held at zero.
    p : VehicleParams
        Track roughness, speed and bogie spacing.
    method : str, optional
        How the front/rear correlation is treated:

        * ``"exact"`` (default): self terms plus the cross term
          :math:`e^{A\tau} X` (module notes);
        * ``"thesis"``: the single Lyapunov equation of (3.22)-(3.23), with L
          read as the front wheelset;
        * ``"independent"``: ignores the correlation (a common shortcut);
        * ``"swapped"``: (3.22) with the delay put on the wrong input, shown
          only to measure how much the reading of (3.22) matters.

    Returns
    -------
    numpy.ndarray
        Symmetric covariance :math:`E[x x^T]`, shape ``(n_states, n_states)``,
        in the product of the state units (m^2, m^2/s, ...).

    Raises
    ------
    ValueError
        If `method` is unknown, `sys` is discrete-time, or the Lyapunov
        solution fails its residual check (system too badly conditioned).
    UnstableSystemError
        If `sys` is not asymptotically stable.
    KeyError
        If `sys` lacks a track input.

    See Also
    --------
    rms, railvib.track.white_noise_intensity

    Notes
    -----
    For ``"thesis"`` the covariance is :math:`P = q P_x` with (3.22)-(3.23)

    .. math::

        A P_x + P_x A^T + B_f B_f^T + B_r B_r^T
        + e^{A\tau} B_f B_r^T + B_r B_f^T e^{A^T\tau} = 0,

    where :math:`q = 2\pi^2\Omega_v v` is the white-noise intensity of the
    track velocity and :math:`\tau = L_{bc}/v`.

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> p = thesis_defaults()
    >>> sys = vehicle(p, flexible=False)
    >>> P = state_covariance(sys, p)
    >>> P.shape
    (10, 10)
    >>> bool(np.allclose(P, state_covariance(sys, p, method="thesis")))
    True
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
    r"""RMS of the outputs under the random track, by covariance analysis.

    The method of thesis section 3.3: the stationary state covariance
    (:func:`state_covariance`) is mapped through the output matrix.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time, stable system with inputs ``w_front`` and
        ``w_rear`` (m/s); other inputs are held at zero.
    p : VehicleParams
        Track roughness, speed and bogie spacing.
    outputs : sequence of str, optional
        Outputs to assess; all outputs of `sys` when None.
    method : str, optional
        Covariance method, see :func:`state_covariance`.

    Returns
    -------
    dict
        ``{output_name: rms}`` as floats in the outputs' SI units
        (m/s^2, m, N, V).

    Raises
    ------
    UnstableSystemError
        If `sys` is not asymptotically stable.
    ValueError
        If an assessed output has direct feedthrough from the track (its
        variance under white noise is infinite), or as in
        :func:`state_covariance`.
    KeyError
        If an output or a track input is missing.

    See Also
    --------
    rms_frequency, rms_time : Independent checks by other methods.
    to_display : Convert the result to %g, mm and kN.

    Notes
    -----
    For an output row :math:`c_i` of C,

    .. math::

        \sigma_i = \sqrt{c_i P c_i^T}, \qquad P = E[x x^T] .

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> p = thesis_defaults()
    >>> r = rms(vehicle(p, flexible=False), p)
    >>> sorted(r)
    ['acc_C', 'acc_L', 'acc_R', 'defl_L', 'defl_R']
    >>> r["acc_C"] < r["acc_L"] < r["acc_R"]      # m/s^2: the rear end moves most
    True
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
    r"""Complex frequency response of selected channels.

    Evaluated through the eigen-decomposition of the balanced A (fast on
    dense grids), with a direct solve per frequency when the eigenvectors are
    badly conditioned.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system.
    f : array_like
        Frequencies (Hz), shape ``(n_f,)``.
    inputs : sequence of str
        Input names (the columns of the result).
    outputs : sequence of str, optional
        Output names (the rows); all outputs when None.

    Returns
    -------
    numpy.ndarray
        Complex array of shape ``(n_outputs, n_inputs, n_f)``, in output
        unit per input unit.

    Raises
    ------
    KeyError
        If an input or output name is not found.

    See Also
    --------
    track_response, psd

    Notes
    -----
    .. math::

        H(j\omega) = C (j\omega I - A)^{-1} B + D
        = C V \operatorname{diag}\!\left(\frac{1}{j\omega - \lambda_k}\right)
          V^{-1} B + D, \qquad \omega = 2\pi f .

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> sys = vehicle(thesis_defaults(), flexible=False)
    >>> frequency_response(sys, [1.0, 2.0], ["w_front", "w_rear"], ["acc_C"]).shape
    (1, 2, 2)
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
    r"""Frequency response from the track velocity, with the wheelbase delay.

    Combines the responses to the front and rear track inputs into one
    response to the front track velocity, the rear input being delayed.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system with inputs ``w_front`` and ``w_rear``.
    p : VehicleParams
        Supplies the front-to-rear delay :math:`\tau` (s).
    f : array_like
        Frequencies (Hz), shape ``(n_f,)``.
    outputs : sequence of str, optional
        Output names; all outputs when None.

    Returns
    -------
    numpy.ndarray
        Complex array of shape ``(n_outputs, n_f)``, in output unit per m/s
        of track velocity.

    Raises
    ------
    KeyError
        If an output or a track input is missing.

    See Also
    --------
    frequency_response, psd

    Notes
    -----
    Equation (3.11):

    .. math::

        H(j\omega) = H_f(j\omega) + H_r(j\omega)\, e^{-j\omega\tau} .

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> p = thesis_defaults()
    >>> track_response(vehicle(p, flexible=False), p, [1.0, 2.0], ["acc_C"]).shape
    (1, 2)
    """
    H = frequency_response(sys, f, TRACK_INPUTS, outputs)
    phase = np.exp(-2j * np.pi * np.asarray(f, float) * p.delay)
    return H[:, 0, :] + H[:, 1, :] * phase[None, :]


def psd(sys, p: VehicleParams, f, outputs=None) -> dict:
    r"""One-sided power spectral density of each output under the thesis track.

    The frequency-domain method of thesis section 3.2.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system with inputs ``w_front`` and ``w_rear``.
    p : VehicleParams
        Track roughness, speed and bogie spacing.
    f : array_like
        Frequencies (Hz), shape ``(n_f,)``.
    outputs : sequence of str, optional
        Output names; all outputs when None.

    Returns
    -------
    dict
        ``{output_name: array of shape (n_f,)}`` in (output unit)^2/Hz.

    Raises
    ------
    KeyError
        If an output or a track input is missing.

    See Also
    --------
    track_response, rms_frequency, railvib.track.velocity_psd

    Notes
    -----
    Equation (3.10), with the flat velocity spectrum (3.9) and the delayed
    response (3.11):

    .. math::

        S_y(f) = |H(j 2\pi f)|^2\, (2\pi)^2 \Omega_v v .

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> p = thesis_defaults()
    >>> psd(vehicle(p, flexible=False), p, [1.0], ["acc_C"])["acc_C"].round(5)
    array([0.00456])
    """
    outputs = list(sys.output_labels) if outputs is None else list(outputs)
    H = track_response(sys, p, f, outputs)
    level = velocity_psd(np.asarray(f, float), p)
    return {o: np.abs(H[k]) ** 2 * level for k, o in enumerate(outputs)}


def rms_frequency(sys, p: VehicleParams, outputs=None, f_max: float = 200.0,
                  n_points: int = 400_001) -> dict:
    r"""RMS of the outputs by integrating their spectra over frequency.

    An independent check of :func:`rms`: the PSD of :func:`psd` is integrated
    from 0 to `f_max` with the trapezoidal rule; no Lyapunov equation is
    solved.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time, stable system with inputs ``w_front`` and ``w_rear``.
    p : VehicleParams
        Track roughness, speed and bogie spacing.
    outputs : sequence of str, optional
        Output names; all outputs when None.
    f_max : float, optional
        Upper integration limit (Hz).
    n_points : int, optional
        Number of equally spaced frequencies in ``[0, f_max]``.

    Returns
    -------
    dict
        ``{output_name: rms}`` as floats in SI units.

    Raises
    ------
    UnstableSystemError
        If `sys` is not asymptotically stable.
    ValueError
        If `sys` is discrete-time.
    KeyError
        If an output or a track input is missing.

    See Also
    --------
    rms, rms_time, psd

    Notes
    -----
    Equation (3.12), truncated at :math:`f_{max}`:

    .. math::

        \sigma_y = \sqrt{\int_0^{f_{max}} S_y(f)\, df} .

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> p = thesis_defaults()
    >>> sys = vehicle(p, flexible=False)
    >>> a = rms_frequency(sys, p, outputs=["acc_C"])["acc_C"]
    >>> b = rms(sys, p, outputs=["acc_C"])["acc_C"]
    >>> bool(abs(a / b - 1) < 1e-4)
    True
    """
    outputs, A, Bw, C, Dw = _parts(sys, outputs)
    _check_stable(A)
    f = np.linspace(0.0, f_max, n_points)
    spectra = psd(sys, p, f, outputs)
    return {o: float(np.sqrt(np.trapezoid(spectra[o], f))) for o in outputs}


def modal_recursion(lam: np.ndarray, G: np.ndarray, z: np.ndarray) -> np.ndarray:
    r"""Run a first-order recursion for every mode of a diagonal system.

    The modal form of a diagonalised discrete-time state equation, each mode
    filtered with ``scipy.signal.lfilter``. The state `z` is updated in place
    to the state after the last sample, so that long records can be run in
    chunks.

    Parameters
    ----------
    lam : numpy.ndarray
        Eigenvalues of the discrete state matrix, shape ``(n,)``.
    G : numpy.ndarray
        Modal forcing, shape ``(n, N)``.
    z : numpy.ndarray
        Complex modal state at the first sample, shape ``(n,)``; overwritten
        with the state after the last sample.

    Returns
    -------
    numpy.ndarray
        Complex modal states at the N samples, shape ``(n, N)``.

    See Also
    --------
    simulate, rms_time

    Notes
    -----
    .. math::

        z_k[j+1] = \lambda_k z_k[j] + G_{kj}, \qquad k = 1, \dots, n .

    Examples
    --------
    >>> z = np.zeros(1, complex)
    >>> modal_recursion(np.array([0.5]), np.array([[1.0, 0.0, 0.0]]), z).real
    array([[0. , 1. , 0.5]])
    >>> z.real                  # state after the last sample
    array([0.25])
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
    r"""Response of a system from rest to sampled inputs held over each step.

    The system is balanced and discretised exactly for a zero-order hold,
    then stepped through the samples.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system.
    t : array_like
        Uniformly spaced sample times (s), shape ``(N,)``.
    inputs : dict
        ``{input_name: array of shape (N,)}`` in SI units; inputs not given
        are zero.
    method : str, optional
        ``"modal"`` (default) diagonalises the exact discretisation and runs
        one first-order recursion per eigenvalue (fast); ``"loop"`` steps the
        state equation directly (slow, used as a cross-check). ``"modal"``
        falls back to the loop when the discrete state matrix is not safely
        diagonalisable.

    Returns
    -------
    dict
        ``{output_name: array of shape (N,)}`` in SI units, for every output
        of `sys`.

    Raises
    ------
    ValueError
        If `method` is unknown, `t` is not uniformly spaced, or an input has
        the wrong shape.
    KeyError
        If `inputs` names an input `sys` does not have.

    See Also
    --------
    pulse_response, rms_time, modal_recursion

    Notes
    -----
    With :math:`\Delta t` the sample interval,

    .. math::

        x_{k+1} = e^{A\Delta t} x_k
        + \int_0^{\Delta t} e^{A s}\, ds\; B u_k, \qquad
        y_k = C x_k + D u_k, \qquad x_0 = 0 .

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> sys = vehicle(thesis_defaults(), flexible=False)
    >>> t = np.arange(0.0, 1.0, 1e-3)
    >>> y = simulate(sys, t, {"w_front": np.ones_like(t)})
    >>> y["acc_C"].shape
    (1000,)
    >>> z = simulate(sys, t, {"w_front": np.ones_like(t)}, method="loop")
    >>> bool(np.allclose(y["acc_C"], z["acc_C"]))
    True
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
    r"""RMS of the outputs from a simulation on a seeded random track.

    The time-domain method of thesis section 3.4. The first `settle` seconds
    are discarded so that the start from rest does not bias the estimate. The
    record is processed in chunks of `chunk` samples, so long runs need
    little memory. The statistical error falls as ``1/sqrt(duration)``
    (chapter 3 measures it against the exact covariance).

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time, stable system with inputs ``w_front`` and ``w_rear``.
    p : VehicleParams
        Track roughness, speed and bogie spacing.
    outputs : sequence of str, optional
        Output names; all outputs when None.
    duration : float, optional
        Length of the record used for the estimate (s).
    dt : float, optional
        Sample interval (s).
    seed : int, optional
        Seed of the random track (:func:`railvib.track.random_track`).
    settle : float, optional
        Initial transient discarded (s).
    chunk : int, optional
        Samples simulated at a time.

    Returns
    -------
    dict
        ``{output_name: rms}`` as floats in SI units.

    Raises
    ------
    UnstableSystemError
        If `sys` is not asymptotically stable.
    ValueError
        If `sys` is discrete-time, its discrete model is not safely
        diagonalisable, or `duration` or `dt` is not positive.
    KeyError
        If an output or a track input is missing.

    See Also
    --------
    rms, rms_frequency, simulate

    Notes
    -----
    Equation (3.25), over the :math:`n` samples kept:

    .. math::

        y_{rms} \approx \sqrt{\frac{1}{n} \sum_{i=1}^{n} y_i^2} .

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> p = thesis_defaults()
    >>> sys = vehicle(p, flexible=False)
    >>> a = rms_time(sys, p, outputs=["acc_C"], duration=200.0)["acc_C"]
    >>> bool(abs(a / rms(sys, p, outputs=["acc_C"])["acc_C"] - 1) < 0.05)
    True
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
    r"""Response to the velocity pulse of Fig 4.3 at both wheelsets.

    A unit track-velocity pulse of `width` seconds reaches the front
    wheelset at t = 0 and the rear one ``p.delay`` later; the system starts
    from rest.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system with inputs ``w_front`` and ``w_rear``.
    p : VehicleParams
        Supplies the front-to-rear delay (s).
    duration : float, optional
        Length of the record (s).
    dt : float, optional
        Sample interval (s).
    width : float, optional
        Pulse duration (s).

    Returns
    -------
    dict
        ``{"t": t, "w_front": ..., "w_rear": ..., <output_name>: ...}``, each
        an array of shape ``(round(duration / dt) + 1,)`` in SI units.

    See Also
    --------
    simulate, railvib.track.pulse_input

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> p = thesis_defaults()
    >>> r = pulse_response(vehicle(p, flexible=False), p)
    >>> r["t"].shape, sorted(r)[:3]
    ((5001,), ['acc_C', 'acc_L', 'acc_R'])
    """
    t = np.arange(int(round(duration / dt)) + 1) * dt
    wf, wr = pulse_input(p, t, width)
    out = simulate(sys, t, {"w_front": wf, "w_rear": wr})
    return {"t": t, "w_front": wf, "w_rear": wr, **out}


def to_display(values: dict) -> dict:
    r"""Convert SI values for display.

    The conversion is chosen from the name (:data:`railvib.signals.UNITS`):
    ``acc*`` from m/s^2 to %g, ``defl*`` from m to mm, ``u_*`` and
    ``force*`` from N to kN; any other value is returned unchanged.

    Parameters
    ----------
    values : dict
        ``{output_name: value}`` in SI units, e.g. the result of :func:`rms`.

    Returns
    -------
    dict
        The same keys with the displayed values.

    See Also
    --------
    rms, railvib.plots.percent_g

    Examples
    --------
    >>> to_display({"acc_C": 0.0981, "defl_L": 0.005, "u_L": 1500.0, "v_1": 2.0})
    {'acc_C': 1.0, 'defl_L': 5.0, 'u_L': 1.5, 'v_1': 2.0}
    """
    return {name: v * display_factor(name) for name, v in values.items()}
