"""No double loss (issue 23, item 2), over every suite: an exercise written on top of the student's own
function of another exercise never loses points, nor gets a misconception named, for that one's bug.

For every course notebook, the pairs (B uses A) are those of the solutions (B's solution calls
``ref.A``, which the notebook allows: rewired here to the student's own ``A``) and, where a solution
builds on nothing, the natural ones a student writes (``quat_rotate`` on ``quat_mul`` and
``quat_conj``, the issue's case). In one notebook per assignment every such A is made wrong (its
solution's answer shifted) and every B rewired; then:

- where ``ref.A`` is not sealed in the kernel that grades B, B scores full marks, graded with the
  reference's A in place of the student's, and says so;
- where it is sealed, B is graded on the student's A: it names no known mistake (no flag, no hint)
  and says to fix A first.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import nbformat
import pytest

from autograder.grade import KEPT_FLAGS
from autograder.seal import allowed_exercises, sealed_names
from autograder.store import course_suites

pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[2]
SUITES = {s.assignment: s for s in course_suites()}

PERTURB = '''def _artanim_wrong(value):
    """The answer shifted: wrong for every case that has a float in it."""
    if isinstance(value, tuple):
        return tuple(_artanim_wrong(v) for v in value)
    array = np.asarray(value)
    return array + 0.25 if array.dtype.kind == "f" else value'''

ON_TOP = {
    "01_hierarchies": {"leg_sensor_position": ("joint_rotation", '''\
def leg_sensor_position(hip_position, angles, offsets, sensor):
    a = np.asarray(angles, dtype=float)
    o = np.asarray(offsets, dtype=float)
    T, R = ref.translation, ref.make_transform
    M = (T(hip_position) @ R(joint_rotation("xyz", a[..., 0:3])) @ T(o[0]) @ R(joint_rotation("xyz", a[..., 3:6]))
         @ T(o[1]) @ R(joint_rotation("x", a[..., 6:7])) @ T(o[2]) @ R(joint_rotation("xz", a[..., 7:9])))
    return ref.transform_points(M, sensor)''')},
    "02_euler_angles": {"is_gimbal_locked": ("gimbal_lock_angles", '''def is_gimbal_locked(angles, seq, tol=1e-6):
    middle = np.asarray(angles, dtype=float)[..., 1]
    locks = np.asarray(gimbal_lock_angles(seq), dtype=float)
    gap = np.abs(np.angle(np.exp(1j * (middle[..., None] - locks))))
    return np.asarray(np.min(gap, axis=-1) <= tol)''')},
    "03_quaternions": {"quat_rotate": (("quat_mul", "quat_conj"), '''def quat_rotate(q, v):
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    v = np.asarray(v, dtype=float)
    p = np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], axis=-1)
    return quat_mul(quat_mul(q, p), quat_conj(q))[..., 1:]'''),
                       "quat_inv": ("quat_conj", '''def quat_inv(q):
    q = np.asarray(q, dtype=float)
    return quat_conj(q) / np.sum(q * q, axis=-1, keepdims=True)''')},
    "08_motion_capture_ik": {"dls_step": ("positional_jacobian", None)},
}
"""B -> (the A it is written on, B's code): the natural pairs where no solution builds on another exercise;
``None``: B's solution with its ``ref.ball_chain_jacobian`` built from the student's positional_jacobian."""


def _solutions(assignment: str) -> dict[str, tuple[int, str]]:
    nb = nbformat.read(REPO / "solutions" / f"{assignment}.ipynb", as_version=4)
    found = {}
    for index, cell in enumerate(nb.cells):
        match = re.match(r"def (\w+)\(", cell.source)
        if cell.cell_type == "code" and match and "### BEGIN SOLUTION" in cell.source:
            found[match.group(1)] = (index, cell.source)
    return found


def _plain(source: str) -> str:
    return "\n".join(line for line in source.splitlines() if "SOLUTION" not in line)


def pairs(assignment: str) -> dict[str, tuple[tuple[str, ...], str]]:
    """B -> (the As it is written on, B's code on top of the student's As)."""
    suite = SUITES[assignment]
    functions = [e.name for e in suite.exercises if e.kind == "function"]
    solutions = _solutions(assignment)
    found = {}
    for b in functions:
        code = _plain(solutions[b][1])
        used = tuple(a for a in functions if a != b and re.search(rf"\bref\.{a}\(", code))
        if used:
            for a in used:
                code = re.sub(rf"\bref\.{a}\(", f"{a}(", code)
            found[b] = (used, code)
    for b, (on, code) in ON_TOP.get(assignment, {}).items():
        on = (on,) if isinstance(on, str) else on
        if code is None:  # dls_step
            code = _plain(solutions[b][1]).replace(
                "ref.ball_chain_jacobian(quats, bones)",
                "positional_jacobian(np.tile(np.eye(3), (len(bones), 1)), np.repeat(P[:-1], 3, axis=0), P[-1])")
        found[b] = (on, code)
    return found


def hostile_notebook(assignment: str) -> nbformat.NotebookNode:
    """The solution, then every A made wrong and every B rewired onto the student's A."""
    nb = nbformat.read(REPO / "solutions" / f"{assignment}.ipynb", as_version=4)
    solutions = _solutions(assignment)
    found = pairs(assignment)
    wrong = sorted({a for on, _ in found.values() for a in on})
    cells = [PERTURB]
    for a in wrong:
        original = _plain(solutions[a][1]).replace(f"def {a}(", f"def _artanim_right_{a}(", 1)
        cells.append(f"{original}\n\n\ndef {a}(*args, **kwargs):\n"
                     f"    return _artanim_wrong(_artanim_right_{a}(*args, **kwargs))")
    cells += [code for _, code in found.values()]
    nb.cells += [nbformat.v4.new_code_cell(c) for c in cells]
    return nb


def _grade(assignment: str, root: Path) -> dict:
    subs, out = root / assignment / "subs", root / assignment / "out"
    (subs / "ann").mkdir(parents=True)
    nbformat.write(hostile_notebook(assignment), subs / "ann" / f"{assignment}.ipynb")
    run = subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--assignment", assignment,
                          "--out", str(out), "--seed", "11", "--quiet"], capture_output=True, text=True, timeout=1800)
    assert run.returncode == 0, run.stderr
    return json.loads((out / "ann" / "result.json").read_text())


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("double-loss")
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = dict(zip(SUITES, pool.map(lambda a: _grade(a, root), SUITES), strict=True))
    return results


