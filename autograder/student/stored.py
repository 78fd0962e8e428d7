"""Stored cases: what ``check(fn)`` knows of an exercise, as data.

For every exercise of an assignment the file ``<assignment>.json`` holds the
cases of the public seed (their arguments, the reference's answer and each
known mistake's answer on them, all through :mod:`autograder.student.codec`),
how answers are compared (a comparator spec, see
:func:`autograder.student.compare.from_spec`), the hints, and the reference
functions the exercise must not use. ``check()`` judges a student's function
against these answers and never runs the reference or a suite; the grader
builds the same :class:`ExerciseData` from the suite for its own seed
(:func:`autograder.store.exercise_data`) and judges with the same code
(:mod:`autograder.student.judge`).

The files are written by ``python -m autograder release`` into
``autograder/student/cases/`` (the full course) and by ``python -m
autograder handout`` into a class handout, where a prediction's stored case
has no answer and no wrong answers: ``check()`` then only records it.
Folders (or files) named in ``ARTANIM_CASES_PATH`` (separated by
``os.pathsep``) are read before the built-in folder, and an assignment found
there replaces the built-in one: for suites that are not part of the course
(an instructor's own, the autograder's tests), or the course's cases drawn
with another seed.

Format (``"format": "artanim-cases/1"``)::

    {"format": ..., "assignment": "03_quaternions", "edition": "course" | "handout",
     "seed": 20260101,
     "exercises": [{"name": "quat_mul", "kind": "function" | "prediction", "points": 2.0,
                    "timeout": 5.0, "hint": "...", "compare": {"name": "allclose", ...},
                    "parameters": ["p", "q"], "forbidden": ["quat_mul", ...],
                    "misconceptions": [{"name": "...", "hint": "..."}],
                    "cases": [{"name": "i ⊗ j = k", "args": <codec>, "kwargs": <codec>,
                               "expected": {"value": <codec>} | {"error": "..."} | null,
                               "wrong": [{"value": <codec>} | {"error": "..."}, ...]}]}]}
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from autograder.student import codec
from autograder.student.case import Case
from autograder.student.compare import Comparator, from_spec

FORMAT = "artanim-cases/1"
CASES_PATH_ENV = "ARTANIM_CASES_PATH"
BUILT_IN = Path(__file__).with_name("cases")
"""The folder of the course's stored cases, one file per assignment."""


@dataclass(frozen=True)
class Answer:
    """What a function returned on one case (``value``), or the error it raised (``error``).

    ``noise`` marks a wrong variant's answer that is float noise: moving the last bit of numpy's transcendental
    functions, which differs between CPUs, moves it beyond the exercise's tolerance (a variant that iterates away
    from the answer amplifies those bits; see :func:`autograder.store.wrong_answer_of`). Its value is not kept:
    no student's answer can be expected to reproduce it, so it neither names nor rules out a mistake.
    """

    value: Any = None
    error: str | None = None
    noise: bool = False

    def to_json(self) -> dict:
        if self.noise:
            return {"noise": True}
        return {"error": self.error} if self.error is not None else {"value": codec.encode(self.value)}

    @staticmethod
    def from_json(data: dict) -> Answer:
        if not isinstance(data, dict) or set(data) not in ({"value"}, {"error"}, {"noise"}):
            raise ValueError(f"malformed stored answer: {str(data)[:80]}")
        if "noise" in data:
            return Answer(noise=True)
        if "error" in data:
            return Answer(error=str(data["error"]))
        return Answer(codec.decode(data["value"]))


