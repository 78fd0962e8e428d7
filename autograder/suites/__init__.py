"""Registry of assignment suites.

A suite is a module with ``ASSIGNMENT`` (the notebook stem, e.g.
``"03_quaternions"``), ``EXERCISES`` (a list of
:class:`autograder.exercise.Exercise`) and, optionally, ``DEMO_REFERENCE``
(the ``artanim_ref`` functions its notebook's demos use, the only ones a
grading kernel keeps; the course's own are declared in
:mod:`autograder.kernel_reference`). Every module in this package is one;
extra suite files or folders (used by the autograder's own tests) can be
added with the ``ARTANIM_SUITE_PATH`` environment variable, a list of paths
separated by ``os.pathsep``, or with :func:`add_suite_path`.

A suite that fails to import is skipped and its error kept in
:func:`load_errors`, so one broken suite never hides the others.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import pkgutil
from dataclasses import dataclass
from pathlib import Path

from autograder.exercise import Exercise

SUITE_PATH_ENV = "ARTANIM_SUITE_PATH"


@dataclass(frozen=True)
class Suite:
    """One assignment's exercises."""

    assignment: str
    exercises: tuple[Exercise, ...]
    source: str
    demo_reference: tuple[str, ...] | None = None
    """The ``artanim_ref`` functions the assignment's notebook uses in its demos (the module's
    ``DEMO_REFERENCE``); a grading kernel keeps only those (see :mod:`autograder.kernel_reference`).
    ``None``: not declared, and every function that is no exercise of this or a later assignment stays."""

    @property
    def max_score(self) -> float:
        return float(sum(ex.points for ex in self.exercises))

    def exercise(self, name: str) -> Exercise:
        for ex in self.exercises:
            if ex.name == name:
                return ex
        raise KeyError(f"assignment {self.assignment} has no exercise {name!r}")


_extra_paths: list[Path] = []
_cache: dict[tuple, tuple[dict[str, Suite], dict[str, str]]] = {}


def add_suite_path(path: str | os.PathLike) -> None:
    """Register a suite file, or a folder of suite files, for this process."""
    _extra_paths.append(Path(path))


def _paths() -> list[Path]:
    env = [Path(p) for p in os.environ.get(SUITE_PATH_ENV, "").split(os.pathsep) if p]
    return env + list(_extra_paths)


def _files(path: Path) -> list[Path]:
    if path.is_dir():
        return sorted(p for p in path.glob("*.py") if not p.name.startswith("_"))
    return [path]


def _from_module(module, source: str) -> Suite:
    assignment = getattr(module, "ASSIGNMENT", None)
    exercises = getattr(module, "EXERCISES", None)
    if not isinstance(assignment, str) or exercises is None:
        raise ValueError(f"{source} does not define ASSIGNMENT and EXERCISES")
    demo = getattr(module, "DEMO_REFERENCE", None)
    return Suite(assignment, tuple(exercises), source, None if demo is None else tuple(demo))


def _load() -> tuple[dict[str, Suite], dict[str, str]]:
    key = tuple(str(p) for p in _paths())
    if key in _cache:
        return _cache[key]
    suites: dict[str, Suite] = {}
    errors: dict[str, str] = {}
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        source = f"{__name__}.{info.name}"
        try:
            suite = _from_module(importlib.import_module(source), source)
        except Exception as exc:  # a broken suite must not hide the others
            errors[source] = f"{type(exc).__name__}: {exc}"
            continue
        suites.setdefault(suite.assignment, suite)
    for path in _paths():
        for file in _files(path):
            source = str(file)
            try:
                spec = importlib.util.spec_from_file_location(f"_artanim_suite_{file.stem}", file)
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
                suite = _from_module(module, source)
            except Exception as exc:
                errors[source] = f"{type(exc).__name__}: {exc}"
                continue
            suites.setdefault(suite.assignment, suite)
    _cache[key] = (suites, errors)
    return suites, errors


def all_suites() -> dict[str, Suite]:
    """Every registered suite, by assignment name."""
    return dict(_load()[0])


def load_errors() -> dict[str, str]:
    """Suites that failed to import, with their error."""
    return dict(_load()[1])


def get_suite(assignment: str) -> Suite:
    """The suite of ``assignment``; raises ``KeyError`` naming the known ones."""
    suites, errors = _load()
    if assignment in suites:
        return suites[assignment]
    known = ", ".join(sorted(suites)) or "none"
    broken = "".join(f"\n  {src}: {err}" for src, err in errors.items())
    raise KeyError(f"no suite for assignment {assignment!r} (known: {known})"
                   + (f"; suites that failed to load:{broken}" if broken else ""))


def find_exercise(name: str, assignment: str | None = None) -> Exercise:
    """The exercise called ``name``, in ``assignment`` or in the first suite that has it."""
    if assignment is not None:
        return get_suite(assignment).exercise(name)
    for suite in _load()[0].values():
        for ex in suite.exercises:
            if ex.name == name:
                return ex
    raise KeyError(f"no exercise named {name!r} in any assignment")


def assignment_of(name: str) -> list[str]:
    """Assignments that have an exercise called ``name``."""
    return [s.assignment for s in _load()[0].values() if any(e.name == name for e in s.exercises)]
