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


def test_success_rate_wilson_interval_and_bad_input():
    rate = ledger.SuccessRate(28, 30)
    low, high = rate.wilson()
    # Wilson 95 %: (k + z²/2 ± z sqrt(k(n-k)/n + z²/4)) / (n + z²), z = 1.959964
    z = 1.959963985
    centre, half = 28 + z**2 / 2, z * math.sqrt(28 * 2 / 30 + z**2 / 4)
    assert (low, high) == pytest.approx(((centre - half) / (30 + z**2), (centre + half) / (30 + z**2)), abs=1e-9)
    assert rate.wilson(0.99)[0] < low
    assert ledger.SuccessRate(30, 30).wilson()[1] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="0 <= k <= n"):
        ledger.SuccessRate(31, 30)
    with pytest.raises(ValueError, match="n >= 1"):
        ledger.SuccessRate(0, 0)
    with pytest.raises(TypeError, match="integer"):
        ledger.SuccessRate(2.0, 30)
    with pytest.raises(ValueError, match="confidence"):
        rate.wilson(95)


def _rate_claim(kind, **fields):
    return ledger.Claim(paper="p", id="i", kind=kind, quantity="q", source="s", compute="m:f", **fields)


@pytest.mark.parametrize("k, status", [(30, "pass"), (29, "pass"), (27, ledger.NOT_REPRODUCED), (0, ledger.NOT_REPRODUCED)])
def test_outcome_claim_passes_on_the_wilson_lower_bound(monkeypatch, k, status):
    # 29/30 has a Wilson lower end of 0.833 >= 0.8; 27/30 (90 %) only 0.744.
    monkeypatch.setattr(ledger, "resolve", lambda dotted: (lambda: ledger.SuccessRate(k, 30)))
    result = ledger.evaluate(_rate_claim("outcome"))
    assert result.status == status
    row = result.row()
    assert row["n"] == 30 and float(row["ci_low"]) == pytest.approx(ledger.SuccessRate(k, 30).wilson()[0], abs=1e-4)
    assert row["reproduced_value"] == ledger.format_value(k / 30)


def test_outcome_claim_needs_a_success_rate_on_enough_trials(monkeypatch):
    monkeypatch.setattr(ledger, "resolve", lambda dotted: (lambda: 1.0))
    assert "must return a SuccessRate" in ledger.evaluate(_rate_claim("outcome")).error
    monkeypatch.setattr(ledger, "resolve", lambda dotted: (lambda: ledger.SuccessRate(29, 29)))
    result = ledger.evaluate(_rate_claim("outcome"))
    assert result.status == "fail" and ">= 30 valid trials" in result.error


def test_derived_claim_compares_a_success_rate_with_its_value(monkeypatch):
    monkeypatch.setattr(ledger, "resolve", lambda dotted: (lambda: ledger.SuccessRate(45, 50)))
    assert ledger.evaluate(_rate_claim("derived", value=0.88, unit="-", atol=0.03)).status == "pass"
    assert ledger.evaluate(_rate_claim("derived", value=0.8, unit="-", atol=0.03)).status == "fail"
    row = ledger.evaluate(_rate_claim("derived", value=0.9, unit="-", atol=0.0)).row()
    assert (row["n"], row["ci_low"], row["ci_high"]) == (50, "0.7864", "0.9565")
    monkeypatch.setattr(ledger, "resolve", lambda dotted: (lambda: 0.9))
    plain = ledger.evaluate(_rate_claim("derived", value=0.9, unit="-", atol=0.0)).row()
    assert (plain["n"], plain["ci_low"], plain["ci_high"]) == ("", "", "")


def test_ledger_validates_outcome_fields(tmp_path, monkeypatch):
    paper = tmp_path / "papers" / "demo"
    paper.mkdir(parents=True)
    entry = 'id = "x"\nkind = "outcome"\nquantity = "q"\nsource = "§1"\ncompute = "math:pi"\n'
    (paper / "claims.toml").write_text("[[claim]]\n" + entry)
    monkeypatch.setattr(ledger, "ROOT", tmp_path)
    (claim,) = ledger.load_claims("demo")
    assert claim.kind == "outcome" and claim.value is None
    (paper / "claims.toml").write_text("[[claim]]\n" + entry + "value = 1.0\n")
    with pytest.raises(ledger.LedgerError, match="no value, unit or tolerance"):
        ledger.load_claims("demo")
    (paper / "claims.toml").write_text("[[claim]]\n" + entry.replace('compute = "math:pi"\n', ""))
    with pytest.raises(ledger.LedgerError, match="missing \\['compute'\\]"):
        ledger.load_claims("demo")


def test_report_shows_outcomes_and_counts_them(tmp_path, monkeypatch):
    from forceasm import report

    def row(kind, status, **extra):
        return {"claim_id": "c", "kind": kind, "quantity": "q", "source": "s", "paper_value": "",
                "reproduced_value": "0.9", "abs_error": "nan", "tolerance": "t", "status": status,
                "corrected": "", "note": "", "n": "", "ci_low": "", "ci_high": ""} | extra

    rows = [row("printed", "pass"), row("outcome", ledger.NOT_REPRODUCED, n=30, ci_low="0.7438", ci_high="0.9654")]
    papers = [{"paper": "demo", "info": {"title": "Demo"}, "claims": rows, "figures": []}]
    assert report.summary_line(papers) == "1 of 2 claims reproduced, 0 errata documented, 1 not reproduced"
    monkeypatch.setattr(report, "BUILD", tmp_path)
    report.write(papers)
    md = (tmp_path / "report.md").read_text()
    assert "| 27/30 = 0.9 [0.7438, 0.9654] |" in md and "1 of 2 claims reproduced or documented." in md
    assert "<tr class='not-reproduced'>" in (tmp_path / "report.html").read_text()
