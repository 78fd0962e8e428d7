"""The Gradescope bundle installs pinned versions (issue 23, item 8): the constraints file pins this
environment's versions (the ones the tests ran with) and every Python a Gradescope image may have."""

import zipfile

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from autograder import lock
from autograder.gradescope import SETUP_SH, build_bundle

REPO = lock.LOCK.parents[1]


def test_the_constraints_pin_this_environment():
    assert lock.stale() == [], "run `python -m autograder lock` and commit autograder/gradescope-constraints.txt"


def test_every_python_of_a_gradescope_image_has_every_requirement_pinned():
    pins = lock.parse(lock.LOCK.read_text())
    assert set(pins) == set(lock.PYTHONS)
    wanted = {canonicalize_name(Requirement(r).name) for r in lock.requirements()}
    for python, versions in pins.items():
        assert wanted <= set(versions), (python, sorted(wanted - set(versions)))


def test_the_file_is_what_the_command_writes():
    pins = lock.parse(lock.LOCK.read_text())
    assert lock.render(pins) == lock.LOCK.read_text()


def test_setup_installs_with_the_constraints_and_the_bundle_carries_them(tmp_path):
    assert '-c "$ROOT/source/autograder/gradescope-constraints.txt"' in SETUP_SH
    bundle = build_bundle("fixture_quaternions", tmp_path / "autograder.zip", REPO)
    with zipfile.ZipFile(bundle) as zf:
        assert zf.read("autograder/gradescope-constraints.txt") == lock.LOCK.read_bytes()


def test_a_version_that_needs_a_newer_python_than_the_image_has_is_not_pinned_for_it():
    import importlib.metadata as metadata

    from packaging.specifiers import SpecifierSet

    pins = lock.parse(lock.LOCK.read_text())

    for line, oldest in lock.PYTHONS.items():
        for name, version in pins[line].items():
            try:
                dist = metadata.distribution(name)
            except metadata.PackageNotFoundError:
                continue
            needs = dist.metadata.get("Requires-Python")
            if dist.version == version and needs:
                assert SpecifierSet(needs).contains(oldest), (line, name, version, needs)
