"""Figures to files, and the report (``build/report.md``, ``build/report.html``).

The HTML report embeds every PNG as a data URI, so it opens offline.
"""

from __future__ import annotations

import base64
import html
import io
from pathlib import Path

import forceasm
from forceasm import ROOT, data, ledger
from forceasm.registry import FigureRecipe

STYLE = Path(__file__).with_name("style.mplstyle")


def use_style() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.style.use(str(STYLE))


def _save_figure(fig, path: Path, fmt: str) -> None:
    metadata = {"Date": None} if fmt == "svg" else {"Software": None}
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, metadata=metadata)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(buf.getvalue())
    tmp.replace(path)


def chosen_parameters(uses: tuple[tuple[str, tuple[str, ...] | None], ...]) -> list[dict]:
    """The chosen entries among the data a figure uses (``FigureRecipe.uses``): every chosen
    entry of a file given alone, else the chosen ones among the names given, in their order."""
    rows = []
    for rel, names in uses:
        recs = data.records(rel)
        unknown = [n for n in names or () if n not in recs]
        if unknown:
            raise ValueError(f"{rel} has no entries {unknown}; it has {sorted(recs)}")
        for name in names if names is not None else recs:
            entry = recs[name]
            if "chosen" in entry:
                rows.append({"file": rel, "name": name, "value": ledger.format_value(entry["value"], 6),
                             "unit": entry.get("unit", ""), "reason": entry["chosen"]})
    return rows


def render_figure(recipe: FigureRecipe) -> dict:
    """Run a recipe, write PNG, SVG and CSV tables, and describe them for the report."""
    use_style()
    import matplotlib.pyplot as plt
    import numpy as np

    np.random.seed(0)  # recipes must seed their own generators; this guards the global one
    fig, tables, *extra = recipe.func()
    # An optional third item, {label: path under build/}, lists files the figure links to (replays).
    links = {label: str(Path(path).resolve().relative_to(forceasm.BUILD.resolve())) for label, path in (extra[0] if extra else {}).items()}
    if hasattr(tables, "to_csv"):
        tables = {"": tables}
    fig_dir = forceasm.BUILD / "figures" / recipe.paper
    _save_figure(fig, fig_dir / f"{recipe.id}.png", "png")
    _save_figure(fig, fig_dir / f"{recipe.id}.svg", "svg")
    plt.close(fig)
    csvs = []
    for name, frame in tables.items():
        path = forceasm.BUILD / "data" / recipe.paper / (f"{recipe.id}_{name}.csv" if name else f"{recipe.id}.csv")
        ledger.write_atomic(path, frame.to_csv(index=False, float_format="%.10g"))
        csvs.append(str(path.relative_to(forceasm.BUILD)))
    return {"id": recipe.id, "title": recipe.title, "caption": recipe.caption,
            "png": str((fig_dir / f"{recipe.id}.png").relative_to(forceasm.BUILD)),
            "svg": str((fig_dir / f"{recipe.id}.svg").relative_to(forceasm.BUILD)),
            "csv": csvs, "chosen": chosen_parameters(recipe.uses), "links": links, "claims": list(recipe.claims)}


def _counts(rows: list[dict]) -> dict:
    """Claims reproduced (confirmations apart from consistency checks) and errata by origin."""
    passed = [r for r in rows if r["status"] == "pass"]
    errata = [r for r in rows if r["status"] == "erratum"]
    return {
        "reproduced": len(passed),
        "total": sum(r["kind"] != "erratum" for r in rows),
        "confirmation": sum(r.get("evidence") == "confirmation" for r in passed),
        "consistency": sum(r.get("evidence") == "consistency" for r in passed),
        "not_reproduced": sum(r["status"] == ledger.NOT_REPRODUCED for r in rows),
        "stale": sum(r["status"] == ledger.STALE for r in rows),
        "errata": len(errata),
        **{origin: sum(r.get("origin") == origin for r in errata) for origin in ledger.ORIGINS},
        "failing": sum(r["status"] == "fail" for r in rows),
    }


