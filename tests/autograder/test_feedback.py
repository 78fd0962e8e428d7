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
    return re.findall(r"^\| <code>(\w+)</code> \|", text, flags=re.M)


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


def test_several_notebooks_is_a_note_not_a_problem(tmp_path):
    for name in ("03_quaternions.ipynb", "old_draft.ipynb"):
        nbformat.write(nbformat.v4.new_notebook(), tmp_path / name)
    chosen, notes = choose_notebook(Submission("s", sorted(tmp_path.glob("*.ipynb"))), "03_quaternions")
    assert chosen.name == "03_quaternions.ipynb" and notes
    # path=None: no kernel starts; the note must still travel with the result
    result = grade_submission(None, "s", get_suite("03_quaternions"), 1, notes=notes)
    assert result["notes"] == notes
    assert not any("several notebooks" in e for e in result["errors"])
    text = _plain(feedback.markdown(result))
    notes_part, problems_part = text.split("## Problems with the notebook")
    assert "## Notes" in notes_part and "several notebooks were handed in; graded 03_quaternions.ipynb" in notes_part
    assert "several notebooks" not in problems_part
    page = feedback.to_html(result)
    assert page.index("<h2>Notes</h2>") < page.index("several notebooks") < page.index("Problems with")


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
