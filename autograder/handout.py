"""A class handout: what the students of a graded class receive for one assignment.

``python -m autograder handout 04_keyframes --out DIR`` writes a folder an
instructor can push to a class repository or a JupyterHub image as it is:

- ``notebooks/``: the student notebooks of every assignment up to and
  including this one (earlier ones, so that ``from_notebook`` and the demos
  that reuse the student's earlier functions keep working);
- ``artanim_ref/``: the reference without the exercise functions of this
  assignment and of every later one, nor the private helpers only they use
  (a copy written by :func:`autograder.seal.write_reference_copy`: each
  withheld function is a placeholder that holds none of its code, and runs
  the student's own function once ``check()`` passes it);
- ``autograder/``: the student side only (:mod:`autograder.student`), with
  the stored public cases of these assignments, in which a prediction has no
  answer (``check()`` only records it);
- ``docs/``, a student ``README.md``, a ``Makefile`` (``make lab``,
  ``make check``), a ``pyproject.toml`` with the runtime dependencies only,
  the licence, and ``handout.json`` (what the folder is).

There are no solutions, no suites (their wrong variants are written on top of
the reference), no prediction answers, no grader, no tests and no history.
What a handout still shows a student is the expected answers of the public
cases.
"""

from __future__ import annotations

import json
import re
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

from autograder.files import write_atomic
from autograder.release import render
from autograder.seal import _definitions, _package_dir, write_reference_copy
from autograder.store import course_suites, write_cases
from autograder.suites import Suite

MARKER = "handout.json"
"""The file that marks a folder as a handout (a later build may replace such a folder)."""

RUNTIME_LEFT_OUT = {"nbformat", "nbclient"}
"""Runtime dependencies of the course that only the grader and the release step use."""


class HandoutError(ValueError):
    """The handout cannot be written (the message says why and what to do)."""


@dataclass
class HandoutReport:
    folder: Path
    assignment: str
    notebooks: list[str]
    withheld: list[str]
    seconds: float
    bytes: int


def _course(assignment: str) -> tuple[list[Suite], list[Suite]]:
    """The course's suites up to and including ``assignment``, and those after it."""
    suites = course_suites()
    names = [s.assignment for s in suites]
    if assignment not in names:
        raise HandoutError(f"no course assignment {assignment!r} (the assignments are: {', '.join(names)})")
    cut = names.index(assignment) + 1
    return suites[:cut], suites[cut:]


def withheld_functions(assignment: str) -> dict[str, str]:
    """The reference functions a handout of ``assignment`` withholds, with the sentence each raises.

    Examples
    --------
    >>> reasons = withheld_functions("03_quaternions")
    >>> "slerp" in reasons, "euler_to_matrix" in reasons, "squad" in reasons
    (True, False, True)
    >>> reasons["slerp"]  # doctest: +NORMALIZE_WHITESPACE
    'artanim_ref.slerp is not in this class handout: it is an exercise of 03_quaternions;
     once check(slerp) passes in your notebook, artanim_ref.slerp runs your slerp'
    """
    now, later = _course(assignment)
    defined = _definitions(_package_dir())
    reasons = {}
    for suite in [now[-1], *later]:
        for ex in suite.exercises:
            if ex.kind != "function" or ex.name not in defined:
                continue
            text = f"artanim_ref.{ex.name} is not in this class handout: it is an exercise of {suite.assignment}"
            if suite.assignment == assignment:
                text += (f"; once check({ex.name}) passes in your notebook, artanim_ref.{ex.name} runs your "
                         f"{ex.name}")
            else:
                text += ", which comes later"
            reasons.setdefault(ex.name, text)
    return reasons


WRITTEN = ("notebooks", "artanim_ref", "autograder", "docs", "README.md", "Makefile", "pyproject.toml", "LICENSE",
           ".gitignore", MARKER)
"""What a handout consists of; a rebuild into an earlier handout replaces these and keeps the rest (``.git``)."""


def _check_out(out: Path, project: Path, force: bool) -> None:
    out = out.resolve()
    if out == project.resolve() or project.resolve().is_relative_to(out):
        raise HandoutError(f"--out {out} would hold the course itself: choose a new folder")
    for name in ("solutions", "notebooks", "artanim_ref", "autograder", "tests", "docs"):
        if out.is_relative_to((project / name).resolve()):
            raise HandoutError(f"--out {out} is inside the course's {name}/: choose a folder outside it")
    if out.exists() and not out.is_dir():
        raise HandoutError(f"{out} is a file, not a folder: choose a new or empty folder")
    if out.is_dir() and any(out.iterdir()):
        if not (out / MARKER).is_file():
            raise HandoutError(f"{out} is not empty and is not an earlier handout (no {MARKER}): choose a new or "
                               "empty folder, so nothing in it is overwritten")
        if not force:
            earlier = json.loads((out / MARKER).read_text(encoding="utf-8")).get("assignment", "?")
            raise HandoutError(f"{out} holds the handout of {earlier}: pass --force to replace its files "
                               f"({', '.join(WRITTEN)}); anything else in it, such as .git, is kept")


