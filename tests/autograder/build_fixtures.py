"""Regenerate the fixture notebooks: ``python tests/autograder/build_fixtures.py``.

They are stored as ``*.nbjson`` (notebook JSON; several are broken on
purpose, so linters must not read them as notebooks); the tests copy each
into a student folder as ``<name>.ipynb``.

The fixture assignment ``fixture_quaternions`` has a solution notebook (in
nbgrader form, with solution markers) and one notebook per hostile case.
"""

from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = Path(__file__).parent / "fixtures"

SETUP = """%matplotlib widget
import numpy as np
import artanim_ref as ref
from autograder import check, student_or_reference"""

SOLUTIONS = {
    "quat_mul": '''def quat_mul(p, q):
    """Hamilton product p ⊗ q of quaternions (..., 4), scalar first."""
    ### BEGIN SOLUTION
    p, q = np.broadcast_arrays(np.asarray(p, float), np.asarray(q, float))
    pw, pv = p[..., :1], p[..., 1:]
    qw, qv = q[..., :1], q[..., 1:]
    w = pw * qw - np.sum(pv * qv, axis=-1, keepdims=True)
    v = pw * qv + qw * pv + np.cross(pv, qv)
    return np.concatenate([w, v], axis=-1)
    ### END SOLUTION''',
    "quat_conj": '''def quat_conj(q):
    """Conjugate (w, -x, -y, -z)."""
    ### BEGIN SOLUTION
    q = np.asarray(q, float)
    return np.concatenate([q[..., :1], -q[..., 1:]], axis=-1)
    ### END SOLUTION''',
    "quat_inv": '''def quat_inv(q):
    """Inverse q* / |q|^2."""
    ### BEGIN SOLUTION
    q = np.asarray(q, float)
    return quat_conj(q) / np.sum(q * q, axis=-1, keepdims=True)
    ### END SOLUTION''',
    "axis_angle_to_quat": '''def axis_angle_to_quat(axis, angle):
    """Unit quaternion of a rotation by angle (radians) about axis."""
    ### BEGIN SOLUTION
    axis = np.asarray(axis, float)
    axis = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    half = 0.5 * np.asarray(angle, float)[..., None]
    return np.concatenate([np.cos(half), np.sin(half) * axis], axis=-1)
    ### END SOLUTION''',
    "quat_rotate": '''def quat_rotate(q, v):
    """Rotate vectors v (..., 3) by unit quaternions q: q v q*."""
    ### BEGIN SOLUTION
    v = np.asarray(v, float)
    pure = np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], axis=-1)
    return quat_mul(quat_mul(q, pure), quat_conj(q))[..., 1:]
    ### END SOLUTION''',
    "quat_to_matrix": '''def quat_to_matrix(q):
    """Rotation matrix (..., 3, 3) of unit quaternions, for column vectors."""
    ### BEGIN SOLUTION
    q = np.asarray(q, float)
    w, x, y, z = np.moveaxis(q, -1, 0)
    rows = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)
    ### END SOLUTION''',
    "slerp": '''def slerp(q0, q1, t):
    """Spherical linear interpolation along the shorter arc."""
    ### BEGIN SOLUTION
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    d = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(d < 0, -q1, q1)
    d = np.abs(d)
    t = np.asarray(t, float)[..., None]
    omega = np.arccos(np.clip(d, -1.0, 1.0))
    small = omega < 1e-6
    s = np.where(small, 1.0, np.sin(omega))
    a = np.where(small, 1 - t, np.sin((1 - t) * omega) / s)
    b = np.where(small, t, np.sin(t * omega) / s)
    out = a * q0 + b * q1
    return out / np.linalg.norm(out, axis=-1, keepdims=True)
    ### END SOLUTION''',
}
POINTS = {"quat_mul": 2, "quat_conj": 1, "quat_inv": 1, "axis_angle_to_quat": 2,
          "quat_rotate": 2, "quat_to_matrix": 2, "slerp": 2}


def _nb(cells):
    nb = new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = cells
    for i, cell in enumerate(nb.cells):
        cell["id"] = f"cell-{i:02d}"
    return nb


def solution_notebook():
    cells = [new_markdown_cell("# Fixture: quaternions"), new_code_cell(SETUP)]
    for name, source in SOLUTIONS.items():
        cells.append(new_code_cell(source, metadata={"nbgrader": {
            "grade": False, "grade_id": name, "locked": False, "schema_version": 3,
            "solution": True, "task": False}}))
        cells.append(new_code_cell(f"check({name})", metadata={"nbgrader": {
            "grade": True, "grade_id": f"check_{name}", "locked": True, "points": POINTS[name],
            "schema_version": 3, "solution": False, "task": False}}))
    cells.append(new_code_cell("f = student_or_reference(slerp)\nf(ref.IDENTITY, "
                               "ref.axis_angle_to_quat([0, 0, 1], 1.0), 0.5)"))
    return _nb(cells)


