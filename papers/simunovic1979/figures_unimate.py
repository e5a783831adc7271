"""Figures II-13 … II-16 of Simunovic (1979) from the re-simulated big-peg experiment, and two new ones.

The thesis' raw data is lost; :func:`forceasm.sims.unimate.run_experiment` re-creates it in
Drake (the Unimate 5000 holding the Ø188.2 mm peg in two-point contact with the
Ø190.5 mm hole under a force loop), :func:`forceasm.sims.unimate.reduce_experiment` applies
program LISTING, and the estimators of :mod:`forceasm.bias` process the result as
STT6D (smooth) and RCSV6 (recursive) did. The simulation runs once per process.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import forceasm
from forceasm import bias, data
from forceasm import kinematics as kin
from forceasm import unimate as um
from forceasm.registry import figure

DATA = [um.DATA_FILE]
#: prior of the recursive estimator and start of the smooth one: the nominal hole, with these standard deviations
#: (the smooth fits keep the nominal hole's roll about its axis, which no contact reveals)
PRIOR_STD = np.array([5.0, 5.0, 5.0, 0.02, 0.02, 0.02])


@dataclass
class Processed:
    run: object
    reduced: object
    model: bias.TwoPointContactModel
    smooth: bias.SmoothEstimate          #: cost L'' as LKFCT codes it
    smooth_ml: bias.SmoothEstimate       #: maximum-likelihood weighting (our labelled extension)
    recursive: bias.RecursiveEstimate
    recursive_uniform: bias.RecursiveEstimate  #: with R(n) for 1/12 count² (uniform rounding)


@lru_cache(maxsize=1)
def experiment() -> Processed:
    """Simulate, reduce (writing ``build/data/simunovic1979/``) and estimate, once per process."""
    from forceasm.sims import unimate as su

    run = su.run_experiment()
    reduced = su.reduce_experiment(run)
    su.write_experiment_data(run, reduced, forceasm.BUILD / "data" / "simunovic1979")
    model = bias.TwoPointContactModel(reduced.radius, reduced.c)
    b0 = reduced.bias_nominal
    smooth = bias.smooth_estimator(reduced.z, reduced.R, model, b0=b0, cost="thesis")
    smooth_ml = bias.smooth_estimator(reduced.z, reduced.R, model, b0=b0, cost="ml")
    prior = np.diag(PRIOR_STD**2)
    # the thesis' EKF: Z and H evaluated at the previous estimate (App. F §2), as RCSV6/ZHOFX do
    recursive = bias.recursive_estimator(reduced.z, reduced.R, model, b0=b0, b0_cov=prior, linearize="previous")
    uniform = float(data.value(um.DATA_FILE, "encoder_variance_uniform"))
    recursive_uniform = bias.recursive_estimator(reduced.z, reduced.R * uniform, model, b0=b0, b0_cov=prior,
                                                 linearize="previous")
    return Processed(run, reduced, model, smooth, smooth_ml, recursive, recursive_uniform)


def peg_in_hole(x_hp) -> np.ndarray:
    """``x^PH``: the peg frame P relative to the hole frame H (Fig. II-8): tip position in H, then rotation."""
    return kin.invert_x(x_hp)


def with_nominal_roll(bias_rh, bias_reference) -> np.ndarray:
    """``x^RH`` with the hole turned about its own axis so that its e2 axis lines up with the reference's.

    The roll of a round hole about its axis is unobservable (TPC6D does not change),
    so an estimator leaves it wherever its start or prior put it; this fixes that
    gauge to the reference (the nominal hole) before positions are read in H axes.
    """
    T_R_H = np.linalg.inv(kin.transform_from_x(bias_rh))
    e2_ref = np.linalg.inv(kin.transform_from_x(bias_reference))[:3, 1]
    alpha = np.arctan2(T_R_H[:3, 2] @ e2_ref, T_R_H[:3, 1] @ e2_ref)
    roll = np.eye(4)
    roll[1:3, 1:3] = [[np.cos(alpha), -np.sin(alpha)], [np.sin(alpha), np.cos(alpha)]]
    return kin.x_from_transform(np.linalg.inv(T_R_H @ roll))


def hole_axis_and_centre(T_0_R, bias_rh) -> np.ndarray:
    """Hole-mouth centre (mm) and axis direction of ``T_0_H = T_0_R · T(x^RH)⁻¹`` in the frame R.

    These five numbers are what the contact determines: a turn of the round hole
    about its own axis changes nothing the estimators can see. Returns
    ``(centre_1, centre_2, centre_3, axis_2, axis_3)`` with the centre and the axis
    ``e1ᴴ`` in R's axes (``axis_2, axis_3`` are its small lateral components, rad).
    """
    T_R_H = np.linalg.inv(kin.transform_from_x(bias_rh))
    return np.concatenate([T_R_H[..., :3, 3], T_R_H[..., 1:3, 0]], axis=-1)


def _hole_jacobian(T_0_R, b) -> np.ndarray:
    step = 1e-6
    cols = [(hole_axis_and_centre(T_0_R, b + e) - hole_axis_and_centre(T_0_R, b - e)) / (2 * step)
            for e in np.eye(6) * step]
    return np.stack(cols, axis=-1)


def _hole_sigma(T_0_R, est: bias.SmoothEstimate) -> np.ndarray:
    """First-order σ of :func:`hole_axis_and_centre` from a smooth fit's covariance (roll held, so finite)."""
    F = _hole_jacobian(T_0_R, est.estimate)
    return np.sqrt(np.diag(F @ est.cov @ F.T))