class CaseData:
    """One case with what is known of it beforehand.

    Parameters
    ----------
    case : Case
    expected : Answer or None
        The reference's answer; ``None`` when it is not known here (a
        prediction in a class handout).
    wrong : sequence of Answer, a callable returning one, or a sequence of callables
        Each known mistake's answer, in the order of the exercise's
        misconceptions. A callable (of all of them, or one per mistake) is
        called once, when a diagnosis first needs that answer: the grader
        computes the wrong answers only for failing exercises, and only those
        a diagnosis asks for (:func:`autograder.student.judge.diagnose`).
    """

    def __init__(self, case: Case, expected: Answer | None,
                 wrong: Sequence[Answer | Callable[[], Answer]] | Callable[[], Sequence[Answer]]):
        self.case = case
        self.expected = expected
        self._wrong = wrong

    def _resolve_all(self) -> list:
        if callable(self._wrong):
            self._wrong = list(self._wrong())
        elif not isinstance(self._wrong, list):
            self._wrong = list(self._wrong)
        return self._wrong

    def wrong_answer(self, index: int) -> Answer:
        """The answer of the exercise's misconception ``index`` on this case (computed on first use)."""
        answers = self._resolve_all()
        if callable(answers[index]):
            answers[index] = answers[index]()
        return answers[index]

    @property
    def n_wrong(self) -> int:
        """How many misconceptions' answers this case holds."""
        return len(self._resolve_all())

    @property
    def wrong(self) -> tuple[Answer, ...]:
        return tuple(self.wrong_answer(i) for i in range(self.n_wrong))

    def to_json(self) -> dict:
        return {"name": self.case.name, "args": codec.encode(tuple(self.case.args)),
                "kwargs": codec.encode(dict(self.case.kwargs)),
                "expected": None if self.expected is None else self.expected.to_json(),
                "wrong": [answer.to_json() for answer in self.wrong]}

    @staticmethod
    def from_json(data: dict) -> CaseData:
        args, kwargs = codec.decode(data["args"]), codec.decode(data["kwargs"])
        if not isinstance(args, tuple) or not isinstance(kwargs, dict):
            raise ValueError(f"malformed stored case {data.get('name')!r}")
        expected = None if data.get("expected") is None else Answer.from_json(data["expected"])
        return CaseData(Case(str(data["name"]), args, kwargs), expected,
                        tuple(Answer.from_json(w) for w in data.get("wrong", [])))


@dataclass(frozen=True)
class MisconceptionHint:
    """A known mistake as a student's kernel knows it: its name (the flag) and the hint that names it."""

    name: str
    hint: str


@dataclass(frozen=True)
class ExerciseData:
    """Everything ``check()`` and the judge need of one exercise.

    Parameters
    ----------
    name, assignment : str
    kind : str
        ``"function"`` or ``"prediction"``.
    points, timeout : float
        The exercise's weight; the per-call limit in seconds.
    hint : str
        Markdown shown by ``hint(fn)``.
    compare : Comparator
    misconceptions : tuple of MisconceptionHint
        In the order of ``CaseData.wrong``.
    parameters : tuple of str
        The reference's parameter names (they label the entries of a
        difference, e.g. ``[3] (t = 0.5)``).
    forbidden : tuple of str
        ``artanim_ref`` functions whose use scores 0 when graded.
    cases : tuple of CaseData
    """

    name: str
    assignment: str
    kind: str
    points: float
    timeout: float
    hint: str
    compare: Comparator
    misconceptions: tuple[MisconceptionHint, ...] = ()
    parameters: tuple[str, ...] = ()
    forbidden: tuple[str, ...] = ()
    cases: tuple[CaseData, ...] = field(default=(), repr=False)

    @property
    def answers_known(self) -> bool:
        """False for a prediction whose answer this edition does not hold."""
        return all(c.expected is not None for c in self.cases)

    def to_json(self) -> dict:
        if self.compare.spec is None:
            raise ValueError(f"exercise {self.name!r}: its comparator was built from a function and cannot be "
                             "stored; use a comparator of autograder.student.compare with a named converter")
        return {"name": self.name, "kind": self.kind, "points": float(self.points),
                "timeout": float(self.timeout), "hint": self.hint, "compare": self.compare.spec,
                "parameters": list(self.parameters), "forbidden": list(self.forbidden),
                "misconceptions": [{"name": m.name, "hint": m.hint} for m in self.misconceptions],
                "cases": [c.to_json() for c in self.cases]}

    @staticmethod
    def from_json(data: dict, assignment: str) -> ExerciseData:
        return ExerciseData(
            name=str(data["name"]), assignment=assignment, kind=str(data["kind"]), points=float(data["points"]),
            timeout=float(data["timeout"]), hint=str(data.get("hint", "")), compare=from_spec(data["compare"]),
            misconceptions=tuple(MisconceptionHint(str(m["name"]), str(m["hint"]))
                                 for m in data.get("misconceptions", [])),
            parameters=tuple(data.get("parameters", [])), forbidden=tuple(data.get("forbidden", [])),
            cases=tuple(CaseData.from_json(c) for c in data["cases"]))


