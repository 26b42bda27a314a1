"""Vehicle, track and beam parameters of the thesis, in SI units.

Every default below carries its source. The thesis tabulates the vehicle in
Appendix A (taken from Foo and Goodall), the track in chapter 3 and the body
flexibility in section 4.6. Values the thesis only implies are derived in
properties with a comment saying how.

Examples
--------
>>> from dataclasses import replace
>>> from railvib.params import thesis_defaults
>>> p = thesis_defaults()
>>> round(p.speed * 3.6)          # km/h
198
>>> fast = replace(p, speed=250 / 3.6)
>>> round(fast.delay, 4)          # front-to-rear delay, s
0.2736
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

__all__ = ["VehicleParams", "Range", "thesis_defaults", "describe", "physical_range",
           "out_of_range", "GRAVITY"]

#: Acceleration of gravity used to express accelerations in %g (m/s^2).
GRAVITY = 9.81


@dataclass(frozen=True)
class Range:
    """The values a parameter is meant to take, and why.

    Parameters
    ----------
    low, high : float
        Bounds in the parameter's SI unit, both included unless
        ``low_open`` (then ``low`` itself is excluded: "positive").
    reason : str
        What the range stands for, in words.
    low_open : bool
        Exclude ``low``.

    Examples
    --------
    >>> r = Range(0.0, 1e-5, "real track", low_open=True)
    >>> r.contains(2.5e-7), r.contains(0.0), r.describe("m")
    (True, False, '0-1e-05 m, 0 excluded')
    >>> Range(10 / 3.6, 500 / 3.6, "passenger service").refusal("km/h", 3.6)
    'is outside 10-500 km/h'
    """

    low: float
    high: float
    reason: str
    low_open: bool = False

    def contains(self, value) -> bool:
        """Whether ``value`` is a finite number within the range."""
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            return False
        return (value > self.low if self.low_open else value >= self.low) and value <= self.high

    def describe(self, unit: str = "", scale: float = 1.0) -> str:
        """The range in words, its bounds times ``scale`` (``"10-500 km/h"``)."""
        def shown(x):
            x *= scale
            return str(int(x)) if float(x).is_integer() and abs(x) < 1e10 else f"{x:.4g}"
        lo, hi = shown(self.low), shown(self.high)
        if math.isinf(self.high):
            return f"{'above' if self.low_open else 'at least'} {lo} {unit}".rstrip()
        return f"{lo}-{hi} {unit}".rstrip() + (f", {lo} excluded" if self.low_open else "")

    def refusal(self, unit: str = "", scale: float = 1.0) -> str:
        """What a value outside the range is told, without the reason
        (``"is outside 10-500 km/h"``, ``"must be above 0"``)."""
        verb = "must be" if math.isinf(self.high) else "is outside"
        return f"{verb} {self.describe(unit, scale)}"


def _src(text: str, unit: str, low: float, high: float, reason: str,
         low_open: bool = False) -> dict:
    return {"source": text, "unit": unit, "range": Range(low, high, reason, low_open)}


@dataclass(frozen=True)
class VehicleParams:
    r"""Parameters of the side-view flexible-bodied vehicle and its track.

    An immutable (frozen) record of every physical constant the models use:
    masses, suspension elements, geometry, running speed, track roughness and
    body flexibility. All fields are SI. Use :func:`dataclasses.replace` to
    make a variant; the constructor checks every value. The source of each
    default is stored in the field metadata (see :func:`describe`), with the
    physical :class:`Range` the field is meant for (:func:`physical_range`,
    :func:`out_of_range`: checked where a user types a vehicle, not by the
    constructor, so that a study may go beyond it on purpose).

    Parameters
    ----------
    body_mass : float
        Car-body mass M_v (kg); also the modal mass of each bending mode.
    bogie_mass : float
        Mass of one bogie frame M_b (kg).
    body_pitch_inertia : float
        Pitch moment of inertia of the body about its centre I_vc (kg m^2).
    primary_stiffness_per_axle : float
        Primary suspension stiffness K_p of one axle (N/m).
    primary_damping_per_axle : float
        Primary suspension damping B_p of one axle (N s/m).
    axles_per_bogie : int
        Axles lumped into the single wheelset of each bogie (-).
    secondary_stiffness : float
        Secondary (air-spring) stiffness K_s per bogie (N/m).
    secondary_area_stiffness : float
        Area stiffness K_a of the air spring per bogie (N/m), may be zero.
    reservoir_stiffness : float
        Reservoir stiffness K_sr per bogie (N/m).
    reservoir_damping : float
        Reservoir (orifice) damping B_sr per bogie (N s/m).
    bogie_spacing : float
        Distance between bogie centres L_bc (m); shorter than `body_length`.
    body_length : float
        Body length L_v, equal to the beam length l (m).
    speed : float
        Running speed v (m/s); 198 km/h by default.
    track_roughness : float
        Track roughness factor Omega_v of (3.1)-(3.2) (m).
    first_bending_frequency : float
        Natural frequency of the first bending mode (Hz).
    bending_damping : float
        Modal damping ratio zeta_r of the bending modes (-), in [0, 1).

    Raises
    ------
    ValueError
        If a field that must be positive is not a positive finite number,
        `secondary_area_stiffness` is negative, `axles_per_bogie` is not a
        positive integer, `bending_damping` is outside [0, 1), or
        `bogie_spacing` is not shorter than `body_length`. The message names
        the field.

    See Also
    --------
    thesis_defaults : The thesis parameter set.
    describe : Table rows with value, unit and source of every field.

    Notes
    -----
    The derived properties follow from the fields: the lumped primary
    elements are `axles_per_bogie` times the per-axle values, the bogie
    positions lie at :math:`x_C \mp L_c` along the beam with
    :math:`x_C = L_v/2` and :math:`L_c = L_{bc}/2`, and the front-to-rear
    track delay is

    .. math::

        \tau = \frac{L_{bc}}{v}.

    Examples
    --------
    >>> from dataclasses import replace
    >>> p = VehicleParams()
    >>> p.primary_stiffness          # two axles per bogie, N/m
    9870000.0
    >>> p.front_position, p.centre_position, p.rear_position   # m
    (4.0, 13.5, 23.0)
    >>> replace(p, bogie_spacing=30.0)
    Traceback (most recent call last):
    ...
    ValueError: bogie_spacing (30.0 m) must be shorter than body_length (27.0 m)
    """

    body_mass: float = field(
        default=38000.0, metadata=_src("App. A, M_v", "kg", 10e3, 100e3,
                                       "a railway car body, empty to crush-laden"))
    bogie_mass: float = field(
        default=2500.0, metadata=_src("App. A, M_b", "kg", 500.0, 10e3,
                                      "the frame of a passenger bogie"))
    body_pitch_inertia: float = field(
        default=2.31e6, metadata=_src(
            "App. A, I_vc", "kg m^2", 5e4, 2e7,
            "a 10-100 t body 10-40 m long (about M_v L_v^2 / 12)"))
    primary_stiffness_per_axle: float = field(
        default=4.935e6, metadata=_src(
            "App. A, K_p (per axle)", "N/m", 1e5, 1e8,
            "the primary springs of one axle of a passenger bogie"))
    primary_damping_per_axle: float = field(
        default=0.05074e6, metadata=_src(
            "App. A, B_p (per axle)", "N s/m", 1e3, 1e6,
            "the primary dampers of one axle of a passenger bogie"))
    axles_per_bogie: int = field(
        default=2,
        metadata=_src("one lumped wheelset stands for a two-axle bogie; the "
                      "bogie-bounce eigenvalue of section 4.6 requires it "
                      "(errata page)", "-", 1, 4, "a bogie has one to four axles"))
    secondary_stiffness: float = field(
        default=1.016e6, metadata=_src(
            "App. A, K_s (per bogie)", "N/m", 1e4, 1e7, "the air springs of one bogie"))
    secondary_area_stiffness: float = field(
        default=0.0, metadata=_src(
            "App. A, K_a (per bogie)", "N/m", 0.0, 1e7,
            "the air springs of one bogie (zero: no area stiffness)"))
    reservoir_stiffness: float = field(
        default=0.508e6, metadata=_src(
            "App. A, K_sr (per bogie)", "N/m", 1e4, 1e7, "the air-spring reservoirs of one bogie"))
    reservoir_damping: float = field(
        default=0.06411e6,
        metadata=_src("App. A, B_sr (per bogie; printed unit MN/m is MN s/m)",
                      "N s/m", 1e3, 1e6, "the orifices of one bogie's air springs"))
    bogie_spacing: float = field(
        default=19.0, metadata=_src("App. A, L_bc (bogie centres)", "m", 2.0, 35.0,
                                    "the bogie centres of a railway car"))
    body_length: float = field(
        default=27.0,
        metadata=_src("App. A, L_v; also the beam length, since the body centre "
                      "is the candidate position x = 13.5 m of section 5.3", "m",
                      5.0, 40.0, "railway car bodies"))
    speed: float = field(
        default=198.0 / 3.6,
        metadata=_src("App. A and ch. 3, 198 km/h", "m/s", 10 / 3.6, 500 / 3.6,
                      "the speeds the model is meant for: passenger service, 10-500 km/h, "
                      "for which the thesis's linear model of the car is made"))
    track_roughness: float = field(
        default=2.5e-7,
        metadata=_src("section 3.1.1, Omega_v", "m", 0.0, 1e-5,
                      "from a perfect track to a very poor one; rougher track would drive "
                      "the suspension beyond its travel, where the linear model no longer "
                      "holds", low_open=True))
    first_bending_frequency: float = field(
        default=8.45,
        metadata=_src("section 4.6 eigenvalue table and section 8.3 "
                      "(first flexible mode 8.45 Hz)", "Hz",
                      2.0, 30.0, "the first bending mode of a railway car body, above its "
                      "rigid-body modes"))
    bending_damping: float = field(
        default=0.05, metadata=_src("section 4.6, 5 % modal damping", "-", 0.0, 0.5,
                                    "the structural damping of a car body, a few per cent"))

    def __post_init__(self) -> None:
        positive = ["body_mass", "bogie_mass", "body_pitch_inertia",
                    "primary_stiffness_per_axle", "primary_damping_per_axle",
                    "secondary_stiffness", "reservoir_stiffness",
                    "reservoir_damping", "bogie_spacing", "body_length", "speed",
                    "track_roughness", "first_bending_frequency"]
        for name in positive:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive finite number, got {value!r}")
        if not (math.isfinite(self.secondary_area_stiffness)
                and self.secondary_area_stiffness >= 0):
            raise ValueError("secondary_area_stiffness must be >= 0, got "
                             f"{self.secondary_area_stiffness!r}")
        if not (isinstance(self.axles_per_bogie, int) and self.axles_per_bogie >= 1):
            raise ValueError(f"axles_per_bogie must be a positive integer, got "
                             f"{self.axles_per_bogie!r}")
        if not (0 <= self.bending_damping < 1):
            raise ValueError(f"bending_damping must lie in [0, 1), got {self.bending_damping!r}")
        if self.bogie_spacing >= self.body_length:
            raise ValueError(
                f"bogie_spacing ({self.bogie_spacing} m) must be shorter than "
                f"body_length ({self.body_length} m)")

    # --- derived quantities -------------------------------------------------
    @property
    def primary_stiffness(self) -> float:
        """Primary stiffness of one lumped bogie wheelset (N/m)."""
        return self.axles_per_bogie * self.primary_stiffness_per_axle

    @property
    def primary_damping(self) -> float:
        """Primary damping of one lumped bogie wheelset (N s/m)."""
        return self.axles_per_bogie * self.primary_damping_per_axle

    @property
    def half_bogie_spacing(self) -> float:
        """Distance L_c from the body centre to each bogie centre (m), L_bc / 2."""
        return self.bogie_spacing / 2

    @property
    def centre_position(self) -> float:
        """Position x_C of the body centre from the front end of the beam (m), L_v / 2."""
        return self.body_length / 2

    @property
    def front_position(self) -> float:
        """Position x_L of the front (leading) bogie from the front end (m), x_C - L_c."""
        return self.centre_position - self.half_bogie_spacing

    @property
    def rear_position(self) -> float:
        """Position x_R of the rear (trailing) bogie from the front end (m), x_C + L_c."""
        return self.centre_position + self.half_bogie_spacing

    @property
    def delay(self) -> float:
        """Front-to-rear wheelset delay tau = L_bc / v of a track feature (s)."""
        return self.bogie_spacing / self.speed


def thesis_defaults() -> VehicleParams:
    """Return the parameter set of the thesis.

    The vehicle of Appendix A, the track of chapter 3 (198 km/h,
    Omega_v = 2.5e-7 m) and the body flexibility of section 4.6 (first
    bending mode 8.45 Hz, 5 % damping).

    Returns
    -------
    VehicleParams
        A new instance with every field at its default.

    See Also
    --------
    VehicleParams, describe

    Examples
    --------
    >>> p = thesis_defaults()
    >>> p.body_mass, p.first_bending_frequency
    (38000.0, 8.45)
    >>> round(p.delay, 4)            # s
    0.3455
    """
    return VehicleParams()


def describe(p: VehicleParams) -> list[dict]:
    """Tabulate the fields of a parameter set with their units and sources.

    One row per dataclass field, in declaration order, for the parameter
    tables of the book.

    Parameters
    ----------
    p : VehicleParams
        The parameter set to describe.

    Returns
    -------
    list of dict
        Each row has the keys ``"parameter"`` (field name), ``"value"`` (SI),
        ``"unit"`` and ``"source"`` (where the thesis gives the value).

    See Also
    --------
    VehicleParams, thesis_defaults

    Examples
    --------
    >>> rows = describe(thesis_defaults())
    >>> len(rows)
    16
    >>> rows[0]
    {'parameter': 'body_mass', 'value': 38000.0, 'unit': 'kg', 'source': 'App. A, M_v'}
    """
    rows = []
    for f in dataclasses.fields(p):
        rows.append({"parameter": f.name, "value": getattr(p, f.name),
                     "unit": f.metadata.get("unit", ""),
                     "source": f.metadata.get("source", "")})
    return rows


def physical_range(name: str) -> Range:
    """The :class:`Range` a :class:`VehicleParams` field is meant to take.

    Raises
    ------
    KeyError
        For a name that is not a field.
    """
    for f in dataclasses.fields(VehicleParams):
        if f.name == name:
            return f.metadata["range"]
    raise KeyError(name)


def out_of_range(p: VehicleParams) -> list[tuple[str, str]]:
    """The fields of ``p`` outside their physical range, each with the sentence
    saying so.

    The constructor of :class:`VehicleParams` checks what the equations
    need (signs, the bogies on the body); this checks what the model is
    meant for, for inputs a user types (the benchmark's vehicle file, the
    chapters' knobs). Studies may still go beyond it on purpose.

    Returns
    -------
    list of (str, str)
        ``(field, "speed = 277.8 m/s is outside 2.778-138.9 m/s (...)")``
        in field order; empty when every field is within its range.

    Examples
    --------
    >>> from dataclasses import replace
    >>> out_of_range(thesis_defaults())
    []
    >>> [name for name, _ in out_of_range(replace(thesis_defaults(), speed=1e6))]
    ['speed']
    """
    bad = []
    for f in dataclasses.fields(p):
        r, value = f.metadata["range"], getattr(p, f.name)
        unit = "" if f.metadata["unit"] == "-" else f.metadata["unit"]
        if not r.contains(value):
            shown = f"{value!r} {unit}".rstrip()
            bad.append((f.name, f"{f.name} = {shown} {r.refusal(unit)} ({r.reason})"))
    return bad
