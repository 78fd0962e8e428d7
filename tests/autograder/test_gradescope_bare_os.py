"""The Gradescope bundle on a bare OS: minimal Debian 12 and Ubuntu 22.04 roots with only python3 installed.

``debootstrap --variant=minbase --include=python3`` builds each root: Debian
bookworm from the mirror apt uses here, Ubuntu jammy (Gradescope's base
images are Ubuntu) from ``http://archive.ubuntu.com/ubuntu``, checked with
the Ubuntu archive keyring when the host has it
(``/usr/share/keyrings/ubuntu-archive-keyring.gpg``) and otherwise without
(``--no-check-gpg``: the root is only a test image). ``setup.sh`` and
``run_autograder`` run inside it with ``chroot``, as root, on a good and a
broken submission and on a resubmission whose score depends on the cases
(it must be the same: the class seed); then once more where the grader
cannot create namespaces (a user namespace that maps uids 0-65535 to
themselves, nested namespaces disabled and ``CAP_SYS_ADMIN`` dropped: what
an unprivileged container gives). Each image must hold the versions that
``autograder/gradescope-constraints.txt`` pins for its Python (3.11, 3.10).

The bootstrapped roots (python3 only) and pip's and apt's download caches are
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
ROOTS = ("bookworm", "jammy")
UBUNTU_MIRROR = "http://archive.ubuntu.com/ubuntu"
UBUNTU_KEYRING = Path("/usr/share/keyrings/ubuntu-archive-keyring.gpg")
HOST_CA = "/etc/ssl/certs/artanim-host-ca.crt"
HALF_RIGHT_SLERP = """def slerp(q0, q1, t):
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    if t > 0.5:
        return q0
    if np.dot(q0, q1) < 0:
        q1 = -q1
    omega = 2.0 * np.arctan2(np.linalg.norm(q1 - q0), np.linalg.norm(q1 + q0))
    if omega < 1e-6:
        q = (1 - t) * q0 + t * q1
        return q / np.linalg.norm(q)
    return (np.sin((1 - t) * omega) * q0 + np.sin(t * omega) * q1) / np.sin(omega)
"""
"""Right only for t <= 0.5: its score depends on the random cases."""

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


def bare_root_tarball(suite: str = "bookworm") -> Path:
    """A tarball of ``debootstrap --variant=minbase`` plus python3, built once and cached."""
    tarball = CACHE / f"{suite}-minbase-python3.tar"
    if tarball.is_file():
        return tarball
    CACHE.mkdir(parents=True, exist_ok=True)
    build = CACHE / f"bootstrap-{suite}.tmp"
    shutil.rmtree(build, ignore_errors=True)
    if suite == "jammy":
        check = [f"--keyring={UBUNTU_KEYRING}"] if UBUNTU_KEYRING.is_file() else ["--no-check-gpg"]
        command = ["debootstrap", "--variant=minbase", "--include=python3", "--components=main,universe", *check,
                   suite, str(build), UBUNTU_MIRROR]
    else:
        command = ["debootstrap", "--variant=minbase", "--include=python3", suite, str(build), debian_mirror()]
    done = subprocess.run(command, capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, f"debootstrap {suite} failed:\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"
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
def secret(tmp_path_factory) -> Path:
    from autograder.seed import create_secret

    return create_secret(tmp_path_factory.mktemp("secret") / "course-secret")


@pytest.fixture(scope="module", params=ROOTS)
def image(request, requirements, secret, tmp_path_factory):
    """A bare root with the bundle unpacked and ``setup.sh`` run, as Gradescope builds its image."""
    return build_image(tmp_path_factory, ASSIGNMENT, request.param, secret)


def build_image(tmp_path_factory, assignment: str, suite: str = "bookworm", secret: Path | None = None) -> Path:
    root = tmp_path_factory.mktemp(f"bare_root_{suite}")
    subprocess.run(["tar", "-C", str(root), "-xf", str(bare_root_tarball(suite))], check=True, timeout=300)
    for name in ("resolv.conf", "hosts"):
        shutil.copy(f"/etc/{name}", root / "etc" / name)
    host_ca = os.environ.get("PIP_CERT") or "/etc/ssl/certs/ca-certificates.crt"
    if Path(host_ca).is_file():
        (root / HOST_CA.lstrip("/")).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(host_ca, root / HOST_CA.lstrip("/"))
    assert in_root(root, "python3 -m pip --version").returncode != 0, "the bare root must have no pip"
    bundle = tmp_path_factory.mktemp("bundle") / "autograder.zip"
    env = dict(os.environ, ARTANIM_COURSE_SECRET_FILE=str(secret)) if secret else None
    done = subprocess.run([sys.executable, "-m", "autograder", "gradescope", "--assignment", assignment,
                           "-o", str(bundle)], capture_output=True, text=True, cwd=REPO, env=env)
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


def namespace_mode(root: Path) -> str:
    """The mode the grader picks in ``root`` when it may create namespaces: ``root-uid``, except where the
    image's bubblewrap is too old for the sandbox's options (Ubuntu 22.04's 0.6: no sized tmpfs)."""
    version = in_root(root, "bwrap --version").stdout.split()[-1]
    return "root-uid" if tuple(map(int, version.split(".")[:2])) >= (0, 7) else "single-student-uid"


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
    _check_good(good, folder, namespace_mode(image))
    broken, _ = grade(image, "{ this is not json")
    _check_broken(broken)


def test_a_resubmission_scores_the_same(image):
    nb = json.loads((REPO / "solutions" / f"{ASSIGNMENT}.ipynb").read_text())
    nb["cells"].append({"cell_type": "code", "metadata": {}, "execution_count": None, "outputs": [],
                        "source": HALF_RIGHT_SLERP})
    scores = []
    for _ in range(2):
        results, _ = grade(image, json.dumps(nb))
        scores.append({t["name"]: t["score"] for t in results["tests"]})
    assert scores[0] == scores[1]
    assert 0 < scores[0]["slerp"] < 3, "the test needs a score that depends on the cases"


def test_the_image_holds_the_pinned_versions(image):
    from autograder.lock import LOCK, parse

    code = ("import sys, importlib.metadata as m; print(f'{sys.version_info[0]}.{sys.version_info[1]}'); "
            "print(m.version('numpy')); print(m.version('matplotlib')); print(m.version('ipykernel'))")
    done = in_root(image, f'/autograder/venv/bin/python -c "{code}"')
    assert done.returncode == 0, done.stderr
    python, numpy, matplotlib, ipykernel = done.stdout.split()
    pins = parse(LOCK.read_text())
    line = max((p for p in pins if tuple(map(int, p.split("."))) <= tuple(map(int, python.split(".")))),
               key=lambda v: tuple(map(int, v.split("."))))
    assert (numpy, matplotlib, ipykernel) == (pins[line]["numpy"], pins[line]["matplotlib"], pins[line]["ipykernel"])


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
        attempts[pattern] = "read" if "def quat_mul(" in text else "sealed copy"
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
    _check_good(results, folder, mode="single-student-uid" if no_namespaces else namespace_mode(image))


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
def image07(requirements, secret, tmp_path_factory):
    return build_image(tmp_path_factory, "07_closed_chains_ik", "bookworm", secret)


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
