"""Benchmarks of forceasm.bias (Simunovic 1979, Ch. II §6 and App. F).

The thesis processed one measurement point in 2–3 s and asked for at least a
ten-fold speed-up before practical use (Ch. II §6). The efficiency benchmarks
report the Monte Carlo RMS bias error over the Cramér–Rao bound of the
estimators' model at the smallest noise level of Fig. II-10, per component.
"""

from __future__ import annotations

import time
import timeit
from functools import partial


from forceasm import bias as B
from forceasm.registry import benchmark
from papers.simunovic1979 import recipes as rc

#: the thesis' processing time per measurement point, mid-range of "two to three seconds" (Ch. II §6)
THESIS_MS_PER_POINT = 2500.0


def _data(n_points: int = 150):
    noise = rc.simulation()["noise_levels"][0]
    _, _, z = rc.simulated_measurements(noise, n_points=n_points)
    return z, noise**2, rc.simulation()["clearance_ratio"]


def _best(func, number: int = 1, repeat: int = 5) -> float:
    """Best CPU time (process time, so that other jobs on a shared machine do not count), in s."""
    return min(timeit.repeat(func, number=number, repeat=repeat, timer=time.process_time)) / number


def recursive_ms_per_point() -> float:
    z, r, c = _data()
    return 1e3 * _best(lambda: B.estimate_bias_2d(z, r, c)) / z.shape[0]


@benchmark("bias.recursive_estimator (2-D, per point)", unit="ms/point", target=0.2)
def bench_recursive_per_point():
    """Thesis EKF (F-16…F-32) on a 150-point 2-D run, best CPU time of 5."""
    return recursive_ms_per_point()


def _data_3d():
    """150 points of the experiment's sweep, replayed kinematically (recipes_unimate.kinematic_measurements)."""
    import numpy as np

    from papers.simunovic1979 import recipes_unimate as ru

    z, R, model, _, b_nominal, _ = ru.kinematic_measurements(0)
    return z, R, model, b_nominal, np.diag(ru.REPLAY_PRIOR_STD**2)


def recursive_3d_ms_per_point() -> float:
    z, R, model, b0, prior = _data_3d()
    run = partial(B.recursive_estimator, z, R, model, b0=b0, b0_cov=prior, linearize="previous")
    return 1e3 * _best(run) / z.shape[0]


@benchmark("bias.recursive_estimator (3-D, per point)", unit="ms/point", target=0.2)
def bench_recursive_3d_per_point():
    """The thesis' App. F EKF (TPC6D, k_h = 2, linearised at the previous estimate) on 150 points of the Unimate
    experiment's geometry (a kinematic replay), best CPU time of 5."""
    return recursive_3d_ms_per_point()


@benchmark("bias.recursive_estimator (3-D) speed-up over the thesis", unit="x", target=1e4, better="higher")
def bench_recursive_3d_speedup():
    """2.5 s per point (Ch. II §6) over our 3-D time per point: the estimator the experiment used."""
    return THESIS_MS_PER_POINT / recursive_3d_ms_per_point()


@benchmark("bias.recursive_estimator (2-D) speed-up over the thesis", unit="x", target=10.0, better="higher")
def bench_recursive_speedup():
    """2.5 s per point (Ch. II §6) divided by our 2-D time per point."""
    return THESIS_MS_PER_POINT / recursive_ms_per_point()


@benchmark("bias.smooth_estimator (2-D, 150 points, ML cost)", unit="s", target=1.0)
def bench_smooth_150():
    z, r, c = _data()
    return _best(lambda: B.estimate_bias_2d(z, r, c, method="smooth"), repeat=3)


def _efficiency(estimator: str, component: int) -> float:
    return float(rc.efficiency(rc.simulation()["noise_levels"][0], estimator)[component])


for _est, _label in (("recursive", "recursive EKF"), ("smooth-ml", "smooth ML"),
                     ("recursive-relinearized", "recursive re-linearised")):
    for _k, _name in enumerate(("b1", "b2", "b6")):
        benchmark(f"bias efficiency {_label} {_name} (RMS / bound)", unit="-", target=1.2)(
            lambda est=_est, k=_k: _efficiency(est, k))
