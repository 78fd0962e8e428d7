"""What an exercise is: a named function, its test cases, how answers are compared.

A *suite* module (``autograder/suites/<topic>.py``) declares, for one
assignment (a notebook stem such as ``"03_quaternions"``)::

    ASSIGNMENT = "03_quaternions"
    EXERCISES = [Exercise(...), ...]

Everything here is plain data and pure functions, so the same suite runs in
the grader's process (seeded, authoritative) and in the student's kernel
(``check(fn)``, public seed, for feedback only).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

PUBLIC_SEED = 20260101
"""Seed of the random cases that ``check(fn)`` runs in the student's notebook."""


@dataclass(frozen=True)
class Case:
    """One call of the student's function.

    Parameters
    ----------
    name : str
        Short, human-readable label shown in feedback, e.g. ``"gimbal lock +90°"``.
    args : tuple
        Positional arguments: numpy arrays, numbers, strings, bools, ``None``,
        lists/tuples/dicts of those, or objects with a ``to_dict``/``from_dict``
        pair registered with the codec (e.g. ``artanim_ref.Skeleton``).
    kwargs : dict
        Keyword arguments, same types as ``args``.
    """

    name: str
    args: tuple = ()
    kwargs: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Comparison:
    """Outcome of comparing a received answer with the expected one."""

    ok: bool
    detail: str = ""


Comparator = Callable[[Any, Any, Case], Comparison]
"""``compare(expected, received, case) -> Comparison``; see :mod:`autograder.compare`."""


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
        How an answer is judged; see :mod:`autograder.compare`.
    misconceptions : list of Misconception
        Known wrong variants, tried in order when a case fails.
    timeout : float
        Seconds allowed for one call of the student's function.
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

    def make_cases(self, seed: int) -> list[Case]:
        """The exercise's cases for ``seed``, as a list."""
        return list(self.cases(np.random.default_rng(seed)))
