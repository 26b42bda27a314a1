"""Published numbers of thesis chapter 7 (Tables 7.1-7.7) and how to compute them.

Every entry is computed on the full flexible vehicle G (rigid modes, two
bending modes, the configuration's piezo elements) with the controllers of
:mod:`railvib.controllers.structural_damping` (K_1) and
:mod:`railvib.controllers.decentralized` (K_2), ideal actuators, exact
delayed-track covariance, and the calibrated constants of
:mod:`railvib.thesis.calibrations` (the weights q_y are fitted to Table
7.1's damping ratios, the lever arm to Table 7.2's configuration-3 voltage
A1; those six entries are ``fitted``).

Column order: the printed labels (centre, left, right; left, right) hold the
values in that order in every chapter-7 table. Evidence: with K_1 the
centre acceleration falls most (the centre is the antinode of the first
bending mode), and the G + K_sky row of Table 7.4 is Table 6.1's controlled
row, whose labels are right.

Rows with K_2 alone (G + K_sky, G + K_rLQG, G + K_LQG in Tables 7.4, 7.6,
7.7) are reprints of chapter-6 rows: they carry chapter 6's quantity key,
so the scorecard sees them as the same number printed twice.

Quantity keys (hashable tuples) understood by :func:`compute`:

    ("ch7_mode", config, mode, what)      what in real, imag, damping, frequency
    ("ch7_rms", config, k2, output)       config 1-4, k2 "sky", "rLQG", "LQG" or None
    ("ch6_rms", ...)                      K_2 alone (see :mod:`railvib.thesis.ch6`)
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache

import numpy as np
from scipy import optimize

from .. import assess, model
from ..signals import display_unit
from ..actuators.placement import Configuration
from ..controllers.skyhook import skyhook
from ..controllers import decentralized as dc, loops, structural_damping as sd
from ..controllers.lqg import Q1_DEFAULT, Q2_DEFAULT
from ..params import VehicleParams
from . import ch6
from .ch4 import MODEL_READINGS
from .printed.ch7 import FULL_LABELS, FULL_OUTPUTS, K2_ALONE, PUBLISHED, T72_LABELS, T72_OUTPUTS
from .rerun import THESIS_ROUGHNESS, THESIS_SPEED_KMH, operating_point

__all__ = ["PUBLISHED", "compute", "your_run", "k1_loop", "figure_psds", "combined_psds",
           "K2_ALONE", "COMBINED_FIGURES"]

def _k1(p, cal, config):
    return cal.configuration(config), cal.k1_weights(config), cal.piezo()


@lru_cache(maxsize=None)
def k1_loop(p: VehicleParams, cal, config: int):
    """G + K_1 of configuration ``config`` with the calibrated constants ``cal``."""
    cfg, q, pz = _k1(p, cal, config)
    return sd.close_k1(p, cfg, sd.structural_damping(p, cfg, q, pz), pz)


@lru_cache(maxsize=None)
def _modes(p: VehicleParams, cal, config: int) -> dict:
    return sd.flexible_modes(k1_loop(p, cal, config), p)


def rms(p: VehicleParams, cal, config: int | None, k2: str | None) -> dict:
    """RMS of G [+ K_1 of ``config``] [+ K_2] in the tables' units."""
    if config is None:
        return dc.decentralized_rms(p, None, k2)
    cfg, q, pz = _k1(p, cal, config)
    return dc.decentralized_rms(p, cfg, k2, q, pz)


def compute(p: VehicleParams, quantity: tuple, cal) -> float:
    """Value of a chapter-7 quantity (see module doc) in its table's unit."""
    kind, *args = quantity
    if kind == "ch7_mode":
        config, mode, what = args
        m = _modes(p, cal, config)[mode]
        return {"real": m["eigenvalue"].real, "imag": abs(m["eigenvalue"].imag),
                "damping": m["damping"], "frequency": m["frequency"]}[what]
    if kind == "ch7_rms":
        config, k2, output = args
        return rms(p, cal, config, k2)[output]
    if kind == "ch6_rms":
        return ch6.compute(p, quantity)
    raise KeyError(f"unknown quantity {quantity!r}")


