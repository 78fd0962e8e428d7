"""The sealed reference: which ``artanim_ref`` functions a graded kernel must not reach.

While assignment X is graded, the student's kernel sees a copy of
``artanim_ref`` in which X's exercise functions are stubs that raise
:class:`SealedReferenceError`. A function the notebook text allows (declared
per exercise as ``Exercise.allowed_reference``) keeps working, and so does
every reference function that uses a sealed one internally: the sealed
copy keeps the implementations under names only the package itself uses.
"""

from __future__ import annotations

from autograder.exercise import Exercise


class SealedReferenceError(RuntimeError):
    """Raised by a sealed reference function while its assignment is graded."""


def sealed_names(suite) -> list[str]:
    """Names sealed while ``suite`` is graded: its exercises, less those any exercise allows.

    A function one exercise allows must work in the whole kernel, so it is not
    sealed; calling it from its own exercise is still caught (the grader's
    profiler and the static reading of the code).

    Examples
    --------
    >>> from autograder.suites import get_suite
    >>> "quat_mul" in sealed_names(get_suite("03_quaternions"))
    True
    """
    allowed = {name for ex in suite.exercises for name in ex.allowed_reference}
    return [ex.name for ex in suite.exercises if ex.name not in allowed]


def forbidden_names(exercise: Exercise, suite) -> list[str]:
    """Reference functions ``exercise`` must not use: its own and the sealed ones, less what it allows.

    Examples
    --------
    >>> from autograder.suites import get_suite
    >>> suite = get_suite("03_quaternions")
    >>> sorted(forbidden_names(suite.exercise("quat_conj"), suite))[:2]
    ['axis_angle_to_quat', 'matrix_to_quat']
    """
    names = dict.fromkeys([exercise.name, *sealed_names(suite)])
    return [n for n in names if n == exercise.name or n not in exercise.allowed_reference]
