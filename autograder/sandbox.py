"""A student's kernel: a separate process, isolated, under limits, in a throw-away folder.

:class:`Kernel` starts an IPython kernel in one of three *modes* (the
``isolation`` record of ``result.json`` says which one applied):

``root-uid``
    The grader is root. ``bubblewrap`` builds new mount, pid, network, IPC
    and UTS namespaces; inside them the kernel drops to a uid of its own
    (leased under a lock from :data:`UID_RANGE`, never shared with another
    kernel, even of another grader run), with an empty capability bounding
    set and ``no_new_privs``.
``user-namespace``
    The grader is an ordinary user. ``bubblewrap`` builds the same
    namespaces inside a new user namespace, with every capability dropped
    and no further user namespaces.
``single-student-uid``
    Only when asked for by name (``Limits(single_student_uid=True)``,
    ``--single-student-uid``, which the Gradescope ``run_autograder``
    passes) and only where neither mode above can run (a container that
    refuses namespaces): the grader is root and the kernel drops to a leased
    uid with an empty capability bounding set and ``no_new_privs``, without
    namespaces. File permissions alone keep the grader's folders and the
    real reference (checked: the kernel refuses to start if its uid can
    read the real ``artanim_ref``) out of its reach; it has the network and
    sees other processes, so this is for one student per container only.
``unisolated-trusted``
    Only when asked for by name (``Limits(unsafe_trusted_no_sandbox=True)``,
    ``--unsafe-trusted-no-sandbox``): the kernel runs as the grader's own
    user, with resource limits only. For notebooks the instructor trusts.

Anything else is refused (:class:`SandboxUnavailable`, with what to do):
the grader never runs a kernel as root with capabilities, nor an
unisolated kernel as an ordinary user, unless the trusted option is given.

In both isolated modes the kernel sees only ``/usr``, ``/etc``, the Python
installation and the installed packages (for an editable install: only the
``autograder`` and ``artanim_ref`` folders, not the project around them), read-only;
its own folder (connection file, sockets) read-write; private,
size-limited tmpfs at ``/tmp`` (also HOME), ``/var/tmp``, ``/dev/shm`` and
``/run``; a ``/proc`` of its own pid namespace; no network at all (not even
host Unix sockets). Resources are counted per kernel: a cgroup per kernel
(memory, processes, CPU weight) where the system lets the grader create one
(cgroup v2 with delegation, or v1 as root), otherwise rlimits (memory per
process, CPU time, file size, process count of the kernel's own uid).
Cleanup kills the kernel's pid namespace (and cgroup); ``--die-with-parent``
and ``PR_SET_PDEATHSIG`` make sure no kernel outlives the grader.

:meth:`Kernel.execute` runs code with a hard wall-clock limit, interrupts it
when it runs too long (and replaces a kernel that does not stop), notices
when the kernel dies, and throws the output away (only its size is counted).
"""

from __future__ import annotations

import fcntl
import json
import os
import queue
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

LAUNCHER = Path(__file__).with_name("_launcher.py")
UID_RANGE = range(61000, 65000)
"""Sandbox uids for kernels started by root; each kernel leases one under a lock."""
UID_LOCK_DIRS = ("/run/artanim-sandbox", "/var/lock/artanim-sandbox")
MODES = ("root-uid", "user-namespace", "single-student-uid", "unisolated-trusted")
UNCONTAINED_TASKS = 24
"""Tasks (threads and processes) a kernel may add in ``user-namespace`` mode without a cgroup: an ipykernel
runs about 12 threads, so this leaves room for a few subprocesses, not for a fork bomb."""
UNCONTAINED_SHARES = 2
"""In ``user-namespace`` mode without a cgroup each process may use ``memory_bytes / UNCONTAINED_SHARES`` of data
(a kernel that ran notebook 08 used 264 MiB); the tasks limit keeps the number of such processes small."""
KERNEL_HOME = "/tmp/home"


class SandboxUnavailable(RuntimeError):
    """The kernel cannot be isolated here; the message says why and what to do."""


class KernelStartError(RuntimeError):
    """The kernel did not start (often because the machine is loaded; worth a retry)."""


@dataclass
class Limits:
    """Limits of one kernel. Memory and file size in bytes, times in seconds.

    ``tmpfs_bytes`` is the size of each private tmpfs (``/tmp``, ``/var/tmp``,
    ``/dev/shm``, ``/run``). ``unsafe_trusted_no_sandbox`` allows running
    without isolation when bubblewrap cannot be used (trusted notebooks only).
    ``submission_timeout`` is the wall-clock deadline of one whole submission.
    """

    memory_bytes: int = 2 * 2**30
    cpu_seconds: int = 600
    file_bytes: int = 64 * 2**20
    processes: int = 64
    tmpfs_bytes: int = 64 * 2**20
    folder_bytes: int = 256 * 2**20
    """Most bytes the kernel may keep in its own (host) folder; past it the kernel is killed."""
    folder_entries: int = 2000
    """Most files and folders the kernel may keep in its own (host) folder; past it the kernel is killed."""
    cell_timeout: float = 60.0
    startup_timeout: float = 60.0
    submission_timeout: float = 1800.0
    no_network: bool = True
    unsafe_trusted_no_sandbox: bool = False
    single_student_uid: bool = False
    """Allow the ``single-student-uid`` mode where no namespace mode can run (one student per machine)."""

    def rlimits(self) -> dict:
        return {"RLIMIT_AS": self.memory_bytes, "RLIMIT_CPU": self.cpu_seconds,
                "RLIMIT_FSIZE": self.file_bytes, "RLIMIT_NPROC": self.processes,
                "RLIMIT_CORE": 0}