def figure_psds(p: VehicleParams, cal, f, figure: str = "7.3") -> dict:
    """PSDs behind Figs 7.3-7.6 (one-sided, SI per Hz, on the grid ``f`` in Hz).

    ``"7.3"``, ``"7.4"``, ``"7.5"``: centre, left, right acceleration
    ((m/s^2)^2/Hz) of the passive flexible vehicle G and of G + K_1 for the
    four configurations; ``{label: array}``. ``"7.6"``: the actuator voltages
    of configuration 3 (V^2/Hz), ``{"V_1": ..., "V_2": ..., "V_3": ...}``.
    """
    f = np.asarray(f, float)
    if figure == "7.6":
        cl = k1_loop(p, cal, 3)
        return assess.psd(cl, p, f, sd.actuator_inputs(p, cal.configuration(3)))
    out_name = {"7.3": "acc_C", "7.4": "acc_L", "7.5": "acc_R"}.get(figure)
    if out_name is None:
        raise ValueError(f"figure must be '7.3', '7.4', '7.5' or '7.6', got {figure!r}")
    res = {"G (passive)": assess.psd(model.vehicle(p, True, 2), p, f, [out_name])[out_name]}
    for c in (1, 2, 3, 4):
        res[f"G + K_1 (config. {c})"] = assess.psd(k1_loop(p, cal, c), p, f,
                                                    [out_name])[out_name]
    return res


#: Figure -> (K_2 kind, output) for the PSD comparisons of section 7.4.
COMBINED_FIGURES = {"7.8": ("sky", "acc_C"), "7.9": ("sky", "acc_L"), "7.10": ("sky", "acc_R"),
                    "7.11": ("rLQG", "acc_C"), "7.12": ("rLQG", "acc_L"),
                    "7.13": ("rLQG", "acc_R"), "7.15": ("LQG", "acc_C"),
                    "7.16": ("LQG", "acc_L"), "7.17": ("LQG", "acc_R")}


def combined_psds(p: VehicleParams, cal, f, figure: str, config: int = 3) -> dict:
    """PSDs behind Figs 7.8-7.10, 7.11-7.13 and 7.15-7.17.

    Returns ``{"G + K_1": psd, "G + K_2": psd, "G + K_1 + K_2": psd}`` with
    K_2 replaced by its name (K_sky, K_rLQG, K_LQG), one-sided PSDs of the
    figure's acceleration in (m/s^2)^2/Hz on the grid ``f`` (Hz).
    """
    if figure not in COMBINED_FIGURES:
        raise ValueError(f"figure must be one of {list(COMBINED_FIGURES)}, got {figure!r}")
    kind, out = COMBINED_FIGURES[figure]
    name = dc.K2_KINDS[kind]
    cfg, q, pz = _k1(p, cal, config)
    f = np.asarray(f, float)
    loops_ = {"G + K_1": dc.decentralized_loop(p, cfg, None, q, pz),
              f"G + {name}": dc.decentralized_loop(p, None, kind),
              f"G + K_1 + {name}": dc.decentralized_loop(p, cfg, kind, q, pz)}
    return {label: assess.psd(cl, p, f, [out])[out] for label, cl in loops_.items()}


# --- hypotheses for the remaining misses (records E7.6-E7.8) -------------------------
#
# Each lead below was found after looking at the printed tables. None changes
# how the scorecard computes an entry: the entries keep the model's value and
# name the hypothesis; the chapter shows the row each lead would give.

def _printed(key: str) -> Published:
    for e in PUBLISHED:
        if e.key == key:
            return e
    raise KeyError(key)


def _damping(config: int) -> tuple:
    modes = ((1, "1st"), (2, "2nd")) if config == 1 else ((1, "1st"),)
    return tuple(_printed(f"Table 7.1 | config. {config}, {m} flexible mode | ξ_i").thesis
                 for _, m in modes)


