"""release: solution regions become stubs, outputs go, bytes are deterministic."""

import subprocess
import sys

import nbformat
import pytest

from autograder.release import release, release_notebook, stub_source

REPO = __import__('pathlib').Path(__file__).resolve().parents[2]

SOLUTION_CELL = '''def quat_conj(q):
    """Conjugate."""
    q = np.asarray(q, float)
    ### BEGIN SOLUTION
    out = q.copy()
    out[..., 1:] *= -1
    return out
    ### END SOLUTION

x = 1'''


def test_stub_replaces_region_at_marker_indentation():
    out = stub_source(SOLUTION_CELL)
    assert '    raise NotImplementedError("quat_conj: write your solution here")' in out.split("\n")
    assert "out[..., 1:]" not in out and "BEGIN" not in out
    assert out.startswith('def quat_conj(q):\n    """Conjugate."""') and out.endswith("x = 1")


def test_stubbed_code_raises_not_implemented():
    namespace = {"np": __import__("numpy")}
    exec(stub_source(SOLUTION_CELL), namespace)
    with pytest.raises(NotImplementedError, match="quat_conj: write your solution here"):
        namespace["quat_conj"]([1, 0, 0, 0])


@pytest.mark.parametrize("bad", ["### BEGIN SOLUTION\nx", "x\n### END SOLUTION",
                                 "### BEGIN SOLUTION\n### BEGIN SOLUTION\n### END SOLUTION"])
def test_unbalanced_markers_are_refused(bad):
    with pytest.raises(ValueError):
        stub_source(bad)


def _solution_notebook():
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    cell = nbformat.v4.new_code_cell(SOLUTION_CELL, metadata={"nbgrader": {"grade_id": "quat_conj"}})
    cell.outputs = [nbformat.v4.new_output("stream", text="hello")]
    cell.execution_count = 3
    nb.cells = [nbformat.v4.new_markdown_cell("# Title"), cell]
    return nb


def test_release_clears_outputs_keeps_metadata():
    out = release_notebook(_solution_notebook())
    code = out.cells[1]
    assert code.outputs == [] and code.execution_count is None
    assert code.metadata["nbgrader"]["grade_id"] == "quat_conj"
    assert out.metadata["kernelspec"]["name"] == "python3"


def test_release_is_deterministic_and_check_detects_staleness(tmp_path):
    solutions, notebooks = tmp_path / "solutions", tmp_path / "notebooks"
    solutions.mkdir()
    nbformat.write(_solution_notebook(), solutions / "01_demo.ipynb")
    assert release(solutions, notebooks, check=True).stale  # missing
    first = release(solutions, notebooks)
    data = (notebooks / "01_demo.ipynb").read_bytes()
    assert first.written and data.endswith(b"\n")
    assert release(solutions, notebooks).written == []
    assert (notebooks / "01_demo.ipynb").read_bytes() == data
    assert release(solutions, notebooks, check=True).stale == []
    (notebooks / "01_demo.ipynb").write_bytes(data.replace(b"Title", b"Changed"))
    (notebooks / "99_orphan.ipynb").write_bytes(data)
    stale = release(solutions, notebooks, check=True).stale
    assert any("out of date" in s for s in stale) and any("no source" in s for s in stale)


def test_cli_check_exit_codes(tmp_path):
    solutions = tmp_path / "solutions"
    solutions.mkdir()
    nbformat.write(_solution_notebook(), solutions / "01_demo.ipynb")
    cmd = [sys.executable, "-m", "autograder", "release", "--check", "--solutions", str(solutions),
           "--notebooks", str(tmp_path / "notebooks"), "--cases", str(tmp_path / "cases")]
    stale = subprocess.run(cmd, capture_output=True, text=True)
    assert stale.returncode == 1 and "01_demo.ipynb" in stale.stdout
    subprocess.run(cmd[:4] + cmd[5:], check=True, capture_output=True)
    assert subprocess.run(cmd, capture_output=True).returncode == 0


def test_repository_notebooks_are_up_to_date():
    if not any((REPO / "solutions").glob("*.ipynb")):
        pytest.skip("solutions/ has no notebooks yet")
    run = subprocess.run([sys.executable, "-m", "autograder", "release", "--check"],
                         cwd=REPO, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