@dataclass
class ExecOutcome:
    """How one execution ended: ``ok``, ``error``, ``timeout`` or ``died``.

    ``hung`` is true when the kernel did not answer an interrupt and has to be
    replaced.
    """

    status: str
    error: str = ""
    hung: bool = False
    output_chars: int = 0


@dataclass
class Isolation:
    """What isolation the kernel actually got (stored in result.json)."""

    mode: str = ""
    user: str = ""
    network: str = ""
    files: str = ""
    processes: str = ""
    resources: str = ""
    limits: dict = field(default_factory=dict)
    workdir: str = f"private tmpfs, HOME={KERNEL_HOME}"
    transport: str = "unix sockets in the kernel's own folder"

    def to_dict(self) -> dict:
        return asdict(self)


def _kernel_env(home: str = KERNEL_HOME, tmp: str = "/tmp") -> dict:
    env = {
        "PATH": "/usr/local/bin:/usr/bin:/bin",
        "HOME": home, "USER": "student", "LOGNAME": "student", "TMPDIR": tmp,
        "LANG": "C.UTF-8", "LC_ALL": "C.UTF-8",
        "MPLBACKEND": "Agg", "MPLCONFIGDIR": f"{home}/.matplotlib",
        "IPYTHONDIR": f"{home}/.ipython", "JUPYTER_RUNTIME_DIR": f"{home}/.jupyter",
        "JUPYTER_PLATFORM_DIRS": "1",
        "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
        "PYTHONDONTWRITEBYTECODE": "1", "PYTHONNOUSERSITE": "1",
        "ARTANIM_GRADING": "1",
    }
    if os.environ.get("PYTHONPATH"):
        env["PYTHONPATH"] = os.environ["PYTHONPATH"]
    return env


# -- choosing the mode ------------------------------------------------------
_probe_cache: dict[tuple, str] = {}


def select_mode(limits: Limits) -> str:
    """The mode a kernel will run in here, or :class:`SandboxUnavailable`.

    Examples
    --------
    >>> select_mode(Limits()) in ("root-uid", "user-namespace")  # doctest: +SKIP
    True
    """
    bwrap = shutil.which("bwrap")
    problem = ""
    if bwrap is None:
        problem = "bubblewrap (bwrap) is not installed (Debian/Ubuntu: apt-get install bubblewrap)"
    else:
        mode = "root-uid" if os.geteuid() == 0 else "user-namespace"
        key = (bwrap, mode)
        if key not in _probe_cache:
            _probe_cache[key] = _probe(bwrap, mode)
        problem = _probe_cache[key]
        if not problem:
            return mode
    if limits.single_student_uid:
        if os.geteuid() == 0:
            return "single-student-uid"
        problem += "; the single-student-uid mode needs the grader to run as root"
    if limits.unsafe_trusted_no_sandbox:
        return "unisolated-trusted"
    raise SandboxUnavailable(
        f"cannot isolate the students' kernels: {problem}. Grading refuses to run student code "
        "unisolated. Install bubblewrap and allow user namespaces (sysctl "
        "kernel.unprivileged_userns_clone=1 / user.max_user_namespaces>0; in a container: "
        "run it with user namespaces allowed), or run the grader as root; only for notebooks "
        "you trust, pass --unsafe-trusted-no-sandbox")


