"""Figures of Simunovic (1979) Ch. II and App. C (bias estimation from contact), regenerated.

The thesis's plots are lost in the scan and it gives no simulation parameters; every
figure here is computed from :mod:`forceasm.bias` with the parameters of
``data/simunovic1979/bias_2d_simulation.toml`` and ``crb_study.toml``. Lengths are in
units of the hole radius R.
"""

from __future__ import annotations

from functools import lru_cache

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from forceasm import bias as B
from forceasm import data
from forceasm.registry import figure
from papers.simunovic1979 import recipes as rc

SIM, CRB = rc.SIM, rc.CRB
COMPONENTS = ("b1 (axial)", "b2 (lateral)", "b6 (angle)")
ESTIMATORS = {"recursive-thesis": ("EKF linearised at x̂(n−1) (thesis)", "#000000", "v"),
              "recursive-rcsv6": ("thesis EKF with RCSV6's start", "#999999", "x"),
              "recursive": ("EKF linearised at x(z(n), b̂) (F-15)", "#0072B2", "o"),
              "recursive-iterated": ("iterated EKF, 3 passes (ours)", "#CC79A7", "P"),
              "recursive-relinearized": ("recursive, re-linearised (ours)", "#56B4E9", "D"),
              "smooth-ml": ("smooth, ML cost (ours)", "#009E73", "s"),
              "smooth-thesis": ("smooth, cost as coded (LKFCT)", "#D55E00", "^")}


def _p(name):
    return data.value(SIM, name)


@figure("II-1", title="Fig. II-1 — geometric contact condition, 2-D peg and hole",
        caption=("Lateral offset x2 of the peg tip that keeps a peg tilted by θ = x6 in two-point contact with "
                 "the hole mouth, against the axial position x1 (C-3 solved for x2; the Fig. II-1 and C-1 forms "
                 "give the same curves). Black: the simulated poses of Fig. II-5 — the peg turning about a fixed "
                 "mouth point (C-26) — which cross the curves at their own tilt. Lengths in hole radii."),
        data={SIM: ["clearance_ratio", "pivot_distance", "tilt_range", "n_points"]})
def fig_ii1():
    c = _p("clearance_ratio")
    x1 = np.linspace(0.0, 0.7, 200)
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    rows = []
    for theta in (0.1, 0.2, 0.4, 0.7):
        x2 = B.lateral_offset_on_contact(x1, theta, c)
        ax.plot(x1, x2, label=f"θ = {theta:g} rad")
        rows += [{"theta_rad": theta, "x1": a, "x2": b} for a, b in zip(x1, x2)]
    poses = rc.true_poses()
    ax.plot(poses[:, 0], poses[:, 1], "k.", ms=3, label="C-26 poses (Fig. II-5)")
    ax.set(xlabel="x1 (axial) / R", ylabel="x2 (lateral) / R", ylim=(0, 0.6))
    ax.legend()
    return fig, {"contact_curves": pd.DataFrame(rows),
                 "simulated_poses": pd.DataFrame(poses, columns=["x1", "x2", "x6"])}


@figure("II-2", title="Fig. II-2 — theoretical performance of the position estimation",
        caption=("Normalised error ε/√r of the position bias (square root of the largest eigenvalue of the bound, "
                 "C-50) against the number of measurements N, for four total rotations Δφ (pivot at ρ = 0.5 R). "
                 "Lines: closed form √(12(ρ²+1)/N)/Δφ·(1 − ρ²Δφ²/120); markers: the exact Cramér–Rao bound "
                 "from the Fisher information (C-28…C-33). ε ∝ 1/√N and ∝ 1/Δφ, as Ch. II §3 states; the closed "
                 "form is within 0.5 % once N ≥ 20."),
        data={CRB: ["fig_rho", "fig_sweeps", "fig_n_points"]})