def bias_information(model, x_true, b_true, R) -> np.ndarray:
    """Cumulative Fisher information on ``x^RH`` after each point (the estimators' own model, App. F).

    ``Σ_n Gᵀ (J R Jᵀ)⁻¹ G`` with ``G = ∂h/∂b`` and ``J = ∂h/∂z`` at the truth, as
    :func:`forceasm.bias.constrained_bias_crb`, but kept per point and without the
    inverse: the hole's roll about its own axis is unobservable, so the matrix is
    singular and only functions such as :func:`hole_axis_and_centre` have a bound.
    """
    z = model.measure(b_true, x_true)
    _, dh = model.constraint(x_true)
    dx_dz, dx_db = model.state_jacobians(z, b_true)
    J, G = dh @ dx_dz, dh @ dx_db
    V = J @ R @ np.swapaxes(J, -1, -2)
    per_point = np.einsum("nji,njk,nkl->nil", G, np.linalg.inv(V), G)
    return np.cumsum(per_point, axis=0)


def _significant(frame: pd.DataFrame, digits: int = 7) -> pd.DataFrame:
    """Round the float columns to ``digits`` significant digits for the CSV.

    Seven digits are far beyond the µm and µrad that matter, and they keep the tables
    readable. (The tables are deterministic without it: the smooth fits hold the
    unobservable roll of the hole, see :func:`forceasm.bias.smooth_estimator`.)
    """
    out = frame.copy()
    for name in out.columns:
        if out[name].dtype.kind == "f":
            out[name] = [float(f"{v:.{digits}g}") for v in out[name]]
    return out


def _component_axes(n_axes, title=None):
    fig, axes = plt.subplots(n_axes, 1, figsize=(7.0, 2.3 * n_axes), sharex=True, constrained_layout=True)
    if title:
        fig.suptitle(title)
    return fig, np.atleast_1d(axes)


@figure("II-13", title="Fig. II-13 — position computed by the smooth estimator on (simulated) experimental data",
        caption="Components 2 and 3 of the peg position relative to the hole, x^PH (the tip's lateral offsets in "
                "H), against the measurement number n: the smooth estimator (STT6D) with the cost L'' of F-14 as "
                "LKFCT codes it and with maximum-likelihood weighting (our extension), each evaluated at its bias "
                "estimate (F-15), the measurement read with the nominal (biased) hole pose, and the simulation's "
                "truth, which the thesis could not show. The hole's unobservable roll is set to the nominal one.",
        data=DATA)
def fig_ii13():
    e = experiment()
    red = e.reduced
    n = np.arange(1, red.z.shape[0] + 1)

    def states(b):
        return peg_in_hole(e.model.state_from_measurement(red.z, with_nominal_roll(b, red.bias_nominal)))

    est, est_ml = states(e.smooth.estimate), states(e.smooth_ml.estimate)
    measured = states(red.bias_nominal)
    truth = peg_in_hole(red.x_hp_true)
    fig, axes = _component_axes(2)
    for ax, i in zip(axes, (1, 2)):
        ax.plot(n, measured[:, i], ".", ms=3, color="0.6", label="measured (nominal hole)")
        ax.plot(n, est[:, i], "-", lw=1.4, label="smooth, thesis cost")
        ax.plot(n, est_ml[:, i], "-", lw=1.2, label="smooth, ML cost")
        ax.plot(n, truth[:, i], "--", lw=1.0, color="k", label="true")
        ax.set_ylabel(f"$x_{i + 1}^{{PH}}$ (mm)")
    axes[0].legend(fontsize=8, ncol=4)
    axes[-1].set_xlabel("measurement n")
    table = pd.DataFrame({"n": n, "smooth_x2": est[:, 1], "smooth_x3": est[:, 2], "smooth_ml_x2": est_ml[:, 1],
                          "smooth_ml_x3": est_ml[:, 2], "measured_x2": measured[:, 1],
                          "measured_x3": measured[:, 2], "true_x2": truth[:, 1], "true_x3": truth[:, 2]})
    return fig, {"positions": _significant(table)}