def _pyproject(project: Path, assignment: str) -> str:
    text = (project / "pyproject.toml").read_text(encoding="utf-8")
    block = re.search(r"^dependencies = \[(.*?)^\]", text, flags=re.MULTILINE | re.DOTALL)
    version = re.search(r'^version = "([^"]+)"', text, flags=re.MULTILINE)
    python = re.search(r'^requires-python = "([^"]+)"', text, flags=re.MULTILINE)
    if block is None or version is None:
        raise HandoutError(f"{project / 'pyproject.toml'} has no [project] dependencies or version")
    deps = [d for d in re.findall(r'"([^"]+)"', block.group(1))
            if re.split(r"[<>=!~ \[]", d, maxsplit=1)[0] not in RUNTIME_LEFT_OUT]
    meta = {"version": version.group(1), "requires-python": python.group(1) if python else ">=3.10"}
    lines = "\n".join(f'    "{d}",' for d in deps)
    return f'''[build-system]
requires = ["setuptools>=77"]
build-backend = "setuptools.build_meta"

[project]
name = "artanim-handout"
version = "{meta["version"]}"
description = "A JupyterLab course in articulated animation: the class handout of {assignment}."
readme = "README.md"
requires-python = "{meta.get("requires-python", ">=3.10")}"
license = "MIT"
license-files = ["LICENSE"]
dependencies = [
{lines}
]

[tool.setuptools.packages.find]
include = ["artanim_ref*", "autograder*"]

[tool.setuptools.package-data]
artanim_ref = ["data/*.bvh", "data/README.md"]
autograder = ["student/cases/*.json"]
'''


MAKEFILE = """# Two commands:
#   make lab                        open the notebooks in JupyterLab (creates .venv on first use)
#   make check NB=03_quaternions    run a notebook from a fresh kernel, as the grader will, and print its checks
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PORT   ?= 8888
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root)

.PHONY: lab check help

help:
\t@echo "make lab                       start JupyterLab on the notebooks"
\t@echo "make check NB=<notebook name>  run that notebook from scratch and print each check"

$(STAMP): pyproject.toml
\t@$(BIN)/python -c "import sys" >/dev/null 2>&1 || { rm -rf $(VENV) && $(PYTHON) -m venv $(VENV); }
\t$(BIN)/python -m pip install --quiet --upgrade pip
\t$(BIN)/python -m pip install --quiet -e .
\t@touch $(STAMP)

lab: $(STAMP)
\t$(BIN)/jupyter lab --ServerApp.root_dir=. --ServerApp.port=$(PORT) $(ROOT_FLAG) \\
\t\t--ServerApp.default_url=/lab/tree/notebooks

check: $(STAMP)
\t@test -n "$(NB)" || { echo "usage: make check NB=03_quaternions"; exit 2; }
\t@mkdir -p .checked
\t$(BIN)/jupyter nbconvert --to notebook --execute --allow-errors --output-dir=.checked \\
\t\tnotebooks/$(basename $(notdir $(NB))).ipynb
\t@$(BIN)/python -m autograder.student.report .checked/$(basename $(notdir $(NB))).ipynb
"""

GITIGNORE = ".venv/\n__pycache__/\n*.egg-info/\n.ipynb_checkpoints/\n.checked/\nbuild/\n"


def _readme(assignment: str, notebooks: list[str], withheld: list[str]) -> str:
    last = notebooks[-1]
    earlier = (f"`{notebooks[0]}` to `{notebooks[-2]}`, whose deadlines have passed, and " if len(notebooks) > 1
               else "")
    return f"""# Articulated animation: class handout of {assignment}

This folder is the course as your class receives it for assignment `{assignment}`: the notebooks
{earlier}`{last}`, which you hand in.

## Start

```bash
make lab
```

The first time, this creates a virtual environment `.venv` with numpy, matplotlib, ipywidgets, ipympl and
JupyterLab ({INSTALL_TIME}); it needs only `python3` (3.10 or newer) and
`make`. Then JupyterLab opens on `notebooks/`: open `notebooks/{last}.ipynb`.

## Work and check

Each exercise is a function you write where the notebook says `raise NotImplementedError`. The cell after it,
`check(your_function)`, runs the public cases and shows a table: passed, or the first failing case with the input,
the expected and received values, where they differ, and, when your answer matches a known mistake, a hint that
names it. `hint(your_function)` shows the exercise's hint when you want it. A prediction (`predict_...`) is recorded
by its check cell (`answer recorded: ... — graded when you hand in`); its answer is not in this folder.

`artanim_ref` is the course's reference package without this assignment's exercises (and the later ones): a demo
cell that needs one of your functions starts with `%%needs name` and says "This cell uses your `name`: it runs once
`check(name)` passes"; once it passes, the demo runs on your function (run the cell again). Your functions may use
the reference functions the notebook allows; `check()` says when one would score 0 when graded ("calls
artanim_ref...: this scores 0 when graded").

Before you hand in, run the notebook once from a fresh kernel, as the grader will:

```bash
make check NB={last}
```

It prints every check of the notebook. The grader uses its own cases (other inputs than the public ones), so a
function that passes here may still fail a case there.

## Hand in

Hand in `notebooks/{last}.ipynb`, the notebook file only, the way your instructor says (an upload to Gradescope,
or the course's JupyterHub). Keep the function names as they are: the grader finds each exercise by its name.

## What is here

| path | what it is |
| --- | --- |
| `notebooks/` | {", ".join(f"`{n}`" for n in notebooks)} |
| `artanim_ref/` | the reference package; withheld: {", ".join(f"`{n}`" for n in withheld)} |
| `autograder/` | `check`, `hint` and what they need: the public cases of these notebooks |
| `docs/` | the conventions page (quaternions, rotations, Euler angles) and the grading page |

MIT licence (`LICENSE`); the motion capture in `artanim_ref/data/` has its own terms in its `README.md`.
"""


