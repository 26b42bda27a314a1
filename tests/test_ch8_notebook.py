"""Claims printed on the chapter-8 page (chapters/ch8_centralized.ipynb).

Table 8.3: the LMI H-infinity controller at the level of the central one
(1.01 gamma_opt for both rows) reproduces the printed table worse than the
central controller (median deviation); it trades higher left and right
accelerations (10-30 % above the central controller's) for slightly smaller
deflections; the central controller's RMS moves by tens of per cent with the
level. Your run: the parameters cell matches ``ch8.your_run``'s defaults, and
Table 8.2's "your run" column follows the run's speed.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from railvib.thesis import ch8, rerun
from railvib.thesis.leads import ch8 as leads8

NOTEBOOK = Path(__file__).resolve().parents[1] / "chapters" / "ch8_centralized.ipynb"
LEVEL = {False: 1.01, True: 1.01}


def _median_dev(printed, values, with_piezo):
    row = "C_2" if with_piezo else "C_1"
    devs = [abs(values[e.quantity[-1]] / e.thesis - 1) for e in printed.select("Table 8.3", row=row)]
    return float(np.median(devs))


@pytest.mark.slow
@pytest.mark.parametrize("with_piezo", [False, True], ids=["C_1", "C_2"])
def test_central_controller_closer_to_table_8_3_than_lmi(p, cal, printed, with_piezo):
    m = LEVEL[with_piezo]
    central = leads8.hinf_rms(p, cal, with_piezo, m)
    lmi = leads8.hinf_rms(p, cal, with_piezo, m, route="lmi")
    d = leads8.hinf_route_design(p, cal, with_piezo, m, route="lmi")
    assert d.method == "hinf_lmi" and np.any(np.asarray(d.controller.D))     # proper, not central
    assert _median_dev(printed, central, with_piezo) < \
        _median_dev(printed, lmi, with_piezo)
    for out in ("acc_L", "acc_R"):                     # "10-30 % above the central"
        assert 1.1 < lmi[out] / central[out] < 1.3
    for out in ("defl_L", "defl_R"):                   # "slightly smaller deflections"
        assert 0.97 < lmi[out] / central[out] < 1.0


def test_central_rms_moves_with_the_level(p, cal):
    variants = {m: leads8.hinf_rms(p, cal, False, m) for m in (1.003, 1.01, 1.02, 1.05)}
    spread = leads8.hinf_route_spread(variants)
    assert spread["acc_L"] > 0.5 and spread["acc_C"] > 0.3
    assert spread["defl_L"] < 0.1


def test_parameters_cell_matches_your_run_defaults():
    nb = json.loads(NOTEBOOK.read_text(encoding="utf-8"))
    first = next(c for c in nb["cells"] if c["cell_type"] == "code")
    assert "parameters" in first["metadata"].get("tags", [])
    scope: dict = {}
    exec("".join(first["source"]), scope)
    values = {k: v for k, v in scope.items() if not k.startswith("__")}
    defaults = rerun.knob_defaults(ch8.your_run)
    assert set(values) == set(defaults)
    assert not rerun.changed(ch8.your_run, values)


def test_your_run_shape(p):
    df = ch8.your_run()
    assert list(df.index) == list(ch8.YOUR_RUN_ROWS)
    assert df.notna().all().all()
    assert df.loc["Hinf C_1", "V_1 (V)"] == 0.0 and df.loc["Hinf C_2", "V_1 (V)"] > 0


def test_table_8_2_your_run_at_the_runs_conditions(p, cal):
    """The "your run" column of Table 8.2 is designed and evaluated at the run's
    speed: at the defaults it is the scorecard's row, at 250 km/h it is not."""
    thesis = ch8.table_8_2_your_run()
    assert thesis == pytest.approx(ch8.rms(p, cal, "8.2", True), rel=1e-12)
    faster = ch8.table_8_2_your_run(speed_kmh=250.0)
    assert set(faster) == set(thesis)
    for out in ("acc_C", "defl_L", "u_L", "V_1"):      # a faster run is rougher everywhere
        assert faster[out] > 1.02 * thesis[out]
