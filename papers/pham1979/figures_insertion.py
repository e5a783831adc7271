"""Figures of the Drake insertion experiments (Pham 1979, §6.4, Plates 6.1–6.2).

All come from the reduced sweep of :mod:`sims.insertion` (``make reproduce``); the
full sweep is ``python -m sims.insertion --sweep``. Success rates count valid runs only
(penetration ≤ 10 % of the radial clearance).
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from forceasm import pegs
from forceasm.registry import figure
from papers.pham1979.recipes_insertion import reduced_sweep, trace_pair
from sims.wrist import stiffness_matrix_si

DATA = ["pham1979/insertion.toml"]
_REDUCED_NOTE = ("Reduced sweep of `make reproduce` (one trial per cell; blank = not run or its run flagged "
                 "invalid by the penetration bound); `python -m sims.insertion --sweep` runs 10 per cell.")


def _map(ax, cells: pd.DataFrame, x: str, y: str, xlabel: str, ylabel: str):
    """Success-rate map: one coloured square per cell, annotated inserted/valid."""
    xs = sorted(cells[x].unique())
    ys = sorted(cells[y].unique())
    grid = np.full((len(ys), len(xs)), np.nan)
    for _, row in cells.iterrows():
        i, j = ys.index(row[y]), xs.index(row[x])
        grid[i, j] = row["rate"]
        ax.text(j, i, f"{row['inserted']}/{row['n']}\n{_short(row)}", ha="center", va="center", fontsize=7)
    image = ax.imshow(grid, origin="lower", cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs])
    ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return image, xs, ys


def _short(row) -> str:
    """Failure counts: j(ammed), w(edged), m(issed), and runs flagged invalid (not counted)."""
    failures = [f"{row[o]}{o[0]}" for o in ("jammed", "wedged", "missed") if row[o]]
    if row["invalid"]:
        failures.append(f"{row['invalid']} invalid")
    return " ".join(failures)


def _group(name: str) -> pd.DataFrame:
    cells = reduced_sweep()[1]
    return cells.loc[cells["group"] == name].copy()


@figure("ins-1", title="Success against clearance and initial tilt (Drake, 12 mm peg)",
        caption="Simulated success of a 12 mm peg (1.5 mm lateral error, μ = 0.1) through the chosen wrist "
                "against diametral clearance and initial tilt; j = jammed, w = wedged. Dashed line: the "
                "quasi-static tilt above which two-point contact comes at a depth l < μD, where Whitney's "
                "wedging is possible (forceasm.pegs.two_point_depth). " + _REDUCED_NOTE, data=DATA)
def ins_clearance_tilt():
    cells = _group("clearance_tilt")
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    image, xs, ys = _map(ax, cells, "tilt_deg", "clearance_um", "initial tilt (deg)", "diametral clearance (µm)")
    # Whitney's boundary: tilt at which two-point contact happens at depth μ·D.
    radius, mu = 0.006, 0.1
    boundary = [math.degrees(pegs.two_point_tilt(2 * radius * mu, radius + 0.5 * c * 1e-6, radius)) for c in ys]
    ax.plot(np.interp(boundary, xs, range(len(xs))), range(len(ys)), "k--", lw=2, label="wedging possible beyond")
    ax.legend(loc="upper right", fontsize=7)
    fig.colorbar(image, ax=ax, label="success rate")
    return fig, {"cells": cells, "wedging_boundary": pd.DataFrame({"clearance_um": ys, "tilt_deg": boundary})}


@figure("ins-2", title="Success against compliance-centre height L/D and friction (Drake, 12 mm peg)",
        caption="Simulated success of an untilted 12 mm peg (1–2 mm lateral error, 20 µm clearance) against "
                "the compliance centre's height above the tip over D and the friction coefficient. Dashed "
                "line: L/D = tan(45° + atan μ)/2, where the chamfer reaction passes through the compliance "
                "centre (§6.4's rule, 0.5 for μ → 0). " + _REDUCED_NOTE, data=DATA)
def ins_ld_mu():
    cells = _group("ld_mu")
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    image, xs, ys = _map(ax, cells, "mu", "ld", "friction μ", "compliance-centre height L/D")
    rule = [float(pegs.effective_length_ratio(math.pi / 4, mu)) for mu in xs]
    ax.plot(range(len(xs)), np.interp(rule, ys, range(len(ys))), "k--", lw=2, label="reaction through O")
    ax.legend(loc="upper right", fontsize=7)
    fig.colorbar(image, ax=ax, label="success rate")
    return fig, {"cells": cells, "rule": pd.DataFrame({"mu": xs, "ld": rule})}


@figure("ins-3", title="Success against the wrist's tilt stiffness and compliance-centre height (Drake)",
        caption="Simulated success of a 12 mm peg (1–2 mm lateral error, 0.5° tilt, μ = 0.1, 20 µm "
                "clearance) for Fig. 6.5 devices of equal lateral stiffness (7.5 N/mm) and tilt "
                "stiffness 4–256 N·m/rad about O (h = √(3 S_θ/S_x), Eq. 6.3), against L/D. "
                + _REDUCED_NOTE, data=DATA)
def ins_stiffness():
    cells = _group("stiffness")
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    image, _, _ = _map(ax, cells, "tilt_stiffness_N_m_per_rad", "ld", "tilt stiffness about O (N·m/rad)",
                       "compliance-centre height L/D")
    fig.colorbar(image, ax=ax, label="success rate")
    return fig, {"cells": cells}


@figure("ins-4", title="Force and lateral-displacement traces: an insertion and a wedge (Drake, Plate 6.1 peg)",
        caption="50.00 mm peg into the 50.02 mm hole through the chosen wrist, 1 mm lateral error, μ = 0.1. "
                "Blue: no tilt, inserted. Red: 1.5° tilt towards the error, stuck in two-point contact "
                "below 1 mm depth. Solid: Drake (axial force low-passed over 5 ms, as the stuck test uses); "
                "dashed: the planar quasi-static model of forceasm.pegs.insertion_force_profile for the same "
                "stiffnesses and errors (it takes tilts that lean the tip towards its offset only, so the "
                "wedged case has none). "
                "Top: axial contact force; bottom: offset of the tip centre from the hole axis; both against "
                "the depth of the tip centre below the bore's top edge (negative: on the chamfer).", data=DATA)
def ins_traces():
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True)
    tables = {}
    for result, colour in zip(trace_pair(), ("tab:blue", "tab:red")):
        t, trial = result.trace, result.trial
        label = f"tilt {math.degrees(trial.tilt_rad):.1f}°: {result.outcome}"
        depth_mm = 1e3 * t["depth_m"]
        top.plot(depth_mm, _low_pass(t["axial_force_N"]), color=colour, label=f"Drake, {label}")
        bottom.plot(depth_mm, 1e3 * t["tip_lateral_m"], color=colour)
        tables[result.outcome] = pd.DataFrame({k: v for k, v in t.items()})
        model = quasi_static_profile(result)
        if model is None:
            continue
        top.plot(1e3 * model["depth_m"], model["axial_force_N"], "--", color=colour, label="quasi-static model")
        bottom.plot(1e3 * model["depth_m"], 1e3 * np.abs(model["tip_lateral_m"]), "--", color=colour)
        tables[f"{result.outcome}_quasi_static"] = model
    top.set_ylabel("axial contact force (N)")
    bottom.set_ylabel("tip offset from axis (mm)")
    bottom.set_xlabel("tip depth below the bore's top edge (mm)")
    bottom.set_yscale("symlog", linthresh=0.01)
    top.legend(fontsize=7)
    return fig, tables


def quasi_static_profile(result) -> pd.DataFrame | None:
    """``forceasm.pegs.insertion_force_profile`` for the trial of ``result`` (its wrist about O, its errors).

    The planar model takes the compliance centre's offset ``ε ≥ 0`` and a tilt ``θ0 ≥ 0``
    that leans the tip towards the same wall. The trial's tilt is projected on its
    lateral error's direction; ``None`` when the pair is not of that form (a tip
    trailing its offset, as in the wedged trace).
    """
    trial = result.trial
    offset = float(np.hypot(*trial.lateral_error_m))
    towards = math.atan2(trial.lateral_error_m[1], trial.lateral_error_m[0])
    # The tilt's top leans towards tilt_azimuth, so the tip leans the opposite way.
    tilt = -trial.tilt_rad * math.cos(trial.tilt_azimuth_rad - towards)
    centre_offset = offset - trial.compliance_offset_m * tilt
    if tilt < 0 or centre_offset < 0 or (tilt == 0 and centre_offset == 0):
        return None
    stiffness = np.diag(stiffness_matrix_si(trial.wrist))
    depths = np.linspace(1e-5, result.target_depth_m, 200)
    profile = pegs.insertion_force_profile(
        depths, hole_radius=trial.hole_radius_m, peg_radius=0.5 * trial.peg_diameter_m, mu=trial.friction,
        lateral_stiffness=stiffness[0], angular_stiffness=stiffness[3], centre_distance=trial.compliance_offset_m,
        lateral_error=centre_offset, angular_error=tilt)
    return pd.DataFrame({"depth_m": depths, "axial_force_N": profile.axial_force,
                         "tip_lateral_m": profile.lateral, "contact": profile.contact})


def _low_pass(force: np.ndarray, samples: int = 5) -> np.ndarray:
    """Moving average over ``samples`` trace samples (1 ms each): the 5 ms filter of the stuck test."""
    kernel = np.ones(samples) / samples
    return np.convolve(force, kernel, mode="same")


@figure("ins-5", title="Compliant against rigid wrist: success rates with 95 % intervals (Drake)",
        caption="Success rate (valid runs) with its 95 % Wilson interval for the Plate 6.1 peg carried with "
                "±1.0 and ±1.2 mm robot error per axis, without and with 1.5°–2.5° of tilt, for the "
                "drill-press ranges, and for the rigid baseline (platform welded to the flange). "
                + _REDUCED_NOTE.replace(" (one trial per filled cell; blank = not run)", ""), data=DATA)
def ins_compliant_vs_rigid():
    cells = reduced_sweep()[1]
    shown = cells.loc[cells["group"].isin(["headline", "drill_press", "rigid"])].reset_index(drop=True)
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    y = np.arange(len(shown))
    colours = ["tab:grey" if g == "rigid" else "tab:green" for g in shown["group"]]
    ax.barh(y, shown["rate"], color=colours)
    ax.errorbar(shown["rate"], y, xerr=[shown["rate"] - shown["low"], shown["high"] - shown["rate"]],
                fmt="none", ecolor="k", capsize=3)
    ax.set_yticks(y, [f"{c}: {k}/{n}" + (f" ({bad} invalid)" if bad else "")
                      for c, k, n, bad in zip(shown["cell"], shown["inserted"], shown["n"], shown["invalid"])],
                  fontsize=7)
    ax.set_xlim(0, 1)
    ax.set_xlabel("success rate")
    return fig, {"cells": shown}

