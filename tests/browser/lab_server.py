"""Start and stop a private JupyterLab server for the browser tests.

The server runs on 127.0.0.1 on a free port, with a random token, from a
temporary copy of the course folders, and with its own config, data,
runtime, settings and home folders, so a run never reads the user's Jupyter
setup and never writes into the repository.
"""

from __future__ import annotations

import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from dataclasses import dataclass
from pathlib import Path

#: Course folders copied into the server's working directory.
COPIED_FOLDERS = ("solutions", "notebooks", "docs")

#: Settings every test run needs; `labconfig/default_setting_overrides.json`
#: in the private config folder is read by jupyterlab_server.
SETTING_OVERRIDES = {
    # No "Would you like to receive official Jupyter news?" toast, no update check.
    "@jupyterlab/apputils-extension:notification": {"fetchNews": "false", "checkForUpdates": False},
    # Every cell stays in the DOM, so outputs and widgets below the fold can be inspected.
    "@jupyterlab/notebook-extension:tracker": {"windowingMode": "none"},
    # A test that ends while a kernel runs must not block on a dialog.
    "@jupyterlab/apputils-extension:sessionDialogs": {"skipKernelRestartDialog": True},
}

#: Front-end plugins switched off: the news feed and the update announcements.
DISABLED_PLUGINS = {"@jupyterlab/apputils-extension:announcements": True}


def free_port() -> int:
    """Return a TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@dataclass
class LabServer:
    """A running JupyterLab server.

    Attributes
    ----------
    url : str
        Base URL, ``http://127.0.0.1:<port>``.
    token : str
        The server's token; every request must carry it.
    root : Path
        The server's working directory (a copy of the course folders).
    log_path : Path
        File holding the server's stdout and stderr.
    """

    url: str
    token: str
    root: Path
    log_path: Path
    process: subprocess.Popen

    def lab_url(self, notebook: str) -> str:
        """URL that opens ``notebook`` (relative to ``root``) in a fresh workspace."""
        return f"{self.url}/lab/tree/{notebook}?reset&token={self.token}"

    def api(self, path: str, method: str = "GET") -> object:
        """Call the REST API at ``/api/<path>`` and return the decoded JSON (or None)."""
        return self.api_get(f"/api/{path}", method)

    def api_get(self, url_path: str, method: str = "GET") -> object:
        """Request ``url_path`` (from the server's root) with the token; return the decoded JSON."""
        request = urllib.request.Request(
            f"{self.url}{url_path}", method=method, headers={"Authorization": f"token {self.token}"}
        )
        with urllib.request.urlopen(request, timeout=10) as response:
            body = response.read()
        return json.loads(body) if body else None

    def shutdown_kernels(self) -> None:
        """Stop every kernel, so the next notebook does not share the CPU with old ones."""
        for session in self.api("sessions"):
            self.api(f"sessions/{session['id']}", method="DELETE")

    def log_tail(self, n_chars: int = 3000) -> str:
        """The end of the server log, for failure messages."""
        return self.log_path.read_text(errors="replace")[-n_chars:]


def _write_private_config(config_dir: Path) -> None:
    labconfig = config_dir / "labconfig"
    labconfig.mkdir(parents=True, exist_ok=True)
    (labconfig / "default_setting_overrides.json").write_text(json.dumps(SETTING_OVERRIDES, indent=1))
    (labconfig / "page_config.json").write_text(json.dumps({"disabledExtensions": DISABLED_PLUGINS}, indent=1))
    # news_url None turns the news feed off on the server side as well.
    server_config = {"LabApp": {"news_url": None}, "LanguageServerManager": {"autodetect": False}}
    (config_dir / "jupyter_server_config.json").write_text(json.dumps(server_config, indent=1))


def _private_environment(base: Path) -> dict[str, str]:
    dirs = {
        "HOME": base / "home",
        "JUPYTER_CONFIG_DIR": base / "config",
        "JUPYTER_DATA_DIR": base / "data",
        "JUPYTER_RUNTIME_DIR": base / "runtime",
        "JUPYTERLAB_SETTINGS_DIR": base / "settings",
        "JUPYTERLAB_WORKSPACES_DIR": base / "workspaces",
        "IPYTHONDIR": base / "ipython",
        "MPLCONFIGDIR": base / "matplotlib",
    }
    for path in dirs.values():
        path.mkdir(parents=True, exist_ok=True)
    env = {key: value for key, value in os.environ.items() if not key.startswith(("JUPYTER", "IPYTHON"))}
    env.update({key: str(path) for key, path in dirs.items()})
    env["PYTHONUNBUFFERED"] = "1"
    # The kernels must import artanim_ref and autograder from the repository.
    repo = str(Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = os.pathsep.join(p for p in (repo, os.environ.get("PYTHONPATH", "")) if p)
    return env


def copy_course(repo: Path, root: Path, extra_files: list[Path]) -> None:
    """Copy the course folders, and ``extra_files`` into ``root/fixtures``."""
    root.mkdir(parents=True, exist_ok=True)
    for name in COPIED_FOLDERS:
        if (repo / name).is_dir():
            shutil.copytree(repo / name, root / name, ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    (root / "fixtures").mkdir(exist_ok=True)
    for path in extra_files:
        shutil.copy2(path, root / "fixtures" / path.name)


def start_lab(base: Path, root: Path, timeout: float = 90.0) -> LabServer:
    """Start JupyterLab in ``root`` with private folders under ``base``; wait until it answers.

    Raises
    ------
    RuntimeError
        If the server exits or does not answer ``/api/status`` within ``timeout`` seconds.
    """
    env = _private_environment(base)
    _write_private_config(Path(env["JUPYTER_CONFIG_DIR"]))
    port, token = free_port(), secrets.token_hex(16)
    log_path = base / "jupyterlab.log"
    command = [
        sys.executable, "-m", "jupyterlab",
        "--no-browser",
        "--ServerApp.ip=127.0.0.1",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={root}",
        "--ServerApp.terminals_enabled=False",
    ]  # fmt: skip
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        command.append("--allow-root")  # containers and CI runners often run as root
    with open(log_path, "wb") as log:
        process = subprocess.Popen(command, cwd=root, env=env, stdout=log, stderr=subprocess.STDOUT)
    server = LabServer(f"http://127.0.0.1:{port}", token, root, log_path, process)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(f"JupyterLab exited with code {process.returncode}:\n{server.log_tail()}")
        try:
            server.api("status")
            return server
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            time.sleep(0.25)
    stop_lab(server)
    raise RuntimeError(f"JupyterLab did not answer /api/status within {timeout:.0f} s:\n{server.log_tail()}")


def stop_lab(server: LabServer, grace: float = 10.0) -> None:
    """Stop the server: shut kernels down, terminate, and kill if it lingers."""
    if server.process.poll() is None:
        try:
            server.shutdown_kernels()
        except (urllib.error.URLError, ConnectionError, TimeoutError, OSError):
            pass
        server.process.terminate()
        try:
            server.process.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            server.process.kill()
            server.process.wait(timeout=grace)