def count_text(rows: list[dict]) -> str:
    """E.g. '250 of 265 claims reproduced (221 confirmations, 29 consistency checks), 36 errata documented
    (24 source errors, 9 OCR repairs, 3 consequences)'."""
    n = _counts(rows)
    line = (f"{n['reproduced']} of {n['total']} claims reproduced ({n['confirmation']} confirmations, "
            f"{n['consistency']} consistency checks)")
    if n["not_reproduced"]:
        line += f", {n['not_reproduced']} not reproduced"
    if n["stale"]:
        line += f", {n['stale']} stale (regenerate their sweep tables)"
    line += (f", {n['errata']} errata documented ({n['source']} source errors, {n['ocr']} OCR repairs, "
             f"{n['consequence']} consequences)")
    return line + (f", {n['failing']} FAILING" if n["failing"] else "")


def summary_line(papers: list[dict]) -> str:
    return count_text([r for p in papers for r in p["claims"]])


def _kind_text(row: dict) -> str:
    """Kind with its evidence (consistency checks marked) and an erratum's origin."""
    if row["kind"] == "erratum":
        origin = row.get("origin", "")
        return f"erratum ({origin} of {row['follows']})" if origin == "consequence" else f"erratum ({origin})"
    return row["kind"] + (" · consistency" if row.get("evidence") == "consistency" else "")


# --------------------------------------------------------------------------- #
# provenance
# --------------------------------------------------------------------------- #

#: Distributions whose versions the report header states (import name in the label).
VERSIONED = (("numpy", "numpy"), ("scipy", "scipy"), ("Drake", "drake"), ("Pinocchio", "pin"), ("MuJoCo", "mujoco"))


def _git(*args: str) -> str | None:
    import subprocess

    try:
        run = subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return run.stdout.strip() if run.returncode == 0 else None


def source_state() -> dict:
    """The commit of the checkout and whether its tree differs from it (tracked or untracked files)."""
    commit = _git("rev-parse", "HEAD")
    status = _git("status", "--porcelain")
    return {"commit": commit or "unknown (not a git checkout)", "dirty": bool(status) if status is not None else None}


def provenance() -> dict:
    """What the report was made from and on: source state, lock-file hash, versions, date, CPUs."""
    import datetime
    import hashlib
    import os
    import platform
    from importlib import metadata

    def version(dist: str) -> str:
        try:
            return metadata.version(dist)
        except metadata.PackageNotFoundError:
            return "not installed"

    lock = ROOT / "requirements.lock"
    return source_state() | {
        "requirements.lock sha256": hashlib.sha256(lock.read_bytes()).hexdigest() if lock.is_file() else "missing",
        "Python": platform.python_version(),
        **{label: version(dist) for label, dist in VERSIONED},
        "date (UTC)": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M"),
        "CPUs": os.cpu_count(),
    }


def _provenance_rows(prov: dict, papers: list[dict]) -> list[tuple[str, str]]:
    state = "dirty: the tree differs from it" if prov["dirty"] else "clean" if prov["dirty"] is False else "unknown"
    rows = [("commit", f"{prov['commit']} ({state})")]
    rows += [(k, str(v)) for k, v in prov.items() if k not in ("commit", "dirty")]
    for p in papers:  # results computed from another source state than the report's
        made = p.get("source")
        if made and (made["commit"], made["dirty"]) != (prov["commit"], prov["dirty"]):
            rows.append((f"{p['paper']} results", f"computed at {made['commit']}" + (" (dirty)" if made["dirty"] else "")))
    return rows


# --------------------------------------------------------------------------- #
# values
# --------------------------------------------------------------------------- #

def format_number(x, spec: str | None = None) -> str:
    """One number as text: ``spec`` from :func:`forceasm.ledger.typed_formats` (the printed
    precision), else integers as integers and floats to 4 significant digits.

    >>> format_number(0.4702, ".3f"), format_number(3.0, "d"), format_number(1992), format_number(2 / 3)
    ('0.470', '3', '1992', '0.6667')
    """
    import math

    if x is None:
        return ""
    if isinstance(x, str):
        return x
    if isinstance(x, bool) or spec == "b" and x in (0, 1):
        return "true" if x else "false"
    if isinstance(x, int) and spec in (None, "d"):
        return str(x)
    x = float(x)
    if not math.isfinite(x):
        return str(x)
    if spec == "d" or spec is None:
        return str(int(x)) if x.is_integer() and abs(x) < 1e6 else f"{x:.4g}"
    return format(x, spec)


