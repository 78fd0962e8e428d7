"""What an exercise is: a named function, its test cases, how answers are compared.

A *suite* module (``autograder/suites/<topic>.py``) declares, for one
assignment (a notebook stem such as ``"03_quaternions"``)::

    ASSIGNMENT = "03_quaternions"
    EXERCISES = [Exercise(...), ...]

This is the grader's side of an exercise: the oracle and the wrong
variants are code, run only in the grader's process. What a student's
kernel needs of it (the cases of the public seed with their expected and
wrong answers, the comparator's spec, the hints) is stored as data by
:mod:`autograder.store` and read by :mod:`autograder.student.stored`, so
``check(fn)`` never runs a suite.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from autograder.student.case import PUBLIC_SEED, Case, Comparison
from autograder.student.compare import Comparator, normalise_choice, prediction_answer

__all__ = ["KINDS", "PUBLIC_SEED", "Case", "CaseRandom", "Comparator", "Comparison", "Exercise", "Misconception",
           "case_random", "prediction"]

KINDS = ("function", "prediction")
"""What an exercise asks for: an implementation, or a committed answer."""

@dataclass(frozen=True)
class Misconception:
    """A known wrong variant of the exercise, used to name a student's mistake.

    Parameters
    ----------
    name : str
        Label used in flags and tests, e.g. ``"reversed product order"``.
    hint : str
        One sentence shown to the student when the answer matches this variant.
    wrong : callable
        Takes the same arguments as the exercise and returns the wrong answer.
    """

    name: str
    hint: str
    wrong: Callable[..., Any]


@dataclass(frozen=True)
class Exercise:
    """One graded function.

    Parameters
    ----------
    name : str
        The function's name; also the name of its oracle in ``artanim_ref``
        and the exercise id in results.
    points : float
        Weight of the exercise in the assignment.
    oracle : callable
        The reference implementation (normally ``getattr(artanim_ref, name)``).
    cases : callable
        ``cases(rng) -> iterable of Case``. Named edge cases first, then random
        cases drawn from ``rng`` (a ``numpy.random.Generator``), so the same
        seed gives the same cases.
    compare : Comparator
        How an answer is judged; see :mod:`autograder.student.compare`.
    misconceptions : list of Misconception
        Known wrong variants, tried in order when a case fails.
    timeout : float
        Seconds allowed for one call of the student's function.
    hint : str
        Markdown the student opens on purpose with ``hint(fn)`` (the formula,
        or the idea that unlocks it); ``check(fn)`` mentions it after a failure.
    kind : str
        ``"function"`` (an implementation, judged against ``oracle``) or
        ``"prediction"`` (a zero-argument function returning the student's
        answer to a question; see :func:`prediction`).
    allowed_reference : tuple of str
        ``artanim_ref`` functions the notebook text lets the student call in
        this exercise (e.g. ``("slerp",)`` for "You may use ``ref.slerp``").
        They stay usable while the assignment is graded; every other exercise
        function of the assignment is sealed (see :mod:`autograder.seal`).
    visibility : str
        Gradescope visibility of this exercise's test: ``"visible"``,
        ``"hidden"``, ``"after_due_date"`` or ``"after_published"``.
    """

    name: str
    points: float
    oracle: Callable[..., Any]
    cases: Callable[[np.random.Generator], Iterable[Case]]
    compare: Comparator
    misconceptions: tuple[Misconception, ...] = ()
    timeout: float = 5.0
    allowed_reference: tuple[str, ...] = ()
    visibility: str = "visible"
    hint: str = ""
    kind: str = "function"

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"exercise {self.name!r}: kind must be one of {KINDS}, not {self.kind!r}")

    def make_cases(self, seed: int) -> list[Case]:
        """The exercise's cases for ``seed``, as a list (drawn from :func:`case_random` of ``seed``)."""
        return list(self.cases(case_random(seed)))


class CaseRandom(np.random.Generator):
    """The generator a suite's ``cases(rng)`` draws from: numpy's default one, plus ``public``.

    ``public`` is true for :data:`PUBLIC_SEED`, the cases every student sees in
    ``check()``: there the named edge cases keep their teaching inputs (i ⊗ j,
    90° about z), and for any other seed each is varied (a random rotation of
    the same pose, a random axis for the same angle), so that no input of a
    graded case is known beforehand (see :mod:`autograder.suites._vary`).
    """

    public: bool = False


def case_random(seed: int) -> CaseRandom:
    """``numpy.random.default_rng(seed)``'s stream, with ``public`` set for the public seed.

    Examples
    --------
    >>> case_random(PUBLIC_SEED).public, case_random(7).public
    (True, False)
    >>> float(case_random(7).normal()) == float(np.random.default_rng(7).normal())
    True
    """
    rng = CaseRandom(np.random.PCG64(seed))
    rng.public = int(seed) == PUBLIC_SEED
    return rng


def prediction(name: str, answer, *, points: float = 1.0, choices=None, tolerance: float = 0.0,
               wrong: dict | None = None, hint: str = "") -> Exercise:
    """A graded prediction: the student commits to an answer before a cell shows the truth.

    In the notebook the student completes a zero-argument function that
    returns the answer::

        def predict_lost_axis():
            ### BEGIN SOLUTION
            return "z"
            ### END SOLUTION

    and the check cell ``check(predict_lost_axis)`` grades it with the same
    engine as every other exercise ("not answered yet" before the student
    writes anything; the right answer is never printed by the check).

    Parameters
    ----------
    name : str
        The function's name, by convention ``predict_<topic>``.
    answer : str or float
        The right answer: one of ``choices`` (compared case-insensitively,
        surrounding blanks and quotes ignored), or a number.
    points : float
        Weight of the prediction.
    choices : sequence of str, optional
        The allowed answers of a multiple choice; any other answer is
        reported as "not one of the choices".
    tolerance : float
        For a numeric answer: the largest accepted ``|received - answer|``.
    wrong : dict, optional
        ``{wrong answer: hint}``: what to tell a student who chose it.
    hint : str
        Markdown opened with ``hint(fn)``.

    Returns
    -------
    Exercise
        With ``kind="prediction"`` and a single case.

    Examples
    --------
    >>> ex = prediction("predict_lost_axis", "z", choices=["x", "y", "z"])
    >>> ex.compare(ex.oracle(), " Z ", ex.make_cases(0)[0]).ok
    True
    >>> ex.compare(ex.oracle(), "w", ex.make_cases(0)[0]).detail
    "'w' is not one of the choices: x, y, z"
    """
    numeric = choices is None and isinstance(answer, (int, float)) and not isinstance(answer, bool)
    if choices is not None and normalise_choice(answer) not in (normalise_choice(c) for c in choices):
        raise ValueError(f"prediction {name!r}: the answer {answer!r} is not one of its choices {tuple(choices)}")

    def oracle():
        return answer

    oracle.__name__ = oracle.__qualname__ = name
    compare = prediction_answer(choices=choices, tolerance=tolerance, numeric=numeric)
    mistakes = tuple(
        Misconception(f"predicted {key!r}", text, (lambda key=key: key)) for key, text in (wrong or {}).items())
    return Exercise(name=name, points=points, oracle=oracle, cases=lambda rng: [Case("your prediction")],
                    compare=compare, misconceptions=mistakes, timeout=1.0, hint=hint, kind="prediction")
