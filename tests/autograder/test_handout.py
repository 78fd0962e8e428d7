"""A class handout holds no answer, and works for a student as the full course does.

For each assignment the handout is built once per session (``python -m autograder handout``'s function),
installed with pip (``pip wheel`` + ``pip install --target``), and its untouched notebook is run in a kernel
that sees the handout only (``handout_tools``). Then:

- no file of it (text or binary, ``.pyc`` included) holds the source, the normalized AST (names changed) or
  the compiled code of a withheld function, nor a prediction's answer; the same scan finds them in a
  handout that still ships the full ``artanim_ref`` or the course's stored cases;
- every solution function passes ``check()`` with the same table as in the full course, and every
  misconception of the suite gets the same message in both editions;
- the untouched notebook runs to the end: every check says "not implemented yet" / "not answered yet",
  every demo that needs a withheld function says which one to write first, and nothing raises.
"""

from __future__ import annotations

import functools
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from handout_tools import handout_python, outputs_text, run_notebook, scan_for_leaks, withheld_code

from autograder.handout import MARKER, WRITTEN, HandoutError, build_handout, withheld_functions
from autograder.store import course_suites
from autograder.student.stored import BUILT_IN, read_assignment

REPO = Path(__file__).resolve().parents[2]
HERE = Path(__file__).parent
ASSIGNMENTS = [s.assignment for s in course_suites()]
pytestmark = pytest.mark.slow


def _prediction_texts() -> list[str]:
    """Texts that would give a prediction's answer away: its wrong choices' explanations, its suite line."""
    texts = []
    for suite in course_suites():
        for ex in suite.exercises:
            if ex.kind == "prediction":
                texts += [m.hint for m in ex.misconceptions]
                answer = ex.oracle()
                texts += [f'"{ex.name}", "{answer}"', f'"{ex.name}", {answer!r}']
    return texts


class Handouts:
    """The handout of each assignment, built, pip-installed and run once, on demand."""

    def __init__(self, base: Path):
        self.base = base

    @functools.cache  # noqa: B019 - one instance per session
    def built(self, assignment: str) -> Path:
        folder = self.base / assignment
        build_handout(assignment, folder, REPO)
        return folder

    @functools.cache  # noqa: B019
    def installed(self, assignment: str) -> Path:
        """The handout installed by pip into a folder of its own (``--target``); returns that folder."""
        folder = self.built(assignment)
        dist, site = self.base / f"{assignment}-dist", self.base / f"{assignment}-site"
        subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                        "-w", str(dist), str(folder)], check=True, capture_output=True, timeout=300)
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-index", "--compile",
                        "--target", str(site), *map(str, dist.glob("*.whl"))], check=True, capture_output=True,
                       timeout=300, env=env)
        return site

    @functools.cache  # noqa: B019
    def ran(self, assignment: str, stem: str | None = None):
        """The handout's untouched notebook ``stem`` (default: the assignment's own) after a run."""
        folder = self.built(assignment)
        stem = stem or assignment
        nb = nbformat.read(folder / "notebooks" / f"{stem}.ipynb", as_version=4)
        return run_notebook(nb, folder, folder / "notebooks")


@pytest.fixture(scope="session")
def handouts(tmp_path_factory) -> Handouts:
    return Handouts(tmp_path_factory.mktemp("handouts"))


