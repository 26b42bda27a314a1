import pytest

from railvib.params import thesis_defaults
from railvib.model import vehicle


@pytest.fixture(scope="session")
def p():
    return thesis_defaults()


@pytest.fixture(scope="session")
def rigid(p):
    return vehicle(p, flexible=False)


@pytest.fixture(scope="session")
def flexible(p):
    return vehicle(p, flexible=True, n_modes=2)
