"""Benchmarks of the Unimate 5000 models and the big-peg re-simulation (Simunovic 1979, App. E).

Speed targets of issue 8: the experiment takes ≤ 60 s of wall time on the 2-core
reference machine for its 17.5 simulated seconds, i.e. ≥ 0.3 simulated seconds
per wall second. The kinematics benchmarks size the cost of the vectorised
SB07/DRWDE ports, which the controller calls at every control period.
"""

from __future__ import annotations

import timeit
from functools import lru_cache

import numpy as np

from forceasm import unimate as um
from forceasm.registry import benchmark


def _joints(n: int) -> np.ndarray:
    return um.joints_from_encoders(np.random.default_rng(0).uniform(0, um.ENCODER_COUNTS, (n, 7)))


def _best_us_per_item(func, n_items: int, repeat: int = 5) -> float:
    return 1e6 * min(timeit.repeat(func, number=1, repeat=repeat)) / n_items


@benchmark("unimate.sb07 (batch of 10^5)", unit="µs/pose", target=5.0)
def bench_sb07_batch():
    """Forward kinematics of 10⁵ joint vectors in one vectorised call."""
    q = _joints(100_000)
    return _best_us_per_item(lambda: um.sb07(q), q.shape[0])


@benchmark("unimate.drwde_joint (batch of 10^5)", unit="µs/Jacobian", target=10.0)
def bench_drwde_batch():
    """The 6×7 DRWDE Jacobian of 10⁵ joint vectors in one vectorised call."""
    q = _joints(100_000)
    return _best_us_per_item(lambda: um.drwde_joint(q), q.shape[0])


@benchmark("unimate.measurement_covariance (150 points)", unit="ms", target=20.0)
def bench_measurement_covariance():
    """E-12 for the 150 points LISTING keeps, vectorised."""
    counts = np.random.default_rng(1).uniform(0, um.ENCODER_COUNTS, (150, 7))
    T_R_0 = np.linalg.inv(um.peg_pose(um.joints_from_encoders(counts[19])))
    return 1e3 * min(timeit.repeat(lambda: um.measurement_covariance(counts, T_R_0), number=1, repeat=5))


@lru_cache(maxsize=1)
def _experiment_run():
    from forceasm.sims import unimate as su

    return su.run_experiment(progress=False)


@benchmark("forceasm.sims.unimate.run_experiment (simulated s per wall s)", unit="sim s / wall s", target=0.3,
           better="higher")
def bench_experiment_rate():
    """The whole Drake re-simulation of the experiment (17.5 simulated seconds), once."""
    run = _experiment_run()
    return run.simulated_seconds / run.wall_seconds


@benchmark("forceasm.sims.unimate.run_experiment (simulated s per CPU s)", unit="sim s / CPU s", target=0.3,
           better="higher")
def bench_experiment_cpu_rate():
    """The same run in process CPU time, which other load on a shared machine does not inflate."""
    run = _experiment_run()
    return run.simulated_seconds / run.cpu_seconds
