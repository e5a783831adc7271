"""The claim ledger: every number a source prints, every reference value derived
from its data, and every error found in it, each with the callable that computes it.

A paper's ledger is ``papers/<key>/claims.toml`` plus any topic files
``papers/<key>/claims_*.toml`` (ids unique across them). ``claims.toml`` opens
with a ``[paper]`` table (title, authors, year, venue). Each claim::

    [[claim]]
    id = "VII-Bv"                        # unique within the paper
    kind = "printed"                     # printed | derived | erratum
    quantity = "nominal-velocity basis B_v = -(W^T)^-1"
    source = "§VII.A, Eq. (52)"          # as the paper names it; never a file of ours
    value = [[1.414, -2.0, 1.0], ...]    # number, bool or nested list (erratum: the printed value)
    unit = "-"
    atol = 5e-4                          # |reproduced - value| <= atol + rtol*|value|, elementwise
    rtol = 0.0                           # optional
    compute = "papers.schimmels1992.recipes:nominal_velocity_basis"   # zero-argument callable
    # erratum only:
    corrected = -4.0                     # the right value; reproduced must match it, not `value`
    test = "tests/test_fixtures.py::test_erratum_E2"   # the test that shows which is right
    note = "why the printed value is wrong"

Statuses: ``pass``/``fail`` for printed and derived claims; ``erratum`` when the
reproduced value matches ``corrected`` and not the printed ``value``, else ``fail``.
"""

from __future__ import annotations

import importlib
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from forceasm import ROOT

KINDS = ("printed", "derived", "erratum")
REQUIRED = ("id", "kind", "quantity", "source", "value", "unit", "atol", "compute")
CSV_COLUMNS = (
    "paper", "claim_id", "kind", "quantity", "source", "paper_value",
    "reproduced_value", "abs_error", "tolerance", "status",
)


class LedgerError(ValueError):
    """A malformed claims file."""


@dataclass(frozen=True)
class Claim:
    paper: str
    id: str
    kind: str
    quantity: str
    source: str
    value: Any
    unit: str
    atol: float
    compute: str
    rtol: float = 0.0
    corrected: Any = None
    test: str | None = None
    note: str = ""
    file: str = ""

    def tolerance_text(self) -> str:
        return f"{self.atol:g}" if not self.rtol else f"{self.atol:g}+{self.rtol:g}|x|"


@dataclass
class Result:
    claim: Claim
    reproduced: Any = None
    abs_error: float = math.nan
    status: str = "fail"
    error: str = ""
    seconds: float = 0.0
    extra: dict = field(default_factory=dict)

    def row(self) -> dict:
        c = self.claim
        return {
            "paper": c.paper,
            "claim_id": c.id,
            "kind": c.kind,
            "quantity": c.quantity,
            "source": c.source,
            "paper_value": format_value(c.value),
            "reproduced_value": format_value(self.reproduced) if self.error == "" else f"ERROR: {self.error}",
            "abs_error": f"{self.abs_error:.3g}",
            "tolerance": c.tolerance_text(),
            "status": self.status,
        }


def paper_info(paper: str) -> dict:
    with (ROOT / "papers" / paper / "claims.toml").open("rb") as fh:
        return tomllib.load(fh).get("paper", {})


