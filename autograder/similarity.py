"""Copies: exercise functions that are the reference's, or another student's, after renaming.

The code compared is the code that ran (:mod:`autograder.ran_code`: the
definition of the function object the kernel called, its docstring dropped,
re-printed by ``ast.unparse``, so layout and comments do not count), stored
per exercise in ``result.json`` as ``code``. The comparison is copydetect's
(token winnowing, as in MOSS), with every name replaced by one symbol (so
renaming does not count either); reordered statements keep most of their
k-grams, so they still match.

- :func:`mark_copies` adds the flag ``copied from reference`` to the
  exercises of one result whose function is the reference implementation
  retyped: the reference's own code is found in it (also when its helpers
  were inlined around it), or the two are near-identical. A flag only: the
  score is unchanged.
- :func:`write_similarity_report` writes, for one batch, ``similarity.csv``
  and ``similarity.html``: the pairs of students whose function for the same
  exercise is near-identical, and the pairs whose wrong answers on the random
  cases agree to the last digit (:func:`wrong_answer_digests`), one row per
  pair of students first, the details folded below.

Thresholds depend on length and are calibrated on the functions in
``tests/autograder/fixtures/similarity`` (independent solutions of notebooks
03 and 05 by six writers, renamed and reordered copies, near copies of a
classmate's notebook 05, retypes of the reference with and without its
helpers inlined); ``benchmarks/calibrate_similarity.py`` prints the figures
and ``docs/grading.md`` quotes them. Lengths are those of copydetect's
*filtered code*: the code without whitespace and comments, every name
counted as one character (``return q * np.array([1.0, -1.0, -1.0, -1.0])``
is 31). Functions shorter than :data:`MIN_LENGTH` (a one-line answer) are not
compared: they look alike whoever wrote them.
"""

from __future__ import annotations

import csv
import functools
import hashlib
import html
import inspect
import io
import itertools
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

NOISE = 12
"""k: length (in characters of filtered code) of the k-grams compared; shorter matches never count."""
GUARANTEE = 16
"""Matches at least this long are always found (winnowing window ``GUARANTEE - NOISE + 1``)."""
MIN_LENGTH = 45
"""Functions with shorter filtered code (a one-line answer) are not compared."""
LONG_LENGTH = 120
"""From this length of filtered code (both functions) a pair is *long* for the pair threshold."""
PAIR_THRESHOLD = 0.75
"""Two students' long functions are listed from this similarity on (mean of both directions).

Calibrated: independent long solutions reach at most 0.69, renamed, reordered and near copies at least 0.87."""
SHORT_PAIR_THRESHOLD = 0.8
"""The same for a pair in which a function is shorter than :data:`LONG_LENGTH`.

Calibrated: independent short solutions reach at most 0.80: two answers that follow the
notebook's recipe for ``clamp_cone`` step by step look alike whoever wrote them (a reworded
copy of one reaches 0.75, under the threshold; every other short copy reaches 1.0)."""
REFERENCE_THRESHOLD = 0.4
"""A function is flagged ``copied from reference`` when this share of the reference's own code is
found in it, or the two reach this similarity (the larger of the two figures).

Calibrated: independent solutions reach at most 0.27; retypes of the reference at least 0.49
(``slerp`` retyped with its helpers inlined, which scored 0.47 as a similarity alone)."""
SHORT_REFERENCE_LENGTH = 80
"""References shorter than this (``quat_conj``'s one line) are only flagged at
:data:`SHORT_REFERENCE_THRESHOLD` of similarity: their code is what anyone writes."""
SHORT_REFERENCE_THRESHOLD = 0.6
"""Calibrated: the course's own solution of ``quat_conj`` reaches 0.57 against the reference's."""
MIN_SAME_WRONG_ANSWERS = 3
"""Two students' function for an exercise is listed when this many of its wrong answers on the random
cases are identical to the last digit (and none of them is a known mistake or a trivial answer)."""
PREFILTER = 0.3
"""Pairs sharing fewer than this share of winnowed fingerprints are not compared further."""
FLAG_COPIED = "copied from reference"


