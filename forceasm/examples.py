"""The papers' worked examples as library objects, built from the inputs in ``data/``.

Schimmels & Peshkin (1994): Example 1, the 2-DOF corner of §3.2–3.3 (Eqs. 8–9), and
Example 2, the planar three-fixel fixture of §4.1 (Figs. 1–3) with the friction design
of §3.3 step 3. The fixture geometry of Example 2 is our reconstruction (the paper
prints none; see ``data/schimmels1994/example2.toml``). The Drake fixture simulation
(:mod:`forceasm.sims.fixture`) and the paper's claims (``papers/schimmels1994``) share
these objects.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from forceasm import data, fixtures
from forceasm import friction as fr

EX1 = "schimmels1994/example1.toml"
EX2 = "schimmels1994/example2.toml"
DESIGN = "schimmels1994/design.toml"
#: The §3.3 step-3 design methods a data file may name.
DESIGN_METHODS = {"max_dominance_lp": fr.max_dominance_design, "most_dominant": fr.most_dominant_design}


def example1() -> tuple[np.ndarray, np.ndarray, float]:
    """``(W, Ŵ, μ)`` of Eqs. (8)–(9): normal and tangent wrenches of the 2-DOF corner, and μ.

    >>> W, W_hat, mu = example1()
    >>> W.shape, W_hat.shape, mu
    ((2, 2), (2, 2), 0.25)
    """
    d = data.load(EX1)
    return np.array(d["normal_wrenches"]), np.array(d["tangent_wrenches"]), float(d["friction_coefficient"])


def example2() -> tuple[np.ndarray, np.ndarray, float]:
    """``(W, Ŵ, μ)`` of the reconstructed §4.1 fixture (tangents: normals rotated by ``tangent_rotation``).

    >>> W, W_hat, mu = example2()
    >>> W.round(3).tolist(), mu
    ([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0], [-1.0, -1.0, 2.0]], 0.25)
    >>> round(fr.max_characteristic_friction(W, W_hat), 4)
    0.4718
    """
    d = data.load(EX2)
    points, normals = np.array(d["contact_points"]), np.array(d["inward_normals"])
    angle = math.radians(d["tangent_rotation"])
    rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    W = fixtures.wrench_matrix(points, normals)
    W_hat = fixtures.wrench_matrix(points, normals @ rot.T)
    return W, W_hat, float(d["friction_coefficient"])


def example2_v0() -> np.ndarray:
    """Nominal velocity of the Example 2 design: the velocity basis of W times ``nominal_rates``.

    >>> example2_v0().shape
    (3,)
    """
    W, _, _ = example2()
    return fixtures.nominal_velocity_basis(W) @ np.array(data.value(DESIGN, "nominal_rates"))


@lru_cache(maxsize=None)
def example2_design() -> fr.DominanceDesign:
    """The §3.3 step-3 design (``design_method`` of ``design.toml``) on the Example 2 basis at the design μ.

    >>> example2_design().A.shape
    (3, 3)
    """
    W, W_hat, _ = example2()
    method = DESIGN_METHODS[data.value(DESIGN, "design_method")]
    return method(W, fr.accommodation_basis_friction(W, W_hat, data.value(DESIGN, "design_friction")))


def example2_planar_fixture():
    """The §4.1 fixture on the chosen workpiece, with the Example 2 design, for :mod:`forceasm.quasistatic`.

    >>> len(example2_planar_fixture().fixel_points)
    3
    """
    from forceasm import quasistatic

    d = data.load(EX2)
    return quasistatic.fixture_from_polygon(d["workpiece_outline"], d["contact_points"], d["inward_normals"],
                                            example2_v0(), example2_design().A)
