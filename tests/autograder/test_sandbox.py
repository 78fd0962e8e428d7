"""The sandbox's parts, one at a time: overlays, uid leases, refusal, cleanup, intake, outputs."""

from __future__ import annotations

import csv
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from autograder import sandbox
from autograder.batch import GraderError, check_folders, find_submissions
from autograder.feedback import markdown
from autograder.grade import Calls, record_of
from autograder.gradebook import neutralise, rows
from autograder.sandbox import Kernel, Limits, SandboxUnavailable, UidLease, select_mode
from autograder.student import codec

HERE = Path(__file__).parent
FIXTURES = HERE / "fixtures"
FIXTURE_SUITES = HERE / "fixture_suites"


def _isolated() -> bool:
    try:
        return select_mode(Limits()) in ("root-uid", "user-namespace")
    except SandboxUnavailable:
        return False


needs_sandbox = pytest.mark.skipif(not _isolated(), reason="bubblewrap cannot isolate here")


def _run(kernel: Kernel, code: str) -> dict:
    """Run ``code`` that assigns ``answer``; bring ``answer`` back as JSON through a file."""
    path = kernel.new_file("answer")
    outcome = kernel.execute(code + f"\nopen({str(path)!r}, 'w').write(__import__('json')"
                             ".dumps(answer))", 30)
    assert outcome.status == "ok", outcome
    return json.loads(path.read_text())


@needs_sandbox
def test_overlay_is_seen_read_only_over_the_real_folder(tmp_path):
    sealed = tmp_path / "sealed"
    sealed.mkdir()
    (sealed / "__init__.py").write_text("SEALED = True\n")
    os.chmod(sealed / "__init__.py", 0o666)  # writable by anyone: only the mount stops a write
    os.chmod(tmp_path, 0o755)
    real = sandbox._package_dir("artanim_ref")
    with Kernel(overlays=[(str(sealed), real)]) as kernel:
        answer = _run(kernel, f"""import os
answer = {{"files": sorted(os.listdir({real!r}))}}
import artanim_ref
answer["sealed"] = getattr(artanim_ref, "SEALED", False)
try:
    open({real!r} + "/__init__.py", "a").close()
    answer["writable"] = True
except OSError as exc:
    answer["writable"] = exc.strerror""")
    assert answer == {"files": ["__init__.py"], "sealed": True, "writable": "Read-only file system"}


