"""The Monte Carlo of the big-peg experiment with calibration drift (new; Ch. II §5), from the committed tables.

The runs are made by ``python -m papers.simunovic1979.montecarlo_unimate`` (minutes, not
part of ``make reproduce``); this figure only reads their tables.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from forceasm.registry import figure
from papers.simunovic1979 import montecarlo_unimate as mu

COLORS = ("#000000", "#0072B2", "#CC79A7", "#56B4E9", "#F0E442", "#009E73", "#D55E00")
LABELS = ("centre 1", "centre 2", "centre 3", "axis 2", "axis 3")


@figure("unimate-montecarlo", title="Monte Carlo of the experiment with calibration errors and drift (new)",
        caption="Kinematic replay of the big-peg sweep, 200 seeded runs: true hole, joint-zero and hand-offset "
                "errors and a linear drift of the joint zeros over the sweep drawn per run "
                "(data/simunovic1979/unimate_montecarlo.toml); encoders = true joints rounded; the robot's belief "
                "kinematics carry the errors. (a) RMS error of the hole-mouth centre and axis at the end of the "
                "sweep, over the Cramér–Rao σ of the estimators' constant-bias model, with 95 % bootstrap "
                "intervals; orange: the nominal hole (no estimate); grey: the drift of the truth itself over the sweep. (b) Per-run mean "
                "normalised innovation (points 21–150) against k_h = 2 (values above 2000, lost runs, in the last bin). (c) The replay against the Drake "
                "re-simulation: the thesis EKF's final errors on the Drake run's trajectory and on the replay of "
                "the same hole, with the same calibration errors (20 seeds), in CRB σ. Tables: "
                "data/simunovic1979/results/unimate_montecarlo.csv, unimate_replay_validation.csv.",
        data={mu.MC: ["seed", "joint_zero_sigma", "link_sigma", "drift_sigma", "hole_sigma", "encoder_variance"],
              "simunovic1979/unimate5000.toml": ["approach_gap", "pivot_distance", "tilt_range", "azimuth_range",
                                                 "true_bias", "experiment_joints"]},
        claims=["unimate-mc-*", "unimate-mating-*"])
def fig_unimate_montecarlo():
    summary, sigma = mu.summary()
    table = mu.runs_table()
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(15.5, 4.8), constrained_layout=True)
    names = list(mu.ESTIMATORS)
    present = set(summary.estimator)
    names = [name for name in names if name in present]
    width = 0.85 / (len(names) + 2)
    for k, name in enumerate([*names, mu.NOMINAL, mu.DRIFT]):
        row = summary.set_index("estimator").loc[name]
        y = np.array([row[f"ratio_{c}"] for c in mu.COMPONENTS])
        lo = np.array([row[f"ratio_{c}_low"] for c in mu.COMPONENTS])
        hi = np.array([row[f"ratio_{c}_high"] for c in mu.COMPONENTS])
        color = {mu.NOMINAL: "#E69F00", mu.DRIFT: "0.7"}.get(name) or COLORS[k]
        label = f"{name} ({int(row.failures)} failed)" if row.failures else name
        ax.bar(np.arange(5) + (k - (len(names) + 1) / 2) * width, y, width, yerr=[y - lo, hi - y], color=color, capsize=2, label=label)
    ax.set_yscale("log")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(range(5), labels=list(LABELS))
    ax.set(ylabel="RMS error / CRB σ", title="(a) final hole pose, 200 runs (smooth: 50, re-linearised: 20)")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=2)
    bins = np.logspace(np.log10(0.5), np.log10(2000), 40)
    for k, name in enumerate(names):
        nis = table[(table.estimator == name) & (table.failed == 0)].nis.to_numpy()
        bx.hist(np.clip(nis, bins[0], bins[-1]), bins=bins, histtype="step", color=COLORS[k], lw=1.3, label=name)
    bx.axvline(2.0, color="k", ls="--", lw=1.0, label="k_h = 2")
    bx.set_xscale("log")
    bx.set(xlabel="mean normalised innovation, points 21–150", ylabel="runs", title="(b) innovation statistic")
    bx.legend(fontsize=7)
    v = mu.validation_table()
    v = v[v.estimator == "thesis EKF"]
    for k, comp in enumerate(mu.COMPONENTS):
        cx.plot(v[f"replay_{comp}"] / sigma[k], v[f"drake_{comp}"] / sigma[k], "o", ms=4, label=LABELS[k])
    lim = np.nanmax(np.abs(cx.get_xlim() + cx.get_ylim()))
    cx.plot([-lim, lim], [-lim, lim], "k-", lw=0.8)
    cx.set(xlabel="replay final error / CRB σ", ylabel="Drake final error / CRB σ",
           title=f"(c) replay vs Drake, thesis EKF (agreement {mu.replay_agreement():.2g} σ RMS)")
    cx.legend(fontsize=7)
    return fig, {"summary": summary, "validation": mu.validation_table()}
