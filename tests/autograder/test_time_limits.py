"""Time limits (issue 23, item 7): a cell that ran to its limit in the first kernel is not run again in the
kernel of the strict seal; the per-call limit is the grader's (see test_grading's cancelled alarm)."""

from pathlib import Path

import nbformat

from autograder import grade
from autograder.sandbox import ExecOutcome, Isolation
from autograder.suites import get_suite

REPO = Path(__file__).resolve().parents[2]
LOOP = "while True:\n    pass"


class RecordingKernel:
    """Stands in for the sandboxed kernel: records what each kernel runs; a loop "times out"."""

    runs: list[tuple[str, str]] = []

    def __init__(self, limits, overlays=(), python_path=(), environment=None):
        self.which = "strict" if overlays else "first"
        self.isolation = Isolation(mode="fake")
        self.alive = True

    def start(self):
        RecordingKernel.runs.append((self.which, "<start>"))
        return self

    def launch(self):
        RecordingKernel.runs.append((self.which, "<launch>"))
        return self

    def execute(self, code, timeout, silent=False):
        RecordingKernel.runs.append((self.which, code))
        if code == LOOP:
            return ExecOutcome("timeout", f"ran longer than {timeout:g} s and was interrupted")
        return ExecOutcome("ok")

    def converse(self, code, respond, timeout):
        RecordingKernel.runs.append((self.which, code))
        respond("artanim-record {}")
        respond('artanim-record {"i": 0, "missing": true}')
        return ExecOutcome("ok")

    def stop_strays(self):
        return 0

    def shutdown(self):
        self.alive = False


def test_a_cell_that_timed_out_in_the_first_kernel_is_skipped_in_the_strict_one(tmp_path, monkeypatch):
    nb = nbformat.read(REPO / "solutions" / "05_joint_constraints.ipynb", as_version=4)
    nb.cells.insert(3, nbformat.v4.new_code_cell(LOOP))
    path = tmp_path / "05_joint_constraints.ipynb"
    nbformat.write(nb, path)
    RecordingKernel.runs = []
    monkeypatch.setattr(grade, "Kernel", RecordingKernel)
    suite = get_suite("05_joint_constraints")
    assert grade.allowed_exercises(suite), "05 needs exercises graded under the strict seal for this test"
    result = grade.grade_submission(path, "s", suite, 1, strict_kernel={"overlays": [("/strict", "/strict")]})
    loops = [which for which, code in RecordingKernel.runs if code == LOOP]
    assert loops == ["first"], loops
    assert any(which == "strict" for which, _ in RecordingKernel.runs), "the strict kernel ran the notebook"
    assert [c["status"] for c in result["cells"]] == ["timeout"]


def test_the_second_kernel_boots_while_the_first_runs_the_notebook(tmp_path, monkeypatch):
    """Launched (not waited for) before the first kernel's cells, started when its first exercise is called."""
    path = tmp_path / "05_joint_constraints.ipynb"
    path.write_bytes((REPO / "solutions" / "05_joint_constraints.ipynb").read_bytes())
    RecordingKernel.runs = []
    monkeypatch.setattr(grade, "Kernel", RecordingKernel)
    grade.grade_submission(path, "s", get_suite("05_joint_constraints"), 1,
                           strict_kernel={"overlays": [("/strict", "/strict")]})
    events = RecordingKernel.runs
    launch = events.index(("strict", "<launch>"))
    first_cell = next(i for i, (which, code) in enumerate(events) if which == "first" and not code.startswith("<"))
    strict_start = events.index(("strict", "<start>"))
    assert launch < first_cell < strict_start, events[:5]
    assert ("strict", "<launch>") not in events[launch + 1:], "launched once"