def mixup_rms(p: VehicleParams, cal, config: int, k2: str, weight_of: int,
              match: str = "weight") -> dict:
    """RMS of G + K_1 + K_2 with configuration ``config``'s elements but
    another configuration's K_1 tuning (hypothesis E7.6).

    ``match="weight"``: the calibrated weight q_y of configuration
    ``weight_of``; ``match="damping"``: the weight that gives
    ``config``'s elements the Table 7.1 damping of configuration
    ``weight_of``. Tables' units.
    """
    cfg, pz = cal.configuration(config), cal.piezo()
    if match == "weight":
        q = cal.k1_weights(weight_of)
    elif match == "damping":
        q = sd.fit_weight(p, cfg, pz, _damping(weight_of))
    else:
        raise ValueError(f"match must be 'weight' or 'damping', got {match!r}")
    return dc.decentralized_rms(p, cfg, k2, q, pz)


#: The configuration mix-ups of hypothesis E7.6: (table, row) -> (config, K_2,
#: configuration whose tuning is used, how it is matched).
MIXUPS = {("Table 7.5", "2"): (2, "rLQG", 3, "damping"),
          ("Table 7.5", "4"): (4, "rLQG", 3, "weight"),
          ("Table 7.7", "G + K_1 + K_LQG"): (3, "LQG", 4, "weight")}


def fit_skyhook_to_deflections(p: VehicleParams, cal, config: int = 3) -> tuple:
    """Skyhook gains ``(c_b, c_1)`` for which G + K_1 + K_sky has Table 7.3's
    two printed deflections (hypothesis E7.5): two gains fitted to two numbers."""
    cfg, pz, q = cal.configuration(config), cal.piezo(), cal.k1_weights(config)
    row = str(config)
    target = np.array([_printed(f"Table 7.3 | {row} | Susp. Def. left").thesis,
                       _printed(f"Table 7.3 | {row} | Susp. Def. right").thesis])
    c_b0, c_10 = K2_ALONE["sky"][1:]

    def residual(z):
        c_b, c_1 = c_b0 * np.exp(z[0]), c_10 * np.exp(z[1])
        cl = dc.decentralized_loop(p, cfg, None, q, pz, k2_controller=skyhook(p, c_b, c_1,
                                                                               name="K_sky"))
        r = assess.to_display(assess.rms(cl, p, ["defl_L", "defl_R"]))
        return np.log(np.array([r["defl_L"], r["defl_R"]]) / target)
    sol = optimize.least_squares(residual, x0=[0.0, 0.0], xtol=1e-10, ftol=1e-12)
    if np.max(np.abs(sol.fun)) > 1e-6:
        raise ValueError(f"skyhook gains not found: {sol.message}")
    return float(c_b0 * np.exp(sol.x[0])), float(c_10 * np.exp(sol.x[1]))


def skyhook_rms(p: VehicleParams, cal, config: int | None, c_b: float, c_1: float) -> dict:
    """RMS of G [+ K_1 of ``config``] + K_sky with the given skyhook gains."""
    k = skyhook(p, c_b, c_1, name="K_sky")
    if config is None:
        return loops.rms_display(dc.decentralized_loop(p, None, None, k2_controller=k), p)
    cfg, pz, q = cal.configuration(config), cal.piezo(), cal.k1_weights(config)
    return loops.rms_display(dc.decentralized_loop(p, cfg, None, q, pz, k2_controller=k), p)


def config1_centre_sensors(p: VehicleParams, cal):
    """Configuration 1 with its sensors at the centre and above the two
    bogies, as (7.8) can be read (hypothesis E7.7), actuators unchanged."""
    c1 = cal.configuration(1)
    return Configuration(1, c1.actuators, (p.centre_position, p.front_position,
                                           p.rear_position),
                         "actuators at the candidates, sensors at the centre and bogies")


def config1_alternative_rms(p: VehicleParams, cal, k2: str | None) -> dict:
    """RMS of configuration 1 under hypothesis E7.7, its weights refitted to
    Table 7.1's two damping ratios."""
    cfg, pz = config1_centre_sensors(p, cal), cal.piezo()
    q = sd.fit_weight(p, cfg, pz, _damping(1))
    return dc.decentralized_rms(p, cfg, k2, q, pz)



