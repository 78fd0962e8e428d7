"""The versions the Gradescope bundle installs: a constraints file, generated, never edited by hand.

``setup.sh`` installs the project with ``pip install -c
autograder/gradescope-constraints.txt``, so an image built this term and one
built next term hold the same numpy, matplotlib and Jupyter, and a term's
grades do not shift when a dependency releases. The file pins every package
the bundle installs (the project's runtime requirements and the ``grade``
extra, with everything they need), for each Python a Gradescope image may
have (:data:`PYTHONS`):

- the versions installed in the environment the command runs in (the one the
  tests ran in), wherever the image's Python can install them;
- for the others (a version that needs a newer Python than the image's:
  numpy 2.4 needs 3.11, soupsieve 4.1.5 needs 3.11.5 where Debian 12 has
  3.11.2), the versions pip resolves for that Python with the rest pinned
  (``pip install --dry-run --python-version``), which the bare-OS Gradescope
  test then installs and grades with.

``python -m autograder lock`` writes the file; ``python -m autograder lock
--check`` (and ``tests/autograder/test_lock.py``) says whether it still pins
this environment's versions.
"""

from __future__ import annotations

import importlib.metadata as metadata
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from packaging.markers import default_environment
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

LOCK = Path(__file__).with_name("gradescope-constraints.txt")
PROJECT = "artanim"
EXTRAS = ("grade",)
PYTHONS = {"3.10": "3.10.12", "3.11": "3.11.2"}
"""Each Python line pinned, with the oldest release of it an image has: Ubuntu 22.04's and Debian 12's
``python3``. A newer Python takes the newest line's pins."""
PLATFORMS = ("manylinux_2_35_x86_64", "manylinux_2_28_x86_64", "manylinux2014_x86_64", "linux_x86_64")
"""Wheels pip may choose for a Gradescope image (x86-64 Linux, glibc 2.35 or newer)."""
_PIN = re.compile(r'^([A-Za-z0-9._-]+)==([^;\s]+)\s*;\s*python_version\s*(==|>=)\s*"([0-9.]+)"\s*$')


class LockError(RuntimeError):
    """The constraints cannot be computed or read (the message says why)."""


def requirements() -> list[str]:
    """The bundle's top-level requirements: the project's runtime ones and those of :data:`EXTRAS`."""
    try:
        declared = metadata.requires(PROJECT) or []
    except metadata.PackageNotFoundError as exc:
        raise LockError(f"{PROJECT} is not installed here (pip install -e '.[grade]')") from exc
    kept = []
    for text in declared:
        req = Requirement(text)
        if req.marker is None or any(req.marker.evaluate({"extra": extra}) for extra in EXTRAS):
            req.marker = None
            kept.append(str(req))
    return kept


def installed_closure() -> dict[str, str]:
    """Every distribution the requirements need in this environment: canonical name -> installed version."""
    found: dict[str, str] = {}
    done: set[tuple[str, str]] = set()
    todo = [(Requirement(text).name, extra) for text in requirements() for extra in ("", *Requirement(text).extras)]
    environment = default_environment()
    while todo:
        name, extra = todo.pop()
        key = (canonicalize_name(name), extra)
        if key in done:
            continue
        done.add(key)
        try:
            dist = metadata.distribution(name)
        except metadata.PackageNotFoundError as exc:
            raise LockError(f"{name} (needed by the bundle) is not installed here") from exc
        found[key[0]] = dist.version
        for text in dist.requires or []:
            sub = Requirement(text)
            if sub.marker is None or sub.marker.evaluate({**environment, "extra": extra}):
                todo += [(sub.name, e) for e in ("", *sub.extras)]
    return dict(sorted(found.items()))


def installable_on(python: str, versions: dict[str, str]) -> dict[str, str]:
    """The installed ``versions`` whose ``Requires-Python`` admits ``python`` (a full version, ``"3.11.2"``)."""
    from packaging.specifiers import SpecifierSet

    kept = {}
    for name, version in versions.items():
        needs = metadata.distribution(name).metadata.get("Requires-Python")
        if not needs or SpecifierSet(needs).contains(python, prereleases=True):
            kept[name] = version
    return kept


