"""The command lines: unknown ids refused with status 2, ``--help`` everywhere, ``--build-dir``."""

import json
import re
import subprocess
import sys

import pytest

import forceasm
from forceasm import ROOT, cli, registry


@pytest.fixture
def restore_build(monkeypatch):
    """``main`` points forceasm.BUILD at ``--build-dir``; put it back after the test."""
    monkeypatch.setattr(forceasm, "BUILD", forceasm.BUILD)


def _usage_error(capsys, argv) -> str:
    with pytest.raises(SystemExit) as exit_:
        cli.main(argv)
    assert exit_.value.code == 2
    return capsys.readouterr().err


def test_unknown_paper_exits_2_listing_the_papers(capsys, restore_build):
    for command in ("claims", "reproduce"):
        err = _usage_error(capsys, [command, "--paper", "nope"])
        assert "invalid choice: 'nope'" in err and all(p in err for p in registry.papers())


def test_unknown_figure_or_claim_id_exits_2_listing_the_ids(capsys, restore_build):
    err = _usage_error(capsys, ["reproduce", "--paper", "schimmels1992", "--only", "fig2"])
    assert "no claim or figure id 'fig2'" in err
    assert re.search(r"schimmels1992 figures: [^:]*\bfig02\b", err) and "VII-Bv" in err
    # one bad id among good ones is still refused, before anything runs
    err = _usage_error(capsys, ["reproduce", "--paper", "schimmels1992", "--only", "fig02,ERR-eq20-sign,nope-*"])
    assert "'nope-*'" in err and "fig02" not in err.split("valid ids")[0]


def test_only_selects_exact_ids_and_patterns():
    assert cli._selected("fig02", ["fig02"]) and not cli._selected("fig02", ["fig2"])
    assert cli._selected("ins-7", ["fig01", "ins-*"]) and cli._selected("x", None)


def test_build_dir_takes_the_figures_and_the_report(tmp_path, restore_build, capsys):
    assert cli.main(["reproduce", "--paper", "schimmels1994", "--only", "fig2", "--build-dir", str(tmp_path)]) == 0
    assert (tmp_path / "figures" / "schimmels1994" / "fig2.png").is_file()
    assert (tmp_path / "data" / "schimmels1994").is_dir()
    for paper in registry.papers():
        (tmp_path / "papers").mkdir(exist_ok=True)
        (tmp_path / "papers" / f"{paper}.json").write_text(json.dumps(
            {"paper": paper, "info": {"title": paper}, "claims": [], "figures": []}))
    assert cli.main(["report", "--build-dir", str(tmp_path)]) == 0
    assert {"claims.csv", "report.md", "report.html"} <= {p.name for p in tmp_path.iterdir()}
    assert cli.main(["claims", "--check", "--build-dir", str(tmp_path)]) == 0
    assert cli.main(["claims", "--build-dir", str(tmp_path / "empty")]) == 2
    assert "claims.csv is missing" in capsys.readouterr().err


def _entry_points() -> list[str]:
    """Every module of the repository with an ``if __name__ == "__main__":`` block."""
    modules = []
    for folder in ("forceasm", "papers", "benchmarks"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            if re.search(r"^if __name__ == .__main__.:", path.read_text(encoding="utf-8"), re.M) or path.name == "__main__.py":
                parts = path.relative_to(ROOT).with_suffix("").parts
                modules.append(".".join(parts[:-1] if parts[-1] == "__main__" else parts))
    return modules


def test_every_entry_point_answers_help_without_running():
    modules = _entry_points()
    assert {"forceasm", "forceasm.worktable", "forceasm.sims.worktable", "papers.pham1979.theory_table"} <= set(modules)
    # One interpreter runs each module as __main__ with --help; one that starts its work instead
    # shows up as a missing "usage:" (or as the timeout).
    script = """
import contextlib, io, runpy, sys, warnings
warnings.simplefilter("ignore", RuntimeWarning)   # runpy: module already imported by another entry point
for module in sys.argv[1:]:
    sys.argv = [module, "--help"]
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out):
            runpy.run_module(module, run_name="__main__", alter_sys=True)
        code = "returned"
    except SystemExit as exc:
        code = exc.code
    print(module, code, out.getvalue().startswith("usage:"), flush=True)
"""
    run = subprocess.run([sys.executable, "-c", script, *modules], capture_output=True, text=True, timeout=120, cwd=ROOT)
    lines = dict(line.split(" ", 1) for line in run.stdout.splitlines())
    assert {m: lines.get(m) for m in modules} == {m: "0 True" for m in modules}, run.stderr[-2000:]