def _probe(bwrap: str, mode: str) -> str:
    # the options a kernel's sandbox needs, sized tmpfs included: an older bubblewrap (Ubuntu 22.04's 0.6)
    # lacks them, and then this mode is not available here
    argv = [bwrap, *_namespace_args(mode), "--ro-bind", "/", "/", "--proc", "/proc",
            "--dev", "/dev", "--perms", "1777", "--size", "4096", "--tmpfs", "/tmp", "true"]
    try:
        run = subprocess.run(argv, capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"bwrap could not be run ({exc})"
    if run.returncode != 0:
        return f"bwrap fails here ({run.stderr.strip()[:300] or run.returncode})"
    return ""


def _namespace_args(mode: str) -> list[str]:
    args = ["--die-with-parent", "--new-session", "--unshare-pid", "--unshare-net",
            "--unshare-ipc", "--unshare-uts", "--unshare-cgroup-try", "--hostname", "sandbox"]
    if mode == "user-namespace":
        args += ["--unshare-user", "--disable-userns", "--cap-drop", "ALL"]
    return args


# -- sandbox uids -----------------------------------------------------------
class UidLease:
    """An exclusive sandbox uid, held under ``flock`` until :meth:`release`.

    The lock file lives in a root-owned folder (``/run/artanim-sandbox``), so
    concurrent grader runs never hand the same uid to two kernels; a uid
    that still has a process (left by a crashed grader) is skipped.

    Examples
    --------
    >>> a, b = UidLease(), UidLease()  # doctest: +SKIP
    >>> a.uid != b.uid                  # doctest: +SKIP
    True
    """

    def __init__(self, candidates: range = UID_RANGE):
        folder = _lock_dir()
        busy = _uids_with_processes()
        order = list(candidates)
        random.shuffle(order)
        for uid in order:
            if uid in busy:
                continue
            fd = os.open(os.path.join(folder, f"uid-{uid}.lock"),
                         os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                continue
            self.uid, self._fd = uid, fd
            return
        raise SandboxUnavailable(f"no free sandbox uid in {candidates.start}-{candidates.stop - 1}")

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None


def _lock_dir() -> str:
    for folder in UID_LOCK_DIRS:
        try:
            os.makedirs(folder, mode=0o755, exist_ok=True)
            st = os.lstat(folder)
            if st.st_uid == 0 and not st.st_mode & 0o022:
                return folder
        except OSError:
            continue
    raise SandboxUnavailable("no root-owned folder for the sandbox uid locks "
                             f"(tried {', '.join(UID_LOCK_DIRS)})")


def _uids_with_processes() -> set[int]:
    uids = set()
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                uids.add(entry.stat().st_uid)
            except OSError:
                pass
    return uids


# -- cgroups ----------------------------------------------------------------
class KernelCgroup:
    """One cgroup per kernel (memory, pids, CPU weight), when the system allows it.

    cgroup v2: a child of the grader's own cgroup, which must have the memory
    and pids controllers delegated. cgroup v1 (as root): a child in each of
    the memory, pids and cpu hierarchies. ``procs`` lists the files a process
    writes its pid to in order to join; ``describe`` says what applied.
    """

    def __init__(self, name: str, limits: Limits):
        self.dirs: list[str] = []
        self.procs: list[str] = []
        self.describe = ""
        try:
            self._create(name, limits)
        except OSError as exc:
            self.remove()
            self.describe = f"no cgroup ({exc.strerror or exc})"

    def _create(self, name: str, limits: Limits) -> None:
        own = {}
        with open("/proc/self/cgroup") as fh:
            for line in fh:
                _, controllers, path = line.rstrip("\n").split(":", 2)
                for c in controllers.split(","):
                    own[c] = path
        unified = "/sys/fs/cgroup"
        if os.path.exists(f"{unified}/cgroup.controllers") and "" in own:
            base = unified + own[""]
            with open(f"{base}/cgroup.subtree_control") as fh:
                delegated = fh.read().split()
            if not {"memory", "pids"} <= set(delegated):
                raise OSError(0, "cgroup v2 without memory and pids delegated here")
            path = f"{base}/{name}"
            os.mkdir(path)
            self.dirs.append(path)
            _write(f"{path}/memory.max", limits.memory_bytes)
            _write(f"{path}/memory.swap.max", 0, optional=True)
            _write(f"{path}/pids.max", limits.processes)
            self.procs.append(f"{path}/cgroup.procs")
            self.describe = (f"cgroup v2 per kernel: memory {limits.memory_bytes} bytes, "
                             f"{limits.processes} processes in all")
            return
        if "memory" not in own or "pids" not in own or os.geteuid() != 0:
            raise OSError(0, "no writable cgroup hierarchy")
        for controller in ("memory", "pids", "cpu"):
            if controller not in own:
                continue
            path = f"/sys/fs/cgroup/{controller}{own[controller].rstrip('/')}/{name}"
            os.mkdir(path)
            self.dirs.append(path)
            self.procs.append(f"{path}/cgroup.procs")
        mem, pids = self.dirs[0], self.dirs[1]
        _write(f"{mem}/memory.limit_in_bytes", limits.memory_bytes)
        _write(f"{mem}/memory.memsw.limit_in_bytes", limits.memory_bytes, optional=True)
        _write(f"{pids}/pids.max", limits.processes)
        self.describe = (f"cgroup v1 per kernel: memory {limits.memory_bytes} bytes, "
                         f"{limits.processes} processes in all, equal CPU share")

    def kill(self) -> None:
        for path in self.dirs:
            if os.path.exists(f"{path}/cgroup.kill"):
                _write(f"{path}/cgroup.kill", 1, optional=True)
                continue
            _kill_until_gone(lambda path=path: _cgroup_pids(path), rounds=50, pause=0.02)

    def remove(self) -> None:
        for path in reversed(self.dirs):
            for _ in range(50):
                try:
                    os.rmdir(path)
                    break
                except FileNotFoundError:
                    break
                except OSError:
                    time.sleep(0.02)
        self.dirs = []


def _tasks_of(uid: int) -> int:
    """Number of tasks (threads) the uid runs now, as ``RLIMIT_NPROC`` counts them."""
    count = 0
    for entry in os.scandir("/proc"):
        if not entry.name.isdigit():
            continue
        try:
            if entry.stat().st_uid == uid:
                count += len(os.listdir(f"/proc/{entry.name}/task"))
        except OSError:
            pass
    return count


def _process_table() -> dict[int, tuple[int, int, str]]:
    """``pid -> (parent pid, uid, state)`` of every process in ``/proc``."""
    table = {}
    for entry in os.scandir("/proc"):
        if not entry.name.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry.name}/stat").read_bytes()
            uid = entry.stat().st_uid
        except OSError:
            continue  # gone meanwhile
        fields = stat[stat.rfind(b")") + 2:].split()
        table[int(entry.name)] = (int(fields[1]), uid, fields[0].decode())
    return table


def _kill_until_gone(find, rounds: int, pause: float) -> set[int]:
    """SIGKILL the pids ``find()`` lists until it lists none (at most ``rounds`` times); returns those killed.

    A process may fork while it is killed: the tasks limit bounds how often.
    """
    killed: set[int] = set()
    for _ in range(rounds):
        pids = find()
        if not pids:
            break
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        killed.update(pids)
        time.sleep(pause)
    return killed


def _cgroup_pids(path: str) -> list[int]:
    """The processes in the cgroup ``path`` (none once it is gone)."""
    try:
        with open(f"{path}/cgroup.procs") as fh:
            return [int(p) for p in fh.read().split()]
    except OSError:
        return []


def _descendants(root: int, table: dict[int, tuple[int, int, str]]) -> set[int]:
    """``root`` and every process below it in ``table``."""
    children: dict[int, list[int]] = {}
    for pid, (parent, _, _) in table.items():
        children.setdefault(parent, []).append(pid)
    found, todo = set(), [root]
    while todo:
        pid = todo.pop()
        if pid in table and pid not in found:
            found.add(pid)
            todo.extend(children.get(pid, []))
    return found


def _write(path: str, value, optional: bool = False) -> None:
    try:
        with open(path, "w") as fh:
            fh.write(str(value))
    except OSError:
        if not optional:
            raise


# -- what the kernel sees ---------------------------------------------------
def _package_dir(name: str) -> str | None:
    import importlib.util

    spec = importlib.util.find_spec(name)
    if spec is None or not spec.submodule_search_locations:
        return None
    return str(Path(list(spec.submodule_search_locations)[0]).resolve())


def software_paths() -> list[str]:
    """Folders the kernel needs, read-only: Python, its site folders, the two packages.

    A ``sys.path`` folder that holds other things than installed packages
    (the project folder of an editable install, or the current folder) is
    not shown; ``autograder`` and ``artanim_ref`` are bound on their own.
    """
    import sysconfig

    packages = [p for p in (_package_dir("autograder"), _package_dir("artanim_ref")) if p]
    # the folder around a package is a project (editable install) unless it is an install folder
    project_dirs = {str(Path(p).parent) for p in packages
                    if Path(p).parent.name not in ("site-packages", "dist-packages")}
    paths = {sys.prefix, sys.base_prefix, sys.exec_prefix, sys.base_exec_prefix,
             sysconfig.get_paths()["stdlib"], sysconfig.get_paths()["purelib"],
             sysconfig.get_paths()["platlib"], str(Path(os.path.realpath(sys.executable)).parent)}
    for entry in sys.path:
        if entry and os.path.isdir(entry) and ("site-packages" in entry or "dist-packages" in entry
                                               or entry.startswith(sys.base_prefix)):
            paths.add(entry)
    chosen = set()
    for p in paths:
        real = os.path.realpath(p)
        if real in ("/", "/usr") or real in project_dirs or not os.path.isdir(real):
            continue
        if any(real == d or d.startswith(real + "/") for d in project_dirs):
            continue  # a folder that contains the project (e.g. /work): too much
        chosen.add(real)
        if p != real:
            chosen.add(p)
    for p in list(chosen):
        if any(p != q and p.startswith(q + "/") for q in chosen):
            chosen.discard(p)
    return sorted(chosen) + packages


def _stdlib_dir() -> str:
    import sysconfig

    return os.path.realpath(sysconfig.get_paths()["stdlib"])


def _base_site_packages() -> list[str]:
    from autograder.kernel_env import base_site_packages

    return base_site_packages()


def _grader_site_packages() -> list[str]:
    """The grader's own site-packages (its virtual environment's), which a grading kernel must not read."""
    import sysconfig

    found = []
    for key in ("purelib", "platlib"):
        path = os.path.realpath(sysconfig.get_paths()[key])
        if path not in found and os.path.isdir(path) and path not in _base_site_packages():
            found.append(path)
    return found


def _system_binds() -> list[str]:
    args = ["--ro-bind", "/usr", "/usr"]
    for name in ("bin", "sbin", "lib", "lib32", "lib64", "libx32"):
        path = f"/{name}"
        if os.path.islink(path):
            args += ["--symlink", os.readlink(path), path]
        elif os.path.isdir(path):
            args += ["--ro-bind", path, path]
    return args + ["--ro-bind", "/etc", "/etc"]


# -- the kernel -------------------------------------------------------------
class Kernel:
    """One sandboxed kernel. Use as a context manager or call :meth:`shutdown`.

    Parameters
    ----------
    limits : Limits, optional
        Resource limits and the trusted option (default :class:`Limits`).
    overlays : sequence of (str, str), optional
        Read-only overlays: each ``(host_path, path_in_kernel)`` pair is
        mounted read-only at ``path_in_kernel`` inside the kernel, over
        whatever the kernel would otherwise see there (``bwrap --ro-bind``,
        applied after the software binds, in the given order). ``host_path``
        must exist (file or folder); ``path_in_kernel`` must be absolute.
        Used to show a sealed copy of a package in place of the real one.
        In ``unisolated-trusted`` mode overlays cannot be applied and the
        kernel refuses to start.
    python_path : sequence of str, optional
        Folders the kernel's Python searches first (``PYTHONPATH``), each
        shown read-only inside the kernel and required to be readable by its
        uid. Used where nothing can be mounted (``single-student-uid``) to
        import a sealed copy of a package from another folder.
    environment : str, optional
        A kernel environment (:func:`autograder.kernel_env.kernel_environment`):
        the kernel then runs the base interpreter with ``-S`` and imports only
        the standard library, that folder's packages and ``python_path``
        (the grading library), never the grader's own environment; in the
        namespace modes the grader's environment and the project are not
        even mounted, and the base installation's site-packages are hidden.

    Raises
    ------
    ValueError
        If an overlay is malformed or its host path does not exist, or a
        ``python_path`` entry is not an existing absolute folder.

    Examples
    --------
    >>> with Kernel(overlays=[("/tmp/sealed/artanim_ref", "/work/artanim_ref")]) as k:  # doctest: +SKIP
    ...     k.execute("import artanim_ref", 10).status
    'ok'
    """

    def __init__(self, limits: Limits | None = None, overlays=(), python_path=(), environment=None):
        self.limits = limits or Limits()
        self.overlays = _check_overlays(overlays)
        self.python_path = _check_python_path(python_path)
        self.environment = _check_python_path([environment])[0] if environment else None
        self._lock_fd = None
        self._lock_fd, self.dir = _locked_folder()
        self.isolation = Isolation()
        self.mode = ""
        self.km = None
        self.kc = None
        self.lease: UidLease | None = None
        self.cgroup: KernelCgroup | None = None
        self._counter = 0
        self._chain: set[int] = set()
        """The pids of the kernel and of the launchers above it, as the grader sees them."""
        self._launched: tuple = ()

    # -- life cycle ---------------------------------------------------------
    def start(self) -> Kernel:
        """Start the kernel, or finish starting what :meth:`launch` began; on any failure everything
        started is cleaned up."""
        try:
            if self.km is None:
                self._launch()
            return self._ready()
        except BaseException:
            self.shutdown()
            raise

    def launch(self) -> Kernel:
        """Start the kernel's process and return without waiting for it: it boots while the grader does other
        work, and :meth:`start` waits for it (no student code runs before that)."""
        try:
            return self._launch()
        except BaseException:
            self.shutdown()
            raise

    def _launch(self) -> Kernel:
        from jupyter_client import KernelManager
        from jupyter_client.kernelspec import KernelSpec

        self.mode = select_mode(self.limits)
        if self.mode in ("unisolated-trusted", "single-student-uid") and self.overlays:
            raise SandboxUnavailable(f"read-only overlays need a mount namespace (bubblewrap), "
                                     f"which the {self.mode} mode does not have")
        uid = None
        if self.mode in ("root-uid", "single-student-uid"):
            self.lease = UidLease()
            uid = self.lease.uid
            os.chown(self.dir, uid, uid)
        os.chmod(self.dir, 0o700)
        self.cgroup = KernelCgroup(f"artanim-{self.dir.name}", self.limits)
        connection = self.dir / "connection.json"
        report = self.dir / "launch-report.json"
        rlimits = self.limits.rlimits()
        if self.mode == "user-namespace" and not self.cgroup.procs:
            # Without a cgroup nothing counts a student's processes together: RLIMIT_NPROC counts every task
            # of the real uid (the grader's own included) and memory is limited per process. So the kernel
            # gets few tasks beyond its own threads and each process a share of the kernel's memory.
            rlimits["RLIMIT_NPROC"] = _tasks_of(os.getuid()) + UNCONTAINED_TASKS
            rlimits["RLIMIT_DATA"] = self.limits.memory_bytes // UNCONTAINED_SHARES
        home, env, needed, unreachable = KERNEL_HOME, _kernel_env(), software_paths(), []
        python = sys.executable
        if self.environment:
            python = os.path.realpath(sys.executable)
            needed = [_stdlib_dir(), self.environment]
            unreachable = _grader_site_packages()
        if self.mode == "single-student-uid":
            # no mount namespace: the kernel's own folder is its HOME and TMPDIR, and the real
            # reference must be out of its uid's reach (the sealed copy is what it imports)
            home = str(self.dir / "home")
            env = _kernel_env(home, home)
            reference = _package_dir("artanim_ref")
            needed = [p for p in needed if p != reference]
            unreachable = [*unreachable, reference] if reference else unreachable
        if self.environment:
            env["PYTHONPATH"] = ":".join([*self.python_path, self.environment])
            needed = [*needed, *self.python_path]
        elif self.python_path:
            env["PYTHONPATH"] = ":".join([*self.python_path, *filter(None, [env.get("PYTHONPATH")])])
            needed = [*needed, *self.python_path]
        settings = {
            "mode": self.mode, "limits": rlimits, "uid": uid,
            "cgroup_procs": self.cgroup.procs, "home": home,
            "env": env, "report": str(report), "log": str(self.dir / "kernel.log"),
            "needed": [os.path.realpath(sys.executable), *needed], "unreachable": unreachable,
        }
        launcher = str(self._launcher_path())
        settings_file = self.dir / "launch-settings.json"
        settings_file.write_text(json.dumps(settings))
        kernel_argv = [python, *(["-S"] if self.environment else []), "-m", "ipykernel_launcher",
                       "-f", "{connection_file}"]
        inner = [python, "-I", "-S", launcher, "inner", str(settings_file), "--", *kernel_argv]
        if self.mode == "unisolated-trusted":
            argv = [python, "-I", "-S", launcher, "trusted", str(settings_file), "--", *kernel_argv]
        elif self.mode == "single-student-uid":
            argv = [python, "-I", "-S", launcher, "outer", str(settings_file), "--", *inner]
        else:
            argv = [python, "-I", "-S", launcher, "outer", str(settings_file), "--",
                    *self._bwrap_argv(), *inner]
        km = KernelManager(transport="ipc", ip=str(self.dir / "k"),
                           connection_file=str(connection))
        km._kernel_spec = KernelSpec(argv=argv, display_name="artanim sandbox", language="python",
                                     interrupt_mode="message")
        km.write_connection_file()
        if uid is not None:
            os.chown(connection, uid, uid)
            os.chown(settings_file, uid, uid)
        self.km = km
        km.start_kernel()
        self.kc = km.client()
        self.kc.start_channels()
        self._launched = (uid, home, report)
        return self

    def _ready(self) -> Kernel:
        uid, home, report = self._launched
        try:
            self.kc.wait_for_ready(timeout=self.limits.startup_timeout)
        except RuntimeError as exc:
            fatal = self._report(report).get("fatal")
            if fatal:
                raise SandboxUnavailable(fatal) from exc
            raise KernelStartError(f"the sandboxed kernel did not start ({exc}){self._log_tail()}"
                                   ) from exc
        data = self._report(report)
        if data.get("fatal"):
            raise SandboxUnavailable(data["fatal"])
        self._chain = self._kernel_chain()
        if uid is not None:
            # its sockets are bound: from now on the kernel writes only the files the grader makes for it
            os.chown(self.dir, 0, uid)
            os.chmod(self.dir, 0o750)
        self.isolation = Isolation(
            mode=self.mode, user=data.get("user", "unknown"), network=data.get("network", "unknown"),
            files=data.get("files", "unknown"), processes=data.get("processes", "unknown"),
            resources=self.cgroup.describe if self.cgroup.procs else
            f"rlimits only ({self.cgroup.describe}): memory and CPU per process, "
            + ("processes per sandbox uid" if self.mode in ("root-uid", "single-student-uid")
               else f"{UNCONTAINED_TASKS} tasks beyond the grader uid's (shared), data of each process at most "
                    f"{(self.limits.memory_bytes // UNCONTAINED_SHARES) >> 20} MiB: a kernel and its children can "
                    f"hold about {UNCONTAINED_SHARES} times that; give the grader a delegated cgroup (systemd-run "
                    "--user --scope) or run it as root for a per-kernel total"),
            limits={k: v for k, v in data.items() if k.startswith("RLIMIT_")})
        if self.mode == "single-student-uid":
            self.isolation.workdir = f"the kernel's own folder (root-only parent), HOME={home}"
        if uid is not None:
            self.isolation.files += "; once started it cannot add to its own folder"
        self.isolation.files += (f"; its folder is watched: past {self.limits.folder_bytes >> 20} MiB or "
                                 f"{self.limits.folder_entries} entries the kernel is stopped")
        return self

    def _launcher_path(self) -> Path:
        """The launcher as the kernel's stages see it: a copy in the kernel's folder with a grading environment
        (the project around the installed package is not shown then), else the package's own file."""
        if not self.environment:
            return LAUNCHER
        copy = self.dir / "launcher.py"
        if not copy.exists():
            shutil.copyfile(LAUNCHER, copy)
            os.chmod(copy, 0o644)
        return copy

    def _bwrap_argv(self) -> list[str]:
        size = str(self.limits.tmpfs_bytes)
        args = [shutil.which("bwrap") or "bwrap", *_namespace_args(self.mode), *_system_binds(),
                "--proc", "/proc", "--dev", "/dev"]
        for tmp in ("/tmp", "/var/tmp", "/dev/shm", "/run"):
            args += ["--perms", "1777", "--size", size, "--tmpfs", tmp]
        made = {"/", "/usr", "/etc", "/tmp", "/var/tmp", "/run", "/dev", "/proc"}
        software = [*software_paths(), *self.python_path]
        hidden = []
        if self.environment:
            base = [p for p in (sys.base_prefix, sys.base_exec_prefix) if not p.startswith("/usr")]
            software = [*dict.fromkeys(base), self.environment, *self.python_path]
            hidden = _base_site_packages()
        for host, inside in [(p, p) for p in software] + self.overlays + [
                (str(self.dir), str(self.dir))]:
            for parent in reversed(Path(inside).parents):
                if str(parent) not in made:
                    args += ["--perms", "0755", "--dir", str(parent)]
                    made.add(str(parent))
            if host == str(self.dir):
                args += ["--bind", host, inside]
            else:
                args += ["--ro-bind", host, inside]
        for path in hidden:  # the base installation's own packages: an empty, read-only folder
            args += ["--perms", "0555", "--tmpfs", path, "--remount-ro", path]
        return args + ["--remount-ro", "/", "--chdir", "/tmp"]

    def _kernel_chain(self) -> set[int]:
        """The kernel's pid and its ancestors up to the launcher, read before any student code ran.

        The kernel is the deepest process of the launcher's tree then (the launchers ``exec`` into bubblewrap
        and into the kernel; bubblewrap's own init sits between them).
        """
        root = self.km.provisioner.pid
        table = _process_table()
        tree = _descendants(root, table)

        def depth(pid: int) -> int:
            n = 0
            while pid != root and pid in table:
                pid, n = table[pid][0], n + 1
            return n

        kernel = max(tree, key=depth, default=root)
        chain = {kernel}
        while kernel != root and kernel in table:
            kernel = table[kernel][0]
            chain.add(kernel)
        return chain

    def _strays(self) -> list[int]:
        """Live processes the kernel's code started: below the launcher, or of the kernel's leased uid."""
        table = _process_table()
        mine = _descendants(self.km.provisioner.pid, table) if self.km.provisioner.pid in table else set()
        if self.lease is not None:
            mine |= {pid for pid, (_, uid, _) in table.items() if uid == self.lease.uid}
        return [pid for pid in mine - self._chain if table[pid][2] not in ("Z", "X")]

    def stop_strays(self) -> int:
        """Kill every process the student's code left running beside the kernel; return how many.

        Between cells and calls nothing but the kernel has to run: a process left behind (a CPU hog, a
        daemon, a forgotten pool) would slow down or tamper with the calls that are timed and graded.
        """
        if not self.alive or not self._chain:
            return 0
        return len(_kill_until_gone(self._strays, rounds=100, pause=0.01))

    @staticmethod
    def _report(report: Path) -> dict:
        try:
            data = json.loads(read_limited(report, 65536).decode())
        except (OSError, ValueError):
            return {}
        return data if isinstance(data, dict) else {}

    def _log_tail(self) -> str:
        try:
            text = read_limited(self.dir / "kernel.log", 4000).decode("utf-8", "replace").strip()
        except OSError:
            return ""
        return f": {text[-300:]}" if text else ""

    @property
    def alive(self) -> bool:
        return self.km is not None and self.km.is_alive()

    def shutdown(self) -> None:
        """Stop the kernel and every process it started; delete its folder; free its uid."""
        if self.kc is not None:
            try:
                self.kc.stop_channels()
            except Exception:
                pass
        if self.km is not None:
            try:
                self.km.shutdown_kernel(now=True)
            except Exception:
                pass
            try:
                self.km.cleanup_resources()
            except Exception:
                pass
        if self.cgroup is not None:
            self.cgroup.kill()
            self.cgroup.remove()
        if self.lease is not None:
            _kill_all_processes_of(self.lease.uid)  # the uid is ours alone: nobody else's is hit
            self.lease.release()
            self.lease = None
        shutil.rmtree(self.dir, ignore_errors=True)
        if self._lock_fd is not None:
            Path(f"{self.dir}.lock").unlink(missing_ok=True)
            os.close(self._lock_fd)
            self._lock_fd = None
        self.km = self.kc = None

    def __enter__(self) -> Kernel:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.shutdown()

    # -- running code -------------------------------------------------------
    def new_file(self, stem: str) -> Path:
        """A fresh, empty file in the kernel's folder that the kernel may write (the only kind it can)."""
        self._counter += 1
        path = self.dir / f"{stem}-{self._counter}-{os.urandom(4).hex()}.jsonl"
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o600)
        os.close(fd)
        if self.lease is not None:
            os.chown(path, self.lease.uid, self.lease.uid)
        return path

    def execute(self, code: str, timeout: float, silent: bool = False) -> ExecOutcome:
        """Run ``code``; interrupt it ``timeout`` seconds (wall clock) after it was sent.

        The limit is never extended. A kernel that does not answer the
        interrupt within 3 s is reported ``hung`` (the caller replaces it).
        """
        msg_id = self.kc.execute(code, silent=silent, store_history=not silent,
                                 allow_stdin=False, stop_on_error=False)
        return self._wait(msg_id, timeout)

    def converse(self, code: str, respond, timeout: float) -> ExecOutcome:
        """Run ``code`` silently, answering each ``input(prompt)`` it makes with ``respond(prompt)``.

        ``respond`` returns ``(reply, seconds)``: the text ``input()`` returns
        in the kernel, and how long the kernel then has to make its next
        prompt or finish; ``timeout`` is that time for the first prompt. Past
        it the kernel is interrupted, as in :meth:`execute`. One round trip
        costs about a millisecond, an execution several.

        Examples
        --------
        >>> with Kernel() as k:  # doctest: +SKIP
        ...     k.converse("print(int(input('n? ')) + 1)", lambda prompt: ("41", 5.0), 5.0).status
        'ok'
        """
        msg_id = self.kc.execute(code, silent=True, store_history=False, allow_stdin=True, stop_on_error=False)
        return self._wait(msg_id, timeout, respond)

    def _wait(self, msg_id: str, timeout: float, respond=None) -> ExecOutcome:
        """The outcome of execution ``msg_id``, answering its prompts with ``respond`` (``None``: it has none)."""
        import zmq

        deadline = time.monotonic() + max(timeout, 0.0)
        chars = 0
        next_check = 0.0
        shell, stdin, iopub = (self.kc.shell_channel, self.kc.stdin_channel, self.kc.iopub_channel)
        poller = zmq.Poller()
        for channel in (shell, iopub, *([stdin] if respond else [])):
            poller.register(channel.socket, zmq.POLLIN)
        while True:
            if time.monotonic() >= next_check:
                next_check = time.monotonic() + 0.5
                used, entries = _folder_usage(self.dir, self.limits.folder_bytes, self.limits.folder_entries)
                if used > self.limits.folder_bytes or entries > self.limits.folder_entries:
                    self.km.shutdown_kernel(now=True)
                    what = (f"more than {self.limits.folder_bytes >> 20} MiB" if used > self.limits.folder_bytes
                            else f"more than {self.limits.folder_entries} files")
                    return ExecOutcome("died", f"the kernel was stopped: it wrote {what} in its folder",
                                       output_chars=chars)
            ready = dict(poller.poll(20))
            if iopub.socket in ready:
                chars += self._drain_iopub()
            if respond is not None and stdin.socket in ready:
                msg = _receive(stdin)
                prompt = _part(msg, "content", "prompt")
                if (_part(msg, "msg_type") == "input_request" and _part(msg, "parent_header", "msg_id") == msg_id
                        and isinstance(prompt, str)):  # input() always sends text: anything else waits for nothing
                    reply, seconds = respond(prompt)
                    self.kc.input(reply)
                    deadline = time.monotonic() + max(seconds, 0.0)
            if shell.socket in ready:
                msg = _receive(shell)
                if _part(msg, "parent_header", "msg_id") == msg_id:
                    return self._outcome(_part(msg, "content"), chars)
            if not ready and not self.km.is_alive():
                return ExecOutcome("died", "the kernel stopped (os._exit, crash or memory limit)",
                                   output_chars=chars)
            if time.monotonic() > deadline:
                return self._interrupt(msg_id, timeout, chars)

    @staticmethod
    def _outcome(content, chars: int) -> ExecOutcome:
        if not isinstance(content, dict):
            return ExecOutcome("error", "the kernel's reply could not be read", output_chars=chars)
        if content.get("status") == "ok":
            return ExecOutcome("ok", output_chars=chars)
        if content.get("status") == "error":
            text = f"{content.get('ename', 'Error')}: {content.get('evalue', '')}"
            return ExecOutcome("error", text[:500], output_chars=chars)
        return ExecOutcome("error", f"execution {content.get('status')}", output_chars=chars)

    def _interrupt(self, msg_id: str, timeout: float, chars: int) -> ExecOutcome:
        message = f"ran longer than {timeout:g} s and was interrupted"
        try:
            self.km.interrupt_kernel()
        except Exception:
            return ExecOutcome("timeout", message, hung=True, output_chars=chars)
        end = time.monotonic() + 3.0
        while time.monotonic() < end:
            self._drain_iopub()
            msg = _receive(self.kc.shell_channel, 0.05)
            if msg is None:
                continue
            if _part(msg, "parent_header", "msg_id") == msg_id:
                return ExecOutcome("timeout", message, output_chars=chars)
            if not self.km.is_alive():
                break
        return ExecOutcome("timeout", message + " (it did not stop; the kernel was replaced)",
                           hung=True, output_chars=chars)

    def _drain_iopub(self, budget: int = 2000) -> int:
        chars = 0
        for _ in range(budget):
            msg = _receive(self.kc.iopub_channel)
            if msg is None:
                break
            text = _part(msg, "content", "text")
            chars += len(text) if isinstance(text, str) else 0
        return chars


