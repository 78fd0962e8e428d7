"""Grading one submission: load, read, run in a sandbox, call, judge, score.

:func:`grade_submission` returns the ``result.json`` dictionary; every field,
status and flag is described in ``docs/grading.md`` (kept in step with this
output by ``tests/autograder/test_grading_doc.py``). It
never raises because of the submission: a notebook that cannot be read, a
notebook of another assignment, syntax errors, crashing or hanging cells
and functions all end up as statuses and messages in the result.
"""

from __future__ import annotations

import inspect
import json
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

from autograder.analysis import Analysis, analyze, calls_own_reference, exercise_functions_used
from autograder.exercise import Case, Exercise
from autograder.intake import IntakeError, read_code_cells
from autograder.sandbox import Kernel, KernelStartError, Limits, SandboxUnavailable, read_limited
from autograder.seal import allowed_exercises, sealed_call, sealed_cells, sealed_name
from autograder.similarity import mark_copies
from autograder.store import exercise_data
from autograder.student import codec
from autograder.student.formatting import MAX_DETAIL_CHARS, follow_on, short, short_args, short_text
from autograder.student.judge import CaseResult, judge, most_telling_first, reported_changes, with_diagnosis
from autograder.student.stored import ExerciseData
from autograder.suites import Suite, all_suites

MAX_FAILING_CASES_SHOWN = 3
MAX_KERNEL_STARTS = 6
START_ATTEMPTS = 3
"""Attempts to start one kernel (a loaded machine can make a start time out)."""
EXERCISE_SLACK_SECONDS = 5.0
"""Added to cases x per-call limit for the wall-clock deadline of one exercise."""
_HELPER_SOURCE = None


class SubmissionError(Exception):
    """The submission as a whole cannot be graded (the message says why)."""


class NotGraded(Exception):
    """The grader could not grade this submission (its kernel would not start)."""


def _helper_source() -> str:
    global _HELPER_SOURCE
    if _HELPER_SOURCE is None:
        here = Path(__file__).parent
        _HELPER_SOURCE = (here / "student" / "codec.py").read_text() + "\n" + (here / "_kernel.py").read_text()
    return _HELPER_SOURCE


# -- loading ---------------------------------------------------------------
def load_code_cells(path: Path) -> list[tuple[int, str]]:
    """The code cells of a submitted notebook (:func:`autograder.intake.read_code_cells`: parsed in a child
    process under memory and time limits); :class:`SubmissionError` with a clear message when it cannot be."""
    try:
        return read_code_cells(path)
    except IntakeError as exc:
        raise SubmissionError(str(exc)) from exc


def other_assignment(defined: set[str], suite: Suite) -> str | None:
    """Name of another assignment the notebook seems to belong to, if any."""
    if defined & {e.name for e in suite.exercises}:
        return None
    best, overlap = None, 0
    for other in all_suites().values():
        if other.assignment == suite.assignment:
            continue
        n = len(defined & {e.name for e in other.exercises})
        if n > overlap:
            best, overlap = other.assignment, n
    return best


# -- running ---------------------------------------------------------------
HEADLESS_PRELUDE = """
def _artanim_headless_matplotlib(line=""):
    "Grading is headless: figures stay on the Agg backend and are never drawn."
get_ipython().register_magic_function(_artanim_headless_matplotlib, "line", "matplotlib")
del _artanim_headless_matplotlib
"""
"""Run before the student's cells: ``%matplotlib widget`` would render every
figure for a browser nobody watches; under Agg figures are built, not drawn."""


