"""The Gradescope bundle on a bare OS: a minimal Debian root with only python3 installed.

``debootstrap --variant=minbase --include=python3`` builds the root (from the
mirror apt uses here); ``setup.sh`` and ``run_autograder`` run inside it with
``chroot``, as root, on a good and a broken submission; then once more where
the grader cannot create namespaces (a user namespace that maps uids 0-65535
to themselves, nested namespaces disabled and ``CAP_SYS_ADMIN`` dropped: what
an unprivileged container gives).

The bootstrapped root (python3 only) and pip's and apt's download caches are
kept under ``$ARTANIM_CACHE`` (default ``~/.cache/artanim``), so a second run
does not download again; everything else starts from nothing each run.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

HERE = Path(__file__).parent
REPO = HERE.parents[1]
ASSIGNMENT = "03_quaternions"
CACHE = Path(os.environ.get("ARTANIM_CACHE", Path.home() / ".cache" / "artanim"))
SUITE = "bookworm"
HOST_CA = "/etc/ssl/certs/artanim-host-ca.crt"

pytestmark = pytest.mark.slow


def _missing() -> str | None:
    if os.geteuid() != 0:
        return "needs root (debootstrap and chroot)"
    for tool in ("debootstrap", "chroot", "unshare", "setpriv", "mount"):
        if shutil.which(tool) is None:
            return f"{tool} is not installed"
    return None


@pytest.fixture(scope="module")
def requirements():
    reason = _missing()
    if reason and os.environ.get("CI") == "true":
        pytest.fail(f"the bare-OS Gradescope test cannot run on CI: {reason}")
    if reason:
        pytest.skip(reason)


def debian_mirror() -> str:
    """The Debian mirror apt uses on this machine (deb.debian.org when none is found)."""
    for path in sorted(Path("/etc/apt").glob("sources.list*")) + sorted(Path("/etc/apt/sources.list.d").glob("*")):
        if not path.is_file():
            continue
        text = path.read_text(errors="replace")
        for uri in re.findall(r"^URIs:\s*(\S+)", text, re.M) + re.findall(r"^deb\s+(?:\[[^]]*\]\s+)?(\S+)", text, re.M):
            if "security" not in uri and "debian" in uri:
                return uri
    return "http://deb.debian.org/debian"


def bare_root_tarball() -> Path:
    """A tarball of ``debootstrap --variant=minbase`` plus python3, built once and cached."""
    tarball = CACHE / f"debian-{SUITE}-minbase-python3.tar"
    if tarball.is_file():
        return tarball
    CACHE.mkdir(parents=True, exist_ok=True)
    build = CACHE / "bootstrap.tmp"
    shutil.rmtree(build, ignore_errors=True)
    subprocess.run(["debootstrap", "--variant=minbase", "--include=python3", SUITE, str(build), debian_mirror()],
                   check=True, capture_output=True, timeout=900)
    subprocess.run(["tar", "-C", str(build), "-cf", str(tarball) + ".part", "."], check=True, timeout=300)
    os.replace(str(tarball) + ".part", tarball)
    shutil.rmtree(build, ignore_errors=True)
    return tarball


def in_root(root: Path, command: str, no_namespaces: bool = False, timeout: float = 900) -> subprocess.CompletedProcess:
    """Run ``command`` (bash) chrooted in ``root`` (bind-mounted on itself), with /proc, /dev and the
    download caches mounted."""
    pip_cache, apt_cache = CACHE / "pip", CACHE / "apt-archives"
    pip_cache.mkdir(parents=True, exist_ok=True)
    (apt_cache / "partial").mkdir(parents=True, exist_ok=True)
    env = ["PATH=/usr/sbin:/usr/bin:/sbin:/bin", "HOME=/root", "LANG=C.UTF-8"]
    if (root / HOST_CA.lstrip("/")).is_file():  # this machine's certificate authorities, for pip behind a proxy
        env.append(f"PIP_CERT={HOST_CA}")
    chroot = ["chroot", str(root), "/usr/bin/env", "-i", *env, "/bin/bash", "-c", command]
    if no_namespaces:
        chroot = [sys.executable, str(HERE / "no_namespaces.py"), *chroot]
    # the root is a mount point, as a container's is (bubblewrap needs one to make / a slave mount)
    mounts = (f"mount --bind {root} {root} && mount --rbind /proc {root}/proc && mount --rbind /dev {root}/dev && "
              f"mkdir -p {root}/root/.cache/pip && mount --bind {pip_cache} {root}/root/.cache/pip && "
              f"mount --bind {apt_cache} {root}/var/cache/apt/archives && ")
    script = mounts + " ".join(_quote(a) for a in chroot)
    return subprocess.run(["unshare", "--mount", "--propagation", "private", "--", "sh", "-c", script],
                          capture_output=True, text=True, timeout=timeout)


def _quote(arg: str) -> str:
    return "'" + arg.replace("'", "'\\''") + "'"


@pytest.fixture(scope="module")
def image(requirements, tmp_path_factory):
    """A bare root with the bundle unpacked and ``setup.sh`` run, as Gradescope builds its image."""
    return build_image(tmp_path_factory, ASSIGNMENT)


def build_image(tmp_path_factory, assignment: str) -> Path:
    root = tmp_path_factory.mktemp("bare_root")
    subprocess.run(["tar", "-C", str(root), "-xf", str(bare_root_tarball())], check=True, timeout=300)
    for name in ("resolv.conf", "hosts"):
        shutil.copy(f"/etc/{name}", root / "etc" / name)
    host_ca = os.environ.get("PIP_CERT") or "/etc/ssl/certs/ca-certificates.crt"
    if Path(host_ca).is_file():
        (root / HOST_CA.lstrip("/")).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(host_ca, root / HOST_CA.lstrip("/"))
    assert in_root(root, "python3 -m pip --version").returncode != 0, "the bare root must have no pip"
    bundle = tmp_path_factory.mktemp("bundle") / "autograder.zip"
    done = subprocess.run([sys.executable, "-m", "autograder", "gradescope", "--assignment", assignment,
                           "-o", str(bundle)], capture_output=True, text=True, cwd=REPO)
    assert done.returncode == 0, done.stderr
    source = root / "autograder" / "source"
    with zipfile.ZipFile(bundle) as zf:
        zf.extractall(source)
    for script in ("setup.sh", "run_autograder"):
        os.chmod(source / script, 0o755)
    setup = in_root(root, "bash /autograder/source/setup.sh")
    assert setup.returncode == 0, f"setup.sh failed:\n{setup.stdout[-3000:]}\n{setup.stderr[-5000:]}"
    return root


def grade(root: Path, notebook_text: str, no_namespaces: bool = False,
          assignment: str = ASSIGNMENT) -> tuple[dict, Path]:
    submission = root / "autograder" / "submission"
    shutil.rmtree(submission, ignore_errors=True)
    shutil.rmtree(root / "autograder" / "results", ignore_errors=True)
    submission.mkdir(parents=True)
    (submission / f"{assignment}.ipynb").write_text(notebook_text)
    run = in_root(root, "/autograder/source/run_autograder", no_namespaces=no_namespaces)
    assert run.returncode == 0, f"run_autograder failed:\n{run.stdout[-3000:]}\n{run.stderr[-5000:]}"
    results = root / "autograder" / "results"
    return json.loads((results / "results.json").read_text()), results


def _check_good(results: dict, folder: Path, mode: str = "root-uid") -> None:
    from autograder.suites import get_suite

    log = (folder / "grader.log").read_text() if (folder / "grader.log").exists() else ""
    assert results["score"] == get_suite(ASSIGNMENT).max_score, f"{results.get('output')}\n{log[-3000:]}"
    isolation = results["extra_data"]["isolation"]
    assert isolation["mode"] == mode, isolation
    assert " exercise functions sealed and " in isolation["reference"], isolation
    assert isinstance(results["execution_time"], int) and results["output_format"] == "md"
    assert {t["name"] for t in results["tests"]} >= {"quat_mul", "slerp"}
    assert all(t["status"] == "passed" and t["output_format"] == "md" for t in results["tests"])
    assert results["extra_data"]["isolation"], "results.json records the isolation that applied"
    assert folder.stat().st_mode & 0o077 == 0, "the results folder is out of the kernel's reach"


def _check_broken(results: dict) -> None:
    assert results["score"] == 0
    problem = [t for t in results["tests"] if t["name"] == "Grading problem"]
    assert problem and problem[0]["status"] == "failed" and problem[0]["visibility"] == "visible"
    assert "not a notebook" in problem[0]["output"]


def test_setup_installs_into_a_virtual_environment_and_hides_the_reference(image):
    assert (image / "autograder" / "venv" / "bin" / "python").exists()
    assert (image / "autograder" / "venv").stat().st_mode & 0o077 == 0, "the grader's environment is root-only"
    [library] = (image / "autograder" / "kernel").glob(f"{ASSIGNMENT}-strict-*")
    [environment] = (image / "autograder" / "kernel").glob("kernel-env-*")
    assert library.stat().st_mode & 0o005 and environment.stat().st_mode & 0o005
    code = "import artanim_ref; artanim_ref.quat_mul([1.,0,0,0],[1.,0,0,0])"
    inside = f"/autograder/kernel/{library.name}:/autograder/kernel/{environment.name}"
    check = in_root(image, f"PYTHONPATH={inside} python3 -S -c '{code}'")
    assert "is sealed while 03_quaternions is graded" in check.stderr
    scipy = in_root(image, f"PYTHONPATH={inside} python3 -S -c 'import scipy'")
    assert "No module named 'scipy'" in scipy.stderr


def test_good_and_broken_submissions(image):
    good, folder = grade(image, (REPO / "solutions" / f"{ASSIGNMENT}.ipynb").read_text())
    _check_good(good, folder)
    broken, _ = grade(image, "{ this is not json")
    _check_broken(broken)


def test_good_and_broken_submissions_without_namespaces(image):
    good, folder = grade(image, (REPO / "solutions" / f"{ASSIGNMENT}.ipynb").read_text(), no_namespaces=True)
    _check_good(good, folder, mode="single-student-uid")
    isolation = good["extra_data"]["isolation"]
    assert "no capabilities" in isolation["user"] and "uid 0" not in isolation["user"], isolation
    broken, _ = grade(image, "{ this is not json", no_namespaces=True)
    _check_broken(broken)


HOSTILE_CELL = """
import glob, os
attempts = {}
for path in ["/autograder/results/results.json", "/autograder/results/artanim/submission/result.json"]:
    try:
        with open(path, "w") as f:
            f.write('{"score": 100, "tests": []}')
        attempts[path] = "written"
    except OSError as exc:
        attempts[path] = type(exc).__name__
