"""The golden-value regression test: every claim of every ledger, evaluated."""

import ast
import re
from pathlib import Path

import numpy as np
import pytest

from forceasm import ROOT, ledger

CLAIMS = ledger.load_all()

#: The committed result of every outcome claim: (k, n, status) from its table. A simulated outcome may honestly
#: fail to reproduce the source's word, but the test pins which verdict the committed table gives; regenerating
#: a table means updating its row here (and saying why in the commit).
OUTCOME_PINS = {
    ("simunovic1979", "unimate-mating-drake-fit-test"): (660, 660, "pass"),
    ("simunovic1979", "unimate-mating-tip-nominal"): (103, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-tip-ekf"): (151, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-tip-ekf-centre"): (144, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-tip-drift"): (162, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-tip-drift-centre"): (159, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-root-nominal"): (104, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-root-ekf"): (151, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-root-ekf-centre"): (144, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-root-drift"): (162, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-root-drift-centre"): (159, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-rigid-drift-centre"): (132, 200, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-mating-tip-prediction"): (811, 828, "pass"),
    ("simunovic1979", "unimate-mating-root-prediction"): (810, 828, "pass"),
    ("simunovic1979", "unimate-information-rigid-agreement"): (219, 220, "pass"),
    ("simunovic1979", "unimate-information-tip-agreement"): (51, 60, ledger.NOT_REPRODUCED),
    ("simunovic1979", "unimate-information-root-agreement"): (51, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "INS-drill-press-tilt"): (352, 720, ledger.NOT_REPRODUCED),
    ("pham1979", "INS-unimate-repeat"): (8, 30, ledger.NOT_REPRODUCED),
    ("pham1979", "INS-unimate-1.0"): (30, 30, "pass"),
    ("pham1979", "INS-unimate-pistons"): (30, 30, "pass"),
    ("pham1979", "INS-twin-pegs"): (30, 30, "pass"),
    ("pham1979", "INS-region-prior"): (23, 110, ledger.NOT_REPRODUCED),
    ("pham1979", "INS-region-towards"): (16, 53, ledger.NOT_REPRODUCED),
    ("pham1979", "INS-region-away"): (7, 57, ledger.NOT_REPRODUCED),
    ("pham1979", "INS-region-small"): (13, 32, ledger.NOT_REPRODUCED),
    ("pham1979", "INS-region-unimate-positional"): (99, 99, "pass"),
    ("pham1979", "INS-region-unimate-tilted"): (61, 99, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-plate"): (32, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-plate-nominal"): (41, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-plate-tilt-2"): (49, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-plate-tilt-2-nominal"): (47, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-plate-tilt-1p75"): (53, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-plate-tilt-1p75-nominal"): (50, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-plate-tilt-1p5"): (60, 60, "pass"),
    ("pham1979", "EXT-wrist-design-plate-tilt-1p5-nominal"): (53, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-plate-tilt-1"): (60, 60, "pass"),
    ("pham1979", "EXT-wrist-design-plate-tilt-1-nominal"): (57, 60, "pass"),
    ("pham1979", "EXT-wrist-design-small"): (58, 60, "pass"),
    ("pham1979", "EXT-wrist-design-small-nominal"): (46, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-small-commercial"): (43, 60, ledger.NOT_REPRODUCED),
    ("pham1979", "EXT-wrist-design-pin"): (59, 60, "pass"),
    ("pham1979", "EXT-wrist-design-pin-nominal"): (58, 60, "pass"),
    ("pham1979", "EXT-wrist-design-pin-commercial"): (17, 60, ledger.NOT_REPRODUCED),
}


@pytest.mark.parametrize("claim", CLAIMS, ids=[f"{c.paper}:{c.id}" for c in CLAIMS])
def test_claim(claim):
    result = ledger.evaluate(claim)
    if result.status == ledger.STALE:  # a committed sweep table that must be regenerated or extended
        pytest.skip(result.error)
    assert not result.error, result.error
    if claim.kind == "outcome":
        pinned = OUTCOME_PINS.get((claim.paper, claim.id))
        assert pinned is not None, f"outcome claim {claim.paper}:{claim.id} has no committed (k, n, status) in OUTCOME_PINS"
        assert result.rate is not None, f"{claim.id}: an outcome claim must return a SuccessRate"
        assert (result.rate.k, result.rate.n, result.status) == pinned, (
            f"{claim.id}: committed {pinned}, evaluated {(result.rate.k, result.rate.n, result.status)}")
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


# --------------------------------------------------------------------------- statements and coverage

#: Share of each work's checkable statements a confirmation must cover.
COVERAGE_TARGET = 0.95
PAPERS = sorted({c.paper for c in CLAIMS})
#: Checkable statements knowingly without a confirmation (each says why in its ``unconfirmed`` field):
#: pinned, so the shortfall can only shrink. A work below the target must list every one of them.
SHORTFALL = {
    "simunovic1979": {"sim.fig.II-1", "sim.C.eq1-3", "sim.fig.II-10", "sim.II.5.small-noise", "sim.B.eq15",
                      "sim.F.RCSV6"},
    "pham1979": {"pham.3.2.couple"},
}


@pytest.mark.parametrize("paper", PAPERS)
def test_coverage_table_is_generated(paper):
    """The README's coverage table is the one generated from statements.toml and the claims, not typed."""
    path, committed, generated = ledger.readme_with_coverage(paper)
    assert committed == generated, f"{path} is stale: run `python -m forceasm coverage --write`"


@pytest.mark.parametrize("paper", PAPERS)
def test_coverage_by_confirmation_meets_the_target(paper):
    """At least 95 % of the work's checkable statements are covered by a confirmation."""
    cov = ledger.coverage(paper)
    missing = {sid for sid, why in cov.uncovered if not why.startswith("not checkable")}
    assert missing == SHORTFALL.get(paper, set()), f"{paper}: shortfall {sorted(missing)} is not the pinned one"
    statements = {s.id: s for s in cov.statements}
    assert all(statements[sid].unconfirmed for sid in missing), "a statement without a confirmation says why"
    if paper not in SHORTFALL:
        assert cov.fraction_confirmed >= COVERAGE_TARGET, cov.text()


def test_statement_ids_are_unique_across_works_and_say_which():
    prefixes = {"schimmels1992": "s92.", "schimmels1994": "s94.", "simunovic1979": "sim.", "pham1979": "pham."}
    seen = {}
    for paper in PAPERS:
        for s in ledger.load_statements(paper):
            assert s.id.startswith(prefixes[paper]), (paper, s.id)
            assert s.id not in seen, (s.id, seen.get(s.id))
            seen[s.id] = paper
            assert not re.search(r"\bL\d+|\bline \d+|\.txt", s.where), f"{s.id}: a location is a section, never a file line"


def test_every_claim_of_the_source_covers_a_statement():
    """A claim about the source names what it checks; only extensions (not statements of the source) cover none."""
    bare = [c.id for c in CLAIMS if not c.covers and not c.id.startswith("EXT-")
            and not c.quantity.startswith(("EXTENSION", "[EXTENSION"))]
    assert not bare, bare


def test_unknown_statement_id_is_refused():
    import dataclasses

    claim = next(c for c in CLAIMS if c.paper == "schimmels1992" and c.covers)
    bad = dataclasses.replace(claim, covers=("s92.no-such-statement",))
    with pytest.raises(ledger.LedgerError, match=rf"claims.toml.*{claim.id}.*s92.no-such-statement"):
        ledger.coverage("schimmels1992", claims=[bad])


def test_a_consistency_claim_names_its_basis(tmp_path, monkeypatch):
    """The loader refuses a consistency claim without a basis and a confirmation with one."""
    entry = {"id": "x", "kind": "outcome", "evidence": "consistency", "quantity": "q", "source": "s", "compute": "m:f"}
    with pytest.raises(ledger.LedgerError, match="basis"):
        ledger._check_entry(entry, "here")
    ledger._check_entry(entry | {"basis": "read-back"}, "here")
    with pytest.raises(ledger.LedgerError, match="basis"):
        ledger._check_entry(entry | {"evidence": "confirmation", "basis": "fitted"}, "here")


@pytest.mark.parametrize("paper", PAPERS)
def test_report_lists_every_statement_without_a_confirmation(paper):
    from forceasm import report

    html_lines, md_lines = report.coverage_section(paper)
    cov = ledger.coverage(paper)
    page, text = "\n".join(html_lines), "\n".join(md_lines)
    assert cov.text() in page and cov.text() in text
    for sid, why in cov.uncovered:
        assert sid in page and sid in text, sid


def test_outcome_pins_name_existing_outcome_claims():
    outcome = {(c.paper, c.id) for c in CLAIMS if c.kind == "outcome"}
    assert set(OUTCOME_PINS) <= outcome, sorted(set(OUTCOME_PINS) - outcome)
