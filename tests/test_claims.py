"""The golden-value regression test: every claim of every ledger, evaluated."""

import ast
import re
from pathlib import Path

import numpy as np
import pytest

from forceasm import ROOT, ledger

CLAIMS = ledger.load_all()


@pytest.mark.parametrize("claim", CLAIMS, ids=[f"{c.paper}:{c.id}" for c in CLAIMS])
def test_claim(claim):
    result = ledger.evaluate(claim)
    if result.status == ledger.STALE:  # a committed sweep table that must be regenerated or extended
        pytest.skip(result.error)
    assert not result.error, result.error
    if claim.kind == "outcome":  # a simulated outcome may honestly fail to reproduce the source's word
        assert result.status in ("pass", ledger.NOT_REPRODUCED)
        return
    expected = "erratum" if claim.kind == "erratum" else "pass"
    assert result.status == expected, (
        f"{claim.quantity} ({claim.source}): reproduced {ledger.format_value(result.reproduced)}, "
        f"paper {ledger.format_value(claim.value)}, corrected {ledger.format_value(claim.corrected)}, "
        f"abs error {result.abs_error:.3g} > tol {claim.tolerance_text()}"
    )


ERRATA = [c for c in CLAIMS if c.kind == "erratum"]


@pytest.mark.parametrize("claim", ERRATA, ids=[f"{c.paper}:{c.id}" for c in ERRATA])
def test_erratum_names_an_existing_test(claim):
    path, _, name = claim.test.partition("::")
    file = ROOT / path
    assert file.is_file(), f"{claim.id}: test file {path} does not exist"
    tree = ast.parse(file.read_text())
    names = {n.name for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    assert name.split("::")[0].split("[")[0] in names, f"{claim.id}: {path} has no test {name}"


PRINTED = [c for c in CLAIMS if c.kind == "printed"]


@pytest.mark.parametrize("claim", PRINTED, ids=[f"{c.paper}:{c.id}" for c in PRINTED])
def test_printed_claim_follows_the_tolerance_rule(claim):
    """Every printed value is compared within half a unit of its last printed digit, unless the claim says why not.

    test_claim evaluates it under that tolerance; here: a claim that opts out states why and
    really needs more than the rule somewhere (otherwise the rule would do).
    """
    if claim.uses_rule:
        return
    assert claim.tolerance_why.strip(), claim.id
    stated = claim.atol + claim.rtol * abs(np.asarray(claim.value, dtype=float))
    assert np.any(stated > np.asarray(claim.printed_tol)), f"{claim.id}: the rule already allows {claim.printed_tol}"


def test_errata_follow_the_rule_and_name_real_causes():
    """An erratum's printed value lies outside the rule's tolerance of its corrected value; consequences chain to a cause."""
    by_id = {c.id: c for c in ERRATA}
    for c in ERRATA:
        assert not ledger.within(c.corrected, c.value, c.printed_tol), f"{c.id}: a rounding difference is no erratum"
        seen = {c.id}
        while c.origin == "consequence":
            c = by_id[c.follows]
            assert c.id not in seen, f"errata {sorted(seen)} follow each other in a circle"
            seen.add(c.id)


# --------------------------------------------------------------------------- coverage tables

#: Papers whose coverage table is knowingly below the target, with the work that closes it.
COVERAGE_PENDING: dict[str, str] = {}
COVERAGE_TARGET = 0.95


def coverage_rows(paper: str) -> list[tuple[int, str]]:
    """(number of statements, claim cell) of each row of the README's coverage table."""
    text = (ROOT / "papers" / paper / "README.md").read_text(encoding="utf-8")
    section = text.split("## Coverage", 1)[1].split("\n## ", 1)[0]
    rows = []
    for line in section.splitlines():
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]
        if len(cells) < 3 or not cells[0][:1].isdigit():
            continue
        first, _, last = cells[0].partition("–")
        rows.append((int(last or first) - int(first) + 1, cells[-1]))
    return rows


@pytest.mark.parametrize("paper", sorted({c.paper for c in CLAIMS}))
def test_coverage_table(paper):
    """Every claim a README's coverage table names exists; its stated count is right; it meets the target."""
    ids = {c.id for c in CLAIMS if c.paper == paper}
    rows = coverage_rows(paper)
    assert rows, f"papers/{paper}/README.md has no coverage table"
    covered = 0
    for count, cell in rows:
        if cell.startswith("not yet claimed"):
            continue
        named = re.findall(r"`([^`]+)`", cell)
        assert named, f"{paper}: a covered row names no claim: {cell!r}"
        missing = [n for n in named if n not in ids]
        assert not missing, f"{paper}: the coverage table names claims that do not exist: {missing}"
        covered += count
    total = sum(count for count, _ in rows)
    readme = (ROOT / "papers" / paper / "README.md").read_text(encoding="utf-8")
    assert f"Coverage: {covered} of {total} checkable statements" in readme, (paper, covered, total)
    if paper in COVERAGE_PENDING:
        assert covered / total < COVERAGE_TARGET, f"{paper} reached the target: drop it from COVERAGE_PENDING"
        pytest.xfail(f"{paper}: {covered}/{total} covered; pending {COVERAGE_PENDING[paper]}")
    assert covered / total >= COVERAGE_TARGET, (paper, covered, total)
