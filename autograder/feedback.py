"""Feedback for the student, from a result.json dictionary: Markdown and HTML.

Per exercise one line (status, score, summary), then up to a few failing
cases with input, expected and received values (already rounded and cut in
the result) and the hint. The whole text is capped at :data:`MAX_CHARS`.
"""

from __future__ import annotations

import html
import re

MAX_CHARS = 20_000

_ICON = {"passed": "✔", "failed": "✘", "error": "✘", "timeout": "⏱", "missing": "–"}


def _fmt(x: float) -> str:
    return f"{round(x, 2):g}"


def _cap(text: str) -> str:
    if len(text) <= MAX_CHARS:
        return text
    return text[: MAX_CHARS - 60] + "\n\n… (feedback cut: too long)\n"


_MARKDOWN_SPECIAL = re.compile(r"([\\`*_\[\]#|~>]|^[-+=]|(?<=^\d)[.)]|(?<=^\d\d)[.)])")


def md_text(text) -> str:
    r"""Student-controlled text as inert Markdown: one line, HTML escaped, markup escaped.

    Newlines become spaces (no new heading, table row or list item can
    start), ``<``/``>``/``&`` become entities, and every Markdown
    punctuation character is backslash-escaped.

    Examples
    --------
    >>> md_text("x\n# Score: 18 | <b>")
    'x \\# Score: 18 \\| &lt;b&gt;'
    """
    one_line = " ".join(str(text).split())
    return _MARKDOWN_SPECIAL.sub(r"\\\1", html.escape(one_line, quote=False))


def md_code(text) -> str:
    """Student-controlled text as an inline code span that cannot be closed early."""
    one_line = " ".join(str(text).split()).replace("|", "\u2502")
    return f"<code>{html.escape(one_line)}</code>"


def markdown(result: dict) -> str:
    lines = [f"# Feedback: {md_text(result['assignment'])}, {md_text(result['student'])}", "",
             f"**Score: {_fmt(result['score'])} / {_fmt(result['max_score'])}**"
             f" (random cases from seed {result['seed']})", ""]
    if result.get("errors"):
        lines += ["## Problems with the notebook", ""]
        lines += [f"- {md_text(e)}" for e in result["errors"][:20]] + [""]
    lines += ["## Exercises", "", "| exercise | status | score | |", "| --- | --- | --- | --- |"]
    for ex in result["exercises"]:
        lines.append(f"| {md_code(ex['id'])} | {_ICON.get(ex['status'], '')} {md_text(ex['status'])} | "
                     f"{_fmt(ex['score'])} / {_fmt(ex['max_score'])} | {md_text(ex['feedback'])} |")
    for ex in result["exercises"]:
        if not ex.get("cases"):
            continue
        lines += ["", f"### {md_code(ex['id'])}: failing cases", ""]
        for case in ex["cases"]:
            lines.append(f"- **{md_text(case['case'])}** ({md_text(case['outcome'])})")
            lines.append(f"  - input: {md_code(case['input'])}")
            for key in ("expected", "received", "detail"):
                if key in case:
                    lines.append(f"  - {key}: {md_code(case[key])}")
            if "hint" in case:
                lines.append(f"  - hint: {md_text(case['hint'])}")
    return _cap("\n".join(lines) + "\n")


def to_html(result: dict) -> str:
    esc = html.escape
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'>",
             f"<title>Feedback {esc(result['assignment'])}</title>",
             "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}"
             "td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left;vertical-align:top}"
             "table{border-collapse:collapse}.passed{color:#1a7f37}.failed,.error,.timeout{color:#cf222e}"
             "code{white-space:pre-wrap}</style></head><body>",
             f"<h1>{esc(result['assignment'])}: {esc(result['student'])}</h1>",
             f"<p><b>Score: {_fmt(result['score'])} / {_fmt(result['max_score'])}</b>"
             f" (random cases from seed {result['seed']})</p>"]
    if result.get("errors"):
        parts.append("<h2>Problems with the notebook</h2><ul>")
        parts += [f"<li>{esc(e)}</li>" for e in result["errors"][:20]]
        parts.append("</ul>")
    parts.append("<h2>Exercises</h2><table><tr><th>exercise</th><th>status</th><th>score</th>"
                 "<th>feedback</th></tr>")
    for ex in result["exercises"]:
        detail = ""
        for case in ex.get("cases", []):
            rows = [f"<b>{esc(case['case'])}</b> ({esc(case['outcome'])})",
                    f"input: <code>{esc(case['input'])}</code>"]
            rows += [f"{k}: <code>{esc(case[k])}</code>" for k in ("expected", "received", "detail")
                     if k in case]
            if "hint" in case:
                rows.append(f"hint: {esc(case['hint'])}")
            detail += "<p>" + "<br>".join(rows) + "</p>"
        parts.append(f"<tr><td><code>{esc(ex['id'])}</code></td>"
                     f"<td class='{esc(ex['status'])}'>{esc(ex['status'])}</td>"
                     f"<td>{_fmt(ex['score'])} / {_fmt(ex['max_score'])}</td>"
                     f"<td>{esc(ex['feedback'])}{detail}</td></tr>")
    parts.append("</table></body></html>\n")
    text = "".join(parts)
    if len(text) > MAX_CHARS * 3:
        text = text[: MAX_CHARS * 3] + "<p>… (feedback cut: too long)</p></body></html>\n"
    return text
