"""The receding horizon of section 8.5, verified against the fixed gain.

Table 8.4 is computed from the gain of one LMI solve (``mpc.fixed_gain``)
by the exact covariance; this test makes the claim behind that a check: a
receding-horizon run (``mpc.simulate_mpc``) of 1 s with a re-solve every 40
samples (25 LMI solves) against the fixed gain on the same seeded track
(``mpc.simulate_fixed``, same seed and duration), RMS compared per signal.

Model: the 'with piezo' row with one bending mode (12 states, the state
dimension (8.38) prints, reading E8.5); Table 8.4 changes by < 0.2 %
between the one- and two-mode models (chapter 8 notebook).

Measured on the 12-state model (relative RMS difference, receding horizon
minus fixed gain, seed 0). Over 2 s: with a re-solve every 40 samples,
accelerations +0.02/+0.12/+0.03 %, deflections -0.01/+0.03 %, forces
+0.02/+0.05 %, voltages +0.32 %; every 20 samples (twice the solves),
-0.17/+0.09/-0.19 %, -0.04/+0.006 %, -0.04/+0.08 %, -0.82 %. Over the 1 s
run used here: every 40 samples -0.07/-0.01/-0.03 %, -0.03/+0.04 %,
-0.01/+0.07 %, -0.30 %; every 20, -0.02/-0.01/-0.16 %, -0.01/+0.02 %,
0.00/+0.07 %, -0.89 %. The tolerances are about twice the worst of each
group over all four.
"""

import numpy as np
import pytest

from railvib.controllers import mpc

DURATION, EVERY, SEED = 1.0, 40, 0

#: Relative RMS tolerance per signal group (~2x the measured worst, module doc).
RTOL = {"acc": 4e-3, "defl": 1e-3, "u": 2e-3, "V": 1.7e-2}
SIGNALS = mpc.MPC_OUTPUTS + ["u_L", "u_R", "V_1", "V_2", "V_3"]


@pytest.fixture(scope="module")
def runs(p, cal):
    sysd = mpc.discrete_model(p, cal.piezo(), cal.configuration(3), n_modes=1)
    lmi = mpc.MixedLMI(sysd)
    F = mpc.fixed_gain(lmi).F
    rh = mpc.simulate_mpc(lmi, p, DURATION, seed=SEED, every=EVERY, progress=False)
    fx = mpc.simulate_fixed(sysd, F, p, DURATION, seed=SEED)
    return lmi, F, rh, fx


@pytest.mark.slow
def test_receding_horizon_run_is_long_and_re_solved(runs):
    lmi, F, rh, fx = runs
    n = int(round(DURATION / mpc.TS))
    assert rh.every == EVERY and rh.t.size == n == fx["t"].size
    # first solve at the first nonzero state (k = 1), then every EVERY samples
    assert len(rh.steps) == (n - 1 + EVERY - 1) // EVERY >= n // EVERY
    for st in rh.steps:
        assert np.abs(np.linalg.eigvals(lmi.A + lmi.B2 @ st.F)).max() < 1
    dF = [np.linalg.norm(st.F - F) / np.linalg.norm(F) for st in rh.steps]
    assert np.median(dF) < 1e-2


@pytest.mark.slow
@pytest.mark.parametrize("name", SIGNALS)
def test_receding_horizon_rms_matches_the_fixed_gain(runs, name):
    _, _, rh, fx = runs
    r_rh = np.sqrt(np.mean(rh.signals[name] ** 2))
    r_fx = np.sqrt(np.mean(fx[name] ** 2))
    assert r_fx > 0
    assert r_rh == pytest.approx(r_fx, rel=RTOL[name.split("_")[0]]), (name, r_rh / r_fx - 1)
