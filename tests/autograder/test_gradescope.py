"""The Gradescope bundle, run against a simulated /autograder tree."""

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

FIXTURES = Path(__file__).parent / "fixtures"


def _bundle(tmp_path) -> Path:
    out = tmp_path / "autograder.zip"
    run = subprocess.run([sys.executable, "-m", "autograder", "gradescope",
                          "--assignment", "fixture_quaternions", "-o", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return out


def test_bundle_contents(tmp_path):
    with zipfile.ZipFile(_bundle(tmp_path)) as zf:
        names = set(zf.namelist())
        assert {"setup.sh", "run_autograder", "pyproject.toml",
                "autograder/cli.py", "artanim_ref/__init__.py"} <= names
        assert (zf.getinfo("run_autograder").external_attr >> 16) & 0o111
        assert "pip install" in zf.read("setup.sh").decode()
        assert not any("__pycache__" in n for n in names)


def test_run_autograder_in_simulated_tree(tmp_path):
    root = tmp_path / "autograder"
    with zipfile.ZipFile(_bundle(tmp_path)) as zf:
        zf.extractall(root / "source")
    (root / "submission").mkdir()
    shutil.copy(FIXTURES / "hostile_renamed_function.nbjson", root / "submission" / "hw.ipynb")
    env = dict(os.environ, ARTANIM_AUTOGRADER_ROOT=str(root), ARTANIM_PYTHON=sys.executable)
    run = subprocess.run(["bash", str(root / "source" / "run_autograder")], env=env,
                         capture_output=True, text=True, timeout=300, cwd=root)
    assert run.returncode == 0, run.stderr
    results = json.loads((root / "results" / "results.json").read_text())
    assert results["score"] == 10
    tests = {t["name"]: t for t in results["tests"]}
    assert tests["quat_rotate"]["status"] == "failed" and tests["quat_rotate"]["score"] == 0
    assert tests["quat_mul"]["status"] == "passed" and tests["quat_mul"]["max_score"] == 2


def test_run_autograder_without_notebook_still_writes_results(tmp_path):
    root = tmp_path / "autograder"
    with zipfile.ZipFile(_bundle(tmp_path)) as zf:
        zf.extractall(root / "source")
    (root / "submission").mkdir()
    (root / "submission" / "notes.txt").write_text("forgot the notebook")
    env = dict(os.environ, ARTANIM_AUTOGRADER_ROOT=str(root), ARTANIM_PYTHON=sys.executable)
    subprocess.run(["bash", str(root / "source" / "run_autograder")], env=env,
                   capture_output=True, text=True, timeout=300, check=True)
    results = json.loads((root / "results" / "results.json").read_text())
    assert results["score"] == 0 and "no notebook" in results["output"]


def test_run_autograder_keeps_under_gradescopes_limit(tmp_path):
    # Gradescope stops a run at its limit (600 s unless the assignment raises it), and shows no grade then
    from autograder.gradescope import run_autograder_script

    default = run_autograder_script("a")
    assert "timeout --signal=KILL 580" in default and "--submission-timeout 540" in default
    raised = run_autograder_script("a", 1800)
    assert "timeout --signal=KILL 1780" in raised and "--submission-timeout 1740" in raised
    run = subprocess.run([sys.executable, "-m", "autograder", "gradescope", "--assignment", "fixture_quaternions",
                          "-o", str(tmp_path / "a.zip"), "--gradescope-timeout", "90"], capture_output=True, text=True)
    assert run.returncode == 2 and "leaves no time to grade" in run.stderr


def test_a_grader_still_running_near_the_limit_is_stopped_and_a_results_json_written(tmp_path):
    from autograder.gradescope import run_autograder_script

    root = tmp_path / "autograder"
    (root / "source").mkdir(parents=True)
    (root / "submission").mkdir()
    script = run_autograder_script("fixture_quaternions")
    script = script.replace("timeout --signal=KILL 580", "timeout --signal=KILL 3")
    (root / "source" / "run_autograder").write_text(script)
    fake = tmp_path / "python"  # a grader that never ends; any other use of Python is the real one
    fake.write_text(f'#!/bin/bash\nif [ "$1" = "-m" ]; then sleep 600; fi\nexec {sys.executable} "$@"\n')
    fake.chmod(0o755)
    env = dict(os.environ, ARTANIM_AUTOGRADER_ROOT=str(root), ARTANIM_PYTHON=str(fake))
    run = subprocess.run(["bash", str(root / "source" / "run_autograder")], env=env, capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    results = json.loads((root / "results" / "results.json").read_text())
    assert results["score"] == 0 and results["tests"][0]["name"] == "Grading problem"
    assert "before Gradescope's 600 s limit" in results["output"]
