"""Claim recipes for the chamfer rule of Pham (1979) §6.4 (Fig. 6.10d).

The rule says where the chamfer's reaction crosses the peg axis; here that crossing is
found by intersecting two lines (the reaction through the rim contact, and the axis),
independently of the closed form ``forceasm.pegs.effective_length_ratio`` it checks.
Parameters come from ``data/pham1979/pegs.toml``.
"""

from __future__ import annotations

import numpy as np

from forceasm import data, pegs

DATA = "pham1979/pegs.toml"


def reaction_axis_crossing(chamfer_angle: float, mu: float, diameter: float = 1.0) -> float:
    """Distance behind the tip, over the diameter, at which the chamfer reaction on a
    peg sliding in crosses the peg axis (coordinates: axial into the hole, lateral
    towards the axis; the rim contact at lateral −d/2)."""
    face_down_in = np.array([np.cos(chamfer_angle), np.sin(chamfer_angle)])  # along the face, into the hole
    normal = np.array([-np.sin(chamfer_angle), np.cos(chamfer_angle)])  # on the peg: back and towards the axis
    reaction = normal - mu * face_down_in  # friction opposes the slide into the hole
    rim = np.array([0.0, -diameter / 2])
    # rim + s·reaction reaches the axis (lateral 0); its axial coordinate is −L.
    s = -rim[1] / reaction[1]
    return float(-(rim[0] + s * reaction[0]) / diameter)


def rule_frictionless() -> float:
    """§6.4: 45° chamfer, no friction: L/d where the reaction passes through the centre."""
    return reaction_axis_crossing(np.radians(data.value(DATA, "chamfer_angle")), 0.0)


def rule_small_friction() -> float:
    """The same with the chosen 'small' friction."""
    return reaction_axis_crossing(np.radians(data.value(DATA, "chamfer_angle")), data.value(DATA, "small_mu"))


def general_form_residual() -> float:
    """Largest |L/d(line intersection) − tan(α + atan μ)/2| over the figure's range."""
    lo, hi = np.radians(data.value(DATA, "figure_chamfer_angles"))
    worst = 0.0
    for alpha in np.linspace(lo, hi, 13):
        for mu in data.value(DATA, "figure_mus"):
            worst = max(worst, abs(reaction_axis_crossing(alpha, mu) - pegs.effective_length_ratio(alpha, mu)))
    return worst
