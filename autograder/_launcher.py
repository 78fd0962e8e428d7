"""Start a kernel under limits and isolation; each stage ends in ``exec``.

``python -I -S _launcher.py STAGE SETTINGS_FILE -- ARGV...``

``outer`` (on the host, as the grader's user): resource limits, the
kernel's cgroup, ``PR_SET_PDEATHSIG``, a clean environment, then ``exec``
of ``ARGV`` (bubblewrap, which runs the ``inner`` stage in the new
namespaces). ``inner`` (inside the sandbox): drops to the leased uid when
started as root (empty capability bounding set, ``no_new_privs``), checks
that no capability is left and that the software is readable, writes what
applied to ``settings["report"]``, then ``exec``s the kernel. ``trusted``
(``--unsafe-trusted-no-sandbox`` only): limits and ``PR_SET_PDEATHSIG``,
then the kernel, unisolated. A check that fails writes ``{"fatal": ...}``
to the report and exits: the grader then refuses instead of grading.
This file imports only the standard library: it must start fast.
"""

import ctypes
import json
import os
import resource
import signal
import socket
import sys

PR_SET_PDEATHSIG = 1
PR_CAPBSET_DROP = 24
PR_SET_NO_NEW_PRIVS = 38
EXIT_REFUSED = 78


def _prctl(option, arg):
    libc = ctypes.CDLL(None, use_errno=True)
    return libc.prctl(option, arg, 0, 0, 0)


def _apply_limits(limits, report):
    for name, value in limits.items():
        if value is None:
            continue
        try:
            resource.setrlimit(getattr(resource, name), (value, value))
            report[name] = value
        except (ValueError, OSError) as exc:
            report[name] = f"not applied ({exc})"


def _fatal(settings, message):
    with open(settings["report"], "w") as fh:
        json.dump({"fatal": message}, fh)
    sys.exit(EXIT_REFUSED)


def _capabilities():
    caps = {}
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("Cap"):
                key, value = line.split(":")
                caps[key] = int(value, 16)
    return caps


def _outer(settings, argv):
    report = {}
    _apply_limits({k: v for k, v in settings["limits"].items() if k != "RLIMIT_NPROC"}, report)
    for procs in settings.get("cgroup_procs", []):
        with open(procs, "w") as fh:
            fh.write(str(os.getpid()))
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() == 1:
        sys.exit(1)  # the grader is already gone
    os.execve(argv[0], argv, settings["env"])


def _inner(settings, argv):
    report = {}
    uid = settings.get("uid")
    single = settings["mode"] == "single-student-uid"
    if settings["mode"] == "root-uid" or single:
        if os.geteuid() != 0 or uid is None:
            _fatal(settings, f"the {settings['mode']} sandbox did not start as root")
        for cap in range(64):
            _prctl(PR_CAPBSET_DROP, cap)
        os.setgroups([])
        os.setresgid(uid, uid, uid)
        os.setresuid(uid, uid, uid)
    _apply_limits(settings["limits"], report)
    _prctl(PR_SET_NO_NEW_PRIVS, 1)
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    caps = _capabilities()
    if caps.get("CapEff") or caps.get("CapPrm") or caps.get("CapAmb"):
        _fatal(settings, f"the kernel still has capabilities ({caps}); refusing to grade")
    if (settings["mode"] == "root-uid" or single) and os.getuid() == 0:
        _fatal(settings, "the kernel is still root; refusing to grade")
    for path in settings.get("unreachable", []):
        if os.access(path, os.R_OK) or os.access(os.path.join(path, "__init__.py"), os.R_OK):
            _fatal(settings, f"the kernel's uid {os.getuid()} can read {path} (the real reference): "
                   "without namespaces it must be readable by root only (chmod 700 a folder above it)")
    for path in settings.get("needed", []):
        if not os.access(path, os.R_OK | os.X_OK):
            _fatal(settings, f"the sandbox uid {os.getuid()} cannot read {path}: install Python "
                   "and the course where every user can read them (e.g. chmod -R a+rX), or run "
                   "the grader as an ordinary user (user-namespace mode)")
    if single:
        report.update({
            "user": f"uid {os.getuid()} (leased for this kernel), no capabilities, no_new_privs",
            "network": "NOT isolated (single-student-uid: no network namespace)",
            "files": ("no mount namespace: only what the kernel's uid may read or write by file "
                      "permissions; the real reference and the grader's folders are root-only"),
            "processes": ("no pid namespace: other processes are visible, but other uids' cannot be "
                          "signalled; the kernel's uid is killed as a whole"),
        })
        os.makedirs(settings["home"], mode=0o700, exist_ok=True)
        _start_kernel(settings, argv, report)
        return
    names = sorted(name for _, name in socket.if_nameindex())
    namespace = "user namespace, " if settings["mode"] == "user-namespace" else ""
    report.update({
        "user": (f"uid {os.getuid()} (leased for this kernel), no capabilities, no_new_privs"
                 if settings["mode"] == "root-uid" else
                 f"uid {os.getuid()} in its own user namespace, no capabilities, no_new_privs"),
        "network": f"none (own network namespace; interfaces: {', '.join(names) or 'none'})",
        "files": (f"{namespace}own mount namespace: only the software (read-only) and the kernel's "
                  "folder; private tmpfs /tmp /var/tmp /dev/shm /run"),
        "processes": "own pid namespace (other processes invisible), killed as a whole",
    })
    _start_kernel(settings, argv, report)


def _trusted(settings, argv):
    report = {}
    _apply_limits(settings["limits"], report)
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    try:
        os.setsid()
    except OSError:
        pass  # already a session leader (jupyter_client starts kernels in a new session)
    report.update({
        "user": f"uid {os.getuid()} (UNISOLATED: the grader's own user, trusted option)",
        "network": "allowed (UNISOLATED)",
        "files": "everything the grader's user can reach (UNISOLATED)",
        "processes": "own session; not contained",
    })
    home = settings["home"]
    settings["home"] = os.path.join(os.path.dirname(settings["report"]), "home")
    settings["env"] = {k: v.replace(home, settings["home"]) for k, v in settings["env"].items()}
    _start_kernel(settings, argv, report)


def _start_kernel(settings, argv, report):
    home = settings["home"]
    os.umask(0o077)
    for sub in ("", ".matplotlib", ".ipython", ".jupyter"):
        os.makedirs(os.path.join(home, sub), exist_ok=True)
    with open(settings["report"], "w") as fh:
        json.dump(report, fh)
    log = os.open(settings["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    os.dup2(log, 1)
    os.dup2(log, 2)
    os.close(log)
    os.chdir(home)
    os.execve(argv[0], argv, settings["env"])


def main():
    split = sys.argv.index("--")
    stage, settings_file = sys.argv[1], sys.argv[2]
    with open(settings_file) as fh:
        settings = json.load(fh)
    argv = sys.argv[split + 1:]
    {"outer": _outer, "inner": _inner, "trusted": _trusted}[stage](settings, argv)


if __name__ == "__main__":
    main()