def load_claims(paper: str) -> list[Claim]:
    """Parse and validate the ledger of one paper."""
    folder = ROOT / "papers" / paper
    files = [folder / "claims.toml"] + sorted(folder.glob("claims_*.toml"))
    claims: list[Claim] = []
    seen: dict[str, str] = {}
    for path in files:
        with path.open("rb") as fh:
            raw = tomllib.load(fh)
        for entry in raw.get("claim", []):
            where = f"{path.relative_to(ROOT)} claim {entry.get('id', '?')!r}"
            missing = [k for k in REQUIRED if k not in entry]
            if missing:
                raise LedgerError(f"{where}: missing {missing}")
            unknown = set(entry) - set(REQUIRED) - {"rtol", "corrected", "test", "note"}
            if unknown:
                raise LedgerError(f"{where}: unknown keys {sorted(unknown)}")
            if entry["kind"] not in KINDS:
                raise LedgerError(f"{where}: kind must be one of {KINDS}, got {entry['kind']!r}")
            if entry["kind"] == "erratum" and ("corrected" not in entry or "test" not in entry):
                raise LedgerError(f"{where}: an erratum needs 'corrected' and 'test'")
            if ":" not in entry["compute"]:
                raise LedgerError(f"{where}: compute must be 'module:function'")
            if entry["id"] in seen:
                raise LedgerError(f"{where}: id already used in {seen[entry['id']]}")
            seen[entry["id"]] = str(path.name)
            claims.append(Claim(paper=paper, file=path.name, **entry))
    return claims


def resolve(dotted: str):
    module, _, name = dotted.partition(":")
    obj = importlib.import_module(module)
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


def max_abs_error(reproduced, expected) -> float:
    """Largest elementwise |reproduced - expected|; inf if the shapes differ."""
    a = np.asarray(reproduced, dtype=float)
    b = np.asarray(expected, dtype=float)
    if a.shape != b.shape:
        return math.inf
    if a.size == 0:
        return 0.0
    diff = np.where(np.isnan(a) & np.isnan(b), 0.0, np.abs(a - b))
    return float(np.max(np.where(np.isnan(diff), np.inf, diff)))


def within(reproduced, expected, atol: float, rtol: float) -> bool:
    a = np.asarray(reproduced, dtype=float)
    b = np.asarray(expected, dtype=float)
    if a.shape != b.shape:
        return False
    return bool(np.all(np.abs(a - b) <= atol + rtol * np.abs(b)))


def evaluate(claim: Claim) -> Result:
    """Compute one claim and compare it with the source."""
    import time

    result = Result(claim)
    start = time.perf_counter()
    try:
        value = resolve(claim.compute)()
        result.reproduced = np.asarray(value).tolist() if not isinstance(value, (bool, int, float)) else value
    except Exception as exc:  # a crashing claim is a failing claim, with its reason shown
        result.error = f"{type(exc).__name__}: {exc}"
        result.seconds = time.perf_counter() - start
        return result
    result.seconds = time.perf_counter() - start
    result.abs_error = max_abs_error(result.reproduced, claim.value)
    if claim.kind == "erratum":
        matches_corrected = within(result.reproduced, claim.corrected, claim.atol, claim.rtol)
        matches_printed = within(result.reproduced, claim.value, claim.atol, claim.rtol)
        result.status = "erratum" if matches_corrected and not matches_printed else "fail"
    else:
        result.status = "pass" if within(result.reproduced, claim.value, claim.atol, claim.rtol) else "fail"
    return result


def format_value(value, digits: int = 7) -> str:
    """Compact, deterministic text for a scalar or nested list."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"

    def rounded(x):
        if isinstance(x, list):
            return [rounded(v) for v in x]
        if isinstance(x, (bool, np.bool_)):
            return bool(x)
        if isinstance(x, (int, float, np.floating, np.integer)):
            x = float(x)
            if not math.isfinite(x):
                return str(x)
            return float(f"{x:.{digits}g}")
        return x

    return json.dumps(rounded(np.asarray(value).tolist() if not isinstance(value, (list, int, float)) else value),
                      separators=(",", ":"), ensure_ascii=False)


def results_to_json(results: list[Result]) -> list[dict]:
    out = []
    for r in results:
        row = r.row()
        row["unit"] = r.claim.unit
        row["corrected"] = format_value(r.claim.corrected)
        row["note"] = r.claim.note
        row["test"] = r.claim.test or ""
        out.append(row)
    return out


def write_atomic(path: Path, text: str) -> None:
    """Write via a temporary file and rename, so an interrupted run leaves no half file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
