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
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from autograder.analysis import Analysis, analyze, calls_own_reference, exercise_functions_used
from autograder.cells import cell_labels_from, demo_note, label_of
from autograder.exercise import Case, Exercise
from autograder.files import text_safe
from autograder.intake import IntakeError, read_outline
from autograder.kernel_env import call_helper_source
from autograder.ran_code import compared_code, ran_definitions
from autograder.sandbox import ExecOutcome, Kernel, KernelStartError, Limits, SandboxUnavailable
from autograder.seal import allowed_exercises, sealed_call, sealed_cells, sealed_name, sealed_names
from autograder.similarity import FLAG_COPIED, mark_copies, wrong_answer_digests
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
CALL_GRACE_SECONDS = 1.0
"""How long past its limit a call may run before the grader interrupts the kernel. The call is a
timeout either way: the limit is kept by the grader's clock, from sending the call to its answer."""


class SubmissionError(Exception):
    """The submission as a whole cannot be graded (the message says why)."""


class NotGraded(Exception):
    """The grader could not grade this submission (its kernel would not start)."""


# -- loading ---------------------------------------------------------------
def load_code_cells(path: Path) -> tuple[list[tuple[int, str]], dict[int, str]]:
    """The code cells of a submitted notebook (parsed in a child process under memory and time limits,
    :func:`autograder.intake.read_outline`; lone surrogates as U+FFFD) and their labels
    (:func:`autograder.cells.cell_labels_from`); :class:`SubmissionError` with a clear message when it cannot be."""
    try:
        code, headings = read_outline(path)
    except IntakeError as exc:
        raise SubmissionError(str(exc)) from exc
    code = [(index, text_safe(source)) for index, source in code]
    return code, cell_labels_from(code, {i: text_safe(h) for i, h in headings.items()})


def other_assignment(defined: set[str], suite: Suite, analysis_complete: bool = True) -> str | None:
    """Name of another assignment the notebook seems to belong to, if any.

    Never said when some cell could not be analysed: its definitions are unknown.
    """
    if defined & {e.name for e in suite.exercises} or not analysis_complete:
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
get_ipython().InteractiveTB.set_mode("Minimal")
"""
"""Run before the student's cells: ``%matplotlib widget`` would render every
figure for a browser nobody watches; under Agg figures are built, not drawn.
Tracebacks are minimal: the grader reads only an error's name and message, and
IPython's verbose traceback of a demo cell that meets a sealed function costs
more than running the cell (it parses the source of every frame)."""


@dataclass
class Runner:
    """The student's notebook running in a kernel, restarted without bad cells when needed."""

    cells: list[tuple[int, str]]
    limits: Limits
    labels: dict = field(default_factory=dict)
    """Cell index -> how a reader finds the cell (:func:`autograder.cells.cell_labels`)."""
    overlays: tuple = ()
    """Read-only ``(host_path, path_in_kernel)`` overlays of every kernel (see :class:`Kernel`)."""
    python_path: tuple = ()
    """Folders every kernel's Python searches first (see :class:`Kernel`)."""
    environment: str | None = None
    """The kernel environment every kernel runs in (see :class:`Kernel`); ``None``: the grader's own."""
    helper: str | None = None
    """The compiled call helper every call loads (:data:`autograder.kernel_env.CALL_HELPER`, in a folder
    the kernel reads but cannot write); ``None``: its source is sent with each call."""
    deadline: float = float("inf")
    """``time.monotonic()`` after which no more student code is run."""
    kernel: Kernel | None = None
    excluded: set = field(default_factory=set)
    problems: dict = field(default_factory=dict)
    starts: int = 0
    isolation: dict | None = None
    stray_processes: int = 0
    """Processes the student's code left running, stopped before calls (:meth:`Kernel.stop_strays`)."""
    launched: Kernel | None = None
    """A kernel :meth:`launch` started that no notebook ran in yet."""

    def remaining(self) -> float:
        return self.deadline - time.monotonic()

    def _new_kernel(self) -> Kernel:
        return Kernel(self.limits, overlays=self.overlays, python_path=self.python_path,
                      environment=self.environment)

    def launch(self) -> None:
        """Launch the first kernel now, without waiting: it boots while another kernel runs the notebook."""
        if self.launched is None and self.kernel is None and self.starts == 0:
            try:
                self.launched = self._new_kernel().launch()
            except Exception:  # SandboxUnavailable, a failed launch: the usual start says why
                self.launched = None

    def _start_kernel(self) -> Kernel:
        """Start a kernel, retrying when the start fails (a loaded machine); else :class:`NotGraded`."""
        errors = []
        for attempt in range(START_ATTEMPTS):
            launched, self.launched = self.launched, None
            try:
                kernel = (launched or self._new_kernel()).start()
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
                label = label_of(self.labels, index)
                if outcome.status == "error":
                    self.problems[index] = ("error", f"{label} raised {outcome.error}")
                    continue
                self.excluded.add(index)
                if outcome.status == "timeout":
                    self.problems[index] = ("timeout", f"{label} {outcome.error}")
                    if not outcome.hung:
                        continue
                else:
                    self.problems[index] = (
                        "died", f"{label} stopped the kernel ({outcome.error}); "
                                "the notebook was run again without it")
                kernel.shutdown()
                self.kernel = None
                break
            else:
                self.stop_strays()
        return self.kernel

    def stop_strays(self) -> None:
        """Stop the processes the student's code left beside the kernel, so that none runs during a call."""
        if self.kernel is not None:
            self.stray_processes += self.kernel.stop_strays()

    def replace(self) -> None:
        if self.kernel is not None:
            self.kernel.shutdown()
            self.kernel = None

    def close(self) -> None:
        self.replace()
        if self.launched is not None:
            self.launched.shutdown()
            self.launched = None


