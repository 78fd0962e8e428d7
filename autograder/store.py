"""Stored cases from the suites: the grader's side of :mod:`autograder.student.stored`.

:func:`exercise_data` turns one suite exercise and a seed into the
:class:`~autograder.student.stored.ExerciseData` the judge works on: the
cases, the reference's answer on each, and each misconception's answer
(computed only when a diagnosis asks for them). The grader uses it with the
grading seed; :func:`write_cases` stores it for the public seed, so that
``check(fn)`` in a student's kernel has the same data without the suite.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from autograder.exercise import Exercise
from autograder.files import write_atomic
from autograder.student.case import PUBLIC_SEED, Case
from autograder.student.judge import _same_breakdown, call_with, parameter_names
from autograder.student.stored import (
    BUILT_IN,
    Answer,
    CaseData,
    ExerciseData,
    MisconceptionHint,
    assignment_json,
    read_assignment,
)
from autograder.suites import Suite, all_suites

EDITIONS = ("course", "handout")


def answer_of(fn, case: Case) -> Answer:
    """What ``fn`` returns on ``case``, or the error it raises."""
    try:
        return Answer(call_with(fn, case))
    except Exception as exc:
        return Answer(error=f"{type(exc).__name__}: {exc}"[:300])


def _forbidden(exercise: Exercise, suite: Suite) -> tuple[str, ...]:
    """The reference functions ``exercise`` scores 0 with: the sealed ones (and those that use one), and those its
    grading kernel does not have at all (:func:`autograder.kernel_reference.plan`)."""
    from autograder.kernel_reference import plan
    from autograder.seal import forbidden_names

    if exercise.kind == "prediction":
        return ()
    withheld = plan(suite.assignment, allowing=bool(exercise.allowed_reference))
    absent = [n for n in [*withheld["sealed"], *withheld["unavailable"]] if n not in exercise.allowed_reference]
    return tuple(dict.fromkeys([*forbidden_names(exercise, suite), *absent]))


def _wrong_answers(exercise: Exercise, mistakes, case: Case) -> list:
    """Each mistake's answer on ``case``, computed when a diagnosis first asks for it."""
    return [(lambda m=m: wrong_answer_of(m.wrong, case, exercise.compare)) for m in mistakes]


def exercise_data(exercise: Exercise, suite: Suite, seed: int, *, edition: str = "course") -> ExerciseData:
    """The judge's view of ``exercise`` with the cases of ``seed``.

    In the ``"handout"`` edition a prediction keeps its cases but not its
    answer nor its wrong answers and their hints (the hints of the wrong
    choices would tell the right one).

    Examples
    --------
    >>> from autograder.suites import get_suite
    >>> suite = get_suite("03_quaternions")
    >>> data = exercise_data(suite.exercise("quat_conj"), suite, PUBLIC_SEED)
    >>> data.cases[0].case.name, data.cases[0].expected.value.tolist()
    ('identity', [1.0, -0.0, -0.0, -0.0])
    >>> exercise_data(suite.exercise("predict_slide_matrix"), suite, 1, edition="handout").answers_known
    False
    """
    if edition not in EDITIONS:
        raise ValueError(f"edition must be one of {EDITIONS}, not {edition!r}")
    withhold = edition == "handout" and exercise.kind == "prediction"
    mistakes = () if withhold else exercise.misconceptions
    cases = []
    for case in exercise.make_cases(seed):
        expected = None if withhold else answer_of(exercise.oracle, case)
        cases.append(CaseData(case, expected, _wrong_answers(exercise, mistakes, case)))
    return ExerciseData(
        name=exercise.name, assignment=suite.assignment, kind=exercise.kind, points=float(exercise.points),
        timeout=float(exercise.timeout), hint=exercise.hint, compare=exercise.compare,
        misconceptions=tuple(MisconceptionHint(m.name, m.hint) for m in mistakes),
        parameters=() if exercise.kind == "prediction" else parameter_names(exercise.oracle),
        forbidden=_forbidden(exercise, suite), cases=tuple(cases))


