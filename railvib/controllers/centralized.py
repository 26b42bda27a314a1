"""Centralized H2 and H-infinity control of the flexible vehicle (thesis sections 8.1-8.4).

One controller K(s) measures the three body accelerations and drives both
secondary-suspension actuators and the three piezo stack actuators
(8.4), (8.13)-(8.14)::

    y_m = [acc_L, acc_C, acc_R] (m/s^2)  ->  u = [u_L, u_R (N), V_1, V_2, V_3 (V)].

This module is the face of the centralized designs: each name is defined in
the module of its job and re-exported here, so that
``railvib.controllers.centralized.X`` keeps working. The jobs, each module
importing only from those above it:

* :mod:`railvib.controllers.weights`: the weights of sections 8.3-8.4
  (:class:`~railvib.controllers.weights.Weights`; constant, H2 dynamic and
  H-infinity sets) and the noise intensities (8.16)-(8.17), with the reading
  of the printed weights (erratum E8.2);
* :mod:`railvib.controllers.generalized_plant`: the design vehicle (8.3) and
  the generalized plant (8.7), Fig. 8.5, with its signal names;
* :mod:`railvib.controllers.standard_problem`: the partitioned plant the
  syntheses solve, its normalised coordinates and the closed-loop check;
* :mod:`railvib.controllers.h2_riccati`: the H2 synthesis
  (:func:`~railvib.controllers.h2_riccati.h2_synthesis`);
* :mod:`railvib.controllers.hinf_riccati`: the optimal H-infinity level and
  the central controller
  (:func:`~railvib.controllers.hinf_riccati.hinf_gamma_opt`,
  :func:`~railvib.controllers.hinf_riccati.hinf_synthesis`);
* :mod:`railvib.controllers.hinf_lmi`: the LMI route of section 8.4.2
  (:func:`~railvib.controllers.hinf_lmi.hinf_lmi`,
  :func:`~railvib.controllers.hinf_lmi.hinf_lmi_gamma`);
* :mod:`railvib.controllers.centralized_designs`: the design functions, each
  returning a :class:`railvib.controllers.design.Design`
  (:func:`~railvib.controllers.centralized_designs.h2_design`,
  :func:`~railvib.controllers.centralized_designs.hinf_design`,
  :func:`~railvib.controllers.centralized_designs.hinf_lmi_design`,
  :func:`~railvib.controllers.centralized_designs.lqg_equivalent`);
* :mod:`railvib.controllers.centralized_loops`: the closed loops and their
  RMS (:func:`~railvib.controllers.centralized_loops.centralized_loop`,
  :func:`~railvib.controllers.centralized_loops.design_rms`,
  :func:`~railvib.controllers.centralized_loops.performance_loop`).

All guard the python-control traps with ``ValueError``: discrete plants,
D11 != 0 (H2), D12 = 0 or rank-deficient D12 / D21. Units: SI throughout
(N, V, m, m/s^2); frequencies in the weight factories are given in Hz, as
printed, and converted to rad/s.
"""

from __future__ import annotations

from .weights import (ACCELEROMETER_NOISE_INTENSITY, design_track_intensity, Q_Y_GAINS,
                      R_GAINS, Weights, constant_weights, second_order_weight,
                      H2_DYNAMIC_TEXT, H2_DYNAMIC_CAPTION, HINF_TEXT, HINF_CAPTION,
                      dynamic_weights, hinf_weights)
from .generalized_plant import (PIEZO_INPUTS, MEASUREMENTS, DISTURBANCE_INPUTS, NOISE_INPUTS,
                                design_vehicle, generalized_plant)
from .standard_problem import HINF_NORM_RTOL
from .h2_riccati import h2_synthesis
from .hinf_riccati import hinf_gamma_opt, hinf_synthesis
from .hinf_lmi import hinf_lmi, hinf_lmi_gamma
from .centralized_designs import h2_design, hinf_design, lqg_equivalent, hinf_lmi_design
from .centralized_loops import centralized_loop, design_rms, performance_loop

__all__ = [
    "PIEZO_INPUTS", "MEASUREMENTS", "NOISE_INPUTS", "DISTURBANCE_INPUTS",
    "design_track_intensity", "ACCELEROMETER_NOISE_INTENSITY", "Q_Y_GAINS", "R_GAINS", "Weights",
    "constant_weights", "second_order_weight", "dynamic_weights", "hinf_weights",
    "HINF_TEXT", "HINF_CAPTION", "H2_DYNAMIC_TEXT", "H2_DYNAMIC_CAPTION",
    "design_vehicle", "generalized_plant", "h2_synthesis", "hinf_synthesis",
    "h2_design", "hinf_design", "lqg_equivalent", "centralized_loop",
    "design_rms", "hinf_lmi_design",
    "hinf_gamma_opt", "HINF_NORM_RTOL",
    "hinf_lmi", "hinf_lmi_gamma",
    "performance_loop",
]