@dataclass
class Fingerprint:
    """One function, normalized and fingerprinted."""

    code: str
    """The function as compared (docstring dropped, re-printed by ``ast.unparse``)."""
    length: int
    """Length of the filtered code (see the module's docstring)."""
    fingerprint: object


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


def _shares(a: Fingerprint, b: Fingerprint) -> tuple[float, float]:
    """The share of ``a``'s filtered code found in ``b``, and of ``b``'s found in ``a``."""
    from copydetect import compare_files

    _, (one, two), _ = compare_files(a.fingerprint, b.fingerprint)
    return float(one), float(two)


def similarity(a: Fingerprint, b: Fingerprint) -> float:
    """Share of the two functions' filtered code that the other one also has (mean of both), in [0, 1].

    Examples
    --------
    >>> f = fingerprint("def f(a, b):\\n    c = a * a + b * b - 2 * a * b\\n    return c / (a + b + 1)\\n")
    >>> g = fingerprint("def g(x, y):\\n    z = x * x + y * y - 2 * x * y\\n    return z / (x + y + 1)\\n")
    >>> similarity(f, g)
    1.0
    """
    one, two = _shares(a, b)
    return round((one + two) / 2, 4)


def pair_threshold(a: Fingerprint, b: Fingerprint) -> float:
    """The similarity from which two students' functions are listed, for their length."""
    return PAIR_THRESHOLD if min(a.length, b.length) >= LONG_LENGTH else SHORT_PAIR_THRESHOLD


def comparable(codes: Iterable[str]) -> list[Fingerprint]:
    """The fingerprints of the codes long enough to compare."""
    found = []
    for code in codes:
        try:
            fp = fingerprint(code)
        except (RecursionError, MemoryError, ValueError):
            continue
        if fp.length >= MIN_LENGTH:
            found.append(fp)
    return found


# -- against the reference ----------------------------------------------------------------------
@functools.lru_cache(maxsize=256)
def reference_fingerprint(name: str) -> Fingerprint | None:
    """The fingerprint of ``artanim_ref.<name>`` (``None`` when it has no source)."""
    import ast

    from autograder.ran_code import compared_code
    from autograder.student.reference_use import reference_function

    fn = reference_function(name)
    if fn is None:
        return None
    try:
        node = ast.parse(inspect.getsource(fn)).body[0]
    except (OSError, TypeError, SyntaxError, IndexError):
        return None
    node.decorator_list = []
    code = compared_code(node)
    return fingerprint(code) if code else None


def reference_figure(fp: Fingerprint, ref: Fingerprint) -> float:
    """How much ``fp`` is the reference ``ref``: the larger of the share of the reference's code found
    in it and their similarity (for a short reference, the similarity only)."""
    mine, theirs = _shares(fp, ref)
    mean = (mine + theirs) / 2
    return round(mean if ref.length < SHORT_REFERENCE_LENGTH else max(theirs, mean), 4)


def reference_threshold(ref: Fingerprint) -> float:
    return SHORT_REFERENCE_THRESHOLD if ref.length < SHORT_REFERENCE_LENGTH else REFERENCE_THRESHOLD


def copied_from_reference(codes_by_name: dict[str, list[str]]) -> dict[str, float]:
    """Exercise functions that are the reference's code: name -> the figure (see :func:`reference_figure`)."""
    copies = {}
    for name, codes in codes_by_name.items():
        ref = reference_fingerprint(name)
        if ref is None:
            continue
        figures = [reference_figure(fp, ref) for fp in comparable(codes)]
        best = max(figures, default=0.0)
        if best >= reference_threshold(ref):
            copies[name] = best
    return copies


