"""First steps of an iterative solver, as cases of their own.

A solver that misses its target after 100 iterations may take a wrong step
or stop at the wrong time: the tip alone does not say which. Beside the
first named cases, :func:`with_first_steps` asks for one step from the same
start (``iterations=1, tol=0``); with the answer declared as a step
(``{"kind": "step", "start": 1, "count": "iterations"}``, see
:data:`autograder.student.compare.ANSWER_KINDS`) a wrong one is told as the
step it takes, shown before the misses it causes, and each miss says whether
its first step was already wrong.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from autograder.exercise import Case


def with_first_steps(cases: Iterable[Case], count: int = 3, unit: str = "step",
                     keywords: dict | None = None) -> Iterator[Case]:
    """``cases``, each of the first ``count`` followed by its first step from the same start.

    ``keywords`` (default ``{"iterations": 1, "tol": 0.0}``) turn a case into
    its first step; ``unit`` names a step in the case's name (a CCD sweep).

    Examples
    --------
    >>> [c.name for c in with_first_steps([Case("a", (1,)), Case("b", (2,))], count=1)]
    ['a', 'a: its first step (iterations=1)', 'b']
    """
    keywords = {"iterations": 1, "tol": 0.0} if keywords is None else keywords
    for index, case in enumerate(cases):
        yield case
        if index < count and not case.kwargs:
            yield Case(f"{case.name}: its first {unit} (iterations=1)", case.args, dict(keywords))
