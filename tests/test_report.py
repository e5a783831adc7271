"""The report: provenance, summaries, claim -> code links, values at the printed precision,
figures in the source's order beside their claims, only the parameters a figure uses."""

import base64
import fnmatch
from decimal import Decimal

import pytest

import forceasm
from forceasm import ledger, registry, report

PNG = base64.b64decode("iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNkYPhfDwAChwGA60e6kgAAAABJRU5ErkJggg==")


def test_typed_formats_keep_the_printed_precision():
    D = Decimal
    assert ledger.typed_formats([[D("1.414"), D("-2.0")], [3, True]]) == [[".3f", ".1f"], ["d", "b"]]
    assert ledger.typed_formats(D("4.06e35")) == ".2e"
    with pytest.raises(TypeError, match="must be a number, bool or list"):
        ledger.typed_formats("1.0")


def test_numbers_print_at_their_precision_and_integers_as_integers():
    assert report.format_number(1.41421, ".3f") == "1.414"
    assert report.format_number(1992.0) == "1992" and report.format_number(3.0, "d") == "3"
    assert report.format_number(1e8) == "1e+08" and report.format_number(10**8) == "100000000"
    assert report.format_number(4.0601e35, ".2e") == "4.06e+35"
    assert report.format_number(float("nan"), ".3f") == "nan" and report.format_number(True, "b") == "true"
    assert ledger.format_value([3, 1992, 2.5]) == "[3,1992,2.5]"


def test_a_matrix_is_a_small_table_at_the_printed_precision():
    cell = report.value_html([[1.41421, -2.0], [0.0, 1.0]], [[".3f", ".1f"], [".1f", ".1f"]], "fallback")
    assert cell == ("<table class='m'><tr><td>1.414</td><td>-2.0</td></tr>"
                    "<tr><td>0.0</td><td>1.0</td></tr></table>")
    assert report.value_html([1.0, 2.25], None, "x") == "[1, 2.25]"
    assert report.value_html([[1.0] * 3] * 40, None, "[[1.0,...]]") == "[[1.0,...]]"  # too big: the text
    assert report.value_text([[1.0, 2.0], [3.0, 4.0]], [[".1f"] * 2] * 2, "x") == "[[1.0, 2.0]; [3.0, 4.0]]"


def _order(titles):
    return [f["title"].split(" —")[0] for f in report.figure_order([{"title": t} for t in titles])]


def test_figures_in_the_source_order_then_ours():
    assert _order(["EXTENSION: Drake paths (after Fig. 7)", "Fig. 10", "Fig. 2"]) == [
        "Fig. 2", "Fig. 10", "EXTENSION: Drake paths (after Fig. 7)"]
    assert _order(["Fig. B-4 / III-3", "Fig. II-12", "Fig. II-2", "Fig. E-1", "Efficiency (ours)"]) == [
        "Fig. II-2", "Fig. II-12", "Fig. B-4 / III-3", "Fig. E-1", "Efficiency (ours)"]
    assert _order(["Tilt limits (extension)", "Path (after Fig. 5.8)", "Fig. 6.10d", "Touch (after Fig. 3.12)"]) == [
        "Touch (after Fig. 3.12)", "Path (after Fig. 5.8)", "Fig. 6.10d", "Tilt limits (extension)"]
    assert report.figure_number("Fig. 6.10d — x") == "6.10d" and report.figure_number("B-27 — moment") is None


def test_claims_join_the_figure_they_cite_or_that_lists_them():
    figures = [{"id": "fig02", "title": "Fig. 2 — a", "claims": []},
               {"id": "drake-1", "title": "EXTENSION: b", "claims": ["EXT-sim-*"]}]
    rows = [{"claim_id": i, "source": s} for i, s in
            (("fig2-rank", "§III.A, Fig. 2 caption"), ("fig20", "Fig. 20"), ("EXT-sim-a", "ours"), ("VII-W", "§VII"))]
    groups, rest = report.group_claims(figures, rows)
    assert [(f["id"], [r["claim_id"] for r in mine]) for f, mine in groups] == [
        ("fig02", ["fig2-rank"]), ("drake-1", ["EXT-sim-a"])]
    assert [r["claim_id"] for r in rest] == ["fig20", "VII-W"]


def test_a_figure_shows_only_the_chosen_parameters_it_uses():
    used = report.chosen_parameters((("schimmels1992/fixture.toml", ("approach_rates", "fixel_points")),))
    everything = report.chosen_parameters((("schimmels1992/fixture.toml", None),))
    assert [c["name"] for c in used] == ["fixel_points"]   # approach_rates is transcribed, not chosen
    assert {"workpiece_vertices", "fixel_points", "fixel_normals"} <= {c["name"] for c in everything}
    with pytest.raises(ValueError, match="has no entries \\['nope'\\]"):
        report.chosen_parameters((("schimmels1992/fixture.toml", ("nope",)),))
    with pytest.raises(TypeError, match="data must be a dict"):
        registry.figure("x", title="t", caption="c", data="schimmels1992/fixture.toml")