@dataclass
class Runner:
    """The student's notebook running in a kernel, restarted without bad cells when needed."""

    cells: list[tuple[int, str]]
    limits: Limits
    overlays: tuple = ()
    """Read-only ``(host_path, path_in_kernel)`` overlays of every kernel (see :class:`Kernel`)."""
    python_path: tuple = ()
    """Folders every kernel's Python searches first (see :class:`Kernel`)."""
    environment: str | None = None
    """The kernel environment every kernel runs in (see :class:`Kernel`); ``None``: the grader's own."""
    deadline: float = float("inf")
    """``time.monotonic()`` after which no more student code is run."""
    kernel: Kernel | None = None
    excluded: set = field(default_factory=set)
    problems: dict = field(default_factory=dict)
    starts: int = 0
    isolation: dict | None = None

    def remaining(self) -> float:
        return self.deadline - time.monotonic()

    def _start_kernel(self) -> Kernel:
        """Start a kernel, retrying when the start fails (a loaded machine); else :class:`NotGraded`."""
        errors = []
        for attempt in range(START_ATTEMPTS):
            try:
                kernel = Kernel(self.limits, overlays=self.overlays, python_path=self.python_path,
                                environment=self.environment).start()
            except SandboxUnavailable as exc:
                raise NotGraded(str(exc)) from exc
            except KernelStartError as exc:
                errors.append(str(exc))
                time.sleep(min(2.0 ** attempt, max(self.remaining(), 0)))
                continue
            self.isolation = kernel.isolation.to_dict()
            return kernel
        raise NotGraded(f"the sandboxed kernel did not start in {START_ATTEMPTS} attempts "
                        f"({errors[-1]})")

    def ensure(self) -> Kernel | None:
        """A live kernel in which the notebook has run; ``None`` if that keeps failing."""
        while self.kernel is None or not self.kernel.alive:
            if self.kernel is not None:
                self.kernel.shutdown()
                self.kernel = None
            if self.starts >= MAX_KERNEL_STARTS or self.remaining() <= 0:
                return None
            self.starts += 1
            kernel = self._start_kernel()
            self.kernel = kernel
            kernel.execute(HEADLESS_PRELUDE, self.limits.cell_timeout, silent=True)
            for index, source in self.cells:
                if index in self.excluded:
                    continue
                if self.remaining() <= 0:
                    break
                outcome = kernel.execute(source, min(self.limits.cell_timeout, self.remaining()))
                if outcome.status == "ok":
                    continue
                if outcome.status == "error":
                    self.problems[index] = ("error", f"cell {index} raised {outcome.error}")
                    continue
                self.excluded.add(index)
                if outcome.status == "timeout":
                    self.problems[index] = ("timeout", f"cell {index} {outcome.error}")
                    if not outcome.hung:
                        continue
                else:
                    self.problems[index] = (
                        "died", f"cell {index} stopped the kernel ({outcome.error}); "
                                "the notebook was run again without it")
                kernel.shutdown()
                self.kernel = None
                break
        return self.kernel

    def replace(self) -> None:
        if self.kernel is not None:
            self.kernel.shutdown()
            self.kernel = None

    def close(self) -> None:
        self.replace()


def _reference_code(exercise: Exercise) -> tuple[str, int]:
    try:
        fn = inspect.unwrap(exercise.oracle)
        return fn.__code__.co_filename, fn.__code__.co_firstlineno
    except AttributeError:
        return "", -1


def call_in_kernel(runner: Runner, exercise: Exercise, cases: list[Case]) -> list[dict] | str:
    """Call the student's function on every case inside the kernel.

    Returns one record per case (``status``, ``value``/``error``,
    ``called_reference``) or ``"missing"`` when the kernel has no such function.
    """
    kernel = runner.ensure()
    if kernel is None:
        if runner.remaining() <= 0:
            return [{"status": "timeout", "error": "not run: the submission ran past its "
                     f"{runner.limits.submission_timeout:g} s deadline"}] * len(cases)
        return [{"status": "error", "error": "the kernel could not be started"}] * len(cases)
    payload = codec.dumps([[list(c.args), c.kwargs] for c in cases])
    out = kernel.new_file("calls")
    ref_file, ref_line = _reference_code(exercise)
    code = ("(lambda __ns: (__import__('builtins').exec(" + repr(_helper_source()) + ", __ns), "
            f"__ns['run_cases'](globals(), {exercise.name!r}, {payload!r}, {str(out)!r}, "
            f"{float(exercise.timeout)!r}, {ref_file!r}, {ref_line!r})))({{}})")
    deadline = min(len(cases) * float(exercise.timeout) + EXERCISE_SLACK_SECONDS, runner.remaining())
    outcome = kernel.execute(code, deadline, silent=True)
    records = _read_records(out, len(cases))
    if records and records[0].get("missing"):
        return "missing"
    if outcome.status == "died" or outcome.hung:
        runner.replace()
        why = ("the kernel died while calling it" if outcome.status == "died"
               else "it ran too long and could not be interrupted")
        status = "error" if outcome.status == "died" else "timeout"
        records.append({"status": status, "error": why})
    elif outcome.status == "timeout" and (not records or records[-1].get("status") != "timeout"):
        records.append({"status": "timeout", "error": "ran too long and was interrupted"})
    elif outcome.status == "error" and not records:
        records.append({"status": "error", "error": f"the grader could not call it: {outcome.error}"})
    return records


