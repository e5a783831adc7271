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


def chosen_parameters(files: tuple[str, ...]) -> list[dict]:
    rows = []
    for rel in files:
        for name, entry in data.records(rel).items():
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
            "csv": csvs, "chosen": chosen_parameters(recipe.data), "links": links}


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


def _paper_value(row: dict) -> str:
    if row["kind"] == "erratum":
        return f"{row['paper_value']} → {row['corrected']}"
    return row["paper_value"] or ("success" if row["kind"] == "outcome" else "")


def _reproduced_value(row: dict) -> str:
    """The reproduced value; a success rate also as k/n with its Wilson interval."""
    if not row.get("n") or row["reproduced_value"].startswith("ERROR"):
        return row["reproduced_value"]
    k = round(float(row["reproduced_value"]) * int(row["n"]))
    return f"{k}/{row['n']} = {row['reproduced_value']} [{row['ci_low']}, {row['ci_high']}]"


def _md_escape(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def write(papers: list[dict]) -> None:
    md = ["# forceasm — reproduction report", "", summary_line(papers), ""]
    body = [f"<h1>forceasm — reproduction report</h1>", f"<p class='summary'>{html.escape(summary_line(papers))}</p>"]
    body.append("<nav><ul>" + "".join(
        f"<li><a href='#{p['paper']}'>{html.escape(p['info'].get('title', p['paper']))}</a></li>" for p in papers
    ) + "</ul></nav>")
    for p in papers:
        info = p["info"]
        title = info.get("title", p["paper"])
        cite = ", ".join(str(info[k]) for k in ("authors", "venue", "year") if k in info)
        readme = f"papers/{p['paper']}/README.md"
        md += [f"## {title}", "", f"{cite} — `{p['paper']}`; notes, choices and errata in `{readme}`.", ""]
        body += [f"<h2 id='{p['paper']}'>{html.escape(title)}</h2>",
                 f"<p>{html.escape(cite)} — <code>{p['paper']}</code>; notes, choices and errata in <code>{readme}</code>.</p>"]
        counts = count_text(p["claims"]) + "."
        md += [counts, "",
               "| id | kind | quantity | source | paper | reproduced | abs err | tol | status |",
               "|---|---|---|---|---|---|---|---|---|"]
        rows_html = []
        for r in p["claims"]:
            paper_val, reproduced, kind = _paper_value(r), _reproduced_value(r), _kind_text(r)
            md.append("| " + " | ".join(_md_escape(x) for x in (
                r["claim_id"], kind, r["quantity"], r["source"], _short(paper_val),
                _short(reproduced), r["abs_error"], r["tolerance"], r["status"])) + " |")
            note = f"<br><small>{html.escape(r['note'])}</small>" if r.get("note") else ""
            rows_html.append(
                f"<tr class='{r['status'].replace(' ', '-')}'><td>{html.escape(r['claim_id'])}</td><td>{html.escape(kind)}</td>"
                f"<td>{html.escape(r['quantity'])}{note}</td><td>{html.escape(r['source'])}</td>"
                f"<td class='v'>{html.escape(_short(paper_val))}</td><td class='v'>{html.escape(_short(reproduced))}</td>"
                f"<td>{r['abs_error']}</td><td>{r['tolerance']}</td><td class='st'>{r['status']}</td></tr>")
        body.append(f"<p>{html.escape(counts)}</p>")
        body.append("<table class='claims'><tr><th>id</th><th>kind</th><th>quantity</th><th>source</th>"
                    "<th>paper</th><th>reproduced</th><th>abs err</th><th>tol</th><th>status</th></tr>"
                    + "".join(rows_html) + "</table>")
        md.append("")
        for f in p["figures"]:
            md += [f"### {f['title']}", "", f"![{f['id']}]({f['png']})", "", f["caption"], ""]
            png = (forceasm.BUILD / f["png"]).read_bytes()
            uri = "data:image/png;base64," + base64.b64encode(png).decode("ascii")
            body += [f"<figure id='{p['paper']}-{f['id']}'><img src='{uri}' alt='{html.escape(f['title'])}'>",
                     f"<figcaption><b>{html.escape(f['title'])}.</b> {html.escape(f['caption'])}"]
            if f.get("links"):
                md.append("Linked: " + ", ".join(f"[{label}]({path})" for label, path in f["links"].items()))
                body.append("<br>Linked: " + ", ".join(f"<a href='{html.escape(path)}'>{html.escape(label)}</a>"
                                                      for label, path in f["links"].items()))
            if f["csv"]:
                md.append("Data: " + ", ".join(f"`build/{c}`" for c in f["csv"]))
                body.append("<br><small>Data: " + ", ".join(html.escape(c) for c in f["csv"]) + "</small>")
            if f["chosen"]:
                md += ["", "Chosen parameters:", "", "| parameter | value | unit | why |", "|---|---|---|---|"]
                md += [f"| {c['name']} | {_md_escape(c['value'])} | {c['unit']} | {_md_escape(c['reason'])} |" for c in f["chosen"]]
                body.append("<table class='params'><tr><th>chosen parameter</th><th>value</th><th>unit</th><th>why</th></tr>"
                            + "".join(f"<tr><td>{html.escape(c['name'])}</td><td class='v'>{html.escape(c['value'])}</td>"
                                      f"<td>{html.escape(c['unit'])}</td><td>{html.escape(c['reason'])}</td></tr>"
                                      for c in f["chosen"]) + "</table>")
            body.append("</figcaption></figure>")
            md.append("")
    ledger.write_atomic(forceasm.BUILD / "report.md", "\n".join(md) + "\n")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>forceasm — reproduction report</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }}
.summary {{ font-size: 1.2em; font-weight: bold; }}
table {{ border-collapse: collapse; font-size: 0.8em; margin: 0.5em 0 1.5em; }}
th, td {{ border: 1px solid #ccc; padding: 2px 5px; vertical-align: top; text-align: left; }}
td.v {{ font-family: monospace; max-width: 18em; overflow-wrap: anywhere; }}
tr.pass td.st {{ color: #1a7f37; }} tr.erratum td.st {{ color: #9a6700; font-weight: bold; }}
tr.fail td.st, tr.not-reproduced td.st {{ color: #cf222e; font-weight: bold; }}
figure {{ margin: 1.5em 0; border-top: 1px solid #eee; padding-top: 1em; }}
figure img {{ max-width: 100%; }}
figcaption {{ font-size: 0.9em; }}
</style></head><body>
{chr(10).join(body)}
</body></html>
"""
    ledger.write_atomic(forceasm.BUILD / "report.html", page)


def _short(text: str, limit: int = 160) -> str:
    text = str(text)
    return text if len(text) <= limit else text[: limit - 1] + "…"
