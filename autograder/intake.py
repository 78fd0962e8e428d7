"""Reading a submitted notebook without trusting it: parsed in a subprocess under memory and time limits.

Parsing JSON costs many times the file's size in memory (a notebook of large
outputs: about :data:`MEMORY_PER_MIB` bytes per MiB of file, measured by
``benchmarks/bench_intake.py``), and a notebook is the student's input. So
:func:`read_code_cells` does it in a child Python (``-I -S``, standard
library only) whose address space is capped at :data:`PARSE_MEMORY_BYTES`
and CPU time at :data:`PARSE_SECONDS`: a notebook that does not fit is
refused with a message, and never costs the grader's own process (nor the
other students' grading) the memory. The child returns only the code cells'
sources (at most :data:`MAX_CODE_BYTES` in all); outputs and attachments
never reach the grader.

:data:`MAX_NOTEBOOK_BYTES`, the largest file read at all, is set from the
measurement so that any notebook under it parses within the child's limit.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

PARSE_MEMORY_BYTES = 1024 * 2**20
"""Address space of the parsing child (the interpreter itself takes about 30 MiB of it)."""

MEMORY_PER_MIB = 16 * 2**20
"""Memory the parsing child needs per MiB of notebook: twice the worst that ``benchmarks/bench_intake.py``
measured (about 7 MiB per MiB for a notebook of many small outputs)."""

MAX_NOTEBOOK_BYTES = 32 * 2**20
"""Largest notebook file read; larger ones are refused before reading (32 MiB x 16 MiB per MiB, plus the
interpreter, fits in the child's 1 GiB)."""

MAX_CODE_BYTES = 8 * 2**20
"""Most bytes of code (all code cells together) taken from one notebook."""

PARSE_SECONDS = 60
"""CPU seconds the parsing child may use."""

_CHILD = r'''
import json, resource, sys

path, max_bytes, max_code, memory, seconds = sys.argv[1], *map(int, sys.argv[2:6])
resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
resource.setrlimit(resource.RLIMIT_CPU, (seconds, seconds))
resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
name = path.rsplit("/", 1)[-1]

def done(value):
    sys.stdout.write(json.dumps(value))
    sys.exit(0)

import os, stat
try:
    fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        done({"error": "unreadable", "why": "not a regular file", "errno": 0})
    with open(fd, "rb") as fh:
        raw = fh.read(max_bytes + 1)
except OSError as exc:
    done({"error": "unreadable", "why": exc.strerror or str(exc), "errno": exc.errno})
if len(raw) > max_bytes:
    done({"error": "too large"})
try:
    data = json.loads(raw.decode("utf-8"))
except (UnicodeDecodeError, ValueError, RecursionError) as exc:
    done({"error": "not json", "why": str(exc)[:200]})
del raw
if not isinstance(data, dict) or ("cells" not in data and "worksheets" not in data):
    done({"error": "no cells"})
version = data.get("nbformat")
if not isinstance(version, int) or not 3 <= version <= 4:
    done({"error": "version", "version": repr(version)[:40]})
if version == 3:
    sheets = data.get("worksheets") or [{}]
    cells = sheets[0].get("cells", []) if isinstance(sheets, list) and isinstance(sheets[0], dict) else []
    key = "input"
else:
    cells, key = data.get("cells", []), "source"
if not isinstance(cells, list):
    done({"error": "no cells"})
found, headings, total = [], [], 0
for index, cell in enumerate(cells):
    if not isinstance(cell, dict):
        continue
    kind = cell.get("cell_type")
    source = cell.get(key if kind == "code" else "source", "")
    if isinstance(source, list):
        source = "".join(str(s) for s in source)
    source = str(source)
    if kind == "markdown":
        marked = [line[:200] for line in source.splitlines() if line.lstrip().startswith("#")][-5:]
        if marked:
            headings.append([index, "\n".join(marked)])
        continue
    if kind != "code":
        continue
    total += len(source.encode("utf-8", "surrogatepass"))
    if total > max_code:
        done({"error": "too much code"})
    found.append([index, source])
done({"cells": found, "headings": headings})
'''


class IntakeError(ValueError):
    """The notebook cannot be taken in; the message says why (and what to do) in the student's words."""


def read_outline(path: Path) -> tuple[list[tuple[int, str]], dict[int, str]]:
    """The code cells (as :func:`read_code_cells`) and, per Markdown cell, its heading lines (``#`` lines)."""
    answer = _read(Path(path))
    return ([(int(i), str(s)) for i, s in answer["cells"]],
            {int(i): str(text) for i, text in answer.get("headings", [])})


def read_code_cells(path: Path) -> list[tuple[int, str]]:
    """``(cell index, source)`` of the notebook's code cells, in order; :class:`IntakeError` if it cannot be read.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = (folder / "a.ipynb").write_text('{"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": ['
    ...     '{"cell_type": "markdown", "source": "# 1", "metadata": {}},'
    ...     '{"cell_type": "code", "source": ["x = 1\\n", "y = 2"], "metadata": {}, "outputs": []}]}')
    >>> read_code_cells(folder / "a.ipynb")
    [(1, 'x = 1\ny = 2')]
    """
    return read_outline(path)[0]


def _read(path: Path) -> dict:
    path = Path(path)
    try:
        # the child sets its own limits first thing (no preexec_fn: a fork of a large grader costs more than the
        # parse), before it reads a byte of the notebook
        run = subprocess.run([os.path.realpath(sys.executable), "-I", "-S", "-c", _CHILD, str(path),
                              str(MAX_NOTEBOOK_BYTES), str(MAX_CODE_BYTES), str(PARSE_MEMORY_BYTES),
                              str(PARSE_SECONDS)],
                             capture_output=True, timeout=PARSE_SECONDS * 2,
                             env={"PATH": "/usr/bin:/bin", "LC_ALL": "C.UTF-8"})
    except subprocess.TimeoutExpired as exc:
        raise IntakeError(f"{path.name} took too long to read; clear its outputs and hand it in again") from exc
    try:
        answer = json.loads(run.stdout.decode("utf-8", "replace")) if run.returncode == 0 else None
    except ValueError:
        answer = None
    if answer is None:  # killed by its limits (MemoryError, SIGXCPU) or otherwise broken
        raise IntakeError(f"{path.name} could not be read within {PARSE_MEMORY_BYTES >> 20} MiB and "
                          f"{PARSE_SECONDS} s; clear its outputs and hand it in again")
    if "cells" in answer:
        return answer
    error = answer.get("error")
    if error == "unreadable":
        why = answer.get("why", "")
        if answer.get("errno") == 40:  # ELOOP: O_NOFOLLOW on a symbolic link
            why = "it is a symbolic link (only regular files are graded)"
        raise IntakeError(f"cannot read {path.name}: {why}")
    if error == "too large":
        raise IntakeError(f"{path.name} is larger than {MAX_NOTEBOOK_BYTES // 2**20} MiB; "
                          "clear its outputs and hand it in again")
    if error == "not json":
        raise IntakeError(f"{path.name} is not a notebook: invalid JSON ({answer.get('why', '')})")
    if error == "no cells":
        raise IntakeError(f"{path.name} is not a notebook: no cells")
    if error == "version":
        raise IntakeError(f"{path.name} has nbformat version {answer.get('version')}; "
                          "only versions 3 and 4 can be read (save it again from Jupyter)")
    if error == "too much code":
        raise IntakeError(f"{path.name} has more than {MAX_CODE_BYTES >> 20} MiB of code; hand in your notebook "
                          "without generated code")
    raise IntakeError(f"{path.name} could not be read ({error})")