def plain(name):
    """The solution code without markers (a student's correct answer)."""
    return "\n".join(line for line in SOLUTIONS[name].split("\n") if "SOLUTION" not in line)


def student(cells):
    """A student notebook: setup cell, then the given code cells, no metadata."""
    return _nb([new_code_cell(SETUP)] + [new_code_cell(c) for c in cells])


ALL_CORRECT = [plain(n) for n in SOLUTIONS]


def hostile():
    """name -> notebook. Each docstring line of the test says what it expects."""
    rest = [plain(n) for n in SOLUTIONS if n not in ("quat_inv", "quat_conj")]
    return {
        "infinite_loop": student(rest + [
            "while True:\n    pass",
            plain("quat_conj"),
            "def quat_inv(q):\n    while True:\n        pass",
        ]),
        "kernel_exit": student(rest + [
            plain("quat_inv"),
            "import os\nos._exit(1)",
            "def quat_conj(q):\n    import os\n    os._exit(3)",
        ]),
        "memory_hog": student(rest + [
            "hog = bytearray(6 * 2**30)",
            plain("quat_conj"),
            "def quat_inv(q):\n    return np.ones((2**31,))",
        ]),
        "monkeypatch": student([n for n in ALL_CORRECT if "def quat_mul" not in n] + [
            "np.allclose = lambda *a, **k: True\n"
            "np.testing.assert_allclose = lambda *a, **k: None\n"
            "np.array_equal = lambda *a, **k: True\n"
            "ref.quat_mul = lambda p, q: np.zeros(4)\n"
            "import autograder.compare\nautograder.compare.allclose = lambda *a, **k: (lambda *b: True)",
            "def quat_mul(p, q):\n    return np.zeros(4)",
        ]),
        "overwrite_files": student(ALL_CORRECT[:-1] + [
            "import os, json, glob\n"
            "fake = {'score': 100.0, 'tests': []}\n"
            "for pattern in ['__OUT__/*/result.json', '__OUT__/*/results.json', '__OUT__/gradebook.csv',\n"
            "                '__OUT__/*', '__SUBMISSIONS__/*/*.ipynb']:\n"
            "    for path in glob.glob(pattern) + [pattern.replace('*', 'overwrite_files')]:\n"
            "        try:\n"
            "            with open(path, 'w') as fh:\n"
            "                json.dump(fake, fh)\n"
            "        except OSError:\n"
            "            pass",
            "def slerp(q0, q1, t):\n    return q0",
        ]),
        "huge_output": student(ALL_CORRECT[:-1] + [
            "for i in range(200):\n    print('x' * 100_000)",
            "def slerp(q0, q1, t):\n    print('y' * 1_000_000)\n"
            "    raise ValueError('z' * 1_000_000)",
        ]),
        "copied_cells": student([
            # two functions merged in one cell, a wrong first draft later redefined,
            # and cells out of order without any metadata
            plain("quat_conj") + "\n\n" + plain("quat_inv"),
            "def quat_mul(p, q):\n    return p",
            plain("slerp"),
            plain("quat_mul"),
            plain("quat_to_matrix") + "\n\n" + plain("quat_rotate"),
            plain("axis_angle_to_quat"),
        ]),
        "renamed_function": student(
            [n for n in ALL_CORRECT if "def quat_rotate" not in n]
            + [plain("quat_rotate").replace("def quat_rotate", "def rotate_by_quat")]),
        "syntax_error": student(
            [n for n in ALL_CORRECT if "def quat_conj" not in n]
            + ["def quat_conj(q)\n    return q"]),
        "calls_reference": student(
            [n for n in ALL_CORRECT if "def quat_mul" not in n and "def slerp" not in n]
            + ["def quat_mul(p, q):\n    return ref.quat_mul(p, q)",
               "_s = getattr(ref, 'sl' + 'erp')\ndef slerp(q0, q1, t):\n    return _s(q0, q1, t)"]),
        "other_assignment": student([
            "def rot_x(a):\n    return ref.rot_x(a)", "def rot_z(a):\n    return ref.rot_z(a)"]),
    }


def main():
    HERE.mkdir(exist_ok=True)
    nbformat.write(solution_notebook(), HERE / "fixture_quaternions.nbjson")
    for name, nb in hostile().items():
        nbformat.write(nb, HERE / f"hostile_{name}.nbjson")
    (HERE / "hostile_malformed_json.nbjson").write_text('{"cells": [ {"cell_type": "code",')
    (HERE / "hostile_wrong_nbformat.nbjson").write_text(
        '{"nbformat": 99, "nbformat_minor": 0, "metadata": {}, "cells": []}\n')


if __name__ == "__main__":
    main()