@figure("II-14", title="Fig. II-14 — position computed by the recursive estimator on (simulated) experimental data",
        caption="Components 1 (axial depth of the peg tip below the mouth) and 2 (lateral offset) of x^PH against "
                "n: the recursive estimator (RCSV6/KF6D, information-form EKF linearised at the previous estimate as "
                "the thesis does, prior = nominal hole), the "
                "measurement read with the nominal hole pose, and the truth.",
        data=DATA)
def fig_ii14():
    e = experiment()
    n = np.arange(1, e.reduced.z.shape[0] + 1)
    est = peg_in_hole(e.recursive.state)
    measured = peg_in_hole(e.model.state_from_measurement(e.reduced.z, e.reduced.bias_nominal))
    truth = peg_in_hole(e.reduced.x_hp_true)
    fig, axes = _component_axes(2)
    for ax, i in zip(axes, (0, 1)):
        ax.plot(n, measured[:, i], ".", ms=3, color="0.6", label="measured (nominal hole)")
        ax.plot(n, est[:, i], "-", lw=1.4, label="recursive estimate (thesis EKF)")
        ax.plot(n, truth[:, i], "--", lw=1.0, color="k", label="true")
        ax.set_ylabel(f"$x_{i + 1}^{{PH}}$ (mm)")
    axes[0].legend(fontsize=8, ncol=3)
    axes[-1].set_xlabel("measurement n")
    table = pd.DataFrame({"n": n, "recursive_x1": est[:, 0], "recursive_x2": est[:, 1], "measured_x1": measured[:, 0],
                          "measured_x2": measured[:, 1], "true_x1": truth[:, 0], "true_x2": truth[:, 1]})
    return fig, {"positions": _significant(table)}


def smooth_residuals(e: Processed) -> np.ndarray:
    """First-order measurement residual of the smooth estimate: ``û = R Jᵀ (J R Jᵀ)⁻¹ h`` (F-12).

    The smooth estimator reads each state off its measurement (F-15), so ``z − g``
    vanishes identically; the residual is the smallest correction of ``z(n)`` that
    puts it on the contact manifold.
    """
    z, R = e.reduced.z, e.reduced.R
    b = e.smooth.estimate
    x = e.model.state_from_measurement(z, b)
    h, dh = e.model.constraint(x)
    dx_dz, _ = e.model.state_jacobians(z, b)
    J = dh @ dx_dz
    V = J @ R @ np.swapaxes(J, -1, -2)
    return np.einsum("nij,nkj,nk->ni", R, J, np.linalg.solve(V, h[..., None])[..., 0])


@figure("II-15", title="Fig. II-15 — measurement residues, component 5, on (simulated) experimental data",
        caption="Residual of component 5 of z^RP (the rotation about axis 2) against n, for the recursive "
                "estimator (z - g(b(n), x(n|n)), the text's reading) and for the smooth estimator (the first-order "
                "correction R J^T (J R J^T)^-1 h, the caption's reading), with the +-1 sigma band of R(n) as "
                "LISTING computes it (1 count^2 per encoder). A good model leaves white residues (Ch. II §5).",
        data=DATA)
def fig_ii15():
    e = experiment()
    n = np.arange(1, e.reduced.z.shape[0] + 1)
    rec = e.recursive.residual[:, 4]
    smo = smooth_residuals(e)[:, 4]
    sigma = np.sqrt(e.reduced.R[:, 4, 4])
    fig, ax = plt.subplots(figsize=(7.0, 3.2), constrained_layout=True)
    ax.fill_between(n, -sigma * 1e3, sigma * 1e3, color="0.88", label=r"$\pm\sigma$ of R(n)")
    ax.plot(n, rec * 1e3, "-", lw=1.0, label="recursive")
    ax.plot(n, smo * 1e3, "-", lw=1.0, label="smooth")
    ax.set_xlabel("measurement n")
    ax.set_ylabel(r"residue of $z_5^{RP}$ (mrad)")
    ax.legend(fontsize=8)
    lag1 = float(np.corrcoef(rec[1:], rec[:-1])[0, 1])
    table = pd.DataFrame({"n": n, "recursive": rec, "smooth": smo, "sigma": sigma})
    summary = pd.DataFrame({"quantity": ["lag-1 autocorrelation of the recursive residue"], "value": [lag1]})
    return fig, {"residues": _significant(table), "whiteness": _significant(summary)}


