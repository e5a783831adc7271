"""Benchmarks of the MuJoCo insertion (the second engine, :mod:`forceasm.sims.mujoco_insertion`).

The same 12 mm bench trial and Plate 6.1 peg as the Drake rows (:mod:`benchmarks.bench_insertion`),
at the MuJoCo settings of ``data/pham1979/insertion_mujoco.toml``. CPU time, best of two runs
after an untimed warm-up; the split between MuJoCo's steps and the rest is printed. The
target is the speed MuJoCo's 2e-5 s step allows (about 35–40 µs of CPU per step, 0.5× real
time): MuJoCo is the cross-check, not the fast path.
"""

import time
from functools import lru_cache

from benchmarks.bench_insertion import bench_trial, plate_trial
from forceasm.registry import benchmark
from forceasm.sims import mujoco_insertion as mi


@lru_cache(maxsize=None)
def _measure(which: str) -> float:
    """Simulated seconds per CPU second of one full insertion."""
    trial = bench_trial() if which == "bench" else plate_trial()
    mi.run_trial(trial)
    best = None
    for _ in range(2):
        start = time.process_time()
        result = mi.run_trial(trial)
        cpu = time.process_time() - start
        if best is None or cpu < best[1]:
            best = (result, cpu)
    result, cpu = best
    if result.outcome != "inserted" or not result.valid:
        raise RuntimeError(f"the MuJoCo {which} trial no longer inserts validly: {result.outcome}, "
                           f"{result.max_penetration_m * 1e6:.3f} µm")
    t = result.timing
    print(f"    MuJoCo {which} trial: {cpu:.3f} CPU s for {result.simulated_s:.3f} simulated s — set-up "
          f"{t['setup_cpu_s']:.3f} s, {t['steps']} steps with observation {t['step_cpu_s']:.3f} s "
          f"({1e6 * t['step_cpu_s'] / t['steps']:.1f} µs per step); max penetration "
          f"{result.max_penetration_m * 1e6:.3f} µm", flush=True)
    return result.simulated_s / cpu


@benchmark("insertion (MuJoCo): 12 mm bench trial, simulated seconds per CPU second", unit="x real time",
           target=0.4, better="higher")
def bench_mujoco_real_time_factor():
    return _measure("bench")


@benchmark("insertion (MuJoCo): Plate 6.1 peg, simulated seconds per CPU second", unit="x real time",
           target=0.4, better="higher")
def bench_mujoco_plate_real_time_factor():
    return _measure("plate")