def test_every_suite_has_pairs():
    assert all(pairs(a) for a in SUITES), [a for a in SUITES if not pairs(a)]


@pytest.mark.parametrize("assignment", sorted(SUITES))
def test_no_double_loss(graded, assignment):
    suite = SUITES[assignment]
    result = graded[assignment]
    by_id = {e["id"]: e for e in result["exercises"]}
    unsealed = {e.name for e in suite.exercises} - set(sealed_names(suite))
    strict = set(allowed_exercises(suite))
    for b, (on, _) in pairs(assignment).items():
        for a in on:
            assert by_id[a]["status"] != "passed", f"{a} was made wrong but passes: the test proves nothing"
        entry = by_id[b]
        if set(on) <= unsealed and b not in strict:
            assert entry["score"] == entry["max_score"], (b, on, entry["feedback"], entry.get("cases"))
            assert entry["feedback"].startswith("graded with artanim_ref's"), entry["feedback"]
        else:
            assert set(entry["flags"]) <= set(KEPT_FLAGS), (b, entry["flags"])
            assert all("hint" not in case for case in entry["cases"]), (b, entry["cases"])
            assert set(on) <= set(entry.get("follow_on", [])), (b, entry.get("follow_on"), entry["feedback"])
            assert "fix" in entry["feedback"], entry["feedback"]