def _reference_code(exercise: Exercise) -> tuple[str, int]:
    try:
        fn = inspect.unwrap(exercise.oracle)
        return fn.__code__.co_filename, fn.__code__.co_firstlineno
    except AttributeError:
        return "", -1


CALL_PROMPT = "artanim-record "
"""What the kernel's call helper starts every prompt with (``PROMPT`` in ``autograder/_kernel.py``)."""


def _calls_code(exercise: Exercise, substitutes: dict[str, str], helper: str | None = None) -> str:
    """The code that runs the calls of one exercise in the kernel (the helper's ``serve``).

    The helper is loaded afresh into a new namespace, from the read-only
    compiled ``helper`` file, or else from its source sent with the code.
    """
    ref_file, ref_line = _reference_code(exercise)
    call = (f"__ns['serve'](globals(), {exercise.name!r}, {float(exercise.timeout)!r}, {ref_file!r}, "
            f"{ref_line!r})")
    if substitutes:
        call = f"__ns['with_reference'](globals(), {substitutes!r}, lambda: {call})"
    if helper is None:
        load = repr(call_helper_source())
    else:
        load = f"__import__('marshal').loads(__import__('builtins').open({helper!r}, 'rb').read())"
    return f"(lambda __ns: (__import__('builtins').exec({load}, __ns), {call}))({{}})"


def record_of(prompt: str, index: int) -> dict | None:
    """The record of case ``index`` that a prompt of the kernel's call helper carries, or ``None``.

    ``None`` for anything else: a prompt of the student's own ``input()``, a
    record of another case, text that is not a JSON object or is nested
    too deeply to read, or more than the helper ever sends.

    Examples
    --------
    >>> record_of('artanim-record {"i": 0, "status": "ok", "value": 1}', 0)
    {'i': 0, 'status': 'ok', 'value': 1}
    >>> record_of('artanim-record {"i": 0, "status": "ok", "value": 1}', 1) is None
    True
    >>> record_of("Your name? ", 0) is None
    True
    """
    if not prompt.startswith(CALL_PROMPT) or len(prompt) > len(CALL_PROMPT) + codec.MAX_BYTES:
        return None
    try:
        record = json.loads(prompt[len(CALL_PROMPT):])
    except (ValueError, RecursionError):
        return None
    if not isinstance(record, dict) or type(record.get("i")) is not int or record["i"] != index:
        return None
    return record


