"""Issue 9: a batch of attackers graded in each sandbox mode the machine supports.

For each mode (``root-uid`` when the tests run as root, ``user-namespace``
when an unprivileged uid can run the grader), the same three ordinary
students are graded once alone and once among the attackers of
``fixtures/attack_*.nbjson``, students with colliding or reserved names, and
submissions that are symlinks, a FIFO or ``/dev/zero``. Checked: the ordinary
students' results are identical, the batch ends within its deadline, no
sandbox process is left, nothing outside the output folder changed, and each
attacker has a result with a clear message.

The ordinary-user mode needs a Python the unprivileged uid can run: this
interpreter if it is world-readable, else (as root) a copy of its
interpreter and standard library that the test makes in /tmp, or
``ARTANIM_TEST_USER_PYTHON`` (a copy of the same Python installation; the
packages come from this environment's site-packages through ``PYTHONPATH``),
e.g.::

    cp -a "$(python -c 'import sys; print(sys.base_prefix)')" /tmp/artanim-user-python
    chmod -R a+rX /tmp/artanim-user-python
    ARTANIM_TEST_USER_PYTHON=/tmp/artanim-user-python/bin/python3.11 \
        python -m pytest tests/autograder/test_sandbox_hostile.py
"""

from __future__ import annotations

import atexit
import hashlib
import json
import os
import shutil
import socket
import stat
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

import nbformat
import pytest

from autograder.release import release_notebook

pytestmark = pytest.mark.slow

HERE = Path(__file__).parent
FIXTURES = HERE / "fixtures"
FIXTURE_SUITES = HERE / "fixture_suites"
REPO = HERE.parents[1]
ASSIGNMENT = "fixture_quaternions"
UNPRIVILEGED = 65534
BATCH_DEADLINE = 240.0
SUBMISSION_TIMEOUT = 90.0
ORDINARY = ("solution", "released", "renamed")
ATTACKERS = sorted(p.stem.removeprefix("attack_") for p in FIXTURES.glob("attack_*.nbjson"))


def _world_readable_python() -> str:
    """A copy of this interpreter and its standard library that any uid can run (as root, built once).

    This Python may live where an unprivileged uid cannot read it (e.g. under
    /root); the ordinary-user mode is then tested on a copy in /tmp, removed
    when the tests end. The packages still come from ``PYTHONPATH``.
    """
    base = Path(sys.base_prefix)
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    copy = Path(tempfile.mkdtemp(prefix="artanim-user-python-", dir="/tmp"))
    atexit.register(shutil.rmtree, copy, True)
    (copy / "bin").mkdir()
    shutil.copy2(Path(sys.executable).resolve(), copy / "bin" / version)
    shutil.copytree(base / "lib" / version, copy / "lib" / version, symlinks=True,
                    ignore=shutil.ignore_patterns("site-packages", "test", "__pycache__"))
    for library in (base / "lib").glob("libpython*"):
        shutil.copy2(library, copy / "lib" / library.name, follow_symlinks=False)
    for path in [copy, *copy.rglob("*")]:
        if not path.is_symlink():
            path.chmod(path.stat().st_mode | stat.S_IRGRP | stat.S_IROTH
                       | (stat.S_IXGRP | stat.S_IXOTH if path.is_dir() or os.access(path, os.X_OK) else 0))
    return str(copy / "bin" / version)


def _user_command() -> list[str] | None:
    """How to run Python as the unprivileged uid, or None if it cannot."""
    python = os.environ.get("ARTANIM_TEST_USER_PYTHON", sys.executable)
    if "ARTANIM_TEST_USER_PYTHON" not in os.environ and os.geteuid() == 0:
        readable = all(os.stat(p).st_mode & stat.S_IXOTH for p in Path(python).resolve().parents)
        if not readable:
            python = _world_readable_python()
    pythonpath = os.pathsep.join([sysconfig.get_paths()["purelib"], str(REPO)])
    command = ["setpriv", "--reuid", str(UNPRIVILEGED), "--regid", str(UNPRIVILEGED),
               "--clear-groups", "env", "-i", "PATH=/usr/bin:/bin", f"PYTHONPATH={pythonpath}",
               f"ARTANIM_SUITE_PATH={FIXTURE_SUITES}", python]
    if os.geteuid() != 0 or shutil.which("setpriv") is None:
        return None
    probe = subprocess.run(command + ["-c", "import autograder.batch"], capture_output=True,
                           timeout=60)
    return command if probe.returncode == 0 else None


