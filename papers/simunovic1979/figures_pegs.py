"""Figures of Simunovic (1979) App. B / Ch. III (peg-in-hole statics), regenerated.

The thesis's figures are lost in the scan; these are computed from the model of
App. B with the parameters of ``data/simunovic1979/pegs.toml``. Every map overlays
the independent LP statics solver (:func:`forceasm.pegs.contact_forces_lp`) on the
closed forms, and shows the printed forms where they differ from the corrected ones.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import ListedColormap

from forceasm import data, pegs
from forceasm.registry import figure
from papers.simunovic1979.recipes_pegs import DATA, wedging_threshold_lp

#: LP verdicts drawn in Fig. B-7: slides, held by one contact only, held in two-point contact.
VERDICT_COLORS = ListedColormap(["#FFFFFF", "#F3D9A4", "#A9C8E8"])
CORRECTED, PRINTED = "#0072B2", "#D55E00"


def _p(name):
    return data.value(DATA, name)


def _sliding_lines(ax, lam, mu, *, printed):
    b = pegs.sliding_boundaries(lam, mu, printed=printed)
    x = np.linspace(-b["one_point"], b["one_point"], 2)
    style = dict(color=PRINTED, ls="--", lw=1.1) if printed else dict(color=CORRECTED, lw=1.4)
    for v in (1, -1):
        ax.plot(x, v * b["intercept"] + b["slope"] * x, **style)
        ax.axvline(v * b["one_point"], **style)


@figure("B-7", title="Fig. B-7 / III-2 — sliding conditions with the LP feasibility map",
        caption=("Plane (f2/f1, m3/(f1 r)) of the applied wrench at the peg tip, for three depths λ = l/(2rμ) "
                 "and two friction coefficients. Colour: the LP statics solver's verdict at each grid point — "
                 "blue: contact forces inside the friction cones hold the peg in two-point contact (either tilt); "
                 "sand: only a single contact can hold the force direction (B-8); white: no static solution, "
                 "the peg slides. Solid blue: corrected B-8 (|f2/f1| = 1/μ) and B-10 (slope −μ(λ+1), intercepts "
                 "±λ); dashed orange: as printed (|f2/f1| = μ, slope −λ/((λ+1)μ)). The LP boundary follows the "
                 "corrected lines. For λ < 1 (left) the LP holds every wrench: wedging is possible, so the "
                 "sliding region is necessary but not sufficient (Ch. III §3)."),
        data={DATA: ["unit_radius", "diagram_lams", "diagram_mus", "diagram_grid"]},
        claims=["III-pure-push", "III-margin", "B-9-point-I"])
def fig_b7():
    lams, mus, n = _p("diagram_lams"), _p("diagram_mus"), int(_p("diagram_grid"))
    r = _p("unit_radius")
    fig, axes = plt.subplots(len(mus), len(lams), figsize=(10.0, 6.6), constrained_layout=True)
    rows = []
    for i, mu in enumerate(mus):
        for j, lam in enumerate(lams):
            ax = axes[i, j]
            depth = 2 * lam * mu * r
            x_lim = 1.6 / mu
            y_lim = 1.25 * (2 * lam + 1)
            xs, ys = np.linspace(-x_lim, x_lim, n), np.linspace(-y_lim, y_lim, n)
            one_point = np.array([pegs.one_point_equilibrium_lp(1.0, x, mu) for x in xs])
            # Tilt −1 is the mirror image (f2, m3) → (−f2, −m3) of tilt +1 (tests check both by LP);
            # the grid is symmetric, so its map is the tilt +1 map turned by 180°.
            held_plus = np.array([[pegs.equilibrium_lp(1.0, x, y * r, r, depth, mu, tilt_sign=1) for x in xs]
                                  for y in ys])
            held_two_point = held_plus | held_plus[::-1, ::-1]
            verdict = np.where(held_two_point, 2, np.where(one_point[None, :], 1, 0))
            for a, y in enumerate(ys):
                for b, x in enumerate(xs):
                    two_point = bool(held_two_point[a, b])
                    rows.append({"lam": lam, "mu": mu, "f2_over_f1": x, "m3_over_f1r": y,
                                 "lp_two_point_held": two_point, "lp_one_point_held": bool(one_point[b]),
                                 "corrected_sliding": bool(pegs.in_sliding_region(x, y, lam, mu)),
                                 "printed_sliding": bool(pegs.in_sliding_region(x, y, lam, mu, printed=True))})
            ax.pcolormesh(xs, ys, verdict, cmap=VERDICT_COLORS, vmin=-0.5, vmax=2.5, shading="nearest")
            _sliding_lines(ax, lam, mu, printed=False)
            _sliding_lines(ax, lam, mu, printed=True)
            ax.set_xlim(-x_lim, x_lim)
            ax.set_ylim(-y_lim, y_lim)
            ax.set_title(f"λ = {lam:g}, μ = {mu:g}")
            if i == len(mus) - 1:
                ax.set_xlabel("f2 / f1")
            if j == 0:
                ax.set_ylabel("m3 / (f1 r)")
    handles = [plt.Line2D([], [], color=CORRECTED, lw=1.4, label="corrected B-8, B-10"),
               plt.Line2D([], [], color=PRINTED, ls="--", lw=1.1, label="printed B-8, B-10"),
               plt.Rectangle((0, 0), 1, 1, fc="#A9C8E8", label="LP: held, two-point"),
               plt.Rectangle((0, 0), 1, 1, fc="#F3D9A4", label="LP: held, one point"),
               plt.Rectangle((0, 0), 1, 1, fc="white", ec="0.6", label="LP: slides")]
    fig.legend(handles=handles, loc="outside lower center", ncol=5)
    return fig, {"lp_map": pd.DataFrame(rows)}


@figure("B-5", title="Fig. B-4 / III-3 — wedging map and the finite-angle conditions B-5",
        caption=("Left: small-angle wedging (zero applied force) in the plane (μ, l/(2r)); the LP finds a "
                 "self-equilibrated pair of contact forces (filled) exactly below the line λ = l/(2rμ) = 1 of "
                 "B-7 (open: none). Right: least friction coefficient for wedging at A and at B against the "
                 "tilt θ, for an exaggerated clearance ratio; lines: exact conditions (B-5 with the missing ½ "
                 "restored at A, the cone about the tilted peg side at B), dashed: as printed; markers: LP "
                 "bisection in the exact geometry, with the other contact made frictionally unlimited."),
        data={DATA: ["unit_radius", "wedge_clearance_ratio"]},
        claims=["B-5-line*", "B-7-wedging", "III-wedged-push"])
def fig_b5():
    r = _p("unit_radius")
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.5, 4.0), constrained_layout=True)
    mus, ratios = np.linspace(0.05, 0.6, 12), np.linspace(0.03, 0.8, 12)  # no grid point on λ = 1
    rows = []
    for mu in mus:
        for ratio in ratios:
            depth = 2 * r * ratio
            wedged = pegs.wedging_lp(pegs.small_angle_contacts(depth, r, mu))
            rows.append({"panel": "small-angle", "mu": mu, "depth_over_2r": ratio, "lp_wedged": wedged,
                         "b7_wedged": bool(pegs.wedging_possible(depth, r, mu))})
            left.plot(mu, ratio, "o", ms=4, color=CORRECTED, mfc=CORRECTED if wedged else "white")
    left.plot(mus, mus, color="k", lw=1.2, label="λ = 1 (B-7)")
    left.fill_between(mus, 0, mus, color=CORRECTED, alpha=0.12, label="wedging possible")
    left.set_xlabel("μ")
    left.set_ylabel("depth l / (2r)")
    left.set_ylim(0, 0.85)
    left.legend(loc="upper left")
    left.set_title("small angle: λ ≤ 1 ⇔ wedging (LP)")

    c = _p("wedge_clearance_ratio")
    R, rp = 1.0, 1.0 - c
    thetas = np.linspace(0.02, 0.3, 60)
    for contact, color in (("A", CORRECTED), ("B", "#009E73")):
        exact = [pegs.wedging_friction_threshold(t, R, rp, contact=contact) for t in thetas]
        printed = [pegs.wedging_friction_threshold(t, R, rp, contact=contact, printed=True) for t in thetas]
        right.plot(thetas, exact, color=color, label=f"{contact}: exact")
        right.plot(thetas, printed, color=color, ls="--", label=f"{contact}: printed B-5")
        for t in np.linspace(0.03, 0.29, 7):
            lp = wedging_threshold_lp(t, R, rp, contact, steps=30)
            right.plot(t, lp, "o", ms=4, color=color, mfc="white")
            rows.append({"panel": "finite-angle", "contact": contact, "tilt": t, "lp_threshold": lp,
                         "exact_threshold": pegs.wedging_friction_threshold(t, R, rp, contact=contact),
                         "printed_threshold": pegs.wedging_friction_threshold(t, R, rp, contact=contact,
                                                                              printed=True)})
    right.plot([], [], "o", color="0.3", mfc="white", ms=4, label="LP")
    right.set_yscale("log")
    right.set_xlabel("tilt θ (rad)")
    right.set_ylabel("least μ for wedging")
    right.set_title(f"finite angle, c = {c:g}")
    right.legend(ncol=2)
    return fig, {"wedging": pd.DataFrame(rows)}


@figure("B-27", title="B-27 — second-order moment of a compliance against its centre position",
        caption=("Spurious moment ratio dm3/(f1 r) that the deflection of a compliance adds to the sliding "
                 "condition B-10 (B-27), for a fixed deflection (δr2/r, δω3), against the axial position h1/r of "
                 "the centre of compliance, for three axial-to-lateral compliance ratios. Lines: B-27; markers: "
                 "the general second-order terms B-22 with the compliance of B-24 loaded to produce the same "
                 "deflection. Only a centre at the tip (h1 = 0) with c1 = c2 adds nothing (Ch. III §4). The "
                 "lateral term df2/f1 = −δω3 does not depend on the design."),
        data={DATA: ["b11_radius", "second_order_principal", "response_c1_over_c2", "response_deflection"]},
        claims=["B-23-terms", "B-24-centre", "B-26-direct", "B-27-passive", "III-compliance-centre"])
def fig_b27():
    dr2, dw3 = _p("response_deflection")
    r = _p("b11_radius")
    c = np.array(_p("second_order_principal"), float)
    h = np.linspace(-1.0, 1.0, 101)
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    rows = []
    for ratio, color in zip(_p("response_c1_over_c2"), ("#009E73", CORRECTED, PRINTED)):
        ax.plot(h, pegs.passive_control_terms(ratio, h, dr2, dw3)[1], color=color, label=f"c1/c2 = {ratio:g}")
        principal = np.array([ratio * c[1], c[1], *c[2:]])
        for h1_over_r in np.linspace(-0.9, 0.9, 7):
            h1 = h1_over_r * r
            # Load (f1 = 1, f2, m3) that produces the deflection: δr2 = (c2 + h1²c6) f2 − h1 c6 m3,
            # δω3 = c6 (m3 − h1 f2).
            c2, c6 = principal[1], principal[5]
            f2, m3 = np.linalg.solve([[c2 + h1**2 * c6, -h1 * c6], [-h1 * c6, c6]], [dr2 * r, dw3])
            C = pegs.compliance_about_centre(principal, [h1, 0.0, 0.0])
            df, dm = pegs.second_order_wrench(C, [1.0, f2, 0.0], [0.0, 0.0, m3])
            ax.plot(h1_over_r, dm[2] / r, "o", ms=4, color=color, mfc="white")
            rows.append({"c1_over_c2": ratio, "h1_over_r": h1_over_r, "dm3_over_f1r_b22": dm[2] / r,
                         "dm3_over_f1r_b27": float(pegs.passive_control_terms(ratio, h1_over_r, dr2, dw3)[1]),
                         "df2_over_f1_b22": df[1]})
    ax.axhline(0, color="k", lw=0.6)
    ax.axvline(0, color="k", lw=0.6)
    ax.plot([], [], "o", color="0.3", mfc="white", ms=4, label="B-22 + B-24")
    ax.set_xlabel("centre of compliance h1 / r (+: ahead of the tip, into the hole)")
    ax.set_ylabel("dm3 / (f1 r)")
    ax.set_title(f"δr2/r = {dr2:g}, δω3 = {dw3:g} rad")
    ax.legend()
    return fig, {"response": pd.DataFrame(rows)}


@figure("B-12-insertion", title="EXTENSION — insertion force against depth for a compliantly supported peg",
        caption=("Extension beyond the thesis, in the model of App. B (quasi-static, rigid, Coulomb): axial force "
                 "against depth for a Ø50 mm peg with 20 µm diametral clearance on a compliance with lateral "
                 "stiffness K_y and angular stiffness K_θ, whose centre lies L behind the tip, starting with a "
                 "lateral and an angular error (forceasm.pegs.insertion_force_profile). Markers: two-point "
                 "depths at which the LP confirms the state is marginal (held with 0.1 % less push, sliding "
                 "with 0.1 % more). With the centre at the tip only the angular spring undoes the angular "
                 "error, against the two-point couple, so f1 falls as 1/l; with the centre behind the tip the "
                 "wall force also turns the peg and two-point contact comes later, but the push then acts off "
                 "the contact line and jams the peg where l² < 4μL(R − r) (the push passes outside point I of "
                 "B-9), which a centre at the tip rules out. Here all three enter two-point contact at "
                 "λ < 1, where B-7 also allows a wedge (InsertionProfile.summary()); the model follows the "
                 "sliding branch."),
        data={DATA: ["mu", "insertion_example", "insertion_centre_distances"]})
def fig_insertion():
    params = dict(_p("insertion_example"))
    mu = _p("mu")
    depths = np.linspace(0.25, 60.0, 240)
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    rows = []
    for L, color in zip(_p("insertion_centre_distances"), ("#0072B2", "#009E73", "#D55E00")):
        prof = pegs.insertion_force_profile(depths, mu=mu, centre_distance=L, **params)
        force = np.where(prof.jammed, np.nan, prof.axial_force)
        ax.plot(prof.depth, force, color=color, label=f"L = {L:g} mm")
        # Two-point depths beyond λ = 1 (below it the LP holds any wedge), every 40th.
        beyond_wedging = (prof.contact == "A+B-") & (prof.depth > 2 * params["peg_radius"] * mu)
        for i in np.flatnonzero(beyond_wedging)[::40]:
            f1, f2, m3 = prof.applied_wrench[i]
            push_moment = L * prof.tilt[i] * f1  # the part of m3 that scales with the push
            held = lambda s: pegs.equilibrium_lp(s * f1, f2, m3 + (s - 1) * push_moment,
                                                 params["peg_radius"], prof.depth[i], mu)
            if held(0.999) and not held(1.001):
                ax.plot(prof.depth[i], force[i], "o", ms=4, color=color, mfc="white")
        rows += [{"centre_distance": L, "depth": d, "axial_force": f, "contact": c, "tilt": t}
                 for d, f, c, t in zip(prof.depth, prof.axial_force, prof.contact, prof.tilt)]
    ax.set_xlabel("depth of the tip below the mouth (mm)")
    ax.set_ylabel("axial force f1 (N)")
    ax.set_yscale("log")
    ax.set_title(f"μ = {mu:g}, K_y = {params['lateral_stiffness']:g} N/mm, K_θ = {params['angular_stiffness']:g} "
                 "N mm/rad")
    ax.legend()
    return fig, {"profiles": pd.DataFrame(rows)}
