"""Every constant the thesis does not print, fitted to the thesis's own numbers.

Eight constants enter the book's computations without being printed. Each is
fitted here to one printed entry (that entry is then ``fitted`` on the
scorecard, shown but not counted as a prediction), by the physics and
controller functions of the lower layers; nothing below this layer holds a
calibrated value.

=====================  =====================================  ==========================================
constant               what it is                              fitted to
=====================  =====================================  ==========================================
``gain_product``       K_a K_s / C_p of the piezo pair (N m)   Table 5.1, configuration 2, H-inf q1
``centre_spacing``     spacing of the three mounting           Table 5.1, configuration 4, H-inf q2
                       positions of configurations 3-4 (m)
``lever_arm``          d_p of (5.18) (m); z_s follows          Table 7.2, configuration 4, voltage A1
                       from ``gain_product``
``q_y[1] centre``,     K_1 weights of configuration 1          Table 7.1, configuration 1, damping of
``q_y[1] sides``       (m/s^2)                                 modes 1 and 2
``q_y[2]`` ...         K_1 weight of configurations 2, 3, 4    Table 7.1, damping of mode 1
``q_y[4]``
=====================  =====================================  ==========================================

Notes
-----
*Gain product.* Every Table 5.1 entry is linear in K_a K_s / C_p (5.37),
(5.39), so one entry fixes it; the other eleven are predictions.

*Centre spacing.* Only configuration 4's second-mode entries depend on it
(they grow with the square of the spacing, the centre being a node of mode
2). The fit gives one spacing; the printed one-digit value allows an
interval. The book uses half the stack length (adjacent half-stacks), a
round value inside that interval, and reports the exact fit beside it
(:func:`spacing_fit`).

*Lever arm and weights.* The structural-damping regulator depends on
K_a^2 / q_y^2, its Kalman filter on the sensor constant (which, at a fixed
gain product, is inversely proportional to d_p): the damping ratios and the
voltage level fix q_y and d_p separately. The weights are refitted at every
trial lever arm (:func:`fit`).

Examples
--------
>>> from railvib.thesis import calibrations
>>> cal = calibrations.thesis()          # fitted once per process (or read from the cache)
>>> cal.piezo().is_complete
True
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy import optimize

from ..actuators import placement
from ..actuators.piezo import PiezoParams, with_gain_product
from ..controllers import structural_damping as sd
from ..params import VehicleParams, thesis_defaults
from .printed import ch5 as printed_ch5, ch7 as printed_ch7

__all__ = ["Calibration", "CONSTANTS", "FITTED", "fit", "thesis", "load_or_fit", "spacing_fit",
           "printed_candidates", "perturbed"]

#: Calibrated constants (names used on the scorecard's ``depends_on``).
CONSTANTS = ("gain_product", "centre_spacing", "lever_arm", "q_y[1] centre",
             "q_y[1] sides", "q_y[2]", "q_y[3]", "q_y[4]")

#: The printed entry each constant is fitted to (keys of
#: :class:`~railvib.thesis.printed.Published`).
FITTED = {
    "gain_product": "Table 5.1 | config. 2 | Hinf norm q1",
    "centre_spacing": "Table 5.1 | config. 4 | Hinf norm q2",
    # configuration 4, not 3: Table 7.2's configuration-3 voltages are printed
    # with other values in Tables 7.4 and 7.6 (erratum E7.4)
    "lever_arm": "Table 7.2 | 4 | Piezo Act. Voltages A1",
    "q_y[1] centre": "Table 7.1 | config. 1, 1st flexible mode | ξ_i",
    "q_y[1] sides": "Table 7.1 | config. 1, 2nd flexible mode | ξ_i",
    "q_y[2]": "Table 7.1 | config. 2, 1st flexible mode | ξ_i",
    "q_y[3]": "Table 7.1 | config. 3, 1st flexible mode | ξ_i",
    "q_y[4]": "Table 7.1 | config. 4, 1st flexible mode | ξ_i",
}


def _printed(key: str):
    for e in printed_ch5.PUBLISHED + printed_ch7.PUBLISHED:
        if e.key == key:
            return e
    raise KeyError(key)


def printed_candidates() -> tuple:
    """Candidate positions printed in section 5.3.3 (m): mode 1, then mode 2.

    The configurations of Fig. 5.14 are defined at these printed positions.
    """
    return tuple(e.thesis for e in printed_ch5.PUBLISHED
                 if e.table == printed_ch5.CANDIDATES_TABLE)


@dataclass(frozen=True)
class Calibration:
    """The calibrated constants (SI) and what follows from them.

    ``q_y`` holds (configuration 1 centre, configuration 1 sides,
    configuration 2, 3, 4), m/s^2.
    """

    gain_product: float
    centre_spacing: float
    lever_arm: float
    q_y: tuple

    def piezo(self) -> PiezoParams:
        """Complete piezo constants: Tables B.2-B.3 with d_p and z_s set."""
        return with_gain_product(self.gain_product, self.lever_arm)

    def configurations(self) -> dict:
        """The four configurations of Fig. 5.14 at the printed candidates."""
        return placement.configurations(printed_candidates(), self.centre_spacing)

    def configuration(self, number: int) -> placement.Configuration:
        """Configuration 1-4."""
        return self.configurations()[number]

    def k1_weights(self, number: int) -> tuple:
        """q_y of configuration ``number`` for
        :func:`railvib.controllers.structural_damping.structural_damping`."""
        if number == 1:
            return (self.q_y[0], self.q_y[1], self.q_y[1])
        if number in (2, 3, 4):
            return (self.q_y[number],)
        raise ValueError(f"configuration must be 1, 2, 3 or 4, got {number!r}")

    def value(self, name: str) -> float:
        """Value of the constant ``name`` of :data:`CONSTANTS`."""
        if name in ("gain_product", "centre_spacing", "lever_arm"):
            return getattr(self, name)
        return self.q_y[_Q_INDEX[name]]


_Q_INDEX = {"q_y[1] centre": 0, "q_y[1] sides": 1, "q_y[2]": 2, "q_y[3]": 3, "q_y[4]": 4}


def perturbed(cal: Calibration, name: str, factor: float) -> Calibration:
    """``cal`` with the constant ``name`` multiplied by ``factor``."""
    if name in ("gain_product", "centre_spacing", "lever_arm"):
        return dataclasses.replace(cal, **{name: getattr(cal, name) * factor})
    if name not in _Q_INDEX:
        raise KeyError(f"unknown constant {name!r}; known: {CONSTANTS}")
    q = list(cal.q_y)
    q[_Q_INDEX[name]] *= factor
    return dataclasses.replace(cal, q_y=tuple(q))


def _unit_piezo() -> PiezoParams:
    return with_gain_product(1.0, 1.0)


def _table_norms(p, spacing):
    cfgs = placement.configurations(printed_candidates(), spacing)
    return placement.configuration_norms(p, _unit_piezo(), cfgs, "table")


def spacing_fit(p: VehicleParams) -> dict:
    """The centre spacing from configuration 4's second-mode H-inf entry.

    The gain product is fitted first (configuration 2 does not depend on the
    spacing); the spacing is then the one at which configuration 4's entry
    equals its printed value, and the interval the spacings whose entry rounds
    to the print. No other entry is used.

    Returns
    -------
    dict
        ``{"fit": m, "interval": (lo, hi), "chosen": m}``: the fitted
        spacing, the interval, and the one used (half the stack length if it
        lies in the interval, else the fit).
    """
    target = _printed(FITTED["centre_spacing"])
    gain = _fit_gain_product(p)

    def entry(s):
        return gain * _table_norms(p, s)[4]["hinf"][1]

    def solve(value):
        return float(optimize.brentq(lambda s: entry(s) - value, 1e-3, 1.0, xtol=1e-12))
    half = 0.5 * 10.0 ** (-target.decimals)
    fit_s = solve(target.thesis)
    lo, hi = solve(target.thesis - half), solve(target.thesis + half)
    chosen = PiezoParams().stack_length / 2
    if not lo <= chosen <= hi:
        chosen = fit_s
    return {"fit": fit_s, "interval": (lo, hi), "chosen": chosen}


def _fit_gain_product(p):
    """Gain product from configuration 2's first-mode H-inf entry (one pair at
    the centre: independent of the centre spacing)."""
    target = _printed(FITTED["gain_product"])
    any_spacing = PiezoParams().stack_length / 2
    unit = _table_norms(p, any_spacing)[2]["hinf"][0]       # per unit gain product
    return target.thesis / unit


def _voltage_target():
    """(configuration number, printed voltage) the lever arm is fitted to."""
    entry = _printed(FITTED["lever_arm"])
    return int(entry.row), entry.thesis


def _damping_target(number):
    if number == 1:
        return (_printed(FITTED["q_y[1] centre"]).thesis, _printed(FITTED["q_y[1] sides"]).thesis)
    return (_printed(FITTED[f"q_y[{number}]"]).thesis,)


def fit(p: VehicleParams, regulator: str = "state_only") -> Calibration:
    """Fit every constant of :data:`CONSTANTS` for vehicle parameters ``p``.

    Order: the centre spacing and the gain product (Table 5.1, closed
    forms), then the lever arm by a bracketed root search on the
    voltage of the configuration named by :data:`FITTED` (4), with that
    configuration's weight refitted to its damping at every trial, then the
    other configurations' weights.

    Raises
    ------
    ValueError
        If no lever arm in 0.02-1 m reproduces the voltage.
    """
    spacing = spacing_fit(p)["chosen"]
    gain = _fit_gain_product(p)
    cfgs = placement.configurations(printed_candidates(), spacing)
    number, target_v = _voltage_target()
    cfg = cfgs[number]

    def volt(d_p):
        pz = with_gain_product(gain, d_p)
        q = sd.fit_weight(p, cfg, pz, _damping_target(number), regulator)
        cl = sd.close_k1(p, cfg, sd.structural_damping(p, cfg, q, pz, regulator), pz)
        return sd.voltage_rms(cl, p)["V_1"]

    g = lambda ld: math.log(volt(math.exp(ld)) / target_v)
    prev = None
    for ld in np.log(np.geomspace(0.02, 1.0, 9)):
        try:
            val = g(ld)
        except ValueError:
            prev = None
            continue
        if prev is not None and prev[1] * val <= 0:
            break
        prev = (ld, val)
    else:
        raise ValueError("no lever arm in 0.02-1 m reproduces the Table 7.2 voltage")
    # tight: chapter 8's H-infinity accelerations amplify a change of d_p about 50x
    d_p = math.exp(optimize.brentq(g, prev[0], ld, xtol=1e-12, rtol=1e-12))
    pz = with_gain_product(gain, d_p)
    q1 = sd.fit_weight(p, cfgs[1], pz, _damping_target(1), regulator)
    q = (q1[0], q1[1]) + tuple(sd.fit_weight(p, cfgs[n], pz, _damping_target(n), regulator)[0]
                               for n in (2, 3, 4))
    return Calibration(gain_product=float(gain), centre_spacing=float(spacing),
                       lever_arm=float(d_p), q_y=tuple(float(v) for v in q))


@lru_cache(maxsize=None)
def thesis() -> Calibration:
    """:func:`fit` at the thesis's parameters: the book's constants.

    Cached in the process and on disk (:mod:`railvib.thesis.cache`, keyed by
    the package's source), so that only the first process after a code
    change pays for the fit; ``tests/test_scorecard.py`` refits and compares.
    """
    return load_or_fit()


def load_or_fit() -> Calibration:
    """The thesis calibration from the disk cache, or fitted (and stored) if absent."""
    from . import cache

    stored = cache.load("calibration")
    if stored is not None:
        try:
            return Calibration(gain_product=float(stored["gain_product"]),
                               centre_spacing=float(stored["centre_spacing"]),
                               lever_arm=float(stored["lever_arm"]),
                               q_y=tuple(float(v) for v in stored["q_y"]))
        except (KeyError, TypeError, ValueError):
            pass
    cal = fit(thesis_defaults())
    cache.store("calibration", dataclasses.asdict(cal))
    return cal
