"""Gradescope: ``results.json`` in Gradescope's format, and the autograder bundle.

Format (Gradescope autograder specification): top-level ``score``,
``output``, ``visibility``, ``stdout_visibility``, ``extra_data`` and
``tests``, each test with ``name``, ``score``, ``max_score``, ``status``
(``"passed"``/``"failed"``) and ``output``.

The bundle (``autograder.zip``) holds this project's source, ``setup.sh``
(installs it) and ``run_autograder`` (grades ``/autograder/submission`` into
``/autograder/results/results.json``). The root ``/autograder`` can be moved
with ``ARTANIM_AUTOGRADER_ROOT`` and the interpreter chosen with
``ARTANIM_PYTHON``, so the bundle can be tried in a temporary folder.
"""

from __future__ import annotations

import shlex
import zipfile
from pathlib import Path

from autograder.feedback import markdown

ROOT_ENV = "ARTANIM_AUTOGRADER_ROOT"


def results_json(result: dict) -> dict:
    """Gradescope's results.json for one result.json dictionary."""
    tests = []
    for ex in result["exercises"]:
        lines = [ex["feedback"]]
        for case in ex.get("cases", []):
            text = f"case {case['case']} ({case['outcome']}): input {case['input']}"
            if "expected" in case:
                text += f"; expected {case['expected']}; received {case['received']}"
            if "detail" in case:
                text += f"; {case['detail']}"
            if "hint" in case:
                text += f". Hint: {case['hint']}"
            lines.append(text)
        tests.append({"name": ex["id"], "score": ex["score"], "max_score": ex["max_score"],
                      "status": "passed" if ex["status"] == "passed" else "failed",
                      "output": "\n".join(lines)[:5000], "visibility": "visible"})
    output = "\n".join(result.get("errors", [])[:20])
    return {"score": result["score"], "output": output or f"Score {result['score']:g} / "
            f"{result['max_score']:g}", "visibility": "visible", "stdout_visibility": "hidden",
            "extra_data": {"seed": result["seed"], "assignment": result["assignment"]},
            "tests": tests}


SETUP_SH = """#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder image.
set -euo pipefail
ROOT="${ARTANIM_AUTOGRADER_ROOT:-/autograder}"
PYTHON="${ARTANIM_PYTHON:-python3}"
"$PYTHON" -m pip install --quiet "$ROOT/source"
"""

RUN_AUTOGRADER = """#!/usr/bin/env bash
# Gradescope runs this for every submission; it must leave results/results.json.
set -uo pipefail
ROOT="${{ARTANIM_AUTOGRADER_ROOT:-/autograder}}"
PYTHON="${{ARTANIM_PYTHON:-python3}}"
OUT="$ROOT/results/artanim"
mkdir -p "$ROOT/results"
"$PYTHON" -m autograder grade "$ROOT/submission" --assignment {assignment} --out "$OUT" --force --quiet
if [ -f "$OUT/submission/results.json" ]; then
    cp "$OUT/submission/results.json" "$ROOT/results/results.json"
else
    printf '%s\\n' '{{"score": 0, "output": "The autograder could not run; please tell your instructor."}}' \\
        > "$ROOT/results/results.json"
fi
"""


def build_bundle(assignment: str, output: Path, project_root: Path) -> Path:
    """Write the Gradescope zip for ``assignment``; returns its path."""
    output.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(output, "w", zipfile.ZIP_DEFLATED) as zf:
        _add_script(zf, "setup.sh", SETUP_SH)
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
