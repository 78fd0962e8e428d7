"""The grading kernel's Python: only the packages a student's notebook is meant to import.

A grading kernel must not reach what the grader's own environment holds
(scipy, numpy-quaternion, pytransform3d, transforms3d, copydetect, nbgrader,
the suites): any of them answers an exercise. So the kernel does not run in
the grader's environment. It runs the base interpreter with ``-S`` (no site
packages at all) and ``PYTHONPATH`` naming two folders:

- the **kernel environment** (:func:`kernel_environment`): a folder of the
  installed distributions that :data:`KERNEL_REQUIREMENTS` need and nothing
  else, copied (hard-linked where the file system allows) from the grader's
  environment, so no network is needed; built once per set of versions and
  cached;
- the **grading library** (:func:`grading_library`) of the assignment:
  ``artanim_ref`` with the assignment's exercises sealed and every function
  the assignment does not use withheld (:func:`autograder.seal.kernel_reference_plan`),
  and ``autograder`` with the student side only and stored cases that hold
  no prediction answer; beside them, the grader's call helper compiled for
  this interpreter (:data:`CALL_HELPER`).

:func:`importable_names` is the allow-list: the standard library, the top-level
names of those distributions, ``artanim_ref`` and ``autograder``.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import shutil
import sys
import sysconfig
import tempfile
from importlib import metadata
from importlib.util import MAGIC_NUMBER
from pathlib import Path

KERNEL_REQUIREMENTS = ("ipykernel", "numpy", "matplotlib", "ipywidgets")
"""What a grading kernel needs: the kernel itself, and what the course's notebooks import
(``artanim_ref.viz`` uses matplotlib and ipywidgets; ``%matplotlib widget`` is replaced while grading,
so ipympl is not needed)."""

CACHE_ENV = "ARTANIM_KERNEL_CACHE"
"""Folder of the cached kernel environments and grading libraries (default: a folder in the system's
temporary directory); the Gradescope bundle's ``setup.sh`` builds them into ``/autograder/kernel``."""

FORMAT = 1
"""Bumped when what a kernel environment holds changes, so older caches are not reused."""


CALL_HELPER = "artanim-call-helper.marshal"
"""The grading library's file of the kernel-side call helper (the codec and ``autograder/_kernel.py``),
compiled and marshalled: every call loads it afresh into a new namespace from this read-only file, which
costs a fraction of sending and compiling its source with each call."""


@functools.cache
def call_helper_source() -> str:
    """The source of the kernel-side call helper: the codec's, then ``autograder/_kernel.py``'s."""
    here = Path(__file__).parent
    return (here / "student" / "codec.py").read_text() + "\n" + (here / "_kernel.py").read_text()


def write_call_helper(folder: Path) -> Path:
    """Write :data:`CALL_HELPER` into ``folder``: the helper compiled by this interpreter (the kernel's)."""
    import marshal

    path = Path(folder) / CALL_HELPER
    path.write_bytes(marshal.dumps(compile(call_helper_source(), "<artanim-grader>", "exec")))
    return path


def cache_root() -> Path:
    """Where kernel environments and grading libraries are cached (readable by every uid)."""
    root = os.environ.get(CACHE_ENV)
    return Path(root) if root else Path(tempfile.gettempdir()) / f"artanim-kernel-{os.getuid()}"


def _canonical(name: str) -> str:
    return name.lower().replace("_", "-").replace(".", "-")


def distributions(requirements=KERNEL_REQUIREMENTS) -> list[metadata.Distribution]:
    """The installed distributions ``requirements`` need, with everything they require (no extras).

    Raises
    ------
    RuntimeError
        When one of them is not installed here.
    """
    from packaging.requirements import Requirement

    found: dict[str, metadata.Distribution] = {}
    todo = list(requirements)
    while todo:
        name = _canonical(todo.pop())
        if name in found:
            continue
        try:
            dist = metadata.distribution(name)
        except metadata.PackageNotFoundError as exc:
            raise RuntimeError(f"{name} is not installed here, and a grading kernel needs it "
                               f"(pip install {name})") from exc
        found[name] = dist
        for text in dist.requires or []:
            requirement = Requirement(text)
            if requirement.marker is None or requirement.marker.evaluate({"extra": ""}):
                todo.append(requirement.name)
    return [found[n] for n in sorted(found)]