def mark_copies(result: dict) -> dict:
    """Add the flag ``copied from reference`` to the exercises of ``result`` whose ``code`` is (flag only)."""
    entries = {e["id"]: e for e in result.get("exercises", []) if e.get("code")}
    try:
        copies = copied_from_reference({name: entry["code"] for name, entry in entries.items()})
    except ModuleNotFoundError as exc:
        result.setdefault("notes", []).append(f"copy check skipped: {exc.name} is not installed "
                                              "(pip install 'artanim[grade]')")
        return result
    except Exception as exc:  # a flag must never cost a grade
        result.setdefault("notes", []).append(f"copy check skipped ({type(exc).__name__})")
        return result
    for name, score in copies.items():
        entry = entries[name]
        if FLAG_COPIED not in entry["flags"]:
            entry["flags"].append(FLAG_COPIED)
            entry["copied_from_reference"] = score
    return result


# -- identical wrong answers -----------------------------------------------------------------------
def _numbers(value) -> list[float] | None:
    """Every number in ``value`` (arrays, tuples, lists, scalars), or ``None`` when it holds anything else."""
    import numpy as np

    if isinstance(value, (tuple, list)):
        parts = [_numbers(v) for v in value]
        return None if any(p is None for p in parts) else [x for p in parts for x in p]
    try:
        arr = np.asarray(value)
    except Exception:
        return None
    if arr.dtype.kind not in "biuf":
        return None
    return [float(x) for x in arr.ravel()]


def _trivial(received, case) -> bool:
    """An answer that independent students give alike: not numbers, not finite, constant, or an argument."""
    import numpy as np

    numbers = _numbers(received)
    if not numbers or not np.all(np.isfinite(numbers)) or len(set(numbers)) <= 1:
        return True
    for arg in [*case.args, *case.kwargs.values()]:
        mine = _numbers(arg)
        if mine is not None and len(mine) == len(numbers) and np.array_equal(mine, numbers):
            return True
    return False


def wrong_answer_digests(results) -> dict[str, str]:
    """``{case name: digest}`` of the wrong answers on random cases that could only be shared by copying.

    A wrong answer counts when its case is random (its name starts with
    ``random``), no known mistake explains it, and it is not trivial (a
    constant, a non-finite value, one of the arguments). The digest is of
    its exact encoding: two answers share it only when equal to the last bit.
    """
    from autograder.student import codec

    digests = {}
    for r in results:
        if r.outcome != "failed" or r.misconception is not None or not r.case.name.startswith("random"):
            continue
        if _trivial(r.received, r.case):
            continue
        try:
            text = codec.dumps(r.received)
        except Exception:
            continue
        digests[r.case.name] = hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
    return digests


# -- pairs of students ------------------------------------------------------------------------------
@dataclass
class Pair:
    """Two students' work on one exercise that looks copied."""

    exercise: str
    student_a: str
    student_b: str
    similarity: float
    """The code's similarity (0 when only the answers agree)."""
    code_a: str = ""
    code_b: str = ""
    same_wrong_answers: int = 0
    """Random cases on which both gave the same non-trivial wrong answer, to the last digit."""

    @property
    def signal(self) -> str:
        parts = []
        if self.code_a:
            parts.append("code")
        if self.same_wrong_answers:
            parts.append("wrong answers")
        return " and ".join(parts)


def similar_pairs(functions: dict[str, dict[str, list[Fingerprint]]], exercises: list[str],
                  wrong: dict[str, dict[str, dict[str, str]]] | None = None) -> list[Pair]:
    """Pairs of students whose function for one exercise is near-identical, or whose wrong answers agree.

    ``functions`` is ``student -> exercise -> fingerprints`` (of the code that
    ran), ``wrong`` is ``student -> exercise -> {case: digest}``. Most similar first.
    """
    wrong = wrong or {}
    found: dict[tuple[str, str, str], Pair] = {}
    for exercise in exercises:
        have = sorted(s for s, fns in functions.items() if fns.get(exercise))
        for a, b in itertools.combinations(have, 2):
            best = None
            for fa, fb in itertools.product(functions[a][exercise], functions[b][exercise]):
                if not _may_match(fa, fb):
                    continue
                score = similarity(fa, fb)
                if score >= pair_threshold(fa, fb) and (best is None or score > best[0]):
                    best = (score, fa.code, fb.code)
            if best is not None:
                found[(exercise, a, b)] = Pair(exercise, a, b, *best)
        answered = sorted(s for s in wrong if wrong[s].get(exercise))
        for a, b in itertools.combinations(answered, 2):
            da, db = wrong[a][exercise], wrong[b][exercise]
            same = sum(1 for case, digest in da.items() if db.get(case) == digest)
            if same >= MIN_SAME_WRONG_ANSWERS:
                pair = found.setdefault((exercise, a, b), Pair(exercise, a, b, 0.0))
                pair.same_wrong_answers = same
    return sorted(found.values(), key=lambda p: (-p.similarity, -p.same_wrong_answers, p.exercise,
                                                 p.student_a, p.student_b))


