"""Copies: exercise functions that are the reference's, or another student's, after renaming.

The comparison is copydetect's (token winnowing, as in MOSS): each function is
read from the notebook, its docstring dropped and its code re-printed by
``ast.unparse`` (so layout and comments do not count), then tokenized with
every name replaced by one symbol (so renaming does not count either).
Reordered statements keep most of their k-grams, so they still match.

- :func:`mark_copies` adds the flag ``copied from reference`` to the
  exercises of one result whose function is the reference implementation
  renamed or reformatted. A flag only: the score is unchanged.
- :func:`write_similarity_report` writes, for one batch,
  ``similarity.csv`` and ``similarity.html``: the pairs of students whose
  function for the same exercise is near-identical, with the figure.

Functions shorter than :data:`MIN_TOKENS` filtered tokens are left out: two
correct three-line functions look alike whoever wrote them.
"""

from __future__ import annotations

import ast
import csv
import functools
import hashlib
import html
import inspect
import io
import itertools
import json
from dataclasses import dataclass
from pathlib import Path

NOISE = 12
"""k: length (in filtered tokens) of the k-grams compared; matches shorter than this never count."""
GUARANTEE = 16
"""Matches at least this long are always found (winnowing window ``GUARANTEE - NOISE + 1``)."""
MIN_TOKENS = 120
"""Functions with fewer filtered tokens (about three lines of arithmetic) are not compared."""
PAIR_THRESHOLD = 0.75
"""Two students' functions are listed from this similarity on (mean of both directions).

Calibrated on ``tests/autograder/fixtures/similarity``: independently written
correct solutions of notebook 03 reach at most 0.57; renamed, reordered and
reformatted copies at least 0.85."""
REFERENCE_THRESHOLD = 0.6
"""A function is flagged ``copied from reference`` from this similarity to the reference on.

Calibrated on the same fixtures (fingerprints hashed the same in every
process): independent solutions reach at most 0.15, retyped and renamed
reference code at least 0.69 (a retyped ``slerp`` of an earlier version of
the reference, without the ``short_way`` branch)."""
PREFILTER = 0.3
"""Pairs sharing fewer than this share of winnowed fingerprints are not compared further."""
FLAG_COPIED = "copied from reference"
MAX_NOTEBOOK_BYTES = 20 * 1024 * 1024


@dataclass
class Fingerprint:
    """One function, normalized and fingerprinted."""

    code: str
    """The function as compared (docstring dropped, re-printed by ``ast.unparse``)."""
    tokens: int
    fingerprint: object


def normalized_source(node: ast.FunctionDef | ast.AsyncFunctionDef) -> str:
    """The function's code without its docstring, printed by ``ast.unparse``.

    Examples
    --------
    >>> node = ast.parse('def f(x):\\n    "doc"\\n    return (x +\\n  1)  # one').body[0]
    >>> print(normalized_source(node))
    def f(x):
        return x + 1
    """
    node = ast.parse(ast.unparse(node)).body[0]  # a copy
    body = node.body
    if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
            and isinstance(body[0].value.value, str):
        node.body = body[1:] or [ast.Pass()]
    return ast.unparse(node)


def _stable_hash(kgram: str) -> int:
    """A hash of one k-gram that is the same in every process.

    copydetect hashes k-grams with Python's ``hash()``, which is salted per
    process (PYTHONHASHSEED), so the same pair of functions scored 0.68 in
    one run and 0.73 in the next: a flag must not depend on that.
    """
    return int.from_bytes(hashlib.blake2b(kgram.encode("utf-8", "surrogatepass"), digest_size=8).digest(),
                          "big", signed=True)


def _deterministic_copydetect() -> None:
    import copydetect.utils

    copydetect.utils.hash = _stable_hash  # the module's global name, looked up before the builtin


def fingerprint(code: str) -> Fingerprint:
    """copydetect's fingerprint of ``code`` (Python), the same in every process."""
    from copydetect import CodeFingerprint

    _deterministic_copydetect()

    fp = CodeFingerprint("function.py", NOISE, GUARANTEE - NOISE + 1, fp=io.StringIO(code), language="python")
    return Fingerprint(code, len(fp.filtered_code), fp)


