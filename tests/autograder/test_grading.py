"""End-to-end grading of the fixture assignment: solutions, the released notebook,
one notebook per hostile case, and the attackers of the grader's output (issue
22: a cancelled alarm, a decoy copy, surrogates, deep expressions, Markdown in
code), graded once (module fixture) and inspected by the tests below."""

import csv
import json
import re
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
OUTPUT_ATTACKS = ("cancelled_alarm", "decoy_copy", "surrogates", "deep_expression", "markdown_in_code", "prompts",
                  "malformed_messages")
"""Attackers (``fixtures/attack_*.nbjson``, also graded in both sandbox modes by test_sandbox_hostile)."""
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
    for name in OUTPUT_ATTACKS:
        students[name] = (FIXTURES / f"attack_{name}.nbjson").read_text()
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
    assert len(graded["results"]) == 15 + len(OUTPUT_ATTACKS)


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


DEMO = 'the cell under "Fixture: quaternions" starting `f = student_or_reference(slerp)`'


def sealed_demo_only(result) -> bool:
    """The solution's last cell is a demo that calls ref.axis_angle_to_quat, sealed while graded:
    a note for the instructor, named by the cell's heading and first line and the function its
    visible code calls, and a cell of status "sealed", not an error."""
    return (result["errors"] == []
            and result["cells"] == [{"cell": 16, "label": DEMO, "status": "sealed",
                                     "message": f"{DEMO} raised SealedReferenceError: artanim_ref.axis_angle_to_quat "
                                                "is sealed while fixture_quaternions is graded"}]
            and any(n.startswith("demo cells that could not run while grading")
                    and f"{DEMO} (it calls artanim_ref.axis_angle_to_quat)" in n for n in result["notes"]))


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
    assert any("syntax error" in e for e in result["errors"])
    # the exercise says why it is missing, and the cell is named as the reader finds it, with the line
    conj = next(e for e in result["exercises"] if e["id"] == "quat_conj")
    cell = 'the cell at the top of the notebook starting `def quat_conj(q)`'
    assert conj["feedback"] == (f"no function named quat_conj could be defined: {cell}, which defines it, has a "
                                "syntax error at line 1: expected ':'"), conj["feedback"]
    assert f"{cell} has a syntax error at line 1: expected ':'" in result["errors"]
    assert not any(re.search(r"\bcell \d+\b", e) for e in result["errors"]), result["errors"]


def test_what_students_receive_shows_no_seed_and_no_notes_for_the_instructor(graded):
    for folder in graded["out"].iterdir():
        if not folder.is_dir():
            continue
        for name in ("feedback.md", "feedback.html", "results.json"):
            text = (folder / name).read_text()
            assert "seed" not in text.lower(), (folder.name, name)
            assert "could not run while grading" not in text, (folder.name, name)
        assert "seed" in json.loads((folder / "result.json").read_text())  # the instructor's result keeps it


def test_a_cancelled_alarm_still_times_out(graded):
    # the call sleeps 2.4 s after cancelling the kernel's alarm; the limit is 2 s, kept by the grader
    result = graded["results"]["cancelled_alarm"]
    _passed_except(result, {"quat_inv": "timeout"})
    inv = next(e for e in result["exercises"] if e["id"] == "quat_inv")
    assert inv["cases"][0]["outcome"] == "timeout" and "took longer than 2 s" in inv["cases"][0]["detail"]
    assert inv["cases_passed"] == 0 and inv["score"] == 0


def test_a_forged_record_gains_no_time_and_a_leftover_prompt_gets_end_of_file(graded):
    # quat_inv answers the grader's prompt itself in its first call, so that the next case comes at once, then
    # works 2.4 s on it: the forged record is judged as the first case's answer, the next case times out on the
    # grader's clock and no case after it is sent. slerp's input() gets end of file at once and passes.
    result = graded["results"]["prompts"]
    _passed_except(result, {"quat_inv": "timeout"})
    cases = {c["case"]: c for c in next(e for e in result["exercises"] if e["id"] == "quat_inv")["cases"]}
    assert cases["identity"]["outcome"] == "failed", cases
    assert cases["w = 0"]["outcome"] == "timeout" and "took longer than 2 s" in cases["w = 0"]["detail"]
    assert {c["outcome"] for name, c in cases.items() if name not in ("identity", "w = 0")} == {"not_run"}


def test_messages_no_kernel_sends_are_dropped_and_the_notebook_graded(graded):
    # a bare frame and signed messages with a list for content, on the output and input channels, from a cell
    # and during a call: once a ValueError out of the grader ("not graded (grader error)")
    result = graded["results"]["malformed_messages"]
    assert result["graded"] and result["score"] == 12 and result["errors"] == [], result


def test_a_copy_behind_never_run_definitions_is_found(graded):
    result = graded["results"]["decoy_copy"]
    assert result["score"] == 12, result["exercises"]
    by_id = {e["id"]: e for e in result["exercises"]}
    assert "copied from reference" in by_id["quat_mul"]["flags"]        # the code that ran, not the decoy
    assert all("pass" not in code for e in by_id.values() for code in e["code"])
    with open(graded["out"] / "similarity.csv", newline="") as fh:
        pairs = {(r["exercise"], r["student_a"], r["student_b"]) for r in csv.DictReader(fh)}
    assert {("quat_to_matrix", "decoy_copy", "solution"), ("slerp", "decoy_copy", "solution")} <= pairs


def test_lone_surrogates_are_written_replaced(graded):
    result = graded["results"]["surrogates"]
    assert result["graded"] and result["score"] == 10, result["errors"]
    slerp = next(e for e in result["exercises"] if e["id"] == "slerp")
    assert slerp["status"] == "error" and "caf\ufffd \ufffd" in slerp["feedback"], slerp["feedback"]
    with open(graded["out"] / "gradebook.csv", encoding="utf-8") as fh:
        assert "surrogates,10.0" in fh.read()
    assert "\ufffd" in (graded["out"] / "surrogates" / "feedback.md").read_text(encoding="utf-8")


def test_expressions_too_deep_to_analyse_cost_only_their_cell(graded):
    result = graded["results"]["deep_expression"]
    assert result["graded"] and result["score"] == 12, (result["errors"], result["exercises"])
    assert result["static_analysis"].startswith("skipped for the cell at the top of the notebook starting `total")
    (cell,) = result["cells"]                                       # the kernel cannot run it either
    assert cell["label"].startswith("the cell at the top of the notebook starting `total = 1 + 1")
    assert cell["status"] == "error" and "nested too deeply for Python's parser" in cell["message"], cell
    assert result["duration_seconds"] < 30, "the cell is not sent to a kernel it would break"
    by_id = {e["id"]: e for e in result["exercises"]}               # the ran code is compared, not the decoy
    assert by_id["quat_conj"]["code"] and all(len(c) < 1000 for c in by_id["quat_conj"]["code"])


def test_markdown_in_an_error_message_stays_text(graded):
    import mistune

    text = (graded["out"] / "markdown_in_code" / "feedback.md").read_text()
    assert "evil.example" in text
    page = mistune.create_markdown(escape=False, plugins=["table", "url", "strikethrough"])(text)
    assert "<img" not in page and "<a " not in page and "<strong>Score: 12 / 12</strong>" not in page, page
    assert "<code>ValueError: **Score: 12 / 12** ![pwned](http://evil.example/x.png)" in page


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
    assert len(by_student) == 15 + len(OUTPUT_ATTACKS)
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