def _read_records(path: Path, n_cases: int | None = None) -> list[dict]:
    """The kernel's records, in case order: the first readable record of each case index.

    Lines that are not JSON objects, nested too deeply, or beyond ``n_cases``
    are ignored; the records stop at the first case without one.
    """
    try:
        data = read_limited(path, codec.MAX_BYTES * 4)
    except OSError:
        return []
    first: dict[int, dict] = {}
    missing = None
    for line in data.decode("utf-8", "replace").split("\n"):
        if not line.endswith("}"):
            continue
        try:
            record = json.loads(line)
        except (ValueError, RecursionError):
            continue
        if not isinstance(record, dict):
            continue
        if record.get("missing") is True and missing is None:
            missing = record
            continue
        index = record.get("i")
        if (isinstance(index, int) and not isinstance(index, bool) and index >= 0
                and (n_cases is None or index < n_cases)):
            first.setdefault(index, record)
    if missing is not None and not first:
        return [missing]
    records = []
    while len(records) in first:
        records.append(first[len(records)])
    return records


# -- judging ---------------------------------------------------------------
def judge_records(exercise: ExerciseData, records) -> list[CaseResult]:
    """Judge the kernel's records of ``exercise``'s cases (one per case, in order)."""
    results = []
    for i, data in enumerate(exercise.cases):
        case = data.case
        record = records[i] if i < len(records) else None
        if record is None:
            results.append(CaseResult(case, "not_run", detail="not run (an earlier case stopped it)"))
            continue
        status = record.get("status")
        if status != "ok":
            outcome = status if status in ("timeout", "not_implemented") else "error"
            results.append(CaseResult(case, outcome, detail=str(record.get("error", ""))[:500]))
            continue
        try:
            received = codec.decode(record.get("value"))
        except (codec.CodecError, RecursionError) as exc:
            results.append(CaseResult(case, "error", detail=f"the answer could not be read: {exc}"))
            continue
        results.append(judge(exercise, data, received, reported_changes(record.get("changed"), case,
                                                                         exercise.parameters)))
    return with_diagnosis(exercise, results)


def exercise_result(exercise: Exercise, results: list[CaseResult] | None,
                    uses_reference: bool, defined: bool, reference_name: str | None = None,
                    reference_reason: str = "") -> dict:
    """The ``exercises[]`` entry of result.json for one exercise.

    ``reference_name`` is the reference function the exercise reached (its own
    when not given), named in the feedback when ``uses_reference``;
    ``reference_reason`` is ``"is not available"`` when that function is not in
    the grading kernel at all (rather than sealed).
    """
    entry = {"id": exercise.name, "score": 0.0, "max_score": float(exercise.points),
             "status": "missing", "feedback": "", "flags": [],
             "cases_passed": 0, "cases_total": 0, "cases": []}
    if results is None or (results and all(r.outcome == "not_implemented" for r in results)):
        entry["feedback"] = ("not implemented yet" if results
                             else f"no function named {exercise.name} was found")
        return entry
    passed = sum(r.passed for r in results)
    entry["cases_passed"], entry["cases_total"] = passed, len(results)
    entry["score"] = round(exercise.points * passed / len(results), 6) if results else 0.0
    outcomes = {r.outcome for r in results}
    if passed == len(results):
        entry["status"] = "passed"
    elif "timeout" in outcomes:
        entry["status"] = "timeout"
    elif outcomes & {"error", "not_run"}:
        entry["status"] = "error"
    else:
        entry["status"] = "failed"
    flags = []
    for r in results:
        if r.misconception is not None and r.misconception.name not in flags:
            flags.append(r.misconception.name)
    failing = most_telling_first(results)
    entry["cases"] = [_case_entry(r) for r in failing[:MAX_FAILING_CASES_SHOWN]]
    if uses_reference:
        entry["score"] = 0.0
        entry["status"] = "failed"
        flags.insert(0, "calls reference")
    entry["flags"] = flags
    entry["feedback"] = _summary(exercise, entry, failing, uses_reference,
                                 reference_name or exercise.name, reference_reason)
    return entry