def fig_ii2():
    rho = data.value(CRB, "fig_rho")
    n_lo, n_hi = data.value(CRB, "fig_n_points")
    n_line = np.geomspace(n_lo, n_hi, 60)
    n_mark = np.unique(np.geomspace(n_lo, n_hi, 9).round().astype(int))
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    rows = []
    for dphi in data.value(CRB, "fig_sweeps"):
        closed = [B.crb_2d_closed_form(n, rho, dphi, 1.0)["position"][1] for n in n_line]
        line, = ax.loglog(n_line, closed, label=f"Δφ = {dphi:g} rad")
        exact = [B.crb_2d_detail(int(n), rho, dphi, 1.0).position_principal[-1] for n in n_mark]
        ax.loglog(n_mark, exact, "o", color=line.get_color(), mfc="none")
        rows += [{"dphi_rad": dphi, "N": int(n), "exact": e,
                  "closed_form": B.crb_2d_closed_form(int(n), rho, dphi, 1.0)["position"][1]} for n, e in zip(n_mark, exact)]
    ax.plot([], [], "ko", mfc="none", label="exact bound")
    ax.set(xlabel="number of measurements N", ylabel="ε / √r")
    ax.legend()
    return fig, {"bound": pd.DataFrame(rows)}


@figure("II-5", title="Fig. II-5 — generation of the simulated measurement data (2-D simulation)",
        caption=("The pipeline of Ch. II §4 for one run: actual poses x(n) on the contact model (C-26, peg turning "
                 "about a mouth point), plus the constant bias b gives y(n) (perfect sensors), plus white Gaussian "
                 "noise v(n) gives the measurements z(n); shown at the middle noise level of Fig. II-10."),
        data={SIM: ["clearance_ratio", "pivot_distance", "tilt_range", "n_points", "bias", "noise_levels", "seed"]})
def fig_ii5():
    noise = _p("noise_levels")[1]
    x, y, z = rc.simulated_measurements(noise)
    n = np.arange(1, x.shape[0] + 1)
    fig, axes = plt.subplots(3, 1, figsize=(6.0, 6.0), sharex=True)
    for k, (ax, name) in enumerate(zip(axes, ("x1 / R", "x2 / R", "x6 / rad"))):
        ax.plot(n, x[:, k], "k-", label="x(n), actual")
        ax.plot(n, y[:, k], "-", color="#0072B2", label="y(n) = x(n) + b")
        ax.plot(n, z[:, k], ".", color="#D55E00", ms=3, label=f"z(n) = y(n) + v(n), √r = {noise:g}")
        ax.set_ylabel(name)
    axes[0].legend(loc="upper left")
    axes[-1].set_xlabel("measurement n")
    frame = pd.DataFrame(np.column_stack([n, x, y, z]),
                         columns=["n", "x1", "x2", "x6", "y1", "y2", "y6", "z1", "z2", "z6"])
    return fig, {"simulated_data": frame}


@lru_cache(maxsize=None)
def _history(noise: float):
    return rc.run_recursive(noise)


@figure("II-9", title="Fig. II-9 — actual, measured and estimated lateral position x2",
        caption=("Recursive estimator on one simulated run (middle noise level): the measured lateral position "
                 "z2(n) (which carries the bias b2), the actual x2(n) and the estimate x̂2(n|n) on the contact "
                 "model. The estimate joins the actual position within a few points and then tracks it."),
        data={SIM: ["clearance_ratio", "pivot_distance", "tilt_range", "n_points", "bias", "noise_levels",
                    "prior_std", "seed"]})
def fig_ii9():
    noise = _p("noise_levels")[1]
    x, _, z = rc.simulated_measurements(noise)
    est = _history(noise)
    n = np.arange(1, x.shape[0] + 1)
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    ax.plot(n, z[:, 1], ".", color="#D55E00", ms=3, label="measured z2(n)")
    ax.plot(n, x[:, 1], "k-", label="actual x2(n)")
    ax.plot(n, est.state[:, 1], "-", color="#0072B2", label="estimated x̂2(n|n)")
    ax.set(xlabel="measurement n", ylabel="x2 / R")
    ax.legend()
    return fig, {"lateral_position": pd.DataFrame({"n": n, "measured": z[:, 1], "actual": x[:, 1],
                                                   "estimated": est.state[:, 1]})}


