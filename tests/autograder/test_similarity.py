"""Copy detection, calibrated on fixtures: independent solutions never flag, renamed and
reordered copies (of a classmate or of the reference) always do."""

import ast
import csv
from pathlib import Path

import nbformat
import pytest

from autograder import similarity
from autograder.similarity import FLAG_COPIED, mark_copies, write_similarity_report

HERE = Path(__file__).parent
FIXTURES = HERE / "fixtures" / "similarity"
REPO = HERE.parents[1]
SOLUTION = REPO / "solutions" / "03_quaternions.ipynb"
LONG = ["axis_angle_to_quat", "quat_rotate", "quat_to_matrix", "matrix_to_quat", "slerp", "quat_mul"]


def notebook_from(py: Path, folder: Path, extra: str = "") -> Path:
    """One cell per top-level statement of a fixture module, as a student's notebook."""
    source = py.read_text()
    tree = ast.parse(source)
    cells = [nbformat.v4.new_code_cell(ast.get_source_segment(source, node)) for node in tree.body]
    if extra:
        cells.append(nbformat.v4.new_code_cell(extra))
    path = folder / f"{py.stem}.ipynb"
    nbformat.write(nbformat.v4.new_notebook(cells=cells), path)
    return path


@pytest.fixture
def batch(tmp_path):
    conj = "def quat_conj(q):\n    return q * np.array([1.0, -1.0, -1.0, -1.0])\n"
    students = {name: notebook_from(FIXTURES / f"{name}.py", tmp_path, extra=conj)
                for name in ("dana", "emil", "frank")}
    students["sol"] = SOLUTION
    students["nobody"] = None
    return tmp_path, students


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_renamed_reordered_copy_is_listed_and_independent_solutions_are_not(batch):
    out, students = batch
    pairs = write_similarity_report(out, students, "03_quaternions")
    rows = _rows(out / "similarity.csv")
    assert {(r["exercise"], r["student_a"], r["student_b"]) for r in rows} == {
        (name, "frank", "sol") for name in LONG}
    assert all(float(r["similarity"]) >= similarity.PAIR_THRESHOLD for r in rows)
    assert [p.similarity for p in pairs] == sorted((p.similarity for p in pairs), reverse=True)
    page = (out / "similarity.html").read_text()
    assert "frank" in page and "quat_to_matrix" in page and "dana" not in page


def test_short_functions_are_not_compared(batch):
    # quat_conj is the same one-liner in three notebooks: too short to mean anything
    out, students = batch
    write_similarity_report(out, students, "03_quaternions")
    assert not [r for r in _rows(out / "similarity.csv") if r["exercise"] == "quat_conj"]


def test_untrusted_names_are_neutralised(tmp_path):
    copy = notebook_from(FIXTURES / "frank.py", tmp_path)
    write_similarity_report(tmp_path, {"=HYPERLINK(1)": copy, "<b>x</b>": SOLUTION}, "03_quaternions")
    rows = _rows(tmp_path / "similarity.csv")
    assert rows and all(r["student_b"] == "'=HYPERLINK(1)" or r["student_a"] == "'=HYPERLINK(1)" for r in rows)
    page = (tmp_path / "similarity.html").read_text()
    assert "<b>x</b>" not in page and "&lt;b&gt;x&lt;/b&gt;" in page


def test_empty_batch_writes_a_report_that_says_so(tmp_path):
    write_similarity_report(tmp_path, {"a": None}, "03_quaternions")
    assert _rows(tmp_path / "similarity.csv") == []
    assert "No pair of students" in (tmp_path / "similarity.html").read_text()


def _result(names):
    return {"exercises": [{"id": n, "score": 1.0, "flags": []} for n in names]}


def test_retyped_reference_is_flagged_copied_and_keeps_its_score(tmp_path):
    copy = notebook_from(FIXTURES / "gina.py", tmp_path)
    result = mark_copies(_result(["quat_mul", "slerp", "quat_to_matrix", "quat_conj"]), copy)
    flagged = {e["id"] for e in result["exercises"] if FLAG_COPIED in e["flags"]}
    assert flagged == {"quat_mul", "slerp", "quat_to_matrix"}
    assert all(e["score"] == 1.0 for e in result["exercises"])


@pytest.mark.parametrize("student", ["dana", "emil", "frank"])
def test_independent_code_is_not_flagged_as_the_reference(tmp_path, student):
    path = notebook_from(FIXTURES / f"{student}.py", tmp_path)
    result = mark_copies(_result(LONG), path)
    assert not [e["id"] for e in result["exercises"] if e["flags"]]


def test_solution_notebook_is_not_the_reference():
    result = mark_copies(_result(LONG), SOLUTION)
    assert not [e["id"] for e in result["exercises"] if e["flags"]]


def test_unreadable_notebook_gives_no_flag(tmp_path):
    bad = tmp_path / "bad.ipynb"
    bad.write_text("{not json")
    assert mark_copies(_result(["quat_mul"]), bad)["exercises"][0]["flags"] == []


def test_similarity_is_the_same_in_every_process():
    # copydetect hashes with the salted builtin hash(): without a stable hash the figure moved with PYTHONHASHSEED
    import os
    import subprocess
    import sys

    code = ("from autograder.similarity import fingerprint, similarity\n"
            "a = fingerprint('''def f(q0, q1, t):\\n    d = q0 @ q1\\n    w = (1 - t) * q0 + t * q1 * d\\n"
            "    n = (w * w).sum() ** 0.5 + d * d - 3 * t\\n    return w / n + q0 * q1 - d / (t + 1)\\n''')\n"
            "b = fingerprint('''def g(p, q, s):\\n    c = p @ q\\n    r = (1 - s) * p + s * q * c\\n"
            "    m = (r * r).sum() ** 0.5 + c * c - 3 * s\\n    return m / r - p * q + c / (s - 1)\\n''')\n"
            "print(similarity(a, b))")
    figures = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                              env={**os.environ, "PYTHONHASHSEED": str(seed)}).stdout.strip()
               for seed in (1, 2, 3, 4, 5)}
    assert len(figures) == 1, figures
