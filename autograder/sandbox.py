"""A student's kernel: a separate process under limits, in a throw-away folder.

:class:`Kernel` starts an IPython kernel through ``_launcher.py`` (resource
limits, no network where the system allows it, an unprivileged uid when the
grader runs as root), with a fresh temporary working directory and HOME,
talking over Unix sockets inside that folder. :meth:`Kernel.execute` runs
code with a time limit, interrupts it when it runs too long, notices when the
kernel dies, and throws the output away (only its size is counted).
"""

from __future__ import annotations

import json
import os
import queue
import resource
import shutil
import signal
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

LAUNCHER = Path(__file__).with_name("_launcher.py")
UID_BASE = 61000
"""Kernels started by root run as uid ``UID_BASE + pid % 4000`` (one uid per grader process)."""


@dataclass
class Limits:
    """Limits of one kernel. Memory and file size in bytes, times in seconds."""

    memory_bytes: int = 2 * 2**30
    cpu_seconds: int = 600
    file_bytes: int = 64 * 2**20
    processes: int = 256
    cell_timeout: float = 60.0
    startup_timeout: float = 60.0
    no_network: bool = True
    drop_privileges: bool = True
    hide: tuple[str, ...] = ()
    """Folders the kernel must not see (grader output, submissions); hidden when root."""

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

    user: str = ""
    network: str = ""
    files: str = ""
    limits: dict = field(default_factory=dict)
    workdir: str = "fresh temporary folder (also HOME)"
    transport: str = "unix sockets in the temporary folder"

    def to_dict(self) -> dict:
        return asdict(self)


def _sandbox_uid() -> int:
    return UID_BASE + os.getpid() % 4000


def _kernel_env(home: Path) -> dict:
    return {
        "PATH": os.environ.get("PATH", "/usr/bin:/bin"),
        "HOME": str(home), "USER": "student", "LOGNAME": "student",
        "LANG": "C.UTF-8", "LC_ALL": "C.UTF-8",
        "MPLBACKEND": "Agg", "MPLCONFIGDIR": str(home / ".matplotlib"),
        "IPYTHONDIR": str(home / ".ipython"), "JUPYTER_RUNTIME_DIR": str(home / ".jupyter"),
        "JUPYTER_PLATFORM_DIRS": "1",
        "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
        "PYTHONDONTWRITEBYTECODE": "1", "PYTHONNOUSERSITE": "1",
        "ARTANIM_GRADING": "1",
    }


