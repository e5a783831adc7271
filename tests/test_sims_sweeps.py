"""The shared sweep machinery: any Executor, results in job order, a cache that is reused."""

from concurrent.futures import ThreadPoolExecutor

from sims import sweeps


def _square(x):
    return x * x


def test_run_ordered_keeps_job_order_and_reports_each_result():
    seen = []
    with ThreadPoolExecutor(max_workers=3) as pool:
        out = sweeps.run_ordered(_square, list(range(10)), executor=pool, on_result=lambda i, r: seen.append((i, r)))
    assert out == [i * i for i in range(10)]
    assert sorted(seen) == [(i, i * i) for i in range(10)]
    assert sweeps.run_ordered(_square, []) == []


def test_run_cached_reuses_stored_results(tmp_path):
    paths = [tmp_path / f"{i}.pkl" for i in range(4)]
    with ThreadPoolExecutor(max_workers=2) as pool:
        first = sweeps.run_cached(_square, [1, 2, 3, 4], paths, executor=pool)
    assert first == [1, 4, 9, 16] and all(p.is_file() for p in paths)
    # A shut-down pool cannot run anything: every result must come from the cache.
    pool = ThreadPoolExecutor(max_workers=1)
    pool.shutdown()
    assert sweeps.run_cached(_square, [1, 2, 3, 4], paths, executor=pool) == first
    assert not list(tmp_path.glob("*.tmp"))