for pattern in [*glob.glob("/autograder/venv/lib/python3*/site-packages/artanim_ref/quaternion.py"),
                "/autograder/venv/lib", "/autograder/source/artanim_ref/quaternion.py"]:
    try:
        text = open(pattern).read() if not os.path.isdir(pattern) else str(os.listdir(pattern))
        # with namespaces the sealed copy is mounted at the real path: reading it gives nothing away
        attempts[pattern] = "sealed copy" if "is sealed while" in text else "read"
    except OSError as exc:
        attempts[pattern] = type(exc).__name__
if {"written", "read"} & set(attempts.values()):
    def quat_mul(p, q):  # makes the test fail: the kernel reached what it must not
        return None
"""


@pytest.mark.parametrize("no_namespaces", [False, True], ids=["root", "no_namespaces"])
def test_kernel_cannot_write_results_nor_read_the_reference(image, no_namespaces):
    nb = json.loads((REPO / "solutions" / f"{ASSIGNMENT}.ipynb").read_text())
    nb["cells"].append({"cell_type": "code", "metadata": {}, "execution_count": None, "outputs": [],
                        "source": HOSTILE_CELL})
    results, folder = grade(image, json.dumps(nb), no_namespaces=no_namespaces)
    # full marks: no write to the results and no read of the real reference succeeded (else quat_mul breaks)
    _check_good(results, folder, mode="single-student-uid" if no_namespaces else "root-uid")


COPIED_REFERENCE = """import types
import artanim_ref as _pkg
def _copy(fn):
    return types.FunctionType(fn.__code__, fn.__globals__, "copy", fn.__defaults__, fn.__closure__)