@dataclass
class Calls:
    """The grader's side of one exercise's calls: it answers the kernel's prompts (see ``autograder/_kernel.py``).

    Each reply sends one case; the prompt that brings its record ends the
    call, and its time is the grader's, from the reply to that prompt. The
    next case is sent only then, so no call can start before the one before
    it has answered. A prompt that is no record of the case sent (the
    student's own ``input()``, a record of another case) is answered with
    end of file and the call goes on, its deadline unchanged; a record the
    student's code forges for the case sent is judged as its answer and
    gains no time, since the next case is timed from the reply that sends
    it. The cases after a timeout, a missing function or the end of the
    execution are not sent.
    """

    cases: list[Case]
    limit: float
    remaining: Callable[[], float]
    records: list[dict] = field(default_factory=list)
    sent: float | None = None
    """``time.monotonic()`` when the case now running was sent (``None``: none was)."""
    done: bool = False

    def wait(self) -> float:
        """How long the kernel has to send its next prompt, from now."""
        if self.done:
            return max(min(CALL_GRACE_SECONDS, self.remaining()), 0.0)
        started = time.monotonic() if self.sent is None else self.sent
        return max(min(started + self.limit + CALL_GRACE_SECONDS - time.monotonic(), self.remaining()), 0.0)

    def respond(self, prompt: str) -> tuple[str, float]:
        """The reply to one prompt (a case, ``""`` for the end, end of file for a foreign prompt) and the wait."""
        now = time.monotonic()
        if self.done:
            return "\x04", self.wait()
        if self.sent is not None:
            index = len(self.records)
            record = record_of(prompt, index)
            if record is None:
                return "\x04", self.wait()
            if now - self.sent > self.limit:
                record = {k: record[k] for k in ("called_reference", "code") if k in record}
                record.update(status="timeout", error=f"took longer than {self.limit:g} s")
            self.records.append(record)
            if (record.get("status") == "timeout" or record.get("missing")
                    or len(self.records) == len(self.cases)):
                self.done = True
                return "", self.wait()
        index = len(self.records)
        if index == len(self.cases):  # an exercise without cases
            self.done = True
            return "", self.wait()
        case = self.cases[index]
        self.sent = time.monotonic()
        return f"{index} {codec.dumps([list(case.args), case.kwargs])}", self.wait()

    def finish(self, outcome: ExecOutcome, submission_timeout: float) -> list[dict] | str:
        """The records of the cases run (``"missing"`` when the kernel has no such function)."""
        records = list(self.records)
        if not self.done and len(records) < len(self.cases):
            elapsed = time.monotonic() - self.sent if self.sent is not None else 0.0
            if outcome.status == "died":
                records.append({"status": "error", "error": "the kernel died while calling it"})
            elif outcome.hung:
                records.append({"status": "timeout",
                                "error": f"took longer than {self.limit:g} s and could not be interrupted"})
            elif elapsed > self.limit:  # however the execution ended
                records.append({"status": "timeout", "error": f"took longer than {self.limit:g} s"})
            elif outcome.status == "timeout" or self.remaining() <= 0:
                records.append({"status": "timeout", "error": "not run to the end: the submission ran past its "
                                f"{submission_timeout:g} s deadline"})
            else:
                why = outcome.error if outcome.status == "error" else "it gave no answer"
                records.append({"status": "error", "error": f"the grader could not call it: {why}"})
        if records and records[-1].get("missing"):
            if len(records) == 1:
                return "missing"
            records[-1] = {"status": "error", "error": "the function was gone after the first calls"}
        return records


