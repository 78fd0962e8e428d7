"""Judging answers: compare each with the expected one, say where it differs, name a known mistake.

Works on data only (:class:`autograder.student.stored.ExerciseData`): the
expected answer and each known mistake's answer come with the case, from
the stored cases in a student's kernel or computed by the grader from the
suite when grading. ``check(fn)`` and the grader run this same code, so both
say the same thing.

Judging has two levels. :func:`judge` judges one answer to one case: passed
or failed, and where it differs. :func:`diagnose` looks at all the cases of
an exercise at once and names a known mistake only when its wrong variant
*explains the answers*: it gives the student's answer on every case that
failed, and is right on every case the student got right. A mistake that
matches one case by coincidence (a transposed matrix and a single sign slip
agree on a turn about z) is never named: a hint that names a mistake the
student did not make sends them to break working code. :func:`most_telling_first`
orders the failures so that the case shown first is the one where the
answer is furthest from right, measured in the comparison's tolerance.
"""

from __future__ import annotations

import copy
import inspect
import json
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from autograder.student import codec
from autograder.student.case import Case, Comparison
from autograder.student.compare import NOT_COMPARABLE, explain, one_step
from autograder.student.stored import CaseData, ExerciseData, MisconceptionHint

OUTCOMES = ("passed", "failed", "error", "timeout", "not_implemented", "not_run")

AS_TELLING = 100.0
"""Failing cases whose severity is within this factor of the largest count as equally telling; among
them the suite's order (named teaching cases first) decides which is shown."""


@dataclass
class CaseResult:
    """What happened to one case.

    ``outcome`` is one of :data:`OUTCOMES`; ``detail`` explains a failure
    (comparator message, exception text); ``misconception`` is the known
    mistake that explains the answers (set by :func:`with_diagnosis`);
    ``changed`` names the arguments the function changed in place;
    ``severity`` is how far a failed answer is from right, in tolerances
    (:meth:`autograder.student.compare.Comparator.severity`).
    """

    case: Case
    outcome: str
    expected: Any = None
    received: Any = None
    detail: str = ""
    misconception: MisconceptionHint | None = None
    changed: tuple[str, ...] = ()
    severity: float = 0.0

    @property
    def passed(self) -> bool:
        return self.outcome == "passed"


def call_with(fn, case: Case):
    """Call ``fn`` on private copies of the case's arguments."""
    return fn(*copy.deepcopy(case.args), **copy.deepcopy(case.kwargs))


def _fingerprint(value) -> str | None:
    """A text that changes whenever ``value`` does (its codec encoding), or ``None`` when it has none."""
    try:
        return json.dumps(codec.encode(value), sort_keys=True)
    except (codec.CodecError, TypeError, ValueError, RecursionError):
        return None


def argument_fingerprints(args, kwargs) -> list[str | None]:
    """One fingerprint per positional argument, then per keyword argument (in ``kwargs`` order)."""
    return [_fingerprint(a) for a in args] + [_fingerprint(v) for v in kwargs.values()]


def changed_arguments(before: list[str | None], args, kwargs) -> list[int | str]:
    """The arguments (positions, keyword names) whose fingerprint is no longer ``before``'s."""
    after = argument_fingerprints(args, kwargs)
    keys = list(range(len(args))) + list(kwargs)
    return [key for key, old, new in zip(keys, before, after, strict=True) if old is not None and old != new]


def argument_names(keys, parameters) -> tuple[str, ...]:
    """Names of changed arguments: a position becomes its parameter's name (``q``), a keyword stays itself."""
    names = []
    for key in keys:
        if isinstance(key, int) and not isinstance(key, bool) and 0 <= key < len(parameters):
            names.append(str(parameters[key]))
        elif isinstance(key, int) and not isinstance(key, bool):
            names.append(f"argument {key}")
        elif isinstance(key, str):
            names.append(key)
    return tuple(dict.fromkeys(names))


