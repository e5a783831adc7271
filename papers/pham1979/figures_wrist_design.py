"""Figures of the wrist design tool (issue 25): each task's misalignment region, the quasi-static
outcome of the designed device, of the thesis' device and of the commercial RCC over it, and the
committed Drake trials on top."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap

from forceasm import compliant_insertion as ci
from forceasm import wrist
from forceasm.ledger import StaleResults
from forceasm.registry import figure
from forceasm.sims.insertion import wrist_from_data
from forceasm.sims.wrist import stiffness_matrix_si
from papers.pham1979.recipes_wrist_design import task_tables
from sims.pham1979 import wrist_design as study

OUTCOMES = ("inserted", "wedged", "jammed", "missed")
COLOURS = ("#b7e4c7", "#f4a6a6", "#f6c28b", "#d0d0d0")
MARKERS = {"inserted": "o", "wedged": "X", "jammed": "s", "missed": "^"}
#: Grid of the quasi-static maps: lateral error steps and tilt steps per lean.
N_ERROR, N_TILT = 11, 9


def _stale_figure(exc: Exception):
    fig, ax = plt.subplots(figsize=(6.4, 1.6))
    ax.axis("off")
    ax.text(0.5, 0.5, f"STALE: {exc}", ha="center", va="center", wrap=True, color="tab:red", fontsize=8)
    return fig, {}


def quasi_static_map(task: wrist.Task, lateral_stiffness, angular_stiffness, centre_height):
    """``(errors, signed tilts, outcome index grid)``: tilt > 0 leans towards the axis, < 0 away."""
    errors = np.linspace(0.0, task.lateral_error, N_ERROR)
    tilts = np.linspace(0.0, task.tilt, N_TILT)
    halves = []
    for lean in ("away", "towards"):
        grid = ci.predict_outcome(peg_diameter=task.peg_diameter, diametral_clearance=task.diametral_clearance,
                                  chamfer_width=task.lead_in, lateral_stiffness=lateral_stiffness,
                                  angular_stiffness=angular_stiffness, centre_height=centre_height,
                                  lateral_error=errors[:, None], tilt=tilts[None, :], tilt_direction=lean,
                                  mu=task.mu[1], force_limit=task.force_limit)
        index = np.vectorize(OUTCOMES.index)(grid)
        halves.append(index[:, ::-1] if lean == "away" else index[:, 1:])
    signed = np.r_[-tilts[::-1], tilts[1:]]
    return errors, signed, np.hstack(halves)


def _task_figure(name: str):
    try:
        trials, summary, _ = task_tables(name)
    except StaleResults as exc:
        return _stale_figure(exc)
    rows = trials[trials["task"] == name]
    if rows.empty:
        return _stale_figure(StaleResults(f"the committed sweep has no trials of task {name!r}"))
    device = wrist.design(**study.task_arguments(name))
    task = device.task
    S = stiffness_matrix_si(wrist_from_data())
    rcc, rcc_centre = study.commercial_wrist()
    R = stiffness_matrix_si(rcc)
    devices = {"designed": (device.lateral_stiffness, device.angular_stiffness, device.centre_height),
               "nominal": (float(S[0, 0]), float(S[3, 3]), task.peg_length),
               "commercial": (float(R[0, 0]), float(R[3, 3]), rcc_centre)}
    fig, axes = plt.subplots(1, 3, figsize=(15.5, 4.8), sharey=True)
    maps = {}
    for ax, (which, (kx, kt, L)) in zip(axes, devices.items()):
        errors, signed, grid = quasi_static_map(task, kx, kt, L)
        maps[which] = grid
        ax.pcolormesh(errors * 1e3, np.degrees(signed), grid.T, cmap=ListedColormap(COLOURS), vmin=-0.5, vmax=3.5,
                      shading="nearest")
        mine = rows[rows["device"] == which]
        for outcome, marker in MARKERS.items():
            sel = mine[mine["outcome"] == outcome]
            if sel.empty:
                continue
            sign = np.where(sel["lean"] == "away", -1.0, 1.0)
            error = np.hypot(sel["lateral_error_x_m"], sel["lateral_error_y_m"]) * 1e3
            ax.scatter(error, sign * np.degrees(sel["tilt_rad"]), marker=marker, s=28, facecolors="black",
                       edgecolors="white", linewidths=0.5, label=f"Drake {outcome}")
        ax.axhline(0.0, color="black", lw=0.5)
        k, n = int((mine["outcome"] == "inserted").sum()), len(mine)
        ran = f"Drake {k}/{n} inserted" if n else "not run in Drake (TASK_DEVICES)"
        ax.set_title(f"{which}: {kx * 1e-3:.2f} N/mm, {kt:.3g} N·m/rad, L = {L * 1e3:.1f} mm\n{ran}", fontsize=9)
        ax.set_xlabel("lateral error (mm)")
    axes[0].set_ylabel("tilt (deg): > 0 leaning towards the axis, < 0 away")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in COLOURS]
    labels = [f"quasi-static {o}" for o in OUTCOMES]
    for ax in axes:  # the Drake markers of every panel, once each
        for h, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(h)
                labels.append(label)
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=7, frameon=False)
    fig.subplots_adjust(bottom=0.25, wspace=0.08)
    return fig, {"trials": rows}


_CAPTION = ("The task's misalignment region, lateral error × tilt with the lean towards the hole axis above "
            "and away below; background: the quasi-static outcome (forceasm.compliant_insertion, sliding rule, "
            "at the top of the μ range) of the designed device (left, forceasm.wrist.design), of the thesis' "
            "device at the peg's root (middle) and of the commercial RCC (right: ATI 9115-001-A's catalogue "
            "stiffnesses, data/pham1979/rcc.toml, its centre of compliance at the tip); markers: the committed "
            "Drake trials of each device (the same misalignments; a trial leaning at a uniform azimuth is placed "
            "by the sign of its lean along the error). The map (11 error × 17 tilt steps) is finer than the "
            "5 × 6 × 2 leans the design is checked on. ")


@figure("wd-plate", title="Wrist design for the Plate 6.1 peg, 50.00 into 50.02 mm (drill-press misalignment, §6.4)",
        caption=_CAPTION + "Task: data/pham1979/wrist_design.toml plate_task.",
        data={study.DATA_FILE: ["plate_task", "trials_per_task"], study.RCC_FILE: ["centre_height", "b"]},
        claims=["EXT-wrist-design-plate", "EXT-wrist-design-plate-nominal"])
def wd_plate():
    return _task_figure("plate")


@figure("wd-small", title="Wrist design for the 12 × 25 mm peg at 12 µm (drill-press misalignment, §6.4)",
        caption=_CAPTION + "Task: data/pham1979/wrist_design.toml small_task.",
        data={study.DATA_FILE: ["small_task", "trials_per_task"], study.RCC_FILE: ["centre_height", "b"]},
        claims=["EXT-wrist-design-small*"])
def wd_small():
    return _task_figure("small")


@figure("wd-pin", title="Wrist design for a 6 × 15 mm pin at 5 µm (ours, outside the thesis' ranges)",
        caption=_CAPTION + "Task: data/pham1979/wrist_design.toml pin_task.",
        data={study.DATA_FILE: ["pin_task", "trials_per_task"], study.RCC_FILE: ["centre_height", "b"]},
        claims=["EXT-wrist-design-pin*"])
def wd_pin():
    return _task_figure("pin")


def _register_plate_tilt_figure(name: str) -> None:
    """The figure of one smaller-tilt Plate 6.1 task of :data:`sims.pham1979.wrist_design.PLATE_ORDER`."""
    tag = name.replace("_", "-")
    bound = math.degrees(study.task_arguments(name)["tilt"])

    @figure(f"wd-{tag}", title=f"Wrist design for the Plate 6.1 peg with the tilt bound at {bound:.1f}°",
            caption=_CAPTION + f"Task: data/pham1979/wrist_design.toml {name}_task (the commercial RCC is not run "
            "on the Plate 6.1 tasks).",
            data={study.DATA_FILE: [f"{name}_task", "trials_per_task"], study.RCC_FILE: ["centre_height", "b"]},
            claims=[f"EXT-wrist-design-{tag}", f"EXT-wrist-design-{tag}-nominal"])
    def recipe():
        return _task_figure(name)


for _name in study.PLATE_ORDER[1:]:
    _register_plate_tilt_figure(_name)


@figure("wd-plate-region", title="Where the designed device meets 95 % on the Plate 6.1 peg: the tilt bound, "
        "and the device family on the hardest corners",
        caption="Left: Drake insertions (k/n with the 95 % Wilson interval) of the device forceasm.wrist.design "
        "chose for the Plate 6.1 peg (50.00 into 50.02 mm, up to 2 mm in any lean, μ = 0.05, 300 N) at each tilt "
        "bound, and of the thesis' device on the same trials; the dashed line is the issue's 95 %. Right: 60 "
        "devices of Pham's family (lateral stiffness × height of O above the tip × tilt stiffness, each built by "
        "forceasm.wrist.device_dimensions) on the two hardest trials of the 2.5° task — the full tilt with no "
        "lateral error (upper half of each cell) and the full error and tilt leaning away (lower half); colour: "
        "the Drake outcome. Tables: wrist_design_plate_{trials,summary}.csv and wrist_design_plate_family.csv.",
        data={study.DATA_FILE: [f"{name}_task" for name in study.PLATE_ORDER] + ["family_lateral_stiffness",
                                "family_centre_heights", "family_tilt_stiffness", "family_corners"]},
        claims=["EXT-wrist-design-plate*"])
def wd_plate_region():
    from forceasm import ROOT
    from forceasm.ledger import SuccessRate
    from forceasm.results import committed_table

    try:
        trials = task_tables("plate")[0]
        family = committed_table(ROOT / "data" / study.FAMILY_TABLE)[1]
    except StaleResults as exc:
        return _stale_figure(exc)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13.5, 4.8), gridspec_kw={"width_ratios": [1, 1.6]})
    bounds = {name: math.degrees(study.task_arguments(name)["tilt"]) for name in study.PLATE_ORDER}
    rows = []
    for which, offset, colour in (("designed", -0.05, "tab:blue"), ("nominal", 0.05, "tab:grey")):
        for name, bound in bounds.items():
            mine = trials[(trials["task"] == name) & (trials["device"] == which)]
            if mine.empty:
                continue
            r = SuccessRate(int((mine["outcome"] == "inserted").sum()), len(mine))
            low, high = r.wilson()
            ax.errorbar(bound + offset, r.rate, yerr=[[r.rate - low], [high - r.rate]], fmt="o", color=colour,
                        capsize=3, label=which if name == study.PLATE_ORDER[0] else None)
            # k/n above the designed device's interval, below the thesis' device's
            ax.annotate(f"{r.k}/{r.n}", (bound + offset, high if which == "designed" else low),
                        textcoords="offset points", xytext=(0, 4 if which == "designed" else -10), ha="center",
                        fontsize=7, color=colour)
            rows.append({"device": which, "tilt_bound_deg": bound, "k": r.k, "n": r.n, "low": low, "high": high})
    ax.axhline(0.95, color="black", ls="--", lw=0.8)
    ax.set(xlabel="tilt bound of the task (deg); lateral error bound 2 mm", ylabel="inserted in Drake",
           ylim=(0, 1.08), xlim=(min(bounds.values()) - 0.35, max(bounds.values()) + 0.35),
           xticks=sorted(bounds.values()))
    ax.legend(fontsize=8, loc="lower left")
    corners = list(dict.fromkeys(family["corner"]))
    devices = family[family["corner"] == corners[0]]
    row_keys = list(dict.fromkeys(zip(devices["lateral_stiffness_N_per_m"], devices["centre_height_m"])))
    tilts = sorted(devices["tilt_stiffness_N_m_per_rad"].unique())
    for c, corner in enumerate(corners):
        mine = family[family["corner"] == corner]
        for _, r in mine.iterrows():
            i = row_keys.index((r["lateral_stiffness_N_per_m"], r["centre_height_m"]))
            j = tilts.index(r["tilt_stiffness_N_m_per_rad"])
            bx.add_patch(plt.Rectangle((j - 0.45, i - 0.45 + 0.45 * (1 - c)), 0.9, 0.44,
                                       color=COLOURS[OUTCOMES.index(r["outcome"])]))
    bx.set(xlim=(-0.6, len(tilts) - 0.4), ylim=(-0.6, len(row_keys) - 0.4), xticks=range(len(tilts)),
           xticklabels=[f"{t:g}" for t in tilts], yticks=range(len(row_keys)),
           yticklabels=[f"{kx * 1e-3:g} N/mm, O {L * 1e3:.1f} mm" for kx, L in row_keys],
           xlabel="tilt stiffness about O (N·m/rad)")
    bx.tick_params(axis="y", labelsize=7)
    bx.set_title("upper half: full tilt, no error; lower half: full error and tilt, leaning away", fontsize=8)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in COLOURS]
    bx.legend(handles, OUTCOMES, fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
    fig.tight_layout()
    import pandas as pd

    return fig, {"rates": pd.DataFrame(rows), "family": family}
