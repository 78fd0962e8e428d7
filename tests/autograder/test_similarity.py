"""Copy detection, calibrated on fixtures: independent solutions never flag, renamed, reordered and near
copies (of a classmate or of the reference, its helpers inlined or not) always do, short functions too;
identical wrong answers are a second signal; the report opens with one row per pair of students."""

import ast
import csv
import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

from autograder import similarity
from autograder.ran_code import compared_code
from autograder.similarity import FLAG_COPIED, mark_copies, write_similarity_report, wrong_answer_digests
from autograder.student.case import Case
from autograder.student.judge import CaseResult
from autograder.student.stored import MisconceptionHint

HERE = Path(__file__).parent
FIXTURES = HERE / "fixtures" / "similarity"
REPO = HERE.parents[1]
EX03 = ["quat_mul", "quat_conj", "quat_inv", "axis_angle_to_quat", "quat_rotate", "quat_to_matrix",
        "matrix_to_quat", "slerp"]
EX05 = ["quat_to_axis_angle", "swing_angle", "twist_angle", "clamp_cone", "clamp_twist"]
LONG03 = ["axis_angle_to_quat", "quat_rotate", "quat_to_matrix", "matrix_to_quat", "slerp", "quat_mul"]


def _calibration():
    spec = importlib.util.spec_from_file_location("calibrate_similarity",
                                                  REPO / "benchmarks" / "calibrate_similarity.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


CALIBRATION = _calibration()
WRITERS = CALIBRATION.writers()


def result_of(writer: str, names, **wrong) -> dict:
    """A result.json whose exercises ran the writer's functions (``code``), with ``wrong_answers``."""
    functions = WRITERS[writer]
    return {"exercises": [{"id": n, "score": 1.0, "flags": [], "code": [functions[n]] if n in functions else [],
                           "wrong_answers": wrong.get(n, {})} for n in names]}


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_renamed_reordered_copy_is_listed_and_independent_solutions_are_not(tmp_path):
    results = {w: result_of(w, EX03) for w in ("dana", "emil", "frank", "hana", "ivan", "jules")}
    results["sol"] = result_of("solution 03", EX03)
    pairs = write_similarity_report(tmp_path, results, "03_quaternions")
    rows = _rows(tmp_path / "similarity.csv")
    listed = {(r["exercise"], r["student_a"], r["student_b"]) for r in rows}
    assert {(name, "frank", "sol") for name in LONG03} <= listed
    assert {(a, b) for _, a, b in listed} == {("frank", "sol")}, listed
    assert [p.similarity for p in pairs] == sorted((p.similarity for p in pairs), reverse=True)
    page = (tmp_path / "similarity.html").read_text()
    assert "frank" in page and "quat_to_matrix" in page and "dana" not in page


def test_a_near_copy_of_short_functions_is_found_on_every_exercise_it_copied(tmp_path):
    # notebook 05: every exercise is a short function (the solution's filtered code is 77 to 135 long, a near
    # copy's shorter); a copy was found on one exercise of five while functions under 120 were not compared
    results = {w: result_of(w, EX05) for w in ("hana", "ivan", "jules", "kim", "leo")}
    results["sol"] = result_of("solution 05", EX05)
    write_similarity_report(tmp_path, results, "05_joint_constraints")
    listed = {(r["student_a"], r["student_b"], r["exercise"]) for r in _rows(tmp_path / "similarity.csv")}
    # leo's reworded clamp_cone is as close to ivan's as two honest answers that follow the notebook's
    # step-by-step recipe are to each other: it cannot be listed without listing those
    assert listed == {("kim", "sol", name) for name in EX05} | {("ivan", "leo", name) for name in EX05
                                                                 if name != "clamp_cone"}


def test_one_line_functions_are_not_compared(tmp_path):
    one_liner = "def quat_conj(q):\n    return q * np.array([1.0, -1.0, -1.0, -1.0])"
    results = {s: {"exercises": [{"id": "quat_conj", "code": [one_liner], "flags": []}]} for s in ("a", "b")}
    assert write_similarity_report(tmp_path, results, "03_quaternions") == []


def test_the_report_opens_with_one_row_per_pair_of_students_and_folds_the_detail(tmp_path):
    results = {w: result_of(w, EX05) for w in ("hana", "kim", "leo", "ivan")}
    results["sol"] = result_of("solution 05", EX05)
    write_similarity_report(tmp_path, results, "05_joint_constraints")
    page = (tmp_path / "similarity.html").read_text()
    summary = page.split("<h2>Pairs of students</h2>")[1].split("<h2>Details</h2>")[0]
    rows = re.findall(r"<tr><td>([^<]+)</td><td>([^<]+)</td><td>(\d+)</td><td>(\d+)%</td>", summary)
    assert [(a, b, int(n)) for a, b, n, _ in rows] == [("kim", "sol", 5), ("ivan", "leo", 4)]
    assert "<pre>" not in summary                       # no code in the summary: it stays narrow
    details = page.split("<h2>Details</h2>")[1]
    assert details.count("<details>") == 2 + 9 and details.count("<pre>") == 18
    assert "white-space:pre" in page and "overflow-x:auto" in page


def _failed(case: str, received, misconception=None) -> CaseResult:
    return CaseResult(Case(case, (np.array([1.0, 0.0, 0.0, 0.0]),)), "failed", received=received,
                      misconception=misconception)


def test_only_wrong_answers_that_copying_explains_are_kept():
    odd = np.array([0.1234567, 0.7, -0.2, 0.3])
    digests = wrong_answer_digests([
        _failed("random 0", odd),
        _failed("random 1", odd, MisconceptionHint("reversed product order", "q ⊗ p")),   # a known mistake
        _failed("random 2", np.zeros(4)),                                                   # a constant
        _failed("random 3", np.array([1.0, 0.0, 0.0, 0.0])),                               # the argument
        _failed("identity", odd),                                                           # a named case
        CaseResult(Case("random 4"), "error", detail="ValueError")])
    assert list(digests) == ["random 0"]
    assert digests["random 0"] != wrong_answer_digests([_failed("random 0", odd + 1e-16 * 8)])["random 0"]


def test_identical_wrong_answers_pair_students_whose_code_differs(tmp_path):
    same = {f"random {i}": f"{i:016x}" for i in range(4)}
    results = {"hana": result_of("hana", EX05, twist_angle=same),
               "jules": result_of("jules", EX05, twist_angle=same),
               "ivan": result_of("ivan", EX05, twist_angle={**dict(list(same.items())[:2]), "random 3": "f" * 16})}
    pairs = write_similarity_report(tmp_path, results, "05_joint_constraints")
    assert [(p.student_a, p.student_b, p.exercise, p.similarity, p.same_wrong_answers) for p in pairs] == [
        ("hana", "jules", "twist_angle", 0.0, 4)]
    rows = _rows(tmp_path / "similarity.csv")
    assert rows == [{"assignment": "05_joint_constraints", "exercise": "twist_angle", "student_a": "hana",
                     "student_b": "jules", "similarity": "0.000", "same_wrong_answers": "4"}]
    assert "4 identical wrong answers" in (tmp_path / "similarity.html").read_text()


def test_untrusted_names_are_neutralised(tmp_path):
    results = {"=HYPERLINK(1)": result_of("frank", EX03), "<b>x</b>": result_of("solution 03", EX03)}
    write_similarity_report(tmp_path, results, "03_quaternions")
    rows = _rows(tmp_path / "similarity.csv")
    assert rows and all(r["student_b"] == "'=HYPERLINK(1)" or r["student_a"] == "'=HYPERLINK(1)" for r in rows)
    page = (tmp_path / "similarity.html").read_text()
    assert "<b>x</b>" not in page and "&lt;b&gt;x&lt;/b&gt;" in page


def test_empty_batch_writes_a_report_that_says_so(tmp_path):
    write_similarity_report(tmp_path, {"a": {"exercises": []}}, "03_quaternions")
    assert _rows(tmp_path / "similarity.csv") == []
    assert "No pair of students" in (tmp_path / "similarity.html").read_text()


@pytest.mark.parametrize("writer, names", [("gina", ["quat_mul", "slerp", "quat_to_matrix"]),
                                           ("lena", ["slerp", "quat_to_axis_angle", "twist_angle"])])
def test_retyped_reference_is_flagged_copied_and_keeps_its_score(writer, names):
    # lena's slerp is ref.slerp retyped with its helpers inlined: 0.47 as a similarity alone
    result = mark_copies(result_of(writer, EX03 + EX05))
    flagged = {e["id"] for e in result["exercises"] if FLAG_COPIED in e["flags"]}
    assert flagged == set(names)
    assert all(e["score"] == 1.0 for e in result["exercises"])
    assert all(e["copied_from_reference"] >= similarity.REFERENCE_THRESHOLD
               for e in result["exercises"] if e["id"] in names)


@pytest.mark.parametrize("writer", ["dana", "emil", "frank", "hana", "ivan", "jules", "kim", "leo",
                                    "solution 03", "solution 05"])
def test_independent_code_is_not_flagged_as_the_reference(writer):
    result = mark_copies(result_of(writer, EX03 + EX05))
    assert not [e["id"] for e in result["exercises"] if e["flags"]]


def test_a_function_too_deep_to_print_is_left_out_not_fatal():
    deep = ast.parse("def quat_mul(p, q):\n    return " + " + ".join(["p"] * 1200)).body[0]
    assert compared_code(deep) is None
    result = mark_copies({"exercises": [{"id": "quat_mul", "flags": [], "code": ["def quat_mul(p q"]}]})
    assert result["exercises"][0]["flags"] == []


def test_the_calibration_in_the_docs_is_the_measured_one():
    text = (REPO / "docs" / "grading.md").read_text().split("<!-- calibration -->", 1)[1]
    table = "\n".join(line for line in text.split("\n\n", 2)[1].splitlines() if line.startswith("|"))
    assert table == CALIBRATION.table(), "run python benchmarks/calibrate_similarity.py and update docs/grading.md"


def test_the_thresholds_separate_independent_solutions_from_copies():
    found = WRITERS
    pairs, refs = CALIBRATION.pair_rows(found), CALIBRATION.reference_rows(found)
    for row in pairs:
        listed = row["figure"] >= row["threshold"]
        recipe = row["function"] == "clamp_cone" and {row["a"], row["b"]} == {"ivan", "leo"}  # see above
        assert listed == (row["kind"] == "copy" and not recipe), row
    for row in refs:
        ref = similarity.reference_fingerprint(row["function"])
        flagged = row["figure"] >= similarity.reference_threshold(ref)
        short = ref.length < similarity.SHORT_REFERENCE_LENGTH
        assert flagged == (row["kind"] == "retype" and not short), row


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