def _site_files(dist: metadata.Distribution) -> list[tuple[Path, Path]]:
    """``(installed file, path relative to site-packages)`` of every file of ``dist`` inside site-packages.

    Each file once, though its RECORD may list it twice (pip 22.0 on Ubuntu 22.04 does, for compiled ``.pyc``).
    """
    root = Path(dist.locate_file("")).resolve()
    pairs: dict[Path, Path] = {}
    for file in dist.files or []:
        source = Path(dist.locate_file(file)).resolve()
        try:
            relative = source.relative_to(root)
        except ValueError:
            continue  # a script in bin/, data outside site-packages
        if relative.parts and relative.parts[0] != ".." and source.is_file():
            pairs.setdefault(relative, source)
    return [(source, relative) for relative, source in pairs.items()]


def top_level_names(dist: metadata.Distribution) -> set[str]:
    """The names ``dist`` makes importable (its top-level packages and modules)."""
    names = set()
    for _, relative in _site_files(dist):
        first = relative.parts[0]
        if first.endswith((".dist-info", ".egg-info", ".data")) or first == "__pycache__" or first.endswith(".pth"):
            continue
        if len(relative.parts) == 1:
            if first.endswith((".py", ".so", ".pyd")):
                names.add(first.split(".")[0])
        elif not first.endswith(".libs"):
            names.add(first)
    return names


def _digest(dists) -> str:
    h = hashlib.sha256()
    h.update(f"{FORMAT} {sys.version} {sys.base_prefix}".encode())
    for dist in dists:
        h.update(f"{dist.metadata['Name']}=={dist.version};".encode())
    return h.hexdigest()[:16]


def _link_or_copy(source: Path, target: Path) -> None:
    target.parent.mkdir(parents=True, exist_ok=True)
    try:
        os.link(source, target)
    except OSError:
        shutil.copy2(source, target)


def _publish(staging: Path, folder: Path) -> None:
    for path in [staging, *staging.rglob("*")]:
        if not path.is_symlink():
            os.chmod(path, 0o755 if path.is_dir() else (path.stat().st_mode | 0o444) & 0o7777)
    try:
        os.rename(staging, folder)
    except OSError:  # another grader built it meanwhile
        shutil.rmtree(staging, ignore_errors=True)


def kernel_environment(root: Path | None = None) -> Path:
    """The cached folder of the kernel's packages (a ``site-packages`` of its own); built when missing.

    Examples
    --------
    >>> site = kernel_environment()                                # doctest: +SKIP
    >>> sorted(p.name for p in site.iterdir() if p.name in ("numpy", "scipy"))  # doctest: +SKIP
    ['numpy']
    """
    dists = distributions()
    root = Path(root) if root else cache_root()
    folder = root / f"kernel-env-{_digest(dists)}"
    if (folder / "artanim-kernel-env.json").is_file():
        return folder
    root.mkdir(mode=0o755, parents=True, exist_ok=True)
    os.chmod(root, 0o755)
    staging = Path(tempfile.mkdtemp(dir=root, prefix=".kernel-env-"))
    try:
        placed: set[Path] = set()
        for dist in dists:
            for source, relative in _site_files(dist):
                if relative.suffix == ".pth" or relative in placed:
                    continue  # -S: no .pth is read anyway; a file two distributions list is the same file
                placed.add(relative)
                _link_or_copy(source, staging / relative)
        names = sorted(set().union(*(top_level_names(d) for d in dists)))
        (staging / "artanim-kernel-env.json").write_text(json.dumps(
            {"requirements": list(KERNEL_REQUIREMENTS), "python": sys.version,
             "distributions": {d.metadata["Name"]: d.version for d in dists}, "importable": names}, indent=1))
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    _publish(staging, folder)
    return folder


def environment_names(site: Path) -> list[str]:
    """The top-level names a kernel environment makes importable."""
    return json.loads((Path(site) / "artanim-kernel-env.json").read_text())["importable"]


def importable_names(site: Path) -> set[str]:
    """The allow-list of a grading kernel: the standard library, the environment's packages, the course's two."""
    return set(sys.stdlib_module_names) | set(environment_names(site)) | {"artanim_ref", "autograder"}


def interpreter() -> str:
    """The base interpreter the kernel runs (not the grader's virtual environment's)."""
    return os.path.realpath(sys.executable)


