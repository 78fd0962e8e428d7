"""The conda environment and pyproject.toml must agree about dependencies."""

import re
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
REQUIREMENT = re.compile(r"^\s*([A-Za-z0-9_.\-]+)\s*(.*?)\s*$")


def _split(requirement: str) -> tuple[str, str]:
    name, spec = REQUIREMENT.match(requirement).groups()
    return name.lower().replace("_", "-"), spec.replace(" ", "")


def pyproject_requirements() -> dict[str, str]:
    """Every package pyproject.toml names, runtime and extras (``artanim[...]`` gathers extras, no package)."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = list(project["dependencies"])
    for extra in project["optional-dependencies"].values():
        reqs += extra
    return dict(r for r in map(_split, reqs) if r[0] != project["name"])


def conda_requirements() -> tuple[dict[str, str], list[str]]:
    """Conda packages of environment.yml, and the lines of its pip section."""
    conda, pip, in_pip = {}, [], False
    text = (ROOT / "environment.yml").read_text()
    for raw in text.split("\ndependencies:", 1)[1].splitlines():
        line = raw.split("#", 1)[0].rstrip()
        if not line.strip().startswith("- "):
            in_pip = in_pip and bool(line.strip())
            continue
        item = line.strip()[2:].strip()
        if item == "pip:":
            in_pip = True
        elif in_pip and raw.startswith("      "):
            pip.append(item)
        else:
            in_pip = False
            name, spec = _split(item)
            conda[name] = spec
    return conda, pip


def test_every_pyproject_dependency_is_in_environment_yml_with_the_same_bound():
    conda, _ = conda_requirements()
    wanted = pyproject_requirements()
    missing = sorted(set(wanted) - set(conda))
    assert not missing, f"environment.yml lacks {missing}"
    differ = {n: (wanted[n], conda[n]) for n in wanted if wanted[n] != conda[n]}
    assert not differ, f"version bounds differ (pyproject, environment.yml): {differ}"


def test_environment_yml_has_nothing_pyproject_lacks():
    conda, _ = conda_requirements()
    extra = sorted(set(conda) - set(pyproject_requirements()) - {"python", "pip"})
    assert not extra, f"environment.yml has {extra}, which pyproject.toml does not declare"


def test_environment_yml_installs_the_project_itself_with_pip():
    _, pip = conda_requirements()
    assert "-e ." in pip


def test_python_bound_matches_requires_python():
    conda, _ = conda_requirements()
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert conda["python"] == project["requires-python"]


def test_dev_extra_only_gathers_the_other_extras():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    own = [r for r in project["optional-dependencies"]["dev"] if _split(r)[0] != project["name"]]
    assert not own, f"move {own} from the dev extra to test (or lint): dev only gathers the other extras"