def _may_match(a: Fingerprint, b: Fingerprint) -> bool:
    """Cheap test before copydetect's comparison: enough winnowed fingerprints in common."""
    ha, hb = a.fingerprint.hashes, b.fingerprint.hashes
    smaller = min(len(ha), len(hb))
    return smaller > 0 and len(ha & hb) >= PREFILTER * smaller


@dataclass
class StudentPair:
    """One line of the report's summary: two students and everything that links them."""

    student_a: str
    student_b: str
    pairs: list[Pair]

    @property
    def exercises(self) -> list[str]:
        return sorted({p.exercise for p in self.pairs})

    @property
    def highest(self) -> float:
        return max(p.similarity for p in self.pairs)

    @property
    def same_wrong_answers(self) -> int:
        return sum(p.same_wrong_answers for p in self.pairs)


def by_students(pairs: list[Pair]) -> list[StudentPair]:
    """The pairs grouped by pair of students: most exercises shared first, then the highest figure."""
    groups: dict[tuple[str, str], list[Pair]] = {}
    for p in pairs:
        groups.setdefault((p.student_a, p.student_b), []).append(p)
    rows = [StudentPair(a, b, ps) for (a, b), ps in groups.items()]
    return sorted(rows, key=lambda r: (-len(r.exercises), -r.highest, -r.same_wrong_answers,
                                       r.student_a, r.student_b))


