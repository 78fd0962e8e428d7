"""Gradescope: ``results.json`` in Gradescope's format, and the autograder bundle.

Format (Gradescope autograder specification): top-level ``score``,
``execution_time``, ``output`` (``output_format`` ``"md"``), ``visibility``,
``stdout_visibility``, ``extra_data`` and ``tests``; each test has ``name``,
``score``, ``max_score``, ``status`` (``"passed"``/``"failed"``), ``output``
(Markdown), ``output_format``, ``tags`` (the exercise's flags, e.g. ``calls
reference``) and ``visibility`` (the exercise's, set in its suite, e.g.
``"after_due_date"``). A run that could not grade adds a visible failing
test that says why, so a student never sees a bare 0.

The bundle (``autograder.zip``) holds this project's source, ``setup.sh``
and ``run_autograder``. ``setup.sh`` works on a bare image with only
``python3``: it installs ``python3-venv`` and ``python3-pip`` with apt when
they are missing (as Gradescope's own samples do), installs the project into
a virtual environment ``/autograder/venv`` (no system-wide pip, which newer
Ubuntu images refuse) with the versions pinned in
``autograder/gradescope-constraints.txt`` (:mod:`autograder.lock`), so a term's
images hold the same packages whenever they are built; the environment is
readable by root only. It then builds in ``/autograder/kernel`` what the
grading kernels import (:func:`autograder.kernel_env.grading_kernels`): a
kernel environment with the runtime packages only, and the grading libraries
of the assignment (``artanim_ref`` sealed and allow-listed, the student side
of the autograder).
``run_autograder`` grades ``/autograder/submission`` as root, with the class
seed (the course secret travels in the bundle, root-only) and a deadline
below Gradescope's limit (:data:`GRADESCOPE_TIMEOUT`, or ``limit``): grading
stops :data:`GRADING_MARGIN` seconds before it, and a grader still running
:data:`KILL_MARGIN` seconds before it is stopped, so a ``results.json`` is
always written; the grader
starts the student's kernel under bubblewrap (mode ``root-uid``) where the
container allows namespaces, and otherwise (``--single-student-uid``) as an
unprivileged uid without capabilities and without namespaces (one student
per container); in both, ``/autograder/results``, the submission
copy, the source and the grader's environment are root-only (mode 700), so the
kernel can read neither the reference nor the suites, nor write ``results.json``. The root
``/autograder`` can be moved with ``ARTANIM_AUTOGRADER_ROOT`` and the
interpreter chosen with ``ARTANIM_PYTHON``, so the bundle can be tried in a
temporary folder.
"""

from __future__ import annotations

import re
import shlex
import zipfile
from pathlib import Path

from autograder.feedback import graded_file, markdown

ROOT_ENV = "ARTANIM_AUTOGRADER_ROOT"
VISIBILITIES = ("hidden", "after_due_date", "after_published", "visible")


def _md_text(text: str) -> str:
    """Student-controlled text as Markdown that renders literally (no headings, tables, HTML)."""
    text = str(text).replace("\r", " ")
    return re.sub(r"([\\`*_{}\[\]()#+\-.!|<>~:])", r"\\\1", text).replace("\n", "  \n")


def _md_code(text: str) -> str:
    """``text`` in a fenced code block longer than any backtick run in it."""
    longest = max((len(m) for m in re.findall(r"`+", str(text))), default=0)
    fence = "`" * max(3, longest + 1)
    return f"{fence}\n{text}\n{fence}"


def _visibility(assignment: str, exercise: str) -> str:
    try:
        from autograder.suites import get_suite
        value = get_suite(assignment).exercise(exercise).visibility
    except (KeyError, AttributeError):
        return "visible"
    return value if value in VISIBILITIES else "visible"


def _test_output(ex: dict) -> str:
    lines = [_md_text(ex.get("feedback", ""))]
    for case in ex.get("cases", []):
        parts = [f"input {case['input']}"]
        if "expected" in case:
            parts += [f"expected {case['expected']}", f"received {case['received']}"]
        if "detail" in case:
            parts.append(str(case["detail"]))
        lines.append(f"**case {_md_text(case['case'])}** ({_md_text(case['outcome'])})\n\n"
                     + _md_code("\n".join(parts)))
        if "hint" in case:
            lines.append(f"Hint: {_md_text(case['hint'])}")
    return "\n\n".join(lines)[:8000]