def call_in_kernel(runner: Runner, exercise: Exercise, cases: list[Case],
                   substitutes: dict[str, str] | None = None) -> list[dict] | str:
    """Call the student's function on every case inside the kernel, in one execution (see :class:`Calls`).

    Returns one record per case run (``status``, ``value``/``error``,
    ``called_reference``, ``code``) or ``"missing"`` when the kernel has no
    such function. The per-call limit is the grader's: a call whose record
    arrives more than ``exercise.timeout`` seconds after its case was sent is a
    timeout, whatever the student's code did to the kernel's own alarm; the
    cases after a timeout, or after a call that stopped the kernel, are not run. ``substitutes`` (``{student's name:
    artanim_ref name}``) are reference functions put in place of the student's
    own for these calls (see :func:`_rescore_on_reference`).
    """
    runner.stop_strays()  # those an earlier exercise's calls left
    kernel = runner.ensure()
    if kernel is None:
        if runner.remaining() <= 0:
            return [{"status": "timeout", "error": "not run: the submission ran past its "
                     f"{runner.limits.submission_timeout:g} s deadline"}] * len(cases)
        return [{"status": "error", "error": "the kernel could not be started"}] * len(cases)
    calls = Calls(cases, float(exercise.timeout), runner.remaining)
    outcome = kernel.converse(_calls_code(exercise, substitutes or {}, runner.helper), calls.respond, calls.wait())
    if outcome.status == "died" or outcome.hung:
        runner.replace()
    return calls.finish(outcome, runner.limits.submission_timeout)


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


KEPT_FLAGS = ("calls reference", FLAG_COPIED)
"""Flags that are not a misconception's name, kept when an exercise is a follow-on failure."""


def mark_follow_on(entries: list[dict], analysis: Analysis, on_reference: set[str] = frozenset()) -> None:
    """Put follow-on failures first in one submission's ``exercises[]`` entries.

    An exercise that is not passed and whose code uses the student's own
    exercise function that fails (or is not written), directly or through the
    student's helpers, gets the sentence "`quat_inv` uses your `quat_conj`,
    which fails its check: fix that one first." at the start of its feedback
    and ``"follow_on": [names]``; no misconception is named for it (neither
    hint nor flag), since the broken helper may be what made the answer look
    like a known mistake. The exercises in ``on_reference`` were graded with
    the reference's helpers in place of the student's (see
    :func:`_rescore_on_reference`): their failures are their own.
    """
    status = {e["id"]: e["status"] for e in entries}
    for entry in entries:
        if entry["status"] == "passed" or entry["id"] not in analysis.definitions or entry["id"] in on_reference:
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
        entry["flags"] = [f for f in entry["flags"] if f in KEPT_FLAGS]
        rest = entry["feedback"].split(_HINT_SEPARATOR)[0]
        entry["feedback"] = short_text(f"{sentence} {rest}".strip(), 600)


def missing_because_of_syntax(entries: list[dict], cells: list[tuple[int, str]], analysis: Analysis,
                              labels: dict[int, str]) -> None:
    """Say on a missing exercise that the cell defining it does not parse, with the line."""
    for entry in entries:
        if entry["status"] != "missing" or entry["id"] in analysis.definitions:
            continue
        pattern = re.compile(rf"^[ \t]*(async[ \t]+)?def[ \t]+{re.escape(entry['id'])}[ \t]*\(", re.M)
        where = [i for i, source in cells if i in analysis.syntax_errors and pattern.search(source)]
        if where:
            index = where[-1]
            entry["feedback"] = (f"no function named {entry['id']} could be defined: {label_of(labels, index)}, "
                                 f"which defines it, has a syntax error at {analysis.syntax_errors[index]}")


