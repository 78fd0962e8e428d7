"""A second fixture assignment, to test "notebook from another assignment"."""

import numpy as np

import artanim_ref as ref
from autograder.exercise import Case, Exercise, Misconception
from autograder.student.compare import allclose

ASSIGNMENT = "fixture_rotations"


def _angles(rng):
    yield Case("zero", (0.0,))
    yield Case("90°", (np.pi / 2,))
    yield Case("batch", (rng.uniform(-np.pi, np.pi, size=3),))


EXERCISES = [
    Exercise("rot_x", 1, ref.rot_x, _angles, allclose(1e-12),
             (Misconception("transposed matrix", "Your matrix turns the other way: it is the transpose.",
                            lambda a: np.swapaxes(ref.rot_x(a), -1, -2)),),
             timeout=2.0),
    Exercise("rot_z", 1, ref.rot_z, _angles, allclose(1e-12), (), timeout=2.0),
]
