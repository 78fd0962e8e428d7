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
Ubuntu images refuse), readable by root only, and builds in
``/autograder/kernel`` what the grading kernels import
(:func:`autograder.kernel_env.grading_kernels`): a kernel environment with
the runtime packages only, and the grading libraries of the assignment
(``artanim_ref`` sealed and allow-listed, the student side of the
autograder).
``run_autograder`` grades ``/autograder/submission`` as root; the grader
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

from autograder.feedback import markdown

ROOT_ENV = "ARTANIM_AUTOGRADER_ROOT"
VISIBILITIES = ("hidden", "after_due_date", "after_published", "visible")


def _md_text(text: str) -> str:
    """Student-controlled text as Markdown that renders literally (no headings, tables, HTML)."""
    text = str(text).replace("\r", " ")
    return re.sub(r"([\\`*_{}\[\]()#+\-.!|<>~])", r"\\\1", text).replace("\n", "  \n")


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
    sections = [(title, list(result.get(key, []))[:20])
                for title, key in (("Notes", "notes"), ("Problems with the notebook", "errors"))]
    output = "\n\n".join(f"**{title}**\n\n" + "\n\n".join(_md_text(line) for line in lines)
                         for title, lines in sections if lines)
    return {"score": result["score"],
            "execution_time": int(round(float(result.get("duration_seconds", 0) or 0))),
            "output": output or f"Score {result['score']:g} / {result['max_score']:g}",
            "output_format": "md", "visibility": "visible", "stdout_visibility": "hidden",
            "extra_data": {"seed": result["seed"], "assignment": result["assignment"],
                           "isolation": result.get("isolation")},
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
"$ROOT/venv/bin/python" -m pip install --quiet --disable-pip-version-check "$ROOT/source[grade]"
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

RUN_AUTOGRADER = """#!/usr/bin/env bash
# Gradescope runs this for every submission; it must leave results/results.json.
set -uo pipefail
umask 077
ROOT="${{ARTANIM_AUTOGRADER_ROOT:-/autograder}}"
PYTHON="${{ARTANIM_PYTHON:-$ROOT/venv/bin/python}}"
export ARTANIM_KERNEL_CACHE="$ROOT/kernel"
mkdir -p "$ROOT/results"
chmod 700 "$ROOT/results"
OUT="$ROOT/results/artanim"
WORK="$(mktemp -d "$ROOT/results/submission.XXXXXX")"
cp -R "$ROOT/submission" "$WORK/submission" 2>/dev/null || mkdir -p "$WORK/submission"
"$PYTHON" -m autograder grade "$WORK/submission" --assignment {assignment} --out "$OUT" --force --quiet \\
    --single-student-uid \\
    2> "$ROOT/results/grader.log"
STATUS=$?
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


def build_bundle(assignment: str, output: Path, project_root: Path) -> Path:
    """Write the Gradescope zip for ``assignment``; returns its path."""
    output.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(output, "w", zipfile.ZIP_DEFLATED) as zf:
        _add_script(zf, "setup.sh", SETUP_SH.format(assignment=shlex.quote(assignment)))
        _add_script(zf, "run_autograder", RUN_AUTOGRADER.format(assignment=shlex.quote(assignment)))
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
