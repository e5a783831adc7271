"""Result tables of the long sweeps, committed under ``data/<key>/results/`` with their provenance.

A sweep too slow for ``make reproduce`` writes a small CSV whose first line is a
comment recording how it was made::

    # command: python -m forceasm sweep insertion; commit: 1a2b3c4 (dirty); engine: drake 1.51.1; date: 2026-12-16; model: 5d41402abc4b2a76

``make reproduce`` reads the table back with :func:`read_table`; a claim built on it
compares the recorded ``model`` hash with the hash of the code that would compute it
now (:func:`is_current`), and is ``stale`` when they differ.
"""

from __future__ import annotations

import datetime
import io
import subprocess
from pathlib import Path

from forceasm import ROOT

FIELDS = ("command", "commit", "engine", "date", "model")


def git_commit() -> str:
    """Short hash of ``HEAD``, with `` (dirty)`` when the work tree has uncommitted changes."""
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()

    try:
        commit = git("rev-parse", "--short=12", "HEAD")
        dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + (" (dirty)" if dirty else "")


def provenance_line(*, command: str, engine: str, model: str, date: datetime.date | None = None) -> str:
    """The first line of a results table: command, commit, engine version, date, model hash.

    >>> provenance_line(command="python -m forceasm sweep x", engine="drake 1.51.1", model="ab12",
    ...                 date=datetime.date(2026, 12, 16)).split("; ")[-2:]
    ['date: 2026-12-16', 'model: ab12']
    """
    for name, value in (("command", command), ("engine", engine), ("model", model)):
        if not value or ";" in value or "\n" in value:
            raise ValueError(f"{name} must be a non-empty single line without ';', got {value!r}")
    date = datetime.date.today() if date is None else date
    return (f"# command: {command}; commit: {git_commit()}; engine: {engine}; date: {date.isoformat()}; "
            f"model: {model}")


def write_table(path: Path, frame, *, command: str, engine: str, model: str) -> Path:
    """Write ``frame`` (a ``pandas.DataFrame``) as CSV under its provenance line; returns ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = provenance_line(command=command, engine=engine, model=model) + "\n" + frame.to_csv(index=False)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return path


def read_table(path: Path):
    """``(provenance dict, DataFrame)`` of a table written by :func:`write_table`."""
    import pandas as pd

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no results table {path}: run the sweep that makes it (python -m forceasm sweep --help)")
    first, _, body = path.read_text(encoding="utf-8").partition("\n")
    if not first.startswith("# "):
        raise ValueError(f"{path}: the first line must be the provenance comment, got {first[:60]!r}")
    meta = dict(item.split(": ", 1) for item in first[2:].split("; "))
    missing = [f for f in FIELDS if f not in meta]
    if missing:
        raise ValueError(f"{path}: provenance line lacks {missing}")
    return meta, pd.read_csv(io.StringIO(body))


def is_current(meta: dict, model: str) -> bool:
    """True when a table's recorded model hash is ``model`` (the code would compute the same rows)."""
    return meta.get("model") == model