def test_claim_code_location_points_at_the_function():
    path, line = ledger.code_location("forceasm.ledger:evaluate").split(":")
    assert path == "forceasm/ledger.py"
    assert (forceasm.ROOT / path).read_text().splitlines()[int(line) - 1].startswith("def evaluate(")
    assert ledger.code_location("forceasm.ledger:nope") == ""


def test_report_has_provenance_summaries_and_links(tmp_path, monkeypatch):
    monkeypatch.setattr(forceasm, "BUILD", tmp_path)
    (tmp_path / "figures").mkdir()
    (tmp_path / "figures" / "f.png").write_bytes(PNG)
    base = {"kind": "printed", "quantity": "q", "source": "Fig. 2", "tolerance": "t", "note": "", "n": "",
            "ci_low": "", "ci_high": "", "evidence": "confirmation", "origin": "", "follows": "", "test": "",
            "corrected": "", "corrected_raw": None, "corrected_formats": None, "abs_error": "0",
            "compute": "papers.demo.recipes:rank", "code": "papers/demo/recipes.py:12", "ledger": "papers/demo/claims.toml:3"}
    rows = [base | {"claim_id": "fig2-B", "paper_value": "[[1.414,-2.0]]", "value_raw": [[1.414, -2.0]],
                    "formats": [[".3f", ".1f"]], "reproduced_value": "[[1.4142136,-2.0]]",
                    "reproduced_raw": [[1.4142136, -2.0]], "status": "pass"},
            base | {"claim_id": "seed", "source": "§5", "kind": "derived", "paper_value": "1992",
                    "value_raw": 1992, "formats": "d", "reproduced_value": "1992", "reproduced_raw": 1992,
                    "status": "pass"},
            base | {"claim_id": "ERR-x", "kind": "erratum", "origin": "source", "source": "Eq. 20",
                    "paper_value": "-4.0", "value_raw": -4.0, "formats": ".1f", "corrected": "4.0",
                    "corrected_raw": 4.0, "corrected_formats": ".1f", "reproduced_value": "4.0001",
                    "reproduced_raw": 4.0001, "abs_error": "0.0001", "status": "erratum",
                    "test": "tests/test_demo.py::test_sign"}]
    chosen = [{"file": "demo/d.toml", "name": "grid", "value": "[[1.0,2.5]]", "unit": "-", "reason": "why"}]
    figure = {"id": "fig02", "title": "Fig. 2 — demo", "caption": "c", "png": "figures/f.png", "csv": [],
              "chosen": chosen, "links": {}, "claims": []}
    ours = figure | {"id": "ours-1", "title": "Extension on the same grid"}
    report.write([{"paper": "demo", "info": {"title": "Demo"}, "claims": rows, "figures": [ours, figure],
                   "source": {"commit": "0" * 40, "dirty": False}}])
    page = (tmp_path / "report.html").read_text()
    for text in ("requirements.lock sha256", "Drake", "Pinocchio", "MuJoCo", "CPUs", "date (UTC)",
                 "demo results</td><td>computed at " + "0" * 40,
                 "<td>1.414</td><td>-2.0</td>", "<td class='v'>1992</td>",
                 "code <code>papers.demo.recipes:rank</code> (papers/demo/recipes.py:12)",
                 "test <code>tests/test_demo.py::test_sign</code>", "-4.0 → 4.0", "<td>0.0001</td>",
                 "Claims this figure supports (1)", "Other claims (2)",
                 "<td>grid</td><td class='v'><table class='m'><tr><td>1</td><td>2.5</td></tr></table>",
                 "Chosen parameters: the same 1 as <a href='#demo-fig02'>Fig. 2</a>.", "<td>source (errors of the authors)</td><td>1</td>"):
        assert text in page, text
    assert page.index("id='demo-fig02'") < page.index("id='fig2-B'") < page.index("id='demo-ours-1'") < page.index("id='seed'")
    md = (tmp_path / "report.md").read_text()
    assert "| fig2-B |" in md and "[[1.414, -2.0]]" in md


@pytest.mark.parametrize("paper", registry.papers())
def test_figure_declarations_name_real_entries_and_claims(paper):
    ids = [c.id for c in ledger.load_claims(paper)]
    for recipe in registry.load_figures(paper):
        report.chosen_parameters(recipe.uses)  # raises on a name its file lacks
        for pattern in recipe.claims:
            assert any(fnmatch.fnmatchcase(i, pattern) for i in ids), f"{recipe.id}: no claim {pattern!r}"
