"""Pham's passive compliant wrist (Pham 1979, Ch. 6): geometry, compatibility, stiffness, compliance.

The device is a miniature of the work table (§6.1): a base and a platform joined
by six spring-loaded rams with spheric pairs at both ends. In the simplified
geometry of Fig. 6.5 adjacent rams meet in pairs at three base points A, B, C and
three platform points D, E, F. Axes ``(i, j, k) = (x, y, z)`` have their origin at
the platform centroid O, the platform in ``z = 0`` and the base at ``z = −h``:

=====  ========================  =====  =====================
base   coordinates               top    coordinates
=====  ========================  =====  =====================
A      ``(−b, −b√3/3, −h)``      D      ``(0, −b√3/3, 0)``
B      ``(b, −b√3/3, −h)``       E      ``(b/2, b√3/6, 0)``
C      ``(0, 2b√3/3, −h)``       F      ``(−b/2, b√3/6, 0)``
=====  ========================  =====  =====================

The rams, in the row order of Eq. 6.1, are 1 = AD, 2 = BD, 3 = BE, 4 = CE, 5 = CF,
6 = AF (the order that reproduces every row of the printed matrix); each has the
free length ``ℓ0 = √(b² + h²)``.

Small platform displacements ``Δd = (x, y, z, θx, θy, θz)`` about O change the ram
lengths by ``Δℓ = [a] Δd`` (Eq. 6.1, the *compatibility matrix*); with equal axial
ram stiffness ``[s] = k I`` (Eq. 6.2) the stiffness about O is ``[S] = [a]ᵀ[s][a]``
(Eq. 6.3) and the compliance ``[C] = [S]⁻¹``. Both are diagonal:
``[S] = (k/ℓ0²) diag(3b², 3b², 6h², b²h², b²h², 2b⁴)`` — the centroid is a centre of
compliance for every ``b, h``. Orderings follow :mod:`forceasm.conventions`:
displacement ``[x, y, z, θx, θy, θz]`` (linear first) and wrench
``[Fx, Fy, Fz, Mx, My, Mz]`` about O. Lengths in mm, angles in rad, ``k`` in N/mm,
so ``[S]`` has blocks N/mm, N (mixed) and N·mm/rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from forceasm.conventions import rotvec_to_matrix
from forceasm.validation import as_array, count, finite, nonnegative, positive

SQRT3 = math.sqrt(3.0)

#: (base point, platform point) of rams 1–6, the row order of Eq. 6.1.
RAM_ENDS = (("A", "D"), ("B", "D"), ("B", "E"), ("C", "E"), ("C", "F"), ("A", "F"))


def wrist_points(b: float, h: float) -> dict[str, np.ndarray]:
    """Joint centres A–F of Fig. 6.5 (mm) for base half-side ``b`` and height ``h``.

    The base triangle ABC has side ``2b``, the platform triangle DEF side ``b``;
    both are centred on the z axis.

    >>> wrist_points(3.0, 1.0)["C"].round(6)
    array([ 0.      ,  3.464102, -1.      ])
    """
    b = positive(b, "b")
    h = positive(h, "h")
    r = b * SQRT3 / 3
    return {
        "A": np.array([-b, -r, -h]), "B": np.array([b, -r, -h]), "C": np.array([0.0, 2 * r, -h]),
        "D": np.array([0.0, -r, 0.0]), "E": np.array([b / 2, r / 2, 0.0]), "F": np.array([-b / 2, r / 2, 0.0]),
    }


def ram_endpoints(b: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """``(base_ends, platform_ends)``, each (6, 3) in mm, of rams 1–6 (Eq. 6.1 row order).

    >>> base, top = ram_endpoints(30.0, 20.0)   # the reference design, data/pham1979/wrist.toml
    >>> base[0].round(3), top[0].round(3)   # ram 1 = AD
    (array([-30.   , -17.321, -20.   ]), array([  0.   , -17.321,   0.   ]))
    """
    points = wrist_points(b, h)
    base = np.array([points[lo] for lo, _ in RAM_ENDS])
    top = np.array([points[hi] for _, hi in RAM_ENDS])
    return base, top


def free_length(b: float, h: float) -> float:
    """Ram length ``ℓ0 = √(b² + h²)`` (mm), the same for all six rams.

    >>> round(free_length(30.0, 20.0), 6)   # √(30² + 20²)
    36.055513
    """
    return math.hypot(positive(b, "b"), positive(h, "h"))


def compatibility_matrix(b: float, h: float) -> np.ndarray:
    """Compatibility matrix ``[a]`` (6×6) of Eq. 6.1, built from the ram geometry.

    Row ``r`` is ``[ℓ̂_rᵀ, (p_r × ℓ̂_r)ᵀ]`` with ``ℓ̂_r`` the unit vector from the base end
    to the platform end ``p_r`` of ram ``r``: a displacement ``(x, y, z, θx, θy, θz)``
    about O moves ``p_r`` by ``t + θ × p_r`` and lengthens the ram by its component
    along ``ℓ̂_r``. Columns 1–3 are dimensionless, 4–6 in mm/rad.

    >>> a = compatibility_matrix(30.0, 20.0)
    >>> np.allclose(a, compatibility_matrix_eq61(30.0, 20.0), atol=1e-12)
    True
    """
    base, top = ram_endpoints(b, h)
    axis = (top - base) / free_length(b, h)
    return np.hstack([axis, np.cross(top, axis)])


def compatibility_matrix_eq61(b: float, h: float) -> np.ndarray:
    """``[a]`` exactly as printed in Eq. 6.1 (closed form in ``b``, ``h``; rows = rams 1–6).

    Row 1 is the worked derivation of §6.2:
    ``Δℓ1 = (b x + h z − bh(√3/3) θx + b²(√3/3) θz)/ℓ0``.

    >>> (compatibility_matrix_eq61(30.0, 20.0)[0] * free_length(30.0, 20.0)).round(3)   # row 1: (b, 0, h, −bh√3/3, 0, b²√3/3)
    array([  30.   ,    0.   ,   20.   , -346.41 ,    0.   ,  519.615])
    """
    b = positive(b, "b")
    h = positive(h, "h")
    s3 = SQRT3
    rows = [
        [b, 0.0, h, -b * h * s3 / 3, 0.0, b * b * s3 / 3],
        [-b, 0.0, h, -b * h * s3 / 3, 0.0, -b * b * s3 / 3],
        [-b / 2, b * s3 / 2, h, b * h * s3 / 6, -b * h / 2, b * b * s3 / 3],
        [b / 2, -b * s3 / 2, h, b * h * s3 / 6, -b * h / 2, -b * b * s3 / 3],
        [-b / 2, -b * s3 / 2, h, b * h * s3 / 6, b * h / 2, b * b * s3 / 3],
        [b / 2, b * s3 / 2, h, b * h * s3 / 6, b * h / 2, -b * b * s3 / 3],
    ]
    return np.array(rows) / free_length(b, h)


def stiffness_matrix(b: float, h: float, k: float) -> np.ndarray:
    """Stiffness ``[S] = [a]ᵀ [s] [a]`` about the platform centroid (Eqs. 6.2–6.3), ``[s] = k I``.

    Maps a small displacement ``(x, y, z [mm], θx, θy, θz [rad])`` to the restoring
    wrench ``(Fx, Fy, Fz [N], Mx, My, Mz [N·mm])``; ``k`` is the axial stiffness of one
    ram in N/mm. Computed from the geometry, so it is diagonal only because the
    device is: compare :func:`stiffness_matrix_eq63`.

    >>> np.diag(stiffness_matrix(30.0, 20.0, 2.0)).round(6)
    array([   4.153846,    4.153846,    3.692308,  553.846154,  553.846154,
           2492.307692])
    """
    k = positive(k, "k")
    a = compatibility_matrix(b, h)
    return k * a.T @ a


def stiffness_matrix_eq63(b: float, h: float, k: float) -> np.ndarray:
    """The closed form of Eq. 6.3: ``(k/ℓ0²) diag(3b², 3b², 6h², b²h², b²h², 2b⁴)``.

    >>> np.diag(stiffness_matrix_eq63(30.0, 20.0, 2.0)).round(6)
    array([   4.153846,    4.153846,    3.692308,  553.846154,  553.846154,
           2492.307692])
    """
    b, h, k = positive(b, "b"), positive(h, "h"), positive(k, "k")
    return k / (b * b + h * h) * np.diag([3 * b**2, 3 * b**2, 6 * h**2, b**2 * h**2, b**2 * h**2, 2 * b**4])


def compliance_matrix(b: float, h: float, k: float) -> np.ndarray:
    """Compliance (flexibility) ``[C] = [S]⁻¹`` about the centroid (§6.3), from the geometry.

    ``(x, y, z, θx, θy, θz)ᵀ = [C] (Fx, Fy, Fz, Mx, My, Mz)ᵀ`` for a wrench resolved at O
    in ``(i, j, k)`` (§6.4).

    >>> np.diag(compliance_matrix(30.0, 20.0, 2.0)).round(6)
    array([0.240741, 0.240741, 0.270833, 0.001806, 0.001806, 0.000401])
    """
    return np.linalg.inv(stiffness_matrix(b, h, k))


def compliance_matrix_closed_form(b: float, h: float, k: float) -> np.ndarray:
    """The printed ``[C] = (ℓ0²/k) diag(1/3b², 1/3b², 1/6h², 1/b²h², 1/b²h², 1/2b⁴)`` (§6.3).

    >>> bool(np.allclose(compliance_matrix_closed_form(30.0, 20.0, 2.0), compliance_matrix(30.0, 20.0, 2.0)))
    True
    """
    b, h, k = positive(b, "b"), positive(h, "h"), positive(k, "k")
    return (b * b + h * h) / k * np.diag(
        [1 / (3 * b**2), 1 / (3 * b**2), 1 / (6 * h**2), 1 / (b**2 * h**2), 1 / (b**2 * h**2), 1 / (2 * b**4)])


def displacement_under_wrench(wrench, b: float, h: float, k: float) -> np.ndarray:
    """Small displacement ``[C] w`` of the platform under a wrench ``w`` at O; vectorised over ``(..., 6)``.

    >>> displacement_under_wrench([1.0, 0, 0, 0, 0, 0], 30.0, 20.0, 2.0).round(6) + 0.0   # 1 N along x: a pure slide
    array([0.240741, 0.      , 0.      , 0.      , 0.      , 0.      ])
    """
    w = as_array(wrench, "wrench", (..., 6))
    return w @ compliance_matrix(b, h, k).T


def ram_lengths(b: float, h: float, displacement) -> np.ndarray:
    """Exact ram lengths (mm) after a finite displacement ``(x, y, z, θx, θy, θz)`` of the platform.

    The platform turns by the rotation vector ``θ`` about O and then translates; the
    linearisation of this about ``0`` is ``ℓ0 + [a] Δd``. Vectorised over ``(..., 6)``.

    >>> ram_lengths(30.0, 20.0, np.zeros(6)).round(6)   # all at ℓ0
    array([36.055513, 36.055513, 36.055513, 36.055513, 36.055513, 36.055513])
    >>> (ram_lengths(30.0, 20.0, [0, 0, 0.01, 0, 0, 0]) - free_length(30.0, 20.0)).round(6)   # ≈ [a] Δd
    array([0.005548, 0.005548, 0.005548, 0.005548, 0.005548, 0.005548])
    """
    d = as_array(displacement, "displacement", (..., 6))
    base, top = ram_endpoints(b, h)
    R = rotvec_to_matrix(d[..., 3:])
    moved = np.einsum("...ij,rj->...ri", R, top) + d[..., None, :3]
    return np.linalg.norm(moved - base, axis=-1)


def translational_isotropy_ratio() -> float:
    """The ``b/h`` at which the three translational stiffnesses are equal: ``3b² = 6h²`` gives √2.

    >>> round(translational_isotropy_ratio(), 12)
    1.414213562373
    >>> np.diag(stiffness_matrix(np.sqrt(2.0), 1.0, 1.0))[:3].round(12)   # b/h = √2: equal
    array([2., 2., 2.])
    """
    return math.sqrt(2.0)


def worktable_height_ratio() -> float:
    """Height-to-side ratio ``h/b`` of the work table of Ch. 5, in the terms of Fig. 6.5.

    Ch. 6 calls the device "a modified and miniaturised version of the work table":
    in Fig. 6.5 terms ``b`` is the platform side (the work table's ``TOP`` = 264 mm,
    App. A DTABL) and ``h`` the platform's height above the base, here that of the
    work table's centroid at mid-stroke on its pure-z line (the middle of
    :func:`forceasm.worktable.pure_z_range`, legs 300–350 mm).

    >>> round(worktable_height_ratio(), 4)
    1.1565
    """
    from forceasm import worktable

    geometry = worktable.dtabl()
    return float(np.mean(worktable.pure_z_range(geometry=geometry)) / geometry.platform_sides[0])


def worktable_leg_line_stiffness() -> np.ndarray:
    """6×6 stiffness about the platform centroid (mm, rad; per unit spring rate) of springs on the work table's own leg lines.

    The second reading of "a miniaturised version of the work table" (Ch. 6): equal
    axial springs along DTABL's six jacks, from each base joint to its pin C (§5.2.2,
    steps a–e), at the mid-stroke pose of :func:`worktable_height_ratio`. A spring
    along unit vector ``u`` through ``C`` resists ``[u; (C − O) × u]·[δp; δθ]``, so
    ``[S] = Σ J_iᵀ J_i``. The leg lines meet the platform's normal below it (the
    pins C sit the DE links' 15 mm under the platform), so the centroid is no longer a
    centre of compliance: the lateral–tilt coupling vanishes 15.9 mm lower. About that
    centre DTABL's base pairs, 310 mm apart under a 264 mm platform, lean the legs more
    than Fig. 6.5's and the tilt-to-lateral ratio is about 2.5 times Fig. 6.5's ``h²/3``:

    >>> S = worktable_leg_line_stiffness()
    >>> drop = float(-S[0, 4] / S[0, 0])   # mm below the centroid where S[0, 4] vanishes
    >>> round(drop, 2), round((S[4, 4] - S[0, 4] ** 2 / S[0, 0]) / S[0, 0]), round((worktable_height_ratio() * 264.0) ** 2 / 3)
    (15.89, 78729, 31074)
    >>> bool(np.isclose(S[0, 0], S[1, 1])), bool(np.isclose(S[3, 3], S[4, 4]))   # laterally isotropic
    (True, True)
    """
    from forceasm import worktable

    geometry = worktable.dtabl()
    centre = np.array([0.0, 0.0, float(np.mean(worktable.pure_z_range(geometry=geometry)))])
    build = worktable.leg_construction(np.eye(3), centre, geometry=geometry)
    u = build.leg_vectors / np.linalg.norm(build.leg_vectors, axis=-1, keepdims=True)
    pins = np.repeat(build.C, 2, axis=0)  # jacks 2k−1 and 2k meet at pin C_k
    jacobian = np.hstack([u, np.cross(pins - centre, u)])
    return jacobian.T @ jacobian


def device_tilt_stiffness(lateral_N_per_m: float, b_m: float, reading: str = "fig_6_5") -> float:
    """Tilt stiffness about O (N·m/rad) of a work-table miniature with platform side ``b_m`` and this lateral stiffness.

    ``reading`` "fig_6_5": Fig. 6.5's layout at the work table's ``h/b``
    (:func:`worktable_height_ratio`), ``S_θθ/S_xx = h²/3``; "leg_lines": springs on the
    work table's own leg lines (:func:`worktable_leg_line_stiffness`), about their centre
    of compliance (15.9 mm × b/TOP below the platform, 2.4 mm at b = 40 mm). Either ratio
    scales with the square of the miniaturisation ``b / TOP`` (TOP = 264 mm, DTABL).

    >>> round(device_tilt_stiffness(7500.0, 0.040), 2), round(device_tilt_stiffness(7500.0, 0.040, "leg_lines"), 2)
    (5.35, 13.56)
    """
    from forceasm import worktable

    lateral = positive(lateral_N_per_m, "lateral_N_per_m")
    b_mm = positive(b_m, "b_m") * 1e3
    top_mm = float(worktable.dtabl().platform_sides[0])
    if reading == "fig_6_5":
        ratio_mm2 = (worktable_height_ratio() * b_mm) ** 2 / 3.0
    elif reading == "leg_lines":
        S = worktable_leg_line_stiffness()  # tilt about its centre of compliance (the coupling removed)
        ratio_mm2 = (S[4, 4] - S[0, 4] ** 2 / S[0, 0]) / S[0, 0] * (b_mm / top_mm) ** 2
    else:
        raise ValueError(f"reading must be 'fig_6_5' or 'leg_lines', got {reading!r}")
    return float(lateral * ratio_mm2 * 1e-6)


def coupling_norm(matrix) -> float:
    """Largest translation–rotation coupling term ``max |S[:3, 3:]|`` of a 6×6 stiffness or compliance.

    >>> round(coupling_norm(stiffness_matrix(30.0, 20.0, 2.0)), 12)   # the centroid is a centre of compliance
    0.0
    """
    m = as_array(matrix, "matrix", (6, 6))
    return float(np.max(np.abs(np.concatenate([m[:3, 3:].ravel(), m[3:, :3].ravel()]))))


# --------------------------------------------------------------------------- #
# designing the device for a task (an extension beyond the thesis, issue 25)
# --------------------------------------------------------------------------- #

#: Size limits of the device when the caller gives none (m): a hand-sized device, from a
#: 10 mm platform to Plate 6.2's scale and well beyond (the work table's platform is 264 mm).
DEFAULT_B_BOUNDS = (0.01, 0.12)
DEFAULT_H_BOUNDS = (0.005, 0.25)
#: The lateral stiffness rule: the centring force at the full lateral error is this share of
#: the push the robot can give (used when ``lateral_stiffness`` is not given). A third of the
#: 10 % the first version used: in Drake the preload the lateral spring keeps on a centred peg
#: (``K_x e``) decides wedging — on the 12 × 25 mm task at 2 mm and 2.5° (60 trials, O at Pham's
#: height, 44 N·m/rad) 45, 15 and 5 N/mm wedged 16, 6 and 0 pegs.
CENTRING_SHARE = 1 / 30
#: The stroke the robot drives beyond the target depth (m), within which the device must pass
#: the whole push (the default of ``axial_travel``; the drill press's overtravel of
#: ``data/pham1979/insertion.toml``).
DEFAULT_AXIAL_TRAVEL = 0.005
#: Design grid: centre heights (plus Pham's neutral height) and base-to-platform heights h
#: (the tilt stiffness, ``K_θ = K_x h²/3``), spaced geometrically over ``h_bounds``.
N_CENTRE_HEIGHTS = 6
N_HEIGHTS = 9
#: The region check: lateral error and tilt each at this many evenly spaced values from 0 to
#: the bound, both leans, each end of the μ range.
N_REGION_ERRORS = 5
N_REGION_TILTS = 6
#: The tilt-stiffness margin: a device counts as robust when its neighbours on the ``h`` grid
#: this many steps softer and stiffer (a factor (h_hi/h_lo)^(2/(N_HEIGHTS−1)) in K_θ per step)
#: also insert over the whole region.
TILT_MARGIN_STEPS = 1
#: Depth steps of the quasi-static runs of the search: a third of ``predict_outcome``'s default,
#: three times as fast; the devices chosen for the study's three tasks and the docstring's are
#: the same at 240 (tests), while 120 flips one point of the pin task's region.
DESIGN_DEPTH_STEPS = 80


class DesignError(ValueError):
    """No device within the allowed size and mounting does the task (the message says why)."""


@dataclass(frozen=True)
class Task:
    """The insertion a device is designed for (SI, radians): what :func:`design` was given.

    ``mu`` is the range ``(low, high)`` (equal ends for one value); ``lateral_error`` and
    ``tilt`` are the bounds of the robot's misalignment, in any lean direction;
    ``chamfer_width`` is the hole's 45° chamfer and ``peg_chamfer_width`` the peg's.
    """

    peg_diameter: float
    peg_length: float
    diametral_clearance: float
    chamfer_width: float
    peg_chamfer_width: float
    mu: tuple[float, float]
    lateral_error: float
    tilt: float
    force_limit: float

    @property
    def lead_in(self) -> float:
        """Radial width of the funnel, hole and peg chamfers together (m)."""
        return self.chamfer_width + self.peg_chamfer_width


@dataclass(frozen=True)
class RegionPoint:
    """The quasi-static prediction at one point of the misalignment region (SI, rad).

    ``min_lambda``: the smallest Whitney ``λ = l/(μD)`` of any two-point contact on
    opposite walls on the way in (``inf`` if none forms; ≤ 1 is where a wedge *can*
    form, Eq. B-7); ``peak_force``: the largest push of the drive on the way in (N);
    ``jam_margin``: the push the robot can give over the push needed,
    ``force_limit/peak_force`` (> 1: it slides within the push; the jamming condition of
    the model is a push beyond the limit, or no sliding mode at all). The quasi-static
    peg in two-point sliding sits *on* the boundary of Fig. B-7's sliding region
    (its wrench is the two sliding contact forces), so that boundary's distance
    (Eq. B-13) is zero along the way; what keeps it from jamming is the push left.
    """

    lateral_error: float
    tilt: float
    tilt_direction: str
    mu: float
    outcome: str
    min_lambda: float
    peak_force: float
    jam_margin: float


@dataclass(frozen=True)
class Validation:
    """Drake trials of a design: ``k`` inserted of ``n`` runs (every run counts), the 95 % Wilson
    ``interval``, the count of each outcome, the settings' contact stiffness, how many runs kept
    their contacts within the rigid idealisation's penetration bound (reported only), and the
    convergence check (``checked`` runs re-run at half the steps, ``agreeing`` of them, the
    ``refinement`` halvings the run took); ``results`` are the trial results."""

    k: int
    n: int
    interval: tuple[float, float]
    outcomes: dict
    contact_stiffness: float
    within_rigid_bound: int = 0
    checked: int = 0
    agreeing: int = 0
    refinement: int = 0
    results: tuple = field(repr=False, default=())

    @property
    def rate(self) -> float:
        return self.k / self.n if self.n else math.nan


@dataclass(frozen=True)
class Design:
    """A Fig. 6.5 device dimensioned for a :class:`Task` (SI: m, N/m, N·m/rad, N).

    ``b``, ``h``: base half-side and base-to-platform height; ``k``: the rate of each
    ram; ``stiffness``: the 6×6 ``[S]`` about O (Eq. 6.3, order ``[x, y, z, θx, θy, θz]``),
    of which ``lateral_stiffness`` ``S_xx`` and ``angular_stiffness`` ``S_θxθx``;
    ``centre_height``: the height of O (the platform centroid) above the peg's tip — mount
    the peg so; ``neutral_height``: where the chamfer reaction crosses the axis (Pham's
    L ≈ D/2, §6.4, at the largest μ); ``region``: the quasi-static prediction at every point
    of the evaluation grid; ``worst``: the point with the least margin (smallest λ, then
    the largest push); ``min_lambda``, ``peak_force``, ``jam_margin``: the worst over the
    region; ``grid_margin``: how many
    steps of the ``h`` grid (the tilt stiffness) at the chosen centre height separate the
    design from the nearest device that fails somewhere in the region (``inf``: none fails).
    """

    task: Task
    b: float
    h: float
    k: float
    stiffness: np.ndarray = field(repr=False)
    lateral_stiffness: float
    angular_stiffness: float
    axial_stiffness: float
    centre_height: float
    neutral_height: float
    outcome: str
    region: tuple = field(repr=False)
    worst: RegionPoint
    min_lambda: float
    peak_force: float
    jam_margin: float
    grid_margin: float

    def as_dict(self) -> dict:
        """Plain numbers (SI) for JSON: the task, the device, its margins and the worst point."""
        from dataclasses import asdict

        out = {"task": asdict(self.task), "b": self.b, "h": self.h, "k": self.k,
               "stiffness": self.stiffness.tolist(), "lateral_stiffness": self.lateral_stiffness,
               "angular_stiffness": self.angular_stiffness, "axial_stiffness": self.axial_stiffness,
               "centre_height": self.centre_height, "neutral_height": self.neutral_height,
               "outcome": self.outcome, "worst": asdict(self.worst), "min_lambda": self.min_lambda,
               "peak_force": self.peak_force, "jam_margin": self.jam_margin,
               "grid_margin": self.grid_margin}
        return _json_safe(out)


def _json_safe(value):
    """``inf``/``nan`` as strings and arrays as lists, so that ``json.dumps`` writes valid JSON."""
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def _bounds(value, name: str, default) -> tuple[float, float]:
    lo, hi = as_array(default if value is None else value, name, (2,))
    if not 0 <= lo <= hi:
        raise ValueError(f"{name} must be a range (low, high) with 0 ≤ low ≤ high, got {value!r}")
    return float(lo), float(hi)


def _mu_range(mu) -> tuple[float, float]:
    if np.ndim(mu) == 0:
        lo = hi = finite(mu, "mu")
    else:
        if np.shape(mu) != (2,):
            raise ValueError(f"mu must be a value or a range (low, high), got shape {np.shape(mu)}")
        lo, hi = (finite(v, "mu") for v in mu)
    if lo < 0 or hi < lo:
        raise ValueError(f"mu must be ≥ 0 (a range must have low ≤ high), got {mu!r}")
    return lo, hi


def _task(peg_diameter, peg_length, diametral_clearance, chamfer_width, chamfer_angle, peg_chamfer_width,
          mu, lateral_error, tilt, force_limit) -> Task:
    """Check the inputs of :func:`design` (each error names its argument) and refuse what no device
    can do whatever its stiffness (:class:`DesignError`)."""
    from forceasm.compliant_insertion import misses_chamfer

    D = positive(peg_diameter, "peg_diameter")
    c = positive(diametral_clearance, "diametral_clearance")
    if c >= D:
        raise ValueError(f"diametral_clearance ({c!r} m) must be below peg_diameter ({D!r} m)")
    angle = finite(chamfer_angle, "chamfer_angle")
    if not 0 < angle < math.pi / 2:
        raise ValueError(f"chamfer_angle must be in (0, π/2) rad, got {chamfer_angle!r}")
    if not math.isclose(angle, math.pi / 4, abs_tol=1e-9):
        raise ValueError(f"chamfer_angle must be π/4 (45°): the quasi-static model and the Drake hole "
                         f"have 45° chamfers only, got {math.degrees(angle):.2f}°")
    wp = nonnegative(peg_chamfer_width, "peg_chamfer_width")
    if wp >= D / 2:
        raise ValueError(f"peg_chamfer_width ({wp!r} m) must be below the peg radius ({D / 2!r} m)")
    theta = nonnegative(tilt, "tilt")
    if theta >= math.pi / 2:
        raise ValueError(f"tilt must be below π/2 (90°), got {tilt!r}")
    task = Task(D, positive(peg_length, "peg_length"), c, positive(chamfer_width, "chamfer_width"), wp,
                _mu_range(mu), positive(lateral_error, "lateral_error"), theta, positive(force_limit, "force_limit"))
    if theta >= math.radians(30):
        raise DesignError(f"tilt {math.degrees(theta):.1f}° is beyond the quasi-static model (below 30°)")
    if task.mu[1] >= 1:
        raise DesignError(f"mu up to {task.mu[1]:g} ≥ tan 45° = 1: the peg sticks on the 45° chamfer "
                          "(friction above the chamfer's sliding limit), whatever the device")
    if misses_chamfer(D, c, task.lead_in, task.lateral_error, 0.0):
        reach = (D + c) / 2 + task.lead_in - D / 2
        raise DesignError(f"the chamfer cannot catch the lateral error: {task.lateral_error * 1e3:.3g} mm puts the "
                          f"peg's rim beyond the chamfer's outer edge (it catches errors below {reach * 1e3:.3g} mm: "
                          "radial clearance plus chamfer widths); no device can help before contact")
    return task


def _region_points(task: Task) -> list[tuple[float, float, str, float]]:
    """The evaluation grid over the misalignment region: :data:`N_REGION_ERRORS` lateral errors
    × :data:`N_REGION_TILTS` tilts, each evenly spaced from 0 to its bound, × both leans × both
    ends of the μ range, without the points where the lean is undefined twice (no error or no tilt)."""
    points = []
    for mu in sorted(set(task.mu)):
        for error in np.linspace(0.0, task.lateral_error, N_REGION_ERRORS):
            for tilt in np.unique(np.linspace(0.0, task.tilt, N_REGION_TILTS)):
                for lean in ("towards", "away"):
                    if lean == "away" and (error == 0 or tilt == 0):
                        continue
                    points.append((float(error), float(tilt), lean, mu))
    return points


def _evaluate(task: Task, lateral_stiffness: float, angular_stiffness, centre_height, points,
              n_steps=DESIGN_DEPTH_STEPS):
    """Quasi-static insertions of every (device, point) pair in one vectorised pass.

    ``angular_stiffness`` and ``centre_height`` are arrays over devices; returns arrays
    (devices, points) of the outcome, the smallest λ and the peak push (:class:`RegionPoint`)."""
    from dataclasses import fields

    from forceasm import compliant_insertion as ci

    kt = np.asarray(angular_stiffness, float)[:, None]
    L = np.asarray(centre_height, float)[:, None]
    parts = []
    for lean in ("towards", "away"):
        index = [i for i, p in enumerate(points) if p[2] == lean]
        if not index:
            continue
        e = np.array([points[i][0] for i in index])[None, :]
        t = np.array([points[i][1] for i in index])[None, :]
        mu = np.array([points[i][3] for i in index])[None, :]
        # The private case builder and runner of the quasi-static model: the same pass as
        # predict_outcome, keeping λ, the push and the state at every depth.
        cases, shape = ci._cases(task.peg_diameter, task.diametral_clearance, task.lead_in, lateral_stiffness, kt,
                                 L, e, t, lean, mu, None, task.force_limit)
        parts.append((index, cases, shape))
    merged = ci._Cases(**{f.name: np.concatenate([getattr(c, f.name) for _, c, _ in parts]) for f in fields(ci._Cases)})
    _, _, _, modes, _, pushes, lams, outcome = ci._run(merged, *ci._split_steps(n_steps), "sliding")
    with np.errstate(invalid="ignore"):
        lams = np.where(np.isnan(lams), np.inf, lams)
        min_lambda = lams.min(axis=0)
        peak = np.nanmax(np.where(modes >= 0, pushes, np.nan), axis=0, initial=0.0)
    n_devices = kt.shape[0]
    shaped = {name: np.empty((n_devices, len(points)), dtype=dtype) for name, dtype in (
        ("outcome", object), ("min_lambda", float), ("peak_force", float))}
    start = 0
    for index, _, shape in parts:
        size = int(np.prod(shape))
        for name, values in (("outcome", np.array(ci.OUTCOMES, dtype=object)[outcome]), ("min_lambda", min_lambda),
                             ("peak_force", peak)):
            shaped[name][:, index] = values[start:start + size].reshape(shape)
        start += size
    return shaped


def _grid_margin(feasible: np.ndarray) -> np.ndarray:
    """Distance, in grid steps along ``h``, from each device of a row of the design grid to the
    nearest failing one (inf if none fails; 0 for a failing device).

    >>> _grid_margin(np.array([False, True, True, True, False, True]))
    array([0., 1., 2., 1., 0., 1.])
    """
    feasible = np.asarray(feasible, bool)
    bad = np.flatnonzero(~feasible)
    if not bad.size:
        return np.full(feasible.shape, np.inf)
    out = np.abs(np.arange(feasible.size)[:, None] - bad[None, :]).min(axis=1).astype(float)
    return np.where(feasible, out, 0.0)


def _failure_text(task: Task, points, row: dict) -> str:
    """Why the best device still fails: its failing points grouped by outcome, worst λ first."""
    lines = []
    for outcome in ("wedged", "jammed", "missed"):
        bad = [i for i, o in enumerate(row["outcome"]) if o == outcome]
        if not bad:
            continue
        i = min(bad, key=lambda j: row["min_lambda"][j])
        e, t, lean, mu = points[i]
        why = {"wedged": f"two-point contact at λ = l/(μD) = {row['min_lambda'][i]:.2f} ≤ 1 (Eq. B-7): "
                         f"μ = {mu:g} is above the wedging limit for the tilt the device leaves",
               "jammed": f"no sliding solution within the {task.force_limit:g} N push (Fig. B-7)",
               "missed": "the rim lands beyond the chamfer"}[outcome]
        lines.append(f"{outcome} at {len(bad)} of {len(points)} points, e.g. {e * 1e3:.3g} mm, "
                     f"{math.degrees(t):.3g}° {lean}, μ = {mu:g}: {why}")
    return "; ".join(lines)


def device_dimensions(lateral_stiffness, angular_stiffness, *, force_limit, axial_travel=DEFAULT_AXIAL_TRAVEL,
                      b_bounds=None) -> tuple[float, float, float]:
    """``(b, h, k)`` of the Fig. 6.5 device with a given lateral and tilt stiffness about O (Eq. 6.3).

    Eq. 6.3 fixes ``h = √(3 K_θ/K_x)``; ``b`` is the widest platform up to ``√2 h``
    (translational isotropy) whose axial stiffness ``S_zz = 2h²K_x/b²`` passes the push
    ``force_limit`` within ``axial_travel`` (m), clipped to ``b_bounds`` (default
    :data:`DEFAULT_B_BOUNDS`); ``k`` then gives ``K_x = 3b²k/(b² + h²)``. The rule of
    :func:`design`, for any stiffness pair.

    >>> b, h, k = device_dimensions(5000.0, 39.17, force_limit=300.0)
    >>> round(b * 1e3, 1), round(h * 1e3, 1), round(k)   # mm, mm, N/m: the Plate 6.1 design
    (62.6, 153.3, 11667)
    """
    kx = positive(lateral_stiffness, "lateral_stiffness")
    h = math.sqrt(3 * positive(angular_stiffness, "angular_stiffness") / kx)
    axial_min = positive(force_limit, "force_limit") / positive(axial_travel, "axial_travel")  # N/m
    b_lo, b_hi = _bounds(b_bounds, "b_bounds", DEFAULT_B_BOUNDS)
    b = float(np.clip(min(math.sqrt(2.0) * h, h * math.sqrt(2 * kx / axial_min)), b_lo, b_hi))
    return b, h, kx * (b * b + h * h) / (3 * b * b)


def design(*, peg_diameter, peg_length, diametral_clearance, chamfer_width, mu, lateral_error, tilt,
           chamfer_angle=math.pi / 4, peg_chamfer_width=0.0, force_limit=100.0, lateral_stiffness=None,
           b_bounds=None, h_bounds=None, centre_height_bounds=None, axial_travel=DEFAULT_AXIAL_TRAVEL) -> Design:
    """Dimension Pham's device (Fig. 6.5) for a peg, a hole and a robot's misalignment.

    The inverse of §6.4: given the task, choose the device's ``b``, ``h`` and ram rate
    ``k`` (so its stiffness about O by Eq. 6.3) and where to mount the peg (O's height
    ``L`` above the tip) so that the quasi-static model of
    :mod:`forceasm.compliant_insertion` (``wedge_rule="sliding"``) inserts the peg from
    every misalignment the robot brings. An extension beyond the thesis, which gives
    only the rule of Fig. 6.10d (L ≈ D/2 for a 45° chamfer and small friction).

    Inputs (SI, radians; keyword names as :func:`forceasm.compliant_insertion.predict_outcome`):
    ``peg_diameter`` D, ``peg_length``, ``diametral_clearance``, ``chamfer_width`` of the
    hole's chamfer and ``peg_chamfer_width`` of the peg's (default 0), both at
    ``chamfer_angle`` (only 45° is modelled; a peg chamfer enters as extra lead-in
    width: a 45° face sliding on a square edge guides the peg as a square corner on a
    45° face does); ``mu`` a value or a range ``(low, high)``; ``lateral_error`` and
    ``tilt``, the bounds of the robot's misalignment in any lean direction;
    ``force_limit`` the push the robot can give (N); ``lateral_stiffness`` (N/m,
    default: the centring force at the full lateral error is :data:`CENTRING_SHARE`, a
    thirtieth, of ``force_limit``);
    limits on the device's size, ``b_bounds`` and ``h_bounds`` (m, default 10–120 mm
    and 5–250 mm), and on the mounting, ``centre_height_bounds`` (m, default ``(0,
    peg_length)``: O anywhere on the peg; ``(peg_length, peg_length)`` mounts the peg
    at the platform); ``axial_travel`` (m, default 5 mm) the stroke the robot drives beyond
    the target depth, within which the device must pass the whole push.

    Constraints: every point of the region grid (:func:`_region_points`, at
    :data:`DESIGN_DEPTH_STEPS` depth steps) — lateral error at :data:`N_REGION_ERRORS` values
    0 … bound × tilt at :data:`N_REGION_TILTS` values 0 … bound × leaning towards *and* away ×
    each end of the μ range, 50 points for one μ — is predicted ``inserted``. Design
    variables: the tilt stiffness (through ``h``, as Eq. 6.3 fixes ``K_θ/K_x = h²/3``) and
    ``L``. ``b`` sets the axial stiffness (Eq. 6.3: ``S_zz/S_xx = 2h²/b²``): the widest
    platform up to ``√2 h`` (translational isotropy, ``3b² = 6h²``) whose axial stiffness
    passes the whole push ``force_limit`` within ``axial_travel`` (``S_zz ≥
    force_limit/axial_travel``; a softer device ends a stuck run at the stroke end, below the
    push — in Drake the 12 mm task's corners wedged at 46 N through a 6 N/mm axial device),
    clipped to ``b_bounds``; ``k`` gives the lateral stiffness. The outcome is discontinuous in the
    design, so the search is a documented grid: 6 centre heights spaced evenly over the
    mounting range plus Pham's neutral height ``D tan(45° + atan μ)/2`` (clipped to the
    range), × :data:`N_HEIGHTS` heights ``h`` spaced geometrically over ``h_bounds`` (a
    factor 2.66 in ``K_θ`` per step at the default bounds). The centre heights are tried
    nearest Pham's first (his rule, Fig. 6.10d; on the 12 mm task Drake wedged the devices the
    quasi-static model also passes with O at the tip), and the first with a device that
    inserts everywhere is kept. At that height the **margin** is in the tilt stiffness: the
    device chosen is the stiffest whose neighbours :data:`TILT_MARGIN_STEPS` grid steps softer
    and stiffer also insert everywhere (a factor 2.66 of error in ``K_θ`` either way leaves
    the region inserted), or, where no device has that margin, the one with the largest
    margin (``grid_margin``, steps to the nearest failing device), the stiffer on a tie. Why
    the stiffer: the quasi-static model is optimistic on the soft side — with O at Pham's
    height it passes tilt stiffnesses at which Drake wedges the peg in two-point contact at
    Whitney λ ≈ 0.1–0.2 (on the 12 mm task at 15 N/mm: 6.25 N·m/rad wedged 14 of 60 pegs,
    44 N·m/rad 6; the margin, the lateral rule and the axial rule were chosen on that task's
    Drake trials, the pin and Plate 6.1 tasks of ``sims/pham1979/wrist_design.py`` test them).
    **Checked in Drake** (``sims/pham1979/wrist_design.py``, 60 trials a task at the Hertz
    contact): the 12 mm task 58/60, the 6 mm pin 59/60, the Plate 6.1 peg (50 mm at 20 µm,
    ≤ 2 mm) 60/60 at tilt bounds of 1.0° and 1.5° but 53/60 at 1.75°, 49/60 at 2.0° and 32/60 at 2.5°, where the
    quasi-static check passes devices Drake wedges and no device of a 60-device family inserts
    both hardest trials. For a large peg in a tight hole with more than about 1.5° of tilt,
    validate the design (:func:`forceasm.sims.wrist_design.validate`) before trusting it.
    The worst-case Whitney λ (the margin to wedging) and the push at the worst point
    (the margin to jamming, ``force_limit/peak_force``) are reported, not optimised: neither
    separated the devices Drake inserts from those it wedges. A task no grid device does
    raises :class:`DesignError` saying which points fail and why; so do a lateral error
    beyond the chamfers' reach and friction at or above tan 45°.

    Output: a :class:`Design` with the device, its stiffness, the predicted region,
    the margins at the worst point (Whitney's λ and the push left before jamming)
    and :func:`forceasm.sims.wrist_design.validate` (Drake trials).

    The 12 × 25 mm peg of §6.4 at 12 µm clearance, ±1 mm and 1.5° from the robot, μ = 0.1:

    >>> d = design(peg_diameter=0.012, peg_length=0.025, diametral_clearance=12e-6, chamfer_width=2.5e-3,
    ...            mu=0.1, lateral_error=1e-3, tilt=np.radians(1.5))
    >>> d.outcome, round(d.centre_height * 1e3, 2), round(d.neutral_height * 1e3, 2)   # O at Pham's height
    ('inserted', 7.33, 7.33)
    >>> round(d.b * 1e3, 1), round(d.h * 1e3, 1), round(d.k)   # mm, mm, N/m
    (54.3, 94.0, 4444)
    >>> np.diag(d.stiffness).round(2)   # Eq. 6.3 about O: N/m, N·m/rad; 100 N within the 5 mm travel
    array([3.33333e+03, 3.33333e+03, 2.00000e+04, 9.82000e+00, 9.82000e+00,
           6.55000e+00])
    >>> d.grid_margin, d.worst.tilt_direction, round(d.peak_force, 1), round(d.jam_margin, 2)   # 2 h steps either way pass
    (2.0, 'away', 36.6, 2.73)
    """
    task = _task(peg_diameter, peg_length, diametral_clearance, chamfer_width, chamfer_angle, peg_chamfer_width,
                 mu, lateral_error, tilt, force_limit)
    b_lo, b_hi = _bounds(b_bounds, "b_bounds", DEFAULT_B_BOUNDS)
    h_lo, h_hi = _bounds(h_bounds, "h_bounds", DEFAULT_H_BOUNDS)
    if b_lo <= 0 or h_lo <= 0:
        raise ValueError("b_bounds and h_bounds must be positive ranges")
    l_lo, l_hi = _bounds(centre_height_bounds, "centre_height_bounds", (0.0, task.peg_length))
    if l_hi > task.peg_length:
        raise ValueError(f"centre_height_bounds must lie on the peg (≤ peg_length = {task.peg_length!r} m), "
                         f"got {centre_height_bounds!r}")
    kx = (CENTRING_SHARE * task.force_limit / task.lateral_error if lateral_stiffness is None
          else positive(lateral_stiffness, "lateral_stiffness"))
    from forceasm.pegs import effective_length_ratio

    neutral = float(task.peg_diameter * effective_length_ratio(math.pi / 4, task.mu[1]))
    heights = np.unique(np.r_[np.linspace(l_lo, l_hi, N_CENTRE_HEIGHTS), np.clip(neutral, l_lo, l_hi)])
    heights = heights[np.argsort(np.abs(heights - neutral), kind="stable")]  # Pham's height first
    hs = np.unique(np.geomspace(h_lo, h_hi, N_HEIGHTS))
    points = _region_points(task)
    tried = []
    for centre in heights:
        found = _evaluate(task, kx, kx * hs * hs / 3, np.full(hs.size, centre), points)
        inserted = (found["outcome"] == "inserted").all(axis=1)
        tried.append((float(centre), found))
        if inserted.any():
            break
    else:
        centre, found = max(tried, key=lambda item: (item[1]["outcome"] == "inserted").sum(axis=1).max())
        best = int(np.argmax((found["outcome"] == "inserted").sum(axis=1)))
        row = {name: values[best] for name, values in found.items()}
        raise DesignError(f"no device with h in [{h_lo * 1e3:.3g}, {h_hi * 1e3:.3g}] mm and O "
                          f"{l_lo * 1e3:.3g}–{l_hi * 1e3:.3g} mm above the tip inserts from every misalignment; the best "
                          f"(L = {centre * 1e3:.3g} mm, h = {hs[best] * 1e3:.3g} mm) is " + _failure_text(task, points, row))
    centre = float(centre)
    margin = _grid_margin(inserted)
    robust = margin > TILT_MARGIN_STEPS
    # the stiffest robust device; else the largest margin, the stiffer on a tie (hs ascending)
    best = int(np.flatnonzero(robust)[-1]) if robust.any() else int(np.lexsort((np.arange(hs.size), margin))[-1])
    peak = found["peak_force"].max(axis=1)
    b, h, k = device_dimensions(kx, kx * hs[best] ** 2 / 3, force_limit=task.force_limit, axial_travel=axial_travel,
                                b_bounds=(b_lo, b_hi))
    S = stiffness_matrix(b, h, k)  # Eq. 6.3 is homogeneous: m and N/m give N/m, N and N·m/rad
    region = tuple(RegionPoint(*points[i], str(found["outcome"][best, i]), float(found["min_lambda"][best, i]),
                               float(found["peak_force"][best, i]),
                               task.force_limit / max(float(found["peak_force"][best, i]), 1e-300))
                   for i in range(len(points)))
    worst = min(region, key=lambda p: (p.min_lambda, -p.peak_force))
    return Design(task=task, b=b, h=h, k=k, stiffness=S, lateral_stiffness=float(S[0, 0]),
                  angular_stiffness=float(S[3, 3]), axial_stiffness=float(S[2, 2]), centre_height=centre,
                  neutral_height=neutral, outcome="inserted", region=region, worst=worst,
                  min_lambda=min(p.min_lambda for p in region), peak_force=float(peak[best]),
                  jam_margin=task.force_limit / max(float(peak[best]), 1e-300), grid_margin=float(margin[best]))
