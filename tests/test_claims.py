"""The golden-value regression test: every claim of every ledger, evaluated."""

import ast
from pathlib import Path

import pytest

from forceasm import ROOT, ledger, registry

CLAIMS = [c for p in registry.papers() for c in ledger.load_claims(p)]


@pytest.mark.parametrize("claim", CLAIMS, ids=[f"{c.paper}:{c.id}" for c in CLAIMS])
def test_claim(claim):
    result = ledger.evaluate(claim)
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