INSTALL_TIME = ("under a minute the first time: 43 s on 2 cores with an empty pip cache, 434 MB in .venv; "
                "later `make lab` installs nothing")
"""How long ``make lab`` takes to install the handout (``tests/autograder/test_handout.py`` measures it)."""


STUDENT_INIT = '''"""The check() side of the artanim autograder, as a class handout ships it.

Notebooks use :func:`check`, :func:`hint`, :func:`student_or_reference` and
:func:`from_notebook` (see :mod:`autograder.student`). The grader itself is
not part of a handout.
"""

from autograder.student import CheckResult, check, from_notebook, hint, student_or_reference

__all__ = ["CheckResult", "check", "from_notebook", "hint", "student_or_reference"]
'''


def write_student_side(dest: Path, assignment: str, init: str = STUDENT_INIT) -> Path:
    """Write ``dest/autograder``: the student side only, with the stored cases of the course's assignments up
    to ``assignment`` in the handout edition (no prediction answer). Returns ``dest/autograder``.

    ``assignment`` may also be a suite that is not the course's (an instructor's own): its cases come after
    those of the course's assignments that sort before it.
    """
    suites = course_suites()
    if assignment in [s.assignment for s in suites]:
        now, _ = _course(assignment)
    else:  # a suite of the instructor's own: the course's assignments before it, and it
        from autograder.suites import get_suite

        now = [s for s in suites if s.assignment < assignment] + [get_suite(assignment)]
    package = Path(dest) / "autograder"
    if package.exists():
        shutil.rmtree(package)
    student = package / "student"
    shutil.copytree(Path(__file__).with_name("student"), student,
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "cases"))
    (package / "__init__.py").write_text(init, encoding="utf-8")
    write_cases(student / "cases", now, edition="handout")
    return package


def _folder_bytes(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


def build_handout(assignment: str, out: Path, project: Path, force: bool = False) -> HandoutReport:
    """Write the class handout of ``assignment`` into ``out`` (see the module docstring).

    ``out`` must be new or empty, or, with ``force``, an earlier handout, whose
    files (:data:`WRITTEN`) are then replaced and everything else kept;
    anything else is refused with :class:`HandoutError`, and so is a folder
    inside the course.
    """
    started = time.monotonic()
    out, project = Path(out), Path(project)
    now, _ = _course(assignment)
    _check_out(out, project, force)
    staging = out.resolve().with_name(f".{out.resolve().name}.partial")
    if staging.exists():
        shutil.rmtree(staging)
    staging.mkdir(parents=True)
    try:
        notebooks = [s.assignment for s in now]
        for stem in notebooks:
            source = project / "solutions" / f"{stem}.ipynb"
            if not source.is_file():
                raise HandoutError(f"no solution notebook {source} for {stem}")
            write_atomic(staging / "notebooks" / f"{stem}.ipynb", render(source))
        reasons = withheld_functions(assignment)
        write_reference_copy(staging, reasons, delegate=True, title=f"the class handout of {assignment}",
                             assignment=assignment)
        write_student_side(staging, assignment)
        if (project / "docs").is_dir():
            shutil.copytree(project / "docs", staging / "docs", ignore=shutil.ignore_patterns(".*"))
        shutil.copy2(project / "LICENSE", staging / "LICENSE")
        withheld = sorted(reasons)
        (staging / "README.md").write_text(_readme(assignment, notebooks, withheld), encoding="utf-8")
        (staging / "Makefile").write_text(MAKEFILE, encoding="utf-8")
        (staging / "pyproject.toml").write_text(_pyproject(project, assignment), encoding="utf-8")
        (staging / ".gitignore").write_text(GITIGNORE, encoding="utf-8")
        (staging / MARKER).write_text(json.dumps({"assignment": assignment, "notebooks": notebooks,
                                                  "withheld": withheld}, indent=1) + "\n", encoding="utf-8")
        out.mkdir(parents=True, exist_ok=True)
        for name in WRITTEN:
            old = out / name
            if old.is_dir() and not old.is_symlink():
                shutil.rmtree(old)
            elif old.exists() or old.is_symlink():
                old.unlink()
            (staging / name).rename(old)
        shutil.rmtree(staging)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return HandoutReport(out, assignment, notebooks, withheld, round(time.monotonic() - started, 2),
                         _folder_bytes(out))
