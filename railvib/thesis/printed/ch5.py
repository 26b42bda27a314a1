"""Chapter 5's printed numbers, as data (section 5.1.6, section 5.3.3, Table 5.1).

``railvib.thesis.ch5`` computes them; :mod:`railvib.thesis.calibrations`
fits two constants to Table 5.1 and defines the configurations of Fig. 5.14
at the printed candidate positions.
"""

from __future__ import annotations

from . import Published, decimals_of

__all__ = ["PUBLISHED", "CANDIDATES_TABLE"]

_HYD = "Section 5.1.6 force loop"
CANDIDATES_TABLE = "Section 5.3.3 candidate positions"
_T51 = "Table 5.1"
_HYD_NOTES = ("E5.3", "E5.4", "E5.5")

PUBLISHED: list[Published] = [
    Published(_HYD, "Compensated actuator", "gain margin", 69.0, "dB", 0,
              ("hydraulic", "gain_margin"), 5, _HYD_NOTES),
    Published(_HYD, "Compensated actuator", "phase margin", 74.0, "deg", 0,
              ("hydraulic", "phase_margin"), 5, _HYD_NOTES),
    Published(_HYD, "Compensated actuator", "closed-loop bandwidth", 230.0, "Hz", 0,
              ("hydraulic", "bandwidth"), 5, _HYD_NOTES),
    # The lag network is "added at 178 Hz" to set the phase margin: the
    # frequency where the margin is read, the gain crossover of the loop.
    Published(_HYD, "Compensated actuator", "gain crossover (lag placed at)", 178.0, "Hz", 0,
              ("hydraulic", "gain_crossover"), 5, _HYD_NOTES),
    Published(CANDIDATES_TABLE, "1st flexible mode", "x", 13.5, "m", 1, ("candidate", 1, 0), 5),
    Published(CANDIDATES_TABLE, "2nd flexible mode", "x (front)", 7.84, "m", 2,
              ("candidate", 2, 0), 5),
    Published(CANDIDATES_TABLE, "2nd flexible mode", "x (rear)", 19.16, "m", 2,
              ("candidate", 2, 1), 5),
]

# Table 5.1 as printed, column order H2 q1, H2 q2, Hinf q1, Hinf q2.
_T51_PRINTED = {
    1: ("1.9e-6", "3.0e-6", "6.18e-5", "1.61e-4"),
    2: ("1.0e-6", "7.48e-18", "3.29e-5", "3.98e-16"),
    3: ("1.75e-6", "1.28e-13", "5.69e-5", "6.87e-12"),
    4: ("3.03e-6", "2e-9", "9.86e-5", "1.2e-7"),
}
for _cfg, _texts in _T51_PRINTED.items():
    for _text, (_kind, _mode) in zip(_texts, (("h2", 1), ("h2", 2), ("hinf", 1), ("hinf", 2))):
        _roundoff = _mode == 2 and _cfg in (2, 3)
        PUBLISHED.append(Published(
            _T51, f"config. {_cfg}", f"{'H2' if _kind == 'h2' else 'Hinf'} norm q{_mode}",
            float(_text), "V/(V s^0.5)" if _kind == "h2" else "V/V", decimals_of(_text),
            ("table_5_1", _cfg, _kind, _mode), 5, ("E5.2", "E7"),
            erratum="E5.1" if _roundoff else None))
