"""H-infinity synthesis: the optimal level by the Riccati conditions
(centralized.hinf_gamma_opt), the LMI route (hinf_lmi, hinf_lmi_gamma) and the
central controller (hinf_synthesis), each checked against the others and against
a closed-loop norm computed here by a second route (railvib.norms "peak": a
frequency search, not the ab13dd the synthesis code checks itself with).

control.hinfsyn is never a reference: the level it returns is wrong on some plants.
"""

import dataclasses

import numpy as np
import pytest
import control

from railvib import norms
from railvib.controllers import centralized as c
from railvib.model import ACC_OUTPUTS
from railvib.thesis import ch8

#: The LMI optimum is an infimum approached with X or Y unbounded, so Clarabel
#: stops above the Riccati optimum: by up to 0.2 % on the random plants below
#: (nearly unstabilisable ones), a few 1e-4 on the chapter-8 plants. Below it
#: only by the bracket of hinf_gamma_opt (rtol 1e-9) and the solver's
#: feasibility tolerance.
LMI_ABOVE = {"random": 3e-3, "ch8": 1e-3}
LMI_BELOW = 2e-6


def _random_plant(seed, n=5, nw=2, nz=3, nmeas=2, ncon=1):
    """Seeded plant; odd seeds have an unstable A (stabilizable and detectable:
    B2, C2 dense), seeds 2, 5, 8 a nonzero D11, every seed D22 != 0."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    if seed % 2:
        A -= (np.linalg.eigvals(A).real.max() - 0.3 - 0.5 * rng.random()) * np.eye(n)
    else:
        A -= (np.linalg.eigvals(A).real.max() + 0.5 + rng.random()) * np.eye(n)
    B = rng.standard_normal((n, nw + ncon))
    C = rng.standard_normal((nz + nmeas, n))
    D = np.zeros((nz + nmeas, nw + ncon))
    D[:nz, nw:] = rng.standard_normal((nz, ncon))          # D12 full column rank
    D[nz:, :nw] = rng.standard_normal((nmeas, nw))         # D21 full row rank
    D[nz:, nw:] = 0.1 * rng.standard_normal((nmeas, ncon))  # D22 != 0
    if seed % 3 == 2:
        D[:nz, :nw] = 0.3 * rng.standard_normal((nz, nw))  # D11 != 0
    return control.ss(A, B, C, D), nmeas, ncon


SEEDS = range(10)


def _closed_loop_norm(P, K, nmeas, ncon):
    """(spectral abscissa, H-infinity norm by the frequency search) of Fl(P, K)."""
    cl = P.lft(K, ncon, nmeas)
    cl = control.ss(cl.A, cl.B, cl.C, cl.D)
    abscissa = np.linalg.eigvals(np.asarray(cl.A)).real.max()
    return abscissa, (norms.hinf_norm(cl, "peak") if abscissa < 0 else np.inf)


def _assert_admissible(P, K, nmeas, ncon, gamma):
    abscissa, norm = _closed_loop_norm(P, K, nmeas, ncon)
    assert abscissa < 0
    assert norm <= gamma * (1 + 1e-6), (norm, gamma)
    return norm


def test_random_plants_cover_unstable_and_feedthrough():
    kinds = [(_random_plant(s)[0]) for s in SEEDS]
    unstable = [np.linalg.eigvals(np.asarray(P.A)).real.max() > 0 for P in kinds]
    assert sum(unstable) == 5
    assert sum(np.any(np.asarray(P.D)[:3, :2]) for P in kinds) == 3


@pytest.mark.parametrize("seed", SEEDS)
def test_random_plants_gamma_and_controllers(seed):
    P, nmeas, ncon = _random_plant(seed)
    gopt = c.hinf_gamma_opt(P, nmeas, ncon)
    g_lmi = c.hinf_lmi_gamma(P, nmeas, ncon)
    assert gopt * (1 - LMI_BELOW) <= g_lmi <= gopt * (1 + LMI_ABOVE["random"])
    # the LMI controller from the default call, at 1.01 times the LMI minimum
    K, gamma = c.hinf_lmi(P, nmeas, ncon)
    assert gamma == pytest.approx(1.01 * g_lmi, rel=1e-9)
    norm = _assert_admissible(P, K, nmeas, ncon, gamma)
    assert norm >= gopt * (1 - 1e-6)                # nothing beats the optimum
    # the central controller at 1.01 gamma_opt
    Kc, gc, gopt_c = c.hinf_synthesis(P, nmeas, ncon)
    assert gopt_c == gopt and gc == pytest.approx(1.01 * gopt, rel=1e-12)
    assert _assert_admissible(P, Kc, nmeas, ncon, gc) >= gopt * (1 - 1e-6)


@pytest.mark.parametrize("seed", SEEDS)
def test_gamma_opt_is_tight(seed):
    """Independent of the Riccati bisection: 0.1 % below gamma_opt the LMI has
    no strictly feasible point; 0.1 % above it a controller exists and reaches
    the level (the LMI's on the stable plants; on the unstable ones the LMI's
    margin is then at the solver's precision, and the central controller is
    the witness)."""
    P, nmeas, ncon = _random_plant(seed)
    gopt = c.hinf_gamma_opt(P, nmeas, ncon)
    with pytest.raises(ArithmeticError, match="no H-infinity controller at gamma"):
        c.hinf_lmi(P, nmeas, ncon, gamma=0.999 * gopt)
    if seed % 2 == 0:
        K, gamma = c.hinf_lmi(P, nmeas, ncon, gamma=1.001 * gopt)
    else:
        K, gamma, _ = c.hinf_synthesis(P, nmeas, ncon, margin=1.001)
    assert gamma == pytest.approx(1.001 * gopt, rel=1e-12)
    _assert_admissible(P, K, nmeas, ncon, gamma)


def test_unstabilizable_and_undetectable_plants_are_refused():
    P, nmeas, ncon = _random_plant(1)
    A, B, C, D = (np.asarray(M, float).copy() for M in (P.A, P.B, P.C, P.D))
    n = A.shape[0]
    # an unstable mode (+0.5) that drives the others but that the controls
    # cannot reach (a disturbance does)
    A2 = np.block([[A, np.ones((n, 1))], [np.zeros((1, n)), np.array([[0.5]])]])
    B2 = np.vstack([B, np.zeros((1, B.shape[1]))])
    B2[n, 0] = 1.0
    C2 = np.hstack([C, np.ones((C.shape[0], 1))])
    plant = control.ss(A2, B2, C2, D)
    for f in (c.hinf_gamma_opt, c.hinf_lmi, c.hinf_lmi_gamma, c.hinf_synthesis):
        with pytest.raises(ValueError, match="not stabilizable"):
            f(plant, nmeas, ncon)
    # the dual: driven by the others, invisible in the measurements
    A3 = np.block([[A, np.zeros((n, 1))], [np.ones((1, n)), np.array([[0.5]])]])
    B3 = np.vstack([B, np.ones((1, B.shape[1]))])
    C3 = np.hstack([C, np.zeros((C.shape[0], 1))])
    C3[0, n] = 1.0                                        # an error output sees it
    with pytest.raises(ValueError, match="not detectable"):
        c.hinf_lmi(control.ss(A3, B3, C3, D), nmeas, ncon)
    # stable but unreachable is fine: only unstable modes must be reached
    A4 = np.block([[A, np.ones((n, 1))], [np.zeros((1, n)), np.array([[-0.5]])]])
    assert c.hinf_gamma_opt(control.ss(A4, B2, C2, D), nmeas, ncon) > 0


def test_guards():
    P, nmeas, ncon = _random_plant(0)
    A, B, C, D = (np.asarray(M) for M in (P.A, P.B, P.C, P.D))
    with pytest.raises(ValueError, match="continuous"):
        c.hinf_lmi(control.ss(A, B, C, D, 0.01), nmeas, ncon)
    D0 = D.copy(); D0[:3, 2:] = 0
    with pytest.raises(ValueError, match="D12 = 0"):
        c.hinf_lmi(control.ss(A, B, C, D0), nmeas, ncon)
    B2, C2, D2 = np.hstack([B, B[:, 2:]]), C, np.hstack([D, D[:, 2:]])
    with pytest.raises(ValueError, match="D12 is rank deficient"):
        c.hinf_lmi(control.ss(A, B2, C2, D2), nmeas, 2)
    D3 = D.copy(); D3[4, :2] = D3[3, :2]
    with pytest.raises(ValueError, match="D21 is rank deficient"):
        c.hinf_lmi(control.ss(A, B, C, D3), nmeas, ncon)
    with pytest.raises(ValueError, match="gamma"):
        c.hinf_lmi(P, nmeas, ncon, gamma=-1.0)
    with pytest.raises(ValueError, match="margin"):
        c.hinf_lmi(P, nmeas, ncon, margin=1.0)
    with pytest.raises(ValueError, match="rtol"):
        c.hinf_gamma_opt(P, nmeas, ncon, rtol=0.0)


# ---------------------------------------------------------------------------
# The chapter-8 plants (C_1: 24 states, C_2: 30)
# ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def ch8_designs(p, cal):
    return {on: ch8.design(p, cal, "8.3", on) for on in (False, True)}


def _ncon(d):
    return len(d.controller.output_labels)


@pytest.mark.slow
@pytest.mark.parametrize("on", [False, True], ids=["C_1", "C_2"])
def test_chapter_8_lmi_default(ch8_designs, on):
    """The default call (1.01 x the LMI minimum) near gamma_opt, admissible;
    the call at 1.01 gamma_opt is checked on the round-off copies below."""
    d = ch8_designs[on]
    P, ncon = d.plant, _ncon(d)
    K, gamma = c.hinf_lmi(P, 3, ncon)
    g_lmi = gamma / 1.01
    assert d.gamma_opt * (1 - LMI_BELOW) <= g_lmi <= d.gamma_opt * (1 + LMI_ABOVE["ch8"])
    _assert_admissible(P, K, 3, ncon, gamma)


@pytest.mark.slow
def test_chapter_8_gamma_opt_is_tight(ch8_designs):
    """C_1: the LMI is infeasible 0.1 % below gamma_opt and its controller
    reaches 0.1 % above it."""
    d = ch8_designs[False]
    with pytest.raises(ArithmeticError, match="no H-infinity controller at gamma"):
        c.hinf_lmi(d.plant, 3, 2, gamma=0.999 * d.gamma_opt)
    K, gamma = c.hinf_lmi(d.plant, 3, 2, gamma=1.001 * d.gamma_opt)
    _assert_admissible(d.plant, K, 3, 2, gamma)


def _perturbed(P, rng, rel=1e-10):
    """P with every entry of A, B, C, D multiplied by (1 + rel * N(0, 1))."""
    A, B, C, D = (np.asarray(M, float) for M in (P.A, P.B, P.C, P.D))
    A, B, C, D = (M * (1 + rel * rng.standard_normal(M.shape)) for M in (A, B, C, D))
    return control.ss(A, B, C, D, inputs=P.input_labels, outputs=P.output_labels)


@pytest.mark.slow
@pytest.mark.parametrize("on", [False, True], ids=["C_1", "C_2"])
def test_chapter_8_round_off(p, ch8_designs, on):
    """Round-off of the size that differs between CPUs (1e-10 relative, every
    entry) moves gamma_opt by < 1e-8 and the Table 8.3 RMS of the central
    controller by < 1e-7 (slycot's sb10fd controller moved them by ~1e-4,
    which is why the design builds the central controller from the Riccati
    solutions), and does not break the LMI controller at 1.01 gamma_opt."""
    d = ch8_designs[on]
    ncon = _ncon(d)
    base = c.design_rms(p, d)
    rng = np.random.default_rng(17)
    margin = d.info["gamma"] / d.info["gamma_opt"]      # the calibrated level (E8.6)
    for copy in range(2):
        Pp = _perturbed(d.plant, rng)
        K, gamma, gopt = c.hinf_synthesis(Pp, 3, ncon, margin=margin)
        assert gopt == pytest.approx(d.gamma_opt, rel=1e-8)
        Kn = control.ss(K.A, K.B, K.C, K.D, inputs=ACC_OUTPUTS,
                        outputs=d.controller.output_labels, name=d.controller.name)
        rms = c.design_rms(p, dataclasses.replace(
            d, blocks=(Kn,), info={**d.info, "plant": Pp, "gamma": gamma, "gamma_opt": gopt}))
        assert rms.keys() == base.keys()
        for out, value in base.items():
            assert rms[out] == pytest.approx(value, rel=1e-7), out
        if copy == 0:                    # one LMI reconstruction (the slow part)
            K, gamma = c.hinf_lmi(Pp, 3, ncon, gamma=1.01 * gopt)
            assert gamma == 1.01 * gopt
            assert np.any(np.asarray(K.D))                   # proper: not the central one
            _assert_admissible(Pp, K, 3, ncon, gamma)
