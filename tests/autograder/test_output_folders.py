"""Names kept, nothing overwritten (issue 23, items 3 and 4; issue 22: a clean name keeps its folder).

Graded with the fixture assignments through the command line, as an instructor runs it.
"""

import csv
import json
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from autograder.release import release_notebook

FIXTURES = Path(__file__).parent / "fixtures"
GRADE = [sys.executable, "-m", "autograder", "grade"]


def _grade(subs: Path, out: Path, assignment: str = "fixture_quaternions") -> subprocess.CompletedProcess:
    return subprocess.run(GRADE + [str(subs), "--assignment", assignment, "--out", str(out), "--seed", "3",
                                   "--timeout", "20", "--jobs", "2"], capture_output=True, text=True, timeout=600)


def _released() -> str:
    return nbformat.writes(release_notebook(nbformat.read(FIXTURES / "fixture_quaternions.nbjson", as_version=4)))


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("names")
    subs, out = root / "subs", root / "out"
    texts = {"zoë_ñúñez": (FIXTURES / "fixture_quaternions.nbjson").read_text(), "alice": _released(),
             "alice.": _released()}
    for student, text in texts.items():
        (subs / student).mkdir(parents=True)
        (subs / student / "hw.ipynb").write_text(text)
    run = _grade(subs, out)
    assert run.returncode == 0, run.stderr
    return {"root": root, "subs": subs, "out": out, "run": run}


def test_a_unicode_name_is_kept_everywhere_and_only_the_folder_is_made_safe(graded):
    out = graded["out"]
    result = json.loads((out / "zoe_nunez" / "result.json").read_text(encoding="utf-8"))
    assert result["student"] == "zoë_ñúñez" and result["folder"] == "zoe_nunez" and result["score"] == 12
    assert "zoë_ñúñez" in (out / "zoe_nunez" / "feedback.md").read_text(encoding="utf-8").splitlines()[0]
    assert "zoë_ñúñez" in (out / "zoe_nunez" / "feedback.html").read_text(encoding="utf-8")
    with open(out / "gradebook.csv", newline="", encoding="utf-8") as fh:
        assert "zoë_ñúñez" in {row["student"] for row in csv.DictReader(fh)}
    with open(out / "students.csv", newline="", encoding="utf-8") as fh:
        rows = {row["student"]: row for row in csv.DictReader(fh)}
    assert rows["zoë_ñúñez"] == {"student": "zoë_ñúñez", "folder": "zoe_nunez", "notebook": "hw.ipynb"}
    assert "zo_____ez" not in "".join(p.name for p in out.iterdir())


def test_a_clean_name_keeps_its_folder_beside_one_that_cleans_to_it(graded):
    out = graded["out"]
    alice = json.loads((out / "alice" / "result.json").read_text())
    assert alice["student"] == "alice" and alice["notes"] == [] or not any("folder" in n for n in alice["notes"])
    (dotted,) = [p for p in out.iterdir() if p.name.startswith("alice-")]
    other = json.loads((dotted / "result.json").read_text())
    assert other["student"] == "alice." and other["folder"] == dotted.name
    assert any(f"are in the folder {dotted.name}/" in n for n in other["notes"])


def test_grading_another_assignment_into_the_folder_is_refused_and_overwrites_nothing(graded):
    out = graded["out"]
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    run = _grade(graded["subs"], out, "fixture_rotations")
    assert run.returncode == 2, run.stdout
    assert "holds the results of fixture_quaternions (3 students)" in run.stderr
    assert "give each assignment its own output folder" in run.stderr and "--out" in run.stderr
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    again = _grade(graded["subs"], out)           # the same assignment again: safe, kept
    assert again.returncode == 0 and "kept 3 already graded" in again.stdout
