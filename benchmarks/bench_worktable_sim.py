"""Benchmarks of the work-table multibody model (Pham 1979, Ch. 5; ``forceasm/sims/worktable.py``).

CPU time (``time.process_time``): steadier than wall time on shared cores; Drake and
Pinocchio run single-threaded here, so CPU time is what a run costs.
"""

import time

import numpy as np

from forceasm.registry import benchmark
from forceasm.sims import worktable as sim


@benchmark("worktable sim: Drake path simulation, N = 10 micro-movements (16 s simulated, dt = 1 ms)", unit="s",
           target=60.0)
def bench_path_simulation() -> float:
    start = time.process_time()
    sim.simulate_path.__wrapped__()
    return time.process_time() - start


@benchmark("worktable sim: Pinocchio closure residual per pose", unit="µs", target=200.0)
def bench_closure_residual() -> float:
    q = sim.joint_coordinates(np.eye(3), [0.0, 0.0, 300.0])
    sim.closure_residuals(q)  # build the model outside the timing
    start = time.process_time()
    for _ in range(2000):
        sim.closure_residuals(q)
    return 1e6 * (time.process_time() - start) / 2000