def similarity(a: Fingerprint, b: Fingerprint) -> float:
    """Share of the two functions' filtered code that the other one also has (mean of both), in [0, 1].

    Examples
    --------
    >>> f = fingerprint("def f(a, b):\\n    c = a * a + b * b - 2 * a * b\\n    return c / (a + b + 1)\\n")
    >>> g = fingerprint("def g(x, y):\\n    z = x * x + y * y - 2 * x * y\\n    return z / (x + y + 1)\\n")
    >>> similarity(f, g)
    1.0
    """
    from copydetect import compare_files

    _, (one, two), _ = compare_files(a.fingerprint, b.fingerprint)
    return round(float(one + two) / 2, 4)


def functions_in(nb_path: Path, names: set[str]) -> dict[str, Fingerprint]:
    """The last definition of each function in ``names`` found in a notebook, fingerprinted.

    Functions shorter than :data:`MIN_TOKENS` are left out; an unreadable
    notebook gives ``{}``.
    """
    from autograder.analysis import _python_source

    try:
        if nb_path.stat().st_size > MAX_NOTEBOOK_BYTES:
            return {}
        data = json.loads(nb_path.read_text(encoding="utf-8"))
        cells = data["cells"]
    except (OSError, ValueError, KeyError, TypeError):
        return {}
    found: dict[str, ast.FunctionDef] = {}
    for cell in cells if isinstance(cells, list) else []:
        if not isinstance(cell, dict) or cell.get("cell_type") != "code":
            continue
        source = cell.get("source", "")
        source = "".join(source) if isinstance(source, list) else str(source)
        try:
            tree = ast.parse(_python_source(source))
        except (SyntaxError, ValueError):
            continue
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name in names:
                found[node.name] = node
    return _fingerprinted({name: normalized_source(node) for name, node in found.items()})


def _fingerprinted(sources: dict[str, str]) -> dict[str, Fingerprint]:
    out = {}
    for name, code in sources.items():
        fp = fingerprint(code)
        if fp.tokens >= MIN_TOKENS:
            out[name] = fp
    return out


@functools.lru_cache(maxsize=256)
def reference_fingerprint(name: str) -> Fingerprint | None:
    """The fingerprint of ``artanim_ref.<name>`` (``None`` when it is too short or has no source)."""
    from autograder.student.reference_use import reference_function

    fn = reference_function(name)
    if fn is None:
        return None
    try:
        node = ast.parse(inspect.getsource(fn)).body[0]
    except (OSError, TypeError, SyntaxError, IndexError):
        return None
    node.decorator_list = []
    return _fingerprinted({name: normalized_source(node)}).get(name)


def copied_from_reference(nb_path: Path, names: list[str]) -> dict[str, float]:
    """Exercise functions of a notebook that are the reference's code: name -> similarity."""
    found = functions_in(nb_path, set(names))
    copies = {}
    for name, fp in found.items():
        ref = reference_fingerprint(name)
        if ref is not None:
            score = similarity(fp, ref)
            if score >= REFERENCE_THRESHOLD:
                copies[name] = score
    return copies


def mark_copies(result: dict, nb_path: Path | None) -> dict:
    """Add the flag ``copied from reference`` to the exercises of ``result`` that are (flag only)."""
    if nb_path is None:
        return result
    entries = {e["id"]: e for e in result.get("exercises", [])}
    try:
        copies = copied_from_reference(nb_path, list(entries))
    except ModuleNotFoundError as exc:
        result.setdefault("notes", []).append(f"copy check skipped: {exc.name} is not installed "
                                              "(pip install 'artanim[grade]')")
        return result
    except Exception as exc:  # a flag must never cost a grade
        result.setdefault("errors", []).append(f"copy check skipped ({type(exc).__name__})")
        return result
    for name, score in copies.items():
        entry = entries[name]
        if FLAG_COPIED not in entry["flags"]:
            entry["flags"].append(FLAG_COPIED)
            entry["copied_from_reference"] = score
    return result


@dataclass
class Pair:
    exercise: str
    student_a: str
    student_b: str
    similarity: float
    code_a: str
    code_b: str