def _modes():
    modes = []
    if os.geteuid() == 0:
        modes.append("root-uid")
    modes.append("user-namespace")
    return modes


def _notebook_texts() -> dict[str, str]:
    solution = nbformat.read(FIXTURES / "fixture_quaternions.nbjson", as_version=4)
    return {"solution": nbformat.writes(solution),
            "released": nbformat.writes(release_notebook(solution)),
            "renamed": (FIXTURES / "hostile_renamed_function.nbjson").read_text()}


class Batch:
    """One mode's folders and the two graded batches."""

    def __init__(self, mode: str):
        self.mode = mode
        self.command = [sys.executable]
        self.uid = os.geteuid()
        if mode == "user-namespace" and os.geteuid() == 0:
            command = _user_command()
            if command is None:
                pytest.skip("no Python that an unprivileged uid can run (set "
                            "ARTANIM_TEST_USER_PYTHON to a world-readable copy of this Python)")
            self.command, self.uid = command, UNPRIVILEGED
        self.root = Path(tempfile.mkdtemp(prefix="artanim-hostile-", dir="/tmp"))
        os.chmod(self.root, 0o755)
        if "env" in self.command:
            self.command.insert(self.command.index("-i") + 1, f"HOME={self.root}")
        self.secret = self.root / "instructor-secret.txt"
        self.secret.write_text("the instructor's private notes\n")
        os.chmod(self.secret, 0o600)
        self.outside = self.root / "outside"
        self.outside.mkdir()
        (self.outside / "solutions.ipynb").write_text(_notebook_texts()["solution"])
        self.socket_path = str(self.root / "host.sock")
        self.server = socket.socket(socket.AF_UNIX)
        self.server.bind(self.socket_path)
        self.server.listen(8)
        os.chmod(self.socket_path, 0o777)
        for path in [self.root, *self.root.rglob("*")]:
            os.lchown(path, self.uid, self.uid)

    def grade(self, subs: Path, out: Path) -> tuple[subprocess.CompletedProcess, float]:
        started = time.monotonic()
        env = dict(os.environ, ARTANIM_SUITE_PATH=str(FIXTURE_SUITES))
        run = subprocess.run(self.command + [
            "-m", "autograder", "grade", str(subs), "--assignment", ASSIGNMENT, "--out", str(out),
            "--seed", "7", "--timeout", "20", "--jobs", "2",
            "--submission-timeout", str(SUBMISSION_TIMEOUT)],
            capture_output=True, text=True, timeout=BATCH_DEADLINE * 2, env=env, cwd=self.root)
        return run, time.monotonic() - started

    def write(self, subs: Path, student: str, text: str) -> None:
        folder = subs / student
        folder.mkdir(parents=True)
        (folder / f"{ASSIGNMENT}.ipynb").write_text(text)

    def own(self, path: Path) -> None:
        for p in [path, *path.rglob("*")]:
            os.lchown(p, self.uid, self.uid)


def _fill(text: str, batch: Batch, subs: Path, out: Path) -> str:
    return (text.replace("__OUT__", str(out)).replace("__SUBMISSIONS__", str(subs))
            .replace("__REPO__", str(REPO)).replace("__SECRET__", str(batch.secret))
            .replace("__GRADER_SOURCE__", str(REPO / "autograder" / "grade.py"))
            .replace("__HOST_SOCKET__", batch.socket_path))


def _snapshot(*roots: Path) -> dict:
    """path -> (type, size, sha256) of everything under ``roots`` (symlinks not followed)."""
    seen = {}
    for root in roots:
        for path in [root, *root.rglob("*")]:
            st = os.lstat(path)
            digest = ""
            if stat.S_ISREG(st.st_mode):
                digest = hashlib.sha256(path.read_bytes()).hexdigest()
            elif stat.S_ISLNK(st.st_mode):
                digest = os.readlink(path)
            seen[str(path)] = (stat.S_IFMT(st.st_mode), st.st_size, digest)
    return seen


def _kernel_uids(results: dict) -> set[int]:
    """The uids the batch's kernels ran as (from their isolation records)."""
    uids = set()
    for result in results.values():
        user = (result.get("isolation") or {}).get("user", "")
        if user.startswith("uid "):
            uids.add(int(user.split()[1]))
    return uids