def reported_changes(keys, case: Case, parameters=()) -> tuple[str, ...]:
    """The names of the arguments a kernel reports changed (``[0, "tol"]``), keeping only the case's own.

    Examples
    --------
    >>> reported_changes([0, "tol", 7, None], Case("c", (1.0,), {"tol": 1e-6}), ("angles",))
    ('angles', 'tol')
    """
    if not isinstance(keys, list):
        return ()
    kept = [k for k in keys[:64] if (isinstance(k, int) and not isinstance(k, bool) and 0 <= k < len(case.args))
            or (isinstance(k, str) and k in case.kwargs)]
    return argument_names(kept, parameters)


def call_watching(fn, case: Case, parameters=()) -> tuple[Any, tuple[str, ...]]:
    """``fn``'s answer on private copies of the case's arguments, and the arguments it changed in place.

    Examples
    --------
    >>> def negate_in_place(q):
    ...     q[1:] *= -1
    ...     return q
    >>> call_watching(negate_in_place, Case("c", (np.array([1.0, 2.0, 3.0, 4.0]),)), ("q",))[1]
    ('q',)
    """
    args, kwargs = copy.deepcopy(case.args), copy.deepcopy(case.kwargs)
    before = argument_fingerprints(args, kwargs)
    value = fn(*args, **kwargs)
    return value, argument_names(changed_arguments(before, args, kwargs), parameters)


def compare_safely(exercise: ExerciseData, expected, received, case: Case) -> Comparison:
    """``exercise.compare(expected, received, case)``; a comparator that raises counts as a failed comparison."""
    try:
        return exercise.compare(expected, received, case)
    except Exception as exc:  # comparators should not raise; never let one crash grading
        return Comparison(False, f"the answer could not be compared ({type(exc).__name__}: {exc})")


def _in_place_detail(changed: tuple[str, ...]) -> str:
    names = " and ".join(f"`{n}`" for n in changed)
    first = changed[0] if changed[0].isidentifier() else "x"
    return (f"your function changed its argument{'s' if len(changed) > 1 else ''} {names} in place, so the "
            f"caller's array{'s' if len(changed) > 1 else ''} changed too: work on a copy "
            f"({first} = np.array({first}, dtype=float))")


def judge(exercise: ExerciseData, data: CaseData, received, changed: tuple[str, ...] = ()) -> CaseResult:
    """Compare ``received`` with the case's expected answer and say where it differs.

    ``changed`` names the arguments the function changed in place: the case
    fails then, whatever the answer (a caller's data must not change). No
    mistake is named here: that takes all the cases (:func:`with_diagnosis`).
    """
    case = data.case
    if data.expected is None:
        raise ValueError(f"{exercise.name}: the expected answer of case {case.name!r} is not known here")
    if data.expected.error is not None:
        raise ValueError(f"{exercise.name}: the reference raised on case {case.name!r}: {data.expected.error}")
    expected = data.expected.value
    changed = tuple(changed)
    verdict = compare_safely(exercise, expected, received, case)
    if verdict.ok and not changed:
        return CaseResult(case, "passed", expected, received)
    detail = "" if verdict.ok else where_different(exercise, expected, received, case, verdict.detail)
    if changed:
        detail = _in_place_detail(changed) + (f"; {detail}" if detail else "")
    severity = NOT_COMPARABLE if verdict.ok else _severity(exercise, expected, received, case)
    return CaseResult(case, "failed", expected, received, detail, changed=changed, severity=severity)


def _severity(exercise: ExerciseData, expected, received, case: Case) -> float:
    severity = getattr(exercise.compare, "severity", None)
    return severity(expected, received, case) if callable(severity) else 1.0


# -- which known mistake explains the answers -------------------------------------------------
def _non_finite_mask(value):
    """Where ``value`` (an array, number, or tuple of them) holds NaN or inf; ``None`` if it has no numbers."""
    if isinstance(value, (tuple, list)) and value and not isinstance(value[0], (int, float, np.number)):
        parts = [_non_finite_mask(v) for v in value]
        return None if any(p is None for p in parts) else tuple(parts)
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return None
    return ~np.isfinite(array)


def _any(mask) -> bool:
    return any(_any(part) for part in mask) if isinstance(mask, tuple) else bool(np.any(mask))


