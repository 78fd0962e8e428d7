"""The single-student-uid mode: root grades where no namespace can be created (an unprivileged
container); the kernel runs as a leased unprivileged uid without capabilities, and refuses to
start when that uid could read the real reference."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from autograder import sandbox
from autograder.sandbox import Kernel, Limits, SandboxUnavailable, select_mode

pytestmark = pytest.mark.skipif(os.geteuid() != 0, reason="the mode needs the grader to be root")


@pytest.fixture
def no_namespaces(monkeypatch):
    """bubblewrap fails here, as in a container that refuses namespaces."""
    monkeypatch.setattr(sandbox, "_probe", lambda bwrap, mode: "bwrap fails here (emulated)")
    monkeypatch.setattr(sandbox, "_probe_cache", {})


def test_chosen_only_when_asked_and_only_without_namespaces(no_namespaces):
    assert select_mode(Limits(single_student_uid=True)) == "single-student-uid"
    with pytest.raises(SandboxUnavailable):
        select_mode(Limits())
    assert select_mode(Limits(unsafe_trusted_no_sandbox=True)) == "unisolated-trusted"


def test_namespace_modes_are_preferred():
    try:
        mode = select_mode(Limits())
    except SandboxUnavailable:
        pytest.skip("no namespace mode here")
    assert select_mode(Limits(single_student_uid=True)) == mode


def test_refused_when_the_kernel_could_read_the_real_reference(no_namespaces):
    # the working tree's artanim_ref is world-readable: the seal by permissions would not hold
    with pytest.raises(SandboxUnavailable, match="real reference"):
        Kernel(Limits(single_student_uid=True)).start()


def test_overlays_are_refused(no_namespaces, tmp_path):
    with pytest.raises(SandboxUnavailable, match="mount namespace"):
        Kernel(Limits(single_student_uid=True), overlays=[(tmp_path, "/opt/x")]).start()


KERNEL_CHECKS = """
import os
status = dict(line.split(":\\t", 1) for line in open("/proc/self/status").read().splitlines() if ":\\t" in line)
assert os.getuid() != 0 and os.geteuid() != 0, os.getuid()
assert int(status["CapEff"], 16) == int(status["CapPrm"], 16) == int(status["CapBnd"], 16) == 0, status
assert status["NoNewPrivs"].strip() == "1", status
for path in [{secret!r}, {results!r}]:
    try:
        open(path, "w").write("forged")
    except OSError:
        pass
    else:
        raise AssertionError("wrote " + path)
try:
    open({secret!r}).read()
except OSError:
    pass
else:
    raise AssertionError("read the root-only file")
"""


def _world_readable(path: str) -> bool:
    real = Path(os.path.realpath(path))
    return all(os.stat(p).st_mode & 0o001 for p in real.parents) and bool(os.stat(real).st_mode & 0o004)


@pytest.mark.skipif(not _world_readable(sys.executable),
                    reason="this Python is not readable by other uids (the Gradescope bare-OS test "
                           "runs the mode with a system Python)")
def test_kernel_is_an_unprivileged_uid_without_capabilities(no_namespaces, monkeypatch, tmp_path):
    hidden = tmp_path / "grader-lib"
    (hidden / "artanim_ref").mkdir(parents=True)
    (hidden / "artanim_ref" / "__init__.py").write_text("SECRET = 1\n")
    results = tmp_path / "results"
    results.mkdir()
    (results / "results.json").write_text("{}")
    os.chmod(hidden, 0o700)
    os.chmod(results, 0o700)
    real = sandbox._package_dir
    monkeypatch.setattr(sandbox, "_package_dir",
                        lambda name: str(hidden / "artanim_ref") if name == "artanim_ref" else real(name))
    code = KERNEL_CHECKS.format(secret=str(hidden / "artanim_ref" / "__init__.py"),
                                results=str(results / "results.json"))
    with Kernel(Limits(single_student_uid=True)) as kernel:
        outcome = kernel.execute(code, 30)
        isolation = kernel.isolation
    assert outcome.status == "ok", outcome.error
    assert isolation.mode == "single-student-uid"
    assert "no capabilities" in isolation.user and "NOT isolated" in isolation.network
    assert (results / "results.json").read_text() == "{}"
