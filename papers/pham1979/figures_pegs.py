"""The chamfer rule of Pham (1979) §6.4 (Fig. 6.10d), drawn from the statics of the
chamfer reaction (:func:`forceasm.pegs.effective_length_ratio`)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from forceasm import data, pegs
from forceasm.registry import figure
from papers.pham1979.recipes_pegs import DATA, reaction_axis_crossing


@figure("6-10d", title="Fig. 6.10d — effective L/d that puts the chamfer reaction through the centre of compliance",
        caption=("Left: the ratio L/d (distance from the peg tip to the centre of compliance over the peg diameter) "
                 "at which the chamfer's reaction on a peg sliding in passes through the centre, against the "
                 "chamfer angle α (face to axis), for several friction coefficients: L/d = 1/(2 tan β) = "
                 "tan(α + atan μ)/2. Markers: the same crossing found by intersecting the reaction line with the "
                 "axis. A 45° chamfer with no friction gives §6.4's 0.5; friction lengthens it. Right: the "
                 "construction to scale for 45°: the reaction at the rim (d/2 off the axis) crosses the axis "
                 "d/2 behind the tip without friction, further back with μ = 0.1."),
        data=[DATA])
def fig_6_10d():
    lo, hi = data.value(DATA, "figure_chamfer_angles")
    mus = data.value(DATA, "figure_mus")
    alpha_deg = np.linspace(lo, hi, 91)
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.5, 4.0), constrained_layout=True,
                                      gridspec_kw={"width_ratios": [1.4, 1.0]})
    rows = []
    for mu in mus:
        ratio = pegs.effective_length_ratio(np.radians(alpha_deg), mu)
        (line,) = left.plot(alpha_deg, ratio, label=f"μ = {mu:g}")
        for a in alpha_deg[::15]:
            crossing = reaction_axis_crossing(np.radians(a), mu)
            left.plot(a, crossing, "o", ms=3.5, color=line.get_color(), mfc="white")
            rows.append({"chamfer_angle_deg": a, "mu": mu, "L_over_d_closed_form":
                         float(pegs.effective_length_ratio(np.radians(a), mu)), "L_over_d_line_intersection": crossing})
    chamfer = data.value(DATA, "chamfer_angle")
    left.axvline(chamfer, color="0.5", lw=0.8)
    left.axhline(0.5, color="0.5", lw=0.8)
    left.annotate("45°, μ = 0: L/d = 0.5", (chamfer, 0.5), xytext=(18, 1.3), arrowprops=dict(arrowstyle="->"))
    left.set_xlabel("chamfer angle α, face to axis (deg)")
    left.set_ylabel("effective L / d")
    left.set_ylim(0, 2.0)
    left.legend(loc="upper left")

    # Construction to scale (d = 1): lateral horizontal, axial vertical, the peg body above
    # its tip at height 0, the hole below; the rim touches the chamfer at (−1/2, 0).
    alpha = np.radians(chamfer)
    right.plot([-0.5, -0.5, 0.5, 0.5], [1.4, 0.0, 0.0, 1.4], color="k", lw=1.6)  # peg outline
    right.plot([0, 0], [-0.4, 1.4], color="0.5", ls="-.", lw=0.8)  # peg axis
    along = np.array([np.sin(alpha), -np.cos(alpha)])  # down the face, towards the axis
    face = np.array([-0.5, 0.0]) + np.outer([-0.35, 0.3], along)
    right.plot(face[:, 0], face[:, 1], color="#8C6D31", lw=3, solid_capstyle="butt")  # chamfer face
    for mu, color in ((0.0, "#0072B2"), (data.value(DATA, "small_mu"), "#D55E00")):
        L = reaction_axis_crossing(alpha, mu)
        right.annotate("", (0.0, L), (-0.5, 0.0), arrowprops=dict(arrowstyle="-|>", color=color, lw=1.4))
        right.plot(0.0, L, "o", color=color, ms=5)
        right.text(0.05, L, f"μ = {mu:g}: L/d = {L:.3f}", color=color, va="center")
    right.set_aspect("equal")
    right.set_xlim(-1.0, 1.3)
    right.set_ylim(-0.4, 1.4)
    right.set_xticks([])
    right.set_yticks([])
    right.set_title("45° chamfer: reaction line through the centre")
    return fig, {"L_over_d": pd.DataFrame(rows)}
