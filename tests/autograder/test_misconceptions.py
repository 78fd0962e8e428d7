"""A hint names a known mistake exactly when that mistake explains the answers.

The rule (:func:`autograder.student.judge.diagnose`): a misconception is named
only when its wrong variant gives the student's answer on every case that
failed and is right on every case that passed. As properties over every
registered suite (suites added later are covered automatically):

- every misconception's own wrong function, played as the student's, gets
  exactly its own hint, with the public seed (the stored cases ``check()``
  uses) and with a graded seed (the cases the grader draws);
- a random perturbation of the right answers never gets any hint.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import artanim_ref as ref
from autograder.exercise import PUBLIC_SEED
from autograder.store import exercise_data, judge_one
from autograder.student import stored
from autograder.student.judge import CaseResult, call_with, diagnose, judge
from autograder.suites import all_suites, load_errors

GRADED_SEED = 977
"""A seed other than the public one: the named cases are varied there (see autograder/suites/_vary.py)."""

SUITES = all_suites()
MISTAKES = [(suite, ex, index, m) for suite in SUITES.values() for ex in suite.exercises
            for index, m in enumerate(ex.misconceptions)]
FUNCTIONS = [(suite.assignment, ex.name) for suite in SUITES.values() for ex in suite.exercises
             if ex.kind == "function" and ex.misconceptions]
_views = {}


def _view(suite, exercise, seed):
    """The judge's data of ``exercise`` for ``seed``: from the stored cases for the public seed of a course
    suite (what ``check()`` reads), from the suite otherwise (what the grader builds)."""
    key = (suite.assignment, exercise.name, seed)
    if key not in _views:
        view = stored.find(exercise.name, suite.assignment) if seed == PUBLIC_SEED else None
        _views[key] = view if view is not None else exercise_data(exercise, suite, seed)
    return _views[key]


def _played(view, index):
    """The results of judging misconception ``index``'s own answers as if a student had given them."""
    results = []
    for data in view.cases:
        wrong = data.wrong_answer(index)
        if wrong.error is not None:
            results.append(CaseResult(data.case, "error", detail=wrong.error))
        else:
            results.append(judge(view, data, wrong.value))
    return results


def test_every_suite_loads():
    assert load_errors() == {}


def test_fixture_suite_is_registered():
    assert "fixture_quaternions" in SUITES


@pytest.mark.parametrize("seed", [PUBLIC_SEED, GRADED_SEED], ids=["public seed", "graded seed"])
@pytest.mark.parametrize("suite, exercise, index, mistake", MISTAKES,
                         ids=[f"{s.assignment}-{e.name}-{m.name}" for s, e, _, m in MISTAKES])
def test_each_misconception_gets_its_own_hint(suite, exercise, index, mistake, seed):
    view = _view(suite, exercise, seed)
    results = _played(view, index)
    assert any(r.outcome == "failed" for r in results), (
        f"{exercise.name}: the wrong variant {mistake.name!r} fails no case (seed {seed}): "
        "add a case that separates it")
    named = diagnose(view, results)
    assert named is not None and named.name == mistake.name, (
        f"{exercise.name}: the wrong variant {mistake.name!r} is diagnosed as "
        f"{named.name if named else 'nothing'!r} (seed {seed}); its failing cases: "
        f"{[r.case.name for r in results if r.outcome == 'failed'][:6]}")
    assert mistake.hint


def _perturbed(value, rng, scale):
    """``value`` with noise of about ``scale`` (relative) on every number; booleans and integers become floats."""
    if isinstance(value, tuple):
        return tuple(_perturbed(v, rng, scale) for v in value)
    if isinstance(value, (str, type(None))):
        return value
    array = np.asarray(value, dtype=float)
    noise = rng.normal(size=array.shape) * scale * (1.0 + np.abs(array))
    out = array + noise
    return out if isinstance(value, np.ndarray) or out.ndim else float(out)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(which=st.sampled_from(FUNCTIONS), seed=st.integers(0, 2**32 - 1), scale_exponent=st.floats(-7.0, 0.5),
       share=st.floats(0.05, 1.0))
def test_a_random_perturbation_of_the_right_answer_gets_no_hint(which, seed, scale_exponent, share):
    assignment, name = which
    view = _view(SUITES[assignment], SUITES[assignment].exercise(name), PUBLIC_SEED)
    rng = np.random.default_rng(seed)
    results = []
    for data in view.cases:
        answer = data.expected.value
        if rng.uniform() < share:
            answer = _perturbed(answer, rng, 10.0 ** scale_exponent)
        results.append(judge(view, data, answer))
    named = diagnose(view, results)
    assert named is None, f"{name}: a perturbed right answer got the hint of {named.name!r}"


def test_a_mistake_that_matches_one_case_by_coincidence_is_not_named():
    # quat_to_matrix with the signs of one off-diagonal pair exchanged equals the transposed matrix on a turn
    # about z, the case of that one pair, but not on the other turns: the slide's-transpose hint would send the
    # student to break the two pairs that are right
    suite = SUITES["03_quaternions"]
    exercise = suite.exercise("quat_to_matrix")
    view = _view(suite, exercise, PUBLIC_SEED)

    def one_pair_swapped(q):
        R = ref.quat_to_matrix(q)
        R[..., 0, 1], R[..., 1, 0] = R[..., 1, 0].copy(), R[..., 0, 1].copy()
        return R

    results = [judge(view, data, one_pair_swapped(data.case.args[0])) for data in view.cases]
    about_z = next(r for d, r in zip(view.cases, results, strict=True) if d.case.name == "90° about z")
    assert judge_one(exercise, about_z.case, about_z.received).misconception is not None   # alone, it matches
    assert diagnose(view, results) is None


def test_solutions_of_real_suites_pass_their_own_oracle():
    for suite in SUITES.values():
        for ex in suite.exercises:
            for seed in (PUBLIC_SEED, GRADED_SEED):
                for case in ex.make_cases(seed):
                    assert judge_one(ex, case, call_with(ex.oracle, case)).passed, (suite.assignment, ex.name,
                                                                                      case.name)
