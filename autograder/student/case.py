"""What a case is, and what comparing an answer gives: the data ``check()`` and the grader share.

A :class:`Case` is one call of the student's function (its label, positional
and keyword arguments); a :class:`Comparison` is the verdict of a comparator
(:mod:`autograder.student.compare`) on one answer.
"""

from __future__ import annotations

from dataclasses import dataclass, field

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
