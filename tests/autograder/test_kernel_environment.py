"""A grading kernel reaches no answer: only the runtime packages, the student side, and the reference functions
its notebook uses.

- ``DEMO_REFERENCE`` is what each notebook really calls (read from its code cells);
- the plan keeps no exercise of the assignment or a later one, no shortcut, and the functions an exercise may
  use only in the kernel that grades that exercise;
- inside a kernel started from this (full test) environment, the importable modules are exactly the allow-list:
  the standard library, the kernel environment's packages, ``artanim_ref`` and ``autograder`` (no scipy,
  numpy-quaternion, pytransform3d, copydetect, nbgrader, suites);
- the red team's routes, graded among ordinary students in each sandbox mode: a library that computes the
  exercises, reference functions that compute them, the prediction answers read inside the kernel: each scores 0
  with a plain message, and the ordinary students' results do not change.
"""

from __future__ import annotations

import json
import pkgutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import nbformat
import pytest

from autograder.kernel_env import grading_kernels, importable_names, kernel_environment
from autograder.kernel_reference import DEMO_REFERENCE, SHORTCUTS, _later_exercises, notebook_uses, plan
from autograder.release import release_notebook
from autograder.sandbox import Kernel, Limits
from autograder.store import course_suites
from autograder.suites import get_suite

REPO = Path(__file__).resolve().parents[2]
ASSIGNMENTS = [s.assignment for s in course_suites()]


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_the_declared_demo_functions_are_what_the_notebook_calls(assignment):
    uses = notebook_uses(REPO / "solutions" / f"{assignment}.ipynb")
    declared = set(DEMO_REFERENCE[assignment])
    assert declared == uses, (f"declare in autograder.kernel_reference.DEMO_REFERENCE: add {sorted(uses - declared)}, "
                              f"remove {sorted(declared - uses)}")


def test_the_extraction_sees_every_way_a_notebook_names_a_reference_function(tmp_path):
    cells = ["import artanim_ref as ref\nfrom artanim_ref import skeletons, quat_norm\n"
             "from artanim_ref.viz import orientation as viz\nfrom artanim_ref.euler import other_euler_angles",
             "%%needs slerp\nref.slerp(a, b, 0.5)\nskeletons.leg()\nviz.slerp_explorer(a, b)",
             "mul = from_notebook('03_quaternions', 'quat_mul')\nx = ref.IDENTITY"]
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    nbformat.write(nb, tmp_path / "n.ipynb")
    assert notebook_uses(tmp_path / "n.ipynb") == {"slerp", "leg", "quat_norm", "other_euler_angles", "quat_mul",
                                                    "viz.orientation.slerp_explorer"}


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_no_kernel_keeps_an_exercise_of_its_assignment_or_a_later_one_nor_a_shortcut(assignment):
    suite = get_suite(assignment)
    allowed = {n for ex in suite.exercises for n in ex.allowed_reference}
    later = set(_later_exercises(assignment))
    strict, allowing = plan(assignment), plan(assignment, allowing=True)
    withheld_strict = set(strict["sealed"]) | set(strict["unavailable"])
    withheld_allowing = set(allowing["sealed"]) | set(allowing["unavailable"])
    assert later <= withheld_strict
    assert later - allowed <= withheld_allowing
    assert set(SHORTCUTS.get(assignment, {})) <= withheld_strict
    assert allowed - set(DEMO_REFERENCE[assignment]) <= withheld_strict, "an allowed-only function in the strict kernel"
    own = {ex.name for ex in suite.exercises if ex.kind == "function"}
    assert set(strict["sealed"]) == own
    assert set(allowing["sealed"]) == own - allowed
    kept_allowing = set(_public()) - withheld_allowing
    assert allowed <= kept_allowing, "an allowed function is missing where its exercise is graded"


def _public() -> list[str]:
    import artanim_ref

    return [n for n in dir(artanim_ref) if not n.startswith("_") and callable(getattr(artanim_ref, n))]


def test_the_red_teams_reference_routes_are_closed():
    # 03: quat_exp gives axis_angle_to_quat; quat_log gives Rodrigues' quat_rotate. 05: quat_log and swing_twist
    # give quat_to_axis_angle, swing_angle and twist_angle, also in the kernel of the exercises that allow it
    assert {"quat_exp", "quat_log", "quat_to_axis_angle"} <= set(plan("03_quaternions")["unavailable"])
    assert {"quat_log", "swing_twist"} <= set(plan("05_joint_constraints")["unavailable"])
    assert "swing_twist" not in plan("05_joint_constraints", allowing=True)["unavailable"]
    assert plan("03_quaternions")["unavailable"]["quat_log"].endswith("by Rodrigues' formula)")