def _column_outputs():
    return dict(zip(FULL_LABELS, FULL_OUTPUTS)) | dict(zip(T72_LABELS, T72_OUTPUTS))


def hypothesis_rows(p: VehicleParams, cal) -> list[dict]:
    """Printed value, the model's value and the value under each hypothesis
    (E7.5 stronger skyhook, E7.6 configuration mix-ups, E7.7 configuration-1
    sensors) for every entry of the rows they concern (tables' units).

    Returns
    -------
    list of dict
        Keys ``table, row, column, printed, model, hypothesis, under``.
    """
    outs = _column_outputs()
    c_b, c_1 = fit_skyhook_to_deflections(p, cal)
    strong = skyhook(p, c_b, c_1, name="K_sky")
    alt1, pz = config1_centre_sensors(p, cal), cal.piezo()
    q_alt1 = sd.fit_weight(p, alt1, pz, _damping(1))
    under = {}
    for (table, row), (c, k2, w, m) in MIXUPS.items():
        under[(table, row)] = ("E7.6", mixup_rms(p, cal, c, k2, w, m))
    for c in (2, 3, 4):
        under[("Table 7.3", str(c))] = ("E7.5", skyhook_rms(p, cal, c, c_b, c_1))
    under[("Table 7.3", "1")] = ("E7.5+E7.7", loops.rms_display(dc.decentralized_loop(
        p, alt1, None, q_alt1, pz, k2_controller=strong), p))
    under[("Table 7.2", "1")] = ("E7.7", dc.decentralized_rms(p, alt1, None, q_alt1, pz))
    rows = []
    for e in PUBLISHED:
        if (e.table, e.row) not in under:
            continue
        hyp, values = under[(e.table, e.row)]
        rows.append({"table": e.table, "row": e.row, "column": e.column, "printed": e.thesis,
                     "model": compute(p, e.quantity, cal), "hypothesis": hyp,
                     "under": values[outs[e.column]]})
    return rows


def your_run(*, speed_kmh: float = THESIS_SPEED_KMH, track_roughness: float = THESIS_ROUGHNESS,
             figure_configuration: int = 3, voltage_limit: float = 1000.0):
    """RMS of K_1 alone and with each K_2 for one configuration, at your parameters.

    The calibrated constants (lever arm, K_1 weights) stay those fitted at
    the thesis's conditions.

    Parameters
    ----------
    speed_kmh, track_roughness : float
        Operating point (km/h, m).
    figure_configuration : int
        Piezo configuration (1-4, Fig 5.14).
    voltage_limit : float
        Stack voltage range (V), to express the largest RMS voltage in %.

    Returns
    -------
    pandas.DataFrame
        Rows: passive, K_1, K_1 + skyhook, K_1 + K_rLQG; columns acc_C,
        acc_L, acc_R (%g), defl_L, defl_R (mm), u_L, u_R (kN), the largest
        RMS stack voltage (V) and its share of ``voltage_limit`` (%).
    """
    import pandas as pd

    from . import calibrations

    if not voltage_limit > 0:
        raise ValueError(f"voltage_limit must be positive, got {voltage_limit!r}")
    p = operating_point(speed_kmh, track_roughness)
    cal = calibrations.thesis()
    outputs = ["acc_C", "acc_L", "acc_R", "defl_L", "defl_R", "u_L", "u_R"]
    rows = {"passive": assess.to_display(assess.rms(model.vehicle(p), p))}
    for label, k2 in (("K_1", None), ("K_1 + skyhook", "sky"), ("K_1 + K_rLQG", "rLQG")):
        rows[label] = rms(p, cal, figure_configuration, k2)
    table = {}
    for label, r in rows.items():
        volts = max((v for k, v in r.items() if k.startswith("V_")), default=0.0)
        table[label] = {**{o: r.get(o, 0.0) for o in outputs}, "largest V (V)": volts,
                        "largest V (% of limit)": 100 * volts / voltage_limit}
    return pd.DataFrame(table).T