_MALFORMED = object()
"""What :func:`_receive` gives for a message that is no Jupyter message."""


def _receive(channel, timeout: float = 0.0):
    """The next message on one of a kernel client's channels: a dict, ``None`` when none came in ``timeout``
    seconds, or :data:`_MALFORMED`. The kernel runs the student's code, which can send anything on the kernel's
    sockets (a bare frame, a signed message whose content is a list): such a message is dropped, never raised."""
    try:
        msg = channel.get_msg(timeout=timeout)
    except queue.Empty:
        return None
    except Exception:  # no identities delimiter, a bad signature, unreadable JSON
        return _MALFORMED
    return msg if isinstance(msg, dict) else _MALFORMED


def _part(msg, *keys):
    """``msg[key][key]...``, or ``None`` where a part is missing or not a mapping."""
    for key in keys:
        if not isinstance(msg, dict):
            return None
        msg = msg.get(key)
    return msg


def _folder_usage(folder: Path, max_bytes: int, max_entries: int) -> tuple[int, int]:
    """Bytes and entries under ``folder`` (symlinks not followed); stops counting past either limit."""
    total = entries = 0
    for top, dirs, files in os.walk(folder):
        for name in files + dirs:
            entries += 1
            try:
                total += os.lstat(os.path.join(top, name)).st_blocks * 512
            except OSError:
                pass
            if total > max_bytes or entries > max_entries:
                return total, entries
    return total, entries


