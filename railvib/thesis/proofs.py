r"""Computed proofs behind the errata records (:mod:`railvib.thesis.errata`).

A reading is *forced* when another printed number excludes every other
candidate; where that exclusion is a computation rather than a sentence, the
record names one function here (its ``proof``). Each returns a dict with the
evidence and ``"holds"``, whether the proof still holds on today's model;
``tests/test_proofs.py`` fails when one stops holding, and the book's errata
page draws the evidence.

* :func:`e71_locus` (reading E7.1): the first bending mode of G + K_1 under
  both candidate regulators, over the whole range of the output weight.
* :func:`e78_property` (property erratum E7.8): what K_1 does to the
  deflections and suspension forces, in the thesis's tables and in the
  model.
"""

from __future__ import annotations

import numpy as np

from ..actuators.piezo import with_gain_product
from ..controllers import decentralized as dc, structural_damping as sd
from ..params import VehicleParams, thesis_defaults
from .printed import ch7 as printed_ch7

__all__ = ["PROOFS", "e71_locus", "e78_property", "run"]

#: The two candidates of reading E7.1, the regulator weights of (7.18) without
#: and with the voltage feedthrough D_12 of (7.3)
#: (:func:`railvib.controllers.structural_damping.structural_damping_design`).
E71_CANDIDATES = ("state_only", "exact")


def _printed(key: str):
    (e,) = [e for e in printed_ch7.PUBLISHED if e.key == key]
    return e


def _locus(p, cfg, pz, regulator, log_q):
    freq, damp = [], []
    for lq in log_q:
        k = sd.structural_damping(p, cfg, 10.0 ** lq, pz, regulator)
        mode = sd.flexible_modes(sd.close_k1(p, cfg, k, pz), p)[1]
        freq.append(mode["frequency"])
        damp.append(mode["damping"])
    return np.array(freq), np.array(damp)


def e71_locus(p: VehicleParams | None = None, cal=None, log_q=None,
              lever_factors=(0.5, 1.0, 2.0), configurations=(3, 4)) -> dict:
    r"""The first-mode locus of G + K_1 under each candidate of reading E7.1.

    For configurations 3 and 4 (one regulated output each) K_1 is designed
    with each candidate regulator at every weight :math:`q_y` of ``log_q``
    (:math:`\log_{10}`, m/s^2; default :math:`10^{-8}` to :math:`10^{4}`,
    from far more control than the stacks allow to none), at the calibrated
    lever arm and at ``lever_factors`` times it (the gain product held), and
    the first bending mode of the closed loop is taken as Table 7.1 reads it
    (:func:`railvib.controllers.structural_damping.flexible_modes`).

    Returns
    -------
    dict
        ``log_q``; ``open_loop`` the first-mode frequency without control
        (Hz); ``frequency`` and ``damping``
        ``{(candidate, configuration, lever factor): array}``; ``printed``
        ``{configuration: (frequency, damping)}`` of Table 7.1;
        ``exact_max`` the highest first-mode frequency the exact expansion
        reaches anywhere (Hz); ``holds``: every printed frequency of these
        configurations lies more than half a unit of its last digit above
        ``exact_max``, so no weight of the exact expansion gives it (while
        the state-only regulator reaches above it).
    """
    from . import calibrations

    p = thesis_defaults() if p is None else p
    cal = calibrations.thesis() if cal is None else cal
    log_q = np.arange(-8.0, 4.01, 0.25) if log_q is None else np.asarray(log_q, float)
    freq, damp, printed = {}, {}, {}
    for number in configurations:
        cfg = cal.k1_configuration(number)
        f_key = f"Table 7.1 | config. {number}, 1st flexible mode | ω_i (Hz)"
        d_key = f"Table 7.1 | config. {number}, 1st flexible mode | ξ_i"
        printed[number] = (_printed(f_key), _printed(d_key))
        for factor in lever_factors:
            pz = with_gain_product(cal.gain_product, cal.lever_arm * factor)
            for cand in E71_CANDIDATES:
                freq[cand, number, factor], damp[cand, number, factor] = _locus(
                    p, cfg, pz, cand, log_q)
    pz = cal.piezo()
    open_loop = sd.flexible_modes(sd.plant(p, cal.k1_configuration(3), pz), p)[1]["frequency"]
    exact_max = max(float(v.max()) for (c, _, _), v in freq.items() if c == "exact")
    state_max = min(float(v.max()) for (c, _, _), v in freq.items() if c == "state_only")
    margins = {n: f.thesis - 0.5 * 10.0 ** (-f.decimals) for n, (f, _) in printed.items()}
    holds = all(m > exact_max for m in margins.values()) and state_max > max(
        f.thesis for f, _ in printed.values())
    return {"log_q": log_q, "open_loop": float(open_loop), "frequency": freq,
            "damping": damp, "printed": {n: (f.thesis, d.thesis) for n, (f, d) in printed.items()},
            "exact_max": exact_max, "state_only_max": state_max, "holds": bool(holds)}