# -- no double loss ----------------------------------------------------------
def substitutable(suite: Suite, exercise: Exercise, strict: set[str], analysis: Analysis,
                  entries: dict[str, dict], available: set[str] | None = None) -> dict[str, str]:
    """The student's failing exercise functions that ``exercise`` uses and that its kernel can replace.

    A function can be replaced by the reference's when that reference is
    not sealed in the kernel that grades ``exercise`` (another exercise
    allows it, and ``exercise`` is not graded under the strict seal).
    Returns ``{name: name}`` (the student's name, the reference's), empty when
    any failing one cannot be replaced: then the exercise is graded on the
    student's own functions only. ``available``: the exercises whose reference
    the grading kernel of ``exercise`` has (deny-by-default kernels,
    :mod:`autograder.kernel_reference`); without it, those the ordinary seal
    leaves and ``strict`` the exercises graded under the strict seal.
    """
    if available is not None:
        unsealed = set(available)
    elif exercise.name in strict:
        return {}
    else:
        unsealed = {e.name for e in suite.exercises} - set(sealed_names(suite))
    used = exercise_functions_used(analysis, exercise.name, set(entries))
    failing = [n for n in used if entries[n]["status"] != "passed"]
    if not failing or not set(failing) <= unsealed:
        return {}
    return {name: name for name in failing}


def _rescore_on_reference(runner: Runner, exercise: Exercise, data: ExerciseData, entry: dict,
                          substitutes: dict[str, str], cases: list[Case]) -> dict:
    """``entry``, or the entry of the same function called with the reference's versions of its failing
    helpers when that scores higher (no double loss), with a sentence that says so."""
    records = call_in_kernel(runner, exercise, cases, substitutes)
    if records == "missing":
        return entry
    judged = judge_records(data, records)
    uses_reference = bool(sealed_call(records)) or any(r.get("called_reference") for r in records)
    better = exercise_result(exercise, judged, uses_reference, True)
    if better["score"] <= entry["score"]:
        return entry
    names = ", ".join(f"`{n}`" for n in substitutes)
    them = "it" if len(substitutes) == 1 else "them"
    better["feedback"] = short_text(
        f"graded with artanim_ref's {names} in place of yours, which fail{'s' if len(substitutes) == 1 else ''} "
        f"its check (fix {them} there; this exercise does not lose points for {them}): {better['feedback']}", 600)
    better["code"] = entry.get("code", [])
    better["wrong_answers"] = wrong_answer_digests(judged)
    return better


