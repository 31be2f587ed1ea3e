"""The pages of sphReport (sph4foam.report): one HTML file that opens offline, and Markdown.

HTML: the images are base64 data URIs and the styles are inline, so the one file is the whole
report (no network, nothing beside it). Markdown: image links relative to the report's
directory, for a repository or a wiki that shows the PNGs where they are. Both are written
through a temporary file and a rename, so a reader never sees half a page.
"""

from __future__ import annotations

import base64
import html
import os
import time
from pathlib import Path

from .report import Report, Table, plural

__all__ = ["render_html", "render_markdown", "write_report"]

STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }
h1 { border-bottom: 2px solid #456; } h2 { margin-top: 2em; color: #345; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right; }
th { background: #e8edf2; } td:first-child, th:first-child { text-align: left; }
figure { margin: 1em 0 2em; } figure img { max-width: 100%; border: 1px solid #ccc; }
figcaption { font-size: 0.9em; color: #555; } code { background: #f2f2f2; padding: 0 0.2em; }
"""


def _e(text) -> str:
    return html.escape(str(text))


def _html_table(header, rows) -> str:
    head = "".join(f"<th>{_e(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{_e(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _table_note(t: Table) -> str:
    rows = plural(t.n_rows, "row")
    return f"{rows}: min, max and last value of each numeric column" if t.summarised else rows


def render_html(rep: Report) -> str:
    """The self-contained page."""
    out = [f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>{_e(rep.title)}</title>"
           f"<style>{STYLE}</style></head><body>", f"<h1>{_e(rep.title)}</h1>",
           f"<p>Case <code>{_e(rep.case.resolve())}</code>, report written {_e(time.strftime('%Y-%m-%d %H:%M'))} "
           "by sphReport.</p>"]
    out.append("<h2>Figures</h2><ol>" + "".join(f"<li><a href=\"#fig{k}\"><code>{_e(f.rel)}</code></a>: "
                                               f"{_e(f.caption)}</li>" for k, f in enumerate(rep.figures, 1))
               + "</ol>")
    if rep.run:
        out += ["<h2>The run (log.sphFoam)</h2>", _html_table(["", "value"], rep.run)]
    if rep.numbers:
        out += ["<h2>Key numbers</h2>", _html_table(["", "value"], rep.numbers)]
    if rep.objects:
        out += ["<h2>Function objects (postProcessing/)</h2>", _html_table(["name", "files", "rows"], rep.objects)]
    k = 0
    for sec in rep.sections:
        out.append(f"<h2>{_e(sec.utility)}</h2><p><code>{_e(sec.directory)}/</code>: {_e(sec.files)}</p>")
        for t in sec.tables:
            out += [f"<p><code>{_e(t.rel)}</code>: {_e(_table_note(t))}</p>", _html_table(t.header, t.rows)]
        for f in sec.figures:
            k += 1
            uri = "data:image/png;base64," + base64.b64encode(f.data).decode("ascii")
            out.append(f"<figure id=\"fig{k}\"><img src=\"{uri}\" alt=\"{_e(f.caption)}\">"
                       f"<figcaption>Figure {k}. {_e(f.caption)} (<code>{_e(f.rel)}</code>)</figcaption></figure>")
    out.append("</body></html>\n")
    return "\n".join(out)


def _md_table(header, rows) -> list[str]:
    cell = lambda c: str(c).replace("|", "\\|")   # noqa: E731
    return ["| " + " | ".join(cell(h) or " " for h in header) + " |", "|" + "---|" * len(header),
            *("| " + " | ".join(cell(c) for c in r) + " |" for r in rows), ""]


def render_markdown(rep: Report, out_dir: Path) -> str:
    """The Markdown page; image links relative to out_dir (where report.md is)."""
    lines = [f"# {rep.title}", "", f"Case `{rep.case.resolve()}`, written by sphReport.", "", "## Figures", ""]
    lines += [f"{k}. `{f.rel}`: {f.caption}" for k, f in enumerate(rep.figures, 1)] + [""]
    if rep.run:
        lines += ["## The run (log.sphFoam)", "", *_md_table(["", "value"], rep.run)]
    if rep.numbers:
        lines += ["## Key numbers", "", *_md_table(["", "value"], rep.numbers)]
    if rep.objects:
        lines += ["## Function objects (postProcessing/)", "", *_md_table(["name", "files", "rows"], rep.objects)]
    k = 0
    for sec in rep.sections:
        lines += [f"## {sec.utility}", "", f"`{sec.directory}/`: {sec.files}", ""]
        for t in sec.tables:
            lines += [f"`{t.rel}`: {_table_note(t)}", "", *_md_table(t.header, t.rows)]
        for f in sec.figures:
            k += 1
            link = Path(os.path.relpath(f.path.resolve(), Path(out_dir).resolve())).as_posix()
            lines += [f"![Figure {k}. {f.caption}]({link})", "", f"*Figure {k}. {f.caption}* (`{f.rel}`)", ""]
    return "\n".join(lines)


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def write_report(rep: Report, out_dir) -> tuple[Path, Path]:
    """report.html and report.md in out_dir (created)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    html_path, md_path = out_dir / "report.html", out_dir / "report.md"
    _write_atomic(html_path, render_html(rep))
    _write_atomic(md_path, render_markdown(rep, out_dir))
    return html_path, md_path
