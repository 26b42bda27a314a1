"""Active structural damping with the piezo elements: controller K_1 (section 7.3.1).

Design model G_1 (7.1)-(7.15)
-----------------------------
Only the bending modes are modelled, with their coupling to the rigid body
cut: the secondary suspension forces ``F_L, F_R`` become a disturbance ``d``.
Configuration 1 keeps both modes (states ``q1_rate, q1, q2_rate, q2``,
(7.4)); configurations 2-4 only the first (``q1_rate, q1``, (7.9)), since
their elements sit at the centre, a node of mode 2. The model is
:func:`railvib.actuators.placement.modal_model` with ``suspension_inputs=True``::

    x_f' = A_f x_f + B_f1 V + B_f2 d                            (7.1)
    y_1  = C_v x_f        (piezo sensor voltages s_j, V)         (7.2)
    y_f  = C_2 x_f + D_12 V   (regulated accelerations, m/s^2)   (7.3)

with ``B_f1 = K_a Psi / M_v`` at the actuators (7.6), (7.12), (7.14),
``B_f2 = phi(x_L, x_R) / M_v`` (7.7), (7.11) and ``C_v = (K_s/C_p) Psi`` at
the sensors (7.8), (7.13), (7.15). (The thesis's text swaps the names of
B_f1 and B_f2 once; the matrices are unambiguous.) The regulated variables
are the bending parts of the body acceleration, ``sum_r phi_r(x) q_r''``, at
x_C, x_L, x_R for configuration 1 (7.16) and at x_C for 2-4 (7.17); the rows
of ``q_r''`` come from A_f and B_f1, so ``D_12 = phi(x) B_f1`` rows.

Regulator (7.18)-(7.20): reading of the printed tables
------------------------------------------------------
The cost is ``y_f' Q_y y_f + V' R_0 V`` with ``R_0 = I`` (1/V^2) and
``Q_y = diag(1/q_y^2)``. Three ways to turn it into LQR weights are
implemented (``regulator=``):

* ``"exact"``: the full expansion, as (6.33) does in chapter 6:
  ``Q = C_2' Q_y C_2``, ``R = R_0 + D_12' Q_y D_12``, ``N = C_2' Q_y D_12``.
  Minimising the acceleration ``-2 zeta w q' - w^2 q + b V`` with cheap
  voltage cancels stiffness, so the closed-loop frequency goes *down* as the
  damping rises; Table 7.1 shows it going *up* with the damping, from row
  to row.
* ``"no_cross"``: the same without N. For one regulated output (configurations
  2-4) the gain depends only on the ratio of Q to R, so this is the same
  one-parameter family of controllers as ``"state_only"`` with another q_y
  labelling each member; its damping is bounded, for configuration 3 only
  just above the printed one.
* ``"state_only"`` (default): ``Q = C_2' Q_y C_2``, ``R = R_0``, ``N = 0``,
  i.e. the regulated acceleration without its direct voltage term and the
  voltage weighted by R_0 alone, as (7.18) reads literally. With the weight
  fitted to the damping only, it reproduces the printed eigenvalues and
  frequencies of configurations 2-4 and Table 7.2's accelerations (judged
  on the scorecard, :mod:`railvib.thesis.scorecard`). With ``"exact"``
  fitted the same way, configuration 3's frequency falls far below the
  printed one (erratum E7.1: (7.3)'s D_12 did not enter the design).

The closed loop G + K_1 has two pole pairs near the first bending mode: the
regulator pair (estimate following the state) and the filter pair (the
estimation error, the same for the one-sensor configurations 2-3). Table 7.1 is read as the regulator pair
(:func:`flexible_modes`); it is the one that moves with q_y, as the printed
rows do between configurations 2 and 3, which share the filter.

Kalman-Bucy filter (7.21)-(7.25)
--------------------------------
Process noise: the two suspension forces, intensity ``W = 2.5e-4 I_2`` (7.21)
(N^2 s as the thesis's d is in N); sensor noise ``V = 1e-18 I`` (V^2 s)
(7.24)-(7.25). The gain is computed from a rescaled Riccati equation (the raw
one has entries ~1e-13 and fails its residual check). The controller has the
``lqgreg`` structure of :mod:`railvib.controllers.lqg`: ``x_hat' = A_f x_hat + B_f1 V +
K_f (y_1 - C_v x_hat)``, ``V = -K_r x_hat``; strictly proper.

Calibrated inputs
-----------------
The weights ``q_y`` and the piezo lever arm are inputs here (``q_y=``,
``piezo=``): the values the book uses are fitted to Table 7.1's damping
ratios and Table 7.2's voltage in :mod:`railvib.thesis.calibrations`, with
the generic solver :func:`fit_weight` of this module. A configuration is a
:class:`railvib.actuators.placement.Configuration` (positions of Fig. 5.14).

All quantities SI; voltages in V; closed loops built with
:func:`control.interconnect` from signal names.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize
import control

from .. import assess, beam
from ..actuators import placement
from .lqg import riccati_regulator, kalman_bucy
from ..model import vehicle, OUTPUTS, TRACK_INPUTS, CONTROL_INPUTS
from ..params import VehicleParams
from ..actuators.piezo import PiezoParams, resolve
from ..actuators.placement import Configuration
from .design import Design, close

__all__ = [
    "W_DISTURBANCE", "SENSOR_NOISE_INTENSITY", "R_0", "REGULATORS",
    "VOLTAGE_LIMIT", "design_model", "structural_damping_design",
    "structural_damping", "close_k1", "flexible_modes", "fit_weight", "voltage_rms",
    "renamed_states", "actuator_inputs", "sensor_outputs", "plant",
]

#: Disturbance (suspension force) intensity of (7.21), N^2 s, on each of F_L, F_R.
W_DISTURBANCE = 2.5e-4
#: Sensor noise intensity of (7.24)-(7.25), V^2 s, on each sensor.
SENSOR_NOISE_INTENSITY = 1e-18
#: Input weight R_0 of (7.18), 1/V^2 on each actuator.
R_0 = 1.0
#: Rated voltage of the stacks (section 7.3), V.
VOLTAGE_LIMIT = 1000.0
REGULATORS = ("no_cross", "state_only", "exact")


def _check_config(config) -> Configuration:
    if not isinstance(config, Configuration):
        raise TypeError("config must be a railvib.actuators.placement.Configuration "
                        "(e.g. railvib.thesis.calibrations.configurations()[3]), "
                        f"got {config!r}")
    return config


def _n_modes(config):
    return config.design_modes


def _performance_positions(p, config):
    if config.design_modes == 2:
        return [p.centre_position, p.front_position, p.rear_position]
    return [p.centre_position]


def actuator_inputs(p: VehicleParams, config: int) -> list[str]:
    """Voltage input names ``V_1..V_m`` of a configuration."""
    return [f"V_{i + 1}" for i in range(len(_check_config(config).actuators))]


def sensor_outputs(p: VehicleParams, config: int) -> list[str]:
    """Sensor output names ``s_1..s_k`` of a configuration."""
    return [f"s_{j + 1}" for j in range(len(_check_config(config).sensors))]


def design_model(p: VehicleParams, config: Configuration, piezo: PiezoParams
                 ) -> control.StateSpace:
    """G_1 of (7.1)-(7.3) for a configuration of Fig 5.14, as a named StateSpace.

    States ``q1_rate, q1[, q2_rate, q2]`` (m/s, m); inputs ``V_1..V_m`` (V) then
    ``F_L, F_R`` (suspension forces on the body, N: the disturbance d);
    outputs ``s_1..s_k`` (sensor voltages, V) then ``yf_C[, yf_L, yf_R]``
    (bending acceleration at x_C[, x_L, x_R], m/s^2). The ``yf`` rows feed
    through from the voltages (D_12) and from d (D_22).
    """
    cfg = _check_config(config)
    piezo = resolve(piezo)
    nm = _n_modes(cfg)
    g1 = placement.modal_model(p, piezo, cfg.actuators, cfg.sensors, nm,
                               suspension_inputs=True)
    A, B, C = (np.asarray(m, float) for m in (g1.A, g1.B, g1.C))
    rows, drows = [], []
    for x in _performance_positions(p, config):
        r = np.zeros(A.shape[1])
        d = np.zeros(B.shape[1])
        for k in range(nm):
            phi = float(beam.mode_shape(k + 1, x, p.body_length))
            r += phi * A[2 * k]
            d += phi * B[2 * k]
        rows.append(r)
        drows.append(d)
    names = ["yf_C", "yf_L", "yf_R"][:len(rows)]
    Cfull = np.vstack([C, np.array(rows)])
    Dfull = np.vstack([np.zeros((C.shape[0], B.shape[1])), np.array(drows)])
    return control.ss(A, B, Cfull, Dfull, inputs=list(g1.input_labels),
                      outputs=list(g1.output_labels) + names,
                      states=list(g1.state_labels), name="G_1")


def _q_y_tuple(config, q_y):
    if q_y is None:
        raise TypeError("q_y is required: the thesis does not print the K_1 weights "
                        "(railvib.thesis.calibrations.k1_weights() gives the fitted ones)")
    q = np.atleast_1d(np.asarray(q_y, float))
    two = config.design_modes == 2
    n = 3 if two else 1
    if q.size == 2 and two:
        q = np.array([q[0], q[1], q[1]])
    if q.size != n:
        raise ValueError(f"configuration {config.number} needs {n} q_y values"
                         f"{' (or 2: centre, sides)' if two else ''}, got {q_y!r}")
    if not np.all(np.isfinite(q) & (q > 0)):
        raise ValueError(f"q_y must be positive and finite, got {q_y!r}")
    return tuple(float(v) for v in q)


def _kalman(A, Bd, Cv, W, V):
    """Kalman gain with the Riccati equation rescaled (raw entries ~1e-13)."""
    Qn = Bd @ W @ Bd.T
    a = float(np.abs(Qn).max())
    if not a > 0:
        raise ValueError("the disturbance does not reach the design model")
    v = float(np.max(np.diag(V)))
    # P = a Ps; A Ps + Ps A' - Ps (a Cv' V^-1 Cv) Ps + Qn/a = 0
    Vs = V / v
    Cs = Cv * math.sqrt(a / v)
    _, Ps = kalman_bucy(A, Bd, Cs, W / a, Vs)
    P = a * Ps
    K = P @ Cv.T @ np.linalg.inv(V)
    return K, P


def structural_damping_design(p: VehicleParams, config: Configuration, q_y,
                              piezo: PiezoParams,
                              regulator: str = "state_only", W=None, V=None,
                              name: str = "K_1") -> Design:
    """Design the structural damping controller K_1 of section 7.3.1.

    Parameters
    ----------
    p : VehicleParams
    config : Configuration
        Placement configuration of Fig 5.14
        (:func:`railvib.actuators.placement.configurations`).
    q_y : float or sequence
        Expected RMS of the regulated accelerations (m/s^2); ``Q_y = 1/q_y^2``
        (7.19)-(7.20). One value for configurations 2-4; three (centre, left,
        right) or two (centre, sides) for configuration 1. Not printed in the
        thesis (:meth:`railvib.thesis.calibrations.Calibration.k1_weights`).
    piezo : PiezoParams
        Complete piezo constants
        (:meth:`railvib.thesis.calibrations.Calibration.piezo`).
    regulator : str
        ``"state_only"`` (default), ``"no_cross"`` or ``"exact"``: how the cost (7.18) becomes LQR weights; see the module docstring.
    W, V : ndarray, optional
        Noise intensities; default (7.21) and (7.24)-(7.25).
    name : str
        Name of the controller system and of the design.

    Returns
    -------
    Design
        One block, the controller: inputs ``s_1..s_k`` (V), outputs
        ``V_1..V_m`` (V), states ``xhat_q1_rate, ...``. Its info (also
        attributes, SI; n design states): ``K_r`` (m, n) regulator gain, V =
        -K_r x_f, and ``X`` (n, n) its Riccati solution; ``K_f`` (n, k) Kalman
        gain and ``P_f`` (n, n) its Riccati solution; ``Q``, ``R``, ``N`` the
        regulator weights used; ``Q_y`` the weight on the regulated
        accelerations, (s^2/m)^2, and ``q_y`` the q_y values (m/s^2); ``W``,
        ``V`` the noise intensities (2 x 2, k x k); ``model``
        (:func:`design_model`); ``config``, ``regulator``, ``piezo``.
    """
    if not isinstance(p, VehicleParams):
        raise TypeError("p must be a railvib.params.VehicleParams")
    config = _check_config(config)
    if regulator not in REGULATORS:
        raise ValueError(f"regulator must be one of {REGULATORS}, got {regulator!r}")
    piezo = resolve(piezo)
    q = _q_y_tuple(config, q_y)
    g1 = design_model(p, config, piezo)
    sens = [o for o in g1.output_labels if o.startswith("s_")]
    volts = [i for i in g1.input_labels if i.startswith("V_")]
    m, k = len(volts), len(sens)
    A = np.asarray(g1.A, float)
    B = np.asarray(g1.B, float)
    C = np.asarray(g1.C, float)
    D = np.asarray(g1.D, float)
    Bu, Bd = B[:, :m], B[:, m:]
    Cv = C[:k]
    C2, D12 = C[k:], D[k:, :m]
    Qy = np.diag([1.0 / v ** 2 for v in q])
    Q = C2.T @ Qy @ C2
    if regulator == "state_only":
        R = R_0 * np.eye(m)
        N = np.zeros((A.shape[0], m))
    else:
        R = R_0 * np.eye(m) + D12.T @ Qy @ D12
        N = C2.T @ Qy @ D12 if regulator == "exact" else np.zeros((A.shape[0], m))
    Q, R = 0.5 * (Q + Q.T), 0.5 * (R + R.T)
    K_r, X = riccati_regulator(A, Bu, Q, R, N)
    W = W_DISTURBANCE * np.eye(2) if W is None else np.atleast_2d(np.asarray(W, float))
    V = SENSOR_NOISE_INTENSITY * np.eye(k) if V is None else np.atleast_2d(np.asarray(V, float))
    if W.shape != (2, 2) or V.shape != (k, k):
        raise ValueError(f"W must be 2x2 and V {k}x{k}, got {W.shape} and {V.shape}")
    K_f, P_f = _kalman(A, Bd, Cv, W, V)
    Ak = A - K_f @ Cv - Bu @ K_r
    ctrl = control.ss(Ak, K_f, -K_r, np.zeros((m, k)), inputs=sens, outputs=volts,
                      states=[f"xhat_{s}" for s in g1.state_labels], name=name)
    return Design(name, (ctrl,), info=dict(
        K_r=K_r, X=X, K_f=K_f, P_f=P_f, Q=Q, R=R, N=N, Q_y=Qy, q_y=q, W=W, V=V, model=g1,
        config=config, regulator=regulator, piezo=piezo))


def structural_damping(p: VehicleParams, config: Configuration, q_y,
                       piezo: PiezoParams, regulator: str = "state_only",
                       W=None, V=None, name: str = "K_1") -> control.StateSpace:
    """K_1 of :func:`structural_damping_design` as a named StateSpace:
    inputs ``s_1..s_k`` (sensor voltages, V), outputs ``V_1..V_m`` (actuator
    voltages, V); strictly proper.

    >>> from railvib.params import thesis_defaults
    >>> from railvib.actuators.placement import configurations
    >>> from railvib.actuators.piezo import with_gain_product
    >>> cfg = configurations((13.5, 8.0, 19.0), spacing=0.1)[3]
    >>> pz = with_gain_product(7e5, lever_arm=0.08)
    >>> k = structural_damping(thesis_defaults(), cfg, 1e-4, pz)
    >>> k.input_labels, k.output_labels
    (['s_1'], ['V_1', 'V_2', 'V_3'])
    """
    return structural_damping_design(p, config, q_y, piezo, regulator, W, V, name).controller


def plant(p: VehicleParams, config: Configuration, piezo: PiezoParams
          ) -> control.StateSpace:
    """The full flexible vehicle G (two bending modes) with the piezo elements
    of a configuration: inputs ``u_L, u_R, w_front, w_rear, V_1..V_m``,
    outputs ``acc_L, acc_C, acc_R, defl_L, defl_R, s_1..s_k``; named ``G``."""
    cfg = _check_config(config)
    piezo = resolve(piezo)
    g = vehicle(p, flexible=True, n_modes=2, actuators=cfg.actuators,
                sensors=cfg.sensors, piezo=piezo)
    return control.ss(g.A, g.B, g.C, g.D, inputs=g.input_labels, outputs=g.output_labels,
                      states=g.state_labels, name="G")


def renamed_states(sys: control.StateSpace, plant_name: str = "G") -> control.StateSpace:
    """Closed loop with the plant's states under their own names
    (``body_vel``, ``q1``, ...) and every other state as ``<system>.<state>``.

    :func:`control.interconnect` names states ``<system>_<state>``; this
    undoes it for the plant so that mode labelling can find ``q1_rate`` etc.
    """
    out = []
    for s in sys.state_labels:
        if s.startswith(plant_name + "_"):
            out.append(s[len(plant_name) + 1:])
        else:
            head, _, tail = s.partition("_xhat_")
            out.append(f"{head}.xhat_{tail}" if tail else s)
    return control.ss(sys.A, sys.B, sys.C, sys.D, inputs=sys.input_labels,
                      outputs=sys.output_labels, states=out, name=sys.name)


def close_k1(p: VehicleParams, config: Configuration, controller: control.StateSpace,
             piezo: PiezoParams, name: str = "G+K_1") -> control.StateSpace:
    """G + K_1: the full flexible vehicle with K_1 closed, no suspension control.

    ``controller`` is a K_1 (:func:`structural_damping`) for ``config``. Returns a StateSpace with inputs ``w_front, w_rear`` (m/s; the
    actuator forces u_L, u_R are held at zero) and outputs ``acc_L, acc_C,
    acc_R`` (m/s^2), ``defl_L, defl_R`` (m), ``V_1..V_m`` (V), ``s_1..s_k``
    (V); plant states keep their names, controller states are ``K_1.xhat_*``.
    """
    G = plant(p, config, piezo)
    K = controller
    volts = actuator_inputs(p, config)
    sens = sensor_outputs(p, config)
    if sorted(K.output_labels) != sorted(volts) or sorted(K.input_labels) != sorted(sens):
        raise ValueError(f"controller must map {sens} to {volts}, got "
                         f"{list(K.input_labels)} -> {list(K.output_labels)}")
    return close(G, Design(K.name, (K,)), outputs=OUTPUTS + volts + sens, name=name)


def flexible_modes(cl: control.StateSpace, p: VehicleParams, n_modes: int = 2,
                   estimator: str = "K_1") -> dict:
    """The closed-loop poles that are the flexible modes (Table 7.1).

    A closed loop with an observer-based controller has, near each bending
    mode, a *regulator* pole (the estimate follows the state, ``x_hat ~ x``)
    and possibly a *filter* pole (the estimation error moves). For each mode
    r the pole returned is, among the complex poles whose plant-state
    kinetic energy is mostly in ``q<r>_rate``, the one whose controller
    estimate of ``(q_r_rate, q_r)`` (states ``<estimator>.xhat_q<r>_rate``,
    ``<estimator>.xhat_q<r>``, if the loop has them) is closest to the
    plant's own. Returns ``{r: {"eigenvalue", "damping", "frequency"}}``
    (1/s, -, Hz; frequency = ``|lambda| / 2 pi``).
    """
    labels = list(cl.state_labels)
    mass = {"body_vel": p.body_mass, "pitch_rate": p.body_pitch_inertia,
            "bogie_L_vel": p.bogie_mass, "bogie_R_vel": p.bogie_mass}
    groups = {}
    for i, s in enumerate(labels):
        if s in mass:
            groups.setdefault("rigid" if s in ("body_vel", "pitch_rate") else "bogie", []).append(
                (i, mass[s]))
        elif s.startswith("q") and s.endswith("_rate") and "." not in s:
            groups.setdefault(s[:-5], []).append((i, p.body_mass))
    lam, V = np.linalg.eig(np.asarray(cl.A, float))
    out = {}
    for r in range(1, n_modes + 1):
        key = f"q{r}"
        if key not in groups:
            continue
        iq, iqd = labels.index(f"q{r}_rate"), labels.index(f"q{r}")
        est = [j for j, s in enumerate(labels) if s == f"{estimator}.xhat_q{r}_rate"]
        estd = [j for j, s in enumerate(labels) if s == f"{estimator}.xhat_q{r}"]
        best, best_score = None, math.inf
        for k in np.flatnonzero(lam.imag > 1e-6):
            v = V[:, k]
            energy = {g: sum(m * abs(v[i]) ** 2 for i, m in idx) for g, idx in groups.items()}
            if max(energy, key=energy.get) != key:
                continue
            if est:
                e = np.array([v[est[0]] - v[iq], v[estd[0]] - v[iqd]])
                ref = np.abs([v[iq], v[iqd] * abs(lam[k])])
                score = float(np.sqrt(abs(e[0]) ** 2 + abs(e[1] * abs(lam[k])) ** 2)
                              / np.linalg.norm(ref))
            else:
                score = -energy[key] / sum(energy.values())
            if score < best_score:
                best, best_score = lam[k], score
        if best is not None:
            out[r] = {"eigenvalue": complex(best), "damping": float(-best.real / abs(best)),
                      "frequency": float(abs(best) / (2 * np.pi))}
    return out


def voltage_rms(cl: control.StateSpace, p: VehicleParams) -> dict:
    """RMS actuator voltages (V) of a closed loop with outputs ``V_i``."""
    return assess.rms(cl, p, [o for o in cl.output_labels if o.startswith("V_")])


# --- fitting a weight to a damping ratio ----------------------------------------

def _damping(p, config, q_y, piezo, regulator):
    K = structural_damping(p, config, q_y, piezo, regulator)
    return flexible_modes(close_k1(p, config, K, piezo), p)


def fit_weight(p: VehicleParams, config: Configuration, piezo: PiezoParams,
               target, regulator: str = "state_only") -> tuple:
    r"""q_y for which G + K_1 has the given damping ratio(s) of its bending modes.

    Parameters
    ----------
    p : VehicleParams
    config : Configuration
    piezo : PiezoParams
    target : sequence of float
        Damping ratio of mode 1 (configurations with one design mode), or of
        modes 1 and 2 (configuration 1).
    regulator : str
        See :func:`structural_damping_design`.

    Returns
    -------
    tuple of float
        ``(q_y,)``, or ``(centre, left, right)`` with left = right for
        configuration 1 (m/s^2).

    Raises
    ------
    ValueError
        If the damping cannot be reached.

    Notes
    -----
    One design mode: bracketed root search on :math:`\log q_y`. Two: the pair
    (centre, sides) by a bounded least-squares solve from a coarse grid.
    """
    config = _check_config(config)
    target = tuple(float(t) for t in np.atleast_1d(target))
    if config.design_modes == 1:
        f = lambda lq: _damping(p, config, 10 ** lq, piezo, regulator)[1]["damping"] - target[0]
        grid = np.arange(-6.0, 4.01, 0.5)
        vals = [f(g) for g in grid]
        for a, b, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
            if fa * fb <= 0:
                lq = optimize.brentq(f, a, b, xtol=1e-10)
                return (float(10 ** lq),)
        raise ValueError(f"damping {target[0]} not reached for configuration {config.number} "
                         f"(range {min(vals) + target[0]:.3f}-{max(vals) + target[0]:.3f})")
    if len(target) != 2:
        raise ValueError(f"configuration {config.number} needs two target damping ratios")

    def res(z):
        d = _damping(p, config, (10 ** z[0], 10 ** z[1]), piezo, regulator)
        return [d[1]["damping"] - target[0], d[2]["damping"] - target[1]]
    # coarse grid for a start, then a bounded least-squares solve on log q_y
    grid = np.arange(-5.0, -1.99, 0.5)
    start = min(((a, b) for a in grid for b in grid),
                key=lambda z: float(np.sum(np.square(res(z)))))
    sol = optimize.least_squares(res, x0=start, bounds=([-8, -8], [2, 2]), xtol=1e-12,
                                 ftol=1e-12, gtol=1e-12)
    if np.max(np.abs(res(sol.x))) > 1e-5:
        raise ValueError(f"configuration {config.number} weights not found: {sol.message}")
    c, s = 10 ** sol.x
    return (float(c), float(s), float(s))