def _csv_cell(value) -> str:
    text = str(value)
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def write_similarity_report(out_dir: Path, results: dict[str, dict], assignment: str) -> list[Pair]:
    """Write ``out_dir/similarity.csv`` and ``out_dir/similarity.html`` for one batch.

    Parameters
    ----------
    out_dir : Path
        The batch's output folder.
    results : dict
        Student -> that student's ``result.json`` dictionary (its exercises'
        ``code`` and ``wrong_answers`` are compared).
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
    functions: dict[str, dict[str, list[Fingerprint]]] = {}
    wrong: dict[str, dict[str, dict[str, str]]] = {}
    for student, result in results.items():
        entries = {e.get("id"): e for e in result.get("exercises", []) if isinstance(e, dict)}
        functions[student] = {name: comparable(entries[name].get("code") or [])
                              for name in exercises if name in entries}
        wrong[student] = {name: dict(entries[name].get("wrong_answers") or {})
                          for name in exercises if name in entries}
    pairs = similar_pairs(functions, exercises, wrong)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["assignment", "exercise", "student_a", "student_b", "similarity", "same_wrong_answers"])
    for p in pairs:
        writer.writerow([_csv_cell(assignment), p.exercise, _csv_cell(p.student_a), _csv_cell(p.student_b),
                         f"{p.similarity:.3f}", p.same_wrong_answers])
    write_atomic(Path(out_dir) / "similarity.csv", buffer.getvalue())
    compared = sum(1 for fns in functions.values() if any(fns.values()))
    write_atomic(Path(out_dir) / "similarity.html", _html(assignment, pairs, compared))
    return pairs


_STYLE = ("body{font-family:sans-serif;margin:2em;max-width:80em}table{border-collapse:collapse;margin:1em 0}"
          "td,th{border:1px solid #ccc;padding:4px 8px;text-align:left;vertical-align:top}"
          "details{margin:.6em 0}summary{cursor:pointer}"
          ".pair{display:grid;grid-template-columns:1fr 1fr;gap:1em}"
          "pre{margin:0;font-size:12px;background:#f6f8fa;padding:6px;overflow-x:auto;white-space:pre}")


def _figure(p: Pair) -> str:
    parts = []
    if p.code_a:
        parts.append(f"code {p.similarity:.0%}")
    if p.same_wrong_answers:
        parts.append(f"{p.same_wrong_answers} identical wrong answers")
    return ", ".join(parts)


def _html(assignment: str, pairs: list[Pair], students: int) -> str:
    esc = html.escape
    rows = by_students(pairs)
    summary = "".join(
        f"<tr><td>{esc(r.student_a)}</td><td>{esc(r.student_b)}</td><td>{len(r.exercises)}</td>"
        f"<td>{r.highest:.0%}</td><td>{r.same_wrong_answers or ''}</td>"
        f"<td>{esc(', '.join(r.exercises))}</td></tr>" for r in rows)
    details = []
    for r in rows:
        inner = []
        for p in sorted(r.pairs, key=lambda p: p.exercise):
            code = (f'<div class="pair"><pre>{esc(p.code_a)}</pre><pre>{esc(p.code_b)}</pre></div>'
                    if p.code_a else "<p>Only the wrong answers agree; the code is not near-identical.</p>")
            inner.append(f"<details><summary><code>{esc(p.exercise)}</code>: {esc(_figure(p))}</summary>"
                         f"{code}</details>")
        details.append(f"<details><summary><b>{esc(r.student_a)}</b> and <b>{esc(r.student_b)}</b>: "
                       f"{len(r.exercises)} exercise(s)</summary>{''.join(inner)}</details>")
    table = ("<table><tr><th>student</th><th>student</th><th>exercises shared</th><th>highest similarity</th>"
             f"<th>identical wrong answers</th><th>which</th></tr>{summary}</table>" if rows else
             "<p>No pair of students has near-identical functions or identical wrong answers.</p>")
    return (
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\">"
        f"<title>Similar functions: {esc(assignment)}</title><style>{_STYLE}</style></head><body>"
        f"<h1>Similar functions: {esc(assignment)}</h1>"
        f"<p>{students} notebook(s) compared, exercise by exercise, on the code that ran, with copydetect (names "
        f"and layout ignored): long functions from {PAIR_THRESHOLD:.0%} similarity, short ones from "
        f"{SHORT_PAIR_THRESHOLD:.0%}, one-line answers not at all; and wrong answers on the "
        f"random cases that agree to the last digit on {MIN_SAME_WRONG_ANSWERS} cases or more. A listed pair is a "
        "reason to look, not a verdict.</p>"
        f"<h2>Pairs of students</h2>{table}"
        + (f"<h2>Details</h2>{''.join(details)}" if rows else "")
        + "</body></html>\n")


def codes_in_notebook(nb_path: Path, names: set[str]) -> dict[str, list[str]]:
    """Every definition of each function in ``names`` in a notebook file, as compared (for tools and tests;
    the grader compares the code that ran). An unreadable notebook gives ``{}``."""
    import ast
    import json

    from autograder.analysis import _python_source
    from autograder.ran_code import compared_code

    try:
        cells = json.loads(Path(nb_path).read_text(encoding="utf-8"))["cells"]
    except (OSError, ValueError, KeyError, TypeError):
        return {}
    found: dict[str, list[str]] = {}
    for cell in cells if isinstance(cells, list) else []:
        if not isinstance(cell, dict) or cell.get("cell_type") != "code":
            continue
        source = cell.get("source", "")
        source = "".join(source) if isinstance(source, list) else str(source)
        try:
            tree = ast.parse(_python_source(source))
        except (SyntaxError, ValueError, RecursionError, MemoryError):
            continue
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name in names:
                code = compared_code(node)
                if code:
                    found.setdefault(node.name, []).append(code)
    return found


__all__ = ["FLAG_COPIED", "Pair", "StudentPair", "by_students", "codes_in_notebook", "copied_from_reference",
           "fingerprint", "mark_copies", "similar_pairs", "similarity", "wrong_answer_digests",
           "write_similarity_report"]
