"""Display helpers: curves that stay distinguishable, tables that round alike."""

import matplotlib
import numpy as np

from railvib import plots
from railvib.thesis import explore

matplotlib.use("Agg")


def test_twelve_curves_have_twelve_different_styles():
    names = [f"design {k}" for k in range(12)]            # the benchmark's thesis designs
    styles = plots.curve_styles(names, highlight={"design 5"})
    pairs = {(s["color"], str(s["ls"])) for s in styles.values()}
    assert len(pairs) == len(names)
    for a, b in zip(names, names[1:]):                     # neighbours differ in both
        assert styles[a]["color"] != styles[b]["color"] and styles[a]["ls"] != styles[b]["ls"]
    for k in (0, 1):                                        # the same colour ten places on
        a, b = styles[names[k]], styles[names[k + 10]]
        assert a["color"] == b["color"] and a["ls"] != b["ls"]
    assert styles["design 5"]["ls"] == "--" and styles["design 5"]["lw"] > styles["design 4"]["lw"]
    assert all(s["ls"] != "--" for n, s in styles.items() if n != "design 5")


def test_explore_table_shows_the_same_decimals_for_one_unit():
    table = explore.display_table(explore.compute(speed_kmh=250.0))
    for col in table.columns:
        unit = col.rsplit("(", 1)[1].rstrip(")")
        decimals = {len(v.split(".")[1]) for v in table[col]}
        assert decimals == {explore.DECIMALS[unit]}, col
    assert np.isclose(float(table.loc["skyhook", "u_L (kN)"]),
                      explore.compute(speed_kmh=250.0).table.loc["skyhook", "u_L"], atol=0.005)
