"""Argument checking shared by every module: a wrong shape or a non-finite entry
raises ``ValueError`` naming the argument and what was expected."""

from __future__ import annotations

import numpy as np


def as_array(x, name: str, shape: tuple | None = None, *, finite: bool = True, dtype=float) -> np.ndarray:
    """``np.asarray(x, dtype)`` with checks.

    ``shape`` may contain ``None`` for a free axis and may start with ``...`` for
    any number of leading (batch) axes, e.g. ``(..., 3)``.

    >>> as_array([1, 2, 3], "point", (3,))
    array([1., 2., 3.])
    >>> as_array([1, 2], "point", (3,))
    Traceback (most recent call last):
    ...
    ValueError: point must have shape (3,), got (2,)
    """
    try:
        arr = np.asarray(x, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {type(x).__name__}") from exc
    if shape is not None and not _shape_ok(arr.shape, shape):
        raise ValueError(f"{name} must have shape {_shape_text(shape)}, got {arr.shape}")
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return arr


def _shape_ok(actual: tuple, expected: tuple) -> bool:
    if expected and expected[0] is Ellipsis:
        tail = expected[1:]
        if len(actual) < len(tail):
            return False
        actual = actual[len(actual) - len(tail):]
        expected = tail
    return len(actual) == len(expected) and all(e is None or a == e for a, e in zip(actual, expected))


def _shape_text(shape: tuple) -> str:
    parts = ["..." if s is Ellipsis else ("n" if s is None else str(s)) for s in shape]
    return "(" + ", ".join(parts) + ("," if len(parts) == 1 else "") + ")"


def positive(value: float, name: str) -> float:
    """A finite, strictly positive scalar."""
    v = float(value)
    if not np.isfinite(v) or v <= 0:
        raise ValueError(f"{name} must be a finite positive number, got {value!r}")
    return v


def nonnegative(value: float, name: str) -> float:
    v = float(value)
    if not np.isfinite(v) or v < 0:
        raise ValueError(f"{name} must be a finite non-negative number, got {value!r}")
    return v