# -- what is in a handout ----------------------------------------------------------------------
@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_a_handout_holds_the_notebooks_up_to_its_assignment_the_student_side_and_no_grader(handouts, assignment):
    folder = handouts.built(assignment)
    assert sorted(p.name for p in folder.iterdir()) == sorted(WRITTEN)
    stems = ASSIGNMENTS[: ASSIGNMENTS.index(assignment) + 1]
    assert sorted(p.stem for p in (folder / "notebooks").glob("*.ipynb")) == stems
    assert sorted(p.name for p in (folder / "autograder").iterdir()) == ["__init__.py", "student"]
    assert sorted(p.stem for p in (folder / "autograder" / "student" / "cases").glob("*.json")) == stems
    for stem in stems:
        released = (REPO / "notebooks" / f"{stem}.ipynb").read_bytes()
        assert (folder / "notebooks" / f"{stem}.ipynb").read_bytes() == released
    pyproject = (folder / "pyproject.toml").read_text()
    for test_only in ("scipy", "pytest", "nbgrader", "copydetect", "numpy-quaternion", "pytransform3d", "hypothesis"):
        assert test_only not in pyproject
    assert json.loads((folder / MARKER).read_text())["withheld"] == sorted(withheld_functions(assignment))
    readme = (folder / "README.md").read_text()
    assert "make lab" in readme and f"make check NB={assignment}" in readme and "Hand in" in readme


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_a_prediction_keeps_its_question_but_not_its_answer(handouts, assignment):
    folder = handouts.built(assignment)
    for path in (folder / "autograder" / "student" / "cases").glob("*.json"):
        _, exercises = read_assignment(path)
        for ex in exercises:
            if ex.kind == "prediction":
                assert not ex.answers_known and ex.misconceptions == ()
                assert all(c.wrong == () for c in ex.cases)
            else:
                assert ex.answers_known


def test_withheld_are_this_assignments_exercises_and_every_later_ones():
    reasons = withheld_functions("04_keyframes")
    later = {e.name for s in course_suites() if s.assignment >= "04_keyframes" for e in s.exercises
             if e.kind == "function"}
    earlier = {e.name for s in course_suites() if s.assignment < "04_keyframes" for e in s.exercises}
    assert set(reasons) == later
    assert not set(reasons) & earlier
    assert "once check(slerp_keys) passes" in reasons["slerp_keys"]
    assert reasons["clamp_cone"].endswith("an exercise of 05_joint_constraints, which comes later")


# -- no answer in it -----------------------------------------------------------------------------
@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_no_file_holds_a_withheld_function_or_a_prediction_answer(handouts, assignment):
    folder, site = handouts.built(assignment), handouts.installed(assignment)
    handouts.ran(assignment)  # the run leaves its __pycache__ in the handout
    assert list(folder.rglob("*.pyc")) and list(site.rglob("*.pyc")), "nothing was compiled: the scan proves little"
    withheld = withheld_code(withheld_functions(assignment))
    leaks = scan_for_leaks([folder, site], withheld, _prediction_texts())
    assert not leaks, "\n".join(leaks[:30])


def test_the_scan_finds_the_full_reference_and_the_course_cases_in_a_bad_handout(handouts, tmp_path):
    bad = tmp_path / "bad"
    shutil.copytree(handouts.built("03_quaternions"), bad)
    shutil.rmtree(bad / "artanim_ref")
    shutil.copytree(REPO / "artanim_ref", bad / "artanim_ref", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy2(BUILT_IN / "03_quaternions.json", bad / "autograder" / "student" / "cases" / "03_quaternions.json")
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(bad / "artanim_ref")], check=True)
    leaks = scan_for_leaks([bad], withheld_code(withheld_functions("03_quaternions")), _prediction_texts())
    kinds = {line.split(": ", 1)[1].split(" of ")[0] for line in leaks}
    assert {"the source", "compiled code"} <= kinds and any("a function with the AST" in k for k in kinds), kinds
    assert any("quaternion.py: the source of quat_mul" in line for line in leaks)
    assert any(line.startswith("artanim_ref/__pycache__/quaternion") and "quat_mul" in line for line in leaks)
    assert any("03_quaternions.json" in line and "That is what R does" in line for line in leaks)


def test_a_renamed_copy_of_a_withheld_function_is_found_by_its_ast(tmp_path):
    # a student-style retype: every local name changed, the docstring gone
    (tmp_path / "copy.py").write_text(
        "import numpy as np\n\n"
        "from artanim_ref._validate import as_quat\n\n"
        "def conjugate(a):\n    a = as_quat(a, nonzero=False)\n    return a * np.array([1.0, -1.0, -1.0, -1.0])\n")
    withheld = withheld_code(["quat_conj"])
    source = withheld["quat_conj"]["body"]
    if "as_quat" not in source:
        pytest.skip(f"quat_conj is written differently now: {source!r}")
    assert scan_for_leaks([tmp_path], withheld) == ["copy.py: a function with the AST of quat_conj (conjugate)"]


