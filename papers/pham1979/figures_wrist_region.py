"""Figures of the wrist-region study (Pham 1979, §6.4; issue 24): sensitivity indices and success maps.

Both read the committed Drake design (``data/pham1979/results/wrist_region_drake.csv``,
``python -m sims.pham1979.wrist_region``) through the surrogates fitted on it
(:mod:`sims.pham1979.wrist_sensitivity`); the maps overlay the Drake runs themselves and
the quasi-static boundary of :mod:`forceasm.compliant_insertion`.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np

from forceasm.registry import figure
from papers.pham1979 import recipes_wrist_region as rr
from sims.pham1979 import wrist_region as wr
from sims.pham1979 import wrist_sensitivity as ws

DATA = ["pham1979/wrist_region.toml", "pham1979/contact.toml"]
_SURROGATE = ("Surrogates fitted on the committed Drake design (wrist_region_drake.csv: runs drawn from the declared "
              "prior of data/pham1979/wrist_region.toml): a ridge logistic model of P(inserted) and a ridge regression "
              "of the log peak axial force; their held-out agreement with Drake is in the README. ")


@figure("ins-region-1", title="Which unfixed factors decide Pham's tilted insertions: Morris and Sobol indices",
        caption="Left: Morris screening (μ*, the mean absolute elementary effect over the prior quantiles, with its "
                "95 % bootstrap interval) of every declared factor on P(inserted) and on the log peak force. Right: "
                "Sobol first-order (S1) and total (ST) indices with 95 % bootstrap intervals for the factors whose "
                "μ* is at least a tenth of the largest. " + _SURROGATE, data=DATA)
def ins_region_indices():
    morris, sobol = rr.morris_indices(), rr.sobol_indices()
    outputs = list(morris)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), gridspec_kw=dict(width_ratios=[1, 1.2]))
    for row, out in enumerate(outputs):
        m = morris[out]
        order = np.argsort(m["mu_star"])
        names = np.array(m["names"])[order]
        ax = axes[row, 0]
        ax.barh(names, np.asarray(m["mu_star"])[order], xerr=np.asarray(m["mu_star_conf"])[order], color="tab:blue")
        ax.set_xlabel(f"Morris μ* on {out}")
        keep = rr.important_factors(out)
        s = sobol[out]
        idx = [list(m["names"]).index(k) for k in keep]
        y = np.arange(len(keep))
        ax = axes[row, 1]
        ax.barh(y - 0.2, s["S1"][idx], 0.4, xerr=s["S1_conf"][idx], label="S1", color="tab:orange")
        ax.barh(y + 0.2, s["ST"][idx], 0.4, xerr=s["ST_conf"][idx], label="ST", color="tab:green")
        ax.set_yticks(y, keep)
        ax.set_xlabel(f"Sobol index on {out}")
        ax.axvline(0, color="k", lw=0.5)
        ax.legend(loc="lower right")
    fig.tight_layout()
    return fig, {}


@figure("ins-region-2", title="Success regions over the dominant factor pairs (fitted on Drake; quasi-static boundary)",
        caption="P(inserted) of the logistic model fitted on the Drake design over two dominant factors, every other "
                "factor at its nominal value (data/pham1979/wrist_region.toml). Dots: the "
                "Drake runs of the design (filled: inserted), all of them, whatever their other factors. Black line: "
                "P = 0.5. Dashed blue: the planar quasi-static model's inserted/stuck boundary at the same values (forceasm.compliant_insertion, the lean's in-plane part), where it has one inside the map. "
                "Dotted lines: the range the thesis prints, where an axis has one (§6.4). " + _SURROGATE, data=DATA)
def ins_region_maps():
    pairs = rr.map_pairs()
    fig, axes = plt.subplots(1, len(pairs), figsize=(5.2 * len(pairs), 4.4), squeeze=False)
    rows = wr.design_rows()
    for ax, (fx, fy, fixed) in zip(axes[0], pairs):
        gx, gy, p = rr.success_map(fx, fy, fixed)
        sx, sy = rr.display_scale(fx), rr.display_scale(fy)
        mesh = ax.pcolormesh(gx * sx, gy * sy, p, vmin=0, vmax=1, cmap="RdYlGn", shading="auto")
        ax.contour(gx * sx, gy * sy, p, levels=[0.5], colors="k", linewidths=1.2)
        values = wr.factor_values(**fixed)
        grid = {k: np.full(gx.shape, v) for k, v in values.items()}
        grid[fx], grid[fy] = gx, gy
        grid["centre_height"] = np.minimum(grid["centre_height"], grid["peg_length"])
        cases = [{k: grid[k].flat[i] for k in grid} for i in range(gx.size)]
        qs = ws.quasi_static_outcomes(cases).reshape(gx.shape)
        if 0 < np.mean(qs == "inserted") < 1:
            ax.contour(gx * sx, gy * sy, (qs == "inserted").astype(float), levels=[0.5], colors="tab:blue",
                       linestyles="--", linewidths=1.5)
        xs = np.array([r[fx] for r in rows]) * sx
        ys = np.array([r[fy] for r in rows]) * sy
        ok = np.array([r["outcome"] == "inserted" for r in rows])
        ax.scatter(xs[ok], ys[ok], s=14, c="k", label="Drake inserted")
        ax.scatter(xs[~ok], ys[~ok], s=14, facecolors="none", edgecolors="k", linewidths=0.6, label="Drake stuck")
        for name, axis in ((fx, "x"), (fy, "y")):
            printed = rr.printed_range(name)
            if printed is not None:
                scale = sx if axis == "x" else sy
                (ax.axvline if axis == "x" else ax.axhline)(printed[0] * scale, color="k", ls=":", lw=1)
                (ax.axvline if axis == "x" else ax.axhline)(printed[1] * scale, color="k", ls=":", lw=1)
        ax.set_xlabel(rr.axis_label(fx))
        ax.set_ylabel(rr.axis_label(fy))
        if wr.FACTORS[fx].log:
            ax.set_xscale("log")
        if wr.FACTORS[fy].log:
            ax.set_yscale("log")
        ax.set_title(", ".join(f"{k} = {rr.format_value(k, v)}" for k, v in fixed.items()) or "others nominal",
                     fontsize=8)
    fig.subplots_adjust(bottom=0.2)  # room for the legend below the maps, where it hides no Drake run
    fig.colorbar(mesh, ax=axes[0].tolist(), label="P(inserted)")
    fig.legend(*axes[0][0].get_legend_handles_labels(), loc="lower center", ncol=2, fontsize=7, frameon=False)
    return fig, {}


_GRID_QS = ("Blue: the planar quasi-static model's inserted/stuck boundary at the same values (forceasm.compliant_insertion, "
            "the lean's in-plane part; solid: sliding rule, dashed: Whitney's wedge rule), where it has one in the map. ")


@figure("ins-region-3", title="Drake on a grid: where a peg at its root inserts, by diameter × lean and diameter × tilt stiffness",
        caption="One Drake run per grid point (wrist_region_grid.csv, python -m forceasm sweep wrist-region-grid; filled: "
                "inserted, open: stuck, the letter the stuck kind), every factor not on an axis at its nominal value "
                "(data/pham1979/wrist_region.toml: 20 µm, 1.5 mm lateral error, 2° tilt, μ = 0.05, 10⁸ N/m contact), the "
                "peg's length 2D within the printed 25–100 mm and O at its root. Left: lean azimuth (0 = the upper end "
                "leaning straight away from the hole axis, π = towards) at the Fig. 6.5 device (5.35 N·m/rad). Right: "
                "tilt stiffness about O, leaning straight away; dotted: the two readings of the work table (5.35 and "
                "13.56 N·m/rad). Each map is one cell of the convergence check (10 % of its points again at half the "
                "steps). " + _GRID_QS, data=DATA)
def ins_region_grid():
    from sims.pham1979 import wrist_region as wr_

    rows = rr.grid_rows()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    for ax, name in zip(axes, wr_.GRID_MAPS):
        axis, values = wr_.GRID_MAPS[name]
        mine = [r for r in rows if r["map"] == name]
        x = np.array([r["peg_diameter"] for r in mine]) * 1e3
        y = np.array([r[axis] for r in mine]) * (180 / math.pi if axis == "lean_azimuth" else 1.0)
        ok = np.array([r["outcome"] == "inserted" for r in mine])
        ax.scatter(x[ok], y[ok], s=46, c="tab:green", edgecolors="k", linewidths=0.5, label="Drake inserted", zorder=3)
        ax.scatter(x[~ok], y[~ok], s=46, facecolors="white", edgecolors="tab:red", linewidths=1.0,
                   label="Drake stuck", zorder=3)
        for xi, yi, r in zip(x[~ok], y[~ok], [r for r, o in zip(mine, ok) if not o]):
            ax.text(xi, yi, r["outcome"][0], ha="center", va="center", fontsize=6, color="tab:red", zorder=4)
        gx, gy, qs = rr.grid_quasi_static(name)
        gy_shown = gy * (180 / math.pi if axis == "lean_azimuth" else 1.0)
        for rule, style in (("sliding", "-"), ("whitney", "--")):
            inserted = (qs[rule] == "inserted").astype(float)
            if 0 < inserted.mean() < 1:
                ax.contour(gx * 1e3, gy_shown, inserted, levels=[0.5], colors="tab:blue", linestyles=style,
                           linewidths=1.3)
        ax.set_xlabel("peg diameter D (mm)")
        ax.set_xlim(9, 53)
        if axis == "lean_azimuth":
            ax.set_ylabel("lean azimuth (deg; 0 = away, 180 = towards)")
            ax.set_ylim(-12, 192)
            ax.set_yticks(np.degrees(values).round(1))
        else:
            ax.set_yscale("log")
            ax.set_ylabel("tilt stiffness about O (N·m/rad), leaning away")
            ax.set_ylim(min(values) / 1.15, max(values) * 1.15)
            ax.set_yticks(values, [f"{v:.3g}" for v in values])
            ax.minorticks_off()
            for reading in (5.35, 13.56):
                ax.axhline(reading, color="k", ls=":", lw=1)
        ax.set_title(f"{int(ok.sum())}/{len(ok)} grid points inserted", fontsize=9)
    from matplotlib.lines import Line2D

    handles, _ = axes[0].get_legend_handles_labels()
    handles += [Line2D([], [], color="tab:blue", ls="-", label="quasi-static, sliding rule"),
                Line2D([], [], color="tab:blue", ls="--", label="quasi-static, Whitney's rule")]
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.legend(handles=handles, fontsize=7, loc="lower center", ncol=4)
    return fig, {}