#: The outputs K_1 cannot change by the thesis's statement (sections 7.3.1 and
#: 7.4.2): the suspension deflections and forces, rigid-body quantities.
RIGID_OUTPUTS = ("defl_L", "defl_R", "u_L", "u_R")
_RIGID_LABELS = ("Susp. Def. left", "Susp. Def. right", "susp. forces left",
                 "susp. forces right")


def e78_property(p: VehicleParams | None = None, cal=None) -> dict:
    """K_1's effect on the deflections and suspension forces: printed and modelled.

    The thesis states that K_1 acts on the flexible modes only (sections
    7.3.1 and 7.4.2). Its own tables show it with K_rLQG (Tables 7.5-7.6)
    and K_LQG (Table 7.7); Table 7.3 (with K_sky) prints them 5-6 % above
    Table 7.4's G + K_sky row. The model confirms the property for every
    configuration and every K_2.

    Returns
    -------
    dict
        ``printed``: ``{(table pair, configuration or "3", output): relative
        change from the K_2-alone row to the K_1 + K_2 row}``; ``model``:
        ``{(K_2 kind, configuration, output): relative change}``;
        ``model_max`` (the largest model change), ``shown_max`` (the largest
        printed change with K_rLQG and K_LQG), ``sky_min`` (the smallest
        printed change of Table 7.3 against Table 7.4's G + K_sky);
        ``holds``: the model moves none of them by more than half the strict
        rule's 2 %, the tables that show the property move them by at most one
        unit of their last digit, and every Table 7.3 printing is more than
        the strict rule plus the model's largest change away from G + K_sky's.
    """
    from . import calibrations

    p = thesis_defaults() if p is None else p
    cal = calibrations.thesis() if cal is None else cal
    printed, unit_ok = {}, []
    alone = {"sky": ("Table 7.4", "G + K_sky"), "rLQG": ("Table 7.6", "G + K_rLQG"),
             "LQG": ("Table 7.7", "G + K_LQG")}
    combined = {"sky": [("Table 7.3", str(c)) for c in (1, 2, 3, 4)],
                "rLQG": [("Table 7.5", str(c)) for c in (1, 2, 3, 4)],
                "LQG": [("Table 7.7", "G + K_1 + K_LQG")]}
    for k2, rows in combined.items():
        for table, row in rows:
            for out, label in zip(RIGID_OUTPUTS, _RIGID_LABELS):
                a = _printed(f"{alone[k2][0]} | {alone[k2][1]} | {label}")
                b = _printed(f"{table} | {row} | {label}")
                pair = (f"{table} vs {alone[k2][0]}" if table != alone[k2][0]
                        else f"{table}, both rows")
                printed[(pair, row, out, k2)] = b.thesis / a.thesis - 1
                if k2 != "sky":
                    unit_ok.append(abs(b.thesis - a.thesis) <= 10.0 ** (-b.decimals) + 1e-12)
    model = {}
    for k2 in ("sky", "rLQG", "LQG"):
        base = dc.decentralized_rms(p, None, k2)
        for number in (1, 2, 3, 4):
            r = dc.decentralized_rms(p, cal.k1_configuration(number), k2,
                                     cal.k1_weights(number), cal.piezo())
            for out in RIGID_OUTPUTS:
                model[(k2, number, out)] = r[out] / base[out] - 1
    model_max = max(abs(v) for v in model.values())
    shown_max = max(abs(v) for k, v in printed.items() if k[3] != "sky")
    sky_min = min(abs(v) for k, v in printed.items() if k[3] == "sky")
    holds = model_max < 0.01 and all(unit_ok) and sky_min > 0.02 + model_max
    return {"printed": printed, "model": model, "model_max": float(model_max),
            "shown_max": float(shown_max), "sky_min": float(sky_min), "holds": bool(holds)}


#: Proof name (an errata record's ``proof``) -> function.
PROOFS = {"e71_locus": e71_locus, "e78_property": e78_property}


def run(name: str, **kwargs) -> dict:
    """Run the proof ``name`` of :data:`PROOFS` (``KeyError`` naming the known ones)."""
    if name not in PROOFS:
        raise KeyError(f"no proof {name!r}; known: {sorted(PROOFS)}")
    return PROOFS[name](**kwargs)
