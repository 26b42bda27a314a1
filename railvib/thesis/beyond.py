"""Chapter 10, beyond the thesis: comfort, speed, robustness and spillover of its controllers.

The controllers are the thesis's own, designed as chapters 6-8 design them
with the calibrated constants of :mod:`railvib.thesis.calibrations` (hence
this module lives in the thesis layer); the physics (comfort indices,
Monte Carlo over vehicles) is :mod:`railvib.comfort` and
:mod:`railvib.robustness`, which take the controllers as arguments.

Controllers (:data:`CONTROLLERS`), each closed around the flexible vehicle
with two bending modes and ideal actuators:

* ``passive``: G alone;
* ``K_sky``, ``K_rLQG``, ``K_LQG``: chapter 6 (skyhook c_b = 12e4, c_1 = 4;
  LQG on the rigid and on the flexible design model);
* ``K_1``, ``K_1+K_sky``, ``K_1+K_rLQG``, ``K_1+K_LQG``: chapter 7,
  configuration 3;
* ``H2``, ``H2_dyn``, ``Hinf``: chapter 8 Tables 8.1, 8.2 (with piezo) and
  8.3 (C_2);
* ``MPC``: the fixed gain of Table 8.4 (with piezo), u = F x applied
  continuously (its 1 ms sampling neglected; :func:`mpc_check` compares the
  covariance RMS with the exact sampled-loop one).

Every controller here reads only accelerations or (MPC) the full state, so a
controller designed once can be re-closed around any perturbed vehicle with
the same signal names (:func:`controllers`, :func:`close`).
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

import control
import numpy as np

from .. import assess, comfort, model
from ..controllers import decentralized as dc, loops, mpc, structural_damping as sd
from ..params import GRAVITY, VehicleParams
from . import ch6, ch8, rerun

__all__ = ["CONTROLLERS", "LABELS", "controllers", "close", "loops_at", "comfort_table",
           "mpc_check", "speed_sweep", "REDESIGNED", "wheelbase_dips", "spillover"]

#: Names of the controllers this chapter compares, in display order.
CONTROLLERS = ("passive", "K_sky", "K_rLQG", "K_LQG", "K_1", "K_1+K_sky", "K_1+K_rLQG",
               "K_1+K_LQG", "H2", "H2_dyn", "Hinf", "MPC")
LABELS = {"passive": "G (passive)", "K_sky": "G + K_sky", "K_rLQG": "G + K_rLQG",
          "K_LQG": "G + K_LQG", "K_1": "G + K_1", "K_1+K_sky": "G + K_1 + K_sky",
          "K_1+K_rLQG": "G + K_1 + K_rLQG", "K_1+K_LQG": "G + K_1 + K_LQG",
          "H2": "H2 (Table 8.1)", "H2_dyn": "H2 dynamic (Table 8.2)",
          "Hinf": "H-inf C_2 (Table 8.3)", "MPC": "MPC fixed gain (Table 8.4)"}
_K2 = {"K_sky": "sky", "K_rLQG": "rLQG", "K_LQG": "LQG"}
#: Controllers cheap to redesign at another speed (Riccati or one Lyapunov solve; no LMI).
REDESIGNED = ("K_sky", "K_rLQG", "K_LQG", "K_1", "K_1+K_LQG", "H2")


def _mpc_gain(p: VehicleParams, cal):
    sysd = mpc.discrete_model(p, cal.piezo(), cal.configuration(3), mpc.TS, True, 2)
    lmi = mpc.MixedLMI(sysd, mpc.GAMMA2)
    return np.asarray(mpc.fixed_gain(lmi).F, float), list(sysd.input_labels)[:-2]


def _state_feedback(G: control.StateSpace, F: np.ndarray, u: list, name: str):
    """Static u = F x as a named StateSpace (no states) reading the states of G
    as outputs ``x_<state>``; see :func:`close`."""
    xs = [f"x_{s}" for s in G.state_labels]
    return control.ss(np.zeros((0, 0)), np.zeros((0, len(xs))), np.zeros((len(u), 0)), F,
                      inputs=xs, outputs=u, name=name)


@lru_cache(maxsize=None)
def controllers(p: VehicleParams, cal, names: tuple = CONTROLLERS) -> dict:
    """Each controller designed on the nominal vehicle ``p``.

    Returns ``{name: spec}`` with ``spec`` a dict: ``"k1"`` (K_1 StateSpace or
    None), ``"k2"`` (suspension controller or None), ``"central"``
    (centralized controller or None), ``"state_feedback"`` ((F, inputs) or
    None); :func:`close` turns a spec and any vehicle into a loop.
    """
    out = {}
    cfg, q, pz = cal.configuration(3), cal.k1_weights(3), cal.piezo()
    k1 = None
    for name in names:
        spec = {"k1": None, "k2": None, "central": None, "state_feedback": None}
        if name.startswith("K_1"):
            k1 = k1 if k1 is not None else sd.structural_damping(p, cfg, q, pz)
            spec["k1"] = k1
        kind = _K2.get(name.split("+")[-1])
        if kind is not None:
            spec["k2"] = dc.suspension_controller(p, kind)
        if name == "H2":
            spec["central"] = ch8.design(p, cal, "8.1", True).controller
        elif name == "H2_dyn":
            spec["central"] = ch8.design(p, cal, "8.2", True).controller
        elif name == "Hinf":
            spec["central"] = ch8.design(p, cal, "8.3", True).controller
        elif name == "MPC":
            spec["state_feedback"] = _mpc_gain(p, cal)
        out[name] = spec
    return out


def close(spec: dict, p: VehicleParams, cal, n_modes: int = 2) -> control.StateSpace:
    """Loop of one controller spec (:func:`controllers`) around the vehicle ``p``
    with ``n_modes`` bending modes and the configuration-3 piezo elements.

    Inputs ``w_front, w_rear``; outputs at least ``acc_L, acc_C, acc_R``,
    ``defl_L, defl_R`` (SI). A controller designed on 2 modes reads the same
    signals on a vehicle with more modes (spillover study).
    """
    cfg, pz = cal.configuration(3), cal.piezo()
    G = model.vehicle(p, True, n_modes, actuators=cfg.actuators, sensors=cfg.sensors, piezo=pz)
    G = control.ss(G.A, G.B, G.C, G.D, inputs=G.input_labels, outputs=G.output_labels,
                   states=G.state_labels, name="G")
    if spec["state_feedback"] is not None:
        F, u = spec["state_feedback"]
        n_design = F.shape[1]
        Fn = np.zeros((F.shape[0], G.nstates))
        Fn[:, :n_design] = F[:, :n_design] if n_modes >= 2 else F[:, :G.nstates]
        # States 0..n_design-1 of the 2-mode model are the same signals in a
        # model with more modes (rigid states, then q1, q2 pairs).
        iu = [list(G.input_labels).index(s) for s in u]
        A = np.asarray(G.A) + np.asarray(G.B)[:, iu] @ Fn
        C = np.asarray(G.C) + np.asarray(G.D)[:, iu] @ Fn
        iw = [list(G.input_labels).index(s) for s in model.TRACK_INPUTS]
        return control.ss(A, np.asarray(G.B)[:, iw], C, np.asarray(G.D)[:, iw],
                          inputs=model.TRACK_INPUTS, outputs=G.output_labels,
                          states=G.state_labels, name="G+MPC")
    blocks = [G]
    outs = list(model.OUTPUTS)
    driven = []
    for key in ("k1", "k2", "central"):
        K = spec[key]
        if K is not None:
            blocks.append(control.ss(K.A, K.B, K.C, K.D, inputs=K.input_labels,
                                     outputs=K.output_labels, states=K.state_labels,
                                     name=f"{key}_{K.name}"))
            driven += list(K.output_labels)
    outs += driven
    # Inputs no controller drives (forces, voltages) are held at zero.
    cl = control.interconnect(blocks, inputs=model.TRACK_INPUTS, outputs=outs,
                              check_unused=False, name="loop")
    return control.ss(cl.A, cl.B, cl.C, cl.D, inputs=cl.input_labels,
                      outputs=cl.output_labels, states=cl.state_labels, name=cl.name)


def loops_at(p: VehicleParams, cal, names=CONTROLLERS, design_p: VehicleParams | None = None,
             n_modes: int = 2) -> dict:
    """``{name: loop}`` of controllers designed at ``design_p`` (default ``p``)
    closed around the vehicle ``p``."""
    specs = controllers(design_p or p, cal, tuple(names))
    return {n: close(specs[n], p, cal, n_modes) for n in names}


def comfort_table(p: VehicleParams, cal, names=CONTROLLERS, output: str = "acc_C",
                  n_modes: int = 2) -> list[dict]:
    """One row per controller (designed at ``p``, closed around the vehicle
    ``p`` with ``n_modes`` bending modes): RMS (%g), Wb-weighted RMS (m/s^2),
    N_MV,z and Wz of ``output``, with the EN 12299 and Sperling labels;
    NaN and empty labels for a loop that is not stable."""
    rows = []
    for name, cl in loops_at(p, cal, names, n_modes=n_modes).items():
        row = {"controller": LABELS[name], "stable": loops.is_stable(cl)}
        if row["stable"]:
            c = comfort.comfort(cl, p, [output])[output]
            row.update({"rms_%g": 100 * c["rms"] / GRAVITY, "Wb_m/s2": c["Wb"],
                        "N_MV_z": c["N_MV_z"], "EN 12299": comfort.comfort_class(c["N_MV_z"]),
                        "Wz": c["Wz"], "Sperling": comfort.sperling_class(c["Wz"])})
        else:
            row.update({"rms_%g": np.nan, "Wb_m/s2": np.nan, "N_MV_z": np.nan,
                        "EN 12299": "", "Wz": np.nan, "Sperling": ""})
        rows.append(row)
    return rows


def mpc_check(p: VehicleParams, cal) -> dict:
    """Centre-acceleration RMS (%g) of the MPC fixed gain: exact sampled loop
    (Table 8.4's computation) and the continuous u = F x used here."""
    sampled = ch8.table_8_4(p, cal)["with piezo"]["acc_C"]
    cont = assess.to_display(assess.rms(loops_at(p, cal, ("MPC",))["MPC"], p, ["acc_C"]))["acc_C"]
    return {"sampled": sampled, "continuous": cont}


def speed_sweep(p: VehicleParams, cal, speeds_kmh, names=CONTROLLERS,
                redesign=REDESIGNED, output: str = "acc_C") -> list[dict]:
    """RMS (%g) and comfort of ``output`` at each speed, track roughness fixed
    (``"fixed"``: the controllers designed at ``p``, i.e. at its speed).

    Rows ``{"speed", "controller", "design": "fixed"|"redesigned", "rms_%g",
    "Wb", "N_MV_z", "Wz", "stable"}``; the controllers in ``redesign`` are
    also designed anew at each speed. Unstable loops give NaN."""
    fixed = controllers(p, cal, tuple(names))
    rows = []
    for v in speeds_kmh:
        pv = replace(p, speed=v / 3.6)
        cases = [("fixed", n, fixed[n]) for n in names]
        if redesign:
            new = controllers(pv, cal, tuple(redesign))
            cases += [("redesigned", n, new[n]) for n in redesign]
        for design, n, spec in cases:
            cl = close(spec, pv, cal)
            row = {"speed": v, "controller": n, "design": design, "stable": loops.is_stable(cl)}
            if row["stable"]:
                c = comfort.comfort(cl, pv, [output])[output]
                row.update({"rms_%g": 100 * c["rms"] / 9.81, "Wb": c["Wb"],
                            "N_MV_z": c["N_MV_z"], "Wz": c["Wz"]})
            else:
                row.update({"rms_%g": np.nan, "Wb": np.nan, "N_MV_z": np.nan, "Wz": np.nan})
            rows.append(row)
    return rows


def wheelbase_dips(p: VehicleParams, n_max: int = 6) -> np.ndarray:
    """Frequencies (Hz) where the bounce input of the two bogies cancels,
    f = (2n - 1) v / (2 L_bc), and the pitch input cancels, f = n v / L_bc,
    interleaved and sorted (the second are the n v / L_bc of the issue)."""
    v, L = p.speed, p.bogie_spacing
    bounce = (2 * np.arange(1, n_max + 1) - 1) * v / (2 * L)
    pitch = np.arange(1, n_max + 1) * v / L
    return np.sort(np.concatenate([bounce, pitch]))


def spillover(p: VehicleParams, cal, modes=(2, 4, 6, 8), names=CONTROLLERS,
              output: str = "acc_C") -> list[dict]:
    """Controllers designed on their thesis model, evaluated on the body with
    ``modes`` bending modes: stability, RMS (%g), N_MV,z and Wz of ``output``."""
    specs = controllers(p, cal, tuple(names))
    rows = []
    for n in modes:
        for name in names:
            cl = close(specs[name], p, cal, n)
            row = {"modes": n, "controller": name, "stable": loops.is_stable(cl)}
            if row["stable"]:
                c = comfort.comfort(cl, p, [output])[output]
                row.update({"rms_%g": 100 * c["rms"] / 9.81, "N_MV_z": c["N_MV_z"], "Wz": c["Wz"]})
            else:
                row.update({"rms_%g": np.nan, "N_MV_z": np.nan, "Wz": np.nan})
            rows.append(row)
    return rows


#: Nominal corner (rad/s) of the suspension force actuators in the Monte Carlo:
#: the first-order lag with which chapter 6 reproduces the thesis's
#: "with real act." rows (``railvib.thesis.ch6.LAG_CORNER``, reading E6.4;
#: only corners of about 222-293 rad/s fit those rows within 2 %,
#: ``railvib.thesis.ch6.lag_window``).
ACTUATOR_CORNER = ch6.LAG_CORNER


def robustness_setup(p: VehicleParams, cal, name: str, actuator: str = "ideal",
                     n_modes: int = 2):
    """``(plant, feedback)`` of one controller for :func:`railvib.robustness.monte_carlo`:
    the vehicle builder with the configuration-3 piezo elements (a picklable
    partial of :func:`railvib.model.vehicle`) and the controller designed at ``p``.

    ``actuator``: ``"ideal"`` (the force demand is the force) or ``"lag"``
    (the suspension forces ``u_L, u_R`` through the first-order lag of
    corner :data:`ACTUATOR_CORNER`, whose corner the Monte Carlo perturbs;
    the piezo voltages stay ideal). ``n_modes``: bending modes of the
    vehicle the plant builder makes (the controllers are designed on 2).
    """
    from functools import partial
    from .. import robustness
    if actuator not in ("ideal", "lag"):
        raise ValueError(f"actuator must be 'ideal' or 'lag', got {actuator!r}")
    corner = ACTUATOR_CORNER if actuator == "lag" else None
    cfg, pz = cal.configuration(3), cal.piezo()
    plant = partial(model.vehicle, flexible=True, n_modes=n_modes, actuators=tuple(cfg.actuators),
                    sensors=tuple(cfg.sensors), piezo=pz)
    spec = controllers(p, cal, (name,))[name]
    ks = [spec[k] for k in ("k1", "k2", "central") if spec[k] is not None]
    if spec["state_feedback"] is not None:
        F, u = spec["state_feedback"]
        return plant, robustness.feedback(*ks, F=F, F_inputs=u, lag_corner=corner)
    return plant, (robustness.feedback(*ks, lag_corner=corner) if ks else None)


def robustness_study(p: VehicleParams, cal, names, n: int, seed: int = 0,
                     backend: str = "loky", n_jobs: int = -1, ranges=None,
                     actuator: str = "lag", method: str = "fast", n_modes: int = 2) -> dict:
    """:func:`railvib.robustness.monte_carlo` of each controller in ``names``,
    the same draws for all (same seed): ``{name: result}``. The suspension
    actuators are the lag of :func:`robustness_setup` (``actuator="lag"``,
    default) with the corner drawn by ``ranges.actuator``, or ideal."""
    from .. import robustness
    ranges = ranges or robustness.Ranges()
    out = {}
    for name in names:
        plant, fb = robustness_setup(p, cal, name, actuator, n_modes)
        out[name] = robustness.monte_carlo(p, plant, fb, n, seed, backend, n_jobs, ranges,
                                           method=method)
    return out


#: Drawn quantities of :func:`sensitivity`: label -> how to read it from a
#: result of :func:`railvib.robustness.monte_carlo` (its "params" and
#: "lag_corner").
_DRAWN = {
    "body mass": lambda r: [q.body_mass for q in r["params"]],
    "bending frequency": lambda r: [q.first_bending_frequency for q in r["params"]],
    "modal damping": lambda r: [q.bending_damping for q in r["params"]],
    "secondary stiffness": lambda r: [q.secondary_stiffness for q in r["params"]],
    "area stiffness": lambda r: [q.secondary_area_stiffness for q in r["params"]],
    "reservoir stiffness": lambda r: [q.reservoir_stiffness for q in r["params"]],
    "reservoir damping": lambda r: [q.reservoir_damping for q in r["params"]],
    "primary stiffness": lambda r: [q.primary_stiffness_per_axle for q in r["params"]],
    "primary damping": lambda r: [q.primary_damping_per_axle for q in r["params"]],
    "actuator corner": lambda r: r["lag_corner"],
}


def sensitivity(result: dict, key: str = "rms") -> dict:
    """Spearman rank correlation of ``result[key]`` with each drawn quantity
    over the stable draws, ``{label: rho}`` (``_DRAWN``); 0 for a quantity
    that does not vary (e.g. the actuator corner of a loop with ideal or no
    force actuators).

    The draws are independent, so each rho measures how much of the spread
    of ``key`` follows that one quantity (monotonically)."""
    from scipy.stats import spearmanr
    ok = result["stable"]
    y = np.asarray(result[key])[ok]
    out = {}
    for label, get in _DRAWN.items():
        x = np.asarray(get(result), float)[ok]
        if y.size < 3 or not np.all(np.isfinite(x)) or np.ptp(x) == 0:
            out[label] = 0.0
        else:
            out[label] = float(spearmanr(x, y).statistic)
    return out


def actuator_effect(p: VehicleParams, cal, names, factors=(0.5, 1.0, 2.0),
                    n_modes: int = 2) -> list[dict]:
    """Centre-acceleration RMS (%g) and Wz of each controller on the nominal
    vehicle with ideal suspension actuators and with the lag of corner
    ``factor * ACTUATOR_CORNER`` for each factor: one row per controller,
    columns ``ideal`` and ``lag x<factor>`` (RMS), ``Wz ideal``, ``Wz lag x<factor>``."""
    from .. import robustness
    rows = []
    for name in names:
        row = {"controller": name}
        plant, fb = robustness_setup(p, cal, name, "ideal", n_modes)
        r = robustness.evaluate(plant, fb, [p])[0]
        row["ideal"], row["Wz ideal"] = 100 * r["rms"] / GRAVITY, r["Wz"]
        plant, fb = robustness_setup(p, cal, name, "lag", n_modes)
        res = robustness.evaluate(plant, fb, [robustness.Draw(p, f) for f in factors])
        for f, r in zip(factors, res):
            row[f"lag x{f:g}"] = 100 * r["rms"] / GRAVITY
            row[f"Wz lag x{f:g}"] = r["Wz"]
        rows.append(row)
    return rows


__all__ += ["ACTUATOR_CORNER", "robustness_setup", "robustness_study", "sensitivity",
            "actuator_effect"]


# ---------------------------------------------------------------------------
# Your run (the contract of railvib.thesis.rerun)
# ---------------------------------------------------------------------------

#: Monte Carlo draws per controller in the chapter (the ``n_draws`` knob).
N_DRAWS = 200
#: Controllers of :func:`your_run`: the ones cheap to design at any operating
#: point (Riccati and Lyapunov solves; no H-infinity search, no LMI).
YOUR_RUN_NAMES = ("passive", "K_sky", "K_LQG", "K_1+K_LQG", "H2")
#: A value to try for each knob that is not a number (the lead's knob test):
#: the in-process backend (joblib's ``"threading"`` gives the same numbers too,
#: tests/test_robustness_fast.py, but is several times slower here: the
#: threads contend for the GIL and the BLAS threads).
KNOB_TRIALS = {"backend": "sequential"}
#: Knobs that must not change any number of :func:`your_run`.
RESULT_INVARIANT = ("backend",)


def _sig(x: float, digits: int = 10) -> float:
    """``x`` rounded to ``digits`` significant figures (NaN kept): the
    backends agree to rounding, and this makes their frames equal."""
    if not np.isfinite(x) or x == 0:
        return float(x)
    return float(f"{x:.{digits - 1}e}")


def your_run(*, speed_kmh: float = rerun.THESIS_SPEED_KMH,
             track_roughness: float = rerun.THESIS_ROUGHNESS, n_modes: int = 2,
             n_draws: int = N_DRAWS, seed: int = 0, backend: str = "loky",
             bandwidth_factor: float = 2.0):
    """The chapter's main numbers at your operating point.

    Each controller of :data:`YOUR_RUN_NAMES` is designed at the operating
    point, closed around the vehicle with ``n_modes`` bending modes and
    ideal actuators, and assessed on its centre acceleration; then the same
    controllers, with the suspension actuators as the lag of
    :func:`robustness_setup`, go through the Monte Carlo of
    :func:`robustness_study` (``n_draws`` vehicles of seed ``seed``,
    actuator corner drawn within a factor ``bandwidth_factor`` of
    :data:`ACTUATOR_CORNER`).

    Parameters
    ----------
    speed_kmh, track_roughness : float
        Operating point (km/h, m).
    n_modes : int
        Bending modes of the vehicle the controllers are closed around.
    n_draws, seed : int
        Monte Carlo draws per controller and their seed.
    backend : str
        Joblib backend of the Monte Carlo (:data:`railvib.robustness.BACKENDS`);
        it does not change the numbers.
    bandwidth_factor : float
        The actuator corner of each draw lies between
        ``ACTUATOR_CORNER / bandwidth_factor`` and
        ``ACTUATOR_CORNER * bandwidth_factor`` (log-uniform).

    Returns
    -------
    pandas.DataFrame
        One row per controller; columns ``centre RMS (%g)``, ``Wb RMS
        (m/s²)``, ``N_MV,z``, ``Wz`` (nominal vehicle) and, over the stable
        draws, ``MC stable (%)``, ``MC RMS median (%g)``, ``MC RMS p95 (%g)``,
        ``MC Wz p95``. Numbers to 10 significant figures.
    """
    import pandas as pd
    from .. import robustness
    from . import calibrations
    if not (isinstance(n_draws, (int, np.integer)) and n_draws >= 1):
        raise ValueError(f"n_draws must be a positive integer, got {n_draws!r}")
    if not bandwidth_factor >= 1:
        raise ValueError(f"bandwidth_factor must be >= 1, got {bandwidth_factor!r}")
    p = rerun.operating_point(speed_kmh, track_roughness)
    cal = calibrations.thesis()
    nominal = comfort_table(p, cal, YOUR_RUN_NAMES, n_modes=n_modes)
    mc = robustness_study(p, cal, YOUR_RUN_NAMES, int(n_draws), seed, backend,
                          ranges=robustness.Ranges(actuator=bandwidth_factor), n_modes=n_modes)
    table = {}
    for name, row in zip(YOUR_RUN_NAMES, nominal):
        s = robustness.summary(mc[name])
        table[LABELS[name]] = {
            "centre RMS (%g)": row["rms_%g"], "Wb RMS (m/s²)": row["Wb_m/s2"],
            "N_MV,z": row["N_MV_z"], "Wz": row["Wz"],
            "MC stable (%)": 100 * s["stable_share"],
            "MC RMS median (%g)": 100 * s["rms_median"] / GRAVITY,
            "MC RMS p95 (%g)": 100 * s["rms_p95"] / GRAVITY, "MC Wz p95": s["Wz_p95"]}
    return pd.DataFrame(table).T.map(_sig)


__all__ += ["N_DRAWS", "YOUR_RUN_NAMES", "KNOB_TRIALS", "RESULT_INVARIANT", "your_run"]



# ---------------------------------------------------------------------------
# Saturation (issue 11, section 5)
# ---------------------------------------------------------------------------

#: The hydraulic actuator's force limit in N. Section 6.2.2 ("Control design") tunes
#: the LQG weights to the physical constraints "deflection <= 12 mm, control
#: force <= 4 kN". The thesis meets it as an RMS (Tables 6.2-6.3, 8.1: RMS
#: forces 3.6-4.0 kN); chapter 10 reads it as the peak force the actuator
#: can deliver, which is what a force limit of a hydraulic actuator is.
FORCE_LIMIT = 4e3
#: The controllers of the saturation study, the flexible-model LQG of chapter 6
#: and the constant-weight H2 design with piezo of Table 8.1.
SATURATION_NAMES = ("K_LQG", "H2")


def saturation_loop(p: VehicleParams, cal, name: str, design_p: VehicleParams | None = None):
    """Loop of controller ``name`` (designed at ``design_p``, default ``p``)
    around the vehicle ``p`` with command outputs ``cmd_<u>`` and correction
    inputs ``d_<u>`` (:func:`railvib.robustness.closed_loop`), and the Wb and
    Sperling filters appended to ``acc_C`` (outputs ``acc_C_Wb``, ``acc_C_Bz``),
    so one time run gives the weighted series."""
    from .. import robustness
    plant, fb = robustness_setup(design_p or p, cal, name)
    cl = robustness.closed_loop(plant(p), fb, commands=True)
    cl = comfort.append_filter(cl, comfort.weighting_filter("Wb"), ["acc_C"], "_Wb")
    return comfort.append_filter(cl, comfort.sperling_filter(), ["acc_C"], "_Bz")


def actuator_limits(cal, loop) -> dict:
    """``{u: limit}`` for every command of ``loop``: :data:`FORCE_LIMIT` (N) on
    the suspension forces ``u_L, u_R``, the stacks' rated voltage
    (``cal.piezo().max_voltage``, 1000 V, section 7.3) on ``V_i``."""
    from .. import saturation
    vmax = cal.piezo().max_voltage
    return {u: FORCE_LIMIT if u.startswith("u_") else vmax for u in saturation.commands(loop)}


_WEIGHTED = ("acc_C", "acc_C_Wb", "acc_C_Bz")


def _indices(r: dict) -> dict:
    """rms, Wb (m/s^2) and Wz of acc_C from the RMS of the three series of
    :func:`saturation_loop`."""
    return {"rms": r["acc_C"], "Wb": r["acc_C_Wb"],
            "Wz": float((np.sqrt(2) * 100 * r["acc_C_Bz"]) ** 0.3)}


def _indices_from(y: dict) -> dict:
    return _indices({k: float(np.sqrt(np.mean(np.square(y[k])))) for k in _WEIGHTED})


def _indices_exact(cl, p: VehicleParams) -> dict:
    return _indices(assess.rms(cl, p, list(_WEIGHTED)))


def saturation_margins(p: VehicleParams, cal, names=SATURATION_NAMES,
                       share: float = 0.01) -> list[dict]:
    """How far each controller's commands are from their limits, from the
    linear loop's exact covariance alone (no time run).

    Per command: its RMS, the share of time a Gaussian signal of that RMS is
    beyond the limit, and the track roughness at which that share reaches
    ``share`` (:func:`railvib.saturation.saturation_roughness`). Rows
    ``{"controller", "command", "sigma" (SI, at p's roughness), "limit",
    "exceedance" (at p's roughness), "roughness" (m), "factor" (roughness /
    p.track_roughness)}``, one per command, the first-saturating command first
    for each controller. :func:`saturation_onset` adds the time-run check.
    """
    return [row for name in names for row in _margins(p, cal, name, share)[2]]


def _margins(p: VehicleParams, cal, name: str, share: float):
    """``(loop, limits, rows)`` of one controller for :func:`saturation_margins`."""
    from .. import saturation
    cl = saturation_loop(p, cal, name)
    lim = actuator_limits(cal, cl)
    sig = saturation.command_rms(cl, p, list(lim))
    exc = saturation.exceedance(cl, p, lim)
    rough = saturation.saturation_roughness(cl, p, lim, share)
    rows = [{"controller": name, "command": u, "sigma": sig[u], "limit": lim[u],
             "exceedance": exc[u], "roughness": rough[u], "factor": rough[u] / p.track_roughness}
            for u in sorted(lim, key=lambda u: rough[u])]
    return cl, lim, rows


def saturation_onset(p: VehicleParams, cal, names=SATURATION_NAMES, share: float = 0.01,
                     duration: float = 120.0, seed: int = 0) -> list[dict]:
    """Track roughness at which each controller first saturates more than
    ``share`` of the time.

    Main method: Gaussian exceedance of the linear loop from the exact
    covariance (:func:`saturation_margins`), per command; the controller's
    onset is the smallest over its commands. Check: one clipped time run
    (``duration`` s, ``seed``) at that roughness.

    Rows of :func:`saturation_margins` with two more fields,
    ``"exceeded_linear_time"`` and ``"clipped_time"`` (share of samples
    beyond the limit in the linear run and clipped in the clipped run, both
    at the controller's onset roughness on the same track), one per command,
    the first-saturating command first for each controller.
    """
    from .. import saturation
    rows = []
    for name in names:
        cl, lim, mine = _margins(p, cal, name, share)
        order = [r["command"] for r in mine]
        q = replace(p, track_roughness=mine[0]["roughness"])
        run = saturation.simulate(cl, q, lim, duration, seed=seed, outputs=["acc_C"])
        cmd = saturation.simulate(cl, q, None, duration, seed=seed,
                                  outputs=[f"cmd_{u}" for u in order])["y"]
        for r in mine:
            u = r["command"]
            rows.append({**r,
                         "exceeded_linear_time": float(np.mean(np.abs(cmd[f"cmd_{u}"]) > lim[u])),
                         "clipped_time": run["clipped"][u]})
    return rows


def clipping_comfort(p: VehicleParams, cal, names=SATURATION_NAMES, factors=(1, 2, 4),
                     duration: float = 60.0, seed: int = 0) -> list[dict]:
    """What clipping does to comfort: the centre acceleration's RMS, Wb RMS
    (m/s^2) and Wz at each roughness ``factor`` x ``p.track_roughness``, from
    the linear loop's exact covariance (``*_lin``), the linear time run
    (``*_lin_time``) and the clipped time run (``*_clip``), both runs
    ``duration`` s on the track of ``seed``.

    The linear run on the same seed scales exactly with the roughness (RMS
    with sqrt(factor), Wz with factor^0.15), so it is run once per controller;
    ``*_clip / *_lin_time`` is then the effect of clipping free of the
    sampling error of a finite record, which ``*_lin_time / *_lin`` shows.
    Rows ``{"controller", "factor", "rms_lin", "rms_lin_time", "rms_clip",
    "Wb_lin", ..., "Wz_clip", "clipped"}`` (``clipped``: largest share of
    samples clipped over the commands).
    """
    from .. import saturation
    rows = []
    for name in names:
        cl = saturation_loop(p, cal, name)
        lim = actuator_limits(cal, cl)
        out = list(_WEIGHTED)
        lin = _indices_from(saturation.simulate(cl, p, None, duration, seed=seed, outputs=out)["y"])
        for f in factors:
            pf = replace(p, track_roughness=p.track_roughness * f)
            pred = _indices_exact(cl, pf)
            run = saturation.simulate(cl, pf, lim, duration, seed=seed, outputs=out)
            clip = _indices_from(run["y"])
            row = {"controller": name, "factor": f}
            for k, power in (("rms", 0.5), ("Wb", 0.5), ("Wz", 0.15)):
                row.update({f"{k}_lin": pred[k], f"{k}_lin_time": lin[k] * f ** power,
                            f"{k}_clip": clip[k]})
            row["clipped"] = max(run["clipped"].values())
            rows.append(row)
    return rows


__all__ += ["FORCE_LIMIT", "SATURATION_NAMES", "saturation_loop", "actuator_limits",
            "saturation_margins", "saturation_onset", "clipping_comfort"]