def _view(exercise: Exercise, cases: list[Case]) -> ExerciseData:
    mistakes = exercise.misconceptions
    data = tuple(CaseData(case, answer_of(exercise.oracle, case), _wrong_answers(exercise, mistakes, case))
                 for case in cases)
    return ExerciseData(name=exercise.name, assignment="", kind=exercise.kind, points=float(exercise.points),
                        timeout=float(exercise.timeout), hint=exercise.hint, compare=exercise.compare,
                        misconceptions=tuple(MisconceptionHint(m.name, m.hint) for m in mistakes),
                        parameters=() if exercise.kind == "prediction" else parameter_names(exercise.oracle),
                        cases=data)


def judge_one(exercise: Exercise, case: Case, received):
    """Judge one answer to one case of a suite exercise, as the grader does (for tests and suite authors).

    A known mistake is named when it explains this one answer (the grader
    asks that of all the cases at once: :func:`judge_function`).

    Examples
    --------
    >>> from autograder.suites import get_suite
    >>> ex = get_suite("03_quaternions").exercise("quat_conj")
    >>> case = Case("pure", (np.array([0.0, 1.0, 2.0, 3.0]),))
    >>> judge_one(ex, case, np.array([0.0, 1.0, 2.0, 3.0])).outcome
    'failed'
    """
    from autograder.student.judge import judge, with_diagnosis

    view = _view(exercise, [case])
    return with_diagnosis(view, [judge(view, view.cases[0], received)])[0]


def judge_function(exercise: Exercise, fn, seed: int = PUBLIC_SEED):
    """Judge ``fn`` on every case of ``exercise`` for ``seed``, as ``check()`` and the grader do.

    Returns the case results in case order, with the known mistake that
    explains them (if any) on every failed case; a case on which ``fn``
    raises is an ``"error"``. For tests and suite authors.

    Examples
    --------
    >>> from autograder.suites import get_suite
    >>> ex = get_suite("03_quaternions").exercise("quat_conj")
    >>> results = judge_function(ex, lambda q: np.asarray(q) * np.array([-1.0, 1.0, 1.0, 1.0]))
    >>> {r.misconception.name for r in results if not r.passed}
    {'negated scalar part'}
    """
    from autograder.student.judge import CaseResult, call_watching, judge, with_diagnosis

    view = _view(exercise, exercise.make_cases(seed))
    results = []
    for data in view.cases:
        try:
            received, changed = call_watching(fn, data.case, view.parameters)
        except Exception as exc:
            results.append(CaseResult(data.case, "error", detail=f"{type(exc).__name__}: {exc}"))
            continue
        results.append(judge(view, data, received, changed))
    return with_diagnosis(view, results)


def suite_json(suite: Suite, edition: str = "course", seed: int = PUBLIC_SEED) -> str:
    """The stored-cases file of ``suite``."""
    exercises = [exercise_data(ex, suite, seed, edition=edition) for ex in suite.exercises]
    return assignment_json(suite.assignment, exercises, seed, edition)


def write_cases(folder: Path, suites: Iterable[Suite], edition: str = "course",
                seed: int = PUBLIC_SEED) -> list[Path]:
    """Write ``<assignment>.json`` for each suite, with the cases of ``seed``, into ``folder``; returns the files.

    The course ships the public seed's; an instructor's nbgrader run reads
    those of the class seed (``python -m autograder cases``).
    """
    folder = Path(folder)
    written = []
    for suite in suites:
        path = folder / f"{suite.assignment}.json"
        write_atomic(path, suite_json(suite, edition, seed))
        written.append(path)
    return written


def course_suites() -> list[Suite]:
    """The course's own suites (those of ``autograder/suites/``), in assignment order."""
    return [s for _, s in sorted(all_suites().items()) if s.source.startswith("autograder.suites.")]


