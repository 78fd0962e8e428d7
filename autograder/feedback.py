"""Feedback for the student, from a result.json dictionary: Markdown and HTML.

Per exercise one line (status, score, summary), then up to a few failing
cases with input, expected and received values (already rounded and cut in
the result) and the hint. The whole text is capped at :data:`MAX_CHARS`.
"""

from __future__ import annotations

import html

MAX_CHARS = 20_000

_ICON = {"passed": "✔", "failed": "✘", "error": "✘", "timeout": "⏱", "missing": "–"}


def _fmt(x: float) -> str:
    return f"{round(x, 2):g}"


def _cap(text: str) -> str:
    if len(text) <= MAX_CHARS:
        return text
    return text[: MAX_CHARS - 60] + "\n\n… (feedback cut: too long)\n"


def markdown(result: dict) -> str:
    lines = [f"# Feedback: {result['assignment']}, {result['student']}", "",
             f"**Score: {_fmt(result['score'])} / {_fmt(result['max_score'])}**"
             f" (random cases from seed {result['seed']})", ""]
    if result.get("errors"):
        lines += ["## Problems with the notebook", ""]
        lines += [f"- {e}" for e in result["errors"][:20]] + [""]
    lines += ["## Exercises", "", "| exercise | status | score | |", "| --- | --- | --- | --- |"]
    for ex in result["exercises"]:
        summary = ex["feedback"].replace("|", "\\|").replace("\n", " ")
        lines.append(f"| `{ex['id']}` | {_ICON.get(ex['status'], '')} {ex['status']} | "
                     f"{_fmt(ex['score'])} / {_fmt(ex['max_score'])} | {summary} |")
    for ex in result["exercises"]:
        if not ex.get("cases"):
            continue
        lines += ["", f"### `{ex['id']}`: failing cases", ""]
        for case in ex["cases"]:
            lines.append(f"- **{case['case']}** ({case['outcome']})")
            lines.append(f"  - input: `{case['input']}`")
            for key in ("expected", "received", "detail"):
                if key in case:
                    lines.append(f"  - {key}: `{case[key]}`")
            if "hint" in case:
                lines.append(f"  - hint: {case['hint']}")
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
