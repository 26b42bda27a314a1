"""The one sampled simulator (railvib.controllers.sampled) against the modal route.

``sampled.simulate`` steps ``x(k+1) = A x + B_2 law(x) + B_1 w(k)`` one
sample at a time for any law; ``mpc.simulate_fixed`` runs a fixed gain by
modal recursion of ``A + B_2 F`` (eigen-decomposition, no loop per sample).
Two independent routes to the same samples: they must agree to round-off.
The receding-horizon law (``mpc.RecedingLaw``) is checked for its solve
schedule and for starting again on ``reset``.
"""

import numpy as np
import pytest

from railvib.controllers import mpc, sampled


@pytest.fixture(scope="module")
def plant(p, cal):
    sysd = mpc.discrete_model(p, cal.piezo(), cal.configuration(3), n_modes=1)
    return sysd, mpc.weighted_plant(sysd)


@pytest.fixture(scope="module")
def gain(plant):
    sysd, _ = plant
    return mpc.central_gain(sysd)[0]


def test_gain_law_equals_the_modal_route(p, plant, gain):
    sysd, pl = plant
    rec = sampled.simulate(sampled.GainLaw(gain), pl, p, 0.5, seed=3)
    fx = mpc.simulate_fixed(sysd, gain, p, 0.5, seed=3)
    assert rec.t.size == fx["t"].size == 500
    for name in mpc.MPC_OUTPUTS + list(pl.inputs):
        a, b = rec.signals[name], fx[name]
        assert np.max(np.abs(b)) > 0, name
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(b)), name


def test_passive_law_is_the_open_loop(p, plant):
    sysd, pl = plant
    zero = np.zeros((pl.B2.shape[1], pl.A.shape[0]))
    rec = sampled.simulate(sampled.PassiveLaw(pl.B2.shape[1]), pl, p, 0.4, seed=1)
    fx = mpc.simulate_fixed(sysd, zero, p, 0.4, seed=1)
    acc = fx["acc_C"]
    assert np.max(np.abs(rec.signals["acc_C"] - acc)) <= 1e-9 * np.max(np.abs(acc))
    assert np.all(rec.signals["u_L"] == 0)
    assert np.all(np.isinf(rec.u_max))


def test_a_law_of_the_wrong_size_is_refused(p, plant):
    _, pl = plant
    with pytest.raises(ValueError, match="must return 5 inputs"):
        sampled.simulate(lambda x: np.zeros(2), pl, p, 0.01)
    with pytest.raises(ValueError, match="duration"):
        sampled.simulate(sampled.PassiveLaw(5), pl, p, 0.0)


@pytest.mark.slow
def test_receding_law_solves_on_schedule_and_resets(p, plant):
    sysd, _ = plant
    lmi = mpc.MixedLMI(sysd)
    law = mpc.RecedingLaw(lmi, every=20)
    first = sampled.simulate(law, lmi, p, 0.05, seed=2)
    # from rest: u = 0 at k = 0, first solve at the first nonzero state (k = 1),
    # then at k = 21, 41
    assert len(law.steps) == 3 and len(law.solve_seconds) == 3
    assert np.all(first.signals["u_L"][:1] == 0) and first.signals["u_L"][1] != 0
    again = sampled.simulate(law, lmi, p, 0.05, seed=2)
    assert len(law.steps) == 3          # reset: the schedule starts again
    for name in ("acc_C", "u_L", "V_1"):
        a, b = first.signals[name], again.signals[name]
        assert np.max(np.abs(a - b)) <= 1e-6 * np.max(np.abs(a)), name