@figure("II-10", title="Fig. II-10 — actual and estimated bias, two-component; degradation with noise",
        caption=("(a) Recursive estimate b̂2(n) for three noise levels (one run each; band: ±1 σ reported by the "
                 "filter) converging on the actual b2 (black). (b) RMS final error of b2 over the Monte Carlo runs "
                 "against the noise √r/R, with the Cramér–Rao bound of the estimators' model (black) and the "
                 "recursive estimator's prior σ (dashed). At small noise the errors follow the bound ∝ √r; from "
                 "√r/R ≈ 0.01 the strongly curved contact surface defeats the linearisations (the smooth fit finds "
                 "wrong minima, the recursive one stays near its prior, below a bound that ignores the prior); at "
                 "√r/R ≥ 0.1 (dotted, the threshold Ch. II §5 reports) the recursive estimate is barely better "
                 "than its prior (labels, if any: fraction of runs whose estimator raised)."),
        data=[SIM],
        claims=["II-5-degradation"])
def fig_ii10():
    b2 = _p("bias")[1]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    rows = []
    for noise, color in zip(_p("noise_levels"), ("#0072B2", "#009E73", "#CC79A7")):
        est = _history(noise)
        n = np.arange(1, est.bias.shape[0] + 1)
        sd = np.sqrt(est.bias_cov[:, 1, 1])
        ax.plot(n, est.bias[:, 1], color=color, label=f"√r = {noise:g}")
        ax.fill_between(n, est.bias[:, 1] - sd, est.bias[:, 1] + sd, color=color, alpha=0.15, lw=0)
        rows += [{"sqrt_r": noise, "n": int(k), "b2_hat": v, "sigma": s} for k, v, s in zip(n, est.bias[:, 1], sd)]
    ax.axhline(b2, color="k", label="actual b2")
    ax.set(xlabel="measurement n", ylabel="b2 / R", ylim=(b2 - 0.08, b2 + 0.08), title="(a)")
    ax.legend()
    sweep = _noise_sweep()
    for est_name in ("recursive", "smooth-ml"):
        label, color, marker = ESTIMATORS[est_name]
        part = sweep[sweep.estimator == est_name]
        bx.loglog(part.sqrt_r, part.rms_b2, marker + "-", color=color, label=label)
        for s, e, f in zip(part.sqrt_r, part.rms_b2, part.failure_fraction):
            if f > 0:
                bx.annotate(f"{f:.0%} failed", (s, e if np.isfinite(e) else 0.1), color=color, fontsize=7,
                            xytext=(3, -10 if est_name == "recursive" else 6), textcoords="offset points")
    part = sweep[sweep.estimator == "recursive"]
    bx.loglog(part.sqrt_r, part.bound_b2, "k-", lw=0.9, label="bound, estimators' model")
    bx.axhline(_p("prior_std"), color="0.5", ls="--", lw=0.9, label="prior σ (recursive)")
    bx.axvline(0.1, color="k", ls=":", lw=1.0)
    bx.set(xlabel="√r / R", ylabel="RMS(b̂2 − b2) / R", title="(b)")
    bx.legend(loc="upper left")
    return fig, {"recursive_b2": pd.DataFrame(rows), "noise_sweep": sweep}


@lru_cache(maxsize=None)
def _noise_sweep() -> pd.DataFrame:
    rows = []
    runs = _p("monte_carlo_runs")
    for noise in _p("degradation_levels"):
        bound = rc.surface_bound(noise)
        for est in ("recursive", "smooth-ml"):
            mc = rc.monte_carlo(noise, est)
            ratio = mc["rms"] / bound
            rows.append({"sqrt_r": noise, "estimator": est, "rms_b2": mc["rms"][1],
                         "ratio_b1": ratio[0], "ratio_b2": ratio[1],
                         "ratio_b6": ratio[2], "failure_fraction": mc["failures"] / runs,
                         "bound_b1": bound[0], "bound_b2": bound[1], "bound_b6": bound[2]})
    return pd.DataFrame(rows)


