"""Benchmarks of the Drake insertion simulation (Pham 1979, §6.4; ``python -m forceasm bench``).

Speeds are CPU-time based (``time.process_time``), which is steadier than wall time on
shared cores; Drake runs single-threaded.
"""

import time

from forceasm.registry import benchmark
from sims import insertion as ins


def _small_trial() -> ins.Trial:
    return ins.Trial(0.012, 0.025, 20e-6, (1e-3, 0.0), 0.0, 0.0, 0.1, 0.006, ins.wrist_from_data(), label="bench")


@benchmark("insertion: simulated seconds per CPU second (12 mm peg, dt = 0.1 ms)", unit="x real time",
           target=0.5, better="higher")
def bench_real_time_factor():
    start = time.process_time()
    result = ins.run_trial(_small_trial())
    return result.simulated_s / (time.process_time() - start)


@benchmark("insertion: CPU seconds per trial (12 mm peg, full insertion)", unit="s", target=2.0)
def bench_trial_seconds():
    start = time.process_time()
    ins.run_trial(_small_trial())
    return time.process_time() - start