# -- the same checks in both editions -------------------------------------------------------------
def _edition_checks(assignment: str, handout: Path | None) -> dict:
    argv, env = handout_python(handout)
    run = subprocess.run([*argv, str(HERE / "edition_checks.py"), str(REPO / "solutions" / f"{assignment}.ipynb"),
                          str(BUILT_IN / f"{assignment}.json")], capture_output=True, text=True, env=env,
                         cwd=str(handout or REPO), timeout=900)
    assert run.returncode == 0, run.stderr[-3000:]
    return json.loads(run.stdout.split("@@JSON@@", 1)[1])


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_solutions_and_every_misconception_get_the_same_tables_in_both_editions(handouts, assignment):
    full = _edition_checks(assignment, None)
    handout = _edition_checks(assignment, handouts.built(assignment))
    assert full["solutions"] and all(": passed" in text for text in full["solutions"].values()), full["solutions"]
    assert handout["solutions"] == full["solutions"]
    assert full["mistakes"].keys() == handout["mistakes"].keys()
    differ = {k: (full["mistakes"][k], handout["mistakes"][k]) for k in full["mistakes"]
              if full["mistakes"][k] != handout["mistakes"][k]}
    assert not differ, json.dumps(differ, indent=1, ensure_ascii=False)[:4000]
    named = [k for k, text in full["mistakes"].items() if "hint " in text]
    assert named, "no misconception was named: the comparison proves nothing"
    for key, text in handout["predictions"].items():
        if key.endswith("not a choice") and "not one of the choices" in full["predictions"][key]:
            assert "not one of the choices" in text
        elif key.endswith("first choice"):
            assert "answer recorded:" in text and "graded when you hand in" in text
            assert "right" not in text.split("\n")[0]


# -- the untouched notebook runs ------------------------------------------------------------------
def _needs(source: str) -> list[str]:
    first = source.split("\n", 1)[0]
    return first.split()[1:] if first.startswith("%%needs") else []


def _runs_of(assignment: str) -> list[tuple[str, str]]:
    """(handout, notebook) pairs to run: each notebook in its own handout, and in a later one where one of
    its demos needs a function that handout still withholds while the notebook's own handout did too."""
    pairs = []
    for stem in ASSIGNMENTS[: ASSIGNMENTS.index(assignment) + 1]:
        if stem == assignment:
            pairs.append((assignment, stem))
            continue
        cells = nbformat.read(REPO / "solutions" / f"{stem}.ipynb", as_version=4).cells
        needed = {n for c in cells if c.cell_type == "code" for n in _needs(c.source)}
        if needed & set(withheld_functions(assignment)):
            pairs.append((assignment, stem))
    return pairs


RUNS = [pair for a in ASSIGNMENTS for pair in _runs_of(a)]


@pytest.mark.parametrize(("assignment", "stem"), RUNS, ids=[f"{a}:{s}" for a, s in RUNS])
def test_the_untouched_notebook_runs_to_the_end_and_every_withheld_demo_says_what_to_write(handouts, assignment,
                                                                                            stem):
    nb = handouts.ran(assignment, stem)
    withheld = set(withheld_functions(assignment))
    problems = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        text = outputs_text(cell)
        errors = [o for o in cell.outputs if o.output_type == "error"]
        if errors:
            problems.append(f"cell {i} raised {errors[0].ename}: {errors[0].evalue[:200]}")
        source = cell.source.strip()
        if source.startswith("check(predict_"):
            if "not answered yet" not in text:
                problems.append(f"cell {i}: {source} says {text[:120]!r}")
        elif source.startswith("check("):
            if "not implemented yet" not in text:
                problems.append(f"cell {i}: {source} says {text[:120]!r}")
        needs = set(_needs(cell.source))
        if needs & withheld and "This cell uses" not in text:
            problems.append(f"cell {i} needs {sorted(needs & withheld)} but says {text[:160]!r}")
        if "Traceback" in text:
            problems.append(f"cell {i} printed a traceback")
    assert not problems, "\n".join(problems)


