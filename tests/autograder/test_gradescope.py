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