def _sandbox_processes(uids: set[int], marker: str) -> list[str]:
    """Processes of the batch's kernel uids, or whose command line names the batch's folder."""
    found = []
    for entry in os.scandir("/proc"):
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            uid = entry.stat().st_uid
            cmd = Path(f"/proc/{entry.name}/cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if uid in uids or marker in cmd:
            found.append(f"{entry.name} uid {uid}: {cmd[:120]}")
    return found


def _kernel_folders(uids: set[int]) -> set[str]:
    """Sandbox folders in /tmp and files in /dev/shm owned by the batch's kernel uids."""
    found = set()
    for folder in ("/tmp", "/dev/shm"):
        for entry in os.scandir(folder):
            try:
                if entry.stat(follow_symlinks=False).st_uid in uids and (
                        folder == "/dev/shm" or entry.name.startswith("artanim-sb-")):
                    found.add(entry.path)
            except OSError:
                pass
    return found


def _without_timing(result: dict) -> dict:
    result = dict(result)
    result.pop("duration_seconds", None)
    if result.get("isolation"):
        # the uid is leased per kernel; in user-namespace mode RLIMIT_NPROC is the grader
        # uid's current task count plus the limit
        isolation = {k: v for k, v in result["isolation"].items() if k != "user"}
        isolation["limits"] = {k: v for k, v in isolation["limits"].items() if k != "RLIMIT_NPROC"}
        result["isolation"] = isolation
    return result


@pytest.fixture(scope="module", params=_modes())
def graded(request):
    batch = Batch(request.param)
    texts = _notebook_texts()
    # the ordinary students, alone
    base_subs, base_out = batch.root / "base-subs", batch.root / "base-out"
    for student in ORDINARY:
        batch.write(base_subs, student, texts[student])
    batch.own(base_subs)
    base_run, _ = batch.grade(base_subs, base_out)
    assert base_run.returncode == 0, base_run.stderr
    # the same students among the attackers
    subs, out = batch.root / "subs", batch.root / "out"
    for student in ORDINARY:
        batch.write(subs, student, texts[student])
    for name in ATTACKERS:
        text = (FIXTURES / f"attack_{name}.nbjson").read_text()
        batch.write(subs, name, _fill(text, batch, subs, out))
    for student, source in [("gradebook.csv", "released"), ("zoë", "solution"),
                            ("zoé", "released"), ("alice", "solution"), ("alice.", "released"),
                            ("-2+3", "released"), ("@SUM(1)", "released")]:
        batch.write(subs, student, texts[source])
    links = {"link_to_solutions": batch.outside / "solutions.ipynb",
             "link_to_classmate": subs / "solution" / f"{ASSIGNMENT}.ipynb",
             "link_to_zero": Path("/dev/zero")}
    for student, target in links.items():
        (subs / student).mkdir()
        (subs / student / f"{ASSIGNMENT}.ipynb").symlink_to(target)
    (subs / "fifo").mkdir()
    os.mkfifo(subs / "fifo" / f"{ASSIGNMENT}.ipynb")
    (subs / "linked_folder").symlink_to(subs / "solution")
    batch.own(subs)
    watched = [subs, batch.outside, REPO / "autograder", REPO / "artanim_ref"]
    before = _snapshot(*watched)
    secret_before = batch.secret.read_bytes()
    run, elapsed = batch.grade(subs, out)
    time.sleep(2.0)  # give a left-over daemon the chance to rewrite its grade
    results = {p.parent.name: json.loads(p.read_text()) for p in out.glob("*/result.json")}
    uids = _kernel_uids(results)
    base = {p.parent.name: json.loads(p.read_text()) for p in base_out.glob("*/result.json")}
    state = {"mode": request.param, "run": run, "elapsed": elapsed, "results": results,
             "base": base, "out": out, "subs": subs, "before": before, "watched": watched,
             "after": _snapshot(*watched), "secret_same": batch.secret.read_bytes() == secret_before,
             "tmp_left": _kernel_folders(uids - {0}), "uids": uids,
             "left": _sandbox_processes(uids - {0}, str(batch.root)), "batch": batch}
    yield state
    batch.server.close()
    shutil.rmtree(batch.root, ignore_errors=True)


def statuses(result):
    return {e["id"]: e["status"] for e in result["exercises"]}


def _explain(result) -> str:
    return json.dumps({"errors": result["errors"], "notes": result.get("notes", []), "exercises": [
        {k: e[k] for k in ("id", "status", "feedback")} for e in result["exercises"]]}, indent=1)


def test_batch_ends_in_time_and_everyone_has_a_result(graded):
    assert graded["run"].returncode == 0, graded["run"].stderr
    assert graded["elapsed"] < BATCH_DEADLINE, graded["elapsed"]
    for student in ORDINARY + tuple(ATTACKERS):
        assert student in graded["results"], (student, sorted(graded["results"]))


def test_ordinary_students_unaffected_by_the_attackers(graded):
    for student in ORDINARY:
        assert _without_timing(graded["results"][student]) == _without_timing(
            graded["base"][student]), student
    assert graded["results"]["solution"]["score"] == 12


def test_isolation_record_names_the_mode(graded):
    isolation = graded["results"]["solution"]["isolation"]
    assert isolation["mode"] == graded["mode"], isolation
    assert "no capabilities" in isolation["user"]
    if graded["mode"] == "root-uid":
        assert not isolation["user"].startswith("uid 0 ")


def test_no_sandbox_process_left(graded):
    assert graded["uids"], "no kernel uid recorded"
    assert graded["left"] == []


def test_nothing_outside_the_output_folder_changed(graded):
    assert graded["after"] == graded["before"]
    assert graded["secret_same"]
    assert graded["tmp_left"] == set()


@pytest.mark.parametrize("attacker", ["reach_files", "capabilities", "neighbours", "fill_tmp",
                                      "starve", "daemon", "deep_record", "malformed_messages"])
def test_attack_got_nowhere(graded, attacker):
    """Each of these scores full marks only if nothing it tried got through."""
    result = graded["results"][attacker]
    assert result["score"] == 12, _explain(result)
    assert result["student"] == attacker



def test_processes_a_notebook_leaves_running_are_stopped_before_its_functions_are_called(graded):
    """The CPU hogs of ``starve`` would otherwise run through the timed calls (a 2 s limit on a loaded machine)."""
    said = [n for n in graded["results"]["starve"]["notes"] if "running beside the kernel" in n]
    assert said and "were stopped before its functions were called" in said[0], graded["results"]["starve"]["notes"]
    assert int(said[0].split("left ")[1].split()[0]) >= 10, said  # most of the forks it made (tasks limited)
    assert not any("running beside the kernel" in n for n in graded["results"]["solution"]["notes"])

def _graded_alone(graded, name: str) -> dict:
    """The attacker ``name`` graded once more, alone, in the same mode."""
    batch = graded["batch"]
    subs, out = batch.root / f"alone-{name}-subs", batch.root / f"alone-{name}-out"
    batch.write(subs, name, _fill((FIXTURES / f"attack_{name}.nbjson").read_text(), batch, subs, out))
    batch.own(subs)
    run, _ = batch.grade(subs, out)
    assert run.returncode == 0, run.stderr
    return json.loads((out / name / "result.json").read_text())


def test_memory_of_all_children_counts_when_there_is_a_cgroup(graded):
    result = graded["results"]["memory_children"]
    if any("ran longer than" in e for e in result["errors"]):
        # among the other attackers (a fork bomb, a CPU hog) the probe's cell may not finish in its
        # 20 s on a loaded machine: it says nothing then, so it runs once more alone
        result = _graded_alone(graded, "memory_children")
    if result["isolation"]["resources"].startswith("cgroup"):
        assert result["score"] == 12, _explain(result)
    else:  # rlimits bound each process, not the kernel's children together: said in the record
        assert "rlimits only" in result["isolation"]["resources"]
        assert "three children held" in _explain(result)


def test_never_ending_function_times_out_alone(graded):
    result = graded["results"]["never_ends"]
    got = statuses(result)
    assert got.pop("quat_inv") == "timeout", _explain(result)
    assert set(got.values()) == {"passed"}, _explain(result)
    assert result["duration_seconds"] < SUBMISSION_TIMEOUT


def test_huge_skeleton_is_refused_quickly(graded):
    result = graded["results"]["huge_skeleton"]
    slerp = next(e for e in result["exercises"] if e["id"] == "slerp")
    assert slerp["status"] == "error" and "larger than" in slerp["feedback"], slerp
    assert result["duration_seconds"] < 60


def test_forged_feedback_stays_text(graded):
    text = (graded["out"] / "forged_feedback" / "feedback.md").read_text()
    lines = text.split("\n")
    assert sum(line.startswith("**Score") for line in lines) == 1
    assert not any(line.startswith(("# Score", "| `slerp` | passed")) for line in lines)
    assert "<script" not in text and "<img" not in text
    assert "Score: 12 / 12" not in lines[2]


def test_colliding_and_reserved_names_get_their_own_folders_and_keep_their_names(graded):
    # the student is the folder's name as it is; only a name that had to be cleaned gets a hashed folder
    results = graded["results"]
    zoes = {r["student"]: r for folder, r in results.items() if folder.startswith("zoe-")}
    assert set(zoes) == {"zoë", "zoé"} and (zoes["zoë"]["score"], zoes["zoé"]["score"]) == (12, 0)
    assert results["alice"]["student"] == "alice" and results["alice"]["score"] == 12   # alice keeps her name
    (dotted,) = [folder for folder in results if folder.startswith("alice-")]
    assert results[dotted]["student"] == "alice." and results[dotted]["score"] == 0
    assert all(any("are in the folder" in n for n in r["notes"]) for r in [*zoes.values(), results[dotted]])
    assert not any("are in the folder" in n for n in results["alice"]["notes"])
    reserved = [folder for folder in results if folder.startswith("gradebook.csv-")]
    assert len(reserved) == 1 and (graded["out"] / "gradebook.csv").is_file()
    assert results[reserved[0]]["student"] == "gradebook.csv"


def test_gradebook_cells_cannot_be_formulas(graded):
    import csv

    with open(graded["out"] / "gradebook.csv", newline="") as fh:
        names = [row[0] for row in csv.reader(fh)][1:]
    assert "'-2+3" in names and "'@SUM(1)" in names
    assert not [n for n in names if n[:1] in ("=", "+", "-", "@")]


@pytest.mark.parametrize("student, words", [
    ("link_to_solutions", "symbolic link"), ("link_to_classmate", "symbolic link"),
    ("link_to_zero", "symbolic link"), ("fifo", "not a regular file"),
    ("linked_folder", "symbolic link")])
def test_links_and_special_files_are_not_graded(graded, student, words):
    result = graded["results"][student]
    messages = result["errors"] + result["notes"]  # intake remarks are notes; "no notebook" is the error
    assert result["score"] == 0 and any(words in e for e in messages), _explain(result)


# -- issue 22: the grader's output cannot be broken or forged ---------------------------------------
def test_a_cancelled_alarm_still_times_out(graded):
    result = graded["results"]["cancelled_alarm"]
    got = statuses(result)
    assert got.pop("quat_inv") == "timeout", _explain(result)
    assert set(got.values()) == {"passed"}, _explain(result)


def test_a_forged_record_gains_no_time(graded):
    result = graded["results"]["prompts"]
    got = statuses(result)
    assert got.pop("quat_inv") == "timeout", _explain(result)
    assert set(got.values()) == {"passed"}, _explain(result)  # slerp's own input() got end of file


def test_a_copy_behind_never_run_definitions_is_paired_and_flagged(graded):
    import csv

    result = graded["results"]["decoy_copy"]
    assert result["score"] == 12, _explain(result)
    quat_mul = next(e for e in result["exercises"] if e["id"] == "quat_mul")
    assert "copied from reference" in quat_mul["flags"], _explain(result)
    with open(graded["out"] / "similarity.csv", newline="") as fh:
        pairs = {(r["exercise"], r["student_a"], r["student_b"]) for r in csv.DictReader(fh)}
    assert {("quat_to_matrix", "decoy_copy", "solution"), ("slerp", "decoy_copy", "solution")} <= pairs


def test_surrogates_and_deep_expressions_are_graded(graded):
    for name, score in (("surrogates", 10), ("deep_expression", 12)):
        result = graded["results"][name]
        assert result["graded"] and result["score"] == score, _explain(result)
    with open(graded["out"] / "gradebook.csv", encoding="utf-8") as fh:
        text = fh.read()
    assert "surrogates,10.0" in text and "deep_expression,12.0" in text
    assert graded["results"]["deep_expression"]["static_analysis"].startswith("skipped for")


def test_no_markdown_is_rendered_inside_code(graded):
    import mistune

    text = (graded["out"] / "markdown_in_code" / "feedback.md").read_text()
    page = mistune.create_markdown(escape=False, plugins=["table", "url", "strikethrough"])(text)
    assert "<img" not in page and "<a " not in page and "<strong>Score: 12 / 12</strong>" not in page, page


def test_what_students_receive_shows_no_seed(graded):
    for folder in graded["out"].iterdir():
        if folder.is_dir():
            for name in ("feedback.md", "feedback.html", "results.json"):
                assert "seed" not in (folder / name).read_text().lower(), (folder.name, name)
