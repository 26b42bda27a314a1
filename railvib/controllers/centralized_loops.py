"""Closed loops of the centralized designs and their RMS (thesis Tables 8.1-8.3).

* :func:`centralized_loop`: the vehicle with a centralized controller,
  closed by :func:`railvib.controllers.design.close` (the one loop builder);
* :func:`design_rms`: the RMS of a design's loop under the thesis track, in
  the tables' units;
* :func:`performance_loop`: the closed loop of the generalized plant, w ->
  z, the system whose H2 or H-infinity norm the design minimises.

The designs are made by :mod:`railvib.controllers.centralized_designs`.
"""

from __future__ import annotations

import control

from .. import assess
from ..model import OUTPUTS
from ..params import VehicleParams
from .design import Design, close
from .generalized_plant import MEASUREMENTS, DISTURBANCE_INPUTS, NOISE_INPUTS

__all__ = ["centralized_loop", "design_rms", "performance_loop"]


def centralized_loop(G: control.StateSpace, controller: control.StateSpace,
               name: str | None = None) -> control.StateSpace:
    """Vehicle ``G`` with a centralized controller (:func:`railvib.controllers.design.close`).

    The controller reads ``acc_L, acc_C, acc_R`` and drives any of ``u_L,
    u_R, V_1..V_3``; inputs it does not drive stay at zero. A proper
    controller (D_k != 0, e.g. from
    :func:`~railvib.controllers.hinf_lmi.hinf_lmi`) makes an algebraic loop
    with the vehicle's feedthrough from u to the accelerations, which
    ``close`` solves. Returns inputs ``w_front, w_rear`` (m/s), outputs
    ``acc_L, acc_C, acc_R`` (m/s^2), ``defl_L, defl_R`` (m) and the
    controller outputs (N, V).
    """
    bad = [s for s in controller.input_labels if s not in G.output_labels]
    bad += [s for s in controller.output_labels if s not in G.input_labels]
    if bad:
        raise KeyError(f"controller signals {bad} do not match the vehicle")
    return close(G, Design(controller.name, (controller,)),
                 outputs=OUTPUTS + list(controller.output_labels),
                 name=name or f"G+{controller.name}")


def design_rms(p: VehicleParams, design: Design) -> dict:
    """RMS of the design's closed loop under the thesis track (exact delayed
    covariance, :func:`railvib.assess.rms`), in the tables' units: %g, mm,
    kN, V."""
    cl = centralized_loop(design.vehicle, design.controller)
    return assess.to_display(assess.rms(cl, p))


def performance_loop(design: Design) -> control.StateSpace:
    """Closed loop of the generalized plant: w = (d_front, d_rear, n_L, n_C,
    n_R) -> z, the system whose H2 / H-infinity norm the design minimises."""
    P = design.plant
    K = design.controller
    ctrl = control.ss(K.A, K.B, K.C, K.D, inputs=MEASUREMENTS, outputs=K.output_labels,
                      states=K.state_labels, name="K")
    z = [s for s in P.output_labels if s.startswith("z_")]
    return close(P, Design("K", (ctrl,)), inputs=DISTURBANCE_INPUTS + NOISE_INPUTS,
                 outputs=z, name="Fl(P,K)")
