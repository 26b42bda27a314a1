"""Electro-servo hydraulic actuator and its inner force loop (thesis section 5.1).

The secondary-suspension actuator is a torque-motor-driven spool valve feeding
a double-acting cylinder. Linearised about an operating point it is a
four-state system:

    spool (5.11)   m_s x_v'' + c_s x_v' + k_s x_v = k_i i
    annulus (a)    p_a' = beta / V_a * ( a_a v - k_q1 x_v - k_c1 p_a )
    bore    (b)    p_b' = beta / V_b * ( k_q2 x_v + k_c2 p_b - a_b v )
    force   (5.12) F    = a_b p_b - a_a p_a - c_act v

with ``v`` the extension velocity of the ram and every symbol a small
deviation from the operating point. The flow coefficients are those of
Appendix B, Table B.1, used with their printed signs as the partial
derivatives they are named after:

* ``k_q1 = dQa/dxv > 0`` and ``k_c1 = dQa/dpa > 0``, where ``Qa`` is the flow
  *leaving* the annulus chamber through the valve (thesis (5.2): it grows
  with the annulus pressure);
* ``k_q2 = dQb/dxv > 0`` and ``k_c2 = dQb/dpb < 0``, where ``Qb`` is the flow
  *entering* the bore chamber from the supply (thesis (5.1): it shrinks as
  the bore pressure approaches the supply pressure).

With these signs both chamber pressures relax with stable time constants
``V_a / (beta k_c1)`` and ``V_b / (beta |k_c2|)`` (poles near -551 and
-294 rad/s), which is what a real valve/cylinder pair does.

Sign convention (used for every signal in this module)
------------------------------------------------------
Positive ``current`` moves the spool so that the bore is connected to the
supply and the annulus to the tank. Positive ``force`` pushes the two ends of
the actuator apart (extension). Positive ``ext_vel`` is the actuator getting
longer. Hence the ram damping appears as ``-c_act * ext_vel`` in the force,
and a positive extension velocity raises the annulus pressure (its volume
shrinks) and lowers the bore pressure (its volume grows).

How the printed state-space model (5.13) differs
------------------------------------------------
(5.13) uses a single piston area ``A`` on both sides (so ``F = A (P2 - P1)``
and both chambers are fed ``A v``), whereas Table B.1 lists a distinct
annulus area ``a_a`` and bore area ``a_b``; this module uses both, as a
double-acting single-rod cylinder has them. Two further differences are
errors in the print, not simplifications (see :func:`actuator_as_printed`):

1. (5.3) subtracts ``k_c1 dP1`` although ``k_c1`` is defined as the positive
   derivative of (5.2); carried through (5.9) into (5.13) this puts
   ``+beta k_c1 / V1`` on the diagonal, an unstable annulus pole at
   about +551 rad/s.
2. In the fourth row of the matrix in (5.13) the term ``beta k_c2 / V2``
   stands in the ``P1`` column instead of the ``P2`` column, which turns the
   bore pressure into a pure integrator.

With the printed model the lead-lag compensator (5.14) gives an *unstable*
closed loop; with the model above it gives margins and a bandwidth close to
the published ones (compared on the scorecard, ``railvib.thesis.ch5``).

Inner force loop
----------------
The compensator (5.14) is a lead network (ratio 3282.1, time constant
3.3311e-7 s) in series with a lag network (zero time constant 0.0089 s, ratio
462.38). The thesis prints no separate gain; the printed transfer function is
therefore read as having a gain of 1 A per N of force error. Nothing in this
module is calibrated: every constant comes from (5.14) or Table B.1.

The compensator has no integrator, so the force loop has a small static
error: the DC gain from demand to force is ``L0 / (1 + L0)`` with ``L0``
about 2.75e3 (0.99964).

Inputs, outputs and parameters are SI (A, m/s, N, Pa, m, s); only the
actuator's internal states are scaled (micrometres, mm/s, MPa) to keep the
matrices well conditioned, see ``ACTUATOR_STATES``. Frequencies are returned
in Hz, poles in rad/s.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import NamedTuple, Sequence

import control as ct
import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq

__all__ = [
    "HydraulicParams",
    "hydraulic_defaults",
    "actuator",
    "actuator_as_printed",
    "compensator",
    "loop_transfer",
    "closed_loop_actuator",
    "UncompensatedLoop",
    "uncompensated_loop",
    "Margins",
    "margins",
    "closed_loop_bandwidth",
    "ForceFollowing",
    "DisturbanceRejection",
    "force_following",
    "disturbance_rejection",
]

# --------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------

# Fields that must be strictly positive, and those that must be non-negative.
_POSITIVE = (
    "spool_mass",
    "spool_stiffness",
    "torque_motor_gain",
    "supply_pressure",
    "flow_gain_annulus",
    "flow_gain_bore",
    "bulk_modulus",
    "volume_annulus",
    "volume_bore",
    "area_annulus",
    "area_bore",
)
_NON_NEGATIVE = ("spool_damping", "ram_damping", "pressure_flow_annulus")
_NON_POSITIVE = ("pressure_flow_bore",)


@dataclass(frozen=True)
class HydraulicParams:
    """Linearised electro-servo hydraulic actuator data, SI units.

    All defaults are Appendix B, Table B.1 of the thesis (which quotes
    Pratt 1996). Subscript ``a`` / ``1`` is the annulus (rod) side, ``b`` /
    ``2`` the bore (full-area) side.

    Raises
    ------
    ValueError
        If a value is not a finite real number, if a mass, stiffness, gain,
        pressure, area, volume or the bulk modulus is not positive, if a
        damping is negative, or if a pressure-flow coefficient has the sign
        that would make its chamber unstable (see the module docstring). The
        message names the offending field.
    """

    # m_s, spool mass [kg] -- Table B.1
    spool_mass: float = 0.075
    # k_s, spool centring-spring stiffness [N/m] -- Table B.1
    spool_stiffness: float = 185000.0
    # c_s, spool damping [N s/m] -- Table B.1
    spool_damping: float = 471.0
    # k_i, torque-motor gain [N/A] -- Table B.1 (printed unit "Nm/A"; in
    # (5.11) it multiplies a current to give a force on the spool, so N/A)
    torque_motor_gain: float = 142.0
    # p_s, oil supply pressure [Pa] -- Table B.1. Only fixes the operating
    # point at which the coefficients below were linearised; it does not
    # appear in the linear model.
    supply_pressure: float = 2.0e7
    # k_q1 = dQa/dxv ("dqaddxv"), annulus flow gain [m^2/s] -- Table B.1
    flow_gain_annulus: float = 0.00935
    # k_q2 = dQb/dxv ("dqbddxv"), bore flow gain [m^2/s] -- Table B.1
    flow_gain_bore: float = 0.01218
    # k_c1 = dQa/dpa ("dqaddpa"), annulus pressure-flow coefficient
    # [m^3/(s Pa)] -- Table B.1; Qa is the flow leaving the annulus, so > 0
    pressure_flow_annulus: float = 2.022e-12
    # k_c2 = dQb/dpb ("dqbddpb"), bore pressure-flow coefficient
    # [m^3/(s Pa)] -- Table B.1; Qb is the flow entering the bore, so < 0
    pressure_flow_bore: float = -1.9232e-12
    # beta, oil bulk modulus [Pa] -- Table B.1 (listed as "oil
    # compressibility", but the value and its use in (5.5)-(5.6) are those
    # of a bulk modulus)
    bulk_modulus: float = 1.38e9
    # V_a, annulus chamber oil volume at the operating point [m^3] -- Table B.1
    volume_annulus: float = 5.063e-6
    # V_b, bore chamber oil volume at the operating point [m^3] -- Table B.1
    volume_bore: float = 9.039e-6
    # a_a, annulus-side piston area [m^2] -- Table B.1
    area_annulus: float = 2.25e-4
    # a_b, bore-side piston area [m^2] -- Table B.1
    area_bore: float = 4.02e-4
    # c_act, ram damping [N s/m] -- Table B.1 (symbol c_d there; c_act in
    # (5.12))
    ram_damping: float = 1.2e3

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(
                value, (int, float, np.integer, np.floating)
            ):
                raise ValueError(
                    f"HydraulicParams.{f.name} must be a real number, got {value!r}"
                )
            if not math.isfinite(float(value)):
                raise ValueError(f"HydraulicParams.{f.name} must be finite, got {value!r}")
            object.__setattr__(self, f.name, float(value))
        for name in _POSITIVE:
            if getattr(self, name) <= 0.0:
                raise ValueError(
                    f"HydraulicParams.{name} must be positive, got {getattr(self, name)!r}"
                )
        for name in _NON_NEGATIVE:
            if getattr(self, name) < 0.0:
                raise ValueError(
                    f"HydraulicParams.{name} must be non-negative, got {getattr(self, name)!r}"
                    + (
                        " (dQa/dpa of the flow leaving the annulus; a negative value "
                        "makes the annulus pressure unstable)"
                        if name == "pressure_flow_annulus"
                        else ""
                    )
                )
        for name in _NON_POSITIVE:
            if getattr(self, name) > 0.0:
                raise ValueError(
                    f"HydraulicParams.{name} must be non-positive, got {getattr(self, name)!r}"
                    " (dQb/dpb of the flow entering the bore; a positive value makes the"
                    " bore pressure unstable)"
                )


def hydraulic_defaults() -> HydraulicParams:
    """Table B.1 actuator parameters as a :class:`HydraulicParams`."""
    return HydraulicParams()


def _check_params(hp: HydraulicParams | None) -> HydraulicParams:
    if hp is None:
        return hydraulic_defaults()
    if not isinstance(hp, HydraulicParams):
        raise TypeError(f"expected HydraulicParams or None, got {type(hp).__name__}")
    return hp


# --------------------------------------------------------------------------
# Plant and compensator
# --------------------------------------------------------------------------

#: Actuator state names. The states are scaled to engineering units (spool
#: displacement in micrometres, spool velocity in mm/s, chamber pressures in
#: MPa) so that the state matrix is well conditioned: in pure SI its entries
#: span 17 orders of magnitude, and polynomial-based tools such as
#: :func:`control.stability_margins` then return wrong margins. Inputs and
#: outputs are SI regardless.
ACTUATOR_STATES = ("x_v_um", "v_v_mm_s", "p_a_MPa", "p_b_MPa")
_STATE_UNITS = np.array([1e-6, 1e-3, 1e6, 1e6])  # SI value of one state unit


def _scaled_ss(A, B, C, D, inputs, outputs, states, name):
    """StateSpace of the SI model x' = Ax + Bu, y = Cx + Du expressed in the
    scaled state z = x / _STATE_UNITS."""
    S = _STATE_UNITS
    return ct.ss(A * S[None, :] / S[:, None], B / S[:, None], C * S[None, :], D,
                 inputs=inputs, outputs=outputs, states=states, name=name)


def actuator(hp: HydraulicParams | None = None, *, name: str = "actuator") -> ct.StateSpace:
    """Linearised spool valve + double-acting cylinder, two areas.

    Parameters
    ----------
    hp : HydraulicParams, optional
        Actuator data; Table B.1 values if omitted.
    name : str
        System name (used by :func:`control.interconnect`).

    Returns
    -------
    control.StateSpace
        4 states, 2 inputs, 1 output.

        * states ``x_v_um`` spool displacement [um], ``v_v_mm_s`` spool
          velocity [mm/s], ``p_a_MPa`` annulus pressure [MPa], ``p_b_MPa``
          bore pressure [MPa] (deviations from the operating point; scaled
          units for numerical conditioning, see ``ACTUATOR_STATES``);
        * inputs ``current`` torque-motor current [A] and ``ext_vel``
          extension velocity of the actuator [m/s];
        * output ``force`` [N], positive in extension.

    The equations are listed in the module docstring.
    """
    hp = _check_params(hp)
    ms, ks, cs, ki = hp.spool_mass, hp.spool_stiffness, hp.spool_damping, hp.torque_motor_gain
    beta = hp.bulk_modulus
    ga, gb = beta / hp.volume_annulus, beta / hp.volume_bore
    aa, ab = hp.area_annulus, hp.area_bore
    A = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-ks / ms, -cs / ms, 0.0, 0.0],
            [-ga * hp.flow_gain_annulus, 0.0, -ga * hp.pressure_flow_annulus, 0.0],
            [gb * hp.flow_gain_bore, 0.0, 0.0, gb * hp.pressure_flow_bore],
        ]
    )
    B = np.array([[0.0, 0.0], [ki / ms, 0.0], [0.0, ga * aa], [0.0, -gb * ab]])
    C = np.array([[0.0, 0.0, -aa, ab]])
    D = np.array([[0.0, -hp.ram_damping]])
    return _scaled_ss(A, B, C, D, ["current", "ext_vel"], ["force"],
                      list(ACTUATOR_STATES), name)


def actuator_as_printed(
    hp: HydraulicParams | None = None,
    area: float | None = None,
    *,
    name: str = "actuator_printed",
) -> ct.StateSpace:
    """The state-space model (5.13) exactly as printed, for comparison only.

    Reproduces the printed matrices entry by entry: one piston area ``area``
    on both sides, ``+beta k_c1 / V_1`` on the annulus diagonal and
    ``beta k_c2 / V_2`` in the ``P1`` column of the bore row. It is kept so
    the errata can be demonstrated (with (5.14) it gives an unstable closed
    loop); use :func:`actuator` for any analysis.

    Parameters
    ----------
    hp : HydraulicParams, optional
        Table B.1 values if omitted.
    area : float, optional
        The single area ``A`` of (5.13) [m^2]; the thesis does not say which
        Table B.1 area it is, so the bore area ``a_b`` is used if omitted.
    name : str
        System name (used by :func:`control.interconnect`).

    Returns
    -------
    control.StateSpace
        Same signal names and units as :func:`actuator` (states named
        ``x_v_um``, ``v_v_mm_s``, ``p_1_MPa``, ``p_2_MPa``).
    """
    hp = _check_params(hp)
    area = hp.area_bore if area is None else float(area)
    if not math.isfinite(area) or area <= 0.0:
        raise ValueError(f"area must be a positive finite number, got {area!r}")
    ms, ks, cs, ki = hp.spool_mass, hp.spool_stiffness, hp.spool_damping, hp.torque_motor_gain
    g1, g2 = hp.bulk_modulus / hp.volume_annulus, hp.bulk_modulus / hp.volume_bore
    A = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-ks / ms, -cs / ms, 0.0, 0.0],
            [-g1 * hp.flow_gain_annulus, 0.0, g1 * hp.pressure_flow_annulus, 0.0],
            [g2 * hp.flow_gain_bore, 0.0, g2 * hp.pressure_flow_bore, 0.0],
        ]
    )
    B = np.array([[0.0, 0.0], [ki / ms, 0.0], [0.0, g1 * area], [0.0, -g2 * area]])
    C = np.array([[0.0, 0.0, -area, area]])
    D = np.array([[0.0, -hp.ram_damping]])
    return _scaled_ss(A, B, C, D, ["current", "ext_vel"], ["force"],
                      ["x_v_um", "v_v_mm_s", "p_1_MPa", "p_2_MPa"], name)


# Constants of (5.14).
LEAD_RATIO = 3282.1
LEAD_TIME_CONSTANT = 3.3311e-7  # s
LAG_TIME_CONSTANT = 0.0089  # s
LAG_RATIO = 462.38


def compensator(
    *,
    lead_ratio: float = LEAD_RATIO,
    lead_time_constant: float = LEAD_TIME_CONSTANT,
    lag_time_constant: float = LAG_TIME_CONSTANT,
    lag_ratio: float = LAG_RATIO,
    gain: float = 1.0,
    name: str = "compensator",
) -> ct.StateSpace:
    """Lead-lag inner-loop compensator (5.14).

    ``H(s) = gain * (r1 T1 s + 1)/(T1 s + 1) * (T2 s + 1)/(r2 T2 s + 1)``

    with ``r1 = lead_ratio``, ``T1 = lead_time_constant`` [s],
    ``T2 = lag_time_constant`` [s], ``r2 = lag_ratio``. Defaults are the
    printed values of (5.14): lead zero at 146 Hz, lead pole at 478 kHz, lag
    zero at 17.9 Hz (a decade below the 178 Hz design frequency), lag pole
    at 0.039 Hz. ``gain`` [A/N] is not printed in the thesis; 1 A/N is what
    the printed form implies and it reproduces the published margins, so it
    is not a calibrated value.

    Returns
    -------
    control.StateSpace
        Input ``force_error`` [N], output ``current`` [A], states ``lead``
        and ``lag`` (the internal states of the lead and lag sections, both
        filtered force errors in N; ``gain`` is applied at the output). DC
        gain is ``gain``.

    Raises
    ------
    ValueError
        If a time constant, ratio or the gain is not positive and finite.
    """
    vals = dict(
        lead_ratio=lead_ratio,
        lead_time_constant=lead_time_constant,
        lag_time_constant=lag_time_constant,
        lag_ratio=lag_ratio,
        gain=gain,
    )
    for k, v in vals.items():
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ValueError(f"{k} must be a real number, got {v!r}")
        fv = float(v)
        if not math.isfinite(fv) or fv <= 0.0:
            raise ValueError(f"{k} must be positive and finite, got {v!r}")
    r1, t1, t2, r2, k = (float(lead_ratio), float(lead_time_constant),
                         float(lag_time_constant), float(lag_ratio), float(gain))
    # Lead section: y1 = r1 u + (1 - r1) x1, x1' = (u - x1)/T1.
    # Lag section:  y  = y1/r2 + (1 - 1/r2) x2, x2' = (y1 - x2)/(r2 T2).
    tau2 = r2 * t2
    A = np.array([[-1.0 / t1, 0.0], [(1.0 - r1) / tau2, -1.0 / tau2]])
    B = np.array([[1.0 / t1], [r1 / tau2]])
    C = k * np.array([[(1.0 - r1) / r2, 1.0 - 1.0 / r2]])
    D = k * np.array([[r1 / r2]])
    return ct.ss(A, B, C, D, inputs=["force_error"], outputs=["current"],
                 states=["lead", "lag"], name=name)


def _current_path(plant: ct.StateSpace) -> ct.StateSpace:
    i = plant.input_labels.index("current")
    o = plant.output_labels.index("force")
    return ct.ss(plant.A, plant.B[:, [i]], plant.C[[o], :], plant.D[[o]][:, [i]],
                 inputs=["current"], outputs=["force"], states=plant.state_labels)


def loop_transfer(
    hp: HydraulicParams | None = None,
    comp: ct.StateSpace | None = None,
    *,
    plant: ct.StateSpace | None = None,
) -> ct.StateSpace:
    """Open inner-loop transfer ``L(s) = G_iF(s) H(s)`` with ``ext_vel = 0``.

    ``G_iF`` is the current-to-force path of :func:`actuator` (or of
    ``plant`` if given, e.g. :func:`actuator_as_printed`), ``H`` the
    compensator (default :func:`compensator`). Pass ``comp`` as a unit
    static gain to study the uncompensated loop. SISO, input
    ``force_error`` [N], output ``force`` [N], 6 states for the default.
    """
    g = _current_path(actuator(hp) if plant is None else plant)
    h = compensator() if comp is None else comp
    _check_comp(h)
    # series: force_error -> H -> current -> G -> force
    A = np.block([[h.A, np.zeros((h.nstates, g.nstates))], [g.B @ h.C, g.A]])
    B = np.vstack([h.B, g.B @ h.D])
    C = np.hstack([g.D @ h.C, g.C])
    D = g.D @ h.D
    return ct.ss(A, B, C, D, inputs=["force_error"], outputs=["force"],
                 states=[f"comp_{s}" for s in h.state_labels]
                 + [f"act_{s}" for s in g.state_labels], name="loop")


def _check_comp(h) -> None:
    if not isinstance(h, ct.StateSpace):
        raise TypeError(f"compensator must be a control.StateSpace, got {type(h).__name__}")
    if h.ninputs != 1 or h.noutputs != 1:
        raise ValueError("compensator must be SISO (force_error -> current)")


def closed_loop_actuator(
    hp: HydraulicParams | None = None,
    comp: ct.StateSpace | None = None,
    *,
    outputs: Sequence[str] = ("force",),
    name: str = "hydraulic_actuator",
    plant: ct.StateSpace | None = None,
) -> ct.StateSpace:
    """Actuator with its inner force loop closed, ready for interconnection.

    Built with :func:`control.interconnect` from the signal names:
    ``force_error = force_demand - force``, ``current = H(force_error)``,
    ``force = G(current, ext_vel)``.

    Parameters
    ----------
    hp : HydraulicParams, optional
        Table B.1 values if omitted.
    comp : control.StateSpace, optional
        Compensator with input ``force_error`` and output ``current``;
        :func:`compensator` if omitted.
    outputs : sequence of str
        Signals to expose, any of ``force`` [N], ``current`` [A],
        ``force_error`` [N]. Default ``("force",)``.
    name : str
        System name, so that several actuators can be told apart in a larger
        :func:`control.interconnect` (``"name.force"`` etc.).
    plant : control.StateSpace, optional
        Replacement plant with the same signal names (e.g.
        :func:`actuator_as_printed`); ``actuator(hp)`` if omitted.

    Returns
    -------
    control.StateSpace
        Inputs ``force_demand`` [N] and ``ext_vel`` [m/s]; outputs as
        requested; 6 states for the default compensator (``compensator_lead``,
        ``compensator_lag``, ``actuator_x_v``, ... as named by
        :func:`control.interconnect`).
    """
    allowed = ("force", "current", "force_error")
    outputs = [outputs] if isinstance(outputs, str) else list(outputs)
    if not outputs or any(o not in allowed for o in outputs):
        raise ValueError(f"outputs must be a non-empty subset of {allowed}, got {outputs!r}")
    g = actuator(hp) if plant is None else plant
    h = compensator() if comp is None else comp
    _check_comp(h)
    h = ct.ss(h.A, h.B, h.C, h.D, inputs=["force_error"], outputs=["current"],
              states=h.state_labels, name="compensator")
    g = ct.ss(g.A, g.B, g.C, g.D, inputs=g.input_labels, outputs=g.output_labels,
              states=g.state_labels, name="actuator")
    err = ct.summing_junction(inputs=["force_demand", "-force"], output="force_error",
                              name="force_error_sum")
    return ct.interconnect(
        [h, g, err],
        inputs=["force_demand", "ext_vel"],
        outputs=outputs,
        name=name,
    )


# --------------------------------------------------------------------------
# Published numbers
# --------------------------------------------------------------------------


class UncompensatedLoop(NamedTuple):
    """Stability of the actuator before compensation (figure 5.3).

    * ``plant_poles``: eigenvalues of :func:`actuator` [rad/s], shape (4,);
    * ``unity_feedback_poles``: eigenvalues with the force fed straight back
      to the current (1 A/N, no compensator) [rad/s], shape (4,);
    * ``unstable``: True if any unity-feedback pole has a positive real part;
    * ``margins``: :class:`Margins` of the uncompensated loop.
    """

    plant_poles: np.ndarray
    unity_feedback_poles: np.ndarray
    unstable: bool
    margins: "Margins"


def uncompensated_loop(hp: HydraulicParams | None = None) -> UncompensatedLoop:
    """Poles and margins of the inner loop without the compensator.

    The thesis reads figure 5.3 (Nichols chart of the current-to-force
    response) as showing an unstable system. With the Table B.1 data the
    actuator itself is stable (poles near -551, -294, -421, -5859 rad/s);
    what is unstable is the force loop closed with unity gain, which has a
    complex pole pair near ``4.7e3 +/- 1.16e4j`` rad/s: the current-to-force
    gain (about 2.75e3 N/A at DC) crosses over far above the spool
    bandwidth.
    """
    hp = _check_params(hp)
    g = actuator(hp)
    unit = ct.ss([], [], [], [[1.0]], inputs=["force_error"], outputs=["current"])
    L = loop_transfer(hp, unit)
    cl_A = L.A - L.B @ L.C / (1.0 + L.D[0, 0])
    p_cl = np.linalg.eigvals(cl_A)
    return UncompensatedLoop(
        plant_poles=np.sort_complex(np.linalg.eigvals(g.A)),
        unity_feedback_poles=np.sort_complex(p_cl),
        unstable=bool(np.any(p_cl.real > 0.0)),
        margins=margins(hp, unit),
    )


class Margins(NamedTuple):
    """Classical stability margins of a SISO loop.

    * ``gain_margin_db``: gain margin [dB] at the phase crossover (``inf`` if none);
    * ``phase_margin_deg``: phase margin [deg] at the gain crossover (``inf`` if none);
    * ``phase_crossover_hz``: frequency where the phase is -180 deg [Hz] (``nan`` if none);
    * ``gain_crossover_hz``: frequency where ``|L| = 1`` [Hz] (``nan`` if none).
    """

    gain_margin_db: float
    phase_margin_deg: float
    phase_crossover_hz: float
    gain_crossover_hz: float


def margins(
    hp: HydraulicParams | None = None,
    comp: ct.StateSpace | None = None,
    *,
    method: str = "control",
    plant: ct.StateSpace | None = None,
) -> Margins:
    """Gain and phase margins of the inner force loop (figure 5.5).

    Parameters
    ----------
    hp, comp, plant
        As for :func:`loop_transfer`.
    method : str
        ``"control"`` (default) or ``"search"``. ``"control"`` uses :func:`control.stability_margins`; ``"search"``
        finds the crossovers independently by bracketing sign changes of
        ``log|L(jw)|`` and of the unwrapped phase plus 180 deg on a
        logarithmic grid (0.01 rad/s to 1e8 rad/s) and refining each with
        Brent's method. Where several crossings exist, the smallest margin
        (in absolute value) is returned.

    Returns
    -------
    Margins
    """
    L = loop_transfer(hp, comp, plant=plant)
    if method == "control":
        gm, pm, _, wpc, wgc, _ = ct.stability_margins(L)
        gm_db = 20.0 * math.log10(gm) if np.isfinite(gm) and gm > 0 else math.inf
        return Margins(
            gain_margin_db=gm_db,
            phase_margin_deg=float(pm) if np.isfinite(pm) else math.inf,
            phase_crossover_hz=float(wpc) / (2 * math.pi) if np.isfinite(wpc) else math.nan,
            gain_crossover_hz=float(wgc) / (2 * math.pi) if np.isfinite(wgc) else math.nan,
        )
    if method != "search":
        raise ValueError(f"method must be 'control' or 'search', got {method!r}")
    return _margins_by_search(L)


def _freqresp(sys: ct.StateSpace, w: np.ndarray) -> np.ndarray:
    """SISO frequency response at real frequencies ``w`` [rad/s]."""
    return np.asarray(sys(1j * np.atleast_1d(w), warn_infinite=False)).reshape(-1)


def _margins_by_search(L: ct.StateSpace) -> Margins:
    lw = np.linspace(-2.0, 8.0, 20001)
    w = 10.0**lw
    resp = _freqresp(L, w)
    mag = np.log(np.abs(resp))
    phase = np.unwrap(np.angle(resp))

    def logmag(x):
        return math.log(abs(_freqresp(L, 10.0**x)[0]))

    def phase_at(x, ref):
        # continuous phase near the grid value ref
        p = np.angle(_freqresp(L, 10.0**x)[0])
        return p + 2 * math.pi * round((ref - p) / (2 * math.pi))

    pms, wgcs = [], []
    for k in np.nonzero(np.sign(mag[:-1]) != np.sign(mag[1:]))[0]:
        x = brentq(logmag, lw[k], lw[k + 1], xtol=1e-12)
        ph = math.degrees(phase_at(x, phase[k]))
        pm = (ph + 180.0) % 360.0
        pm = pm - 360.0 if pm > 180.0 else pm
        pms.append(pm)
        wgcs.append(10.0**x)
    gms, wpcs = [], []
    shifted = (phase + math.pi) / (2 * math.pi)  # integer where phase = -180 + k 360
    idx = np.nonzero(np.floor(shifted[:-1]) != np.floor(shifted[1:]))[0]
    for k in idx:
        target = math.floor(max(shifted[k], shifted[k + 1])) * 2 * math.pi - math.pi
        x = brentq(lambda x: phase_at(x, phase[k]) - target, lw[k], lw[k + 1], xtol=1e-12)
        gms.append(-20.0 * logmag(x) / math.log(10.0))
        wpcs.append(10.0**x)
    if pms:
        j = int(np.argmin(np.abs(pms)))
        pm, wgc = pms[j], wgcs[j] / (2 * math.pi)
    else:
        pm, wgc = math.inf, math.nan
    if gms:
        j = int(np.argmin(np.abs(gms)))
        gm, wpc = gms[j], wpcs[j] / (2 * math.pi)
    else:
        gm, wpc = math.inf, math.nan
    return Margins(gm, pm, wpc, wgc)


def closed_loop_bandwidth(
    hp: HydraulicParams | None = None,
    comp: ct.StateSpace | None = None,
    *,
    method: str = "bisection",
    plant: ct.StateSpace | None = None,
) -> float:
    """-3 dB bandwidth of the closed force loop, force_demand -> force [Hz].

    The bandwidth is the lowest frequency at which ``|T(jw)|`` falls to
    ``|T(0)| / sqrt(2)``, ``T`` being the demand-to-force response of
    :func:`closed_loop_actuator` with ``ext_vel = 0`` (figure 5.6).

    method : {"bisection", "control"}
        ``"bisection"``: first sign change on a log grid (0.01 rad/s to
        1e8 rad/s), refined with Brent's method. ``"control"``:
        :func:`control.bandwidth` at the same level (its default of exactly
        -3 dB would give 233.9 Hz instead of 234.3 Hz).

    Raises
    ------
    ValueError
        For an unknown method, or if the closed loop is unstable (a
        bandwidth means nothing then).
    """
    T = closed_loop_actuator(hp, comp, plant=plant)[0, 0]
    if np.any(np.linalg.eigvals(T.A).real >= 0.0):
        raise ValueError("closed force loop is unstable; bandwidth undefined")
    if method == "control":
        # same level as the bisection (-3.0103 dB, not control's default -3 dB)
        return float(ct.bandwidth(T, dbdrop=20.0 * math.log10(math.sqrt(0.5)))) / (2 * math.pi)
    if method != "bisection":
        raise ValueError(f"method must be 'bisection' or 'control', got {method!r}")
    t0 = abs(float(np.real(ct.dcgain(T))))
    level = math.log(t0 / math.sqrt(2.0))
    lw = np.linspace(-2.0, 8.0, 4001)
    f = np.log(np.abs(_freqresp(T, 10.0**lw))) - level
    below = np.nonzero(f < 0.0)[0]
    if below.size == 0:
        return math.inf
    k = below[0]
    x = brentq(lambda x: math.log(abs(_freqresp(T, 10.0**x)[0])) - level,
               lw[k - 1], lw[k], xtol=1e-13)
    return 10.0**x / (2 * math.pi)


# --------------------------------------------------------------------------
# Time responses (figures 5.7 and 5.8)
# --------------------------------------------------------------------------


class ForceFollowing(NamedTuple):
    """Square-wave force-demand response. Arrays of shape (n,).

    time [s], demand [N] (force_demand), force [N].
    """

    time: np.ndarray
    demand: np.ndarray
    force: np.ndarray


class DisturbanceRejection(NamedTuple):
    """Square-wave extension-velocity disturbance response, zero force demand.

    Arrays of shape (n,): time [s], ext_vel [m/s], force [N]. ``demand``
    (zeros, N) is included for symmetry with :class:`ForceFollowing`.
    """

    time: np.ndarray
    ext_vel: np.ndarray
    force: np.ndarray
    demand: np.ndarray


def _square(n_periods: float, samples_per_period: int, frequency: float,
            amplitude: float, bipolar: bool):
    if not (isinstance(samples_per_period, (int, np.integer)) and samples_per_period >= 2
            and samples_per_period % 2 == 0):
        raise ValueError(f"samples_per_period must be an even integer >= 2, got {samples_per_period!r}")
    for k, v in dict(frequency=frequency, n_periods=n_periods).items():
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{k} must be positive and finite, got {v!r}")
    if not math.isfinite(amplitude):
        raise ValueError(f"amplitude must be finite, got {amplitude!r}")
    half = samples_per_period // 2
    n = max(int(round(n_periods * samples_per_period)), 1)
    dt = 1.0 / (frequency * samples_per_period)
    k = np.arange(n)
    high = (k // half) % 2 == 0  # high for the first half of each period
    low = -amplitude if bipolar else 0.0
    u = np.where(high, amplitude, low).astype(float)
    return k * dt, u, half


def _piecewise_constant_response(sys: ct.StateSpace, col: int, u: np.ndarray,
                                 half: int, dt: float) -> np.ndarray:
    """Exact response of a stable LTI system, from rest, to an input that is
    constant on blocks of ``half`` samples (zero-order hold; exact because
    the square wave only switches at sample instants)."""
    A, b = sys.A, sys.B[:, col]
    c, d = sys.C[0], sys.D[0, col]
    n = A.shape[0]
    Ad = expm(A * dt)
    # c Ad^j for j = 0..half-1 (one pass, reused by every block)
    rows = np.empty((half, n))
    r = c.copy()
    for j in range(half):
        rows[j] = r
        r = r @ Ad
    Ad_block = expm(A * (dt * half))
    ss_gain = -np.linalg.solve(A, b)  # equilibrium state per unit input
    y = np.empty(u.size)
    x = np.zeros(n)
    start = 0
    while start < u.size:
        stop = min(start + half, u.size)
        xe = ss_gain * u[start]
        m = stop - start
        y[start:stop] = rows[:m] @ (x - xe) + c @ xe + d * u[start]
        # state at the start of the next block
        x = xe + Ad_block @ (x - xe)
        start = stop
    return y


def force_following(
    hp: HydraulicParams | None = None,
    *,
    amplitude: float = 1000.0,
    frequency: float = 10.0,
    n_periods: float = 3.0,
    samples_per_period: int = 10000,
    bipolar: bool = False,
    comp: ct.StateSpace | None = None,
) -> ForceFollowing:
    """Closed-loop response to a square-wave force demand (figure 5.7).

    The demand starts at ``amplitude`` [N] at t = 0 and switches every half
    period of ``frequency`` [Hz]; its low level is 0 (``bipolar=False``,
    the default) or ``-amplitude``. The thesis says only "1 kN at 10 Hz";
    the unipolar form is a choice and does not change the shape of the
    response of this linear loop. ``ext_vel`` is held at zero and the loop
    starts at rest. The ``n_periods * samples_per_period`` samples cover
    ``[0, n_periods / frequency)`` with step ``1 / (frequency *
    samples_per_period)``; the response is exact at every sample (the input
    is piecewise constant and switches only at sample instants).
    """
    t, u, half = _square(n_periods, samples_per_period, frequency, amplitude, bipolar)
    T = closed_loop_actuator(hp, comp)
    y = _piecewise_constant_response(T, T.input_labels.index("force_demand"), u, half,
                                     t[1] - t[0])
    return ForceFollowing(t, u, y)


def disturbance_rejection(
    hp: HydraulicParams | None = None,
    *,
    amplitude: float = 1.0,
    frequency: float = 1.0,
    n_periods: float = 2.0,
    samples_per_period: int = 100000,
    bipolar: bool = True,
    comp: ct.StateSpace | None = None,
) -> DisturbanceRejection:
    """Force produced by a square-wave extension disturbance, zero demand (figure 5.8).

    The thesis applies "a unit 1 Hz square wave on the extension". The
    model's disturbance input is the extension *velocity*, so the square
    wave (default +/-1 m/s, i.e. ``bipolar=True``, starting high) is applied
    to ``ext_vel``; a square wave of displacement would need impulsive
    velocities. Sampling as in :func:`force_following`.

    Each switch produces a force transient that the loop suppresses quickly,
    leaving a small static force proportional to the velocity (the finite
    loop gain against the oil-column and ram-damping forces; chapter 5's
    page draws the response, Fig. 5.8).
    """
    t, u, half = _square(n_periods, samples_per_period, frequency, amplitude, bipolar)
    T = closed_loop_actuator(hp, comp)
    y = _piecewise_constant_response(T, T.input_labels.index("ext_vel"), u, half,
                                     t[1] - t[0])
    return DisturbanceRejection(t, u, y, np.zeros_like(t))