_base_sites: list[str] | None = None


def base_site_packages() -> list[str]:
    """The base installation's own package folders (its site-packages or dist-packages), hidden from a kernel."""
    global _base_sites
    if _base_sites is None:
        import subprocess

        code = "import json, site; print(json.dumps(site.getsitepackages()))"
        try:
            out = subprocess.run([interpreter(), "-S", "-c", code], capture_output=True, text=True, timeout=60)
            paths = json.loads(out.stdout) if out.returncode == 0 else []
        except (OSError, ValueError, subprocess.TimeoutExpired):
            paths = []
        for key in ("purelib", "platlib"):
            paths.append(sysconfig.get_path(key, vars={"base": sys.base_prefix, "platbase": sys.base_exec_prefix}))
        _base_sites = [os.path.realpath(p) for p in dict.fromkeys(paths) if p and os.path.isdir(p)]
    return list(_base_sites)


def grading_library(assignment: str, strict: bool = False, root: Path | None = None) -> Path:
    """The cached folder the grading kernel of ``assignment`` imports ``artanim_ref`` and ``autograder`` from.

    ``artanim_ref`` is :func:`autograder.seal.write_kernel_reference`'s copy (``strict``: every exercise
    sealed); ``autograder`` is the student side (:mod:`autograder.student`) with the stored cases of the
    course's assignments up to this one in the handout edition (no prediction answer); the call
    helper is :data:`CALL_HELPER` in it.
    """
    from autograder import seal
    from autograder.handout import STUDENT_INIT, write_student_side

    root = Path(root) if root else cache_root()
    h = hashlib.sha256(f"{FORMAT} {assignment} {strict} {MAGIC_NUMBER.hex()}".encode())
    h.update(call_helper_source().encode())
    for base in (Path(seal.__file__).parent / "student", seal._package_dir()):
        for path in sorted(base.rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                h.update(str(path.relative_to(base)).encode() + b"\0" + path.read_bytes())
    for module in (seal, sys.modules["autograder.handout"]):
        h.update(Path(module.__file__).read_bytes())
    folder = root / f"{assignment}{'-strict' if strict else ''}-{h.hexdigest()[:16]}"
    if (folder / "artanim_ref" / "_sealed.py").is_file():
        return folder
    root.mkdir(mode=0o755, parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=root, prefix=f".{assignment}-"))
    try:
        write_student_side(staging, assignment, init=STUDENT_INIT)
        seal.write_kernel_reference(assignment, staging, strict=strict)
        write_call_helper(staging)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    _publish(staging, folder)
    return folder


def grading_kernels(assignment: str) -> tuple[dict, dict | None, str]:
    """How the kernels that grade ``assignment`` start: ``(kernel, allowing_kernel, description)``.

    ``kernel`` grades every exercise that allows no reference function (the
    strict library); ``allowing_kernel`` (``None`` when no exercise allows
    one) grades the others. Both run in the kernel environment. The
    description goes into ``result.json``'s ``isolation.reference``.
    """
    from autograder.kernel_reference import plan
    from autograder.suites import get_suite

    suite = get_suite(assignment)
    site = str(kernel_environment())
    strict = plan(assignment)
    library = grading_library(assignment, strict=True)
    kernel = {"environment": site, "python_path": [str(library)], "helper": str(library / CALL_HELPER)}
    allowing = [ex.name for ex in suite.exercises if ex.allowed_reference]
    second = None
    if allowing:
        library = grading_library(assignment, strict=False)
        second = {"environment": site, "python_path": [str(library)], "helper": str(library / CALL_HELPER)}
    from autograder.kernel_reference import DEMO_REFERENCE

    declared = assignment in DEMO_REFERENCE or suite.demo_reference is not None
    packages = len(environment_names(Path(site)))
    kept = ("the notebook's own kept" if declared else
            "no DEMO_REFERENCE declared: every function that is no exercise of this or a later assignment kept")
    how = (f"{len(strict['sealed'])} exercise functions sealed and {len(strict['unavailable'])} other functions "
           f"not available ({kept}); the kernel imports only the standard library, "
           f"{packages} runtime packages and the student side of the autograder")
    if allowing:
        how += f"; {', '.join(allowing)}, which may use reference functions, graded in a second kernel with those"
    return kernel, second, how
