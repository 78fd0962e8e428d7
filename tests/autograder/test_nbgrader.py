"""The course notebooks in a real nbgrader course (nbgrader from PyPI, run as its command line).

One course folder holds every course notebook as its own nbgrader assignment.
For each: ``generate_assignment``, then one ``autograde`` run whose students
are the solution (full marks), the generated release (0) and one mutant per
exercise (that exercise's function returns ``None``: it loses exactly that
exercise's points, every other exercise keeps its own); ``nbgrader validate``
says the solution passes and the release and a mutant fail on the right cells
(read from its printed report: nbgrader 0.9 has no machine-readable output).

Figures are not drawn (an IPython startup file turns ``%matplotlib`` into a
no-op, as the grader does), which keeps the 50-odd notebook runs to minutes.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import nbformat
import pytest

from autograder.suites import get_suite

REPO = Path(__file__).resolve().parents[2]
ASSIGNMENTS = sorted(p.stem for p in (REPO / "solutions").glob("[0-9][0-9]_*.ipynb")
                     if p.stem.startswith(os.environ.get("ARTANIM_NBGRADER_ONLY", "")))
"""Every course notebook (``ARTANIM_NBGRADER_ONLY=03`` keeps those whose name starts so)."""
BIN = Path(sys.executable).parent

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(shutil.which("nbgrader", path=str(BIN)) is None,
                                 reason="nbgrader is not installed (pip install -e .[dev])")]

NO_FIGURES = '''
def _no_figures(line=""):
    "Figures stay on the Agg backend and are never drawn."
get_ipython().register_magic_function(_no_figures, "line", "matplotlib")
del _no_figures
'''


def _solution_region(source: str) -> re.Match:
    match = re.search(r"^([ \t]*)### BEGIN SOLUTION\n.*?^[ \t]*### END SOLUTION[ \t]*$", source,
                      re.S | re.M)
    assert match, "no solution region"
    return match


def mutant(nb: nbformat.NotebookNode, exercise: str) -> nbformat.NotebookNode:
    """The solution notebook with ``exercise``'s solution replaced by ``return None``."""
    nb = nbformat.from_dict(json.loads(json.dumps(nb)))
    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == exercise)
    match = _solution_region(cell.source)
    cell.source = cell.source[:match.start()] + f"{match.group(1)}return None" + cell.source[match.end():]
    return nb


def _env(home: Path) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("ARTANIM_SUITE_PATH", "NBGRADER_EXECUTION")}
    startup = home / "ipython" / "profile_default" / "startup"
    startup.mkdir(parents=True, exist_ok=True)
    (startup / "00-no-figures.py").write_text(NO_FIGURES)
    env.update(IPYTHONDIR=str(home / "ipython"), HOME=str(home), MPLBACKEND="Agg",
               JUPYTER_CONFIG_DIR=str(home / "jupyter"), PATH=f"{BIN}{os.pathsep}{env.get('PATH', '')}")
    return env