def results_json(result: dict) -> dict:
    """Gradescope's results.json for one result.json dictionary."""
    tests = []
    for ex in result["exercises"]:
        tests.append({"name": ex["id"], "score": ex["score"], "max_score": ex["max_score"],
                      "status": "passed" if ex["status"] == "passed" else "failed",
                      "output": _test_output(ex), "output_format": "md",
                      "tags": list(ex.get("flags", [])),
                      "visibility": _visibility(result["assignment"], ex["id"])})
    errors = list(result.get("errors", []))[:20]
    graded = any(ex.get("cases_total") for ex in result["exercises"])
    if errors and not graded:
        tests.insert(0, {"name": "Grading problem", "score": 0.0, "max_score": 0.0, "status": "failed",
                         "output": "Your notebook could not be graded:\n\n" + _md_code("\n".join(errors)),
                         "output_format": "md", "tags": ["not graded"], "visibility": "visible"})
    output = "\n\n".join(_md_text(line) for line in [graded_file(result)] if line)
    if errors:
        output += "\n\n**Problems with the notebook**\n\n" + "\n\n".join(_md_text(line) for line in errors)
    return {"score": result["score"],
            "execution_time": int(round(float(result.get("duration_seconds", 0) or 0))),
            "output": output.strip() or f"Score {result['score']:g} / {result['max_score']:g}",
            "output_format": "md", "visibility": "visible", "stdout_visibility": "hidden",
            "extra_data": {"assignment": result["assignment"], "isolation": result.get("isolation")},
            "tests": tests}


SETUP_SH = """#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder image.
# It needs only python3: apt installs venv and pip when they are missing.
set -euo pipefail
ROOT="${{ARTANIM_AUTOGRADER_ROOT:-/autograder}}"
ASSIGNMENT={assignment}
NEEDED=""
python3 -c "import ensurepip, venv" >/dev/null 2>&1 || NEEDED="python3-venv python3-pip"
# bubblewrap gives the kernel namespaces where the container allows them (harmless where not)
command -v bwrap >/dev/null 2>&1 || NEEDED="$NEEDED bubblewrap"
if [ -n "$NEEDED" ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    apt-get install -y -q --no-install-recommends $NEEDED
fi
python3 -m venv "$ROOT/venv"
# the versions the course was tested with (autograder/gradescope-constraints.txt, `python -m autograder lock`)
"$ROOT/venv/bin/python" -m pip install --quiet --disable-pip-version-check \\
    -c "$ROOT/source/autograder/gradescope-constraints.txt" "$ROOT/source[grade]"
# the grading kernels run the system Python on a kernel environment of their own (the runtime packages only)
# and import a grading library per kernel (sealed artanim_ref, the student side of the autograder), built
# here once; the grader's environment, with the full reference and the suites, is readable by root only
rm -rf "$ROOT/kernel" "$ROOT/grader-lib" "$ROOT/sealed" "$ROOT/sealed-strict"
ARTANIM_KERNEL_CACHE="$ROOT/kernel" "$ROOT/venv/bin/python" - "$ASSIGNMENT" <<'PY'
import sys

from autograder.kernel_env import grading_kernels

grading_kernels(sys.argv[1])
PY
chmod 700 "$ROOT/venv" "$ROOT/source"
chmod -R a+rX "$ROOT/kernel"
chmod 755 "$ROOT"
"""

GRADESCOPE_TIMEOUT = 600
"""Gradescope's default limit for one run of ``run_autograder``, seconds (10 minutes; the assignment's
autograder settings can raise it, and ``--gradescope-timeout`` tells the bundle)."""
GRADING_MARGIN = 60
"""Seconds kept between the submission's grading deadline and Gradescope's limit (start, copy, write)."""
KILL_MARGIN = 20
"""Seconds before Gradescope's limit at which a grader still running is stopped and a results.json written."""

