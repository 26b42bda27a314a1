"""Vehicle, track and beam parameters of the thesis, in SI units.

Every default below carries its source. The thesis tabulates the vehicle in
Appendix A (taken from Foo and Goodall), the track in chapter 3 and the body
flexibility in section 4.6. Values the thesis only implies are derived in
properties with a comment saying how.

Example
-------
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

__all__ = ["VehicleParams", "thesis_defaults", "GRAVITY"]

#: Acceleration of gravity used to express accelerations in %g (m/s^2).
GRAVITY = 9.81


def _src(text: str, unit: str) -> dict:
    return {"source": text, "unit": unit}


@dataclass(frozen=True)
class VehicleParams:
    """Parameters of the side-view flexible-bodied vehicle and its track.

    All fields are SI. Use :func:`dataclasses.replace` to make a variant; the
    constructor checks every value and raises :class:`ValueError` naming the
    offending field.
    """

    body_mass: float = field(default=38000.0, metadata=_src("App. A, M_v", "kg"))
    bogie_mass: float = field(default=2500.0, metadata=_src("App. A, M_b", "kg"))
    body_pitch_inertia: float = field(
        default=2.31e6, metadata=_src("App. A, I_vc", "kg m^2"))
    primary_stiffness_per_axle: float = field(
        default=4.935e6, metadata=_src("App. A, K_p (per axle)", "N/m"))
    primary_damping_per_axle: float = field(
        default=0.05074e6, metadata=_src("App. A, B_p (per axle)", "N s/m"))
    axles_per_bogie: int = field(
        default=2,
        metadata=_src("one lumped wheelset stands for a two-axle bogie; the "
                      "bogie-bounce eigenvalue of section 4.6 requires it "
                      "(errata page)", "-"))
    secondary_stiffness: float = field(
        default=1.016e6, metadata=_src("App. A, K_s (per bogie)", "N/m"))
    secondary_area_stiffness: float = field(
        default=0.0, metadata=_src("App. A, K_a (per bogie)", "N/m"))
    reservoir_stiffness: float = field(
        default=0.508e6, metadata=_src("App. A, K_sr (per bogie)", "N/m"))
    reservoir_damping: float = field(
        default=0.06411e6,
        metadata=_src("App. A, B_sr (per bogie; printed unit MN/m is MN s/m)",
                      "N s/m"))
    bogie_spacing: float = field(
        default=19.0, metadata=_src("App. A, L_bc (bogie centres)", "m"))
    body_length: float = field(
        default=27.0,
        metadata=_src("App. A, L_v; also the beam length, since the body centre "
                      "is the candidate position x = 13.5 m of section 5.3", "m"))
    speed: float = field(
        default=198.0 / 3.6, metadata=_src("App. A and ch. 3, 198 km/h", "m/s"))
    track_roughness: float = field(
        default=2.5e-7, metadata=_src("section 3.1.1, Omega_v", "m"))
    first_bending_frequency: float = field(
        default=8.45,
        metadata=_src("section 4.6 eigenvalue table and section 8.3 "
                      "(first flexible mode 8.45 Hz)", "Hz"))
    bending_damping: float = field(
        default=0.05, metadata=_src("section 4.6, 5 % modal damping", "-"))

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
        """L_c: distance from the body centre to each bogie centre (m)."""
        return self.bogie_spacing / 2

    @property
    def centre_position(self) -> float:
        """x_C: body centre measured from the front end of the beam (m)."""
        return self.body_length / 2

    @property
    def front_position(self) -> float:
        """x_L: front (leading) bogie position along the beam (m)."""
        return self.centre_position - self.half_bogie_spacing

    @property
    def rear_position(self) -> float:
        """x_R: rear (trailing) bogie position along the beam (m)."""
        return self.centre_position + self.half_bogie_spacing

    @property
    def delay(self) -> float:
        """Time for a track feature to travel from the front to the rear wheelset (s)."""
        return self.bogie_spacing / self.speed


def thesis_defaults() -> VehicleParams:
    """The parameter set of the thesis (Appendix A, chapter 3, section 4.6)."""
    return VehicleParams()


def describe(p: VehicleParams) -> list[dict]:
    """Rows (name, value, unit, source) for a parameter table in the book."""
    rows = []
    for f in dataclasses.fields(p):
        rows.append({"parameter": f.name, "value": getattr(p, f.name),
                     "unit": f.metadata.get("unit", ""),
                     "source": f.metadata.get("source", "")})
    return rows