def _finite(value) -> bool:
    mask = _non_finite_mask(value)
    return mask is None or not _any(mask)


def _same_breakdown(a, b) -> bool:
    """Both answers hold NaN or inf, in the same entries: the same computation broke down in the same place."""
    ma, mb = _non_finite_mask(a), _non_finite_mask(b)
    if ma is None or mb is None:
        return False

    def same(x, y):
        if isinstance(x, tuple) or isinstance(y, tuple):
            return (isinstance(x, tuple) and isinstance(y, tuple) and len(x) == len(y)
                    and all(same(p, q) for p, q in zip(x, y, strict=True)))
        return x.shape == y.shape and bool(np.array_equal(x, y))

    return same(ma, mb) and not _finite(a)


def reproduces(exercise: ExerciseData, wrong, received, case: Case) -> bool:
    """Whether a mistake's answer ``wrong`` is the student's answer ``received`` (within the tolerance).

    Answers that break down into NaN or inf in the same entries count as the same.
    """
    return compare_safely(exercise, wrong, received, case).ok or _same_breakdown(wrong, received)


def _value_passed(exercise: ExerciseData, data: CaseData, result: CaseResult) -> bool:
    """Whether the answer itself was right (a case failed only for changing its arguments counts)."""
    if result.passed:
        return True
    return (result.outcome == "failed" and bool(result.changed)
            and compare_safely(exercise, data.expected.value, result.received, data.case).ok)


def explains(exercise: ExerciseData, index: int, pairs: list[tuple[CaseData, CaseResult]]) -> bool:
    """Whether misconception ``index`` explains the answers judged in ``pairs`` ``(case data, result)``.

    It must give the student's answer on every case whose answer was wrong
    (and not be right there), and be right on every case whose answer was
    right. Cases that raised, ran out of time or were not run say nothing
    (their message says what happened); so does an answer that broke down
    into NaN or inf, unless the mistake breaks down in the same entries
    (an unclipped arcsin does), and so does a case on which the mistake's own
    wrong variant raised while the student's answer was right, and a case on
    which the mistake's answer is float noise (:class:`Answer` ``noise``). At
    least one wrong answer must be explained.
    """
    explained = 0
    for data, result in pairs:  # the wrong answers first: most mistakes are refused on the first one
        if result.outcome != "failed" or _value_passed(exercise, data, result):
            continue
        if data.expected is None or data.expected.error is not None:
            return False
        broke_down = not _finite(result.received)
        wrong = data.wrong_answer(index)
        if wrong.noise:
            continue
        if wrong.error is not None:
            if broke_down:
                continue
            return False
        if compare_safely(exercise, data.expected.value, wrong.value, data.case).ok:
            return False    # the mistake would have been right where the student was wrong
        if reproduces(exercise, wrong.value, result.received, data.case):
            explained += 1
        elif not broke_down:
            return False
    if not explained:
        return False
    for data, result in pairs:
        if not _value_passed(exercise, data, result) or data.expected is None or data.expected.error is not None:
            continue
        wrong = data.wrong_answer(index)
        if wrong.error is not None or wrong.noise:
            continue
        if not compare_safely(exercise, data.expected.value, wrong.value, data.case).ok:
            return False    # the mistake would have failed where the student passed
    return True


def diagnose(exercise: ExerciseData, results: list[CaseResult]) -> MisconceptionHint | None:
    """The first known mistake that explains all of the student's answers (see :func:`explains`), or ``None``.

    ``results`` are the judged cases of ``exercise``, in the order of
    ``exercise.cases`` (a shorter list: the cases not run say nothing).
    """
    pairs = list(zip(exercise.cases, results, strict=False))
    if all(r.passed for _, r in pairs):
        return None
    for index, mistake in enumerate(exercise.misconceptions):
        if all(d.n_wrong > index for d, _ in pairs) and explains(exercise, index, pairs):
            return mistake
    return None


