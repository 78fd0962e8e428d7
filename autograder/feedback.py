"""Feedback for the student, from a result.json dictionary: Markdown and HTML.

The score, the notebook graded, the problems of the notebook, then per
exercise one line (status, score, summary) and up to a few failing cases
with input, expected and received values (already rounded and cut in the
result) and the hint. Exercises are listed in the order of the course
notebook (:func:`notebook_order`). The seed and the result's ``notes``
(remarks for the instructor: demo cells that could not run, a renamed
folder, the other notebooks handed in) are not shown. The whole text is
capped at :data:`MAX_CHARS`.
"""

from __future__ import annotations

import ast
import functools
import html
import re
from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parents[1]

MAX_CHARS = 20_000

_ICON = {"passed": "✔", "failed": "✘", "error": "✘", "timeout": "⏱", "missing": "–"}


def _fmt(x: float) -> str:
    return f"{round(x, 2):g}"


def _cap(text: str) -> str:
    if len(text) <= MAX_CHARS:
        return text
    return text[: MAX_CHARS - 60] + "\n\n… (feedback cut: too long)\n"


@functools.lru_cache(maxsize=32)
def notebook_order(assignment: str, root: str = str(PROJECT_ROOT)) -> tuple[str, ...]:
    """Names of the functions defined in the course notebook ``assignment``, in the order of its cells.

    Reads ``notebooks/<assignment>.ipynb`` (else ``solutions/``) under
    ``root``; empty when there is no such notebook (the result's order is
    then kept: the order of the suite's exercises).
    """
    from autograder.student.check import _definitions

    for folder in ("notebooks", "solutions"):
        path = Path(root) / folder / f"{assignment}.ipynb"
        try:
            nodes = _definitions(path)
        except (OSError, ValueError):
            continue
        names: list[str] = []
        for node in nodes:
            if isinstance(node, ast.FunctionDef) and node.name not in names:
                names.append(node.name)
        return tuple(names)
    return ()


def in_notebook_order(result: dict) -> list[dict]:
    """The result's exercises in the order the course notebook asks for them."""
    order = notebook_order(str(result.get("assignment", "")))
    position = {name: i for i, name in enumerate(order)}
    exercises = list(result.get("exercises", []))
    return sorted(exercises, key=lambda ex: (position.get(ex["id"], len(order)), exercises.index(ex)))


_MARKDOWN_PUNCTUATION = re.compile(r"([\\`*\[\](){}#!~:|]|(?<![^\W_])_|_(?![^\W_])|^[-+=]|(?<=^\d)[.)]|(?<=^\d\d)[.)])")
"""ASCII punctuation a Markdown renderer may read as markup (an underscore inside a word never is)."""
_BARE_LINK = re.compile(r"(?i)\b(www)\.")


def _inert(one_line: str) -> str:
    """One line of text that a Markdown renderer shows as it is: punctuation escaped, HTML as entities."""
    escaped = _MARKDOWN_PUNCTUATION.sub(r"\\\1", one_line)
    return html.escape(_BARE_LINK.sub(r"\1\\.", escaped), quote=False)


def md_text(text) -> str:
    r"""Student-controlled text as inert Markdown: one line, HTML escaped, markup escaped.

    Newlines become spaces (no new heading, table row or list item can
    start), ``<``/``>``/``&`` become entities, and every Markdown
    punctuation character is backslash-escaped (also ``:`` and the dot of
    ``www.``, so no bare address becomes a link).

    Examples
    --------
    >>> md_text("x\n# Score: 18 | <b>")
    'x \\# Score\\: 18 \\| &lt;b&gt;'
    """
    return _inert(" ".join(str(text).split()))


def md_code(text) -> str:
    r"""Student-controlled text as an inline code span that renders literally.

    Inside ``<code>`` a Markdown renderer still reads emphasis, links and
    images, so the text is escaped as :func:`md_text` does; ``|`` becomes
    ``│`` (a table cell cannot be split).

    Examples
    --------
    >>> md_code("**12/12** ![x](http://e/x.png)")
    '<code>\\*\\*12/12\\*\\* \\!\\[x\\]\\(http\\://e/x.png\\)</code>'
    """
    one_line = " ".join(str(text).split()).replace("|", "\u2502")
    return f"<code>{_inert(one_line)}</code>"


def graded_file(result: dict) -> str:
    """The sentence that names the notebook graded ("" when none was handed in)."""
    return f"Notebook graded: {result['notebook']}" if result.get("notebook") else ""


def markdown(result: dict) -> str:
    """``feedback.md``: what the student reads (no seed, no remarks meant for the instructor)."""
    lines = [f"# Feedback: {md_text(result['assignment'])}, {md_text(result['student'])}", "",
             f"**Score: {_fmt(result['score'])} / {_fmt(result['max_score'])}**", ""]
    if graded_file(result):
        lines += [md_text(graded_file(result)), ""]
    if result.get("errors"):
        lines += ["## Problems with the notebook", ""]
        lines += [f"- {md_text(e)}" for e in result["errors"][:20]] + [""]
    exercises = in_notebook_order(result)
    lines += ["## Exercises", "", "| exercise | status | score | |", "| --- | --- | --- | --- |"]
    for ex in exercises:
        lines.append(f"| {md_code(ex['id'])} | {_ICON.get(ex['status'], '')} {md_text(ex['status'])} | "
                     f"{_fmt(ex['score'])} / {_fmt(ex['max_score'])} | {md_text(ex['feedback'])} |")
    for ex in exercises:
        if not ex.get("cases"):
            continue
        lines += ["", f"### {md_code(ex['id'])}: failing cases", ""]
        if ex.get("follow_on"):
            them = "it" if len(ex["follow_on"]) == 1 else "them"
            lines += [f"Fix {', '.join(md_code(n) for n in ex['follow_on'])} first: {md_code(ex['id'])} uses "
                      f"{them}, so these cases may fail because of {them}.", ""]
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
    """``feedback.html``: the same as :func:`markdown`, as a page."""
    esc = html.escape
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'>",
             f"<title>Feedback {esc(result['assignment'])}</title>",
             "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}"
             "td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left;vertical-align:top}"
             "table{border-collapse:collapse}.passed{color:#1a7f37}.failed,.error,.timeout{color:#cf222e}"
             "code{white-space:pre-wrap}</style></head><body>",
             f"<h1>{esc(result['assignment'])}: {esc(result['student'])}</h1>",
             f"<p><b>Score: {_fmt(result['score'])} / {_fmt(result['max_score'])}</b></p>"]
    if graded_file(result):
        parts.append(f"<p>{esc(graded_file(result))}</p>")
    if result.get("errors"):
        parts.append("<h2>Problems with the notebook</h2><ul>")
        parts += [f"<li>{esc(e)}</li>" for e in result["errors"][:20]]
        parts.append("</ul>")
    parts.append("<h2>Exercises</h2><table><tr><th>exercise</th><th>status</th><th>score</th>"
                 "<th>feedback</th></tr>")
    for ex in in_notebook_order(result):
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