class Kernel:
    """One sandboxed kernel. Use as a context manager or call :meth:`shutdown`."""

    def __init__(self, limits: Limits | None = None):
        self.limits = limits or Limits()
        self.dir = Path(tempfile.mkdtemp(prefix="artanim-sb-"))
        self.work = self.dir / "work"
        self.home = self.work
        self.uid: int | None = None
        self.isolation = Isolation()
        self.km = None
        self.kc = None
        self._counter = 0

    # -- life cycle ---------------------------------------------------------
    def start(self) -> Kernel:
        from jupyter_client import KernelManager
        from jupyter_client.kernelspec import KernelSpec

        self.work.mkdir()
        for sub in (".matplotlib", ".ipython", ".jupyter"):
            (self.home / sub).mkdir()
        is_root = os.geteuid() == 0
        drop_note = ""
        bridges: list[list[str]] = []
        if is_root and self.limits.drop_privileges:
            bridges, problem = _bridges_for(_sandbox_uid())
            if problem:
                drop_note = (f"uid 0 (not changed: {problem} is not readable by an unprivileged "
                             "user)")
            else:
                self.uid = _sandbox_uid()
        if self.uid is not None:
            for path in [self.dir, *self.dir.rglob("*")]:
                os.chown(path, self.uid, self.uid)
        os.chmod(self.dir, 0o700)
        connection = self.dir / "connection.json"
        report = self.dir / "launch-report.json"
        settings = {
            "limits": self.limits.rlimits(), "no_network": self.limits.no_network,
            "uid": self.uid, "gid": self.uid, "cwd": str(self.work),
            "hide": [str(Path(p).resolve()) for p in self.limits.hide],
            "readonly": _software_folders(), "bridges": bridges if self.uid is not None else [],
            "stage": str(self.dir / "bridge"),
            "env": _kernel_env(self.home), "report": str(report), "log": str(self.dir / "kernel.log"),
        }
        settings_file = self.dir / "launch-settings.json"
        settings_file.write_text(json.dumps(settings))
        argv = [sys.executable, str(LAUNCHER), str(settings_file), "--",
                sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
        km = KernelManager(transport="ipc", ip=str(self.dir / "k"),
                           connection_file=str(connection))
        km._kernel_spec = KernelSpec(argv=argv, display_name="artanim sandbox",
                                     language="python", interrupt_mode="signal")
        km.write_connection_file()
        if self.uid is not None:
            os.chown(connection, self.uid, self.uid)
        self.km = km
        km.start_kernel()
        self.kc = km.client()
        self.kc.start_channels()
        try:
            self.kc.wait_for_ready(timeout=self.limits.startup_timeout)
        except RuntimeError as exc:
            raise RuntimeError(f"the sandboxed kernel did not start: {exc}") from exc
        self.isolation = self._read_report(report)
        if drop_note:
            self.isolation.user = drop_note
        return self

    def _read_report(self, report: Path) -> Isolation:
        try:
            data = json.loads(report.read_text())
        except (OSError, ValueError):
            return Isolation(user="unknown", network="unknown")
        limits = {k: v for k, v in data.items() if k.startswith("RLIMIT_")}
        return Isolation(user=data.get("user", ""), network=data.get("network", ""),
                         files=data.get("files", ""), limits=limits)

    @property
    def alive(self) -> bool:
        return self.km is not None and self.km.is_alive()

    def shutdown(self) -> None:
        """Stop the kernel, every process it started, and delete its folder."""
        if self.kc is not None:
            self.kc.stop_channels()
        if self.km is not None:
            try:
                self.km.shutdown_kernel(now=True)
            except Exception:
                pass
        if self.uid is not None:
            _kill_all_processes_of(self.uid)
        shutil.rmtree(self.dir, ignore_errors=True)
        self.km = self.kc = None

    def __enter__(self) -> Kernel:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.shutdown()

    # -- running code -------------------------------------------------------
    def new_file(self, stem: str) -> Path:
        """A fresh path in the kernel's folder that the kernel may write."""
        self._counter += 1
        path = self.dir / f"{stem}-{self._counter}-{os.urandom(4).hex()}.jsonl"
        return path

    def execute(self, code: str, timeout: float, silent: bool = False,
                progress=None) -> ExecOutcome:
        """Run ``code``; give up after ``timeout`` seconds without progress.

        ``progress()``, when given, is polled; each time it returns true the
        time limit starts again (used while a batch of calls writes results).
        """
        msg_id = self.kc.execute(code, silent=silent, store_history=not silent,
                                 allow_stdin=False, stop_on_error=False)
        deadline = time.monotonic() + timeout
        chars = 0
        while True:
            chars += self._drain_iopub()
            try:
                msg = self.kc.get_shell_msg(timeout=0.02)
            except queue.Empty:
                msg = None
            if msg is not None and msg["parent_header"].get("msg_id") == msg_id:
                return self._outcome(msg["content"], chars)
            if not self.km.is_alive():
                return ExecOutcome("died", "the kernel stopped (os._exit, crash or memory limit)",
                                   output_chars=chars)
            if progress is not None and progress():
                deadline = time.monotonic() + timeout
            if time.monotonic() > deadline:
                return self._interrupt(msg_id, timeout, chars)

    @staticmethod
    def _outcome(content: dict, chars: int) -> ExecOutcome:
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
            try:
                msg = self.kc.get_shell_msg(timeout=0.05)
            except queue.Empty:
                continue
            if msg["parent_header"].get("msg_id") == msg_id:
                return ExecOutcome("timeout", message, output_chars=chars)
            if not self.km.is_alive():
                break
        return ExecOutcome("timeout", message + " (it did not stop; the kernel was replaced)",
                           hung=True, output_chars=chars)

    def _drain_iopub(self, budget: int = 2000) -> int:
        chars = 0
        for _ in range(budget):
            try:
                msg = self.kc.get_iopub_msg(timeout=0)
            except queue.Empty:
                break
            content = msg.get("content", {})
            chars += len(content.get("text", "")) if isinstance(content.get("text"), str) else 0
        return chars


def _software_folders() -> list[str]:
    """Folders holding the grader and Python (made read-only for a root kernel)."""
    import sysconfig

    folders = {str(Path(__file__).resolve().parents[1]), sys.prefix, sys.base_prefix,
               sysconfig.get_paths()["purelib"]}
    return sorted(f for f in folders if f != "/")


_access_cache: dict[int, tuple[list[list[str]], str]] = {}


def _bridges_for(uid: int) -> tuple[list[list[str]], str]:
    """How to make the kernel's software reachable by ``uid``.

    Returns ``(bridges, problem)``. Each bridge ``[blocked, keep]`` names a
    folder ``uid`` cannot enter (e.g. ``/root``, mode 0700, when Python lives
    in ``/root/.pyenv``) and the child of it that the kernel needs. The
    launcher covers ``blocked`` with an empty tmpfs in the kernel's own mount
    namespace and mounts ``keep`` back, read-only, so the kernel can run
    Python without seeing anything else there. ``problem`` is non-empty when
    some needed path is unreadable for another reason (then no uid change).
    """
    if uid in _access_cache:
        return _access_cache[uid]
    import sysconfig

    needed = [os.path.realpath(sys.executable), sysconfig.get_paths()["stdlib"],
              sysconfig.get_paths()["purelib"], str(Path(__file__).resolve().parent)]
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read)
        answer = {"bridges": [], "problem": ""}
        try:
            os.setgid(uid)
            os.setuid(uid)
            for path in needed:
                parts = Path(path).parts
                for depth in range(1, len(parts)):
                    folder = str(Path(*parts[:depth]))
                    if not os.access(folder, os.X_OK):
                        bridge = [folder, str(Path(*parts[:depth + 1]))]
                        if bridge not in answer["bridges"]:
                            answer["bridges"].append(bridge)
                        break
                else:
                    if not os.access(path, os.R_OK):
                        answer["problem"] = path
        except OSError as exc:
            answer["problem"] = f"setuid ({exc})"
        os.write(write, json.dumps(answer).encode())
        os._exit(0)
    os.close(write)
    chunks = []
    while chunk := os.read(read, 65536):
        chunks.append(chunk)
    os.close(read)
    os.waitpid(pid, 0)
    answer = json.loads(b"".join(chunks).decode())
    _access_cache[uid] = (answer["bridges"], answer["problem"])
    return _access_cache[uid]


def _kill_all_processes_of(uid: int) -> None:
    """Kill every process of the sandbox uid (a forked child does ``kill(-1)`` as that uid)."""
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
    """Read a file the kernel wrote, refusing symlinks and reading at most ``max_bytes``."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0))
    try:
        return os.read(fd, max_bytes + 1)[: max_bytes + 1]
    finally:
        os.close(fd)


__all__ = ["ExecOutcome", "Isolation", "Kernel", "Limits", "read_limited", "resource"]
