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

import numpy as np

from forceasm.conventions import rotvec_to_matrix
from forceasm.validation import as_array, positive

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


def coupling_norm(matrix) -> float:
    """Largest translation–rotation coupling term ``max |S[:3, 3:]|`` of a 6×6 stiffness or compliance.

    >>> round(coupling_norm(stiffness_matrix(30.0, 20.0, 2.0)), 12)   # the centroid is a centre of compliance
    0.0
    """
    m = as_array(matrix, "matrix", (6, 6))
    return float(np.max(np.abs(np.concatenate([m[:3, 3:].ravel(), m[3:, :3].ravel()]))))
