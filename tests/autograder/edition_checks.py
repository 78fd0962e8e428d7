"""``python edition_checks.py SOLUTION_NOTEBOOK COURSE_CASES_FILE``: what ``check()`` says, as JSON.

Run in the full course and in a class handout (see ``handout_tools.handout_python``), it prints the
check tables of

- ``solutions``: every solution function of the notebook (its imports and definitions run, no demo), in
  notebook order, so a later exercise may use an earlier one as a student's notebook does;
- ``mistakes``: for every misconception of every function exercise, a student function that returns that
  misconception's answers (read from the full course's stored cases, ``COURSE_CASES_FILE``), so that both
  editions judge the very same wrong answers;
- ``predictions``: each prediction answered with its first choice (or 0.0), and with an answer that is
  not one of the choices.
"""

from __future__ import annotations

import ast
import contextlib
import io
import json
import sys
from pathlib import Path

import numpy as np

from autograder import check
from autograder.student import stored
from autograder.student.check import _definitions as notebook_definitions


def _definitions(path: Path) -> list[str]:
    """The notebook's imports and definitions as code, without the suites' imports (a handout has none)."""
    return [ast.unparse(node) for node in notebook_definitions(path)
            if not (isinstance(node, ast.ImportFrom) and (node.module or "").startswith("autograder.suites"))]


def _same(a, b) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.shape == b.shape and (
            np.array_equal(a, b, equal_nan=a.dtype.kind == "f"))
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if hasattr(a, "to_dict") and hasattr(b, "to_dict"):
        return _same(a.to_dict(), b.to_dict())
    return type(a) is type(b) and a == b


def replay(name: str, cases, index: int):
    """A student function called ``name`` that gives misconception ``index``'s stored answer for each case."""

    def fn(*args, **kwargs):
        for data in cases:
            if _same(tuple(data.case.args), args) and _same(dict(data.case.kwargs), kwargs):
                answer = data.wrong[index]
                if answer.error is not None:
                    raise RuntimeError(answer.error)
                return answer.value
        raise RuntimeError("a call the stored cases do not have")

    fn.__name__ = fn.__qualname__ = name
    return fn


def _text(fn) -> str:
    with contextlib.redirect_stdout(io.StringIO()):
        return check(fn).text()


def main(solution: Path, course_cases: Path) -> dict:
    assignment, course = stored.read_assignment(course_cases)
    namespace: dict = {"__name__": "__main__"}
    for source in _definitions(solution):
        exec(compile(source, str(solution), "exec"), namespace)
    out = {"solutions": {}, "mistakes": {}, "predictions": {}}
    for exercise in course:
        if exercise.kind == "prediction":
            first = exercise.compare.spec.get("choices") or [0.0]
            answers = {"first choice": first[0], "not a choice": "no such choice"}
            for label, answer in answers.items():
                def predict(answer=answer):
                    return answer
                predict.__name__ = exercise.name
                out["predictions"][f"{exercise.name}/{label}"] = _text(predict)
            continue
        out["solutions"][exercise.name] = _text(namespace[exercise.name])
    for exercise in course:
        if exercise.kind != "function":
            continue
        for index, mistake in enumerate(exercise.misconceptions):
            out["mistakes"][f"{exercise.name}/{mistake.name}"] = _text(replay(exercise.name, exercise.cases, index))
    return out


if __name__ == "__main__":
    print("@@JSON@@" + json.dumps(main(Path(sys.argv[1]), Path(sys.argv[2]))))
