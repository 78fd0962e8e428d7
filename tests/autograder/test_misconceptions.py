"""Every misconception of every registered suite is caught and named.

Each wrong variant plays the student: on at least one case its answer must
fail and be diagnosed as exactly that misconception, with its hint. Suites
added later are covered automatically.
"""

import pytest

from autograder.exercise import PUBLIC_SEED
from autograder.store import judge_one
from autograder.student.judge import call_with
from autograder.suites import all_suites, load_errors

SUITES = all_suites()
CASES = [(suite.assignment, ex, m) for suite in SUITES.values()
         for ex in suite.exercises for m in ex.misconceptions]


def test_every_suite_loads():
    assert load_errors() == {}


def test_fixture_suite_is_registered():
    assert "fixture_quaternions" in SUITES


@pytest.mark.parametrize("assignment, exercise, mistake", CASES,
                         ids=[f"{a}-{e.name}-{m.name}" for a, e, m in CASES])
def test_misconception_is_caught_and_named(assignment, exercise, mistake):
    diagnosed = []
    for case in exercise.make_cases(PUBLIC_SEED):
        try:
            received = call_with(mistake.wrong, case)
        except Exception:
            continue
        result = judge_one(exercise, case, received)
        if not result.passed and result.misconception is not None:
            diagnosed.append(result.misconception.name)
            if result.misconception.name == mistake.name:
                assert mistake.hint
                return
    pytest.fail(f"{assignment}.{exercise.name}: the wrong variant {mistake.name!r} was never "
                f"diagnosed as itself (diagnoses seen: {sorted(set(diagnosed)) or 'none'})")


def test_solutions_of_real_suites_pass_their_own_oracle():
    for suite in SUITES.values():
        for ex in suite.exercises:
            for case in ex.make_cases(PUBLIC_SEED):
                assert judge_one(ex, case, call_with(ex.oracle, case)).passed, (suite.assignment, ex.name, case.name)