def resolved_for(python: str, pinned: dict[str, str] | None = None) -> dict[str, str]:
    """What pip installs for :func:`requirements` on ``python`` (``"3.10.12"``), the ``pinned`` versions
    kept: canonical name -> version."""
    with tempfile.TemporaryDirectory() as tmp:
        report = Path(tmp) / "report.json"
        constraints = Path(tmp) / "constraints.txt"
        constraints.write_text("".join(f"{name}=={version}\n" for name, version in (pinned or {}).items()))
        command = [sys.executable, "-m", "pip", "install", "--dry-run", "--quiet", "--ignore-installed",
                   "--isolated", "-c", str(constraints),
                   "--disable-pip-version-check", "--only-binary=:all:", "--python-version", python,
                   "--implementation", "cp", *[f"--platform={p}" for p in PLATFORMS],
                   "--target", str(Path(tmp) / "target"), "--report", str(report), *requirements()]
        done = subprocess.run(command, capture_output=True, text=True, timeout=900)
        if done.returncode != 0:
            raise LockError(f"pip could not resolve the requirements for Python {python}: "
                            f"{done.stderr.strip()[-800:]}")
        data = json.loads(report.read_text())
    return dict(sorted((canonicalize_name(item["metadata"]["name"]), item["metadata"]["version"])
                       for item in data["install"]))


def this_python() -> str:
    return f"{sys.version_info.major}.{sys.version_info.minor}"


def render(pins: dict[str, dict[str, str]]) -> str:
    """The constraints file of ``{python: {name: version}}``."""
    pythons = sorted(pins, key=lambda v: tuple(map(int, v.split("."))))
    lines = ["# The versions the Gradescope bundle installs (setup.sh: pip install -c this file).",
             "# Generated by `python -m autograder lock`: the versions of the environment the tests ran in",
             f"# (Python {this_python()}) where each line's oldest Python ({', '.join(PYTHONS.values())})",
             "# installs them, pip's resolution for that Python with the rest pinned otherwise. Never edit by hand."]
    names = sorted({name for versions in pins.values() for name in versions})
    for name in names:
        for i, python in enumerate(pythons):
            if name in pins[python]:
                op = ">=" if i == len(pythons) - 1 else "=="
                lines.append(f'{name}=={pins[python][name]}; python_version {op} "{python}"')
    return "\n".join(lines) + "\n"


def parse(text: str) -> dict[str, dict[str, str]]:
    """``{python: {name: version}}`` of a constraints file written by :func:`render`."""
    pins: dict[str, dict[str, str]] = {}
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        match = _PIN.match(line)
        if match is None:
            raise LockError(f"{LOCK.name} line {number} is not a pin written by `python -m autograder lock`: {line}")
        name, version, _, python = match.groups()
        pins.setdefault(python, {})[canonicalize_name(name)] = version
    return pins


def compute() -> dict[str, dict[str, str]]:
    """The pins for every line of :data:`PYTHONS`: this environment's versions where the line's oldest
    Python installs them, pip's resolution for the rest."""
    installed = installed_closure()
    pins = {}
    for line, oldest in PYTHONS.items():
        kept = installable_on(oldest, installed)
        try:
            pins[line] = resolved_for(oldest, kept)
        except LockError:  # the tested versions do not fit together on this Python: let pip choose them all
            pins[line] = resolved_for(oldest)
    return pins


def stale(path: Path = LOCK) -> list[str]:
    """How the constraints file differs from this environment (one line each); empty when it pins it."""
    try:
        pins = parse(path.read_text())
    except OSError:
        return [f"{path} is missing"]
    here = this_python()
    line = max((p for p in pins if tuple(map(int, p.split("."))) <= tuple(map(int, here.split(".")))),
               key=lambda v: tuple(map(int, v.split("."))), default=None)
    if line is None:
        return [f"{path} pins nothing for Python {here}"]
    problems = []
    installed = installed_closure()
    fits = installable_on(PYTHONS.get(line, here), installed)
    for name, version in installed.items():
        pinned = pins[line].get(name)
        if name in fits and pinned != version:
            problems.append(f"{name}: {version} installed here, {pinned or 'not pinned'} in {path.name}")
        elif pinned is None:
            problems.append(f"{name}: not pinned for Python {line} in {path.name}")
    for python in PYTHONS:
        if python not in pins:
            problems.append(f"{path.name} pins nothing for Python {python}")
    return problems