def _nbgrader(course: Path, env: dict, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    done = subprocess.run([str(BIN / "nbgrader"), *args], cwd=course, env=env, text=True,
                          capture_output=True, timeout=1800)
    if check and done.returncode != 0:
        raise AssertionError(f"nbgrader {' '.join(args)} failed:\n{done.stdout[-3000:]}\n{done.stderr[-5000:]}")
    return done


def _students(assignment: str) -> dict[str, list[str]]:
    """Student id -> exercises expected to lose their points."""
    names = [e.name for e in get_suite(assignment).exercises]
    students = {"solution": [], "release": names}
    students.update({f"mutant_{name}": [name] for name in names})
    return students


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    root = tmp_path_factory.mktemp("nbgrader_course")
    home = tmp_path_factory.mktemp("nbgrader_home")
    env = _env(home)
    (root / "nbgrader_config.py").write_text(
        "c = get_config()\n"
        f"c.CourseDirectory.root = {str(root)!r}\n"
        "c.CourseDirectory.course_id = 'artanim'\n"
        # a cell whose kernel message is lost on a loaded machine waits this long (then see _rescored)
        "c.Execute.timeout = 180\n"
        # a loaded machine can take a minute to start a kernel (nbgrader then grades the notebook 0)
        "c.Execute.startup_timeout = 600\n"
        "c.Execute.execute_retries = 1\n")
    for assignment in ASSIGNMENTS:
        folder = root / "source" / assignment
        folder.mkdir(parents=True)
        shutil.copy(REPO / "solutions" / f"{assignment}.ipynb", folder)
        _nbgrader(root, env, "db", "assignment", "add", assignment)
        _nbgrader(root, env, "generate_assignment", assignment, "--force")
        source = nbformat.read(folder / f"{assignment}.ipynb", as_version=4)
        release = root / "release" / assignment / f"{assignment}.ipynb"
        for student, lose in _students(assignment).items():
            target = root / "submitted" / student / assignment
            target.mkdir(parents=True)
            if student == "release":
                shutil.copy(release, target)
            else:
                nb = source if not lose else mutant(source, lose[0])
                nbformat.write(nb, target / f"{assignment}.ipynb")

    validations = [(a, student) for a in ASSIGNMENTS
                   for student in ("solution", "release", f"mutant_{get_suite(a).exercises[0].name}")]

    def run(task):
        if isinstance(task, str):  # one autograde run per assignment, its students one by one
            return task, _nbgrader(root, env, "autograde", task, "--create", "--force")
        assignment, student = task
        path = (root / "source" / assignment if student == "solution"
                else root / "submitted" / student / assignment) / f"{assignment}.ipynb"
        return task, _validate(root, env, path)

    # the longest autograde runs first; validations fill the gaps
    tasks = sorted(ASSIGNMENTS, key=lambda a: -len(get_suite(a).exercises)) + validations
    with ThreadPoolExecutor(max_workers=int(os.environ.get("ARTANIM_NBGRADER_JOBS", "2"))) as pool:
        reports = dict(pool.map(run, tasks))
    return root, reports, env


def _scores(root: Path, assignment: str, student: str) -> dict[str, float]:
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{root / 'gradebook.db'}") as gb:
        notebook = gb.find_submission_notebook(assignment, assignment, student)
        return {grade.name: grade.score for grade in notebook.grades}


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_autograde_solution_release_and_mutants(course, assignment):
    root, _, env = course
    suite = get_suite(assignment)
    for student, lose in _students(assignment).items():
        expected = {f"check_{e.name}": (0.0 if e.name in lose else float(e.points)) for e in suite.exercises}
        got = {k: v for k, v in _scores(root, assignment, student).items() if k in expected}
        if got != expected:
            # once more, alone: on a loaded machine a kernel message can be lost and a cell time out
            _nbgrader(root, env, "autograde", assignment, "--student", student, "--force")
            got = {k: v for k, v in _scores(root, assignment, student).items() if k in expected}
        assert got == expected, f"{assignment}, student {student}: nbgrader gave {got}, expected {expected}"


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_validate_agrees(course, assignment):
    _, reports, _ = course
    suite = get_suite(assignment)
    first = suite.exercises[0].name
    solution = reports[assignment, "solution"]
    assert solution == {"success": True, "failed": []}, f"{assignment}: validate of the solution says {solution}"
    for student, expected_names in (("release", [e.name for e in suite.exercises]), (f"mutant_{first}", [first])):
        failed = reports[assignment, student]["failed"]
        expected = [f"check({name})" for name in expected_names]
        assert sorted(failed) == sorted(expected), (
            f"{assignment} {student}: validate failed {failed}, expected {expected}")


def _validate(root: Path, env: dict, path: Path) -> dict:
    """``nbgrader validate`` of one notebook, read from its printed report."""
    done = _nbgrader(root, env, "validate", str(path), check=False)
    text = done.stdout
    failed = [part.split("\n\nThe error was:")[0].strip()
              for part in text.split("The following cell failed:\n\n")[1:]]
    success = "Success! Your notebook passes all the tests." in text
    assert success or failed, f"nbgrader validate {path} said neither:\n{text[-2000:]}\n{done.stderr[-3000:]}"
    return {"success": success, "failed": failed}
