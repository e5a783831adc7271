"""Docstring examples (issue 18): at least 80 % of the public functions of forceasm/*.py carry one.

An example is a doctest (``>>>``) in the function's own docstring; pytest runs them all
with ``--doctest-modules`` (pyproject.toml). Run this file as a script for the
per-module table: ``python tests/test_docstring_examples.py``.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import forceasm

REQUIRED_FRACTION = 0.8
#: Modules that are entry points, not an API.
NOT_API = {"forceasm.__main__"}


def public_functions() -> dict[str, list[tuple[str, bool]]]:
    """``{module: [(function name, has an example), ...]}`` over the modules of the package."""
    table = {}
    for info in pkgutil.iter_modules(forceasm.__path__, "forceasm."):
        if info.name in NOT_API or info.ispkg:
            continue
        module = importlib.import_module(info.name)
        rows = []
        for name, obj in vars(module).items():
            if name.startswith("_") or not inspect.isfunction(obj) or obj.__module__ != info.name:
                continue
            rows.append((name, ">>>" in (obj.__doc__ or "")))
        table[info.name] = rows
    return table


def example_fraction(table) -> float:
    rows = [has for module in table.values() for _, has in module]
    return sum(rows) / len(rows)


def test_most_public_functions_have_an_example():
    table = public_functions()
    fraction = example_fraction(table)
    missing = [f"{m}.{n}" for m, rows in table.items() for n, has in rows if not has]
    assert fraction >= REQUIRED_FRACTION, (f"{fraction:.1%} of public functions have a docstring example; "
                                           f"without one: {', '.join(missing)}")


if __name__ == "__main__":
    table = public_functions()
    for module, rows in table.items():
        print(f"{module:34s} {sum(h for _, h in rows):4d} / {len(rows):4d}")
    print(f"{'all':34s} {example_fraction(table):.1%}")
