"""Benchmarks of Pham (1979) Ch. 3–4 bilateral sensing (``python -m forceasm bench``)."""

import time

import numpy as np
from scipy.spatial.transform import Rotation

from forceasm import bilateral as bl
from forceasm.registry import benchmark


def _per_call(func, args_list, repeats: int = 3) -> float:
    """Best-of-``repeats`` mean CPU time of one call, in µs (CPU time: steady on shared cores)."""
    best = np.inf
    for _ in range(repeats):
        start = time.process_time()
        for args in args_list:
            func(*args)
        best = min(best, (time.process_time() - start) / len(args_list))
    return best * 1e6


def _force_force_cases(n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    R = Rotation.random(n, random_state=rng).as_matrix()
    t = rng.uniform(-300, 300, (n, 3))
    a = bl.synthetic_force_pair(R, t, rng.normal(size=(n, 3)) * 10, rng.uniform(-100, 100, (n, 3)))
    b = bl.synthetic_force_pair(R, t, rng.normal(size=(n, 3)) * 10, rng.uniform(-100, 100, (n, 3)))
    return a, b


@benchmark("bilateral.force_force (one pose)", unit="µs", target=50.0)
def bench_force_force():
    a, b = _force_force_cases(2000)
    cases = [(a[0][k], a[1][k], b[0][k], b[1][k], a[2][k], a[3][k], b[2][k], b[3][k]) for k in range(2000)]
    return _per_call(bl.force_force, cases)


@benchmark("bilateral.force_force (batch of 10^4, per pose)", unit="µs", target=5.0)
def bench_force_force_batch():
    a, b = _force_force_cases(10_000)
    args = (a[0], a[1], b[0], b[1], a[2], a[3], b[2], b[3])
    return _per_call(bl.force_force, [args]) / 10_000


@benchmark("bilateral.touch_touch strategy 2", unit="µs", target=200.0)
def bench_touch_touch_2():
    rng = np.random.default_rng(1)
    R = Rotation.random(random_state=rng).as_matrix()
    t = -R @ np.array([100.0, 110.0, 120.0])
    cases = [(bl.synthetic_corner_contacts(R, t, bl.TOUCH_TOUCH_STRATEGIES[2], rng), 2) for _ in range(500)]
    return _per_call(bl.touch_touch, cases)


@benchmark("bilateral.touch_touch_solutions (strategy 1, all 8)", unit="µs", target=1000.0)
def bench_touch_touch_1():
    rng = np.random.default_rng(2)
    R = Rotation.random(random_state=rng).as_matrix()
    t = -R @ np.array([100.0, 110.0, 120.0])
    cases = [(bl.synthetic_corner_contacts(R, t, (2, 2, 2), rng),) for _ in range(300)]
    return _per_call(bl.touch_touch_solutions, cases)
