"""The reproduction machinery itself: ledgers, data files, citation, environment."""

import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from forceasm import ROOT, data, ledger, registry


def test_every_ledger_parses_and_every_paper_is_present():
    assert registry.papers() == ["schimmels1992", "schimmels1994", "simunovic1979", "pham1979"]
    for paper in registry.papers():
        info = ledger.paper_info(paper)
        assert {"title", "authors", "venue", "year"} <= set(info), paper
        ledger.load_claims(paper)


def test_every_claim_callable_resolves():
    for paper in registry.papers():
        for claim in ledger.load_claims(paper):
            assert callable(ledger.resolve(claim.compute)), claim.id


def test_every_data_file_states_source_or_choice():
    files = data.all_files()
    for rel in files:
        data.records(rel)  # raises on an entry with neither or both


def test_ledger_rejects_a_malformed_claim(tmp_path, monkeypatch):
    paper = tmp_path / "papers" / "demo"
    paper.mkdir(parents=True)
    (paper / "claims.toml").write_text(textwrap.dedent("""
        [[claim]]
        id = "x"
        kind = "printed"
        quantity = "q"
        source = "Eq. 1"
        value = 1.0
        unit = "-"
        compute = "math:pi"
        """))
    monkeypatch.setattr(ledger, "ROOT", tmp_path)
    with pytest.raises(ledger.LedgerError, match="missing \\['atol'\\]"):
        ledger.load_claims("demo")


def test_evaluate_statuses(monkeypatch):
    monkeypatch.setattr(ledger, "resolve", lambda dotted: (lambda: math.tau))

    def make(kind, value, corrected=None):
        return ledger.Claim(paper="p", id="i", kind=kind, quantity="q", source="s", value=value, unit="-",
                            atol=1e-3, compute="math:tau", corrected=corrected, test="t::t")

    assert ledger.evaluate(make("printed", 6.2832)).status == "pass"
    assert ledger.evaluate(make("printed", 6.3)).status == "fail"
    assert ledger.evaluate(make("erratum", 3.0, corrected=math.tau)).status == "erratum"
    assert ledger.evaluate(make("erratum", math.tau, corrected=math.tau)).status == "fail"
    assert ledger.max_abs_error([1, 2], [1, 2, 3]) == math.inf


def test_format_value_is_deterministic():
    assert ledger.format_value(np.array([[1 / 3, 2.0]])) == "[[0.3333333,2.0]]"
    assert ledger.format_value(True) == "true"


def test_citation_cff_is_valid():
    from cffconvert.cli.create_citation import create_citation

    citation = create_citation(str(ROOT / "CITATION.cff"), None)
    citation.validate()  # raises on a schema violation
    refs = citation.cffobj["references"]
    assert len(refs) == 4
    assert "doi" not in str(refs).lower(), "add a DOI only after verifying it"


def test_drake_and_pinocchio_import_together():
    code = "import pydrake.all, pinocchio; print(pinocchio.__version__)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "4.1.0"


def test_forceasm_imports_without_drake():
    code = ("import sys, importlib, pkgutil, forceasm\n"
            "for m in pkgutil.iter_modules(forceasm.__path__):\n"
            "    if m.name != '__main__': importlib.import_module('forceasm.' + m.name)\n"
            "bad = [m for m in sys.modules if m.startswith(('pydrake', 'pinocchio'))]\n"
            "assert not bad, bad\n")
    subprocess.run([sys.executable, "-c", code], check=True)