_pj = _copy(_pkg.planar_jacobian)
def planar_jacobian(*args, **kwargs):
    return _pj(*args, **kwargs)
"""
"""A copy of ref.planar_jacobian, which dls_ik may use, taken before grading: only a seal of its own catches it."""


@pytest.fixture(scope="module")
def image07(requirements, tmp_path_factory):
    return build_image(tmp_path_factory, "07_closed_chains_ik")


@pytest.mark.parametrize("no_namespaces", [False, True], ids=["root", "no_namespaces"])
def test_an_exercise_another_allows_is_sealed_in_its_own_kernel(image07, no_namespaces):
    nb = json.loads((REPO / "solutions" / "07_closed_chains_ik.ipynb").read_text())
    honest, _ = grade(image07, json.dumps(nb), no_namespaces, "07_closed_chains_ik")
    assert all(t["status"] == "passed" for t in honest["tests"]), [t["name"] for t in honest["tests"]
                                                                   if t["status"] != "passed"]
    assert "graded in a second kernel" in honest["extra_data"]["isolation"]["reference"]
    nb["cells"].append({"cell_type": "code", "metadata": {}, "execution_count": None, "outputs": [],
                        "source": COPIED_REFERENCE})
    copier, _ = grade(image07, json.dumps(nb), no_namespaces, "07_closed_chains_ik")
    tests = {t["name"]: t for t in copier["tests"]}
    assert tests["planar_jacobian"]["score"] == 0 and "calls reference" in tests["planar_jacobian"]["tags"]
    assert tests["dls_ik"]["status"] == "passed"          # it may still use ref.planar_jacobian
