"""Start a kernel under limits: run as a script, then replaced by the kernel.

``python _launcher.py SETTINGS_FILE -- KERNEL_ARGV...``

Runs as the grader's user, applies the resource limits, moves into a new
network namespace when the system allows it, drops to an unprivileged uid
when started as root, then ``exec``s the kernel (same pid, so the grader can
still interrupt it). What was applied is written to ``settings["report"]``.
This file imports only the standard library: it must start fast.
"""

import ctypes
import json
import os
import resource
import sys

CLONE_NEWUSER = 0x10000000
CLONE_NEWNET = 0x40000000


def _unshare(flags):
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.unshare(flags) != 0:
        return os.strerror(ctypes.get_errno())
    return None


MS_RDONLY, MS_NOSUID, MS_NODEV, MS_NOEXEC = 1, 2, 4, 8
MS_REMOUNT, MS_BIND, MS_MOVE, MS_REC, MS_PRIVATE = 32, 4096, 8192, 16384, 1 << 18
CLONE_NEWNS = 0x00020000
PR_CAPBSET_DROP = 24
# CAP_NET_ADMIN, CAP_SYS_MODULE, CAP_SYS_RAWIO, CAP_SYS_PTRACE, CAP_SYS_ADMIN, CAP_MKNOD
DROPPED_CAPABILITIES = (12, 16, 17, 19, 21, 27)


def _mount(libc, source, target, fstype, flags, data):
    args = [None if a is None else a.encode() for a in (source, target, fstype)]
    if libc.mount(args[0], args[1], args[2], flags, None if data is None else data.encode()) != 0:
        raise OSError(ctypes.get_errno(), os.strerror(ctypes.get_errno()), target)


def _bridge(libc, blocked, keep, stage):
    """Cover ``blocked`` with an empty tmpfs and mount its child ``keep`` back into it."""
    os.makedirs(stage, mode=0o700)
    _mount(libc, keep, stage, None, MS_BIND | MS_REC, None)
    _mount(libc, "tmpfs", blocked, "tmpfs", MS_NOSUID | MS_NODEV, "size=16k,mode=755")
    os.mkdir(keep, 0o755)
    _mount(libc, stage, keep, None, MS_MOVE, None)
    _mount(libc, None, keep, None, MS_BIND | MS_REMOUNT | MS_RDONLY, None)


def _isolate_files(hide, readonly, bridges=(), stage=""):
    """Root only: hide the grader's folders and make the software read-only, in a
    private mount namespace, then drop the capabilities that could undo it.

    ``bridges`` are ``[blocked, keep]`` pairs from the grader: folders the
    kernel's uid cannot enter, and the child of each that holds the software
    the kernel needs (see ``sandbox._bridges_for``).
    """
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.unshare(CLONE_NEWNS) != 0:
        return f"not applied ({os.strerror(ctypes.get_errno())})"
    try:
        _mount(libc, None, "/", None, MS_REC | MS_PRIVATE, None)
        for i, (blocked, keep) in enumerate(bridges):
            _bridge(libc, blocked, keep, f"{stage}-{i}")
        for path in readonly:
            if os.path.isdir(path):
                _mount(libc, path, path, None, MS_BIND | MS_REC, None)
                _mount(libc, None, path, None, MS_BIND | MS_REMOUNT | MS_RDONLY, None)
        for path in hide:
            if os.path.isdir(path):
                _mount(libc, "tmpfs", path, "tmpfs", MS_NOSUID | MS_NODEV | MS_NOEXEC,
                       "size=16k,mode=000")
        for cap in DROPPED_CAPABILITIES:
            libc.prctl(PR_CAPBSET_DROP, cap, 0, 0, 0)
    except OSError as exc:
        return f"partly applied ({exc})"
    shown = f", {len(bridges)} private folder(s) reduced to the software in them" if bridges else ""
    return (f"grader folders hidden ({len(hide)}), software read-only ({len(readonly)}){shown}, "
            "mount capabilities dropped")


def _isolate_network(can_setuid):
    error = _unshare(CLONE_NEWNET)
    if error is None:
        return "none (new network namespace)"
    if not can_setuid:
        error2 = _unshare(CLONE_NEWUSER | CLONE_NEWNET)
        if error2 is None:
            return "none (new user and network namespace)"
        error = f"{error}; user namespace: {error2}"
    return f"not applied ({error})"


def main():
    split = sys.argv.index("--")
    with open(sys.argv[1]) as fh:
        settings = json.load(fh)
    argv = sys.argv[split + 1:]
    report = {}
    limits = settings["limits"]
    for name, value in limits.items():
        if value is None:
            continue
        which = getattr(resource, name)
        try:
            resource.setrlimit(which, (value, value))
            report[name] = value
        except (ValueError, OSError) as exc:
            report[name] = f"not applied ({exc})"
    is_root = os.geteuid() == 0
    report["network"] = _isolate_network(is_root) if settings.get("no_network", True) else "allowed"
    uid, gid = settings.get("uid"), settings.get("gid")
    bridges = settings.get("bridges", [])
    if is_root:
        report["files"] = _isolate_files(settings.get("hide", []), settings.get("readonly", []),
                                         bridges, settings.get("stage", ""))
    else:
        report["files"] = "not applied (needs root)"
    unreachable = bridges and not report["files"].startswith("grader folders hidden")
    if unreachable:
        uid = None  # the software would be out of the unprivileged user's reach
    if is_root and uid is not None:
        os.setgroups([])
        os.setgid(gid)
        os.setuid(uid)
        report["user"] = f"uid {uid}"
    else:
        why = ": the software could not be made reachable" if unreachable else ""
        report["user"] = f"uid {os.getuid()} (not changed{why})"
    with open(settings["report"], "w") as fh:
        json.dump(report, fh)
    log = os.open(settings["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    os.dup2(log, 1)
    os.dup2(log, 2)
    os.close(log)
    os.chdir(settings["cwd"])
    os.umask(0o077)
    os.execve(argv[0], argv, settings["env"])


if __name__ == "__main__":
    main()
