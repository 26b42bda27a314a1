"""The centralized controllers as designs: H2, H-infinity, the LQG equivalent (sections 8.3-8.4).

Each design function takes the vehicle parameters, a
:class:`railvib.controllers.weights.Weights`, whether the piezo inputs are
used, the piezo constants and the placement configuration, and chains the
jobs of the other modules: the design vehicle (8.3)
(:func:`railvib.controllers.generalized_plant.design_vehicle`), its
generalized plant (8.7), Fig. 8.5
(:func:`railvib.controllers.generalized_plant.generalized_plant`), a
synthesis (:func:`railvib.controllers.h2_riccati.h2_synthesis`,
:func:`railvib.controllers.hinf_riccati.hinf_synthesis` or
:func:`railvib.controllers.hinf_lmi.hinf_lmi`), and one named controller
block in a :class:`railvib.controllers.design.Design`:

* :func:`h2_design`: section 8.3, Tables 8.1-8.2;
* :func:`hinf_design`: the central H-infinity controller of section 8.4,
  Table 8.3;
* :func:`hinf_lmi_design`: the same plant by the LMI route of section 8.4.2;
* :func:`lqg_equivalent`: the chapter-6 LQG structure with the same constant
  weights, which section 8.3 says the H2 controller reduces to.

One controller K(s) measures the three body accelerations and drives both
secondary-suspension actuators and the three piezo stack actuators (8.4),
(8.13)-(8.14). Controllers follow u = K y_m; they are renamed to read the
true accelerations ``acc_L, acc_C, acc_R`` when closed around the vehicle
(the sensor noise enters only the design). The closed loops and their RMS
are in :mod:`railvib.controllers.centralized_loops`.
"""

from __future__ import annotations

import numpy as np
import control

from .lqg import riccati_regulator, kalman_bucy
from ..model import ACC_OUTPUTS, TRACK_INPUTS
from ..params import VehicleParams
from ..actuators.piezo import PiezoParams
from ..actuators.placement import Configuration
from .design import Design
from .weights import Weights
from .generalized_plant import design_vehicle, generalized_plant, _inputs, _REGULATED
from .h2_riccati import h2_synthesis
from .hinf_riccati import hinf_synthesis
from .hinf_lmi import hinf_lmi

__all__ = ["h2_design", "hinf_design", "lqg_equivalent", "hinf_lmi_design"]


def _design(K: control.StateSpace, P, G, weights, method: str, gamma=float("nan"),
            gamma_opt=float("nan"), X=None, Y=None) -> Design:
    """A centralized :class:`~railvib.controllers.design.Design`: the one block
    ``K`` (named StateSpace, inputs ``acc_L, acc_C, acc_R`` in m/s^2, outputs
    ``u_L, u_R`` in N [``V_1..V_3`` in V]; u = K y, no sign flip) and its
    info: ``plant`` (the generalized plant P it was designed on), ``vehicle``
    (the design vehicle, also the evaluation model), ``weights`` (the
    :class:`~railvib.controllers.weights.Weights`), ``method`` (``"h2"``,
    ``"hinf"`` central from the Riccati solutions, or ``"hinf_lmi"``),
    ``gamma`` (the H-infinity level the controller guarantees; nan for H2), ``gamma_opt`` (the optimal level;
    nan for H2), ``X``, ``Y`` (H2 Riccati solutions; None for H-infinity)."""
    return Design(K.name, (K,), info=dict(plant=P, vehicle=G, weights=weights, method=method,
                                          gamma=gamma, gamma_opt=gamma_opt, X=X, Y=Y))


def _named_controller(Ak, Bk, Ck, Dk, u, name):
    return control.ss(Ak, Bk, Ck, Dk, inputs=ACC_OUTPUTS, outputs=u,
                      states=[f"k{i}" for i in range(np.asarray(Ak).shape[0])], name=name)


def h2_design(p: VehicleParams, weights: Weights, piezo_inputs: bool,
              piezo: PiezoParams, config: Configuration, n_modes: int = 2,
              name: str | None = None) -> Design:
    """H2 controller of section 8.3 (constant weights by default, (8.16)-(8.21)).

    ``piezo_inputs=False`` designs with the suspension forces only (the
    "without piezo" rows of Tables 8.1-8.2); the evaluation vehicle is the
    same (its voltage inputs are then left at zero).
    """
    G = design_vehicle(p, piezo, config, n_modes)
    P = generalized_plant(G, weights, piezo_inputs)
    u = _inputs(piezo_inputs)
    Ak, Bk, Ck, Dk, X, Y = h2_synthesis(P, 3, len(u))
    K = _named_controller(Ak, Bk, Ck, Dk, u, name or ("K_H2" + ("_piezo" if piezo_inputs else "")))
    return _design(K, P, G, weights, "h2", X=X, Y=Y)


