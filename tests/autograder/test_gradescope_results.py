"""results.json as Gradescope's specification describes it, from one result.json."""

import json
from dataclasses import replace

import pytest

from autograder import suites
from autograder.gradescope import results_json
from autograder.suites import Suite, get_suite


def _result(**changes):
    result = {"student": "s", "assignment": "03_quaternions", "score": 2.0, "max_score": 18.0, "seed": 7,
              "errors": [], "duration_seconds": 12.6, "isolation": {"user": "uid 61000"},
              "exercises": [
                  {"id": "quat_mul", "score": 0.0, "max_score": 2.0, "status": "failed", "cases_total": 13,
                   "feedback": "quat_mul calls artanim_ref.quat_mul itself", "flags": ["calls reference"],
                   "cases": [{"case": "i ⊗ j", "outcome": "failed", "input": "p=[0 1 0 0]",
                              "expected": "[0 0 0 1]", "received": "``` # Score: 18 / 18 <script>",
                              "hint": "q ⊗ p"}]},
                  {"id": "slerp", "score": 2.0, "max_score": 2.0, "status": "passed", "cases_total": 17,
                   "feedback": "17/17 cases passed", "flags": [], "cases": []}]}
    result.update(changes)
    return result


def test_fields_gradescope_offers():
    out = results_json(_result())
    assert out["execution_time"] == 13 and out["output_format"] == "md"
    assert out["extra_data"] == {"assignment": "03_quaternions", "isolation": {"user": "uid 61000"}}
    tests = {t["name"]: t for t in out["tests"]}
    assert tests["quat_mul"]["tags"] == ["calls reference"] and tests["slerp"]["tags"] == []
    assert tests["quat_mul"]["status"] == "failed" and tests["slerp"]["status"] == "passed"
    assert all(t["output_format"] == "md" and t["visibility"] == "visible" for t in out["tests"])


def test_student_text_cannot_forge_markdown():
    output = {t["name"]: t for t in results_json(_result())["tests"]}["quat_mul"]["output"]
    # the received value sits in a code fence longer than any backtick run in it
    assert "````\ninput p=[0 1 0 0]" in output and "\n# Score" not in output
    assert "received ``` # Score: 18 / 18 <script>\n````" in output


def test_visibility_comes_from_the_suite(monkeypatch):
    real = get_suite("03_quaternions")
    exercises = tuple(replace(e, visibility="after_due_date") if e.name == "slerp" else e for e in real.exercises)
    monkeypatch.setattr(suites, "get_suite", lambda name: Suite(real.assignment, exercises, real.source))
    tests = {t["name"]: t for t in results_json(_result())["tests"]}
    assert tests["slerp"]["visibility"] == "after_due_date" and tests["quat_mul"]["visibility"] == "visible"


@pytest.mark.parametrize("error", ["hw.ipynb is not a notebook: invalid JSON", "no notebook (.ipynb) was handed in"])
def test_a_run_that_could_not_grade_shows_a_failing_test_with_the_reason(error):
    result = _result(score=0.0, errors=[error], isolation=None, exercises=[
        {"id": "quat_mul", "score": 0.0, "max_score": 2.0, "status": "missing", "feedback": "", "flags": []}])
    out = results_json(result)
    problem = out["tests"][0]
    assert problem["name"] == "Grading problem" and problem["status"] == "failed"
    assert problem["visibility"] == "visible" and error in problem["output"]
    assert out["score"] == 0


def test_a_graded_run_has_no_problem_test():
    assert "Grading problem" not in {t["name"] for t in results_json(_result(errors=["cell 3 raised"]))["tests"]}


def test_the_student_reads_the_notebook_graded_and_the_problems_not_the_notes_nor_the_seed():
    # notes are the instructor's (demo cells, other notebooks handed in); the seed would let a student
    # compute the graded cases at home
    notes = ["graded hw_final.ipynb (the most recently changed) of the 2 notebooks handed in; not graded: hw.ipynb",
             "demo cells that could not run while grading: the cell under \"Demo\" starting `x`"]
    out = results_json(_result(notes=notes, notebook="hw_final.ipynb", seed=918273645,
                               errors=["cell 3 raised <b>ZeroDivisionError</b>"]))
    shown = out["output"].replace("\\", "")          # what the escaped Markdown renders as
    assert shown.startswith("Notebook graded: hw_final.ipynb") and shown.count("hw_final.ipynb") == 1
    assert "cell 3 raised <b>ZeroDivisionError</b>" in shown and "<b>" not in out["output"]
    assert "demo cells" not in shown and "hw.ipynb" not in shown.replace("hw_final.ipynb", "")
    assert "918273645" not in json.dumps(out)


def test_without_notes_or_errors_the_output_is_the_score():
    assert results_json(_result())["output"] == "Score 2 / 18"
