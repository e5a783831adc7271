"""The claim ledger: every number a source prints, every reference value derived
from its data, and every error found in it, each with the callable that computes it.

A paper's ledger is ``papers/<key>/claims.toml`` plus any topic files
``papers/<key>/claims_*.toml`` (ids unique across them). ``claims.toml`` opens
with a ``[paper]`` table (title, authors, year, venue). Each claim::

    [[claim]]
    id = "VII-Bv"                        # unique within the paper
    kind = "printed"                     # printed | derived | erratum | outcome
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

Success rates. A compute callable may return a :class:`SuccessRate` (``k`` successes
in ``n`` valid trials). A ``derived`` (or ``printed``) claim then compares the rate
``k/n`` with ``value`` within ``atol``. A claim of kind ``outcome`` is a statement that
something succeeds for which the source prints no rate ("consistently inserting")::

    [[claim]]
    id = "INS-drill-press-tilt"
    kind = "outcome"                     # no value, unit or atol
    quantity = "simulated insertions from the drill-press misalignments"
    source = "§6.4"
    compute = "papers.pham1979.recipes_insertion:drill_press_success"   # returns a SuccessRate
    note = "what 'success' means here"

Its status is ``pass`` when the lower end of the 95 % Wilson interval of k/n is at
least ``OUTCOME_LOWER_BOUND`` (0.8) and ``not reproduced`` otherwise; a rate needs at
least ``MIN_TRIALS`` (30) valid trials, fewer is ``fail``. ``not reproduced`` is a
finding, not a breakage: it is shown in the report and summary line, and
``claims --check`` does not fail on it. For every claim whose callable returns a
SuccessRate, ``build/claims.csv`` fills the columns ``n``, ``ci_low`` and ``ci_high``.
"""

from __future__ import annotations

import importlib
import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from forceasm import ROOT

KINDS = ("printed", "derived", "erratum", "outcome")
REQUIRED = ("id", "kind", "quantity", "source", "value", "unit", "atol", "compute")
REQUIRED_OUTCOME = ("id", "kind", "quantity", "source", "compute")
OPTIONAL = ("rtol", "corrected", "test", "note")
CSV_COLUMNS = (
    "paper", "claim_id", "kind", "quantity", "source", "paper_value",
    "reproduced_value", "abs_error", "tolerance", "status", "n", "ci_low", "ci_high",
)
OUTCOME_LOWER_BOUND = 0.8  # an outcome claim passes when the Wilson interval's lower end reaches this
MIN_TRIALS = 30            # valid trials a reported success rate must rest on
NOT_REPRODUCED = "not reproduced"


class LedgerError(ValueError):
    """A malformed claims file."""


@dataclass(frozen=True)
class SuccessRate:
    """``k`` successes in ``n`` valid trials.

    >>> r = SuccessRate(28, 30)
    >>> round(r.rate, 4), [round(x, 4) for x in r.wilson()]
    (0.9333, [0.7868, 0.9815])
    """

    k: int
    n: int

    def __post_init__(self):
        for name in ("k", "n"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise TypeError(f"SuccessRate.{name} must be an integer, got {type(value).__name__}")
        if self.n < 1:
            raise ValueError(f"SuccessRate needs n >= 1 valid trials, got n = {self.n}")
        if not 0 <= self.k <= self.n:
            raise ValueError(f"SuccessRate needs 0 <= k <= n, got k = {self.k}, n = {self.n}")

    @property
    def rate(self) -> float:
        return self.k / self.n

    def wilson(self, confidence: float = 0.95) -> tuple[float, float]:
        """The Wilson score interval ``(low, high)`` of ``k/n`` at ``confidence``."""
        from scipy.stats import binomtest

        if not 0 < confidence < 1:
            raise ValueError(f"confidence must lie in (0, 1), got {confidence}")
        ci = binomtest(int(self.k), int(self.n)).proportion_ci(confidence_level=confidence, method="wilson")
        return float(ci.low), float(ci.high)

    def __str__(self) -> str:
        low, high = self.wilson()
        return f"{self.k}/{self.n} (95 % Wilson {low:.3f}–{high:.3f})"


@dataclass(frozen=True)
class Claim:
    paper: str
    id: str
    kind: str
    quantity: str
    source: str
    compute: str
    value: Any = None
    unit: str = "-"
    atol: float = 0.0
    rtol: float = 0.0
    corrected: Any = None
    test: str | None = None
    note: str = ""
    file: str = ""

    def tolerance_text(self) -> str:
        if self.kind == "outcome":
            return f"Wilson low >= {OUTCOME_LOWER_BOUND:g}"
        return f"{self.atol:g}" if not self.rtol else f"{self.atol:g}+{self.rtol:g}|x|"


@dataclass
class Result:
    claim: Claim
    reproduced: Any = None
    abs_error: float = math.nan
    status: str = "fail"
    error: str = ""
    seconds: float = 0.0
    rate: SuccessRate | None = None

    def row(self) -> dict:
        c = self.claim
        low, high = self.rate.wilson() if self.rate else ("", "")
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
            "n": self.rate.n if self.rate else "",
            "ci_low": f"{low:.4f}" if self.rate else "",
            "ci_high": f"{high:.4f}" if self.rate else "",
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
            if entry.get("kind") not in KINDS:
                raise LedgerError(f"{where}: kind must be one of {KINDS}, got {entry.get('kind')!r}")
            required = REQUIRED_OUTCOME if entry["kind"] == "outcome" else REQUIRED
            missing = [k for k in required if k not in entry]
            if missing:
                raise LedgerError(f"{where}: missing {missing}")
            allowed = set(required) | set(OPTIONAL)
            if entry["kind"] == "outcome":
                allowed -= {"rtol", "corrected", "test"}
            unknown = set(entry) - allowed
            if unknown:
                raise LedgerError(f"{where}: unknown keys {sorted(unknown)}"
                                  + (" (an outcome claim has no value, unit or tolerance)" if entry["kind"] == "outcome" else ""))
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
        if isinstance(value, SuccessRate):
            result.rate, value = value, value.rate
        elif claim.kind == "outcome":
            raise TypeError(f"an outcome claim's callable must return a SuccessRate, got {type(value).__name__}")
        result.reproduced = np.asarray(value).tolist() if not isinstance(value, (bool, int, float)) else value
    except Exception as exc:  # a crashing claim is a failing claim, with its reason shown
        result.error = f"{type(exc).__name__}: {exc}"
        result.seconds = time.perf_counter() - start
        return result
    result.seconds = time.perf_counter() - start
    if result.rate is not None and result.rate.n < MIN_TRIALS:
        result.error = f"a success rate needs >= {MIN_TRIALS} valid trials, got {result.rate}"
        return result
    if claim.kind == "outcome":
        result.status = "pass" if result.rate.wilson()[0] >= OUTCOME_LOWER_BOUND else NOT_REPRODUCED
        return result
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
