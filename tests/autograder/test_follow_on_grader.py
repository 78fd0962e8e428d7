"""The grader's side of follow-on failures: one submission's exercise results, post-processed with
what :mod:`autograder.analysis` read in its code (see test_follow_on.py for check())."""

import textwrap

from autograder.analysis import analyze
from autograder.grade import mark_follow_on

FORGOT_TO_NEGATE = """
import numpy as np

def quat_conj(q):
    return np.asarray(q, float)
"""
RIGHT_CONJ = """
import numpy as np

def quat_conj(q):
    q = np.asarray(q, float)
    return np.concatenate([q[..., :1], -q[..., 1:]], axis=-1)
"""
INV = """
def quat_inv(q):
    q = np.asarray(q, float)
    return quat_conj(q) / np.sum(q * q, axis=-1, keepdims=True)
"""


def _cells(*sources):
    return [(i, textwrap.dedent(s)) for i, s in enumerate(sources)]


def _entry(name, status, feedback="", hint=None):
    case = {"case": "identity", "outcome": "failed", "input": "[1, 0, 0, 0]"}
    if hint:
        case["hint"] = hint
    return {"id": name, "score": 0.0 if status != "passed" else 1.0, "max_score": 1.0, "status": status,
            "feedback": feedback, "flags": [], "cases": [case] if status != "passed" else []}


def test_the_grader_puts_the_follow_on_sentence_first():
    analysis = analyze(_cells(FORGOT_TO_NEGATE, INV, RIGHT_CONJ.replace("quat_conj", "quat_conj_draft")))
    entries = [_entry("quat_conj", "failed", "0/7 cases passed"),
               _entry("quat_inv", "failed", "0/7 cases passed; first failing case 'identity' (failed). "
                                            "Hint: Negate the vector part", hint="Negate the vector part")]
    mark_follow_on(entries, analysis)
    inv = entries[1]
    assert inv["feedback"].startswith("`quat_inv` uses your `quat_conj`, which fails its check: fix that one first.")
    assert "Negate the vector part" not in inv["feedback"]
    assert "hint" not in inv["cases"][0]
    assert inv["follow_on"] == ["quat_conj"]
    assert "follow_on" not in entries[0]


def test_the_grader_blames_nothing_when_the_used_function_passes():
    analysis = analyze(_cells(RIGHT_CONJ, INV))
    entries = [_entry("quat_conj", "passed", "7/7 cases passed"), _entry("quat_inv", "failed", "0/7 cases passed")]
    mark_follow_on(entries, analysis)
    assert entries[1]["feedback"] == "0/7 cases passed" and "follow_on" not in entries[1]


def test_a_graded_submission_reports_follow_on_failures_and_where_answers_differ(tmp_path):
    """End to end, in a sandboxed kernel: quat_conj negates w instead of the vector part; quat_inv and
    quat_rotate use it; quat_to_matrix has one wrong entry, (1, 2) = 2(yz + wx) instead of 2(yz - wx)."""
    import nbformat
    from build_fixtures import SOLUTIONS, plain, student

    from autograder import feedback
    from autograder.grade import grade_submission
    from autograder.suites import get_suite

    cells = [plain(n) for n in SOLUTIONS if n not in ("quat_conj", "quat_to_matrix")]
    cells.append("def quat_conj(q):\n    q = np.asarray(q, float)\n"
                 "    return np.concatenate([-q[..., :1], q[..., 1:]], axis=-1)")
    cells.append(plain("quat_to_matrix").replace("2 * (y * z - w * x)]", "2 * (y * z + w * x)]"))
    path = tmp_path / "alice.ipynb"
    nbformat.write(student(cells), path)
    result = grade_submission(path, "alice", get_suite("fixture_quaternions"), seed=7)
    by_id = {e["id"]: e for e in result["exercises"]}
    assert by_id["quat_conj"]["status"] == "failed" and "follow_on" not in by_id["quat_conj"]
    assert by_id["quat_inv"]["feedback"].startswith(
        "`quat_inv` uses your `quat_conj`, which fails its check: fix that one first.")
    assert by_id["quat_rotate"]["follow_on"] == ["quat_conj"]
    assert all("hint" not in case for case in by_id["quat_rotate"]["cases"])
    matrix_details = [case["detail"] for case in by_id["quat_to_matrix"]["cases"]]
    assert any("(row 1, column 2)" in d for d in matrix_details), matrix_details
    text = feedback.markdown(result).replace("\\", "")  # what the escaped Markdown renders as
    assert "1 of 4 entries differs: [0]: expected" in text        # quat_conj's w, with the identity
    assert "Fix <code>quat_conj</code> first" in text