@figure("II-16", title="Fig. II-16 — normalised log-likelihood from (simulated) experimental data",
        caption="Cumulative mean of the normalised innovation of the recursive estimator against n; for a "
                "correct model it tends to the number of constraint equations k_h = 2 (the thesis' 'degrees of "
                "freedom'). With LISTING's 1 count^2 per encoder the covariance is 12 times the variance of a "
                "rounding error and the statistic settles near 2/12; with 1/12 count^2 it settles near 2 (about "
                "2.4: the 256-gon mouth and the sensor's deflection are not in the model).",
        data=DATA)
def fig_ii16():
    e = experiment()
    n = np.arange(1, e.reduced.z.shape[0] + 1)
    thesis = e.recursive.filtered_nis()
    uniform = e.recursive_uniform.filtered_nis()
    k_h = e.model.k_h
    fig, ax = plt.subplots(figsize=(7.0, 3.2), constrained_layout=True)
    band = 2 * np.sqrt(2 * k_h / n)  # ±2 sd of a mean of n chi-square(k_h) variables
    ax.fill_between(n, k_h - band, k_h + band, color="0.9", label=r"$k_h \pm 2$ sd")
    ax.axhline(k_h, color="k", lw=0.8)
    ax.plot(n, uniform, lw=1.4, label="R(n) for 1/12 count$^2$")
    ax.plot(n, thesis, lw=1.4, label="R(n) for 1 count$^2$ (LISTING)")
    ax.set_ylim(0, 2 * k_h + 1)
    ax.set_xlabel("measurement n")
    ax.set_ylabel("filtered normalised log-likelihood")
    ax.legend(fontsize=8)
    table = pd.DataFrame({"n": n, "listing_1count2": thesis, "uniform_1_12count2": uniform})
    return fig, {"nis": _significant(table)}


@figure("unimate-bias", title="Estimated hole pose against the true one, with the Cramér–Rao band (new)",
        caption="Error of the hole-mouth centre (mm, in the reference frame R) and of the hole axis (mrad) "
                "implied by the bias estimates after n points: recursive (with LISTING's R and with 1/12 count^2) "
                "and the final smooth estimates (thesis cost L'' and ML cost), against the truth the simulation "
                "knows. Shaded: +-2 sigma "
                "Cramer-Rao bound for the estimators' own model with the encoder rounding variance 1/12 "
                "count^2. The hole's roll about its axis is unobservable and not shown.",
        data=DATA)
