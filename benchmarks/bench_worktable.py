"""Benchmarks of forceasm.worktable (Pham 1979, Ch. 5): vectorised IK and the Brown FK port."""

from __future__ import annotations

import time
import timeit

import numpy as np

from forceasm import worktable
from forceasm.conventions import rodrigues_to_matrix
from forceasm.registry import benchmark


def _poses(n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    T = np.column_stack([rng.uniform(-30, 30, n), rng.uniform(-30, 30, n), rng.uniform(285, 325, n)])
    return rodrigues_to_matrix(rng.uniform(-0.05, 0.05, (n, 3))), T


def _best(func, number: int, repeat: int = 5) -> float:
    """Best of ``repeat`` mean CPU times over ``number`` calls, in seconds.

    CPU time (``time.process_time``), not wall time: the machines these run on are
    shared, and a single-threaded computation's CPU time is what it costs.
    """
    return min(timeit.repeat(func, number=number, repeat=repeat, timer=time.process_time)) / number


@benchmark("worktable: inverse_kinematics, 10^5 poses vectorised (NULEG closed form)", unit="poses/s",
           target=1e5, better="higher")
def bench_ik_vectorised() -> float:
    R, T = _poses(100_000)
    return 100_000 / _best(lambda: worktable.inverse_kinematics(R, T, check_range=False), number=1, repeat=3)


@benchmark("worktable: forward_kinematics, Brown (NLNEQ port) per leg set", unit="ms", target=2.0)
def bench_fk_brown() -> float:
    R, T = _poses(60, seed=1)
    ok = worktable.reachable(R, T)
    legs = worktable.inverse_kinematics(R[ok], T[ok])
    return 1e3 * _best(lambda: [worktable.forward_kinematics(leg_set) for leg_set in legs], number=1) / len(legs)