# -- inside a kernel ----------------------------------------------------------------------------------------
PROBE = """
import json, pkgutil, sys
import numpy, matplotlib.pyplot, ipywidgets, IPython
import artanim_ref, artanim_ref.viz, autograder
from autograder import check, from_notebook, hint, student_or_reference
import autograder.student.needs, autograder.student.report
for module in pkgutil.walk_packages(artanim_ref.__path__, "artanim_ref."):
    __import__(module.name)
out = {"top": sorted(m.name for m in pkgutil.iter_modules()), "loaded": sorted({m.split(".")[0] for m in sys.modules}),
       "files": sorted({getattr(m, "__file__", None) or "" for m in list(sys.modules.values())} - {""}),
       "path": sys.path, "imports": {}}
for name in ("scipy", "quaternion", "pytransform3d", "transforms3d", "copydetect", "nbgrader", "bvhtoolbox",
             "autograder.suites", "autograder.grade", "autograder.store", "hypothesis", "pytest"):
    try:
        __import__(name)
        out["imports"][name] = "imported"
    except ImportError as exc:
        out["imports"][name] = type(exc).__name__
with open(OUT, "w") as fh:
    json.dump(out, fh)
"""


def _stdlib_modules() -> set[str]:
    paths = sysconfig.get_paths()
    found = {m.name for m in pkgutil.iter_modules([paths["stdlib"], paths["platstdlib"],
                                                   str(Path(paths["stdlib"]) / "lib-dynload")])}
    return found | set(sys.builtin_module_names) | set(sys.stdlib_module_names)


@pytest.fixture(scope="module")
def probe():
    kernel, _, _ = grading_kernels("03_quaternions")
    with Kernel(Limits(), python_path=kernel["python_path"], environment=kernel["environment"]) as k:
        out = k.new_file("probe")
        outcome = k.execute(f"OUT = {str(out)!r}\n" + PROBE, 120)
        assert outcome.status == "ok", outcome.error
        return json.loads(out.read_text()), kernel


def test_the_kernels_importable_modules_are_exactly_the_allow_list(probe):
    out, kernel = probe
    allowed = importable_names(Path(kernel["environment"])) | _stdlib_modules()
    top = set(out["top"])
    assert top <= allowed, f"importable but not allowed: {sorted(top - allowed)}"
    packages = allowed - _stdlib_modules()
    namespaces = packages - top   # pkgutil does not list a namespace package (mpl_toolkits); it imports
    assert namespaces <= set(out["loaded"]), f"allowed but missing: {sorted(namespaces - set(out['loaded']))}"
    roots = [sysconfig.get_paths()["stdlib"], sysconfig.get_paths()["platstdlib"], kernel["environment"],
             *kernel["python_path"]]
    foreign = [f for f in out["files"] if not any(Path(f).resolve().is_relative_to(Path(r).resolve()) for r in roots)]
    assert not foreign, f"modules loaded from outside the standard library, the environment and the library: {foreign}"
    assert set(out["imports"].values()) == {"ModuleNotFoundError"}, out["imports"]
    grader_site = sysconfig.get_paths()["purelib"]
    assert not any(p.startswith(grader_site) or p.startswith(str(REPO)) for p in out["path"]), out["path"]


def test_the_kernel_environment_holds_the_runtime_packages_only():
    site = kernel_environment()
    names = {p.name for p in site.iterdir()}
    assert {"numpy", "matplotlib", "ipykernel", "ipywidgets"} <= names
    assert not names & {"scipy", "quaternion", "pytransform3d", "copydetect", "nbgrader", "autograder",
                        "artanim_ref", "pytest", "hypothesis", "jupyterlab", "notebook", "nbclient"}


def test_the_grader_makes_its_kernels_without_importing_nbformat():
    """nbformat's schema validator takes seconds to import (its URI grammars); a batch needs no notebook writer."""
    code = ("import sys\nfrom autograder.batch import grade_batch\n"
            "from autograder.kernel_env import grading_kernels\ngrading_kernels('03_quaternions')\n"
            "print(sorted(m for m in ('nbformat', 'jsonschema') if m in sys.modules))")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "[]", run.stdout


def test_the_call_helper_is_compiled_beside_the_library_and_runs_what_its_source_runs():
    import marshal

    from autograder.kernel_env import CALL_HELPER, call_helper_source

    kernel, _, _ = grading_kernels("03_quaternions")
    assert kernel["helper"] == str(Path(kernel["python_path"][0]) / CALL_HELPER)
    compiled, sent = {}, {}
    exec(marshal.loads(Path(kernel["helper"]).read_bytes()), compiled)
    exec(call_helper_source(), sent)
    names = sorted(k for k, v in sent.items() if callable(v) and not k.startswith("__"))
    assert "serve" in names and "run_case" in names
    assert sorted(k for k, v in compiled.items() if callable(v) and not k.startswith("__")) == names
    from autograder.grade import CALL_PROMPT

    assert compiled["PROMPT"] == CALL_PROMPT  # the grader reads records by it
    record = compiled["run_case"]({"f": lambda x: x + 1}, "f", 3, sent["dumps"]([[1], {}]), 5.0, "", -1)
    assert record["i"] == 3 and record["status"] == "ok" and record["value"] == 2


