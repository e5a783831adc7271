"""Benchmarks of forceasm.pegs (Simunovic 1979 App. B; Pham 1979 §6.4)."""

from __future__ import annotations

import timeit

import numpy as np

from forceasm import pegs
from forceasm.registry import benchmark


def _best_ms(func, number: int, repeat: int = 5) -> float:
    """Best of ``repeat`` mean times over ``number`` calls, in milliseconds."""
    return 1e3 * min(timeit.repeat(func, number=number, repeat=repeat)) / number


@benchmark("pegs.equilibrium_lp", unit="ms/call", target=3.0)
def bench_equilibrium_lp():
    """One two-point statics LP (HiGHS), the unit cost of every sliding-diagram map."""
    return _best_ms(lambda: pegs.equilibrium_lp(1.0, 1.0, 3.0, 1.0, 0.8, 0.2), number=200)


@benchmark("pegs.in_sliding_region (1e6 wrenches)", unit="ms", target=100.0)
def bench_sliding_region_vectorised():
    """The closed-form B-8/B-10 test over a million wrench ratios at once."""
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-6, 6, (2, 1_000_000))
    return _best_ms(lambda: pegs.in_sliding_region(x, y, 2.0, 0.2), number=3)


@benchmark("pegs.insertion_force_profile (1000 depths)", unit="ms", target=300.0)
def bench_insertion_profile():
    """Quasi-static compliant insertion, 1000 depths (small active-set LCP per depth)."""
    depths = np.linspace(0.2, 60.0, 1000)
    return _best_ms(lambda: pegs.insertion_force_profile(
        depths, hole_radius=25.01, peg_radius=25.0, mu=0.2, lateral_stiffness=5.0, angular_stiffness=5e4,
        centre_distance=25.0, lateral_error=0.5, angular_error=0.01), number=1, repeat=3)
