"""Design vehicle and generalized plant of the centralized designs, thesis (8.3), (8.7), Fig. 8.5.

Design model: the full flexible vehicle of :func:`railvib.model.vehicle`
(ten rigid states, two bending modes, 14 states (8.3)) with the actuators of
placement configuration 3 (three mounting positions around the body centre,
Fig. 8.2 and section 8.1; a :class:`railvib.actuators.placement.Configuration`),
built by :func:`design_vehicle`. The piezo constants are an argument
(:class:`~railvib.actuators.piezo.PiezoParams`; the book's calibrated ones
come from :mod:`railvib.thesis.calibrations`).

Generalized plant (8.5)-(8.7), (8.12), (8.15), (8.24), Fig. 8.5
----------------------------------------------------------------
:func:`generalized_plant` wraps the design vehicle in the weights of a
:class:`railvib.controllers.weights.Weights`. Exogenous inputs, all
unit-intensity white noise: ``d_front, d_rear`` (track, scaled by ``W_d =
W^(1/2)`` to the track velocities ``w_front, w_rear``) and ``n_L, n_C, n_R``
(sensor noise, scaled by ``W_n = V^(1/2)``). As in chapter 6 the design
model carries the two track inputs as independent noises (no front-to-rear
delay). Error outputs ``z_acc_L, z_acc_C, z_acc_R, z_defl_L, z_defl_R`` (the
regulated outputs (8.19) through ``W_y``) and ``z_u_L, z_u_R, z_V_1..
z_V_3`` (the inputs through ``W_u``); measurements ``ym_L, ym_C, ym_R`` =
accelerations + weighted noise. The regulated accelerations keep their
direct feedthrough from u (the printed (8.12) shows a zero there; without it
the cost does not penalise the true acceleration and the design is useless,
erratum E8.1). D22 (acceleration feedthrough from u) is kept in the
synthesis.

The plant is assembled from named blocks by ``control.interconnect``: an
open assembly (open at u and y), not a loop; every loop is closed by
:func:`railvib.controllers.design.close`. Units: SI (N, V, m, m/s^2).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import control

from ..model import vehicle, ACC_OUTPUTS, DEFL_OUTPUTS, CONTROL_INPUTS, TRACK_INPUTS
from ..params import VehicleParams
from ..actuators.piezo import PiezoParams, resolve
from ..actuators.placement import Configuration
from .weights import Weights, _siso

__all__ = ["PIEZO_INPUTS", "MEASUREMENTS", "DISTURBANCE_INPUTS", "NOISE_INPUTS",
           "design_vehicle", "generalized_plant"]


#: Piezo voltage inputs of the vehicle model (configuration 3), V.
PIEZO_INPUTS = ["V_1", "V_2", "V_3"]
#: Measured outputs of the generalized plant (accelerations + noise), m/s^2.
MEASUREMENTS = ["ym_L", "ym_C", "ym_R"]
#: Unit-intensity exogenous inputs of the generalized plant.
DISTURBANCE_INPUTS = ["d_front", "d_rear"]
#: Unit-intensity sensor-noise inputs of the generalized plant (scaled by W_n = V^(1/2)).
NOISE_INPUTS = ["n_L", "n_C", "n_R"]

_REGULATED = ACC_OUTPUTS + DEFL_OUTPUTS       # y of (8.19)
_ALL_INPUTS = CONTROL_INPUTS + PIEZO_INPUTS   # u of (8.14)


def design_vehicle(p: VehicleParams, piezo: PiezoParams, config: Configuration,
                   n_modes: int = 2) -> control.StateSpace:
    """The full flexible vehicle with the piezo actuators of ``config``
    (configuration 3 in the thesis) and no piezo sensors: inputs ``u_L, u_R,
    w_front, w_rear, V_1..V_3``, outputs ``acc_L, acc_C, acc_R, defl_L,
    defl_R``."""
    if not isinstance(p, VehicleParams):
        raise TypeError("p must be a railvib.params.VehicleParams")
    if not isinstance(config, Configuration):
        raise TypeError("config must be a railvib.actuators.placement.Configuration")
    return vehicle(p, flexible=True, n_modes=n_modes, actuators=config.actuators,
                   piezo=resolve(piezo))


def _inputs(piezo_inputs: bool):
    return list(_ALL_INPUTS if piezo_inputs else CONTROL_INPUTS)


def generalized_plant(G: control.StateSpace, weights: Weights,
                      piezo_inputs: bool = True) -> control.StateSpace:
    """Generalized plant P of (8.7), (8.12), Fig. 8.5, built from names.

    Inputs ``d_front, d_rear, n_L, n_C, n_R`` (unit white noise), then the
    controls ``u_L, u_R`` (N) [and ``V_1..V_3`` (V)]. Outputs ``z_acc_L,
    z_acc_C, z_acc_R, z_defl_L, z_defl_R, z_u_L, z_u_R`` [``z_V_1..z_V_3``],
    then ``ym_L, ym_C, ym_R`` (m/s^2). Exogenous inputs first, measurements
    last, as :func:`~railvib.controllers.h2_riccati.h2_synthesis` /
    :func:`~railvib.controllers.hinf_riccati.hinf_synthesis` expect.
    """
    if not isinstance(weights, Weights):
        raise TypeError("weights must be a centralized.Weights")
    u = _inputs(piezo_inputs)
    missing = [s for s in u + TRACK_INPUTS if s not in G.input_labels]
    missing += [s for s in _REGULATED if s not in G.output_labels]
    if missing:
        raise KeyError(f"signals {missing} not in the vehicle model")
    Wd = sla.sqrtm(np.asarray(weights.W, float)).real
    Wn = sla.sqrtm(np.asarray(weights.V, float)).real
    veh = control.ss(G.A, G.B, G.C, G.D, inputs=G.input_labels, outputs=G.output_labels,
                     states=G.state_labels, name="G")
    blocks = [veh,
              control.ss([], [], [], Wd, inputs=DISTURBANCE_INPUTS, outputs=TRACK_INPUTS,
                         name="W_d"),
              control.ss([], [], [], np.hstack([np.eye(3), Wn]),
                         inputs=ACC_OUTPUTS + NOISE_INPUTS, outputs=MEASUREMENTS,
                         name="sensors")]
    for k, sig in enumerate(_REGULATED):
        w = _siso(weights.W_y[k], f"W_y[{k}]")
        blocks.append(control.ss(w.A, w.B, w.C, w.D, inputs=[sig], outputs=[f"z_{sig}"],
                                 name=f"Wy_{sig}"))
    for k, sig in enumerate(u):
        w = _siso(weights.W_u[k], f"W_u[{k}]")
        blocks.append(control.ss(w.A, w.B, w.C, w.D, inputs=[sig], outputs=[f"z_{sig}"],
                                 name=f"Wu_{sig}"))
    z = [f"z_{s}" for s in _REGULATED + u]
    P = control.interconnect(blocks, inputs=DISTURBANCE_INPUTS + NOISE_INPUTS + u,
                             outputs=z + MEASUREMENTS, name="P",
                             check_unused=False)
    return control.ss(P.A, P.B, P.C, P.D, inputs=P.input_labels, outputs=P.output_labels,
                      states=P.state_labels, name="P")