def fig_unimate_bias():
    e = experiment()
    red = e.reduced
    n = np.arange(1, red.z.shape[0] + 1)
    truth = hole_axis_and_centre(red.T_0_R, red.bias_true)
    uniform = float(data.value(um.DATA_FILE, "encoder_variance_uniform"))
    info = bias_information(e.model, red.x_hp_true, red.bias_true, red.R * uniform)
    F = _hole_jacobian(red.T_0_R, red.bias_true)
    sigma = np.sqrt(np.stack([np.diag(F @ np.linalg.pinv(I, rcond=1e-10, hermitian=True) @ F.T) for I in info]))
    rec = hole_axis_and_centre(red.T_0_R, e.recursive.bias) - truth
    rec12 = hole_axis_and_centre(red.T_0_R, e.recursive_uniform.bias) - truth
    smooth = hole_axis_and_centre(red.T_0_R, e.smooth.estimate) - truth
    smooth_ml = hole_axis_and_centre(red.T_0_R, e.smooth_ml.estimate) - truth
    nominal = hole_axis_and_centre(red.T_0_R, red.bias_nominal) - truth
    names = ["centre 1 (mm)", "centre 2 (mm)", "centre 3 (mm)", "axis 2 (mrad)", "axis 3 (mrad)"]
    scale = np.array([1, 1, 1, 1e3, 1e3])
    fig, axes = plt.subplots(5, 1, figsize=(7.0, 9.0), sharex=True, constrained_layout=True)
    start = 5  # the bound is infinite until the contact has been seen from enough poses (II-6)
    for i, ax in enumerate(axes):
        s = scale[i]
        ax.fill_between(n[start:], -2 * sigma[start:, i] * s, 2 * sigma[start:, i] * s, color="0.88",
                        label=r"$\pm 2\sigma$ CRB")
        ax.plot(n, rec[:, i] * s, lw=1.2, label="recursive (LISTING R)")
        ax.plot(n, rec12[:, i] * s, lw=1.0, ls="--", label="recursive (1/12 count$^2$)")
        ax.axhline(smooth[i] * s, color="C2", lw=1.2, label="smooth, thesis cost")
        ax.axhline(smooth_ml[i] * s, color="C4", lw=1.2, ls="-.", label="smooth, ML cost")
        ax.axhline(nominal[i] * s, color="C3", lw=0.8, ls=":", label="nominal (prior)")
        ax.axhline(0, color="k", lw=0.6)
        lim = max(4 * sigma[-1, i] * s, 1.5 * abs(rec[-1, i] * s), 1.3 * abs(smooth[i] * s),
                  1.3 * abs(nominal[i] * s))
        ax.set_ylim(-lim, lim)
        ax.set_ylabel(names[i], fontsize=8)
    handles, names_ = axes[0].get_legend_handles_labels()
    fig.legend(handles, names_, loc="outside upper center", ncol=3, fontsize=7)
    axes[-1].set_xlabel("measurement n")
    labels = ["centre_1_mm", "centre_2_mm", "centre_3_mm", "axis_2_rad", "axis_3_rad"]
    final = pd.DataFrame({"component": labels, "true": truth, "nominal_error": nominal, "smooth_error": smooth,
                          "smooth_ml_error": smooth_ml,
                          "recursive_error": rec[-1], "recursive_1_12_error": rec12[-1], "crb_sigma": sigma[-1],
                          "smooth_sigma": _hole_sigma(red.T_0_R, e.smooth),
                          "smooth_ml_sigma": _hole_sigma(red.T_0_R, e.smooth_ml)})
    return fig, {"final_errors": _significant(final)}


@figure("unimate-contact", title="Contact maintained: sensed force, contact points and penetration (new)",
        caption="The simulated run: the sensor's vertical channel F (quantised to 0.11 N) with LISTING's "
                "thresholds (first F <= -50 N, keep F <= -5 N), the number of separate contact points (two-point "
                "contact = 2) and the deepest penetration against the radial clearance; shaded, the 150 points "
                "LISTING keeps. The run fails loudly if the contact is lost or penetrates more than the stated "
                "fraction of the clearance.",
        data=DATA,
        claims=["LISTING-contact-detection"])
def fig_unimate_contact():
    from forceasm.sims import unimate as su

    e = experiment()
    run, red = e.run, e.reduced
    R_mm, c = su.hole_geometry()
    fig, axes = plt.subplots(3, 1, figsize=(7.0, 6.5), sharex=True, constrained_layout=True)
    kept = (red.time[0], red.time[-1])
    for ax in axes:
        ax.axvspan(*kept, color="0.92", label="kept by LISTING")
    axes[0].plot(run.time, run.force, lw=1.0)
    axes[0].axhline(-50, color="C3", ls="--", lw=0.8, label="first contact, -50 N")
    axes[0].axhline(-5, color="C1", ls="--", lw=0.8, label="keep, -5 N")
    axes[0].set_ylabel("F (N)")
    axes[0].legend(fontsize=7, loc="lower left")
    axes[1].step(run.time, run.contact_points, where="post")
    axes[1].set_ylabel("contact points")
    axes[1].set_ylim(-0.2, 3.2)
    limit = float(data.value(um.DATA_FILE, "penetration_limit")) * R_mm * c
    axes[2].semilogy(run.time, np.maximum(run.max_depth, 1e-6) * 1e3, lw=1.0, label="deepest penetration")
    axes[2].axhline(limit * 1e3, color="C3", ls="--", lw=0.8, label="limit")
    axes[2].axhline(R_mm * c * 1e3, color="k", ls=":", lw=0.8, label="radial clearance")
    axes[2].set_ylabel("µm")
    axes[2].set_xlabel("time (s)")
    axes[2].legend(fontsize=7, loc="lower right")
    summary = pd.DataFrame({
        "quantity": ["simulated seconds", "points kept", "max penetration in kept window (µm)",
                     "min contact points in kept window", "force in kept window: min (N)",
                     "force in kept window: max (N)"],
        "value": [run.simulated_seconds, red.z.shape[0],
                  run.max_depth[red.sample].max() * 1e3, run.contact_points[red.sample].min(),
                  red.force.min(), red.force.max()]})
    return fig, {"run": _significant(summary)}