FOLDER_PREFIX = "artanim-sb-"


def _locked_folder() -> tuple[int, Path]:
    """A fresh kernel folder and the lock that marks it in use (``<folder>.lock``, kernel-invisible)."""
    fd, lock = tempfile.mkstemp(prefix=FOLDER_PREFIX, suffix=".lock")
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    folder = Path(lock[: -len(".lock")])
    os.mkdir(folder, 0o700)
    return fd, folder


def sweep_stale_folders(tmp: str | None = None) -> list[str]:
    """Delete kernel folders left by a grader that was killed (their lock is free).

    Only folders of this user's locks are touched; a folder whose lock is
    held belongs to a running kernel. Returns the folders removed.
    """
    tmp = tmp or tempfile.gettempdir()
    removed = []
    for entry in os.scandir(tmp):
        if not (entry.name.startswith(FOLDER_PREFIX) and entry.name.endswith(".lock")):
            continue
        try:
            fd = os.open(entry.path, os.O_RDWR | os.O_NOFOLLOW | os.O_CLOEXEC)
        except OSError:
            continue
        try:
            if os.fstat(fd).st_uid != os.geteuid():
                continue
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                continue
            folder = entry.path[: -len(".lock")]
            shutil.rmtree(folder, ignore_errors=True)
            os.unlink(entry.path)
            removed.append(folder)
        finally:
            os.close(fd)
    return removed


