"""Same notebook, same grade (issue 23, item 1): the class seed, from the assignment and a course secret.

A notebook whose score depends on the random cases (its slerp is right only for t <= 0.5) is graded
in two separate batches (two grader processes, no ``--seed``), in the Gradescope bundle, and through
the nbgrader route (the stored cases of the class seed read by ``check()``): every score is the same.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import nbformat
import pytest
from build_fixtures import ALL_CORRECT, plain, student

from autograder.seed import (
    ORIGIN_GIVEN,
    ORIGIN_NAME_ONLY,
    ORIGIN_SECRET,
    SECRET_FILE_ENV,
    SecretError,
    class_seed,
    create_secret,
    derive,
    read_secret,
)
from autograder.student.case import PUBLIC_SEED

ASSIGNMENT = "fixture_quaternions"
GRADE = [sys.executable, "-m", "autograder"]
HALF_RIGHT_SLERP = (plain("slerp").replace("def slerp(", "def _slerp(")
                    + "\n\n\ndef slerp(q0, q1, t):\n    return np.asarray(q0, float) if t > 0.5 else _slerp(q0, q1, t)")


def _notebook(path: Path) -> Path:
    cells = [c for c in ALL_CORRECT if "def slerp(" not in c] + [HALF_RIGHT_SLERP]
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(student(cells), path)
    return path


@pytest.fixture
def secret(tmp_path, monkeypatch) -> Path:
    path = create_secret(tmp_path / "course-secret")
    monkeypatch.setenv(SECRET_FILE_ENV, str(path))
    return path


# -- the seed itself ------------------------------------------------------------------------------
def test_the_class_seed_is_a_function_of_the_assignment_and_the_secret(secret):
    one, other = read_secret(secret), b"another course's secret, long enough"
    assert derive(ASSIGNMENT, one) == derive(ASSIGNMENT, one)
    assert derive(ASSIGNMENT, one) != derive(ASSIGNMENT, other)
    assert derive(ASSIGNMENT, one) != derive("fixture_rotations", one)
    assert class_seed(ASSIGNMENT) == class_seed(ASSIGNMENT)
    assert class_seed(ASSIGNMENT).origin == ORIGIN_SECRET
    assert class_seed(ASSIGNMENT, seed=5).value == 5 and class_seed(ASSIGNMENT, seed=5).origin == ORIGIN_GIVEN
    assert class_seed(ASSIGNMENT).value != PUBLIC_SEED


def test_without_a_secret_the_seed_is_still_fixed_and_says_anyone_can_compute_it(tmp_path, monkeypatch):
    monkeypatch.delenv(SECRET_FILE_ENV, raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    seed = class_seed(ASSIGNMENT)
    assert seed.origin == ORIGIN_NAME_ONLY and seed.value == derive(ASSIGNMENT, None)


def test_a_secret_is_created_once_readable_by_its_owner_only(tmp_path):
    path = create_secret(tmp_path / "dir" / "secret")
    assert path.stat().st_mode & 0o077 == 0 and len(path.read_text().strip()) >= 32
    with pytest.raises(SecretError, match="already exists"):
        create_secret(path)


def test_a_bad_secret_file_is_refused_with_what_to_do(tmp_path, monkeypatch):
    monkeypatch.setenv(SECRET_FILE_ENV, str(tmp_path / "missing"))
    with pytest.raises(SecretError, match="cannot read the course secret"):
        class_seed(ASSIGNMENT)
    (tmp_path / "short").write_text("abc\n")
    with pytest.raises(SecretError, match="at least 16"):
        class_seed(ASSIGNMENT, secret_file=tmp_path / "short")
    run = subprocess.run(GRADE + ["grade", str(tmp_path), "--assignment", ASSIGNMENT, "--out", str(tmp_path / "o")],
                         capture_output=True, text=True, env={**os.environ, SECRET_FILE_ENV: str(tmp_path / "short")})
    assert run.returncode == 2 and "at least 16" in run.stderr


def test_the_secret_command_writes_a_secret_and_never_replaces_it(tmp_path):
    target = tmp_path / "secret"
    first = subprocess.run(GRADE + ["secret", "--secret-file", str(target)], capture_output=True, text=True)
    assert first.returncode == 0 and target.is_file(), first.stderr
    again = subprocess.run(GRADE + ["secret", "--secret-file", str(target)], capture_output=True, text=True)
    assert again.returncode == 2 and "already exists" in again.stderr


# -- the same grade everywhere --------------------------------------------------------------------
def _batch(subs: Path, out: Path, env: dict) -> dict:
    run = subprocess.run(GRADE + ["grade", str(subs), "--assignment", ASSIGNMENT, "--out", str(out), "--timeout", "20"],
                         capture_output=True, text=True, env=env, timeout=600)
    assert run.returncode == 0, run.stderr
    return json.loads((out / "ann" / "result.json").read_text())


def _slerp_score(result: dict) -> float:
    return next(e["score"] for e in result["exercises"] if e["id"] == "slerp")


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("class-seed")
    secret = create_secret(root / "course-secret")
    env = {**os.environ, SECRET_FILE_ENV: str(secret)}
    subs = root / "subs"
    _notebook(subs / "ann" / f"{ASSIGNMENT}.ipynb")
    first = _batch(subs, root / "out-1", env)
    second = _batch(subs, root / "out-2", env)
    other = _batch(subs, root / "out-other", {**env, SECRET_FILE_ENV: str(create_secret(root / "other-secret"))})
    return {"root": root, "secret": secret, "env": env, "first": first, "second": second, "other": other}


def test_separate_batches_in_separate_processes_give_the_same_grade(graded):
    first, second = graded["first"], graded["second"]
    assert first["seed"] == second["seed"] and first["seed_origin"] == ORIGIN_SECRET
    assert first["score"] == second["score"] and first["exercises"] == second["exercises"]
    assert 0 < _slerp_score(first) < 2, "the test needs a score that depends on the cases"


def test_another_course_secret_gives_another_seed(graded):
    assert graded["other"]["seed"] != graded["first"]["seed"]


def test_the_gradescope_bundle_grades_with_the_class_seed(graded, tmp_path):
    bundle = tmp_path / "autograder.zip"
    built = subprocess.run(GRADE + ["gradescope", "--assignment", ASSIGNMENT, "-o", str(bundle)],
                           capture_output=True, text=True, env=graded["env"])
    assert built.returncode == 0, built.stderr
    root = tmp_path / "autograder"
    with zipfile.ZipFile(bundle) as zf:
        assert zf.read("course-secret").strip() == graded["secret"].read_bytes().strip()
        zf.extractall(root / "source")
    scores = []
    for _ in range(2):  # a resubmission scores the same
        shutil.rmtree(root / "results", ignore_errors=True)
        shutil.rmtree(root / "submission", ignore_errors=True)
        _notebook(root / "submission" / "hw.ipynb")
        env = {k: v for k, v in os.environ.items() if k != SECRET_FILE_ENV}  # the bundle's own secret
        env.update(ARTANIM_AUTOGRADER_ROOT=str(root), ARTANIM_PYTHON=sys.executable)
        run = subprocess.run(["bash", str(root / "source" / "run_autograder")], env=env, capture_output=True,
                             text=True, timeout=600, cwd=root)
        assert run.returncode == 0, run.stderr
        results = json.loads((root / "results" / "results.json").read_text())
        scores.append((results["score"], {t["name"]: t["score"] for t in results["tests"]}))
    assert scores[0] == scores[1]
    assert scores[0][0] == graded["first"]["score"]
    assert scores[0][1]["slerp"] == _slerp_score(graded["first"])


def test_the_nbgrader_route_checks_on_the_class_cases(graded, tmp_path):
    cases = tmp_path / "class-cases"
    wrote = subprocess.run(GRADE + ["cases", ASSIGNMENT, "--out", str(cases)], capture_output=True, text=True,
                           env=graded["env"])
    assert wrote.returncode == 0, wrote.stderr
    stored = json.loads((cases / f"{ASSIGNMENT}.json").read_text())
    assert stored["seed"] == graded["first"]["seed"]
    # what a check cell gives nbgrader, in the notebook's own kernel, with the class's cases
    code = ("import numpy as np\nfrom autograder import check\n" + HALF_RIGHT_SLERP
            + f"\nprint(float(check(slerp, {ASSIGNMENT!r}).points))")
    env = {**os.environ, "ARTANIM_CASES_PATH": str(cases), "NBGRADER_EXECUTION": "autograde"}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 0, run.stderr
    assert float(run.stdout.strip().splitlines()[-1]) == _slerp_score(graded["first"])