# -- the pipeline ----------------------------------------------------------
def grade_submission(path: Path | None, student: str, suite: Suite, seed: int,
                     limits: Limits | None = None, notes: list[str] | None = None,
                     overlays=(), strict_kernel: dict | None = None, problems: list[str] = (),
                     kernel: dict | None = None, allowing_kernel: dict | None = None) -> dict:
    """Grade one notebook file (``path=None``: the student handed in none).

    ``notes`` are remarks for the instructor (``result.json``'s ``notes``),
    ``problems`` problems of the submission found before grading (its
    ``errors``).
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
              "errors": list(problems), "notes": list(notes or []),
              "exercises": [], "notebook": path.name if path else None,
              "isolation": None, "cells": [], "static_analysis": "complete"}
    graded = False
    try:
        if path is None:
            raise SubmissionError("no notebook (.ipynb) was handed in")
        cells, labels = load_code_cells(path)
        analysis = analyze(cells)
        if analysis.skipped:
            result["static_analysis"] = "; ".join(
                f"skipped for {label_of(labels, i)}: {why}" for i, why in sorted(analysis.skipped.items()))
        other = other_assignment(set(analysis.definitions), suite, not analysis.skipped)
        if other is not None:
            raise SubmissionError(
                f"this notebook looks like assignment {other}, not {suite.assignment}: "
                f"it defines none of {', '.join(e.name for e in suite.exercises)}")
        result["exercises"], on_reference = _run_and_judge(
            cells, labels, analysis, suite, seed, limits, result, overlays, started + limits.submission_timeout,
            strict_kernel, kernel, allowing_kernel)
        if kernel is not None and kernel.get("environment"):
            _explain_missing_modules(result, suite.assignment)
        mark_follow_on(result["exercises"], analysis, on_reference)
        missing_because_of_syntax(result["exercises"], cells, analysis, labels)
        mark_copies(result)  # flag only: "copied from reference"
        graded = True
    except SubmissionError as exc:
        result["errors"].append(str(exc))
    except NotGraded as exc:
        return not_graded_result(student, suite, seed, f"not graded (grader error): {exc}",
                                 result["errors"], path, notes=result["notes"])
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
                      problems: list[str] = (), path: Path | None = None, notes: list[str] = ()) -> dict:
    """The result of a submission the grader failed to grade: no score, a clear reason."""
    return {"student": student, "assignment": suite.assignment, "score": 0.0,
            "max_score": suite.max_score, "seed": int(seed), "graded": False,
            "errors": [*problems, message], "notes": list(notes), "notebook": path.name if path else None,
            "isolation": None, "cells": [],
            "exercises": [{"id": e.name, "score": 0.0, "max_score": float(e.points),
                           "status": "error", "feedback": "not graded (grader error)",
                           "flags": []} for e in suite.exercises]}


def _ran_code(name: str, cells, analysis: Analysis, records: list[dict], result: dict) -> list[str]:
    """The code of the function(s) that ran for exercise ``name``, as the copy detector compares it."""
    locations = []
    for record in records:
        where = record.get("code")
        if isinstance(where, dict) and where not in locations:
            locations.append(where)
    ran = ran_definitions(name, cells, analysis.trees, locations)
    if locations and not ran.located and ran.nodes:
        result["notes"].append(f"copy check of {name}: the function that ran is not a definition in the notebook "
                               "as written (it was built while the notebook ran); every definition of that name "
                               "is compared instead")
    codes = []
    for node in ran.nodes:
        code = compared_code(node)
        if code is None:
            result["notes"].append(f"copy check of {name}: one definition is too long or too deeply nested to "
                                   "compare; it was left out")
        elif code not in codes:
            codes.append(code)
    return codes


def _runner(cells, limits: Limits, labels, setup: dict | None, overlays=(),
            deadline: float = float("inf")) -> Runner:
    setup = setup or {}
    return Runner(cells, limits, labels, overlays=(*overlays, *setup.get("overlays", ())),
                  python_path=tuple(setup.get("python_path", ())), environment=setup.get("environment"),
                  helper=setup.get("helper"), deadline=deadline)


def _run_and_judge(cells, labels, analysis, suite: Suite, seed: int, limits: Limits, result: dict,
                   overlays=(), deadline: float = float("inf"), strict_kernel: dict | None = None,
                   kernel: dict | None = None,
                   allowing_kernel: dict | None = None) -> tuple[list[dict], set[str]]:
    """The ``exercises[]`` entries, and the exercises graded with the reference's helpers in place of the
    student's failing ones (no double loss)."""
    runner = _runner(cells, limits, labels, kernel, overlays, deadline)
    withheld = None
    if allowing_kernel is not None:
        # the exercises that may use reference functions run in a kernel of their own, where those are
        # available; every other exercise runs where no exercise of the assignment and no allowed function is
        from autograder.kernel_reference import plan

        second = {ex.name for ex in suite.exercises if ex.allowed_reference}
        strict_runner = _runner(cells, limits, labels, allowing_kernel, overlays, deadline)
        withheld = {False: set(plan(suite.assignment)["sealed"]),
                    True: set(plan(suite.assignment, allowing=True)["sealed"])}
    else:
        # the notebook runs a second time, with every exercise sealed, for the exercises another one allows
        second = set(allowed_exercises(suite)) if strict_kernel is not None else set()
        strict_runner = _runner(cells, limits, labels, strict_kernel, (), deadline)
    entries: dict[str, dict] = {}
    graded = {}
    on_reference: set[str] = set()
    for index, why in analysis.skipped.items():  # the kernel's compiler fails on them as the parser did
        runner.excluded.add(index)
        runner.problems[index] = ("error", f"{label_of(labels, index)} could not run: its code is {why}")
    try:
        if second:
            strict_runner.launch()  # it boots while the first kernel runs the notebook
        runner.ensure()
        result["isolation"] = runner.isolation
        # a cell that ran to its limit (or stopped the kernel) in the first kernel is not run again
        strict_runner.excluded |= runner.excluded
        for exercise in suite.exercises:
            definition = analysis.definitions.get(exercise.name)
            data = exercise_data(exercise, suite, seed)
            cases = [d.case for d in data.cases]
            records = call_in_kernel(strict_runner if exercise.name in second else runner, exercise, cases)
            if records == "missing":
                entries[exercise.name] = exercise_result(exercise, None, False, False)
                continue
            judged = judge_records(data, records)
            static = (definition is not None
                      and calls_own_reference(definition, analysis.reference_aliases))
            own = any(r.get("called_reference") for r in records)
            message = sealed_call(records)
            sealed = sealed_name(message)
            entry = exercise_result(exercise, judged, static or own or sealed is not None, True,
                                    None if static or own else sealed,
                                    "is not available" if "is not available" in (message or "") else "")
            entry["code"] = _ran_code(exercise.name, cells, analysis, records, result)
            entry["wrong_answers"] = wrong_answer_digests(judged)
            entries[exercise.name] = entry
            graded[exercise.name] = (data, cases)
        for exercise in suite.exercises:
            entry = entries[exercise.name]
            if exercise.name not in graded or entry["status"] == "passed" or "calls reference" in entry["flags"]:
                continue
            in_second = exercise.name in second
            available = None if withheld is None else {e.name for e in suite.exercises} - withheld[in_second]
            substitutes = substitutable(suite, exercise, second, analysis, entries, available)
            if substitutes:
                data, cases = graded[exercise.name]
                grading = strict_runner if in_second and withheld is not None else runner
                entries[exercise.name] = _rescore_on_reference(grading, exercise, data, entry, substitutes, cases)
                if entries[exercise.name] is not entry:
                    on_reference.add(exercise.name)
    finally:
        result["isolation"] = runner.isolation
        runner.close()
        strict_runner.close()
    if allowing_kernel is not None and strict_runner.starts:
        # a demo that ran in the kernel with the allowed functions did run while grading
        for index in [i for i in runner.problems if i not in strict_runner.problems]:
            del runner.problems[index]
    for index, message in analysis.syntax_errors.items():  # said as the reader sees it, not as the kernel does
        runner.problems[index] = ("error", f"{label_of(labels, index)} has a syntax error at {message}")
    sources = dict(cells)
    sealed = sealed_cells(runner.problems, sources, suite.assignment)
    for index in sorted(runner.problems):
        kind, message = runner.problems[index]
        kind = "sealed" if index in sealed else kind
        result["cells"].append({"cell": index, "label": label_of(labels, index), "status": kind, "message": message})
        if kind != "sealed":
            result["errors"].append(message)
    if sealed:
        demos = "; ".join(demo_note(label_of(labels, i), sources.get(i, ""), sealed[i]) for i in sorted(sealed))
        result["notes"].append(
            f"demo cells that could not run while grading, because they use reference functions sealed while "
            f"{suite.assignment} is graded (the score does not depend on them): {demos}")
    strays = runner.stray_processes + strict_runner.stray_processes
    if strays:
        result["notes"].append(
            f"the notebook left {strays} process{'es' if strays > 1 else ''} running beside the kernel (started "
            "by its cells or by the calls of its functions); they were stopped before its functions were "
            "called, so that nothing else ran while the calls were timed")
    if runner.remaining() <= 0:
        result["errors"].append(f"grading stopped at the submission's deadline "
                                f"({limits.submission_timeout:g} s)")
    elif runner.starts >= MAX_KERNEL_STARTS and runner.kernel is None:
        result["errors"].append("the kernel kept dying; grading stopped early")
    return [entries[e.name] for e in suite.exercises], on_reference