def _check_overlays(overlays) -> list[tuple[str, str]]:
    checked = []
    for item in overlays or ():
        if not isinstance(item, (tuple, list)) or len(item) != 2:
            raise ValueError(f"an overlay is a (host_path, path_in_kernel) pair, not {item!r}")
        host, inside = str(item[0]), str(item[1])
        if not os.path.exists(host):
            raise ValueError(f"overlay source {host} does not exist")
        if not inside.startswith("/") or "\0" in inside:
            raise ValueError(f"overlay target must be an absolute path, not {inside!r}")
        checked.append((os.path.realpath(host), os.path.normpath(inside)))
    return checked


def _check_python_path(folders) -> list[str]:
    checked = []
    for folder in folders or ():
        folder = str(folder)
        if not folder.startswith("/") or not os.path.isdir(folder):
            raise ValueError(f"a python_path entry must be an existing absolute folder, not {folder!r}")
        checked.append(os.path.realpath(folder))
    return checked


def _kill_all_processes_of(uid: int) -> None:
    """Kill every process of a sandbox uid this grader leased (``kill(-1)`` as that uid)."""
    pid = os.fork()
    if pid == 0:
        try:
            os.setgid(uid)
            os.setuid(uid)
            os.kill(-1, signal.SIGKILL)
        except OSError:
            pass
        os._exit(0)
    os.waitpid(pid, 0)


def read_limited(path: Path, max_bytes: int) -> bytes:
    """Read at most ``max_bytes`` of a regular file, refusing symlinks, FIFOs and devices."""
    fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    try:
        import stat

        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise OSError(0, "not a regular file", str(path))
        chunks, left = [], max_bytes + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)


__all__ = ["MODES", "ExecOutcome", "Isolation", "Kernel", "KernelStartError", "Limits",
           "SandboxUnavailable", "UidLease", "read_limited", "select_mode", "software_paths"]