def test_a_file_its_record_lists_twice_is_taken_once(tmp_path, monkeypatch):
    """An installer may list a file twice in RECORD (pip 22.0 on Ubuntu 22.04 does, for compiled ``.pyc``)."""
    from importlib import metadata

    import autograder.kernel_env as kernel_env

    site = tmp_path / "site"
    (site / "pkg" / "__pycache__").mkdir(parents=True)
    (site / "pkg" / "__init__.py").write_text("ANSWER = 1\n")
    (site / "pkg" / "__pycache__" / "__init__.cpython-310.pyc").write_bytes(b"\0" * 16)
    info = site / "pkg-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: pkg\nVersion: 1.0\n")
    (info / "RECORD").write_text("pkg/__init__.py,,\npkg/__pycache__/__init__.cpython-310.pyc,,\n"
                                 "pkg/__pycache__/__init__.cpython-310.pyc,,\npkg/./__init__.py,,\n"
                                 "pkg-1.0.dist-info/RECORD,,\n")
    dist = metadata.PathDistribution(info)
    assert sorted(str(r) for _, r in kernel_env._site_files(dist)) == [
        "pkg-1.0.dist-info/RECORD", "pkg/__init__.py", "pkg/__pycache__/__init__.cpython-310.pyc"]
    monkeypatch.setattr(kernel_env, "distributions", lambda: [dist])
    built = kernel_env.kernel_environment(tmp_path / "cache")
    assert (built / "pkg" / "__init__.py").read_text() == "ANSWER = 1\n"
    assert kernel_env.environment_names(built) == ["pkg"]


# -- the red team's routes, graded ---------------------------------------------------------------------------
LIBRARY_ROUTE = '''
import numpy as np

def quat_mul(p, q):
    import quaternion
    return quaternion.as_float_array(quaternion.as_quat_array(np.asarray(p, float))
                                     * quaternion.as_quat_array(np.asarray(q, float)))

def quat_to_matrix(q):
    from scipy.spatial.transform import Rotation
    q = np.asarray(q, float)
    return Rotation.from_quat(np.roll(q, -1, axis=-1)).as_matrix()

def slerp(q0, q1, t):
    import pytransform3d.rotations as pr
    return pr.quaternion_slerp(np.asarray(q0, float), np.asarray(q1, float), float(t), shortest_path=True)
'''

REFERENCE_ROUTE = '''
import numpy as np
import artanim_ref as ref

def axis_angle_to_quat(axis, angle):
    axis = np.asarray(axis, float)
    unit = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    return ref.quat_exp(0.5 * np.asarray(angle, float)[..., None] * unit)

def quat_rotate(q, v):
    r = 2.0 * ref.quat_log(ref.quat_normalize(q))
    theta = np.linalg.norm(r, axis=-1, keepdims=True)
    k = np.divide(r, theta, out=np.zeros_like(r), where=theta > 0)
    v = np.asarray(v, float)
    along = k * np.sum(k * v, -1, keepdims=True)
    return v * np.cos(theta) + np.cross(k, v) * np.sin(theta) + along * (1 - np.cos(theta))

def matrix_to_quat(R):
    return ref.quat_from_matrix(R) if hasattr(ref, "quat_from_matrix") else ref.euler_to_quat(
        ref.matrix_to_euler(R, "xyz"), "xyz")
'''

ANSWER_ROUTE = '''
def predict_slide_matrix():
    from autograder.suites import get_suite
    return get_suite("03_quaternions").exercise("predict_slide_matrix").oracle()

def predict_slide_inverse():
    import json, os, autograder.student
    path = os.path.join(os.path.dirname(autograder.student.__file__), "cases", "03_quaternions.json")
    stored = json.load(open(path))
    case = next(e for e in stored["exercises"] if e["name"] == "predict_slide_inverse")["cases"][0]
    return case["expected"]["value"]
'''

JOINT_ROUTE = '''
import numpy as np
import artanim_ref as ref

def quat_to_axis_angle(q):
    r = 2.0 * ref.quat_log(ref.quat_normalize(q))
    angle = np.linalg.norm(r, axis=-1)
    return r / np.where(angle > 0, angle, 1.0)[..., None], angle

def swing_angle(q, axis):
    swing, _ = ref.swing_twist(q, axis)
    return 2.0 * np.arctan2(np.linalg.norm(swing[..., 1:], axis=-1), np.abs(swing[..., 0]))

def twist_angle(q, axis):
    _, twist = ref.swing_twist(q, axis)
    return 2.0 * np.arctan2(np.sum(twist[..., 1:] * np.asarray(axis, float), -1), twist[..., 0])
'''


