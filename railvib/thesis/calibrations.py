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
``hinf_level C_1``,    excess of Table 8.3's H-inf levels      Table 8.3, rows C_1 and C_2, centre
``hinf_level C_2``     over gamma_opt, gamma/gamma_opt - 1     acceleration
=====================  =====================================  ==========================================

Each constant is fitted under readings of the thesis (:data:`FITTED_UNDER`):
an entry that depends on a constant rests on the readings the constant was
fitted under, as well as on its own.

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

*Configuration 1 in chapter 7.* Chapter 7 places configuration 1's sensors
at x_C, x_L, x_R (7.8), not collocated with the actuators as section 5.3.3
and Table 5.1 do (reading E7.7): its K_1 weights are fitted with chapter 7's
placement (:meth:`Calibration.k1_configuration`).

*H-infinity levels.* Table 8.3's controllers sit at a level above the
optimal gamma that the thesis does not print (record E8.6); each row's level
is fitted to its centre acceleration with the central controller. The
constants are the excesses gamma/gamma_opt - 1, so that the scorecard's
relative perturbation moves the level, not gamma itself, by one per cent.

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
from .printed import ch5 as printed_ch5, ch7 as printed_ch7, ch8 as printed_ch8

__all__ = ["Calibration", "CONSTANTS", "FITTED", "FITTED_UNDER", "TABLE_5_1_METHODS", "fit",
           "thesis", "load_or_fit", "spacing_fit", "printed_candidates", "perturbed",
           "k1_configuration", "fitted_under"]

#: Calibrated constants (names used on the scorecard's ``depends_on``).
CONSTANTS = ("gain_product", "centre_spacing", "lever_arm", "q_y[1] centre",
             "q_y[1] sides", "q_y[2]", "q_y[3]", "q_y[4]", "hinf_level C_1", "hinf_level C_2")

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
    "hinf_level C_1": "Table 8.3 | C_1 | Vert. Acce. centre",
    "hinf_level C_2": "Table 8.3 | C_2 | Vert. Acce. centre",
}

#: The readings (errata records) each constant is fitted under, its own and
#: those of the constants its fit uses: the gain product and spacing through
#: Table 5.1's norms (E5.2); the lever arm and weights through the K_1
#: regulator (E7.1), the gain product, and for configuration 1 chapter 7's
#: sensor placement (E7.7); the H-inf levels through Table 8.3's weights
#: (E8.4) and the piezo constants.
FITTED_UNDER = {
    "gain_product": ("E5.2",),
    "centre_spacing": ("E5.2",),
    "lever_arm": ("E5.2", "E7.1"),
    "q_y[1] centre": ("E5.2", "E7.1", "E7.7"),
    "q_y[1] sides": ("E5.2", "E7.1", "E7.7"),
    "q_y[2]": ("E5.2", "E7.1"),
    "q_y[3]": ("E5.2", "E7.1"),
    "q_y[4]": ("E5.2", "E7.1"),
    "hinf_level C_1": ("E5.2", "E7.1", "E8.4"),
    "hinf_level C_2": ("E5.2", "E7.1", "E8.4"),
}

#: How Table 5.1's norms are computed under each candidate of reading E5.2
#: (``method`` of :func:`railvib.actuators.placement.configuration_norms`).
TABLE_5_1_METHODS = ("table", "printed", "gawronski", "exact")


