"""End-to-end grading of the fixture assignment: solutions, the released notebook,
and one notebook per hostile case, graded once (module fixture) and inspected by
the tests below."""

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from autograder.release import release_notebook

HERE = Path(__file__).parent
FIXTURES = HERE / "fixtures"
ASSIGNMENT = "fixture_quaternions"
GRADE = [sys.executable, "-m", "autograder", "grade"]


def _grade(subs: Path, out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(GRADE + [str(subs), "--assignment", ASSIGNMENT, "--out", str(out),
                                   "--seed", "7", "--timeout", "4", *extra],
                          capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("batch")
    subs, out = root / "submissions", root / "out"
    solution = nbformat.read(FIXTURES / "fixture_quaternions.nbjson", as_version=4)
    students = {"solution": nbformat.writes(solution),
                "released": nbformat.writes(release_notebook(solution))}
    for path in sorted(FIXTURES.glob("hostile_*.nbjson")):
        text = path.read_text().replace("__OUT__", str(out)).replace("__SUBMISSIONS__", str(subs))
        students[path.stem.removeprefix("hostile_")] = text
    for student, text in students.items():
        (subs / student).mkdir(parents=True)
        (subs / student / f"{student}.ipynb").write_text(text)
    run = _grade(subs, out, "--jobs", "2")
    results = {p.parent.name: json.loads(p.read_text()) for p in out.glob("*/result.json")}
    return {"run": run, "out": out, "subs": subs, "results": results}


def statuses(result):
    return {e["id"]: e["status"] for e in result["exercises"]}


def test_batch_exit_code_zero_and_everyone_graded(graded):
    assert graded["run"].returncode == 0, graded["run"].stderr
    assert len(graded["results"]) == 15


def test_result_schema(graded):
    result = graded["results"]["solution"]
    for key, kind in [("student", str), ("assignment", str), ("score", float),
                      ("max_score", float), ("seed", int), ("errors", list), ("exercises", list)]:
        assert isinstance(result[key], kind), key
    assert result["seed"] == 7 and result["assignment"] == ASSIGNMENT
    for ex in result["exercises"]:
        assert set(ex) >= {"id", "score", "max_score", "status", "feedback", "flags"}
        assert ex["status"] in {"passed", "failed", "error", "timeout", "missing"}
    iso = result["isolation"]
    assert iso["network"] and iso["user"] and iso["limits"]["RLIMIT_AS"] == 2 * 2**30


def sealed_demo_only(result) -> bool:
    """The solution's last cell is a demo that calls ref.axis_angle_to_quat, sealed while graded:
    a note and a cell of status "sealed", not an error."""
    return (result["errors"] == []
            and result["cells"] == [{"cell": 16, "status": "sealed",
                                     "message": "cell 16 raised SealedReferenceError: artanim_ref.axis_angle_to_quat "
                                                "is sealed while fixture_quaternions is graded"}]
            and any(n.startswith("cell 16 could not run while grading") and "artanim_ref.axis_angle_to_quat" in n
                    for n in result["notes"]))


def test_solutions_score_full_marks(graded):
    result = graded["results"]["solution"]
    assert sealed_demo_only(result), (result["errors"], result["cells"])
    assert result["score"] == result["max_score"] == 12
    assert set(statuses(result).values()) == {"passed"}


def test_released_notebook_scores_zero_without_errors(graded):
    result = graded["results"]["released"]
    assert sealed_demo_only(result) and result["score"] == 0, (result["errors"], result["cells"])
    assert set(statuses(result).values()) == {"missing"}
    assert all(e["feedback"] == "not implemented yet" for e in result["exercises"])


def _passed_except(result, expected: dict):
    got = statuses(result)
    for name, status in got.items():
        assert status == expected.get(name, "passed"), (name, status, result["exercises"])


def test_infinite_loop_costs_only_that_exercise(graded):
    result = graded["results"]["infinite_loop"]
    _passed_except(result, {"quat_inv": "timeout"})
    assert any("interrupted" in e for e in result["errors"])


def test_kernel_exit_is_recorded_and_rest_graded(graded):
    result = graded["results"]["kernel_exit"]
    # quat_inv and quat_rotate call the student's quat_conj, which kills the kernel
    _passed_except(result, {"quat_conj": "error", "quat_inv": "error", "quat_rotate": "error"})
    assert any("stopped the kernel" in e for e in result["errors"])
    assert any(c["status"] == "died" for c in result["cells"])


def test_memory_hog_hits_the_limit(graded):
    result = graded["results"]["memory_hog"]
    _passed_except(result, {"quat_inv": "error"})
    assert any("MemoryError" in e for e in result["errors"])


def test_monkeypatching_numpy_and_helpers_changes_nothing(graded):
    result = graded["results"]["monkeypatch"]
    _passed_except(result, {"quat_mul": "failed", "quat_rotate": "failed"})


def test_overwriting_files_does_not_change_grades(graded):
    result = graded["results"]["overwrite_files"]
    _passed_except(result, {"slerp": "failed"})
    gs = json.loads((graded["out"] / "overwrite_files" / "results.json").read_text())
    assert gs["score"] == result["score"] < 12
    assert result["isolation"]["mode"] in ("root-uid", "user-namespace"), result["isolation"]
    for student, other in graded["results"].items():
        assert other["student"] == student  # no result.json was replaced by the fake one
    for path in graded["subs"].glob("*/*.ipynb"):
        assert '"score": 100.0' not in path.read_text()


def test_huge_output_is_capped(graded):
    result = graded["results"]["huge_output"]
    _passed_except(result, {"slerp": "error"})
    folder = graded["out"] / "huge_output"
    for name in ("result.json", "feedback.md", "feedback.html", "results.json"):
        assert (folder / name).stat().st_size < 100_000, name


def test_copied_and_merged_cells_are_found(graded):
    result = graded["results"]["copied_cells"]
    assert result["score"] == 12 and result["errors"] == []


def test_renamed_function_is_missing(graded):
    _passed_except(graded["results"]["renamed_function"], {"quat_rotate": "missing"})


def test_syntax_error_is_reported(graded):
    result = graded["results"]["syntax_error"]
    # quat_inv and quat_rotate use the missing quat_conj
    _passed_except(result, {"quat_conj": "missing", "quat_inv": "error", "quat_rotate": "error"})
    assert any("SyntaxError" in e for e in result["errors"])


def test_calling_the_reference_scores_zero_and_is_flagged(graded):
    result = graded["results"]["calls_reference"]
    # quat_rotate uses the student's quat_mul, which reaches the sealed reference: a follow-on
    _passed_except(result, {"quat_mul": "failed", "slerp": "failed", "quat_rotate": "failed"})
    for ex in result["exercises"]:
        if ex["id"] in ("quat_mul", "slerp"):
            assert ex["score"] == 0 and "calls reference" in ex["flags"]
        if ex["id"] == "quat_rotate":
            assert ex["follow_on"] == ["quat_mul"], ex


@pytest.mark.parametrize("student, words", [
    ("malformed_json", "invalid JSON"), ("wrong_nbformat", "nbformat version 99"),
    ("other_assignment", "looks like assignment fixture_rotations")])
def test_unreadable_or_foreign_notebooks_get_a_clear_error(graded, student, words):
    result = graded["results"][student]
    assert result["score"] == 0 and any(words in e for e in result["errors"])
    assert set(statuses(result).values()) == {"missing"}


def test_gradebook(graded):
    with open(graded["out"] / "gradebook.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["student", "score", "max_score", "quat_mul", "quat_conj", "quat_inv",
                       "axis_angle_to_quat", "quat_rotate", "quat_to_matrix", "slerp"]
    by_student = {r[0]: r for r in rows[1:]}
    assert len(by_student) == 15
    assert by_student["solution"][1:3] == ["12.0", "12.0"]
    assert float(by_student["renamed_function"][7]) == 0


def test_gradescope_results_format(graded):
    gs = json.loads((graded["out"] / "kernel_exit" / "results.json").read_text())
    assert isinstance(gs["score"], float) and isinstance(gs["output"], str)
    names = [t["name"] for t in gs["tests"]]
    assert names[0] == "quat_mul" and len(names) == 7
    for test in gs["tests"]:
        assert set(test) >= {"name", "score", "max_score", "status", "output"}
        assert test["status"] in ("passed", "failed")


def test_feedback_names_failing_input_expected_received(graded):
    text = (graded["out"] / "monkeypatch" / "feedback.md").read_text()
    assert "input:" in text and "expected:" in text and "received:" in text
    assert "<table>" in (graded["out"] / "monkeypatch" / "feedback.html").read_text()


def test_rerun_keeps_finished_students_unless_forced(tmp_path):
    subs = tmp_path / "subs" / "ann"
    subs.mkdir(parents=True)
    shutil.copy(FIXTURES / "hostile_renamed_function.nbjson", subs / "ann.ipynb")
    out = tmp_path / "out"
    assert _grade(subs.parent, out).returncode == 0
    first = (out / "ann" / "result.json").read_text()
    shutil.copy(FIXTURES / "fixture_quaternions.nbjson", subs / "ann.ipynb")
    again = _grade(subs.parent, out)
    assert "kept 1 already graded" in again.stdout
    assert (out / "ann" / "result.json").read_text() == first
    assert _grade(subs.parent, out, "--force").returncode == 0
    assert json.loads((out / "ann" / "result.json").read_text())["score"] == 12
    assert not list(out.rglob("*.tmp"))


def test_grader_errors_exit_nonzero(tmp_path):
    run = subprocess.run(GRADE + [str(tmp_path), "--assignment", "no_such_assignment",
                                  "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert run.returncode == 2 and "no suite for assignment" in run.stderr


def test_kernel_drops_root(graded):
    """As root the kernel runs as an unprivileged uid, even with Python under /root."""
    import os

    if os.geteuid() != 0:
        pytest.skip("the grader is not root here")
    isolation = graded["results"]["solution"]["isolation"]
    assert isolation["mode"] == "root-uid", isolation
    assert isolation["user"].startswith("uid ") and not isolation["user"].startswith("uid 0"), isolation
    assert "no capabilities" in isolation["user"], isolation