RUN_AUTOGRADER = """#!/usr/bin/env bash
# Gradescope runs this for every submission; it must leave results/results.json before its
# {limit} s limit: grading stops at {deadline} s, a grader still running at {kill} s is stopped.
set -uo pipefail
umask 077
ROOT="${{ARTANIM_AUTOGRADER_ROOT:-/autograder}}"
PYTHON="${{ARTANIM_PYTHON:-$ROOT/venv/bin/python}}"
export ARTANIM_KERNEL_CACHE="$ROOT/kernel"
# the course secret the class seed is derived from: every submission meets the same cases
if [ -f "$ROOT/source/course-secret" ]; then export ARTANIM_COURSE_SECRET_FILE="$ROOT/source/course-secret"; fi
mkdir -p "$ROOT/results"
chmod 700 "$ROOT/results"
OUT="$ROOT/results/artanim"
WORK="$(mktemp -d "$ROOT/results/submission.XXXXXX")"
cp -R "$ROOT/submission" "$WORK/submission" 2>/dev/null || mkdir -p "$WORK/submission"
timeout --signal=KILL {kill} \\
    "$PYTHON" -m autograder grade "$WORK/submission" --assignment {assignment} --out "$OUT" --force --quiet \\
    --single-student-uid --submission-timeout {deadline} \\
    2> "$ROOT/results/grader.log"
STATUS=$?
if [ "$STATUS" = 137 ]; then
    echo "stopped after {kill} s, before Gradescope's {limit} s limit" >> "$ROOT/results/grader.log"
fi
if [ -f "$OUT/submission/results.json" ]; then
    cp "$OUT/submission/results.json" "$ROOT/results/results.json"
else
    FALLBACK='{{"score": 0, "output": "The autograder could not run; please tell your instructor.",'
    FALLBACK="$FALLBACK"' "tests": [{{"name": "Grading problem", "score": 0, "max_score": 0,'
    FALLBACK="$FALLBACK"' "status": "failed", "output": "The autograder could not run.", "visibility": "visible"}}]}}'
    "$PYTHON" - "$ROOT/results/results.json" "$STATUS" "$ROOT/results/grader.log" <<'PY' || \\
        printf '%s\\n' "$FALLBACK" > "$ROOT/results/results.json"
import json, sys
path, status, log = sys.argv[1], sys.argv[2], sys.argv[3]
try:
    reason = open(log, errors="replace").read().strip().splitlines()[-1][-500:]
except (OSError, IndexError):
    reason = "no message"
text = (f"The autograder could not grade this submission (exit status {{status}}): {{reason}}. "
        "Please tell your instructor.")
json.dump({{"score": 0, "output": text, "visibility": "visible", "stdout_visibility": "hidden",
           "tests": [{{"name": "Grading problem", "score": 0, "max_score": 0, "status": "failed",
                      "output": text, "visibility": "visible"}}]}}, open(path, "w"))
PY
fi
rm -rf "$WORK"
exit 0
"""


def run_autograder_script(assignment: str, limit: float = GRADESCOPE_TIMEOUT) -> str:
    """The bundle's ``run_autograder`` for ``assignment`` under Gradescope's limit of ``limit`` seconds.

    Raises
    ------
    ValueError
        When ``limit`` leaves no time to grade (under ``GRADING_MARGIN`` + 60 s).
    """
    if not limit >= GRADING_MARGIN + 60:
        raise ValueError(f"a Gradescope timeout of {limit:g} s leaves no time to grade: give at least "
                         f"{GRADING_MARGIN + 60} s (Gradescope's default is {GRADESCOPE_TIMEOUT} s)")
    return RUN_AUTOGRADER.format(assignment=shlex.quote(assignment), limit=f"{limit:g}",
                                 deadline=f"{limit - GRADING_MARGIN:g}", kill=f"{limit - KILL_MARGIN:g}")


def build_bundle(assignment: str, output: Path, project_root: Path, secret_file=None,
                 limit: float = GRADESCOPE_TIMEOUT) -> Path:
    """Write the Gradescope zip for ``assignment``; returns its path.

    The course secret (:func:`autograder.seed.read_secret` of ``secret_file``)
    goes into the bundle as ``course-secret``, so every submission is graded
    with the class seed; ``setup.sh`` keeps it root-only with the rest of the
    source. ``limit`` is the assignment's Gradescope timeout in seconds.
    """
    from autograder.seed import read_secret

    secret = read_secret(secret_file)
    script = run_autograder_script(assignment, limit)
    output.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(output, "w", zipfile.ZIP_DEFLATED) as zf:
        _add_script(zf, "setup.sh", SETUP_SH.format(assignment=shlex.quote(assignment)))
        _add_script(zf, "run_autograder", script)
        if secret is not None:
            info = zipfile.ZipInfo("course-secret")
            info.external_attr = 0o600 << 16
            zf.writestr(info, secret + b"\n")
        for name in ("pyproject.toml", "README.md"):
            if (project_root / name).is_file():
                zf.write(project_root / name, name)
        for package in ("artanim_ref", "autograder"):
            for path in sorted((project_root / package).rglob("*")):
                if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
                    zf.write(path, str(path.relative_to(project_root)))
    return output


def _add_script(zf: zipfile.ZipFile, name: str, text: str) -> None:
    info = zipfile.ZipInfo(name)
    info.external_attr = 0o755 << 16
    info.compress_type = zipfile.ZIP_DEFLATED
    zf.writestr(info, text)


__all__ = ["ROOT_ENV", "build_bundle", "markdown", "results_json"]
