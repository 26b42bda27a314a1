"""Chapter 8's leads: what the printed Tables 8.3 and 8.4 leave open.

None changes how the scorecard computes an entry (``railvib.thesis.ch8``
does); the chapter shows what each lead finds.

* Table 8.3 (readings E8.4, E8.6): the H-infinity controllers are not
  unique. :data:`HINF_WEIGHT_SETS` holds the two printed weight sets,
  :func:`hinf_rms` the RMS of a row for a weight set, a level (a multiple
  of the optimal gamma) and a route (the central controller or the thesis's
  LMI route), :func:`hinf_route_design` its design and
  :func:`hinf_route_spread` how far the rows move between them.
* Tables 8.1-8.2's suspension forces (above the print while the
  accelerations and deflections agree): :func:`h2_force_trials` recomputes
  Table 8.1's row without piezo under each change tried, none of which
  moves the forces alone.
* Table 8.4's misses (the "without piezo" row): record length as the
  explanation. The thesis's numbers may be RMS values of short time
  records, not stationary values; :func:`record_rms_distribution` gives the
  distribution of record RMS over seeds and lengths beside the printed row.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ...controllers import centralized, mpc
from ...params import VehicleParams
from ..ch8 import mpc_gain, study, table_8_4
from ..printed.ch8 import PUBLISHED

__all__ = ["HINF_WEIGHT_SETS", "hinf_rms", "hinf_route_design", "hinf_route_spread",
           "record_rms_distribution", "h2_force_trials", "H2_FORCE_TRIALS"]


# ---------------------------------------------------------------------------
# Tables 8.1-8.2: the H2 designs' suspension forces
# ---------------------------------------------------------------------------

#: The changes tried on Table 8.1's design without piezo, label -> keyword
#: arguments of :func:`railvib.controllers.centralized.constant_weights` as
#: factors on the printed values (``W``: design track intensity, ``V``:
#: accelerometer noise, ``R_force``: the two force gains of (8.21)), or
#: ``band`` (Hz): the RMS integrated from the spectra up to that frequency
#: only, the book's design kept.
H2_FORCE_TRIALS = {"as printed": {}, "W x 0.5": {"W": 0.5}, "W x 2": {"W": 2.0},
                   "V x 0.1": {"V": 0.1}, "V x 10": {"V": 10.0},
                   "force gains x 0.9": {"R_force": 0.9}, "force gains x 1.1": {"R_force": 1.1},
                   "spectra up to 10 Hz": {"band": 10.0}, "spectra up to 20 Hz": {"band": 20.0}}


def h2_force_trials(p: VehicleParams, cal, trials: dict | None = None):
    """Table 8.1's row without piezo under each change of :data:`H2_FORCE_TRIALS`.

    Returns a DataFrame, index the trial labels, columns the relative
    deviation from the print (per cent) of the three accelerations and the
    two suspension forces: a change that explains the forces' miss would
    move the forces to the print and leave the accelerations there.
    """
    import pandas as pd

    from ... import assess
    from ..printed.ch8 import PUBLISHED as P8

    trials = H2_FORCE_TRIALS if trials is None else trials
    outs = ["acc_C", "acc_L", "acc_R", "u_L", "u_R"]
    printed = {e.quantity.output: e.thesis for e in P8
               if e.quantity.table == "8.1" and not e.quantity.with_piezo}
    pz, cfg = study(cal)
    W0 = centralized.design_track_intensity(p)
    rows = {}
    for label, t in trials.items():
        kw = {}
        if "W" in t:
            kw["W"] = W0 * t["W"]
        if "V" in t:
            kw["V"] = centralized.ACCELEROMETER_NOISE_INTENSITY * t["V"]
        if "R_force" in t:
            R = list(centralized.R_GAINS)
            R[0] *= t["R_force"]
            R[1] *= t["R_force"]
            kw["R"] = R
        d = centralized.h2_design(p, centralized.constant_weights(p, **kw), False, pz, cfg)
        if "band" in t:
            cl = centralized.centralized_loop(d.vehicle, d.controller)
            f = np.linspace(0.0, t["band"], 4001)[1:]
            S = assess.psd(cl, p, f, outs)
            r = assess.to_display({o: float(np.sqrt(np.trapezoid(S[o], f))) for o in outs})
        else:
            r = centralized.design_rms(p, d)
        rows[label] = {o: 100 * (r[o] / printed[o] - 1) for o in outs}
    return pd.DataFrame(rows).T


# ---------------------------------------------------------------------------
# Table 8.3: LMI against central controller, two printed weight sets
# ---------------------------------------------------------------------------

#: The two printed H-infinity weight sets of section 8.4.1 (reading E8.4), the
#: caption of Fig. 8.17 (used by the scorecard) and the text (which gives no
#: k_z2; the caption's is used).
HINF_WEIGHT_SETS = {"caption (Fig. 8.17)": centralized.HINF_CAPTION,
                    "text (section 8.4.1)": centralized.HINF_TEXT}


@lru_cache(maxsize=None)
def _hinf(p: VehicleParams, pz, cfg, with_piezo: bool, margin: float, route: str, weights: str):
    w = centralized.hinf_weights(p, **HINF_WEIGHT_SETS[weights])
    central = centralized.hinf_design(p, w, with_piezo, pz, cfg, margin=margin)
    if route == "central":
        return central
    if route != "lmi":
        raise ValueError(f"route must be 'central' or 'lmi', got {route!r}")
    return centralized.hinf_lmi_design(p, w, with_piezo, pz, cfg,
                                       gamma=margin * central.gamma_opt)


def hinf_route_design(p: VehicleParams, cal, with_piezo: bool, margin: float = 1.01,
                      route: str = "central", weights: str = "caption (Fig. 8.17)"):
    """The :class:`~railvib.controllers.design.Design` behind
    :func:`hinf_rms` (same arguments; cached)."""
    return _hinf(p, *study(cal), bool(with_piezo), float(margin), route, weights)


def hinf_rms(p: VehicleParams, cal, with_piezo: bool, margin: float = 1.01,
             route: str = "central", weights: str = "caption (Fig. 8.17)") -> dict:
    """RMS (tables' units) of one Table 8.3 row, ``C_1`` (``with_piezo``
    False) or ``C_2``, with the controller at ``margin`` times the optimal
    level gamma_opt of the Riccati bisection.

    ``route="central"``: the central controller
    (:func:`railvib.controllers.centralized.hinf_synthesis`, from the
    Riccati solutions; what the scorecard uses); ``"lmi"``: the LMI
    controller at the same level
    (:func:`railvib.controllers.centralized.hinf_lmi_design`, one LMI solve,
    cached for the session only). Both are checked by their closed-loop
    H-infinity norm against the level; ``ArithmeticError`` if that fails.
    ``weights`` names a set of :data:`HINF_WEIGHT_SETS`. The optimal level
    gamma_opt is :func:`railvib.controllers.centralized.hinf_gamma_opt`
    (Riccati existence conditions).
    """
    return centralized.design_rms(p, hinf_route_design(p, cal, with_piezo, margin, route,
                                                       weights))


def hinf_route_spread(values: dict) -> dict:
    """``{output: (max - min) / min}`` over several RMS dicts ``{label: {output: RMS}}``:
    how much the Table 8.3 numbers move between sub-optimal controllers."""
    outs = [o for o in next(iter(values.values())) if all(o in v for v in values.values())]
    return {o: max(v[o] for v in values.values()) / min(v[o] for v in values.values()) - 1
            for o in outs}


# ---------------------------------------------------------------------------
# Table 8.4: record length
# ---------------------------------------------------------------------------

def record_rms_distribution(p: VehicleParams, cal, lengths=(5, 10, 20), seeds=range(100),
                            with_piezo: bool = True, n_modes: int = 2) -> dict:
    """Table 8.4 as the thesis computed it: RMS of finite time records.

    The fixed-gain sampled loop of ``railvib.thesis.ch8.table_8_4`` is run from rest
    (x0 = 0, (8.53)) on the seeded random track (:func:`railvib.controllers.mpc.simulate_fixed`,
    one run per seed, as long as the longest record) and each signal's RMS is
    taken over the first ``L`` s for every ``L`` in ``lengths`` (no settling
    time discarded, as a record that starts at x0 = 0).

    Returns a dict with
    ``records``: ``{L: {name: array (n_seeds,)}}`` record RMS (%g, mm, kN, V);
    ``stationary``: ``{name: RMS}`` the exact covariance value
    (``railvib.thesis.ch8.table_8_4``);
    ``printed``: ``{name: value}`` the Table 8.4 row as printed;
    ``percentile``: ``{L: {name: %}}`` the share of records (%) whose RMS is
    below the printed value (0 or 100: outside every simulated record);
    ``lengths``, ``seeds``, ``row``.
    Raises ValueError for empty or non-positive ``lengths`` or empty ``seeds``.
    """
    lengths = tuple(float(L) for L in lengths)
    seeds = tuple(int(s) for s in seeds)
    if not lengths or not all(L > 0 for L in lengths):
        raise ValueError(f"lengths must be positive durations, got {lengths!r}")
    if not seeds:
        raise ValueError("seeds must not be empty")
    lmi, F = mpc_gain(p, cal, bool(with_piezo), n_modes)
    names = mpc.MPC_OUTPUTS + list(lmi.plant.inputs)
    n_len = [int(round(L / lmi.plant.Ts)) for L in lengths]
    sq = {L: {nm: np.empty(len(seeds)) for nm in names} for L in lengths}
    for j, seed in enumerate(seeds):
        run = mpc.simulate_fixed(lmi, F, p, max(lengths), seed=seed)
        for L, n in zip(lengths, n_len):
            for nm in names:
                sq[L][nm][j] = np.sqrt(np.mean(run[nm][:n] ** 2))
    scale = mpc.to_display({nm: 1.0 for nm in names})
    records = {L: {nm: sq[L][nm] * scale[nm] for nm in names} for L in lengths}
    row = "with piezo" if with_piezo else "without piezo"
    stationary = table_8_4(p, cal, n_modes)[row] if n_modes == 2 else \
        mpc.sampled_rms(lmi, F, p)
    printed = {e.quantity.output: e.thesis for e in PUBLISHED
               if e.quantity.table == "8.4" and e.quantity.with_piezo == bool(with_piezo)}
    percentile = {L: {nm: 100.0 * float(np.mean(records[L][nm] < printed[nm]))
                      for nm in names if nm in printed} for L in lengths}
    return {"records": records, "stationary": {nm: stationary[nm] for nm in names},
            "printed": printed, "percentile": percentile, "lengths": lengths,
            "seeds": seeds, "row": row}
