"""Draw docs/readme-figure.png, the picture at the top of README.md.

Run once, from the project root, after a change to the model or the plots:

    .venv/bin/python docs/readme_figure.py

Left: the first two free-free bending modes of the car body with the bogie
and centre positions (as Fig. 4.2 of the thesis). Right: the spectrum of the
vertical acceleration at the body centre of the passive car on the thesis
track, rigid-body model against the flexible one (Appendix A inputs only; no
calibrated constant, no controller).
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from railvib import assess, model, plots
from railvib.params import thesis_defaults

OUT = Path(__file__).with_name("readme-figure.png")


def main() -> Path:
    p = thesis_defaults()
    f = np.linspace(0.1, 30.0, 600)
    curves = {name: assess.psd(model.vehicle(p, flexible=flex, n_modes=2), p, f, ["acc_C"])["acc_C"]
              for name, flex in (("rigid body", False), ("flexible body, 2 modes", True))}
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 2.9), dpi=80,
                                      gridspec_kw={"width_ratios": [1.1, 1]})
    plots.mode_shapes(p, n_modes=2, ax=left)
    left.set_title("the car body bends", fontsize=10)
    left.set_xlabel("x along the body from the front (m)")
    plots.psd_comparison(f, curves, ax=right, title="passive car, body-centre acceleration",
                         xlim=(0.1, 30.0))
    right.title.set_fontsize(10)
    right.set_ylim(1e-7, 1e-1)          # the wheelbase-filter notches go far lower
    for ax in (left, right):
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT, metadata={"Software": None})
    plt.close(fig)
    return OUT


if __name__ == "__main__":
    print(main())