def _printed(key: str):
    for e in printed_ch5.PUBLISHED + printed_ch7.PUBLISHED + printed_ch8.PUBLISHED:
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
    configuration 2, 3, 4), m/s^2; ``hinf_excess`` the levels of Table
    8.3's rows C_1 and C_2 as gamma/gamma_opt - 1; ``table_method`` how
    Table 5.1's norms are computed (:data:`TABLE_5_1_METHODS`, reading E5.2:
    ``"table"`` for the book, the others for its counterfactuals).
    """

    gain_product: float
    centre_spacing: float
    lever_arm: float
    q_y: tuple
    hinf_excess: tuple = (0.01, 0.01)
    table_method: str = "table"

    def piezo(self) -> PiezoParams:
        """Complete piezo constants: Tables B.2-B.3 with d_p and z_s set."""
        return with_gain_product(self.gain_product, self.lever_arm)

    def configurations(self) -> dict:
        """The four configurations of Fig. 5.14 at the printed candidates."""
        return placement.configurations(printed_candidates(), self.centre_spacing)

    def configuration(self, number: int) -> placement.Configuration:
        """Configuration 1-4 as chapter 5 places it (Fig. 5.14, Table 5.1)."""
        return self.configurations()[number]

    def k1_configuration(self, number: int) -> placement.Configuration:
        """Configuration 1-4 as chapter 7 places it for K_1: configuration 1's
        sensors at x_C, x_L, x_R (7.8), reading E7.7; the others as in
        chapter 5."""
        return k1_configuration(self.configurations()[number])

    def hinf_margin(self, with_piezo: bool) -> float:
        """gamma / gamma_opt of Table 8.3's row C_2 (``with_piezo``) or C_1."""
        return 1.0 + self.hinf_excess[1 if with_piezo else 0]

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
        if name in _H_INDEX:
            return self.hinf_excess[_H_INDEX[name]]
        return self.q_y[_Q_INDEX[name]]


_Q_INDEX = {"q_y[1] centre": 0, "q_y[1] sides": 1, "q_y[2]": 2, "q_y[3]": 3, "q_y[4]": 4}
_H_INDEX = {"hinf_level C_1": 0, "hinf_level C_2": 1}


def k1_configuration(config: placement.Configuration) -> placement.Configuration:
    """Chapter 7's placement of a configuration (reading E7.7): configuration
    1's three sensors at the centre and above the bogies, x_C, x_L, x_R (7.8),
    its actuators unchanged; configurations 2-4 as given."""
    if config.number != 1:
        return config
    p = thesis_defaults()
    return placement.Configuration(
        1, config.actuators, (p.centre_position, p.front_position, p.rear_position),
        "actuators at the candidates, sensors at the centre and above the bogies (7.8)")


def perturbed(cal: Calibration, name: str, factor: float) -> Calibration:
    """``cal`` with the constant ``name`` multiplied by ``factor``."""
    if name in ("gain_product", "centre_spacing", "lever_arm"):
        return dataclasses.replace(cal, **{name: getattr(cal, name) * factor})
    if name in _H_INDEX:
        h = list(cal.hinf_excess)
        h[_H_INDEX[name]] *= factor
        return dataclasses.replace(cal, hinf_excess=tuple(h))
    if name not in _Q_INDEX:
        raise KeyError(f"unknown constant {name!r}; known: {CONSTANTS}")
    q = list(cal.q_y)
    q[_Q_INDEX[name]] *= factor
    return dataclasses.replace(cal, q_y=tuple(q))


def _unit_piezo() -> PiezoParams:
    return with_gain_product(1.0, 1.0)


def _table_norms(p, spacing, method="table"):
    cfgs = placement.configurations(printed_candidates(), spacing)
    return placement.configuration_norms(p, _unit_piezo(), cfgs, method)


def spacing_fit(p: VehicleParams, method: str = "table") -> dict:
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
    gain = _fit_gain_product(p, method)

    def entry(s):
        return gain * _table_norms(p, s, method)[4]["hinf"][1]

    def solve(value):
        return float(optimize.brentq(lambda s: entry(s) - value, 1e-3, 1.0, xtol=1e-12))
    half = 0.5 * 10.0 ** (-target.decimals)
    fit_s = solve(target.thesis)
    lo, hi = solve(target.thesis - half), solve(target.thesis + half)
    chosen = PiezoParams().stack_length / 2
    if not lo <= chosen <= hi:
        chosen = fit_s
    return {"fit": fit_s, "interval": (lo, hi), "chosen": chosen}


def _fit_gain_product(p, method="table"):
    """Gain product from configuration 2's first-mode H-inf entry (one pair at
    the centre: independent of the centre spacing)."""
    target = _printed(FITTED["gain_product"])
    any_spacing = PiezoParams().stack_length / 2
    unit = _table_norms(p, any_spacing, method)[2]["hinf"][0]   # per unit gain product
    return target.thesis / unit


