"""Claim callables for the Drake insertion experiments of Pham (1979), §6.4 (Plates 6.1–6.2).

Every number here comes out of a Drake simulation (:mod:`sims.insertion`,
:mod:`sims.wrist`); the ledger is ``claims_insertion.toml``. The reduced sweep is run
once per process and its trials are cached under ``build/sims/insertion/`` (keyed by
the trial, the settings and the model's source), so the claims, the figures and the
tests share the runs.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from forceasm import data as fdata
from forceasm import pegs
from sims import insertion as ins
from sims.wrist import measured_stiffness_matrix

#: mm-based units of Eq. 6.3: rows/cols [x, y, z] in N/mm, [θx, θy, θz] in N·mm/rad, N across.
_SI_TO_MM = np.block([[np.full((3, 3), 1e-3), np.ones((3, 3))], [np.ones((3, 3)), np.full((3, 3), 1e3)]])


@lru_cache(maxsize=1)
def reduced_sweep():
    """``(trials, cells)`` DataFrames of the reduced sweep (the one ``make reproduce`` runs)."""
    return ins.sweep(full=False)


def _cell(name: str) -> dict:
    """Success statistics of one reduced-sweep cell, running (or loading) only that cell's trials."""
    cells = {c.name: c for c in ins.sweep_cells()}
    if name not in cells:
        raise KeyError(f"no sweep cell {name!r}; cells are {sorted(cells)}")
    return ins.success_rate(ins.run_trials_cached(ins.cell_trials(cells[name], full=False)))


def drake_wrist_stiffness() -> list[list[float]]:
    """6×6 stiffness of the simulated device about O (N/mm, N, N·mm/rad) by finite differences in Drake."""
    return (measured_stiffness_matrix(ins.wrist_from_data()) * _SI_TO_MM).tolist()


def unimate_success_rate_1_0mm() -> float:
    """Success rate (valid runs) of the Plate 6.1 peg with ±1.0 mm per-axis robot error, no tilt."""
    return float(_cell("unimate_1.0mm")["rate"])


def unimate_success_rate_1_2mm() -> float:
    """Success rate (valid runs) of the Plate 6.1 peg with ±1.2 mm per-axis robot error, no tilt."""
    return float(_cell("unimate_1.2mm")["rate"])


def clearance_ratio_plate_6_1() -> float:
    """Robot repeatability (±1 mm, §6.4) over the Plate 6.1 diametral clearance: "fifty times"."""
    d = fdata.load(ins.DATA_FILE)
    clearance = d["plate_6_1_hole_diameter"] - d["plate_6_1_peg_diameter"]
    return float(min(d["unimate_repeatability"]) / clearance)


@lru_cache(maxsize=None)
def chamfer_reaction_ld(friction: float) -> float:
    """Height (over D) above the rim contact at which the simulated chamfer reaction crosses the peg axis.

    The untilted Plate 6.1 peg on the chosen wrist, offset 1 mm, slides down the 45° chamfer;
    the Drake contact force ``f`` at the contact point ``p`` (on the rim, ``D/2`` off
    the axis) is extended to the axis. §6.4's rule puts the compliance centre there:
    ``L/D = 0.5`` for a frictionless 45° chamfer, ``tan(45° + atan μ)/2`` with friction
    (``forceasm.pegs.effective_length_ratio``).
    """
    d = fdata.load(ins.DATA_FILE)
    D = d["plate_6_1_peg_diameter"]
    trial = ins.Trial(D, 0.05, d["plate_6_1_hole_diameter"] - D, (1e-3, 0.0), 0.0, 0.0, friction, 0.5 * D,
                      ins.wrist_from_data(), label="chamfer reaction")
    contact = ins.first_chamfer_contact(trial)
    p, f = contact["point"], contact["force"]
    axis_point = np.array([contact["tip"][0], contact["tip"][1]])
    radial = p[:2] - axis_point
    r = float(np.linalg.norm(radial))
    u = radial / r
    f_radial = float(f[:2] @ u)  # < 0: the chamfer pushes the rim towards the axis
    # Walk from p along f until the radial coordinate reaches 0: s = r / (-f_radial).
    height = f[2] * r / (-f_radial)
    return float(height / D)


def chamfer_rule_frictionless() -> float:
    """§6.4: "if the chamfer angle is 45°, and friction is small, the effective L/D ≈ 0.5" — from Drake, μ = 0."""
    return chamfer_reaction_ld(0.0)


def chamfer_rule_with_friction() -> list[float]:
    """[Drake, theory] crossing height over D for μ = 0.15 (theory: ``pegs.effective_length_ratio``)."""
    return [chamfer_reaction_ld(0.15), float(pegs.effective_length_ratio(math.pi / 4, 0.15))]


@lru_cache(maxsize=1)
def trace_pair() -> tuple:
    """A typical insertion and a wedge of the Plate 6.1 peg (1 mm lateral error, μ = 0.1), with traces.

    The same trial twice: no tilt (inserts), then 1.5° tilted towards the lateral error
    (two-point contact at l ≈ 2(R − r)/θ ≈ 0.8 mm < μD = 5 mm: wedges).
    """
    d = fdata.load(ins.DATA_FILE)
    D = d["plate_6_1_peg_diameter"]
    clearance = d["plate_6_1_hole_diameter"] - D
    trials = [ins.Trial(D, 0.05, clearance, (1e-3, 0.0), math.radians(tilt), 0.0, 0.1, 0.5 * D,
                        ins.wrist_from_data(), label=f"trace tilt {tilt}°") for tilt in (0.0, 1.5)]
    return tuple(ins.run_trials_cached(trials, keep_trace=True))
