"""Run a command as root that cannot create namespaces, as in an unprivileged container.

Usage: ``python no_namespaces.py COMMAND...`` (as root). The command runs in a
new user namespace that maps uids and gids 0-65535 to themselves (so root can
still switch to an unprivileged uid, as in a Docker container), with its own
mount namespace (the caller's mounts are untouched), new user namespaces
disabled (``max_user_namespaces`` = 0) and ``CAP_SYS_ADMIN`` dropped from the
bounding set, so neither a mount, network or pid namespace nor a nested
user namespace can be created.
"""

import ctypes
import os
import sys

CLONE_NEWNS = 0x00020000
CLONE_NEWUSER = 0x10000000


def main(argv: list[str]) -> int:
    libc = ctypes.CDLL(None, use_errno=True)
    ready_r, ready_w = os.pipe()
    mapped_r, mapped_w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(ready_r)
        os.close(mapped_w)
        if libc.unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0:
            os._exit(90)
        os.write(ready_w, b"1")
        os.read(mapped_r, 1)
        os.setresgid(0, 0, 0)
        os.setresuid(0, 0, 0)
        with open("/proc/sys/user/max_user_namespaces", "w") as f:
            f.write("0")
        os.execvp("setpriv", ["setpriv", "--bounding-set", "-sys_admin", "--inh-caps", "-sys_admin", "--", *argv])
    os.close(ready_w)
    os.close(mapped_r)
    os.read(ready_r, 1)
    for name in ("uid_map", "gid_map"):
        with open(f"/proc/{pid}/{name}", "w") as f:
            f.write("0 0 65536\n")
    os.write(mapped_w, b"1")
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