def assignment_json(assignment: str, exercises: Sequence[ExerciseData], seed: int, edition: str = "course") -> str:
    """The text of one stored-cases file."""
    def compact(value) -> str:
        return json.dumps(value, ensure_ascii=False, separators=(",", ":"))

    head = {"format": FORMAT, "assignment": assignment, "edition": edition, "seed": int(seed)}
    blocks = []
    for ex in exercises:  # one line per exercise's description and per case, so a diff shows what changed
        data = ex.to_json()
        cases = data.pop("cases")
        blocks.append(compact(data)[:-1] + ',"cases":[\n' + ",\n".join(compact(c) for c in cases) + "]}")
    return compact(head)[:-1] + ',"exercises":[\n' + ",\n".join(blocks) + "]}\n"


def read_assignment(path: Path) -> tuple[str, list[ExerciseData]]:
    """``(assignment, exercises)`` of one stored-cases file; ``ValueError`` when it is not one."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ValueError(f"{path}: not a stored-cases file ({exc})") from exc
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ValueError(f"{path}: not a stored-cases file of format {FORMAT}")
    assignment = str(data["assignment"])
    return assignment, [ExerciseData.from_json(ex, assignment) for ex in data["exercises"]]


def _folders() -> list[Path]:
    extra = [Path(p) for p in os.environ.get(CASES_PATH_ENV, "").split(os.pathsep) if p]
    return [*extra, BUILT_IN]


_cache: dict[tuple, tuple[dict[str, list[ExerciseData]], dict[str, str]]] = {}


def _files() -> list[Path]:
    files = []
    for folder in _folders():
        if folder.is_file():
            files.append(folder)
        elif folder.is_dir():
            files += sorted(folder.glob("*.json"))
    return files


def _load() -> tuple[dict[str, list[ExerciseData]], dict[str, str]]:
    files = _files()
    key = tuple((str(f), f.stat().st_mtime_ns) for f in files)
    if key not in _cache:
        found: dict[str, list[ExerciseData]] = {}
        errors: dict[str, str] = {}
        for file in files:
            try:
                assignment, exercises = read_assignment(file)
            except (ValueError, KeyError, TypeError, codec.CodecError) as exc:
                errors[str(file)] = str(exc)
                continue
            found.setdefault(assignment, exercises)
        _cache.clear()
        _cache[key] = (found, errors)
    return _cache[key]


def assignments() -> list[str]:
    """The assignments with stored cases, in order."""
    return sorted(_load()[0])


def load_errors() -> dict[str, str]:
    """Stored-cases files that could not be read, with the reason."""
    return dict(_load()[1])


def exercises_of(assignment: str) -> list[ExerciseData]:
    """The stored exercises of ``assignment`` (empty when there are none)."""
    return list(_load()[0].get(assignment, []))


def find(name: str, assignment: str | None = None) -> ExerciseData | None:
    """The stored exercise called ``name``, in ``assignment`` or in the first assignment that has it."""
    found = _load()[0]
    for stem in ([assignment] if assignment is not None else sorted(found)):
        for exercise in found.get(stem, []):
            if exercise.name == name:
                return exercise
    return None


def exercise_names() -> set[str]:
    """The names of every stored exercise."""
    return {ex.name for exercises in _load()[0].values() for ex in exercises}
