"""Results do not depend on round-off: the whole scorecard at inputs moved by 1e-10.

Another CPU (its BLAS kernels) or library build changes the last bits of
every intermediate result; a computation whose answer then moves by more
than the printed precision succeeds on one machine and fails on another.
This test moves every floating-point vehicle parameter by a seeded relative
1e-10 (far below any printed digit, far above round-off), refits the
calibrated constants at those parameters, recomputes every printed entry
of every chapter and asserts that each value moves by less than a
thousandth of the entry's strict allowance (2 % or one unit of the last
printed digit): far below anything a status could notice. The exceptions are
named in SOLVER_LIMITED (an LMI solved to the solver's stopping tolerance).
Before the central H-infinity controller was computed from accurate Riccati
solutions, Table 8.3 moved by up to 1.4 % here.
"""

import dataclasses

import numpy as np
import pytest

from railvib.params import thesis_defaults
from railvib.thesis import calibrations, scorecard

RELATIVE_INPUT = 1e-10
#: Share of an entry's strict allowance a round-off-level change may move it.
SHARE_OF_ALLOWANCE = 1e-3
#: Tables computed from an interior-point LMI solution (the MPC gain of Table
#: 8.4, stopped at a relative gap of 1e-7, and chapter 9's MPC row built on
#: it): a change of the inputs moves the solver's stopping point, by about
#: 2e-5 relative in the voltages. Allowed ten times the share, and no more.
SOLVER_LIMITED = dict.fromkeys(scorecard.SOLVER_LIMITED, 1e-2)


def perturbed_parameters(seed=0, size=RELATIVE_INPUT):
    p = thesis_defaults()
    rng = np.random.default_rng(seed)
    changes = {}
    for field in dataclasses.fields(p):
        value = getattr(p, field.name)
        if isinstance(value, float) and value != 0.0:
            changes[field.name] = value * (1 + size * rng.uniform(-1, 1))
    return dataclasses.replace(p, **changes), sorted(changes)


@pytest.mark.slow
def test_every_entry_is_insensitive_to_round_off_level_changes(p, cal):
    q, moved = perturbed_parameters()
    assert len(moved) >= 12
    base = scorecard.reproduce(p, cal)
    again = scorecard.reproduce(q, calibrations.fit(q))
    entries = {e.key: e for e in scorecard.published()}
    bad = []
    for key, v in base.items():
        w, e = again[key], entries[key]
        if e.erratum is not None:        # an impossible printed value (e.g. E5.1's exact zeros)
            continue
        allowance = scorecard.strict_allowance(e)
        share = next((v_ for k_, v_ in SOLVER_LIMITED.items() if key.startswith(k_)),
                     SHARE_OF_ALLOWANCE)
        if not abs(w - v) <= share * allowance:
            bad.append(f"{key}: {v:.10g} -> {w:.10g} ({abs(w - v) / allowance:.1e} of its "
                       "allowance)")
    assert not bad, f"{len(bad)} entries move with a 1e-10 change of the inputs:\n" + "\n".join(bad)