def _formats_like(value, formats):
    """``formats`` if it has the nesting of ``value``, else None (the defaults)."""
    if isinstance(value, list):
        if isinstance(formats, list) and len(formats) == len(value):
            return [_formats_like(v, f) for v, f in zip(value, formats)]
        return [_formats_like(v, None) for v in value]
    return formats if isinstance(formats, str) else None


def _is_matrix(value) -> bool:
    return (isinstance(value, list) and 0 < len(value) <= 12 and all(isinstance(r, list) for r in value)
            and len({len(r) for r in value}) == 1 and 0 < len(value[0]) <= 12
            and all(not isinstance(x, (list, dict)) for r in value for x in r))


def value_html(raw, formats, fallback: str) -> str:
    """A scalar, a short vector as ``[a, b]`` or a matrix as a small table, at ``formats``;
    anything else (or no raw value) as the shortened ``fallback`` text."""
    if raw is None or isinstance(raw, dict):
        return html.escape(_short(fallback))
    fmts = _formats_like(raw, formats)
    if _is_matrix(raw):
        return "<table class='m'>" + "".join(
            "<tr>" + "".join(f"<td>{format_number(x, f)}</td>" for x, f in zip(row, frow)) + "</tr>"
            for row, frow in zip(raw, fmts)) + "</table>"
    if isinstance(raw, list):
        if len(raw) <= 24 and all(not isinstance(x, (list, dict)) for x in raw):
            return "[" + ", ".join(format_number(x, f) for x, f in zip(raw, fmts)) + "]"
        return html.escape(_short(fallback))
    return html.escape(format_number(raw, fmts))


def value_text(raw, formats, fallback: str) -> str:
    """The same for Markdown: one line, matrices as ``[[a, b]; [c, d]]``."""
    if raw is None or isinstance(raw, dict):
        return _short(fallback)
    fmts = _formats_like(raw, formats)

    def text(x, f):
        if isinstance(x, list):
            inner = [text(v, g) for v, g in zip(x, f)]
            return "[" + ("; " if x and isinstance(x[0], list) else ", ").join(inner) + "]"
        return format_number(x, f)

    return _short(text(raw, fmts))


def _printed_formats(row: dict, key: str = "formats"):
    """A printed value's precision (for it and ours); a derived claim's reference was not
    printed, so both sides take the defaults of :func:`format_number`."""
    return row.get(key) if row["kind"] in ("printed", "erratum") else None


def _cells(row: dict, render) -> tuple[str, str]:
    """(paper, reproduced) cells through ``render`` (:func:`value_html` or :func:`value_text`)."""
    if "value_raw" not in row:  # results written before the raw values were kept
        paper = f"{row['paper_value']} → {row['corrected']}" if row["kind"] == "erratum" else row["paper_value"]
        return render(None, None, paper), render(None, None, _reproduced_value(row))
    if row["kind"] == "outcome":
        paper = render(None, None, "success")
    else:
        paper = render(row["value_raw"], _printed_formats(row), row["paper_value"])
    if row["kind"] == "erratum":
        paper += " → " + render(row["corrected_raw"], row.get("corrected_formats"), row["corrected"])
    if row.get("n") or row["reproduced_value"].startswith("ERROR"):
        return paper, render(None, None, _reproduced_value(row))
    ours = _printed_formats(row, "corrected_formats" if row["kind"] == "erratum" else "formats")
    return paper, render(row["reproduced_raw"], ours, row["reproduced_value"])


def _reproduced_value(row: dict) -> str:
    """The reproduced value; a success rate also as k/n with its Wilson interval."""
    if not row.get("n") or row["reproduced_value"].startswith("ERROR"):
        return row["reproduced_value"]
    k = round(float(row["reproduced_value"]) * int(row["n"]))
    return f"{k}/{row['n']} = {row['reproduced_value']} [{row['ci_low']}, {row['ci_high']}]"


