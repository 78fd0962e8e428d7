"""The conda and Binder environments and pyproject.toml agree about dependencies.

``environment.yml`` (development: runtime, test and lint) lists every package of
pyproject.toml; ``binder/environment.yml`` lists exactly the runtime ``dependencies``,
so a Binder launch builds only what a student needs.
"""

import re
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
REQUIREMENT = re.compile(r"^\s*([A-Za-z0-9_.\-]+)\s*(.*?)\s*$")
# The only Python pin repo2docker understands: `python=X.Y` (or `python==X.Y`).
REPO2DOCKER_PYTHON_PIN = re.compile(r"^=+(\d+)\.(\d+)$")
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def _split(requirement: str) -> tuple[str, str]:
    name, spec = REQUIREMENT.match(requirement).groups()
    return name.lower().replace("_", "-"), spec.replace(" ", "")


def _packages(requirements) -> dict[str, str]:
    """``{name: bound}``, leaving out ``artanim[...]``, which gathers extras and names no package."""
    return dict(r for r in map(_split, requirements) if r[0] != PROJECT["name"])


def pyproject_requirements(runtime_only: bool = False) -> dict[str, str]:
    reqs = list(PROJECT["dependencies"])
    if not runtime_only:
        for extra in PROJECT["optional-dependencies"].values():
            reqs += extra
    return _packages(reqs)


def conda_requirements(path: Path) -> tuple[dict[str, str], list[str]]:
    """Packages of a conda environment file (its pip section's packages included), and the pip lines."""
    conda, pip, in_pip = {}, [], False
    for raw in path.read_text().split("\ndependencies:", 1)[1].splitlines():
        line = raw.split("#", 1)[0].rstrip()
        if not line.strip():
            continue
        if not line.strip().startswith("- "):
            in_pip = False
            continue
        item = line.strip()[2:].strip()
        if item == "pip:":
            in_pip = True
        elif in_pip and raw.startswith("      "):
            pip.append(item)
            if not item.startswith("-"):
                conda.update(_packages([item]))
        else:
            in_pip = False
            conda.update(_packages([item]))
    return conda, pip


def _compare(path: Path, wanted: dict[str, str]) -> None:
    listed, _ = conda_requirements(path)
    listed = {n: s for n, s in listed.items() if n not in ("python", "pip")}
    name = path.relative_to(ROOT)
    missing = sorted(set(wanted) - set(listed))
    assert not missing, f"{name} lacks {missing}"
    extra = sorted(set(listed) - set(wanted))
    assert not extra, f"{name} has {extra}, which pyproject.toml does not declare (there)"
    differ = {n: (wanted[n], listed[n]) for n in wanted if wanted[n] != listed[n]}
    assert not differ, f"version bounds differ (pyproject, {name}): {differ}"


def test_environment_yml_lists_every_pyproject_dependency_with_the_same_bound():
    _compare(ROOT / "environment.yml", pyproject_requirements())


def test_binder_environment_is_the_runtime_only():
    _compare(ROOT / "binder" / "environment.yml", pyproject_requirements(runtime_only=True))


def test_runtime_holds_no_test_or_lint_tool():
    runtime = set(pyproject_requirements(runtime_only=True))
    tools = {"pytest", "nbval", "hypothesis", "ruff", "playwright"}
    assert not runtime & tools, f"{sorted(runtime & tools)} belong in the test or lint extra"


def test_environment_yml_installs_the_project_itself_with_pip():
    _, pip = conda_requirements(ROOT / "environment.yml")
    assert "-e ." in pip


def test_binder_installs_the_project_in_post_build_without_touching_its_environment():
    post_build = ROOT / "binder" / "postBuild"
    assert post_build.stat().st_mode & 0o111, "binder/postBuild must be executable"
    assert "pip install --no-deps -e ." in post_build.read_text()
    _, pip = conda_requirements(ROOT / "binder" / "environment.yml")
    assert not pip, "a local pip requirement would stop repo2docker from caching the Binder environment"


def test_python_is_pinned_the_way_repo2docker_reads_it_and_satisfies_requires_python():
    requires = PROJECT["requires-python"]
    assert requires.startswith(">=") and "," not in requires, f"update this test for requires-python {requires!r}"
    lowest = tuple(int(p) for p in requires[2:].split("."))
    pins = set()
    for path in (ROOT / "environment.yml", ROOT / "binder" / "environment.yml"):
        conda, _ = conda_requirements(path)
        pin = REPO2DOCKER_PYTHON_PIN.match(conda.get("python", ""))
        assert pin, f"{path.relative_to(ROOT)}: python{conda.get('python', '')} is no pin repo2docker reads"
        version = (int(pin[1]), int(pin[2]))
        assert version >= lowest, f"{path.relative_to(ROOT)} pins python {version}, below {requires}"
        pins.add(version)
    assert len(pins) == 1, f"environment.yml and binder/environment.yml pin different pythons: {sorted(pins)}"


def test_dev_extra_only_gathers_the_other_extras():
    own = _packages(PROJECT["optional-dependencies"]["dev"])
    assert not own, f"move {sorted(own)} from the dev extra to test (or lint): dev only gathers the other extras"