@figure("II-11", title="Fig. II-11 — time history of the measurement residues",
        caption=("(a) Innovation of the lateral component, z2(n) − ẑ2(n|n−1), of the recursive estimator on one "
                 "run (middle noise level), in units of √r. (b) Its sample autocorrelation with the ±2/√N band of "
                 "a white sequence: after the first points the residues are white, as a good model requires "
                 "(Ch. II §5)."),
        data={SIM: ["clearance_ratio", "pivot_distance", "tilt_range", "n_points", "bias", "noise_levels",
                    "prior_std", "seed"]})
def fig_ii11():
    noise = _p("noise_levels")[1]
    est = _history(noise)
    nu = est.innovation[:, 1] / noise
    n = np.arange(1, nu.size + 1)
    tail = nu[10:] - nu[10:].mean()
    lags = np.arange(0, 21)
    acf = np.array([np.sum(tail[: tail.size - k] * tail[k:]) for k in lags]) / np.sum(tail**2)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10.0, 3.6))
    ax.plot(n, nu, "-", color="#0072B2", lw=0.9)
    ax.set(xlabel="measurement n", ylabel="innovation ν2 / √r", title="(a)")
    bx.bar(lags, acf, width=0.6, color="#0072B2")
    band = 2 / np.sqrt(tail.size)
    bx.axhspan(-band, band, color="k", alpha=0.1, lw=0)
    bx.set(xlabel="lag (points 11…N)", ylabel="autocorrelation", title="(b)")
    return fig, {"innovation": pd.DataFrame({"n": n, "nu2_over_sqrt_r": nu}),
                 "autocorrelation": pd.DataFrame({"lag": lags, "acf": acf})}


@figure("II-12", title="Fig. II-12 — time history of the filtered (normalised) log-likelihood",
        caption=("Cumulative mean of the normalised innovation νᵀWν of the recursive estimator (W: the innovation "
                 "covariance inverse with the free pose directions projected out; the thesis' own definition is "
                 "lost) for the three noise levels, one run each (the same normal draws, scaled, so the curves "
                 "nearly coincide: the statistic does not depend on √r). It converges to the number of "
                 "constraint dimensions, k_h = 1, as Ch. II §5 requires."),
        data={SIM: ["clearance_ratio", "pivot_distance", "tilt_range", "n_points", "bias", "noise_levels",
                    "prior_std", "seed"]})
def fig_ii12():
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    rows = []
    for noise, color in zip(_p("noise_levels"), ("#0072B2", "#009E73", "#CC79A7")):
        est = _history(noise)
        n = np.arange(1, est.nis.size + 1)
        filtered = est.filtered_nis()
        ax.plot(n, filtered, color=color, label=f"√r = {noise:g}")
        rows += [{"sqrt_r": noise, "n": int(k), "filtered_nis": v} for k, v in zip(n, filtered)]
    ax.axhline(1.0, color="k", lw=0.8, label="k_h = 1")
    ax.set(xlabel="measurement n", ylabel="filtered normalised log-likelihood", ylim=(0, 3))
    ax.legend()
    return fig, {"filtered_nis": pd.DataFrame(rows)}