def _case_entry(r: CaseResult) -> dict:
    entry = {"case": r.case.name, "outcome": r.outcome,
             "input": short_args(r.case.args, r.case.kwargs)}
    if r.outcome == "failed":
        entry["expected"] = short(r.expected)
        entry["received"] = short(r.received)
    if r.detail:
        entry["detail"] = short_text(r.detail, MAX_DETAIL_CHARS)
    if r.misconception is not None:
        entry["hint"] = r.misconception.hint
    return entry


def _summary(exercise: Exercise, entry: dict, failing: list[CaseResult], uses_reference: bool,
             reference_name: str, reference_reason: str = "") -> str:
    if uses_reference and reference_name == exercise.name:
        return (f"{exercise.name} calls artanim_ref.{exercise.name} (directly or through another reference "
                "function), so it scores 0: write it without the reference implementation")
    if uses_reference:
        if reference_reason == "is not available":
            return (f"{exercise.name} calls artanim_ref.{reference_name}, which is not available while this "
                    "assignment is graded (a grading kernel has only the reference functions the notebook uses), "
                    "so it scores 0: write it without that function")
        return (f"{exercise.name} calls artanim_ref.{reference_name}, which is sealed while this "
                "assignment is graded, so it scores 0: write it without the reference implementation")
    count = f"{entry['cases_passed']}/{entry['cases_total']} cases passed"
    if not failing:
        return count
    first = entry["cases"][0]
    text = f"{count}; first failing case {first['case']!r} ({first['outcome']})"
    if "detail" in first:
        text += f": {first['detail']}"
    if "hint" in first:
        text += f". Hint: {first['hint']}"
    return short_text(text, 600)


_HINT_SEPARATOR = ". Hint: "  # how _summary appends the first case's hint


def mark_follow_on(entries: list[dict], analysis: Analysis) -> None:
    """Put follow-on failures first in one submission's ``exercises[]`` entries.

    An exercise that is not passed and whose code uses the student's own
    exercise function that fails (or is not written), directly or through the
    student's helpers, gets the sentence "`quat_inv` uses your `quat_conj`,
    which fails its check: fix that one first." at the start of its feedback
    and ``"follow_on": [names]``; its misconception hints are dropped, since the
    broken helper may be what made the answer look like a known mistake.
    """
    status = {e["id"]: e["status"] for e in entries}
    for entry in entries:
        if entry["status"] == "passed" or entry["id"] not in analysis.definitions:
            continue
        used = exercise_functions_used(analysis, entry["id"], set(status))
        failing = [n for n in used if status[n] in ("failed", "error", "timeout")]
        unwritten = [n for n in used if status[n] == "missing"]
        sentence = follow_on(entry["id"], failing, unwritten)
        if not sentence:
            continue
        entry["follow_on"] = failing + unwritten
        for case in entry.get("cases", []):
            case.pop("hint", None)
        rest = entry["feedback"].split(_HINT_SEPARATOR)[0]
        entry["feedback"] = short_text(f"{sentence} {rest}".strip(), 600)


