"""Claim callables for Pham (1979) Ch. 6, the compliant wrist (``claims_wrist.toml``).

The thesis gives the device only symbolically (b, h, k); the numeric designs used here
are the choices of ``data/pham1979/wrist.toml``. Comparisons of a matrix built from
the geometry with the printed closed form return the largest elementwise difference
(relative to the largest entry), so the ledger value is 0.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize

from forceasm import data, wrist
from forceasm.bilateral import kutzbach
from forceasm.worktable import connectivity

WRIST = "pham1979/wrist.toml"

#: The kinematic model of Fig. 6.2, itemised (the text gives only the totals).
WRIST_LINKS = (("base", 1), ("platform", 1), ("ram halves", 12))
WRIST_JOINTS = (("spheric pair at a ram end", 12, 3), ("cylindrical pair between ram halves", 6, 2))
#: Freedoms that move no platform: each ram spinning about its axis (Fig. 6.3a) and one
#: half of each ram spinning relative to the other (Fig. 6.3b).
REDUNDANT = (("ram spin", 6), ("half-ram relative spin", 6))


def _designs():
    return [tuple(bh) for bh in data.value(WRIST, "property_designs")]


def _reference():
    b, h, k = data.value(WRIST, "reference_design")
    return b, h, k


def wrist_mobility() -> list[int]:
    """``[n, j, Σf, F, redundant, F_active, C_PB]`` of the device (§6.2.1)."""
    n = sum(c for _, c in WRIST_LINKS)
    j = sum(c for _, c, _ in WRIST_JOINTS)
    sum_f = sum(c * f for _, c, f in WRIST_JOINTS)
    mobility = kutzbach(n, j, sum_f)
    redundant = sum(c for _, c in REDUNDANT)
    active = mobility - redundant
    return [n, j, sum_f, mobility, redundant, active, connectivity(active, 6)]


def _relative_gap(a, b) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


def compatibility_vs_eq61() -> float:
    """Largest relative difference between [a] from the ram geometry and Eq. 6.1, over the chosen designs."""
    return max(_relative_gap(wrist.compatibility_matrix(b, h), wrist.compatibility_matrix_eq61(b, h))
               for b, h in _designs())


def row1_vs_derivation() -> float:
    """Row 1 of [a] from geometry against the worked derivation Δℓ1 = (b x + h z − bh√3/3 θx + b²√3/3 θz)/ℓ0."""
    worst = 0.0
    for b, h in _designs():
        l0 = wrist.free_length(b, h)
        printed = np.array([b, 0.0, h, -b * h * math.sqrt(3) / 3, 0.0, b * b * math.sqrt(3) / 3]) / l0
        worst = max(worst, _relative_gap(wrist.compatibility_matrix(b, h)[0], printed))
    return worst


def stiffness_vs_eq63() -> float:
    """Largest relative difference between aᵀ k a (geometry) and the printed diagonal [S] of Eq. 6.3."""
    return max(_relative_gap(wrist.stiffness_matrix(b, h, 2.0), wrist.stiffness_matrix_eq63(b, h, 2.0))
               for b, h in _designs())


def compliance_vs_printed() -> float:
    """Largest relative difference between [S]⁻¹ (geometry) and the printed [C] (§6.3.3)."""
    return max(_relative_gap(wrist.compliance_matrix(b, h, 2.0), wrist.compliance_matrix_closed_form(b, h, 2.0))
               for b, h in _designs())


def reference_stiffness_diagonal() -> list[float]:
    """D14: diag [S] (N/mm, N·mm/rad) for the reference design b = 30 mm, h = 20 mm, k = 2 N/mm."""
    return np.diag(wrist.stiffness_matrix(*_reference())).tolist()


def coupling_about_centroid() -> float:
    """Largest |translation–rotation coupling| of [S] about O relative to its largest entry, over the designs."""
    worst = 0.0
    for b, h in _designs():
        S = wrist.stiffness_matrix(b, h, 2.0)
        worst = max(worst, wrist.coupling_norm(S) / np.abs(S).max())
    return worst


def lateral_isotropy() -> list[float]:
    """``[max |S_xx − S_yy|/S_xx, max |S_θxθx − S_θyθy|/S_θxθx]`` over the designs."""
    out = [0.0, 0.0]
    for b, h in _designs():
        d = np.diag(wrist.stiffness_matrix(b, h, 2.0))
        out = [max(out[0], abs(d[0] - d[1]) / d[0]), max(out[1], abs(d[3] - d[4]) / d[3])]
    return out


def isotropy_ratios() -> list[float]:
    """``[b/h with S_xx = S_zz, h/b with S_θxθx = S_θzθz]``, each solved numerically from [S]."""
    def translational(ratio):
        d = np.diag(wrist.stiffness_matrix(ratio * 20.0, 20.0, 2.0))
        return d[0] - d[2]

    def rotational(ratio):
        d = np.diag(wrist.stiffness_matrix(20.0, ratio * 20.0, 2.0))
        return d[3] - d[5]

    return [optimize.brentq(translational, 0.1, 10.0, xtol=1e-14), optimize.brentq(rotational, 0.1, 10.0, xtol=1e-14)]


def summary_pure_motions() -> list[float]:
    """§6.6 'purely translational … purely rotational': ``[max |rotation| per unit force, max |translation| per unit moment]``.

    Over 200 random unit forces and unit moments at O on every chosen design, relative to
    the compliance scale of each block (dimensionless).
    """
    rng = np.random.default_rng(66)
    worst = [0.0, 0.0]
    for b, h in _designs():
        C = wrist.compliance_matrix(b, h, 2.0)
        forces = rng.normal(size=(200, 3))
        moments = rng.normal(size=(200, 3))
        moved_by_force = np.hstack([forces, np.zeros((200, 3))]) @ C.T
        moved_by_moment = np.hstack([np.zeros((200, 3)), moments]) @ C.T
        worst[0] = max(worst[0], np.abs(moved_by_force[:, 3:]).max() / np.abs(moved_by_force[:, :3]).max())
        worst[1] = max(worst[1], np.abs(moved_by_moment[:, :3]).max() / np.abs(moved_by_moment[:, 3:]).max())
    return worst


def summary_direction_deviation_deg() -> list[float]:
    """Angle (deg) between a 45° force (moment) in the x–z plane and the translation (rotation) it causes, reference design.

    §6.6 says the motions are 'in the direction of' the force or moment: true along the
    axes and in the x–y plane, off by these angles in between unless b = √2 h
    (translation) or h = √2 b (rotation).
    """
    C = wrist.compliance_matrix(*_reference())
    direction = np.array(data.value(WRIST, "summary_force_direction"), dtype=float)
    direction /= np.linalg.norm(direction)

    def angle(u, v):
        return math.degrees(math.acos(np.clip(u @ v / (np.linalg.norm(u) * np.linalg.norm(v)), -1.0, 1.0)))

    translation = C[:3, :3] @ direction
    rotation = C[3:, 3:] @ direction
    return [angle(translation, direction), angle(rotation, direction)]


def linearisation_error(scale: float = 1.0) -> float:
    """Max |exact ram-length change − [a]Δd| (mm) for 200 small displacements (≤ 0.03 mm, 3e-4 rad,
    times ``scale``), reference design."""
    b, h, _ = _reference()
    rng = np.random.default_rng(61)
    d = scale * np.hstack([rng.uniform(-0.03, 0.03, (200, 3)), rng.uniform(-3e-4, 3e-4, (200, 3))])
    exact = wrist.ram_lengths(b, h, d) - wrist.free_length(b, h)
    return float(np.abs(exact - d @ wrist.compatibility_matrix(b, h).T).max())


def linearisation_order() -> float:
    """How the error of Eq. 6.1 scales: log2 of its ratio when every displacement is halved (2 for a
    first-order-exact relation, whose error is second order)."""
    return float(np.log2(linearisation_error(1.0) / linearisation_error(0.5)))