# -- is a stored file up to date? -------------------------------------------------------------
def _same_value(a, b, where: str) -> list[str]:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.shape != b.shape or a.dtype != b.dtype:
            return [f"{where}: shape/dtype {a.shape} {a.dtype} != {b.shape} {b.dtype}"]
        if a.dtype.kind in "fc":
            ok = np.allclose(a, b, rtol=1e-9, atol=1e-12, equal_nan=True)
        else:
            ok = np.array_equal(a, b)
        return [] if ok else [f"{where}: values differ"]
    if isinstance(a, float) and isinstance(b, float):
        return [] if (math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12) or (a != a and b != b)) else [
            f"{where}: {a!r} != {b!r}"]
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)) and type(a) is type(b):
        if len(a) != len(b):
            return [f"{where}: length {len(a)} != {len(b)}"]
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True)) for d in _same_value(x, y, f"{where}[{i}]")]
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            return [f"{where}: keys {sorted(a)} != {sorted(b)}"]
        return [d for k in a for d in _same_value(a[k], b[k], f"{where}[{k!r}]")]
    if hasattr(a, "to_dict") and hasattr(b, "to_dict"):
        return _same_value(a.to_dict(), b.to_dict(), where)
    return [] if type(a) is type(b) and a == b else [f"{where}: {str(a)[:60]} != {str(b)[:60]}"]


def _same_answer(a: Answer | None, b: Answer | None, where: str) -> list[str]:
    if a is None or b is None:
        return [] if a is b else [f"{where}: known in one file only"]
    if (a.error is None) != (b.error is None):
        return [f"{where}: raised in one file only ({a.error or b.error})"]
    if a.error is not None:
        return [] if a.error.split(":")[0] == b.error.split(":")[0] else [f"{where}: {a.error} != {b.error}"]
    return _same_value(a.value, b.value, where)


TRANSCENDENTALS = ("sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "sinh", "cosh", "tanh",
                   "exp", "expm1", "log", "log1p", "log2", "log10", "power")
"""numpy's functions whose last bit may differ between CPUs (SIMD kernels chosen at run time); the basic
arithmetic and ``sqrt`` are correctly rounded everywhere."""


@contextlib.contextmanager
def _last_bits_moved():
    """Within: numpy's transcendental functions answer one unit in the last place higher, as another CPU may."""
    originals = {name: getattr(np, name) for name in TRANSCENDENTALS}

    def moved(ufunc):
        def call(*args, **kwargs):
            result = ufunc(*args, **kwargs)
            if isinstance(result, (np.ndarray, np.floating)) and np.asarray(result).dtype.kind == "f":
                return np.nextafter(result, np.inf)
            return result
        return call

    try:
        for name, ufunc in originals.items():
            setattr(np, name, moved(ufunc))
        yield
    finally:
        for name, ufunc in originals.items():
            setattr(np, name, ufunc)


def wrong_answer_of(fn, case: Case, compare) -> Answer:
    """A wrong variant's answer on ``case``, marked as float noise when it is (see :class:`Answer`).

    Noise: with the last bit of numpy's transcendental functions moved (:data:`TRANSCENDENTALS`, where CPUs
    differ), the variant's answer moves by more than the exercise's comparator ``compare`` allows, or raises.
    ``ccd_ik`` with degrees for radians diverges, and another CPU's last bits send it elsewhere; an unclipped
    arcsin at an exact gimbal lock gives NaN on every CPU (its input is the case's, exact) and is kept.

    Examples
    --------
    >>> from autograder.student.compare import allclose
    >>> def spin(x):
    ...     for _ in range(100):
    ...         x = x + 2 * np.sin(3 * x)
    ...     return x
    >>> wrong_answer_of(spin, Case("x", (0.2,)), allclose()).noise
    True
    >>> wrong_answer_of(lambda x: 2 * np.sin(x), Case("x", (0.5,)), allclose()).noise
    False
    """
    answer = answer_of(fn, case)
    if answer.error is not None:
        return answer
    with _last_bits_moved():
        moved = answer_of(fn, case)
    if moved.error is not None:
        return Answer(noise=True)
    try:
        same = compare(answer.value, moved.value, case).ok or (  # broke down in the same entries, else alike
            _same_breakdown(answer.value, moved.value)
            and compare(_finite_part(answer.value), _finite_part(moved.value), case).ok)
    except Exception:
        same = False
    return answer if same else Answer(noise=True)