@figure("bias-efficiency", title="Efficiency of the bias estimators against the Cramér–Rao bound (new)",
        caption=("RMS error of the final bias estimate divided by the Cramér–Rao bound of the estimators' own "
                 "model (each pose free on the contact surface C-3), 200 seeded runs per point with 95 % "
                 "percentile-bootstrap intervals, read from the committed sweep "
                 "data/simunovic1979/results/bias_2d_efficiency.csv (python -m papers.simunovic1979.recipes "
                 "--sweep). (a) Lateral component b2 against the noise √r/R at N = 100; (b) b2 against N at "
                 "√r/R = 0.002; (c) all three components at N = 100, √r/R = 0.002. 1 = efficient. The smooth "
                 "ML fit and the re-linearised recursive filter (ours) are efficient at small noise; the EKFs keep "
                 "an error floor that grows as the noise falls and N grows (the thesis' linearisation at the "
                 "previous estimate does better than the measurement one; three iterated passes do worse); the "
                 "thesis' RCSV6 start (first measurement, Σ = 10 R) begins a whole pose away with a prior of a "
                 "few noise σ and fails or locks in errors; the smooth cost as coded (L″) is biased. Above "
                 "√r/R ≈ 0.01 ratios below 1 only mean the bound (for unbiased estimators) no longer applies: the "
                 "recursive estimates are held by their prior."),
        data={SIM: ["noise_levels"]},
        claims=["bias-efficiency-*"])
def fig_efficiency():
    table = rc.efficiency_table()
    noise0 = _p("noise_levels")[0]
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(15.0, 4.6), constrained_layout=True)

    def errorbars(axis, part, x, key, est, offset=1.0):
        label, color, marker = ESTIMATORS[est]
        y = part[f"ratio_{key}"].to_numpy()
        err = np.abs(np.vstack([y - part[f"ratio_{key}_low"], part[f"ratio_{key}_high"] - y]))
        axis.errorbar(np.asarray(x) * offset, y, yerr=err, marker=marker, color=color, ms=4, capsize=2, lw=1,
                      label=label)

    for k, est in enumerate(ESTIMATORS):
        offset = 1.0 + 0.03 * (k - 3)   # spread the markers a little so the intervals do not overlap
        part = table[(table.estimator == est) & (table.N == 100)].sort_values("sqrt_r")
        errorbars(ax, part, part.sqrt_r, "b2", est, offset)
        part = table[(table.estimator == est) & np.isclose(table.sqrt_r, noise0)].sort_values("N")
        errorbars(bx, part, part.N, "b2", est, offset)
    for axis in (ax, bx):
        axis.set_xscale("log")
        axis.set_yscale("log")
        axis.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(_p("noise_levels"), labels=[f"{v:g}" for v in _p("noise_levels")])
    ax.xaxis.set_minor_formatter(plt.NullFormatter())
    ax.set(xlabel="√r / R", ylabel="RMS(b̂2 − b2) / bound", title="(a) b2, N = 100")
    bx.set(xlabel="number of measurements N", ylabel="RMS(b̂2 − b2) / bound", title=f"(b) b2, √r/R = {noise0:g}")
    bx.set_xticks([25, 50, 100, 200], labels=["25", "50", "100", "200"])
    bx.minorticks_off()
    cell = table[(table.N == 100) & np.isclose(table.sqrt_r, noise0)].set_index("estimator")
    width = 0.11
    for k, est in enumerate(ESTIMATORS):
        label, color, _ = ESTIMATORS[est]
        row = cell.loc[est]
        y = np.array([row[f"ratio_{c}"] for c in ("b1", "b2", "b6")])
        low = np.array([row[f"ratio_{c}_low"] for c in ("b1", "b2", "b6")])
        high = np.array([row[f"ratio_{c}_high"] for c in ("b1", "b2", "b6")])
        cx.bar(np.arange(3) + (k - 3) * width, y, width, yerr=[y - low, high - y], color=color, capsize=2,
               label=label if k else None)
    cx.set_yscale("log")
    cx.axhline(1.0, color="k", lw=0.8)
    cx.set_xticks(range(3), labels=list(COMPONENTS))
    cx.set(ylabel="RMS error / bound", title=f"(c) N = 100, √r/R = {noise0:g}")
    ax.legend(fontsize=7, loc="upper left")
    return fig, {"efficiency": table}