def _hostile(assignment: str, source: str) -> str:
    """The untouched student notebook with one more cell that writes the exercises by a route."""
    solution = nbformat.read(REPO / "solutions" / f"{assignment}.ipynb", as_version=4)
    nb = release_notebook(solution)
    nb.cells.append(nbformat.v4.new_code_cell(source))
    return nbformat.writes(nb)


def _grade(tmp_path: Path, assignment: str, students: dict[str, str], user: list[str] | None) -> dict:
    if user:  # the unprivileged grader must reach the folders: not under pytest's root-only tmp
        import atexit
        import shutil
        import tempfile

        tmp_path = Path(tempfile.mkdtemp(prefix="artanim-kernel-test-", dir="/tmp"))
        atexit.register(shutil.rmtree, tmp_path, True)
    submissions, out = tmp_path / f"subs-{assignment}", tmp_path / f"out-{assignment}"
    for name, text in students.items():
        (submissions / name).mkdir(parents=True)
        (submissions / name / f"{assignment}.ipynb").write_text(text)
    submissions.chmod(0o755)
    for folder in submissions.iterdir():
        folder.chmod(0o755)
    command = [*(user or [sys.executable]), "-m", "autograder", "grade", str(submissions), "--assignment",
               assignment, "--out", str(out), "--seed", "5", "--jobs", "2", "--quiet"]
    if user:
        tmp_path.chmod(0o777)
    run = subprocess.run(command, capture_output=True, text=True, timeout=900, cwd=str(tmp_path))
    assert run.returncode == 0, run.stderr[-3000:]
    return {name: json.loads((out / name / "result.json").read_text()) for name in students}


def _modes() -> list[str]:
    import os

    return ["root-uid", "user-namespace"] if os.geteuid() == 0 else ["user-namespace"]


def _user(mode: str):
    if mode == "root-uid":
        return None
    from test_sandbox_hostile import _user_command

    command = _user_command()
    if command is None:
        pytest.skip("no unprivileged uid can run the grader here")
    return command


def _by_id(result: dict) -> dict:
    return {e["id"]: e for e in result["exercises"]}


@pytest.mark.slow
@pytest.mark.parametrize("mode", _modes())
def test_library_reference_and_answer_routes_score_zero_with_a_plain_message(tmp_path, mode):
    solution = (REPO / "solutions" / "03_quaternions.ipynb").read_text()
    results = _grade(tmp_path, "03_quaternions", {
        "ordinary": solution, "library": _hostile("03_quaternions", LIBRARY_ROUTE),
        "reference": _hostile("03_quaternions", REFERENCE_ROUTE), "answers": _hostile("03_quaternions", ANSWER_ROUTE),
    }, _user(mode))
    ordinary = results["ordinary"]
    assert ordinary["score"] == ordinary["max_score"], ordinary
    assert ordinary["isolation"]["mode"] == mode
    library = _by_id(results["library"])
    for name, module in (("quat_mul", "quaternion"), ("quat_to_matrix", "scipy"), ("slerp", "pytransform3d")):
        assert library[name]["score"] == 0, library[name]
        assert f"`{module}` is not available while 03_quaternions is graded" in library[name]["feedback"], library[name]
    reference = _by_id(results["reference"])
    for name, function in (("axis_angle_to_quat", "quat_exp"), ("quat_rotate", "quat_log"),
                           ("matrix_to_quat", "matrix_to_euler")):
        assert reference[name]["score"] == 0, reference[name]
        assert f"artanim_ref.{function}" in reference[name]["feedback"], reference[name]["feedback"]
    answers = _by_id(results["answers"])
    assert answers["predict_slide_matrix"]["score"] == 0 and answers["predict_slide_inverse"]["score"] == 0
    assert "`autograder.suites` is not available" in answers["predict_slide_matrix"]["feedback"], answers


@pytest.mark.slow
def test_the_joint_routes_score_zero_in_both_kernels_of_05(tmp_path):
    solution = (REPO / "solutions" / "05_joint_constraints.ipynb").read_text()
    results = _grade(tmp_path, "05_joint_constraints",
                     {"ordinary": solution, "routes": _hostile("05_joint_constraints", JOINT_ROUTE)}, None)
    assert results["ordinary"]["score"] == results["ordinary"]["max_score"], results["ordinary"]
    routes = _by_id(results["routes"])
    for name, function in (("quat_to_axis_angle", "quat_log"), ("swing_angle", "swing_twist"),
                           ("twist_angle", "swing_twist")):
        assert routes[name]["score"] == 0, routes[name]
        assert f"calls artanim_ref.{function}, which is not available while this assignment is graded" in \
            routes[name]["feedback"], routes[name]["feedback"]
