"""feedback.md / feedback.html: notebook order, notes that are not problems, follow-on failures."""

import re
from pathlib import Path

import nbformat

from autograder import feedback
from autograder.batch import Submission, choose_notebook
from autograder.grade import grade_submission
from autograder.suites import get_suite

REPO = Path(__file__).resolve().parents[2]


def _result(assignment, ids, **extra):
    exercises = [{"id": name, "score": 0.0, "max_score": 1.0, "status": "failed", "feedback": f"{name} feedback",
                  "flags": [], "cases": []} for name in ids]
    return {"student": "s", "assignment": assignment, "score": 0.0, "max_score": float(len(ids)), "seed": 1,
            "errors": [], "exercises": exercises, **extra}


def _cell_order(assignment, names):
    """Where each exercise is defined in the course notebook, read with a regex on the raw cells."""
    nb = nbformat.read(REPO / "notebooks" / f"{assignment}.ipynb", as_version=4)
    first = {}
    for index, cell in enumerate(nb.cells):
        for name in re.findall(r"^def (\w+)\(", cell.source, flags=re.M):
            first.setdefault(name, index)
    return sorted(names, key=lambda n: first[n])


def _rows(text):
    return [name.replace("\\", "") for name in re.findall(r"^\| <code>([\w\\]+)</code> \|", text, flags=re.M)]


def _plain(markdown_text):
    """The text a reader sees: backslash escapes of the Markdown removed."""
    return re.sub(r"\\(.)", r"\1", markdown_text)


def test_exercises_are_listed_in_the_order_of_the_notebook():
    suite = get_suite("01_hierarchies")
    ids = [e.name for e in suite.exercises][::-1]  # a result whose exercises are not in the notebook's order
    in_cells = _cell_order("01_hierarchies", ids)
    assert in_cells != ids, "the test needs a result whose exercises are not in the notebook's order"
    assert _rows(feedback.markdown(_result("01_hierarchies", ids))) == in_cells
    page = feedback.to_html(_result("01_hierarchies", ids))
    assert re.findall(r"<tr><td><code>(\w+)</code>", page) == in_cells


def test_without_a_course_notebook_the_suite_order_is_kept():
    ids = ["quat_mul", "quat_conj", "quat_inv"]
    assert _rows(feedback.markdown(_result("fixture_quaternions", ids))) == ids


def test_several_notebooks_the_one_asked_for_is_graded_and_named_once(tmp_path):
    # a folder with the notebooks of two assignments: the student reads which file was graded, once,
    # and nothing about the other; the instructor's notes keep the rest
    for name in ("03_quaternions.ipynb", "05_joint_constraints.ipynb"):
        nbformat.write(nbformat.v4.new_notebook(), tmp_path / name)
    chosen, notes = choose_notebook(Submission("s", sorted(tmp_path.glob("*.ipynb"))), "03_quaternions")
    assert chosen.name == "03_quaternions.ipynb"
    assert notes == ["graded 03_quaternions.ipynb (named after the assignment) of the 2 notebooks handed in; "
                     "not graded: 05_joint_constraints.ipynb"]
    result = grade_submission(None, "s", get_suite("03_quaternions"), 1, notes=notes)
    result["notebook"] = chosen.name
    assert result["notes"] == notes and not any("notebooks" in e for e in result["errors"])
    for text in (_plain(feedback.markdown(result)), feedback.to_html(result)):
        assert text.count("03_quaternions.ipynb") == 1 and "Notebook graded: 03_quaternions.ipynb" in text
        assert "05_joint_constraints.ipynb" not in text and "several notebooks" not in text


def test_notes_for_the_instructor_and_the_seed_are_not_in_the_feedback():
    result = _result("fixture_quaternions", ["quat_conj"], seed=987654321, notebook="hw.ipynb",
                     notes=["demo cells that could not run while grading: the cell under \"Demo\" starting `x`"])
    for text in (feedback.markdown(result), feedback.to_html(result)):
        assert "987654321" not in text and "seed" not in text.lower()
        assert "demo cells" not in text and "Notes" not in text


def test_follow_on_failures_say_what_to_fix_first():
    result = _result("fixture_quaternions", ["quat_conj", "quat_inv"])
    inv = result["exercises"][1]
    inv["follow_on"] = ["quat_conj"]
    inv["cases"] = [{"case": "identity", "outcome": "failed", "input": "[1, 0, 0, 0]", "expected": "[1, 0, 0, 0]",
                     "received": "[-1, 0, 0, 0]"}]
    text = feedback.markdown(result)
    section = text.split("### <code>quat_inv</code>: failing cases")[1]
    assert section.lstrip().startswith("Fix <code>quat_conj</code> first: <code>quat_inv</code> uses it")


def test_a_misconception_is_not_named_where_it_gives_the_right_answer():
    # quat_exp without dividing v by |v|: on a tiny vector the "half angle" variant is right within
    # tolerance, so only the mistake really made ("direction not normalized") may be named, on every case
    import numpy as np

    from autograder.exercise import PUBLIC_SEED
    from autograder.store import judge_function
    from autograder.suites import get_suite

    exercise = get_suite("04_keyframes").exercise("quat_exp")

    def quat_exp(v):
        v = np.asarray(v, dtype=float)
        return np.concatenate([[np.cos(np.linalg.norm(v))], np.sin(np.linalg.norm(v)) * v])

    for seed in (PUBLIC_SEED, 0):
        named = {r.case.name: r.misconception.name if r.misconception else None
                 for r in judge_function(exercise, quat_exp, seed) if not r.passed}
        assert named and set(named.values()) == {"direction not normalized"}, (seed, named)