def _finite_part(value):
    """``value`` with NaN and inf entries set to 0 (tuples entry by entry)."""
    if isinstance(value, tuple):
        return tuple(_finite_part(v) for v in value)
    if isinstance(value, (np.ndarray, np.floating, float)) and np.asarray(value).dtype.kind == "f":
        return np.where(np.isfinite(value), value, 0.0)
    return value


def differences(stored: list[ExerciseData], fresh: list[ExerciseData]) -> list[str]:
    """How two versions of an assignment's stored cases differ (numbers within 1e-9 count as equal).

    A wrong answer that is float noise in either version is not compared: whether a nudge of the last bits
    moves it beyond the tolerance is no sign that the suite changed.
    """
    found = []
    if [e.name for e in stored] != [e.name for e in fresh]:
        return [f"exercises {[e.name for e in stored]} != {[e.name for e in fresh]}"]
    for a, b in zip(stored, fresh, strict=True):
        for attr in ("kind", "points", "timeout", "hint", "misconceptions", "parameters", "forbidden"):
            if getattr(a, attr) != getattr(b, attr):
                found.append(f"{a.name}: {attr} differs")
        if a.compare.spec != b.compare.spec:
            found.append(f"{a.name}: comparator {a.compare.spec} != {b.compare.spec}")
        if [c.case.name for c in a.cases] != [c.case.name for c in b.cases]:
            found.append(f"{a.name}: case names differ")
            continue
        for ca, cb in zip(a.cases, b.cases, strict=True):
            where = f"{a.name} case {ca.case.name!r}"
            found += _same_value(ca.case.args, cb.case.args, f"{where} args")
            found += _same_value(ca.case.kwargs, cb.case.kwargs, f"{where} kwargs")
            found += _same_answer(ca.expected, cb.expected, f"{where} expected")
            if len(ca.wrong) != len(cb.wrong):
                found.append(f"{where}: {len(ca.wrong)} != {len(cb.wrong)} wrong answers")
                continue
            for i, (wa, wb) in enumerate(zip(ca.wrong, cb.wrong, strict=True)):
                if not (wa.noise or wb.noise):
                    found += _same_answer(wa, wb, f"{where} wrong answer {i}")
    return found


def stale_cases(folder: Path = BUILT_IN, suites: Iterable[Suite] | None = None) -> list[str]:
    """One line per stored-cases file in ``folder`` that is missing or differs from its suite."""
    stale = []
    suites = list(course_suites() if suites is None else suites)
    for suite in suites:
        path = Path(folder) / f"{suite.assignment}.json"
        if not path.is_file():
            stale.append(f"{path}: missing")
            continue
        try:
            _, stored = read_assignment(path)
        except (ValueError, KeyError) as exc:
            stale.append(f"{path}: unreadable ({exc})")
            continue
        fresh = [exercise_data(ex, suite, PUBLIC_SEED) for ex in suite.exercises]
        found = differences(stored, fresh)
        if found:
            stale.append(f"{path}: out of date ({found[0]}{'; …' if len(found) > 1 else ''})")
    names = {f"{s.assignment}.json" for s in suites}
    for extra in sorted(Path(folder).glob("*.json")):
        if extra.name not in names:
            stale.append(f"{extra}: no suite for it")
    return stale
