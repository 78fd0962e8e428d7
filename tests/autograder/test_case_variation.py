"""Graded cases cannot be looked up beforehand: the named edge cases vary with the seed too.

With the public seed (the cases ``check()`` shows) every named case keeps its teaching input; with any
other seed it is the same case (a gimbal lock, a half turn, keys 150° apart) with another input
(autograder/suites/_vary.py), so a table of the answers of one seed's cases, or of the public ones,
answers none of another seed's.
"""

import json

import numpy as np
import pytest

from autograder.exercise import PUBLIC_SEED, case_random
from autograder.store import course_suites
from autograder.suites import get_suite
from autograder.suites._vary import Vary

SEED_PAIRS = [(PUBLIC_SEED, 977), (977, 978), (31, 4096)]

FEW_INPUTS = {
    ("gimbal_lock_angles", None): "its input is one of the 12 sequences",
    ("count_dofs", "root only, 3 rotations"): "one joint with three axes: a handful of inputs",
    ("count_dofs", "root only, fixed and not translating"): "one fixed joint: a single input",
    ("joint_rotation", "fixed joint: no DOFs"): "no axis and no angle: a single input",
    ("matrix_to_quat", "identity"): "there is one identity matrix, and batches are not asked for",
    ("quat_exp", "zero vector (identity)"): "there is one zero vector, and batches are not asked for",
}
"""Cases whose input cannot vary (their answer is the identity or a count anyone can work out)."""

FUNCTIONS = [(suite.assignment, ex.name) for suite in course_suites() for ex in suite.exercises
             if ex.kind == "function"]


def _rounded(value):
    """``value`` with every number rounded to 6 significant digits (inputs that differ only in rounding count
    as the same)."""
    if isinstance(value, (tuple, list)):
        return [_rounded(v) for v in value]
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in sorted(value.items())}
    if isinstance(value, (bool, str, type(None))):
        return value
    if hasattr(value, "to_dict"):
        return _rounded(value.to_dict())
    array = np.asarray(value)
    if array.dtype.kind in "fc":
        return [array.shape, [float(f"{x:.6g}") + 0.0 for x in array.ravel().real]]
    return [array.shape, array.ravel().tolist()]


def _inputs(exercise, seed) -> dict:
    return {json.dumps(_rounded((tuple(c.args), dict(c.kwargs)))): c.name for c in exercise.make_cases(seed)}


def _allowed(exercise_name, case_name) -> bool:
    return (exercise_name, None) in FEW_INPUTS or (exercise_name, case_name) in FEW_INPUTS


@pytest.mark.parametrize("seeds", SEED_PAIRS, ids=lambda p: f"{p[0]}-{p[1]}")
@pytest.mark.parametrize("assignment, name", FUNCTIONS, ids=[f"{a}-{n}" for a, n in FUNCTIONS])
def test_two_seeds_share_no_case_input(assignment, name, seeds):
    exercise = get_suite(assignment).exercise(name)
    first, second = (_inputs(exercise, seed) for seed in seeds)
    shared = [first[key] for key in first if key in second and not _allowed(name, first[key])]
    assert not shared, f"{name}: seeds {seeds} share the inputs of {shared}"


def test_the_allowed_exceptions_are_still_cases_of_their_exercises():
    names = {(ex.name, c.name) for suite in course_suites() for ex in suite.exercises
             for c in ex.make_cases(PUBLIC_SEED)}
    exercises = {ex for ex, _ in names}
    for exercise, case in FEW_INPUTS:
        assert exercise in exercises and (case is None or (exercise, case) in names), (exercise, case)


@pytest.mark.parametrize("assignment, name", FUNCTIONS, ids=[f"{a}-{n}" for a, n in FUNCTIONS])
def test_case_names_are_unique_for_every_seed(assignment, name):
    exercise = get_suite(assignment).exercise(name)
    for seed in (PUBLIC_SEED, 977, 978):
        names = [c.name for c in exercise.make_cases(seed)]
        assert len(names) == len(set(names)), f"{name}, seed {seed}: {sorted(n for n in names if names.count(n) > 1)}"


def test_the_public_seed_keeps_the_teaching_inputs():
    suite = get_suite("03_quaternions")
    quat_mul = {c.name: c for c in suite.exercise("quat_mul").make_cases(PUBLIC_SEED)}
    assert np.array_equal(quat_mul["i ⊗ j = k"].args[0], [0, 1, 0, 0])
    assert np.array_equal(quat_mul["i ⊗ j = k"].args[1], [0, 0, 1, 0])
    graded = [c.name for c in suite.exercise("quat_mul").make_cases(977)]
    assert "i ⊗ j = k" not in graded and "u ⊗ v = u × v (perpendicular pure unit quaternions)" in graded
    matrices = {c.name for c in suite.exercise("quat_to_matrix").make_cases(PUBLIC_SEED)}
    assert {"identity", "90° about z", "180° about x (w = 0)"} <= matrices


def test_varying_with_the_public_seed_draws_nothing():
    public, plain = case_random(PUBLIC_SEED), np.random.default_rng(PUBLIC_SEED)
    v = Vary(public)
    assert v.public and v.quaternion().tolist() == [1.0, 0.0, 0.0, 0.0] and v.angle(0.3) == 0.3
    assert v.direction([0.0, 0.0, 2.0]).tolist() == [0.0, 0.0, 2.0] and v.scale() == 1.0
    assert public.normal() == plain.normal()      # the seeded random cases after the named ones stay put
    graded = Vary(case_random(977))
    assert not graded.public and abs(np.linalg.norm(graded.direction([0.0, 0.0, 2.0])) - 2.0) < 1e-12
