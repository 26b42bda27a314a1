"""Section 8.5 MPC (railvib.mpc): the partial implementation's model and LMI set-up."""

import numpy as np
import pytest
import control

from railvib import mpc


@pytest.fixture(scope="module")
def sysd(p):
    return mpc.discrete_model(p)


def test_discrete_model_names_and_shape(sysd):
    assert sysd.dt == pytest.approx(mpc.TS)
    assert sysd.input_labels == ["u_L", "u_R", "V_1", "V_2", "V_3", "w_front", "w_rear"]
    assert sysd.output_labels == mpc.MPC_OUTPUTS
    assert sysd.nstates == 14
    # ZOH of a stable plant: spectral radius below 1, very close to it at 1 ms
    rho = np.abs(np.linalg.eigvals(np.asarray(sysd.A))).max()
    assert 0.99 < rho < 1


def test_lmi_is_dpp_and_sized(sysd):
    L = mpc.MixedLMI(sysd, wbar=0.01)
    assert L.problem.is_dcp(dpp=True)
    assert L.n == 14 and L.nu == 5
    assert L.Cz.shape == (10, 14) and L.Dzu.shape == (10, 5)


def test_invalid_inputs_raise(p, sysd):
    with pytest.raises(ValueError, match="wbar"):
        mpc.MixedLMI(sysd)
    with pytest.raises(ValueError, match="discrete"):
        mpc.MixedLMI(control.ss(-np.eye(1), np.ones((1, 7)), np.ones((5, 1)),
                                np.zeros((5, 7))), wbar=1.0)
    with pytest.raises(ValueError):
        mpc.discrete_model(p, Ts=0.0)
    L = mpc.MixedLMI(sysd, wbar=0.01)
    with pytest.raises(ValueError, match="shape"):
        L.solve(np.zeros(3))