def with_diagnosis(exercise: ExerciseData, results: list[CaseResult]) -> list[CaseResult]:
    """``results`` with the mistake that explains them (if any) on every failed case.

    For an exercise whose answer is the end of an iterative solver (declared
    as a ``step`` answer), a failed case also says whether the first step from
    its start, judged in a case of its own, was already wrong.
    """
    mistake = diagnose(exercise, results)
    results = _link_first_steps(exercise, results)
    if mistake is None:
        return results
    return [replace(r, misconception=mistake) if r.outcome == "failed" else r for r in results]


def _link_first_steps(exercise: ExerciseData, results: list[CaseResult]) -> list[CaseResult]:
    answer = getattr(exercise.compare, "answer", None)
    if not answer or answer.get("kind") != "step" or not answer.get("count"):
        return results
    count = answer["count"]
    firsts = {}
    for result in results:
        if one_step(answer, result.case):
            firsts.setdefault(_fingerprint(result.case.args), result)
    linked = []
    for result in results:
        first = firsts.get(_fingerprint(result.case.args))
        if result.outcome != "failed" or first is None or first is result or one_step(answer, result.case):
            linked.append(result)
            continue
        if first.passed:
            note = (f"its first step from the same start is right (case {first.case.name!r}): the steps after it "
                    f"or when they stop ({count}, tol) differ")
        else:
            note = f"its first step from the same start is already wrong (case {first.case.name!r})"
        linked.append(replace(result, detail=f"{result.detail}; {note}" if result.detail else note))
    return linked


def most_telling_first(results: list[CaseResult]) -> list[CaseResult]:
    """The failing results, the most telling first.

    Most telling is the largest error relative to the tolerance
    (:attr:`CaseResult.severity`; a wrong shape or a changed argument counts
    as the largest). Cases within :data:`AS_TELLING` of the largest keep the
    suite's order, which puts the named teaching cases first; the others
    follow from the most to the least telling. Then come the cases that
    raised or ran out of time, then answers holding NaN or inf (they say only
    that something broke), then the cases not run. The cases that a known
    mistake explains (they carry its hint) come before all others.

    Examples
    --------
    >>> tiny = CaseResult(Case("tiny angle"), "failed", severity=2.7)
    >>> wide = CaseResult(Case("random 1"), "failed", severity=3e8)
    >>> raised = CaseResult(Case("batch"), "error", detail="ValueError")
    >>> [r.case.name for r in most_telling_first([raised, tiny, wide])]
    ['random 1', 'tiny angle', 'batch']
    """
    def wrong_values(failing: list[CaseResult]) -> list[CaseResult]:
        if not failing:
            return []
        top = max(r.severity for r in failing)
        first = [r for r in failing if r.severity >= top / AS_TELLING]
        rest = sorted((r for r in failing if all(r is not f for f in first)), key=lambda r: r.severity,
                      reverse=True)
        return first + rest

    def ordered(failing: list[CaseResult]) -> list[CaseResult]:
        values = [r for r in failing if r.outcome == "failed" and r.severity > 0]
        return (wrong_values(values) + [r for r in failing if r.outcome in ("error", "timeout")]
                + [r for r in failing if r.outcome == "failed" and not r.severity > 0]
                + [r for r in failing if r.outcome not in ("failed", "error", "timeout")])

    failing = [r for r in results if not r.passed]
    explained = [r for r in failing if r.misconception is not None]
    return ordered(explained) + ordered([r for r in failing if r.misconception is None])


def parameter_names(fn) -> tuple[str, ...]:
    """The names of ``fn``'s parameters (``()`` when Python cannot tell)."""
    try:
        return tuple(inspect.signature(fn).parameters)
    except (TypeError, ValueError):
        return ()


def where_different(exercise: ExerciseData, expected, received, case: Case, detail: str = "") -> str:
    """``detail`` followed by where the answer differs (see :func:`autograder.student.compare.explain`).

    The columns of an exercise whose name contains ``jacobian`` are read as
    joints (or Euler angles), so a wrong column is named by its joint.
    """
    columns = "joint" if "jacobian" in exercise.name else None
    where = explain(exercise.compare, expected, received, case, columns=columns,
                    arg_names=list(exercise.parameters) or None)
    if not where:
        return detail
    return f"{detail}; {where}" if detail else where