# -- building -------------------------------------------------------------------------------------
def test_a_folder_that_is_not_a_handout_is_never_overwritten(tmp_path):
    (tmp_path / "mine.txt").write_text("keep me")
    with pytest.raises(HandoutError, match="not empty and is not an earlier handout"):
        build_handout("01_hierarchies", tmp_path, REPO)
    assert (tmp_path / "mine.txt").read_text() == "keep me"
    with pytest.raises(HandoutError, match="inside the course"):
        build_handout("01_hierarchies", REPO / "docs" / "out", REPO)
    with pytest.raises(HandoutError, match="no course assignment '09_nothing'"):
        build_handout("09_nothing", tmp_path / "new", REPO)
    assert not (tmp_path / "new").exists()


def test_a_later_handout_replaces_an_earlier_one_only_when_forced_and_keeps_other_files(tmp_path):
    out = tmp_path / "class-repo"
    build_handout("01_hierarchies", out, REPO)
    (out / ".git").mkdir()
    (out / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    with pytest.raises(HandoutError, match="holds the handout of 01_hierarchies: pass --force"):
        build_handout("02_euler_angles", out, REPO)
    build_handout("02_euler_angles", out, REPO, force=True)
    assert json.loads((out / MARKER).read_text())["assignment"] == "02_euler_angles"
    assert (out / ".git" / "HEAD").read_text() == "ref: refs/heads/main\n"
    assert (out / "notebooks" / "02_euler_angles.ipynb").is_file()


def test_the_command_line_writes_a_handout_and_refuses_a_bad_folder(tmp_path):
    good = subprocess.run([sys.executable, "-m", "autograder", "handout", "01_hierarchies", "--out",
                           str(tmp_path / "h")], capture_output=True, text=True, cwd=REPO, timeout=300)
    assert good.returncode == 0, good.stderr
    assert "wrote the class handout of 01_hierarchies" in good.stdout and "reference functions withheld" in good.stdout
    again = subprocess.run([sys.executable, "-m", "autograder", "handout", "01_hierarchies", "--out",
                            str(tmp_path / "h")], capture_output=True, text=True, cwd=REPO, timeout=300)
    assert again.returncode == 2 and "pass --force" in again.stderr


# -- a notebook written in the handout is graded as one written in the full course --------------------------
def _written_in(handout: Path | None, source: Path, cwd: Path) -> str:
    """``source`` run top to bottom where a student writes it (its outputs are what a submission carries)."""
    nb = nbformat.read(source, as_version=4)
    run_notebook(nb, handout, cwd)
    return nbformat.writes(nb)


@pytest.mark.parametrize("assignment", ["03_quaternions", "07_closed_chains_ik"])
def test_a_notebook_written_in_the_handout_gets_the_grade_and_feedback_of_one_written_in_the_full_course(
        handouts, tmp_path, assignment):
    from autograder.batch import grade_batch

    folder = handouts.built(assignment)
    sources = {"alice": REPO / "solutions" / f"{assignment}.ipynb"}
    if assignment == "03_quaternions":
        sources["bob"] = REPO / "examples" / "submissions" / "bob" / f"{assignment}.ipynb"
    written = {}
    for edition, handout, cwd in (("course", None, REPO / "notebooks"), ("handout", folder, folder / "notebooks")):
        for student, source in sources.items():
            path = tmp_path / edition / f"{student}-{edition}" / f"{assignment}.ipynb"
            path.parent.mkdir(parents=True)
            path.write_text(_written_in(handout, source, cwd))
            written[(edition, student)] = path
    handout_outputs = nbformat.read(written[("handout", "alice")], as_version=4)
    assert any("answer recorded:" in outputs_text(c) for c in handout_outputs.cells if c.cell_type == "code"), \
        "the handout's run differs (predictions are only recorded): the comparison is not trivial"
    results = {}
    for edition in ("course", "handout"):
        grade_batch([tmp_path / edition], assignment, tmp_path / f"out-{edition}", seed=11, jobs=2)
        for student in sources:
            result = json.loads((tmp_path / f"out-{edition}" / f"{student}-{edition}" / "result.json").read_text())
            results[(edition, student)] = result
    for student in sources:
        course, handout = results[("course", student)], results[("handout", student)]
        assert course["score"] == handout["score"], (student, course["score"], handout["score"])
        keys = ("id", "score", "status", "feedback", "flags", "cases")
        assert [{k: e.get(k) for k in keys} for e in course["exercises"]] == \
               [{k: e.get(k) for k in keys} for e in handout["exercises"]]
    assert results[("course", "alice")]["score"] == results[("course", "alice")]["max_score"]


def test_make_check_reports_every_check_of_an_executed_notebook(handouts, tmp_path):
    from autograder.student.report import report

    nb = handouts.ran("03_quaternions")
    path = tmp_path / "03.ipynb"
    nbformat.write(nb, path)
    lines, raised = report(path)
    checks = [c for c in nb.cells if c.cell_type == "code" and c.source.strip().startswith("check(")]
    assert raised == 0 and len(lines) == len(checks)
    assert all("not implemented yet" in line or "not answered yet" in line for line in lines), lines
    makefile = (handouts.built("03_quaternions") / "Makefile").read_text()
    assert "nbconvert --to notebook --execute" in makefile and "autograder.student.report" in makefile


def test_a_fresh_clone_of_a_handout_installs_the_runtime_only_and_make_lab_serves_it(handouts, tmp_path):
    """The class repository an instructor pushes: cloned, ``make lab`` on a machine with python3 and make."""
    import socket
    import time
    import urllib.error
    import urllib.request

    repo, clone = tmp_path / "class", tmp_path / "clone"
    shutil.copytree(handouts.built("01_hierarchies"), repo)
    git = ["git", "-c", "user.name=instructor", "-c", "user.email=instructor@example.org"]
    for command in (["init", "-q"], ["add", "-A"], ["commit", "-q", "-m", "handout 01"]):
        subprocess.run([*git, *command], cwd=repo, check=True, capture_output=True)
    subprocess.run(["git", "clone", "-q", str(repo), str(clone)], check=True, capture_output=True)
    python = shutil.which("python3", path="/usr/local/bin:/usr/bin:/bin") or shutil.which("python3")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("VIRTUAL_ENV", "PYTHONPATH"))}
    start = time.monotonic()
    install = subprocess.run(["make", ".venv/.installed", f"PYTHON={python}"], cwd=clone, env=env,
                             capture_output=True, text=True, timeout=1200)
    seconds = time.monotonic() - start
    assert install.returncode == 0, install.stdout[-2000:] + install.stderr[-2000:]
    print(f"\nmake lab's install of a fresh handout clone took {seconds:.0f} s")
    venv_python = clone / ".venv" / "bin" / "python"
    probe = subprocess.run([str(venv_python), "-c", "import importlib.util as u, json; print(json.dumps("
                            "{m: u.find_spec(m) is not None for m in ['numpy', 'matplotlib', 'jupyterlab', "
                            "'ipympl', 'artanim_ref', 'autograder.student', 'scipy', 'pytest', 'nbgrader', "
                            "'autograder.suites', 'autograder.grade']}))"],
                           capture_output=True, text=True, cwd=tmp_path, timeout=120)
    found = json.loads(probe.stdout)
    assert all(found[m] for m in ("numpy", "matplotlib", "jupyterlab", "ipympl", "artanim_ref", "autograder.student"))
    assert not any(found[m] for m in ("scipy", "pytest", "nbgrader", "autograder.suites", "autograder.grade")), found
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    lab = subprocess.Popen(["make", "lab", f"PORT={port}"], cwd=clone, env={**env, "HOME": str(tmp_path)},
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline, status = time.monotonic() + 120, None
        while time.monotonic() < deadline and status is None:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/api/status", timeout=2)
                status = 200
            except urllib.error.HTTPError as exc:  # up, and asking for its token
                status = exc.code
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                time.sleep(0.5)
        assert status in (200, 403), "make lab did not serve JupyterLab within 120 s"
    finally:
        os.killpg(lab.pid, 15)
        lab.wait(timeout=30)