def _md_escape(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _short(text: str, limit: int = 160) -> str:
    text = str(text)
    return text if len(text) <= limit else text[: limit - 1] + "…"


# --------------------------------------------------------------------------- #
# layout: summary tables, figures in the source's order with their claims
# --------------------------------------------------------------------------- #

STATUSES = ("pass", "erratum", "fail", ledger.NOT_REPRODUCED, ledger.STALE)
_FIGURE_NUMBER = r"Figs?\.\s+((?:[A-Z]+-)?\d+(?:\.\d+)?[a-z]?)"


def figure_number(title: str) -> str | None:
    """The source figure a title names first (``Fig. 7``, ``Fig. II-12``, ``after Fig. 5.8``);
    None for a title that names none or starts as an extension.

    >>> figure_number("Fig. B-4 / III-3 — wedging map"), figure_number("EXTENSION: paths (after Fig. 7)")
    ('B-4', None)
    """
    import re

    if title.lstrip().upper().startswith("EXTENSION"):
        return None
    match = re.search(_FIGURE_NUMBER, title)
    return match.group(1) if match else None


def _number_key(number: str) -> tuple:
    """Sort key of a figure number: chapters (Roman or Arabic) before appendices (letters)."""
    import re

    roman = {"I": 1, "II": 2, "III": 3, "IV": 4, "V": 5, "VI": 6, "VII": 7, "VIII": 8, "IX": 9, "X": 10}
    key = []
    for part in re.findall(r"[A-Z]+|\d+|[a-z]", number):
        if part in roman:
            key.append((0, roman[part]))
        elif part.isupper():
            key.append((1, ord(part[0])))   # an appendix letter: after every chapter
        elif part.isdigit():
            key.append((0, int(part)))
        else:
            key.append((2, ord(part)))
    return tuple(key)


def figure_order(figures: list[dict]) -> list[dict]:
    """The source's figures by number, then ours (no source number) in id order."""
    numbered = [f for f in figures if figure_number(f["title"])]
    ours = [f for f in figures if not figure_number(f["title"])]
    return sorted(numbered, key=lambda f: _number_key(figure_number(f["title"]))) + ours


def _cites(source: str, number: str) -> bool:
    import re

    return any(n == number for n in re.findall(_FIGURE_NUMBER, source))


def group_claims(figures: list[dict], rows: list[dict]) -> tuple[list[tuple[dict, list[dict]]], list[dict]]:
    """Each figure (in :func:`figure_order`) with the claims it supports — those it lists, then
    those whose source cites its number — and the claims no figure took. A claim goes to the
    first figure that takes it."""
    import fnmatch

    taken: set[str] = set()
    groups = []
    for f in figure_order(figures):
        number = figure_number(f["title"])
        mine = [r for r in rows if r["claim_id"] not in taken and (
            any(fnmatch.fnmatchcase(r["claim_id"], pat) for pat in f.get("claims", ()))
            or number and _cites(r["source"], number))]
        taken |= {r["claim_id"] for r in mine}
        groups.append((f, mine))
    return groups, [r for r in rows if r["claim_id"] not in taken]


def summary_tables(rows: list[dict]) -> tuple[list[str], list[list], list[str], list[list]]:
    """(header, rows) of claims by kind and status, and of errata by origin and status."""
    kinds = [k for k in ledger.KINDS if any(r["kind"] == k for r in rows)]
    statuses = [s for s in STATUSES if any(r["status"] == s for r in rows)]
    by_kind = [[k, *(sum(r["kind"] == k and r["status"] == s for r in rows) for s in statuses),
                sum(r["kind"] == k and r.get("evidence") == "consistency" for r in rows),
                sum(r["kind"] == k for r in rows)] for k in kinds]
    by_kind.append(["all", *(sum(r["status"] == s for r in rows) for s in statuses),
                    sum(r.get("evidence") == "consistency" for r in rows), len(rows)])
    errata = [r for r in rows if r["kind"] == "erratum"]
    by_origin = [[o, sum(r.get("origin") == o and r["status"] == "erratum" for r in errata),
                  sum(r.get("origin") == o and r["status"] != "erratum" for r in errata)]
                 for o in ledger.ORIGINS if any(r.get("origin") == o for r in errata)]
    return (["kind", *statuses, "of which consistency checks", "claims"], by_kind,
            ["erratum origin", "documented", "not confirmed (failing)"], by_origin)


# --------------------------------------------------------------------------- #
# the two documents
# --------------------------------------------------------------------------- #

CLAIM_COLUMNS = ("id", "kind", "quantity", "source", "paper", "reproduced", "abs err", "tol", "status")
ORIGIN_TEXT = {"source": "errors of the authors", "ocr": "damage in our text of the source",
               "consequence": "follow from another erratum"}


def _claim_links_html(r: dict) -> str:
    parts = []
    if r.get("compute"):
        parts.append(f"code <code>{html.escape(r['compute'])}</code>"
                     + (f" ({html.escape(r['code'])})" if r.get("code") else ""))
    if r.get("test"):
        parts.append(f"test <code>{html.escape(r['test'])}</code>")
    if r.get("ledger"):
        parts.append(f"ledger {html.escape(r['ledger'])}")
    return f"<br><small class='links'>{' · '.join(parts)}</small>" if parts else ""


def _claims_html(rows: list[dict]) -> str:
    out = []
    for r in rows:
        paper_val, reproduced = _cells(r, value_html)
        note = f"<br><small>{html.escape(r['note'])}</small>" if r.get("note") else ""
        out.append(
            f"<tr id='{html.escape(r['claim_id'])}' class='{r['status'].replace(' ', '-')}'><td>{html.escape(r['claim_id'])}</td>"
            f"<td>{html.escape(_kind_text(r))}</td><td>{html.escape(r['quantity'])}{note}{_claim_links_html(r)}</td>"
            f"<td>{html.escape(r['source'])}</td><td class='v'>{paper_val}</td><td class='v'>{reproduced}</td>"
            f"<td>{html.escape(r['abs_error'])}</td><td>{html.escape(r['tolerance'])}</td><td class='st'>{r['status']}</td></tr>")
    return ("<table class='claims'><tr>" + "".join(f"<th>{c}</th>" for c in CLAIM_COLUMNS) + "</tr>"
            + "".join(out) + "</table>")


def _claims_md(rows: list[dict]) -> list[str]:
    md = ["| " + " | ".join(CLAIM_COLUMNS) + " |", "|" + "---|" * len(CLAIM_COLUMNS)]
    for r in rows:
        paper_val, reproduced = _cells(r, value_text)
        quantity = r["quantity"] + (f" — `{r['compute']}` ({r['code']})" if r.get("code") else "")
        quantity += f"; test `{r['test']}`" if r.get("test") else ""
        md.append("| " + " | ".join(_md_escape(x) for x in (
            r["claim_id"], _kind_text(r), quantity, r["source"], paper_val, reproduced,
            r["abs_error"], r["tolerance"], r["status"])) + " |")
    return md + [""]


def _table_html(header: list[str], rows: list[list], cls: str) -> str:
    return (f"<table class='{cls}'><tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in header) + "</tr>"
            + "".join("<tr>" + "".join(f"<td>{html.escape(str(x))}</td>" for x in row) + "</tr>" for row in rows)
            + "</table>")


def _table_md(header: list[str], rows: list[list]) -> list[str]:
    return (["| " + " | ".join(map(str, header)) + " |", "|" + "---|" * len(header)]
            + ["| " + " | ".join(_md_escape(x) for x in row) + " |" for row in rows] + [""])


def _chosen_value(chosen: dict, render) -> str:
    """A chosen parameter's value (JSON text from :func:`forceasm.ledger.format_value`) through ``render``."""
    import json

    try:
        raw = json.loads(chosen["value"])
    except ValueError:
        raw = None
    return render(raw if not isinstance(raw, str) else None, None, chosen["value"])


def _figure_label(f: dict) -> str:
    """``Fig. 7`` for a figure of the source, ``id (after Fig. 5.8)`` for our rendering of one, else the id."""
    number = figure_number(f["title"])
    if number is None:
        return f["id"]
    return f"Fig. {number}" if f["title"].lstrip().startswith("Fig") else f"{f['id']} (after Fig. {number})"


def _same_parameters(p: dict, f: dict, shown: dict) -> tuple[str, str] | None:
    """(anchor, label) of an earlier figure of the paper with exactly these chosen parameters,
    else None (and ``f`` becomes that figure for the later ones)."""
    key = tuple((c["file"], c["name"]) for c in f["chosen"])
    if key in shown:
        return shown[key]
    shown[key] = (f"{p['paper']}-{f['id']}", _figure_label(f))
    return None


def _figure_html(p: dict, f: dict, same: tuple[str, str] | None = None) -> list[str]:
    png = (forceasm.BUILD / f["png"]).read_bytes()
    uri = "data:image/png;base64," + base64.b64encode(png).decode("ascii")
    body = [f"<figure id='{p['paper']}-{f['id']}'><img src='{uri}' alt='{html.escape(f['title'])}'>",
            f"<figcaption><b>{html.escape(f['title'])}.</b> {html.escape(f['caption'])}"]
    if f.get("links"):
        body.append("<br>Linked: " + ", ".join(f"<a href='{html.escape(path)}'>{html.escape(label)}</a>"
                                              for label, path in f["links"].items()))
    if f["csv"]:
        body.append("<br><small>Data: " + ", ".join(html.escape(c) for c in f["csv"]) + "</small>")
    if same:
        body.append(f"<br>Chosen parameters: the same {len(f['chosen'])} as "
                    f"<a href='#{html.escape(same[0])}'>{html.escape(same[1])}</a>.")
    elif f["chosen"]:
        body.append("<table class='params'><tr><th>chosen parameter</th><th>value</th><th>unit</th><th>why</th></tr>"
                    + "".join(f"<tr><td>{html.escape(c['name'])}</td><td class='v'>{_chosen_value(c, value_html)}</td>"
                              f"<td>{html.escape(c['unit'])}</td><td>{html.escape(c['reason'])}</td></tr>"
                              for c in f["chosen"]) + "</table>")
    body.append("</figcaption></figure>")
    return body


def _figure_md(f: dict, same: tuple[str, str] | None = None) -> list[str]:
    md = [f"### {f['title']}", "", f"![{f['id']}]({f['png']})", "", f["caption"], ""]
    if f.get("links"):
        md += ["Linked: " + ", ".join(f"[{label}]({path})" for label, path in f["links"].items()), ""]
    if f["csv"]:
        md += ["Data: " + ", ".join(f"`{c}`" for c in f["csv"]), ""]
    if same:
        md += [f"Chosen parameters: the same {len(f['chosen'])} as {same[1]}.", ""]
    elif f["chosen"]:
        md += ["Chosen parameters:", ""] + _table_md(
            ["parameter", "value", "unit", "why"],
            [[c["name"], _chosen_value(c, value_text), c["unit"], c["reason"]] for c in f["chosen"]])
    return md


def write(papers: list[dict]) -> None:
    """``report.md`` and ``report.html`` (one offline file, PNGs embedded) under ``forceasm.BUILD``."""
    prov = _provenance_rows(provenance(), papers)
    title = "forceasm — reproduction report"
    md = [f"# {title}", "", summary_line(papers), ""] + _table_md(["made from", ""], prov)
    body = [f"<h1>{title}</h1>", f"<p class='summary'>{html.escape(summary_line(papers))}</p>",
            _table_html(["made from", ""], prov, "prov")]
    body.append("<nav><ul>" + "".join(
        f"<li><a href='#{p['paper']}'>{html.escape(p['info'].get('title', p['paper']))}</a></li>" for p in papers
    ) + "</ul></nav>")
    for p in papers:
        info = p["info"]
        name = info.get("title", p["paper"])
        cite = ", ".join(str(info[k]) for k in ("authors", "venue", "year") if k in info)
        readme = f"papers/{p['paper']}/README.md"
        counts = count_text(p["claims"]) + "."
        kind_header, by_kind, origin_header, by_origin = summary_tables(p["claims"])
        md += [f"## {name}", "", f"{cite} — `{p['paper']}`; notes, choices and errata in `{readme}`.", "", counts, ""]
        md += _table_md(kind_header, by_kind) + (_table_md(origin_header, by_origin) if by_origin else [])
        body += [f"<h2 id='{p['paper']}'>{html.escape(name)}</h2>",
                 f"<p>{html.escape(cite)} — <code>{p['paper']}</code>; notes, choices and errata in <code>{readme}</code>.</p>",
                 f"<p>{html.escape(counts)}</p>", "<div class='summaries'>", _table_html(kind_header, by_kind, "summary")]
        if by_origin:
            body.append(_table_html(origin_header, [[f"{o} ({ORIGIN_TEXT[o]})", *rest] for o, *rest in by_origin], "summary"))
        body.append("</div>")
        groups, rest = group_claims(p["figures"], p["claims"])
        links = {kind: ", ".join(f"<a href='#{p['paper']}-{html.escape(f['id'])}'>{html.escape(_figure_label(f))}</a>"
                                 for f, _ in groups if bool(figure_number(f["title"])) == (kind == "source"))
                 for kind in ("source", "ours")}
        body.append("<p class='toc'>" + " · ".join(
            text for text in (f"Figures of the source: {links['source']}" if links["source"] else "",
                              f"ours: {links['ours']}" if links["ours"] else "",
                              f"<a href='#{p['paper']}-other'>other claims</a>" if rest else "") if text) + "</p>")
        shown: dict = {}
        for f, mine in groups:
            same = _same_parameters(p, f, shown) if f["chosen"] else None
            body += _figure_html(p, f, same)
            md += _figure_md(f, same)
            if mine:
                body.append(f"<p class='supports'>Claims this figure supports ({len(mine)}):</p>" + _claims_html(mine))
                md += [f"Claims this figure supports ({len(mine)}):", ""] + _claims_md(mine)
        if rest:
            heading = "Other claims" if groups else "Claims"
            body += [f"<h3 id='{p['paper']}-other'>{heading} ({len(rest)})</h3>", _claims_html(rest)]
            md += [f"### {heading} ({len(rest)})", ""] + _claims_md(rest)
    ledger.write_atomic(forceasm.BUILD / "report.md", "\n".join(md) + "\n")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em; color: #222; }}
.summary {{ font-size: 1.2em; font-weight: bold; }}
table {{ border-collapse: collapse; font-size: 0.8em; margin: 0.5em 0 1.5em; }}
th, td {{ border: 1px solid #ccc; padding: 2px 5px; vertical-align: top; text-align: left; }}
td.v {{ font-family: monospace; max-width: 24em; overflow-wrap: anywhere; }}
table.m {{ margin: 0; font-size: 1em; }} table.m td {{ border: none; border-left: 1px solid #eee; padding: 0 4px; text-align: right; }}
table.prov td:first-child, table.summary td:first-child {{ font-weight: bold; }}
table.summary td {{ text-align: right; }} table.summary td:first-child {{ text-align: left; }}
.summaries {{ display: flex; gap: 2em; flex-wrap: wrap; align-items: flex-start; }}
small.links {{ color: #555; }}
tr.pass td.st {{ color: #1a7f37; }} tr.erratum td.st {{ color: #9a6700; font-weight: bold; }}
tr.fail td.st, tr.not-reproduced td.st, tr.stale td.st {{ color: #cf222e; font-weight: bold; }}
figure {{ margin: 1.5em 0 0.5em; border-top: 1px solid #eee; padding-top: 1em; }}
figure img {{ max-width: 100%; }}
figcaption {{ font-size: 0.9em; }}
p.supports {{ font-size: 0.9em; font-weight: bold; margin-bottom: 0; }}
</style></head><body>
{chr(10).join(body)}
</body></html>
"""
    ledger.write_atomic(forceasm.BUILD / "report.html", page)