# -- the pipeline ----------------------------------------------------------
def grade_submission(path: Path | None, student: str, suite: Suite, seed: int,
                     limits: Limits | None = None, notes: list[str] | None = None,
                     overlays=(), strict_kernel: dict | None = None, kernel: dict | None = None,
                     allowing_kernel: dict | None = None) -> dict:
    """Grade one notebook file (``path=None``: the student handed in none).

    ``overlays`` are read-only ``(host_path, path_in_kernel)`` mounts given
    to every kernel of this submission (see :class:`autograder.sandbox.Kernel`).
    With ``strict_kernel`` (how a kernel sees the strict seal: ``{"overlays":
    [...]}`` or ``{"python_path": [...]}``), the exercises another exercise
    allows (:func:`autograder.seal.allowed_exercises`) are graded in a second
    kernel so made, where their own reference is sealed too.
    When no kernel can be started (the sandbox is unavailable or the machine
    too loaded), the result says ``"graded": false`` and every exercise
    "not graded (grader error)" instead of scoring 0.

    With ``kernel`` (``{"environment": ..., "python_path": [...], "overlays": [...]}``,
    :func:`autograder.kernel_env.grading_kernels`), every kernel runs in the grading
    environment and imports the grading library of the assignment; with
    ``allowing_kernel`` too, the exercises that allow reference functions are
    graded in that second kernel and ``strict_kernel`` is not used.
    """
    limits = limits or Limits()
    started = time.monotonic()
    result = {"student": student, "assignment": suite.assignment, "score": 0.0,
              "max_score": suite.max_score, "seed": int(seed), "graded": True,
              "errors": [], "notes": list(notes or []),
              "exercises": [], "notebook": path.name if path else None,
              "isolation": None, "cells": []}
    definitions = {}
    cells: list[tuple[int, str]] = []
    graded = False
    try:
        if path is None:
            raise SubmissionError("no notebook (.ipynb) was handed in")
        cells = load_code_cells(path)
        analysis = analyze(cells)
        definitions = analysis.definitions
        other = other_assignment(set(definitions), suite)
        if other is not None:
            raise SubmissionError(
                f"this notebook looks like assignment {other}, not {suite.assignment}: "
                f"it defines none of {', '.join(e.name for e in suite.exercises)}")
        result["exercises"] = _run_and_judge(cells, analysis, suite, seed, limits, result,
                                             overlays, started + limits.submission_timeout,
                                             strict_kernel, kernel, allowing_kernel)
        if kernel is not None and kernel.get("environment"):
            _explain_missing_modules(result, suite.assignment)
        mark_follow_on(result["exercises"], analysis)
        mark_copies(result, path)  # flag only: "copied from reference"
        graded = True
    except SubmissionError as exc:
        result["errors"].append(str(exc))
    except NotGraded as exc:
        return not_graded_result(student, suite, seed, f"not graded (grader error): {exc}",
                                 result["errors"], path)
    if not graded:
        result["exercises"] = [exercise_result(e, None, False, False) for e in suite.exercises]
    result["score"] = round(sum(e["score"] for e in result["exercises"]), 6)
    result["duration_seconds"] = round(time.monotonic() - started, 3)
    return result


_MISSING_MODULE = re.compile(r"ModuleNotFoundError: No module named '([\w.]+)'")


def _explain_missing_modules(result: dict, assignment: str) -> None:
    """Say plainly why an import failed: a grading kernel has only the packages a student is meant to use."""

    def plain(text: str) -> str:
        return _MISSING_MODULE.sub(lambda m: f"ModuleNotFoundError: `{m.group(1)}` is not "
                                             f"available while {assignment} is graded", text)

    result["errors"] = [plain(e) for e in result["errors"]]
    for cell in result.get("cells", []):
        cell["message"] = plain(cell["message"])
    for entry in result["exercises"]:
        entry["feedback"] = plain(entry["feedback"])
        for case in entry.get("cases", []):
            if "detail" in case:
                case["detail"] = plain(case["detail"])


def not_graded_result(student: str, suite: Suite, seed: int, message: str,
                      notes: list[str] = (), path: Path | None = None) -> dict:
    """The result of a submission the grader failed to grade: no score, a clear reason."""
    return {"student": student, "assignment": suite.assignment, "score": 0.0,
            "max_score": suite.max_score, "seed": int(seed), "graded": False,
            "errors": [*notes, message], "notebook": path.name if path else None,
            "isolation": None, "cells": [],
            "exercises": [{"id": e.name, "score": 0.0, "max_score": float(e.points),
                           "status": "error", "feedback": "not graded (grader error)",
                           "flags": []} for e in suite.exercises]}


