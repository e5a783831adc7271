"""Quasi-static insertion of a compliantly supported rigid peg through a 45° chamfer:
tilt and lateral offset against depth, and the outcome (inserted, wedged, jammed, missed).

An extension beyond the sources. Simunovic (1979) App. B gives the statics of a peg in
a hole (Eqs. B-1 … B-4, the wedging condition B-7, the sliding diagram B-8 … B-11 and
the role of the compliance centre, B-12 … B-27); D. E. Whitney carried the same
statics into a full insertion model ("Quasi-static assembly of compliantly supported
rigid parts", ASME J. Dyn. Sys. Meas. Control 104(1):65–77, 1982). That paper is *not*
in our sources: nothing here is copied from it. The model below is derived from App. B
and rigid-body statics alone, and its chamfer phase from Pham (1979) §6.4 (Fig. 6.10d,
the L/D = 0.5 rule: :func:`forceasm.pegs.effective_length_ratio`).

Model (planar, quasi-static, rigid peg and hole, Coulomb friction μ = static = kinetic,
App. B's assumptions)
---------------------------------------------------------------------------------
*Hole frame*: lateral ``y`` (positive on the side of the lateral error), depth ``z``
positive *down* into the hole, mouth plane (the chamfer–bore edge) at ``z = 0``. The
bore walls are ``|y| = R`` for ``z ≥ 0``; the 45° chamfer of width ``w`` runs from the
mouth edges ``B± = (±R, 0)`` out to ``(±(R + w), −w)``; beyond it lies the flat top
``z = −w``. ``c = R − r`` is the radial clearance.

*Peg*: a rectangle of width ``D = 2r``; its pose is the tip-centre position ``(y, z)``
and the tilt ``θ``: a body point ``(s, h)`` (``s`` lateral, ``h`` height above the
tip along the axis) sits at ``(y + s cos θ − h sin θ, z − s sin θ − h cos θ)``.
**θ > 0: the upper end leans towards −y.** With the lateral error on the +y side this
is tilt *towards* the hole axis: the upper end leans towards the axis and the leading
(lowest) tip corner ``A−`` points into the hole. θ < 0 is tilt *away*: the upper end
leans outwards and the lowest corner ``A+`` is the outer one.

*Support*: a compliance centre O on the peg axis a height ``L`` above the tip, with
lateral stiffness ``K_x`` and angular stiffness ``K_θ`` about O and no coupling
(Eq. B-15; Pham's Eq. 6.3 device is diagonal about O). At rest the tip is at
``y = e0`` with tilt ``θ0`` (O at ``e0 − L sin θ0``). The support is driven straight
down the hole axis; the tip depth ``z`` is the independent variable (the axial spring
is not modelled: it changes the depth the drive must reach, not the state at a depth).

*Contacts* (the features of Fig. B-3): the tip corners ``A±`` (``s = ±r, h = 0``)
against the chamfer or the bore wall on their own side, and the mouth edges ``B±``
against the peg's sides ``s = ±r``. At every active contact friction ``μN`` opposes the
inward slide (the peg advances), as in App. B. On the chamfer the reaction therefore
makes the angle ``β = 45° − atan μ`` with the peg axis
(:func:`forceasm.pegs.chamfer_reaction_angle`).

*Equilibrium at a depth*: the generalised forces on ``y`` and ``θ`` vanish. With the
spring force at O, ``F = −K_x (y − L sin θ − e0 + L sin θ0)``, a contact force
``N (c_y, c_z)`` applied at body point ``(s, h)`` and the drive's push ``f = −Σ N c_z``
(acting at O, so with moment arm ``L sin θ`` — App. B's line of action B-1 through O)::

    Σ N c_y + F = 0                                                     (lateral)
    −K_θ (θ − θ0) − L cos θ F + Σ N q + f L sin θ = 0                  (tilt)
    q = c_y (−s sin θ − h cos θ) + c_z (−s cos θ + h sin θ)

Each active contact closes its gap (exact trigonometry, not small angles: near the
mouth ``r(1 − cos θ)`` is comparable with a 6 µm clearance). Modes are tried with the
fewest contacts first (free, one point, two points), the previous mode first among
equals; a mode is accepted when every normal force is ≥ 0, every open gap ≥ 0 and the
contact points lie on their features. This is the small-step, history-free selection
of :func:`forceasm.pegs.insertion_force_profile`, which models the bore phase alone
with small-angle gaps; :func:`profile` agrees with it there (tests).

Phases and outcomes
-------------------
1. *Approach and miss*: the peg descends at rest. If its outer tip corner lies beyond
   the chamfer's outer edge (``e0 + r cos θ0 ≥ R + w``) it lands on the flat top:
   **missed** (:func:`misses_chamfer`), whatever the support's stiffness.
2. *Chamfer crossing*: one-point contact of the outer rim corner on the chamfer. The
   reaction's line crosses the peg axis ``L* = r tan(45° + atan μ)`` above the tip
   (Pham §6.4; ``L*/D = 0.5`` frictionless); its moment about O,
   ``N (r(1 + μ) − L(1 − μ))/√2`` to first order, turns the peg: a centre above the
   crossing (``L > L*``, e.g. a peg mounted at its root) swings the tip in ahead of the
   top, i.e. tilts the peg *away* (θ decreases) — it straightens a peg tilted towards
   the axis and worsens one tilted away; ``L < L*`` does the opposite; ``L = L*``
   translates the peg without turning it (:func:`chamfer_moment_arm`).
3. *One-point contact in the bore*: the corner ``A±`` on its wall (reaction lateral,
   friction up: moment ``N(L − μr)`` about O, righting the peg) or a mouth edge ``B±``
   on the peg's side.
4. *Two-point contact* (``A+B−`` or ``A−B+``, Fig. B-3): the geometry fixes ``θ`` at
   the depth (:func:`forceasm.pegs.two_point_tilt`); the normal forces follow from
   the two balances. *Wedging condition*: two-point contact on opposite walls at an
   axial contact spacing ``l ≤ μD`` — Whitney's wedging geometry, ``λ = l/(μD) ≤ 1``,
   which is App. B's ``λ = l/(2rμ)`` (Eqs. B-7, B-9) with ``D = 2r`` (B-7 writes the
   hole radius ``R`` — the same to first order in the clearance ratio). There the
   friction cones overlap and App. B's Fig. B-4 wedge can hold any push, but the
   sliding solution exists too (Ch. III: for λ < 1 the sliding condition is necessary,
   not sufficient). *Jamming condition*: no mode slides — the wrench the support
   applies lies outside the sliding region of Fig. B-7 (Eqs. B-8, B-10;
   :func:`wrench_in_sliding_region`), e.g. the push through O's offset ``L sin θ``
   passes outside the cone-intersection point I of B-9 — or the push needed exceeds
   ``force_limit`` (in two-point contact the couple ``N l`` must turn the peg against
   ``K_θ``, so the push grows like ``2μ K_θ |θ − θ0| / l``).

   Outcomes (``wedge_rule="sliding"``, the default, the Drake trials' classification):
   **wedged** — the peg stops (jamming condition) in two-point contact at λ ≤ 1;
   **jammed** — it stops otherwise; **inserted** — the tip reaches ``target_depth``.
   ``wedge_rule="whitney"`` counts every first two-point contact at λ ≤ 1 as wedged
   (the conservative reading: the wedge can form there).

Not modelled: the peg's chamfer (a square-edged tip), contacts of the chamfer's outer
edges on the peg's side, the axial spring and gravity, dynamics (impacts, the drop of
the tip off the mouth edge), the 3-D geometry of a round peg (the tilt plane is taken
to contain the lateral error: tilt towards or away, Drake's azimuths 0 and π).

Worked example — a 12 mm peg, 12 µm diametral clearance, 1 mm error, 1.5° tilt, on
a rotationally soft device (7.5 N/mm, 5 N·m/rad) with its compliance centre at the
root of a 25 mm peg, μ = 0.1:

>>> common = dict(peg_diameter=0.012, diametral_clearance=12e-6, chamfer_width=2.5e-3,
...               lateral_stiffness=7500.0, angular_stiffness=5.0, mu=0.1, lateral_error=1e-3,
...               tilt=np.radians(1.5))
>>> str(predict_outcome(centre_height=0.025, tilt_direction="towards", **common))
'inserted'
>>> str(predict_outcome(centre_height=0.025, tilt_direction="away", **common))
'wedged'
>>> str(predict_outcome(centre_height=0.006, tilt_direction="towards", wedge_rule="whitney", **common))  # L = D/2
'wedged'
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from forceasm.pegs import effective_length_ratio, in_sliding_region, wedging_possible, wedging_ratio
from forceasm.validation import as_array, count, nonnegative_array, positive_array

__all__ = [
    "TILT_DIRECTIONS", "OUTCOMES", "MODES", "signed_tilt", "misses_chamfer",
    "chamfer_moment_arm", "chamfer_turn", "wedging_lambda", "wedging_condition", "wrench_in_sliding_region",
    "Profile", "profile", "predict_outcome", "WEDGE_RULES", "SuccessMap", "success_boundary",
    "default_target_depth",
]

#: :func:`profile` and :func:`predict_outcome` refuse more depth steps than this (the default is 240).
MAX_DEPTH_STEPS = 100_000
TILT_DIRECTIONS = ("towards", "away")
OUTCOMES = ("inserted", "wedged", "jammed", "missed")
SQRT2 = np.sqrt(2.0)

#: Contact features (name, kind, side σ): corners A± on the chamfer or bore of their own
#: side, mouth edges B± on the peg's sides.
_FEATURES = (("A+ch", "chamfer", 1), ("A+bore", "bore", 1), ("A-ch", "chamfer", -1),
             ("A-bore", "bore", -1), ("B+", "edge", 1), ("B-", "edge", -1))
_PAIRS = ((1, 5), (3, 4), (0, 5), (2, 4), (1, 4), (3, 5), (1, 3), (0, 3), (2, 1))
#: Two-point contacts on opposite walls in the bore (Fig. B-3), the ones that can wedge.
_WEDGE_PAIRS = {(1, 5), (3, 4), (1, 3)}
#: Contact modes in the order tried: free, one point, two points (label, feature indices).
MODES = (("free", ()),) + tuple((f[0], (i,)) for i, f in enumerate(_FEATURES)) + tuple(
    (_FEATURES[i][0] + "," + _FEATURES[j][0], (i, j)) for i, j in _PAIRS)
_MODE_INDEX = {feats: k for k, (_, feats) in enumerate(MODES)}
_NEWTON_STEPS = 10
#: Largest tilt change accepted between depth steps (rad): the contact changes at the
#: mouth turn the peg by up to ≈ 2° in one step; a mode solution further away is another
#: branch of the closure equations, not reachable quasi-statically.
_MAX_TURN_PER_STEP = 0.06


def signed_tilt(tilt, tilt_direction):
    """Signed tilt θ0 of this module from a tilt magnitude and its direction
    (``"towards"`` → ``+tilt``, ``"away"`` → ``−tilt``); vectorised over ``tilt``.

    >>> float(signed_tilt(0.02, "away"))
    -0.02
    """
    tilt = nonnegative_array(tilt, "tilt")
    if tilt_direction not in TILT_DIRECTIONS:
        raise ValueError(f"tilt_direction must be one of {TILT_DIRECTIONS}, got {tilt_direction!r}")
    if np.any(tilt >= np.radians(30)):
        raise ValueError(f"tilt must be below 30° (0.52 rad), got {tilt!r}")
    return tilt if tilt_direction == "towards" else -tilt


def default_target_depth(peg_diameter):
    """Depth counted as inserted: ``max(0.2 D, 3 mm)``, the Drake trials' target
    (``data/pham1979/insertion.toml``): past ``l = μD`` for every μ ≤ 0.2, so no later
    two-point contact can wedge (B-7).

    >>> round(float(default_target_depth(0.05)), 12), float(default_target_depth(0.012))
    (0.01, 0.003)
    """
    return np.maximum(0.2 * positive_array(peg_diameter, "peg_diameter"), 3e-3)


# --------------------------------------------------------------------------- #
# closed forms
# --------------------------------------------------------------------------- #


def misses_chamfer(peg_diameter, diametral_clearance, chamfer_width, lateral_error, tilt=0.0):
    """Does the peg land beyond the chamfer (on the flat top of the hole)? Vectorised.

    At rest the outer tip corner is at ``e0 + r cos θ0``; the chamfer ends at
    ``R + w``. A support of any stiffness cannot help: nothing has touched yet.

    >>> bool(misses_chamfer(0.012, 12e-6, 2.5e-3, 2.4e-3)), bool(misses_chamfer(0.012, 12e-6, 2.5e-3, 2.6e-3))
    (False, True)
    """
    D = positive_array(peg_diameter, "peg_diameter")
    c = positive_array(diametral_clearance, "diametral_clearance")
    w = positive_array(chamfer_width, "chamfer_width")
    e0 = np.abs(as_array(lateral_error, "lateral_error"))
    theta = as_array(tilt, "tilt")
    result = e0 + D / 2 * np.cos(theta) >= (D + c) / 2 + w
    return bool(result) if result.ndim == 0 else result


def chamfer_moment_arm(peg_diameter, centre_height, mu=0.0):
    """Moment about O of the chamfer reaction, per unit normal force, at θ = 0:
    ``(r(1 + μ) − L(1 − μ))/√2`` (θ-generalised force; > 0 turns the peg towards,
    < 0 away). Zero at ``L = r tan(45° + atan μ) = D ·`` :func:`forceasm.pegs.effective_length_ratio`
    — Pham's L/D = 0.5 for a frictionless 45° chamfer (§6.4, Fig. 6.10d). Vectorised.

    >>> round(float(chamfer_moment_arm(0.012, 0.006)), 15)
    0.0
    >>> bool(np.isclose(chamfer_moment_arm(0.012, 0.012 * effective_length_ratio(np.pi / 4, 0.1), 0.1), 0.0))
    True
    """
    D = positive_array(peg_diameter, "peg_diameter")
    L = nonnegative_array(centre_height, "centre_height")
    mu = nonnegative_array(mu, "mu")
    return (D / 2 * (1 + mu) - L * (1 - mu)) / SQRT2


def chamfer_turn(peg_diameter, diametral_clearance, lateral_stiffness, angular_stiffness, centre_height,
                 lateral_error, mu=0.0):
    """First-order change of tilt across the chamfer (rad; < 0 = away). Vectorised.

    The reaction's line crosses the axis at ``L* = D·`` :func:`forceasm.pegs.effective_length_ratio`
    above the tip, so it acts as a lateral force ``F`` there; the tip must move in by
    ``δ = e0 − c`` (from the error to the clearance), the centre O moves ``F/K_x`` and the
    peg turns by ``Δθ = F (L* − L)/K_θ``. Eliminating ``F``::

        Δθ = −δ (L − L*) / (K_θ/K_x + L (L − L*))

    (the push's moment ``f L θ`` and terms of order θ² are dropped). For a soft tilt
    (``K_θ ≪ K_x L²``) the peg pivots about O: ``Δθ → −δ/L``; at ``L = L*`` it does not
    turn (Pham's rule). :func:`profile` computes the full, exact crossing.

    >>> round(float(np.degrees(chamfer_turn(0.012, 12e-6, 7500.0, 5.0, 0.025, 1e-3, 0.1))), 3)
    -0.908
    """
    D = positive_array(peg_diameter, "peg_diameter")
    c = positive_array(diametral_clearance, "diametral_clearance") / 2
    kx = positive_array(lateral_stiffness, "lateral_stiffness")
    kt = positive_array(angular_stiffness, "angular_stiffness")
    L = nonnegative_array(centre_height, "centre_height")
    e0 = nonnegative_array(lateral_error, "lateral_error")
    neutral = D * effective_length_ratio(np.pi / 4, mu)
    travel = np.maximum(e0 - c, 0.0)
    return -travel * (L - neutral) / (kt / kx + L * (L - neutral))


def wedging_lambda(contact_spacing, peg_diameter, mu):
    """Whitney's ``λ = l/(μD)`` for two-point contact at axial spacing ``l``; the same
    number as App. B's ``λ = l/(2rμ)`` (Eqs. B-7, B-9) with ``D = 2r``
    (:func:`forceasm.pegs.wedging_ratio`). ``inf`` for μ = 0.

    >>> round(float(wedging_lambda(0.6e-3, 0.012, 0.1)), 12)
    0.5
    """
    peg_diameter = positive_array(peg_diameter, "peg_diameter")
    return wedging_ratio(contact_spacing, np.asarray(peg_diameter) / 2, mu)


def wedging_condition(contact_spacing, peg_diameter, mu):
    """Wedging is possible: two-point contact at ``l ≤ μD`` (``λ ≤ 1``, Eq. B-7;
    :func:`forceasm.pegs.wedging_possible` with ``r = D/2``). Vectorised.

    >>> wedging_condition([1.19e-3, 1.21e-3], 0.012, 0.1)
    array([ True, False])
    """
    peg_diameter = positive_array(peg_diameter, "peg_diameter")
    return wedging_possible(contact_spacing, np.asarray(peg_diameter) / 2, mu)


def wrench_in_sliding_region(f1, f2, m3, peg_diameter, contact_spacing, mu):
    """Is the wrench ``(f1, f2, m3)`` applied to the peg at its tip (push, lateral
    force, moment; :mod:`forceasm.pegs` tip frame) inside the sliding region of
    Fig. B-7 at two-point spacing ``l`` (Eqs. B-8, B-10, corrected)? Outside it the peg
    is held: **jamming**. Thin wrapper on :func:`forceasm.pegs.in_sliding_region` with
    ``λ = l/(μD)``.

    >>> bool(wrench_in_sliding_region(1.0, 0.0, 0.0, 0.012, 2.4e-3, 0.1))
    True
    """
    f2, m3 = as_array(f2, "f2"), as_array(m3, "m3")
    f1 = positive_array(f1, "f1")
    r = positive_array(peg_diameter, "peg_diameter") / 2
    lam = wedging_lambda(contact_spacing, 2 * r, mu)
    return in_sliding_region(np.asarray(f2) / f1, np.asarray(m3) / (f1 * r), lam, mu)


# --------------------------------------------------------------------------- #
# the contact model (vectorised over cases)
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class _Cases:
    """Every parameter as a flat array over the cases (SI)."""

    r: np.ndarray
    R: np.ndarray
    w: np.ndarray
    kx: np.ndarray
    kt: np.ndarray
    L: np.ndarray
    e0: np.ndarray
    theta0: np.ndarray
    mu: np.ndarray
    target: np.ndarray
    force_limit: np.ndarray

    @cached_property
    def centre_rest(self):
        return self.e0 - self.L * np.sin(self.theta0)

    # The methods below take ``trig = (cos θ, sin θ)`` when the caller has it (the solvers'
    # residuals evaluate them many times at one θ); the values are the same either way.

    def spring(self, y, theta, trig=None):
        """Lateral spring force at O and the support's generalised force on θ."""
        cos, sin = (np.cos(theta), np.sin(theta)) if trig is None else trig
        force = -self.kx * (y - self.L * sin - self.centre_rest)
        return force, -self.kt * (theta - self.theta0) - self.L * cos * force

    def gap_coefficients(self, k, theta, z, trig=None):
        """Gap of feature ``k`` as ``a y + b`` (exact in θ)."""
        _, kind, s = _FEATURES[k]
        r, R = self.r, self.R
        cos, sin = (np.cos(theta), np.sin(theta)) if trig is None else trig
        if kind == "chamfer":  # corner (s r, 0) on the chamfer s·y = R − z
            return -s / SQRT2 + 0 * theta, (R - z + s * r * sin - r * cos) / SQRT2
        if kind == "bore":
            return -s + 0 * theta, R - r * cos
        return -s * cos, R * cos + s * z * sin - r  # mouth edge (sR, 0) off the side s·r

    def gap(self, k, y, theta, z):
        a, b = self.gap_coefficients(k, theta, z)
        return a * y + b

    def on_feature(self, k, y, theta, z):
        """Does the contact point of feature ``k`` lie on that feature?"""
        _, kind, s = _FEATURES[k]
        corner_z = z - s * self.r * np.sin(theta)
        if kind == "chamfer":
            return (corner_z <= 0) & (corner_z >= -self.w)
        if kind == "bore":
            return corner_z >= 0
        return self.edge_height(s, y, theta, z) >= 0

    def edge_height(self, s, y, theta, z, trig=None):
        cos, sin = (np.cos(theta), np.sin(theta)) if trig is None else trig
        return -(s * self.R - y) * sin + z * cos

    def wall_gap(self, s, y, theta, z):
        """Gap of corner ``A_s`` to its side's wall (chamfer or bore, free above the top)."""
        corner_y = y + s * self.r * np.cos(theta)
        corner_z = z - s * self.r * np.sin(theta)
        bore = self.R - s * corner_y
        chamfer = (self.R - corner_z - s * corner_y) / SQRT2
        return np.where(corner_z >= 0, bore, np.where(corner_z >= -self.w, chamfer, -self.w - corner_z))

    def force_direction(self, k, theta, trig=None):
        """Force on the peg per unit normal force ``(c_y, c_z)``, friction opposing the slide in."""
        _, kind, s = _FEATURES[k]
        mu = self.mu
        if kind == "chamfer":
            return -s * (1 - mu) / SQRT2 + 0 * theta, -(1 + mu) / SQRT2 + 0 * theta
        if kind == "bore":
            return -s + 0 * theta, -mu + 0 * theta
        cos, sin = (np.cos(theta), np.sin(theta)) if trig is None else trig
        return -s * cos - mu * sin, s * sin - mu * cos

    def tilt_arm(self, k, y, theta, z, trig=None, direction=None):
        """Generalised force on θ per unit normal force, the push through O included
        (``direction``: :meth:`force_direction` at θ, when the caller has it)."""
        _, kind, s = _FEATURES[k]
        trig = (np.cos(theta), np.sin(theta)) if trig is None else trig
        cy, cz = self.force_direction(k, theta, trig) if direction is None else direction
        cos, sin = trig
        h = self.edge_height(s, y, theta, z, trig) if kind == "edge" else 0.0
        body_s = s * self.r
        return cy * (-body_s * sin - h * cos) + cz * (-body_s * cos + h * sin) - cz * self.L * sin


def _newton(residual, theta, steps=_NEWTON_STEPS, step=1e-8):
    """Vectorised scalar Newton (central-difference slope, refreshed every third
    step: a chord method between); nan where it does not converge."""
    with np.errstate(divide="ignore", invalid="ignore"):
        for iteration in range(steps):
            value = residual(theta)
            if iteration % 3 == 0:
                slope = (residual(theta + step) - value) / step
            delta = np.minimum(np.maximum(value / slope, -0.05), 0.05)  # np.clip, without its overhead
            theta = theta - delta
            if not (np.abs(delta) > 1e-12).any():
                break
    value = residual(theta)
    ok = np.isfinite(theta) & (np.abs(theta) < 0.6) & (np.abs(value) <= 1e-7 * (1 + 1e-4 * np.abs(slope)))
    return np.where(ok, theta, np.nan)


def _solve_single(cases, k, z, guess):
    """One-point contact on feature ``k``: (y, θ, N)."""
    def state(theta):
        trig = (np.cos(theta), np.sin(theta))
        a, b = cases.gap_coefficients(k, theta, z, trig)
        y = -b / a
        force, moment = cases.spring(y, theta, trig)
        direction = cases.force_direction(k, theta, trig)
        normal = -force / direction[0]
        return y, normal, moment + normal * cases.tilt_arm(k, y, theta, z, trig, direction)

    theta = _newton(lambda t: state(t)[2], guess)
    y, normal, _ = state(theta)
    return y, theta, (normal,)


def _solve_pair(cases, i, j, z, guess):
    """Two-point contact on features ``i`` and ``j``: geometry gives (y, θ), the two
    balances the normal forces."""
    def geometry(theta):
        trig = (np.cos(theta), np.sin(theta))
        ai, bi = cases.gap_coefficients(i, theta, z, trig)
        aj, bj = cases.gap_coefficients(j, theta, z, trig)
        return -bi / ai, aj * (-bi / ai) + bj

    # Start from the small-angle root of the closure equation, then polish.
    g0 = geometry(guess)[1]
    slope = (geometry(guess + 1e-6)[1] - geometry(guess - 1e-6)[1]) / 2e-6
    with np.errstate(divide="ignore", invalid="ignore"):
        start = np.where(np.abs(slope) > 0, guess - g0 / slope, guess)
    theta = _newton(lambda t: geometry(t)[1], np.clip(np.nan_to_num(start), -0.5, 0.5))
    y = geometry(theta)[0]
    force, moment = cases.spring(y, theta)
    (cyi, _), (cyj, _) = cases.force_direction(i, theta), cases.force_direction(j, theta)
    qi, qj = cases.tilt_arm(i, y, theta, z), cases.tilt_arm(j, y, theta, z)
    det = cyi * qj - cyj * qi
    with np.errstate(divide="ignore", invalid="ignore"):
        ni = (-force * qj + cyj * moment) / det
        nj = (-cyi * moment + force * qi) / det
    return y, theta, (ni, nj)


def _accept(cases, z, y, theta, features, normals):
    """Is the mode's solution admissible: gaps closed on their features, open gaps
    non-negative, normal forces ≥ 0? Returns (ok, push)."""
    tol = 1e-9 * cases.R
    ok = np.isfinite(theta) & np.isfinite(y)
    for k in features:
        ok &= (np.abs(cases.gap(k, y, theta, z)) <= 10 * tol) & cases.on_feature(k, y, theta, z)
    for k in (4, 5):  # the mouth edges, where they are beside the peg
        if k not in features:
            beside = cases.edge_height(_FEATURES[k][2], y, theta, z) >= 0
            ok &= ~beside | (cases.gap(k, y, theta, z) >= -tol)
    for s in (1, -1):  # each corner against its own side's wall
        if not any(_FEATURES[k][2] == s and _FEATURES[k][1] != "edge" for k in features):
            ok &= cases.wall_gap(s, y, theta, z) >= -tol
    push = np.zeros_like(z)
    for k, normal in zip(features, normals):
        ok &= normal >= -1e-9 * (1 + np.abs(normal))
        push = push - normal * cases.force_direction(k, theta)[1]
    return ok, push


def _neighbours(m):
    """Modes reachable from mode ``m`` in one small step: lose contacts, gain one, or
    move a corner from the chamfer to the bore (or back)."""
    near = set(MODES[m][1])
    near |= {k ^ 1 for k in near if k < 4}  # A±ch <-> A±bore
    return [n for n in range(1, len(MODES)) if len(set(MODES[n][1]) - near) <= 1]


#: Stages of the mode search, as masks [mode, previous mode]: the previous mode itself,
#: then its neighbours, then every mode.
_SAME = np.eye(len(MODES), dtype=bool)
_NEAR = np.array([[m in _neighbours(p) for p in range(len(MODES))] for m in range(len(MODES))])
_ALL = np.ones_like(_NEAR)


def _step(cases, z, prev_theta, prev_mode):
    """Equilibrium at depth ``z`` for every case: (y, θ, mode, normals[2], push).

    Free first; then the previous mode while it stays admissible (a contact is lost
    when its normal force would turn negative, gained when a gap would close); then
    the modes next to the previous one (fewest contacts first, as listed in MODES);
    then every mode. A case with no admissible mode is stuck (mode −1)."""
    n = z.shape[0]
    y_out, t_out = cases.e0.copy(), cases.theta0.copy()
    mode_out, normals_out, push_out = np.full(n, -1), np.full((n, 2), np.nan), np.zeros(n)
    ok, _ = _accept(cases, z, y_out, t_out, (), ())
    mode_out[ok] = 0
    pending = ~ok
    for stage in (_SAME, _NEAR, _ALL):
        for m in range(1, len(MODES)):
            rows = pending & stage[m][prev_mode]
            if not rows.any():
                continue
            feats, sub, index = MODES[m][1], _subset(cases, rows), np.flatnonzero(rows)
            guesses = (prev_theta[rows], sub.theta0) if len(feats) == 1 else (prev_theta[rows],)
            left = np.ones(index.size, dtype=bool)
            for guess in guesses:
                if len(feats) == 1:
                    y, theta, normals = _solve_single(sub, feats[0], z[rows], guess)
                else:
                    y, theta, normals = _solve_pair(sub, *feats, z[rows], guess)
                good, push = _accept(sub, z[rows], y, theta, feats, normals)
                good &= np.abs(theta - prev_theta[rows]) <= _MAX_TURN_PER_STEP  # no leap to a far branch
                take = good & left
                at = index[take]
                y_out[at], t_out[at], mode_out[at], push_out[at] = y[take], theta[take], m, push[take]
                for col, normal in enumerate(normals):
                    normals_out[at, col] = normal[take]
                left &= ~take
                if not left.any():
                    break
            pending[index[~left]] = False
    y_out[mode_out < 0], t_out[mode_out < 0], push_out[mode_out < 0] = np.nan, np.nan, np.nan
    return y_out, t_out, mode_out, normals_out, push_out


def _depth_schedule(cases, n_chamfer, n_bore):
    """Tip depths (n_steps, n_cases): from just above the chamfer, uniform across the
    chamfer and the first r·0.06 of the bore, then geometric to the target."""
    top = -cases.w - cases.r * np.abs(np.sin(cases.theta0)) - 1e-5
    near = 0.06 * cases.r + 1e-4
    first = np.linspace(0.0, 1.0, n_chamfer)[:, None] * (near - top) + top
    ratio = np.geomspace(1e-3, 1.0, n_bore)[:, None]
    second = near + ratio * (np.maximum(cases.target, near * 1.001) - near)
    return np.vstack([first, second[1:] if n_bore > 1 else second])


def _cases(peg_diameter, diametral_clearance, chamfer_width, lateral_stiffness, angular_stiffness,
           centre_height, lateral_error, tilt, tilt_direction, mu, target_depth, force_limit) -> tuple[_Cases, tuple]:
    D = positive_array(peg_diameter, "peg_diameter")
    c = positive_array(diametral_clearance, "diametral_clearance")
    w = positive_array(chamfer_width, "chamfer_width")
    kx = positive_array(lateral_stiffness, "lateral_stiffness")
    kt = positive_array(angular_stiffness, "angular_stiffness")
    L = nonnegative_array(centre_height, "centre_height")
    e0 = nonnegative_array(lateral_error, "lateral_error")
    theta0 = signed_tilt(tilt, tilt_direction)
    mu = nonnegative_array(mu, "mu")
    if np.any(mu >= 1):
        raise ValueError(f"mu must be below 1 (tan 45°): the peg would stick on the 45° chamfer, got {mu!r}")
    target = default_target_depth(D) if target_depth is None else positive_array(target_depth, "target_depth")
    limit = positive_array(force_limit, "force_limit", allow_inf=True)
    arrays = np.broadcast_arrays(D, c, w, kx, kt, L, e0, theta0, mu, target, limit)
    shape = arrays[0].shape
    D, c, w, kx, kt, L, e0, theta0, mu, target, limit = (np.ravel(a).astype(float) for a in arrays)
    return _Cases(r=D / 2, R=(D + c) / 2, w=w, kx=kx, kt=kt, L=L, e0=e0, theta0=theta0, mu=mu,
                  target=target, force_limit=limit), shape


def _run(cases: _Cases, n_chamfer=120, n_bore=120, wedge_rule="sliding"):
    """Follow every case down its depth schedule until it is inserted or stops.

    ``wedge_rule="whitney"``: a case stops, wedged, at the first two-point contact with
    λ ≤ 1; ``"sliding"``: it follows the sliding solution while one exists and counts
    as wedged only if it stops (no mode, or the push over the limit) in two-point
    contact at λ ≤ 1 — held as that contact begins counts too.

    Returns the depth schedule and, per step and case, y, θ, mode (−1 stuck), normal
    forces, push and the wedge ratio λ = l/(μD) (in wedge-capable two-point contact),
    plus the outcome index (into OUTCOMES) of every case."""
    depths = _depth_schedule(cases, n_chamfer, n_bore)
    n_steps, n = depths.shape
    ys, thetas = np.full((n_steps, n), np.nan), np.full((n_steps, n), np.nan)
    modes = np.full((n_steps, n), -2)  # −2: not reached
    normals, pushes = np.full((n_steps, n, 2), np.nan), np.full((n_steps, n), np.nan)
    lams = np.full((n_steps, n), np.nan)
    outcome = np.zeros(n, dtype=int)
    missed = np.atleast_1d(misses_chamfer(2 * cases.r, 2 * (cases.R - cases.r), cases.w, cases.e0, cases.theta0))
    outcome[missed] = OUTCOMES.index("missed")
    prev_theta, prev_mode = cases.theta0.copy(), np.zeros(n, dtype=int)
    active = ~missed
    for step in range(n_steps):
        if not active.any():
            break
        index = np.flatnonzero(active)
        sub, z = _subset(cases, active), depths[step, active]
        y, theta, mode, normal, push = _step(sub, z, prev_theta[active], prev_mode[active])
        ys[step, index], thetas[step, index], modes[step, index] = y, theta, mode
        normals[step, index], pushes[step, index] = normal, push
        lam = _wedge_lambda(sub, mode, z, theta)
        lams[step, index] = lam
        stuck = (mode < 0) | (push > sub.force_limit)  # no mode slides, or the drive gives up
        held = mode < 0
        if held.any():  # held where two-point contact would begin: λ of that contact
            lam[held] = _held_wedge_lambda(_subset(sub, held), z[held], prev_theta[index[held]])
            lams[step, index[held]] = lam[held]
        if wedge_rule == "whitney":
            wedged = lam <= 1  # Eq. B-7: the wedge can form, whatever the push
        else:  # stopped in (or entering) two-point contact at λ ≤ 1
            wedged = stuck & (lam <= 1)
        outcome[index[stuck]] = OUTCOMES.index("jammed")
        outcome[index[wedged]] = OUTCOMES.index("wedged")
        moving = ~stuck
        prev_theta[index[moving]], prev_mode[index[moving]] = theta[moving], mode[moving]
        active[index[stuck | wedged]] = False
    return depths, ys, thetas, modes, normals, pushes, lams, outcome


def _held_wedge_lambda(cases, z, prev_theta):
    """λ of the wedge-capable two-point contact a stuck peg is in (geometry closed, the
    normal forces of no sliding solution), nan if none: the jamming condition met as
    two-point contact begins."""
    lam = np.full(z.shape, np.nan)
    for pair in _WEDGE_PAIRS:
        y, theta, normals = _solve_pair(cases, *pair, z, prev_theta)
        ok = np.isfinite(theta) & (np.abs(theta - prev_theta) <= _MAX_TURN_PER_STEP)
        for k in pair:
            ok &= cases.on_feature(k, y, theta, z)
        if ok.any():
            mode = np.where(ok, _MODE_INDEX[pair], -1)
            lam = np.where(ok & np.isnan(lam), _wedge_lambda(cases, mode, z, theta), lam)
    return lam


def _wedge_lambda(cases, mode, z, theta):
    """λ = l/(μD) for cases in two-point contact on opposite walls in the bore, with
    ``l`` the axial spacing of the two contacts; nan otherwise."""
    lam = np.full(mode.shape, np.nan)
    for pair in _WEDGE_PAIRS:
        rows = mode == _MODE_INDEX[pair]
        if not rows.any():
            continue
        r, t = cases.r[rows], theta[rows]
        if pair == (1, 3):  # both corners, on opposite walls
            spacing = 2 * r * np.abs(np.sin(t))
        else:  # a corner on its wall and the opposite mouth edge (at z = 0)
            spacing = np.abs(z[rows] - _FEATURES[pair[0]][2] * r * np.sin(t))
        with np.errstate(divide="ignore"):
            lam[rows] = spacing / (cases.mu[rows] * 2 * r)
    return lam


def _subset(cases: _Cases, mask) -> _Cases:
    return _Cases(**{name: getattr(cases, name)[mask] for name in cases.__dataclass_fields__})


# --------------------------------------------------------------------------- #
# public API
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class Profile:
    """Quasi-static state of one insertion against the tip depth (SI, rad).

    ``depth`` tip-centre depth below the mouth plane (negative on the chamfer);
    ``lateral`` tip-centre offset ``y`` from the hole axis (positive on the side of the
    lateral error); ``tilt`` θ (positive = towards, module convention); ``contact`` the
    active contacts (``"free"``, ``"A+ch"`` corner on the chamfer, ``"A+bore"`` corner on
    the wall, ``"B-"`` mouth edge on the peg's side, two-point ``"A+bore,B-"`` …;
    ``"stuck"`` where no mode slides); ``normal_forces`` ``(n, 2)``; ``push`` the drive's
    axial force (N); ``lam`` Whitney's ``l/(μD)`` in wedge-capable two-point contact
    (``nan`` elsewhere). Rows end where the peg stops. ``outcome`` as
    :func:`predict_outcome`.
    """

    depth: np.ndarray
    lateral: np.ndarray
    tilt: np.ndarray
    contact: np.ndarray
    normal_forces: np.ndarray
    push: np.ndarray
    lam: np.ndarray
    outcome: str


_PARAMETER_DOC = """
    Parameters (SI; every one broadcasts against the others):
    ``peg_diameter`` D (m); ``diametral_clearance`` 2(R − r) (m); ``chamfer_width``
    w of the 45° chamfer (m); ``lateral_stiffness`` K_x (N/m) and
    ``angular_stiffness`` K_θ (N·m/rad) about the compliance centre; ``centre_height``
    L of the centre above the tip (m); ``lateral_error`` e0 ≥ 0 of the tip at rest (m);
    ``tilt`` |θ0| (rad) and ``tilt_direction`` "towards"/"away" (module docstring);
    ``mu`` Coulomb friction (< 1); ``target_depth`` (m, default
    :func:`default_target_depth`); ``force_limit`` (N) on the push, beyond which the peg
    counts as jammed (default 100 N, the Drake trials' stuck threshold; ``np.inf`` for
    none); ``n_steps`` depth steps (half across the chamfer and the mouth, half
    geometric to the target); ``wedge_rule``: ``"sliding"`` (default) lets the peg
    follow the sliding solution while one exists and counts it wedged if it stops
    (no sliding mode, or the push over ``force_limit``) in two-point contact at λ ≤ 1
    — the Drake trials' classification (stuck, opposite walls, ``l < μD``);
    ``"whitney"`` counts it wedged at its first two-point contact with λ ≤ 1, where a
    wedge *can* form (B-7), the conservative reading. The two bracket what a dynamic
    simulation may do (Ch. III: for λ < 1 the sliding condition is necessary, not
    sufficient)."""


def profile(*, peg_diameter, diametral_clearance, chamfer_width, lateral_stiffness, angular_stiffness,
            centre_height, lateral_error, tilt, tilt_direction, mu, target_depth=None,
            force_limit=100.0, n_steps=240, wedge_rule="sliding") -> Profile:
    """θ, y and the contact state against depth for one insertion (to plot beside a
    Drake trace).

    >>> common = dict(peg_diameter=0.012, diametral_clearance=12e-6, chamfer_width=2.5e-3, lateral_stiffness=7500.0, angular_stiffness=5.0, mu=0.1, lateral_error=1e-3, tilt=np.radians(1.5))
    >>> p = profile(centre_height=0.025, tilt_direction='towards', **common)
    >>> p.outcome, len(p.depth)
    ('inserted', 240)
    """
    cases, shape = _cases(peg_diameter, diametral_clearance, chamfer_width, lateral_stiffness,
                          angular_stiffness, centre_height, lateral_error, tilt, tilt_direction, mu,
                          target_depth, force_limit)
    if shape != ():
        raise ValueError("profile takes scalar parameters (one insertion); use predict_outcome for grids")
    depths, ys, thetas, modes, normals, pushes, lams, outcome = _run(cases, *_split_steps(n_steps),
                                                                     _wedge_rule(wedge_rule))
    m = modes[:, 0]
    keep = m >= -1  # the depths reached (the last row is the stuck one, if any)
    contact = np.array([MODES[k][0] if k >= 0 else "stuck" for k in m[keep]], dtype=str)
    return Profile(depths[keep, 0], ys[keep, 0], thetas[keep, 0], contact, normals[keep, 0], pushes[keep, 0],
                   lams[keep, 0], OUTCOMES[outcome[0]])


WEDGE_RULES = ("whitney", "sliding")


def _wedge_rule(rule):
    if rule not in WEDGE_RULES:
        raise ValueError(f"wedge_rule must be one of {WEDGE_RULES}, got {rule!r}")
    return rule


def _split_steps(n_steps):
    n_steps = count(n_steps, "n_steps", minimum=20, maximum=MAX_DEPTH_STEPS)
    return n_steps // 2, n_steps - n_steps // 2 + 1


def predict_outcome(*, peg_diameter, diametral_clearance, chamfer_width, lateral_stiffness,
                    angular_stiffness, centre_height, lateral_error, tilt, tilt_direction, mu,
                    target_depth=None, force_limit=100.0, n_steps=240, wedge_rule="sliding"):
    """Predicted outcome, "inserted" / "wedged" / "jammed" / "missed" (module
    docstring, phases 1–4); a string for scalar input, an array of strings shaped like
    the broadcast parameters otherwise (vectorised: one pass over the depths for every
    case).

    >>> common = dict(peg_diameter=0.012, diametral_clearance=12e-6, chamfer_width=2.5e-3, lateral_stiffness=7500.0, angular_stiffness=5.0, mu=0.1, lateral_error=1e-3, tilt=np.radians(1.5))
    >>> str(predict_outcome(centre_height=0.025, tilt_direction='towards', **common))
    'inserted'
    >>> str(predict_outcome(centre_height=0.025, tilt_direction='away', **common))   # tilted the wrong way: wedges
    'wedged'
    """
    cases, shape = _cases(peg_diameter, diametral_clearance, chamfer_width, lateral_stiffness,
                          angular_stiffness, centre_height, lateral_error, tilt, tilt_direction, mu,
                          target_depth, force_limit)
    outcome = _run(cases, *_split_steps(n_steps), _wedge_rule(wedge_rule))[-1]
    labels = np.array(OUTCOMES)[outcome].reshape(shape)
    return str(labels) if shape == () else labels


profile.__doc__ += _PARAMETER_DOC
predict_outcome.__doc__ += _PARAMETER_DOC


#: The three design maps of issue 15: (x axis, y axis) parameter names.
MAPS = {"tilt_centre_height": ("centre_height", "tilt"),
        "tilt_angular_stiffness": ("angular_stiffness", "tilt"),
        "mu_tilt": ("tilt", "mu")}


@dataclass(frozen=True)
class SuccessMap:
    """Predicted outcomes over a design map: ``outcome[i, j]`` at ``(x[i], y[j])``.

    ``inserted`` is ``outcome == "inserted"`` (contour it at 0.5 to draw the
    boundary); ``lower[i]`` / ``upper[i]``: the y half-way between the grid values at
    the lower and upper edges of the first inserted run of column i (``nan`` where the
    run reaches the end of the grid, or the column has none) — the success window is
    a band, not a half-plane, because the chamfer turns the peg by a finite angle."""

    kind: str
    x_name: str
    y_name: str
    x: np.ndarray
    y: np.ndarray
    outcome: np.ndarray
    inserted: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


def success_boundary(kind, x, y, **params) -> SuccessMap:
    """Predicted-outcome grid and success window for one design map of issue 15.

    ``kind``: ``"tilt_centre_height"`` (x = ``centre_height`` L in m, y = ``tilt`` in
    rad), ``"tilt_angular_stiffness"`` (x = ``angular_stiffness`` K_θ in N·m/rad,
    y = ``tilt``) or ``"mu_tilt"`` (x = ``tilt``, y = ``mu``); ``params`` are the other
    arguments of :func:`predict_outcome` (SI). The window is read along y for each x.

    >>> m = success_boundary("tilt_centre_height", [0.006, 0.025], np.radians([0.5, 1.0, 1.5, 2.0]),
    ...     peg_diameter=0.012, diametral_clearance=12e-6, chamfer_width=2.5e-3, lateral_stiffness=7500.0,
    ...     angular_stiffness=5.0, lateral_error=1e-3, tilt_direction="towards", mu=0.1, wedge_rule="whitney")
    >>> m.outcome.tolist()
    [['inserted', 'wedged', 'wedged', 'wedged'], ['wedged', 'inserted', 'inserted', 'wedged']]
    >>> np.degrees(m.lower).round(2).tolist(), np.degrees(m.upper).round(2).tolist()
    ([nan, 0.75], [0.75, 1.75])
    """
    if kind not in MAPS:
        raise ValueError(f"kind must be one of {tuple(MAPS)}, got {kind!r}")
    x_name, y_name = MAPS[kind]
    for name in (x_name, y_name):
        if name in params:
            raise ValueError(f"{name} is an axis of the {kind!r} map; pass it as x or y, not as a keyword")
    x = as_array(x, "x").ravel()
    y = as_array(y, "y").ravel()
    if x.size == 0 or y.size == 0:
        raise ValueError("x and y must not be empty")
    if np.any(np.diff(y) <= 0):
        raise ValueError("y must increase strictly")
    grid = np.broadcast_to(predict_outcome(**{x_name: x[:, None], y_name: y[None, :]}, **params),
                           (x.size, y.size))
    inserted = grid == "inserted"
    lower, upper = np.full(x.size, np.nan), np.full(x.size, np.nan)
    for i, column in enumerate(inserted):
        if not column.any():
            continue
        first = int(np.argmax(column))
        last = first + (int(np.argmin(column[first:])) if not column[first:].all() else column.size - first) - 1
        if first > 0:
            lower[i] = 0.5 * (y[first - 1] + y[first])
        if last < column.size - 1:
            upper[i] = 0.5 * (y[last] + y[last + 1])
    return SuccessMap(kind, x_name, y_name, x, y, np.array(grid), inserted, lower, upper)


__all__ += ["MAPS"]
