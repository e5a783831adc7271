"""Benchmarks of forceasm.friction (Schimmels & Peshkin 1994): basis generation and μ*."""

from __future__ import annotations

import timeit

from forceasm import friction as fr
from forceasm.registry import benchmark
from papers.schimmels1994 import recipes


def _best_ms(func, number: int, repeat: int = 5) -> float:
    """Best of ``repeat`` mean times over ``number`` calls, in milliseconds."""
    return 1e3 * min(timeit.repeat(func, number=number, repeat=repeat)) / number


@benchmark("friction: planar basis generation (Example 2, 13 matrices)", unit="ms", target=20.0)
def bench_planar_basis() -> float:
    W, W_hat, mu = recipes.example2()
    return _best_ms(lambda: fr.accommodation_basis_friction(W, W_hat, mu), number=20)


@benchmark("friction: mu* of a planar fixture (Example 2, 8 polynomials)", unit="ms", target=1.0)
def bench_mu_star() -> float:
    W, W_hat, _ = recipes.example2()
    return _best_ms(lambda: fr.max_characteristic_friction(W, W_hat), number=200)


@benchmark("friction: App. A check, planar (81 conditions)", unit="ms", target=5.0)
def bench_necessary_sufficient() -> float:
    W, W_hat, mu = recipes.example2()
    v0, A = recipes.example2_v0(), recipes.example2_design().A
    return _best_ms(lambda: fr.check_force_assembly_friction(W, W_hat, v0, A, mu), number=50)
