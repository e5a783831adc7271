"""How ``make test`` deals the suite out to its two processes (``pytest -n 2 --dist loadgroup``).

Each file's tests stay together — its module fixtures (the wheel's venv, the Drake models) are
built once — except ``test_claims.py``, whose hundreds of independent claims go out one by one:
as one unit it held a process for minutes while the other sat idle.

Before the suite splits, the controller replays every committed table's canaries once, on two
processes, into the verdict cache (:func:`forceasm.canaries.verdict`). Otherwise, on a fresh
checkout, the process running ``test_canaries.py`` and the one running the claims that read the
same tables replayed them both at once.
"""

from __future__ import annotations

import pytest

#: files whose tests are dealt out one by one (they share no expensive module fixture)
UNGROUPED = {"test_claims.py"}


def pytest_collection_modifyitems(items):
    for item in items:
        if item.path.name not in UNGROUPED:
            item.add_marker(pytest.mark.xdist_group(name=str(item.path)))


@pytest.hookimpl(tryfirst=True)
def pytest_sessionstart(session):
    """Warm the canary verdicts when the whole suite runs (not for a file or test named on the command line)."""
    config = session.config
    if hasattr(config, "workerinput") or config.args_source != pytest.Config.ArgsSource.TESTPATHS:
        return
    from forceasm import canaries
    from forceasm.sims import sweeps

    files = canaries.canary_files()
    with sweeps.default_executor(2) as pool:
        sweeps.run_ordered(canaries.verdict, files, executor=pool)