def hinf_design(p: VehicleParams, weights: Weights, piezo_inputs: bool,
                piezo: PiezoParams, config: Configuration, n_modes: int = 2,
                name: str | None = None, margin: float = 1.01) -> Design:
    """H-infinity controller of section 8.4 (weights
    :func:`~railvib.controllers.weights.hinf_weights` by default).
    ``piezo_inputs`` False/True gives C_1/C_2 of Table 8.3; ``margin``: gamma
    over gamma_opt (:func:`~railvib.controllers.hinf_riccati.hinf_synthesis`)."""
    G = design_vehicle(p, piezo, config, n_modes)
    P = generalized_plant(G, weights, piezo_inputs)
    u = _inputs(piezo_inputs)
    K, gamma, gamma_opt = hinf_synthesis(P, 3, len(u), margin)
    Kn = _named_controller(K.A, K.B, K.C, K.D, u, name or ("C_2" if piezo_inputs else "C_1"))
    return _design(Kn, P, G, weights, "hinf", gamma=gamma, gamma_opt=gamma_opt)


def lqg_equivalent(p: VehicleParams, weights: Weights, piezo_inputs: bool,
                   piezo: PiezoParams, config: Configuration,
                   n_modes: int = 2) -> control.StateSpace:
    """The LQG controller (section 6.2 structure,
    :func:`railvib.controllers.lqg.riccati_regulator` and
    :func:`railvib.controllers.lqg.kalman_bucy`) for constant weights: ``Q = C_z'C_z``,
    ``R = D_z'D_z``, ``N = C_z'D_z`` from the error outputs, the filter with
    the track intensity W and sensor noise V. For constant weights it equals
    the H2 controller (section 8.3: LQG is a special case of H2). Named like
    ``Design.controller``."""
    if any(not isinstance(w, (int, float)) for w in weights.W_y + weights.W_u):
        raise ValueError("lqg_equivalent needs constant weights")
    G = design_vehicle(p, piezo, config, n_modes)
    u = _inputs(piezo_inputs)
    iu = [list(G.input_labels).index(s) for s in u]
    iw = [list(G.input_labels).index(s) for s in TRACK_INPUTS]
    reg = [list(G.output_labels).index(s) for s in _REGULATED]
    A = np.asarray(G.A, float)
    B, Bw = np.asarray(G.B, float)[:, iu], np.asarray(G.B, float)[:, iw]
    Wy = np.diag(weights.W_y)
    Wu = np.diag(weights.W_u[:len(u)])
    Cz = np.vstack([Wy @ np.asarray(G.C, float)[reg], np.zeros((len(u), A.shape[0]))])
    Dz = np.vstack([Wy @ np.asarray(G.D, float)[np.ix_(reg, iu)], Wu])
    K_r, _ = riccati_regulator(A, B, Cz.T @ Cz, Dz.T @ Dz, Cz.T @ Dz)
    Cm = np.asarray(G.C, float)[:3]
    Dm = np.asarray(G.D, float)[np.ix_(range(3), iu)]
    K_f, _ = kalman_bucy(A, Bw, Cm, np.asarray(weights.W, float), np.asarray(weights.V, float))
    Ak = A - K_f @ Cm - (B - K_f @ Dm) @ K_r
    return _named_controller(Ak, K_f, -K_r, np.zeros((len(u), 3)), u, "K_LQG_equiv")


def hinf_lmi_design(p: VehicleParams, weights: Weights, piezo_inputs: bool,
                    piezo: PiezoParams, config: Configuration, n_modes: int = 2,
                    gamma: float | None = None, margin: float = 1.01,
                    name: str | None = None, lmi=None) -> Design:
    """H-infinity controller of section 8.4 by the LMI route of the thesis
    (:func:`~railvib.controllers.hinf_lmi.hinf_lmi`) on the plant of :func:`hinf_design`.

    ``gamma=None``: ``margin`` times the LMI's own minimised level; else the
    level ``gamma`` (e.g. ``margin * hinf_design(...).gamma_opt`` to compare
    with the central controller at the same level). The controller is proper
    (D_k != 0) and generally not the central one; its closed-loop norm is
    checked against the level (:func:`~railvib.controllers.hinf_lmi.hinf_lmi`).
    ``gamma_opt`` of the returned :class:`~railvib.controllers.design.Design`
    is the LMI's minimised level (the level divided by ``margin``) when
    ``gamma`` is None, nan otherwise. ``lmi``: a callable with the signature
    of :func:`~railvib.controllers.hinf_lmi.hinf_lmi` used instead of it."""
    G = design_vehicle(p, piezo, config, n_modes)
    P = generalized_plant(G, weights, piezo_inputs)
    u = _inputs(piezo_inputs)
    K, level = (lmi or hinf_lmi)(P, 3, len(u), gamma=gamma, margin=margin)
    Kn = _named_controller(K.A, K.B, K.C, K.D, u,
                           name or ("C_2" if piezo_inputs else "C_1") + " (LMI)")
    g_opt = level / margin if gamma is None else float("nan")
    return _design(Kn, P, G, weights, "hinf_lmi", gamma=level, gamma_opt=g_opt)