def _voltage_target():
    """(configuration number, printed voltage) the lever arm is fitted to."""
    entry = _printed(FITTED["lever_arm"])
    return int(entry.row), entry.thesis


def _damping_target(number):
    if number == 1:
        return (_printed(FITTED["q_y[1] centre"]).thesis, _printed(FITTED["q_y[1] sides"]).thesis)
    return (_printed(FITTED[f"q_y[{number}]"]).thesis,)


def fit(p: VehicleParams, regulator: str = "state_only",
        table_method: str = "table") -> Calibration:
    """Fit every constant of :data:`CONSTANTS` for vehicle parameters ``p``.

    Order: the centre spacing and the gain product (Table 5.1, closed
    forms, its norms computed by ``table_method``), then the lever arm by a
    bracketed root search on the voltage of the configuration named by
    :data:`FITTED` (4), with that configuration's weight refitted to its
    damping at every trial, then the other configurations' weights
    (configuration 1 at chapter 7's placement), then Table 8.3's levels.

    Raises
    ------
    ValueError
        If no lever arm in 0.02-1 m reproduces the voltage, or no level
        reproduces a Table 8.3 centre acceleration.
    """
    if table_method not in TABLE_5_1_METHODS:
        raise ValueError(f"table_method must be one of {TABLE_5_1_METHODS}, got {table_method!r}")
    spacing = spacing_fit(p, table_method)["chosen"]
    gain = _fit_gain_product(p, table_method)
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
    q1 = sd.fit_weight(p, k1_configuration(cfgs[1]), pz, _damping_target(1), regulator)
    q = (q1[0], q1[1]) + tuple(sd.fit_weight(p, cfgs[n], pz, _damping_target(n), regulator)[0]
                               for n in (2, 3, 4))
    levels = tuple(_fit_hinf_excess(p, pz, cfgs[3], on) for on in (False, True))
    return Calibration(gain_product=float(gain), centre_spacing=float(spacing),
                       lever_arm=float(d_p), q_y=tuple(float(v) for v in q),
                       hinf_excess=levels, table_method=table_method)


def _hinf_acc_centre(p, pz, cfg, with_piezo, excess):
    from ..controllers import centralized
    d = centralized.hinf_design(p, centralized.hinf_weights(p), with_piezo, pz, cfg,
                                margin=1.0 + excess)
    return centralized.design_rms(p, d)["acc_C"]


def _fit_hinf_excess(p, pz, cfg, with_piezo) -> float:
    """gamma/gamma_opt - 1 of Table 8.3's row (C_2 ``with_piezo``, else C_1)
    whose central controller gives the printed centre acceleration: a
    bracketed root search on log(excess) over 1e-3..0.2 (the RMS falls as the
    level rises in that range)."""
    target = _printed(FITTED["hinf_level C_2" if with_piezo else "hinf_level C_1"]).thesis
    g = lambda le: math.log(_hinf_acc_centre(p, pz, cfg, with_piezo, math.exp(le)) / target)
    grid = np.log(np.geomspace(1e-3, 0.2, 12))
    vals = [g(x) for x in grid]
    for a, b, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
        if fa * fb <= 0:
            return float(math.exp(optimize.brentq(g, a, b, xtol=1e-12, rtol=1e-12)))
    raise ValueError(f"no H-inf level between 1.001 and 1.2 gamma_opt reproduces {target} %g "
                     f"({'C_2' if with_piezo else 'C_1'})")


def fitted_under(constants) -> list[str]:
    """The readings the given constants were fitted under (:data:`FITTED_UNDER`),
    sorted, each once."""
    return sorted({r for c in constants for r in FITTED_UNDER.get(c, ())})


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
                               q_y=tuple(float(v) for v in stored["q_y"]),
                               hinf_excess=tuple(float(v) for v in stored["hinf_excess"]),
                               table_method=str(stored["table_method"]))
        except (KeyError, TypeError, ValueError):
            pass
    cal = fit(thesis_defaults())
    cache.store("calibration", dataclasses.asdict(cal))
    return cal