def test_overlay_arguments_are_checked(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        Kernel(overlays=[(str(tmp_path / "nope"), "/x")])
    with pytest.raises(ValueError, match="absolute"):
        Kernel(overlays=[(str(tmp_path), "relative/path")])
    with pytest.raises(ValueError, match="pair"):
        Kernel(overlays=[str(tmp_path)])


@needs_sandbox
def test_python_path_is_searched_first_and_read_only(tmp_path):
    folder = tmp_path / "strict"
    (folder / "artanim_ref").mkdir(parents=True)
    (folder / "artanim_ref" / "__init__.py").write_text("STRICT = True\n")
    os.chmod(folder / "artanim_ref" / "__init__.py", 0o666)
    for path in (tmp_path, folder, folder / "artanim_ref"):
        os.chmod(path, 0o755)
    with Kernel(python_path=[str(folder)]) as kernel:
        answer = _run(kernel, f"""import artanim_ref
answer = {{"strict": getattr(artanim_ref, "STRICT", False)}}
try:
    open({str(folder / "artanim_ref" / "__init__.py")!r}, "a").close()
    answer["writable"] = True
except OSError as exc:
    answer["writable"] = exc.strerror""")
    assert answer == {"strict": True, "writable": "Read-only file system"}


def test_python_path_arguments_are_checked(tmp_path):
    with pytest.raises(ValueError, match="existing absolute folder"):
        Kernel(python_path=["relative"])
    with pytest.raises(ValueError, match="existing absolute folder"):
        Kernel(python_path=[str(tmp_path / "nope")])


@needs_sandbox
def test_kernel_sees_no_project_no_other_process_and_has_no_capabilities():
    repo = str(HERE.parents[1])
    with Kernel() as kernel:
        answer = _run(kernel, f"""import os
status = dict(l.split(':', 1) for l in open('/proc/self/status') if ':' in l)
answer = {{"project": sorted(os.listdir({repo!r})), "cap": int(status['CapEff'], 16),
          "procs": len([p for p in os.listdir('/proc') if p.isdigit()]),
          "uid": os.getuid(), "tmp": os.statvfs('/tmp').f_blocks * os.statvfs('/tmp').f_frsize}}""")
        isolation = kernel.isolation
    environment = {Path(sys.prefix).name} if Path(sys.prefix).parent == HERE.parents[1] else set()
    assert set(answer["project"]) == {"artanim_ref", "autograder"} | environment
    assert answer["cap"] == 0 and answer["procs"] <= 4
    assert answer["tmp"] == Limits().tmpfs_bytes
    if os.geteuid() == 0:
        assert isolation.mode == "root-uid" and answer["uid"] in sandbox.UID_RANGE


LEAVE_PROCESSES = """import os, time
def spin(seconds):
    end = time.time() + seconds
    while time.time() < end:
        pass
hog = os.fork()
if hog == 0:
    spin(60)
    os._exit(0)
relay = os.fork()
if relay == 0:  # a daemon: its own session, its parent gone
    os.setsid()
    if os.fork() == 0:
        spin(60)
        os._exit(0)
    os._exit(0)
os.waitpid(relay, 0)
time.sleep(0.3)
"""


def _processes_left(kernel: Kernel) -> int:
    return len(kernel._strays())


@needs_sandbox
def test_processes_left_beside_the_kernel_are_stopped_and_the_kernel_lives_on():
    with Kernel() as kernel:
        assert kernel.stop_strays() == 0
        assert kernel.execute(LEAVE_PROCESSES, 30).status == "ok"
        assert _processes_left(kernel) == 2  # the hog and the daemon (the relay is gone)
        assert kernel.stop_strays() == 2
        assert _processes_left(kernel) == 0
        answer = _run(kernel, "answer = os.waitpid(hog, 0)[1]")
        assert os.WIFSIGNALED(answer) and os.WTERMSIG(answer) == signal.SIGKILL
        assert kernel.alive and kernel.stop_strays() == 0


@pytest.mark.skipif(os.geteuid() != 0, reason="uid leases are for a root grader")
def test_uid_leases_are_exclusive_across_processes():
    held = [UidLease(range(64990, 64993)) for _ in range(2)]
    try:  # a failure must not keep the uids leased for the rest of the run
        assert held[0].uid != held[1].uid
        code = ("from autograder.sandbox import UidLease\n"
                "print(UidLease(range(64990, 64993)).uid)\n"
                "try:\n    UidLease(range(64990, 64993))\nexcept Exception as exc:\n    print(exc)")
        run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
        third, message = run.stdout.split("\n")[:2]
        assert int(third) not in {h.uid for h in held}
        assert "no free sandbox uid" in message
    finally:
        for lease in held:
            lease.release()
    last = UidLease(range(64990, 64991))
    try:
        assert last.uid == 64990
    finally:
        last.release()


def test_without_bubblewrap_the_grader_refuses_unless_trusted(monkeypatch):
    monkeypatch.setattr(sandbox.shutil, "which", lambda name: None)
    with pytest.raises(SandboxUnavailable, match="--unsafe-trusted-no-sandbox"):
        select_mode(Limits())
    assert select_mode(Limits(unsafe_trusted_no_sandbox=True)) == "unisolated-trusted"


def test_trusted_mode_says_so_in_the_isolation_record(monkeypatch):
    monkeypatch.setattr(sandbox.shutil, "which", lambda name: None)
    with Kernel(Limits(unsafe_trusted_no_sandbox=True)) as kernel:
        assert kernel.execute("x = 1", 20).status == "ok"
        record = kernel.isolation.to_dict()
    assert record["mode"] == "unisolated-trusted" and "UNISOLATED" in record["user"]


def test_cli_refuses_without_sandbox_and_names_the_option(tmp_path):
    subs = tmp_path / "subs" / "ann"
    subs.mkdir(parents=True)
    (subs / "a.ipynb").write_text((FIXTURES / "fixture_quaternions.nbjson").read_text())
    env = dict(os.environ, PATH="/nonexistent", ARTANIM_SUITE_PATH=str(FIXTURE_SUITES))
    run = subprocess.run([sys.executable, "-m", "autograder", "grade", str(tmp_path / "subs"),
                          "--assignment", "fixture_quaternions", "--out", str(tmp_path / "out")],
                         capture_output=True, text=True, env=env, timeout=120)
    assert run.returncode == 2
    assert "bubblewrap" in run.stderr and "--unsafe-trusted-no-sandbox" in run.stderr
    assert not (tmp_path / "out").exists()


@needs_sandbox
def test_no_kernel_outlives_a_killed_grader(tmp_path):
    marker = tmp_path / "started"
    code = (f"from autograder.sandbox import Kernel\nk = Kernel().start()\n"
            f"k.execute('import os\\nif os.fork() == 0:\\n    os.setsid()\\n    import time\\n"
            f"    time.sleep(600)', 20)\n"
            f"open({str(marker)!r}, 'w').write(str(k.km.provisioner.process.pid))\n"
            "import time\ntime.sleep(600)")
    grader = subprocess.Popen([sys.executable, "-c", code])
    for _ in range(600):
        if marker.exists() and marker.read_text():
            break
        time.sleep(0.1)
    outer = int(marker.read_text())
    children = _descendants(outer)
    assert children, "the sandbox had no process"
    os.kill(grader.pid, signal.SIGKILL)
    grader.wait()
    for _ in range(100):
        alive = [p for p in [outer, *children] if os.path.exists(f"/proc/{p}")
                 and "zombie" not in _state(p)]
        if not alive:
            break
        time.sleep(0.1)
    assert alive == []


def _state(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/status").read_text().split("State:")[1].split("\n")[0].lower()
    except (OSError, IndexError):
        return "zombie"


def _descendants(pid: int) -> list[int]:
    out, frontier = [], [pid]
    while frontier:
        parent = frontier.pop()
        for entry in os.scandir("/proc"):
            if entry.name.isdigit():
                try:
                    ppid = int(Path(f"/proc/{entry.name}/stat").read_text().rsplit(")", 1)[1].split()[1])
                except (OSError, IndexError, ValueError):
                    continue
                if ppid == parent:
                    out.append(int(entry.name))
                    frontier.append(int(entry.name))
    return out


# -- decoding and records -------------------------------------------------
def test_skeleton_with_duplicate_last_name_is_refused_in_linear_time():
    n = codec.MAX_JOINTS
    names = [f"j{i}" for i in range(n - 1)] + [f"j{n - 2}"]
    payload = {"__type__": "Skeleton", "data": {"__dict__": {
        "names": names, "parents": [-1, *range(n - 1)], "offsets": [[0, 0, 0]] * n,
        "dofs": [""] * n}}}
    started = time.perf_counter()
    with pytest.raises(codec.CodecError, match="appears more than once"):
        codec.decode(payload)
    assert time.perf_counter() - started < 1.0
    payload["data"]["__dict__"]["names"] = [f"j{i}" for i in range(n + 1)]
    with pytest.raises(codec.CodecError, match="larger than"):
        codec.decode(payload)


def test_calls_of_an_exercise_without_cases_end_at_the_first_prompt():
    calls = Calls([], 2.0, lambda: 100.0)
    reply, wait = calls.respond("artanim-record {}")
    assert reply == "" and 0 < wait <= 1.0 and calls.records == []


def test_a_record_nested_deeply_or_too_large_is_no_record_and_not_fatal():
    deep = 'artanim-record {"i": 0, "status": "ok", "value": ' + "[" * 200_000 + "]" * 200_000 + "}"
    assert record_of(deep, 0) is None
    huge = 'artanim-record {"i": 0, "status": "ok", "value": "' + "x" * (codec.MAX_BYTES + 1) + '"}'
    assert record_of(huge, 0) is None
    assert record_of('artanim-record {"i": true, "status": "ok", "value": 1}', 1) is None
    assert record_of('artanim-record [0, 1]', 0) is None
    assert record_of('artanim-record {"i": 1, "status": "error", "error": "x"}', 1) == {
        "i": 1, "status": "error", "error": "x"}


# -- intake ---------------------------------------------------------------
def test_colliding_reserved_and_linked_submissions(tmp_path):
    subs = tmp_path / "subs"
    for name in ("zoë", "zoé", "carol", "carol.", "gradebook.csv", "dan", "zoë_ñúñez"):
        (subs / name).mkdir(parents=True)
        (subs / name / "a.ipynb").write_text("{}")
    (subs / "dan" / "b.ipynb").symlink_to(subs / "carol" / "a.ipynb")
    os.mkfifo(subs / "dan" / "c.ipynb")
    (subs / "eve").symlink_to(subs / "carol")
    found = {s.student: s for s in find_submissions([subs])}
    # the student is the folder's name as it is; only the output folder is made safe
    assert set(found) == {"zoë", "zoé", "carol", "carol.", "gradebook.csv", "dan", "eve", "zoë_ñúñez"}
    assert found["zoë_ñúñez"].folder == "zoe_nunez" and not found["zoë_ñúñez"].notes
    assert {found["zoë"].folder, found["zoé"].folder} == {"zoe-2752b886", "zoe-33b40fa2"}
    # a clean name keeps its folder beside one that cleans to it: only the changed one gets the hash
    assert found["carol"].folder == "carol" and not found["carol"].notes
    assert found["carol."].folder.startswith("carol-") and "'carol'" in found["carol."].notes[0]
    assert found["gradebook.csv"].folder.startswith("gradebook.csv-")
    assert [p.name for p in found["dan"].notebooks] == ["a.ipynb"]
    assert any("symbolic link" in n for n in found["dan"].problems)
    assert any("not a regular file" in n for n in found["dan"].problems)
    assert found["eve"].notebooks == [] and "symbolic link" in found["eve"].problems[0]


def test_folder_names_that_are_not_utf8_are_graded_and_written(tmp_path):
    subs = tmp_path / "subs"
    raw = os.fsencode(str(subs)) + b"/b\xe9a"          # Latin-1 "béa": not UTF-8
    os.makedirs(raw)
    with open(raw + b"/a.ipynb", "w") as fh:
        fh.write("{}")
    (sub,) = find_submissions([subs])
    assert sub.student == "b\ufffda" and sub.folder == "b_a"
    sub.student.encode("utf-8")                           # writable: no lone surrogate left


def test_output_inside_submissions_is_refused(tmp_path):
    (tmp_path / "subs").mkdir()
    with pytest.raises(GraderError, match="inside the submissions"):
        check_folders([tmp_path / "subs"], tmp_path / "subs" / "out")
    (tmp_path / "out" / "subs").mkdir(parents=True)
    with pytest.raises(GraderError, match="inside the output"):
        check_folders([tmp_path / "out" / "subs"], tmp_path / "out")
    check_folders([tmp_path / "subs"], tmp_path / "out")


# -- outputs --------------------------------------------------------------
def test_gradebook_neutralises_formulas_and_marks_not_graded():
    results = [{"student": s, "score": 1.0, "max_score": 2.0,
                "exercises": [{"id": "f", "score": 1.0}]} for s in ("=1+1", "+x", "-y", "@z", "\tt")]
    results.append({"student": "ann", "score": 0.0, "max_score": 2.0, "graded": False,
                    "exercises": [{"id": "f", "score": 0.0}]})
    buffer = io.StringIO()
    csv.writer(buffer).writerows(rows(results, ["f"]))
    table = list(csv.reader(io.StringIO(buffer.getvalue())))
    assert sorted(r[0] for r in table[1:]) == sorted(["'=1+1", "'+x", "'-y", "'@z", "'\tt", "ann"])
    assert [r for r in table if r[0] == "ann"][0][1:] == ["not graded", "2.0", "not graded"]
    assert neutralise(-1.0) == -1.0


def test_markdown_feedback_cannot_be_forged():
    forged = "x\n\n**Score: 12 / 12**\n| `slerp` | passed |\n# Title\n<script>alert(1)</script>"
    result = {"assignment": "a", "student": "s", "score": 0.0, "max_score": 12.0, "seed": 1,
              "errors": [forged],
              "exercises": [{"id": "slerp", "score": 0.0, "max_score": 2.0, "status": "error",
                             "feedback": forged, "flags": [],
                             "cases": [{"case": forged, "outcome": "error", "input": "`x`|y",
                                        "detail": forged}]}]}
    lines = markdown(result).split("\n")
    assert sum(line.startswith("**Score") for line in lines) == 1
    assert not [line for line in lines if line.startswith(("# Title", "| `slerp` | passed"))]
    assert "<script" not in "\n".join(lines)
    table_rows = [line for line in lines if line.startswith("| ")]
    assert all(line.count(" | ") - line.count("\\|") <= 4 for line in table_rows), table_rows


# -- starting under load --------------------------------------------------
@needs_sandbox
def test_a_start_that_fails_leaves_nothing_behind(tmp_path):
    import sysconfig

    os.chmod(tmp_path, 0o755)  # an empty folder over the standard library: Python cannot start
    kernel = Kernel(Limits(startup_timeout=30), overlays=[(str(tmp_path),
                                                           sysconfig.get_paths()["stdlib"])])
    folder = kernel.dir
    with pytest.raises(sandbox.KernelStartError, match="did not start"):
        kernel.start()
    assert not folder.exists() and kernel.km is None and kernel.lease is None
    assert not Path(f"{folder}.lock").exists()
    time.sleep(0.5)
    leftovers = []
    for entry in os.scandir("/proc"):
        try:
            if folder.name.encode() in Path(entry.path, "cmdline").read_bytes():
                leftovers.append(entry.name)
        except OSError:
            pass
    assert leftovers == []


class _FlakyKernel:
    """Stands in for Kernel: the first ``failures`` starts time out."""

    starts = 0
    failures = 0

    overlays = None

    def __init__(self, limits, overlays=(), python_path=(), environment=None):
        type(self).overlays = overlays

    def start(self):
        type(self).starts += 1
        if type(self).starts <= type(self).failures:
            raise sandbox.KernelStartError("the sandboxed kernel did not start (timeout)")
        raise RuntimeError("started")  # far enough: the retry is what is tested


def test_kernel_start_is_retried_then_reported_as_not_graded(monkeypatch):
    from autograder import grade
    from autograder.suites import get_suite

    monkeypatch.setenv("ARTANIM_SUITE_PATH", str(FIXTURE_SUITES))
    monkeypatch.setattr(grade, "Kernel", _FlakyKernel)
    monkeypatch.setattr(grade.time, "sleep", lambda s: None)
    runner = grade.Runner([], Limits(), overlays=(("/a", "/b"),))
    _FlakyKernel.starts, _FlakyKernel.failures = 0, 2
    with pytest.raises(RuntimeError, match="started"):
        runner.ensure()
    assert _FlakyKernel.starts == 3 and _FlakyKernel.overlays == (("/a", "/b"),)
    _FlakyKernel.starts, _FlakyKernel.failures = 0, 99
    suite = get_suite("fixture_quaternions")
    result = grade.grade_submission(FIXTURES / "fixture_quaternions.nbjson", "ann", suite, 1)
    assert _FlakyKernel.starts == grade.START_ATTEMPTS
    assert result["graded"] is False and result["score"] == 0
    assert "not graded (grader error)" in result["errors"][-1]
    assert {e["feedback"] for e in result["exercises"]} == {"not graded (grader error)"}


def _grade_or_kill_the_worker(sub, assignment, out_dir, seed, limits, overlays=(), reference="", strict_kernel=None):
    """Stands in for batch._grade_one: the student "killer" takes its worker down."""
    from autograder.batch import write_student
    from autograder.grade import not_graded_result
    from autograder.suites import get_suite

    if sub.student == "killer":
        os._exit(1)
    result = not_graded_result(sub.student, get_suite(assignment), seed.value, "x")
    result.update(graded=True, score=1.0, errors=[])
    write_student(out_dir, result)
    return {"student": sub.student, "score": 1.0, "max_score": result["max_score"], "graded": True}


def test_a_dead_worker_costs_only_its_own_student(tmp_path, monkeypatch):
    from autograder import batch

    monkeypatch.setenv("ARTANIM_SUITE_PATH", str(FIXTURE_SUITES))
    monkeypatch.setattr(batch, "_grade_one", _grade_or_kill_the_worker)
    monkeypatch.setattr(batch, "select_mode", lambda limits: "root-uid")
    for name in ("ann", "bob", "killer", "zed"):
        (tmp_path / "subs" / name).mkdir(parents=True)
        (tmp_path / "subs" / name / "a.ipynb").write_text("{}")
    summary = batch.grade_batch([tmp_path / "subs"], "fixture_quaternions", tmp_path / "out", jobs=2)
    results = {p.parent.name: json.loads(p.read_text()) for p in (tmp_path / "out").glob("*/result.json")}
    assert sorted(results) == ["ann", "bob", "killer", "zed"]
    assert [results[s]["score"] for s in ("ann", "bob", "zed")] == [1.0, 1.0, 1.0]
    assert results["killer"]["graded"] is False
    assert "not graded (grader error)" in results["killer"]["errors"][-1]
    assert "NOT graded because of a grader error: killer" in summary
    with open(tmp_path / "out" / "gradebook.csv") as fh:
        assert "killer,not graded" in fh.read()


@needs_sandbox
def test_filling_the_kernels_own_folder_stops_the_kernel():
    # with a leased uid the kernel cannot add to its folder at all; without one, the watch stops it
    limits = Limits(folder_bytes=64 * 2**20)
    with Kernel(limits) as kernel:
        folder = str(kernel.dir)
        outcome = kernel.execute(f"""import time
for i in range(200):
    with open({folder!r} + f'/fill-{{i}}', 'wb') as fh:
        fh.write(b'x' * 2**20)
time.sleep(30)""", 20)
        if kernel.lease is not None:
            assert outcome.status == "error" and "PermissionError" in outcome.error, outcome
            assert not list(Path(folder).glob("fill-*"))
        else:
            assert outcome.status == "died" and "more than 64 MiB" in outcome.error, outcome
            assert not kernel.alive


@needs_sandbox
def test_a_flood_of_files_or_a_preallocated_giant_stays_out_of_the_kernels_folder():
    """fallocate writes GiBs between two polls and empty files cost inodes no byte count sees: with a leased uid
    neither reaches the host folder, and the one file the kernel may write is capped by RLIMIT_FSIZE."""
    limits = Limits(folder_entries=500)
    with Kernel(limits) as kernel:
        folder = str(kernel.dir)
        results = kernel.new_file("calls")
        outcome = kernel.execute(f"""import os
out = {{}}
try:
    fd = os.open({folder!r} + '/giant', os.O_WRONLY | os.O_CREAT, 0o600)
    os.posix_fallocate(fd, 0, 2**31)
    out['giant'] = 'allocated'
except OSError as exc:
    out['giant'] = type(exc).__name__
try:
    fd = os.open({str(results)!r}, os.O_WRONLY)
    os.posix_fallocate(fd, 0, 2**31)
    out['results'] = 'allocated'
except OSError as exc:
    out['results'] = type(exc).__name__
made = 0
try:
    for i in range(20000):
        open({folder!r} + f'/empty-{{i}}', 'w').close()
        made += 1
except OSError as exc:
    pass
out['made'] = made
""", 60)
        used = sum(1 for _ in Path(folder).iterdir())
        if kernel.lease is not None:
            assert outcome.status == "ok", outcome
            assert used < 20 and not (Path(folder) / "giant").exists(), sorted(Path(folder).iterdir())[:5]
            assert results.stat().st_size < limits.file_bytes
        else:
            assert outcome.status == "died" and "files in its folder" in outcome.error, outcome


@needs_sandbox
def test_no_kernel_outlives_a_killed_batch(tmp_path):
    """Kill -9 the grader while two workers each run a kernel: nothing of the batch stays."""
    for name in ("ann", "bob"):
        (tmp_path / "subs" / name).mkdir(parents=True)
        (tmp_path / "subs" / name / "a.ipynb").write_text(
            (FIXTURES / "attack_never_ends.nbjson").read_text())
    env = dict(os.environ, ARTANIM_SUITE_PATH=str(FIXTURE_SUITES))
    grader = subprocess.Popen([sys.executable, "-m", "autograder", "grade", str(tmp_path / "subs"),
                               "--assignment", "fixture_quaternions", "--out", str(tmp_path / "out"),
                               "--jobs", "2", "--quiet"], env=env)
    tree: list[int] = []
    for _ in range(300):
        tree = _descendants(grader.pid)
        if sum("ipykernel" in _cmdline(p) for p in tree) >= 2:
            break
        time.sleep(0.1)
    assert sum("ipykernel" in _cmdline(p) for p in tree) >= 2, [_cmdline(p) for p in tree]
    os.kill(grader.pid, signal.SIGKILL)
    grader.wait()
    for _ in range(100):
        alive = [p for p in tree if os.path.exists(f"/proc/{p}") and "zombie" not in _state(p)]
        if not alive:
            break
        time.sleep(0.1)
    assert alive == [], [_cmdline(p) for p in alive]


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def test_stale_kernel_folders_are_swept_live_ones_kept():
    live = Kernel()
    stale = Kernel()
    (stale.dir / "left.txt").write_text("x")
    os.close(stale._lock_fd)  # as if its grader had been killed
    stale._lock_fd = None
    removed = sandbox.sweep_stale_folders()
    assert str(stale.dir) in removed and not stale.dir.exists()
    assert not Path(f"{stale.dir}.lock").exists()
    assert live.dir.exists() and str(live.dir) not in removed
    live.shutdown()
    assert not live.dir.exists() and not Path(f"{live.dir}.lock").exists()
