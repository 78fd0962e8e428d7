"""The README's worked example says what grading examples/submissions really gives.

The command is taken from the README's code block (only the output folder is
changed), and the scores and feedback the README quotes are read from its text.
"""

import csv
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
README = REPO / "README.md"


def _worked_example() -> tuple[list[str], str]:
    """The README's grading command of the worked example (argv) and the paragraph that follows it."""
    text = README.read_text()
    start = text.index("**Worked example.**")
    section = text[start:text.index("**4. Gradescope.**", start)]
    command = re.search(r"^python -m autograder grade examples/submissions .*$", section, re.M)
    assert command, "the worked example lost its grading command"
    after = section[command.end():]
    return shlex.split(command.group(0)), after


def test_worked_example_scores_and_feedback_are_what_the_readme_says(tmp_path):
    argv, claims = _worked_example()
    claims = " ".join(claims.split())
    out = tmp_path / "grading"
    argv[argv.index("--out") + 1] = str(out)
    subprocess.run([sys.executable, *argv[1:]], cwd=REPO, check=True, capture_output=True, text=True,
                   timeout=300)
    with open(out / "gradebook.csv", newline="") as f:
        rows = {row["student"]: row for row in csv.DictReader(f)}

    said = re.search(r"alice scores ([\d.]+)/([\d.]+) and carol ([\d.]+)/([\d.]+); bob gets partial credit "
                     r"\(([\d.]+)/([\d.]+)\)", claims)
    assert said, "the README no longer states the three scores in the expected sentence"
    alice, alice_max, carol, carol_max, bob, bob_max = map(float, said.groups())
    for student, score, max_score in (("alice", alice, alice_max), ("carol", carol, carol_max),
                                      ("bob", bob, bob_max)):
        assert float(rows[student]["max_score"]) == pytest.approx(max_score), student
        assert float(rows[student]["score"]) == pytest.approx(score, abs=0.005), student

    feedback = (out / "bob" / "feedback.md").read_text()
    for quoted in re.findall(r"`([^`]+)`", claims.split("/feedback.md` shows", 1)[1]):
        assert quoted in feedback, f"bob's feedback.md does not contain {quoted!r}"
    hint = re.search(r'the hint "([^"]+?)(?: …)?"', claims)
    assert hint and hint.group(1) in feedback.replace("\\", "")


def _cells(path: Path) -> list[tuple[str, str]]:
    import nbformat

    return [(c.cell_type, c.source) for c in nbformat.read(path, as_version=4).cells]


def test_example_submissions_follow_the_current_notebook():
    """alice is the solution, carol the untouched student notebook, bob the student notebook with four
    functions written: none of them may go stale when notebook 03 changes."""
    examples = REPO / "examples" / "submissions"
    solution, released = (_cells(REPO / folder / "03_quaternions.ipynb") for folder in ("solutions", "notebooks"))
    assert _cells(examples / "alice" / "03_quaternions.ipynb") == solution
    assert _cells(examples / "carol" / "03_quaternions.ipynb") == released
    bob = _cells(examples / "bob" / "03_quaternions.ipynb")
    assert len(bob) == len(released)
    changed = [new for new, old in zip(bob, released, strict=True) if new != old]
    assert [source.split("(")[0] for _, source in changed] == [
        "def quat_mul", "def quat_conj", "def quat_to_matrix", "def slerp"]