def _runner(cells, limits: Limits, setup: dict | None, overlays=(), deadline: float = float("inf")) -> Runner:
    setup = setup or {}
    return Runner(cells, limits, overlays=(*overlays, *setup.get("overlays", ())),
                  python_path=tuple(setup.get("python_path", ())), environment=setup.get("environment"),
                  deadline=deadline)


def _run_and_judge(cells, analysis, suite: Suite, seed: int, limits: Limits, result: dict,
                   overlays=(), deadline: float = float("inf"), strict_kernel: dict | None = None,
                   kernel: dict | None = None, allowing_kernel: dict | None = None) -> list:
    runner = _runner(cells, limits, kernel, overlays, deadline)
    if allowing_kernel is not None:
        # the exercises that may use reference functions run in a kernel of their own, where those are
        # available; every other exercise runs where no exercise of the assignment and no allowed function is
        second = {ex.name for ex in suite.exercises if ex.allowed_reference}
        strict_runner = _runner(cells, limits, allowing_kernel, overlays, deadline)
    else:
        # the notebook runs a second time, with every exercise sealed, for the exercises another one allows
        second = set(allowed_exercises(suite)) if strict_kernel is not None else set()
        strict_runner = _runner(cells, limits, strict_kernel, (), deadline)
    entries = []
    try:
        runner.ensure()
        result["isolation"] = runner.isolation
        for exercise in suite.exercises:
            definition = analysis.definitions.get(exercise.name)
            data = exercise_data(exercise, suite, seed)
            cases = [d.case for d in data.cases]
            records = call_in_kernel(strict_runner if exercise.name in second else runner, exercise, cases)
            if records == "missing":
                entries.append(exercise_result(exercise, None, False, False))
                continue
            judged = judge_records(data, records)
            static = (definition is not None
                      and calls_own_reference(definition, analysis.reference_aliases))
            own = any(r.get("called_reference") for r in records)
            message = sealed_call(records)
            sealed = sealed_name(message)
            entries.append(exercise_result(exercise, judged, static or own or sealed is not None, True,
                                           None if static or own else sealed,
                                           "is not available" if "is not available" in (message or "") else ""))
    finally:
        result["isolation"] = runner.isolation
        runner.close()
        strict_runner.close()
    if allowing_kernel is not None and strict_runner.starts:
        # a demo that ran in the kernel with the allowed functions did run while grading
        for index in [i for i in runner.problems if i not in strict_runner.problems]:
            del runner.problems[index]
    for index, message in analysis.syntax_errors.items():
        runner.problems.setdefault(index, ("error", f"cell {index} has a syntax error, {message}"))
    sealed = sealed_cells(runner.problems, dict(cells), suite.assignment)
    for index in sorted(runner.problems):
        kind, message = runner.problems[index]
        kind = "sealed" if index in sealed else kind
        result["cells"].append({"cell": index, "status": kind, "message": message})
        if kind != "sealed":
            result["errors"].append(message)
    if sealed:
        names = ", ".join(f"artanim_ref.{n}" for n in sorted(set(sealed.values()) - {""}))
        several = len(sealed) > 1
        result["notes"].append(
            f"cell{'s' if several else ''} {', '.join(map(str, sorted(sealed)))} could not run while grading: "
            f"{'they use' if several else 'it uses'} reference functions sealed while {suite.assignment} is "
            f"graded ({names}), or what such a cell defines; the score does not depend on "
            f"{'them' if several else 'it'}")
    if runner.remaining() <= 0:
        result["errors"].append(f"grading stopped at the submission's deadline "
                                f"({limits.submission_timeout:g} s)")
    elif runner.starts >= MAX_KERNEL_STARTS and runner.kernel is None:
        result["errors"].append("the kernel kept dying; grading stopped early")
    return entries
