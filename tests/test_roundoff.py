"""Results do not depend on round-off: the whole scorecard at inputs moved by 1e-10.

Another CPU (its BLAS kernels) or library build changes the last bits of
every intermediate result; a computation whose answer then moves by more
than the printed precision succeeds on one machine and fails on another.
This test moves every floating-point vehicle parameter by a seeded relative
1e-10 (far below any printed digit, far above round-off), refits the
calibrated constants at those parameters, recomputes every printed entry
of every chapter and asserts that each value moves by less than a
thousandth of the entry's strict allowance (2 % or one unit of the last
printed digit): far below anything a status could notice. An LMI solved to
the solver's tolerance (Table 8.4's gain) moves by about 1e-5 relative and
passes; a computation that amplifies round-off to per cent does not.
"""

import dataclasses

import numpy as np
import pytest

from railvib.params import thesis_defaults
from railvib.thesis import calibrations, scorecard

RELATIVE_INPUT = 1e-10
#: Share of an entry's strict allowance a round-off-level change may move it.
SHARE_OF_ALLOWANCE = 1e-3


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
        allowance = max(0.02 * abs(e.thesis), 10.0 ** (-e.decimals))
        if not abs(w - v) <= SHARE_OF_ALLOWANCE * allowance:
            bad.append(f"{key}: {v:.10g} -> {w:.10g} ({abs(w - v) / allowance:.1e} of its "
                       "allowance)")
    assert not bad, f"{len(bad)} entries move with a 1e-10 change of the inputs:\n" + "\n".join(bad)