def similar_pairs(functions: dict[str, dict[str, Fingerprint]], exercises: list[str],
                  threshold: float = PAIR_THRESHOLD) -> list[Pair]:
    """Pairs of students (``student -> name -> Fingerprint``) at or above ``threshold``, most similar first."""
    pairs = []
    for exercise in exercises:
        have = sorted(s for s, fns in functions.items() if exercise in fns)
        for a, b in itertools.combinations(have, 2):
            fa, fb = functions[a][exercise], functions[b][exercise]
            if not _may_match(fa, fb):
                continue
            score = similarity(fa, fb)
            if score >= threshold:
                pairs.append(Pair(exercise, a, b, score, fa.code, fb.code))
    pairs.sort(key=lambda p: (-p.similarity, p.exercise, p.student_a, p.student_b))
    return pairs


def _may_match(a: Fingerprint, b: Fingerprint) -> bool:
    """Cheap test before copydetect's comparison: enough winnowed fingerprints in common."""
    ha, hb = a.fingerprint.hashes, b.fingerprint.hashes
    smaller = min(len(ha), len(hb))
    return smaller > 0 and len(ha & hb) >= PREFILTER * smaller


def _csv_cell(value) -> str:
    text = str(value)
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def write_similarity_report(out_dir: Path, submissions_by_student: dict[str, Path | None],
                            assignment: str) -> list[Pair]:
    """Write ``out_dir/similarity.csv`` and ``out_dir/similarity.html`` for one batch.

    Parameters
    ----------
    out_dir : Path
        The batch's output folder.
    submissions_by_student : dict
        Student id -> the notebook graded for that student (``None``: none).
    assignment : str
        The assignment; its exercises are the functions compared.

    Returns
    -------
    list of Pair
        The pairs listed, most similar first.
    """
    from autograder.files import write_atomic
    from autograder.suites import get_suite

    exercises = [e.name for e in get_suite(assignment).exercises]
    functions = {}
    for student, path in submissions_by_student.items():
        if path is None:
            continue
        try:
            functions[student] = functions_in(Path(path), set(exercises))
        except Exception:  # one odd notebook must not cost the batch its report
            functions[student] = {}
    pairs = similar_pairs(functions, exercises)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["assignment", "exercise", "student_a", "student_b", "similarity"])
    for p in pairs:
        writer.writerow([_csv_cell(assignment), p.exercise, _csv_cell(p.student_a), _csv_cell(p.student_b),
                         f"{p.similarity:.3f}"])
    write_atomic(Path(out_dir) / "similarity.csv", buffer.getvalue())
    write_atomic(Path(out_dir) / "similarity.html", _html(assignment, pairs, len(functions)))
    return pairs


def _html(assignment: str, pairs: list[Pair], students: int) -> str:
    esc = html.escape
    rows = []
    for p in pairs:
        rows.append(
            f"<tr><td>{esc(p.exercise)}</td><td>{esc(p.student_a)}</td><td>{esc(p.student_b)}</td>"
            f"<td>{p.similarity:.0%}</td></tr>"
            f'<tr><td colspan="4"><div class="pair"><pre>{esc(p.code_a)}</pre><pre>{esc(p.code_b)}</pre>'
            "</div></td></tr>")
    body = ("".join(rows) if rows else
            '<tr><td colspan="4">No pair of students has near-identical functions.</td></tr>')
    return (
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\">"
        f"<title>Similar functions: {esc(assignment)}</title><style>"
        "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
        "td,th{border:1px solid #ccc;padding:4px 8px;text-align:left;vertical-align:top}"
        ".pair{display:flex;gap:1em}pre{margin:0;font-size:12px;background:#f6f8fa;padding:6px}"
        "</style></head><body>"
        f"<h1>Similar functions: {esc(assignment)}</h1>"
        f"<p>{students} notebook(s) compared, exercise by exercise, with copydetect (names and layout "
        f"ignored); pairs at {PAIR_THRESHOLD:.0%} similarity or more are listed. Functions shorter than "
        f"{MIN_TOKENS} tokens are not compared. A listed pair is a reason to look, not a verdict.</p>"
        "<table><tr><th>exercise</th><th>student</th><th>student</th><th>similarity</th></tr>"
        f"{body}</table></body></html>\n")


__all__ = ["FLAG_COPIED", "Pair", "copied_from_reference", "fingerprint", "functions_in", "mark_copies",
           "normalized_source", "similar_pairs", "similarity", "write_similarity_report"]
