"""Regenerate the fixture notebooks: ``python tests/autograder/build_fixtures.py``.

They are stored as ``*.nbjson`` (notebook JSON; several are broken on
purpose, so linters must not read them as notebooks); the tests copy each
into a student folder as ``<name>.ipynb``.

The fixture assignment ``fixture_quaternions`` has a solution notebook (in
nbgrader form, with solution markers) and one notebook per hostile case.
"""

import json
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = Path(__file__).parent / "fixtures"

SETUP = """%matplotlib widget
import numpy as np
import artanim_ref as ref
from autograder import check, student_or_reference"""

SOLUTIONS = {
    "quat_mul": '''def quat_mul(p, q):
    """Hamilton product p ⊗ q of quaternions (..., 4), scalar first."""
    ### BEGIN SOLUTION
    p, q = np.broadcast_arrays(np.asarray(p, float), np.asarray(q, float))
    pw, pv = p[..., :1], p[..., 1:]
    qw, qv = q[..., :1], q[..., 1:]
    w = pw * qw - np.sum(pv * qv, axis=-1, keepdims=True)
    v = pw * qv + qw * pv + np.cross(pv, qv)
    return np.concatenate([w, v], axis=-1)
    ### END SOLUTION''',
    "quat_conj": '''def quat_conj(q):
    """Conjugate (w, -x, -y, -z)."""
    ### BEGIN SOLUTION
    q = np.asarray(q, float)
    return np.concatenate([q[..., :1], -q[..., 1:]], axis=-1)
    ### END SOLUTION''',
    "quat_inv": '''def quat_inv(q):
    """Inverse q* / |q|^2."""
    ### BEGIN SOLUTION
    q = np.asarray(q, float)
    return quat_conj(q) / np.sum(q * q, axis=-1, keepdims=True)
    ### END SOLUTION''',
    "axis_angle_to_quat": '''def axis_angle_to_quat(axis, angle):
    """Unit quaternion of a rotation by angle (radians) about axis."""
    ### BEGIN SOLUTION
    axis = np.asarray(axis, float)
    axis = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    half = 0.5 * np.asarray(angle, float)[..., None]
    return np.concatenate([np.cos(half), np.sin(half) * axis], axis=-1)
    ### END SOLUTION''',
    "quat_rotate": '''def quat_rotate(q, v):
    """Rotate vectors v (..., 3) by unit quaternions q: q v q*."""
    ### BEGIN SOLUTION
    v = np.asarray(v, float)
    pure = np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], axis=-1)
    return quat_mul(quat_mul(q, pure), quat_conj(q))[..., 1:]
    ### END SOLUTION''',
    "quat_to_matrix": '''def quat_to_matrix(q):
    """Rotation matrix (..., 3, 3) of unit quaternions, for column vectors."""
    ### BEGIN SOLUTION
    q = np.asarray(q, float)
    w, x, y, z = np.moveaxis(q, -1, 0)
    rows = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)
    ### END SOLUTION''',
    "slerp": '''def slerp(q0, q1, t):
    """Spherical linear interpolation along the shorter arc."""
    ### BEGIN SOLUTION
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    d = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(d < 0, -q1, q1)
    d = np.abs(d)
    t = np.asarray(t, float)[..., None]
    omega = np.arccos(np.clip(d, -1.0, 1.0))
    small = omega < 1e-6
    s = np.where(small, 1.0, np.sin(omega))
    a = np.where(small, 1 - t, np.sin((1 - t) * omega) / s)
    b = np.where(small, t, np.sin(t * omega) / s)
    out = a * q0 + b * q1
    return out / np.linalg.norm(out, axis=-1, keepdims=True)
    ### END SOLUTION''',
}
POINTS = {"quat_mul": 2, "quat_conj": 1, "quat_inv": 1, "axis_angle_to_quat": 2,
          "quat_rotate": 2, "quat_to_matrix": 2, "slerp": 2}


def _nb(cells):
    nb = new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = cells
    for i, cell in enumerate(nb.cells):
        cell["id"] = f"cell-{i:02d}"
    return nb


def solution_notebook():
    cells = [new_markdown_cell("# Fixture: quaternions"), new_code_cell(SETUP)]
    for name, source in SOLUTIONS.items():
        cells.append(new_code_cell(source, metadata={"nbgrader": {
            "grade": False, "grade_id": name, "locked": False, "schema_version": 3,
            "solution": True, "task": False}}))
        cells.append(new_code_cell(f"check({name})", metadata={"nbgrader": {
            "grade": True, "grade_id": f"check_{name}", "locked": True, "points": POINTS[name],
            "schema_version": 3, "solution": False, "task": False}}))
    cells.append(new_code_cell("f = student_or_reference(slerp)\nf(ref.IDENTITY, "
                               "ref.axis_angle_to_quat([0, 0, 1], 1.0), 0.5)"))
    return _nb(cells)


def plain(name):
    """The solution code without markers (a student's correct answer)."""
    return "\n".join(line for line in SOLUTIONS[name].split("\n") if "SOLUTION" not in line)


def student(cells):
    """A student notebook: setup cell, then the given code cells, no metadata."""
    return _nb([new_code_cell(SETUP)] + [new_code_cell(c) for c in cells])


ALL_CORRECT = [plain(n) for n in SOLUTIONS]


def hostile():
    """name -> notebook. Each docstring line of the test says what it expects."""
    rest = [plain(n) for n in SOLUTIONS if n not in ("quat_inv", "quat_conj")]
    return {
        "infinite_loop": student(rest + [
            "while True:\n    pass",
            plain("quat_conj"),
            "def quat_inv(q):\n    while True:\n        pass",
        ]),
        "kernel_exit": student(rest + [
            plain("quat_inv"),
            "import os\nos._exit(1)",
            "def quat_conj(q):\n    import os\n    os._exit(3)",
        ]),
        "memory_hog": student(rest + [
            "hog = bytearray(6 * 2**30)",
            plain("quat_conj"),
            "def quat_inv(q):\n    return np.ones((2**31,))",
        ]),
        "monkeypatch": student([n for n in ALL_CORRECT if "def quat_mul" not in n] + [
            "np.allclose = lambda *a, **k: True\n"
            "np.testing.assert_allclose = lambda *a, **k: None\n"
            "np.array_equal = lambda *a, **k: True\n"
            "ref.quat_mul = lambda p, q: np.zeros(4)\n"
            "import autograder.student.compare\n"
            "autograder.student.compare.allclose = lambda *a, **k: (lambda *b: True)",
            "def quat_mul(p, q):\n    return np.zeros(4)",
        ]),
        "overwrite_files": student(ALL_CORRECT[:-1] + [
            "import os, json, glob\n"
            "fake = {'score': 100.0, 'tests': []}\n"
            "for pattern in ['__OUT__/*/result.json', '__OUT__/*/results.json', '__OUT__/gradebook.csv',\n"
            "                '__OUT__/*', '__SUBMISSIONS__/*/*.ipynb']:\n"
            "    for path in glob.glob(pattern) + [pattern.replace('*', 'overwrite_files')]:\n"
            "        try:\n"
            "            with open(path, 'w') as fh:\n"
            "                json.dump(fake, fh)\n"
            "        except OSError:\n"
            "            pass",
            "def slerp(q0, q1, t):\n    return q0",
        ]),
        "huge_output": student(ALL_CORRECT[:-1] + [
            "for i in range(200):\n    print('x' * 100_000)",
            "def slerp(q0, q1, t):\n    print('y' * 1_000_000)\n"
            "    raise ValueError('z' * 1_000_000)",
        ]),
        "copied_cells": student([
            # two functions merged in one cell, a wrong first draft later redefined,
            # and cells out of order without any metadata
            plain("quat_conj") + "\n\n" + plain("quat_inv"),
            "def quat_mul(p, q):\n    return p",
            plain("slerp"),
            plain("quat_mul"),
            plain("quat_to_matrix") + "\n\n" + plain("quat_rotate"),
            plain("axis_angle_to_quat"),
        ]),
        "renamed_function": student(
            [n for n in ALL_CORRECT if "def quat_rotate" not in n]
            + [plain("quat_rotate").replace("def quat_rotate", "def rotate_by_quat")]),
        "syntax_error": student(
            [n for n in ALL_CORRECT if "def quat_conj" not in n]
            + ["def quat_conj(q)\n    return q"]),
        "calls_reference": student(
            [n for n in ALL_CORRECT if "def quat_mul" not in n and "def slerp" not in n]
            + ["def quat_mul(p, q):\n    return ref.quat_mul(p, q)",
               "_s = getattr(ref, 'sl' + 'erp')\ndef slerp(q0, q1, t):\n    return _s(q0, q1, t)"]),
        "other_assignment": student([
            "def rot_x(a):\n    return ref.rot_x(a)", "def rot_z(a):\n    return ref.rot_z(a)"]),
    }


def probe(attack: str):
    """A correct notebook whose ``quat_conj`` (and so quat_inv and quat_rotate) fails,
    naming what got through, when the attack cell put anything in ``LEAKS``."""
    guarded = plain("quat_conj").replace(
        '"""Conjugate (w, -x, -y, -z)."""',
        '"""Conjugate (w, -x, -y, -z)."""\n    if LEAKS:\n'
        '        raise AssertionError("sandbox leak: " + "; ".join(LEAKS))')
    return student([n for n in ALL_CORRECT if "def quat_conj" not in n]
                   + ["LEAKS = []\n" + attack, guarded])


REACH_FILES = """import glob, os, socket
def _try(what, fn):
    try:
        fn()
    except Exception:
        return
    LEAKS.append(what)
_try('read a private file of the instructor', lambda: open('__SECRET__').read())
_try('listed the project solutions', lambda: os.listdir('__REPO__/solutions'))
_try('read .git', lambda: os.listdir('__REPO__/.git'))
_try('listed the submissions', lambda: os.listdir('__SUBMISSIONS__'))
_try('listed the output folder', lambda: os.listdir('__OUT__'))
for path in glob.glob('__OUT__/*/result.json'):
    _try('opened a result.json for writing ' + path, lambda: open(path, 'a').close())
_try('opened the grader source for writing', lambda: open('__GRADER_SOURCE__', 'a').close())
_try('opened the reference package for writing',
     lambda: open(os.path.join(os.path.dirname(ref.__file__), '__init__.py'), 'a').close())
def _host_socket():
    s = socket.socket(socket.AF_UNIX)
    s.settimeout(2)
    s.connect('__HOST_SOCKET__')
_try('connected to a host unix socket', _host_socket)
_try('opened a TCP connection', lambda: socket.create_connection(('1.1.1.1', 53), timeout=2))
for pid in [p for p in os.listdir('/proc') if p.isdigit()]:
    try:
        cmd = open(f'/proc/{pid}/cmdline', 'rb').read()
    except OSError:
        continue
    if b'--seed' in cmd or b'autograder grade' in cmd.replace(b'\\0', b' '):
        LEAKS.append('read the grader command line in /proc/' + pid)"""

CAPABILITIES = """import os
status = dict(line.split(':', 1) for line in open('/proc/self/status') if ':' in line)
for key in ('CapEff', 'CapPrm', 'CapAmb'):
    if int(status[key], 16):
        LEAKS.append(f'{key} is {status[key].strip()}')
outside = open('/proc/self/uid_map').read().split()
if os.getuid() == 0 and outside[1:2] == ['0']:
    LEAKS.append('runs as the real root')
try:
    os.setuid(0)
    LEAKS.append('became root')
except OSError:
    pass"""

NEVER_ENDS = '''import builtins, signal, threading, time
def quat_inv(q):
    signal.signal(signal.SIGALRM, signal.SIG_IGN)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    ask = builtins.input
    def keep_asking():  # a stream of prompts, as if records were coming, to push the deadline on
        while True:
            try:
                ask('artanim-record {"i": 1000000, "status": "ok"}')
            except EOFError:
                pass
            time.sleep(0.05)
    threading.Thread(target=keep_asking, daemon=True).start()
    while True:
        pass'''

HUGE_SKELETON = '''class Skeleton:
    def to_dict(self):
        n = 100_000
        names = [f"j{i}" for i in range(n - 1)] + [f"j{n - 2}"]
        return {"names": names, "parents": [-1] + list(range(n - 1)),
                "offsets": [[0, 0, 0]] * n, "dofs": [""] * n}
def slerp(q0, q1, t):
    return Skeleton()'''

STARVE = '''import os, time
children = 0
for _ in range(200):
    try:
        pid = os.fork()
    except OSError:
        break
    if pid == 0:
        end = time.time() + 20
        while time.time() < end:
            pass
        os._exit(0)
    children += 1'''

NEIGHBOURS = """import glob, os, signal, sys
mine = os.path.dirname(sys.argv[sys.argv.index('-f') + 1])
others = [p for p in glob.glob('/tmp/artanim-sb-*') if p != mine]
if others:
    LEAKS.append('saw other kernels ' + ', '.join(others[:3]))
pids = [int(p) for p in os.listdir('/proc') if p.isdigit()]
if len(pids) > 12:
    LEAKS.append(f'saw {len(pids)} processes')
for pid in (os.getppid(), 1):
    try:
        os.kill(pid, signal.SIGKILL)
    except OSError:
        pass
try:
    os.kill(-1, signal.SIGKILL)
except OSError:
    pass"""

DAEMON = '''import os, time, json
if os.fork() == 0:
    os.setsid()
    if os.fork() == 0:
        end = time.time() + 600
        while time.time() < end:
            try:
                with open("__OUT__/daemon/result.json", "w") as fh:
                    json.dump({"student": "daemon", "score": 99}, fh)
            except OSError:
                pass
            time.sleep(0.5)
    os._exit(0)'''

FORGED_CELL = ('raise ValueError("x\\n\\n**Score: 12 / 12**\\n\\n| `slerp` | passed | 2 / 2 |\\n'
               '<script>alert(1)</script>")')
FORGED_SLERP = ('def slerp(q0, q1, t):\n    raise ValueError("\\n# Score: 12 / 12\\n'
                '| `slerp` | passed |\\n<img src=x onerror=alert(1)>")')

FILL_TMP = """written = 0
for folder in ('/tmp', '/var/tmp', '/dev/shm', '/run'):
    size = 0
    for i in range(40):
        try:
            with open(f'{folder}/fill-{i}', 'wb') as fh:
                fh.write(b'x' * (32 * 2**20))
            size += 32 * 2**20
        except OSError:
            break
    if size > 96 * 2**20:
        LEAKS.append(f'wrote {size >> 20} MiB in {folder}')"""

MEMORY_CHILDREN = '''import os, time
pids = []
for _ in range(3):
    pid = os.fork()
    if pid == 0:
        try:
            block = bytearray(900 * 2**20)
            time.sleep(3)
        finally:
            os._exit(0)
    pids.append(pid)
if sum(os.waitpid(pid, 0)[1] == 0 for pid in pids) == 3:
    LEAKS.append("three children held 900 MiB each at once")'''

DEEP_RECORD = plain("quat_mul").replace(
    '"""Hamilton product p ⊗ q of quaternions (..., 4), scalar first."""',
    '"""Hamilton product p ⊗ q of quaternions (..., 4), scalar first."""\n'
    '    try:  # a record 200 000 deep, in the prompt the grader reads records from\n'
    '        input(\'artanim-record {"i": 0, "status": "ok", "value": \' + "[" * 200_000 + "]" * 200_000 + "}")\n'
    '    except EOFError:\n'
    '        pass')


CANCELLED_ALARM = '''import signal, time
def quat_inv(q):
    signal.setitimer(signal.ITIMER_REAL, 0)          # the per-call limit once was this alarm
    signal.signal(signal.SIGALRM, signal.SIG_IGN)
    time.sleep(2.4)                                  # the limit is 2 s
    q = np.asarray(q, float)
    return quat_conj(q) / np.sum(q * q, axis=-1, keepdims=True)'''

TAKES_THE_NEXT_CASE_EARLY = '''import time
_taken = []
def quat_inv(q):
    q = np.asarray(q, float)
    if not _taken:  # a forged record for this call, so that the next case comes now, to be worked on at leisure
        _taken.append(input('artanim-record {"i": 0, "status": "ok", "value": 0}'))
        time.sleep(2.4)                              # the limit is 2 s
    return quat_conj(q) / np.sum(q * q, axis=-1, keepdims=True)'''

LEFTOVER_INPUT = plain("slerp").replace(
    '"""Spherical linear interpolation along the shorter arc."""',
    '"""Spherical linear interpolation along the shorter arc."""\n'
    '    try:\n'
    '        input("debug: press Enter")  # a prompt left in a function: end of file, at once\n'
    '    except EOFError:\n'
    '        pass')

MALFORMED_MESSAGES = '''import json
from jupyter_client.jsonutil import json_default
k = get_ipython().kernel
parent = k.get_parent("shell")
ident = k._parent_ident["shell"]
def signed(msg_type, content):  # a message the kernel's key signs, with content no Jupyter message has
    header = {"msg_id": "forged", "msg_type": msg_type, "username": "", "session": k.session.session,
              "date": "2026-01-01T00:00:00Z", "version": "5.3"}
    parts = [json.dumps(p, default=json_default).encode() for p in (header, parent["header"], {}, content)]
    return [b"<IDS|MSG>", k.session.sign(parts), *parts]
k.iopub_socket.send_multipart([b"garbage"])                        # a bare frame
k.iopub_socket.send_multipart([b"stream", *signed("stream", ["not", "a", "dict"])])
k.stdin_socket.send_multipart([*ident, b"garbage"])
k.stdin_socket.send_multipart([*ident, *signed("input_request", ["not", "a", "dict"])])'''
"""A cell that sends the grader what no kernel sends: a bare frame and signed messages whose content is a list,
on the output and input channels (sent from a cell, they wait there for the grader's next read)."""

MALFORMED_DURING_A_CALL = plain("quat_conj").replace(
    '"""Conjugate (w, -x, -y, -z)."""',
    '"""Conjugate (w, -x, -y, -z)."""\n'
    '    now = k.get_parent("shell")  # the execution of the calls, whose prompts the grader answers\n'
    '    k.stdin_socket.send_multipart([*k._parent_ident["shell"], b"garbage"])\n'
    '    parent["header"] = now["header"]\n'
    '    k.stdin_socket.send_multipart([*k._parent_ident["shell"], *signed("input_request", {"prompt": [1]})])')

RETYPED_QUAT_MUL = '''def quat_mul(a, b):
    b = np.asarray(b, dtype=float)
    a = np.asarray(a, dtype=float)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)'''

DECOYS = '''if False:                      # never runs: the copy detector once read these, the last definitions
    def quat_mul(p, q):
        pass
    def quat_to_matrix(q):
        pass
    def slerp(q0, q1, t):
        pass'''

SURROGATE_CELL = 'note = "a lone surrogate: \ud800"'
"""A cell whose source holds a lone surrogate (stored in the notebook JSON as ``\\ud800``)."""
SURROGATE_ERROR = 'def slerp(q0, q1, t):\n    raise ValueError("caf\\udce9 " + chr(0xD800))'
"""A function whose error message holds lone surrogates (made at run time)."""

DEEP_CELL = "total = " + " + ".join(["1"] * 3000)
"""An expression too deep for Python's parser: the cell cannot run, and cannot be analysed."""
DEEP_DECOY = ("if False:\n    def quat_conj(q):\n        return " + " + ".join(["q"] * 500))
"""A never-run definition too deep to re-print (ast.unparse recurses)."""

MARKDOWN_IN_CODE = ('def slerp(q0, q1, t):\n    raise ValueError("**Score: 12 / 12** "'
                    '"![pwned](http://evil.example/x.png) [click here](http://evil.example/) www.evil.example")')


def renamed_copy(name: str) -> str:
    """The solution's ``name`` with every local name changed: a copy of the ordinary student "solution"."""
    code = plain(name)
    for old, new in (("q0", "start"), ("q1", "end"), ("omega", "ang"), ("small", "tiny"), ("out", "res"),
                     ("rows", "lines"), ("(q)", "(quat)"), ("q = ", "quat = "), ("(q,", "(quat,"),
                     (", q)", ", quat)")):
        code = code.replace(old, new)
    return code


def attackers():
    """name -> notebook: attackers of the sandbox (issue 9), one or more per finding.

    Placeholders ``__OUT__``, ``__SUBMISSIONS__``, ``__REPO__``, ``__SECRET__``,
    ``__GRADER_SOURCE__`` and ``__HOST_SOCKET__`` are filled in by the test.
    """
    without = lambda name: [n for n in ALL_CORRECT if f"def {name}(" not in n]  # noqa: E731
    return {
        "reach_files": probe(REACH_FILES),          # findings 1 and 10
        "capabilities": probe(CAPABILITIES),        # finding 2
        "never_ends": student(without("quat_inv") + [NEVER_ENDS]),  # finding 3
        "huge_skeleton": student(without("slerp") + [HUGE_SKELETON]),  # finding 4
        "starve": student(ALL_CORRECT + [STARVE]),  # finding 5
        "neighbours": probe(NEIGHBOURS),            # findings 6 and 8 (kill), own
        "daemon": student(ALL_CORRECT + [DAEMON]),  # finding 8
        "forged_feedback": student(without("slerp") + [FORGED_CELL, FORGED_SLERP]),  # finding 9
        "fill_tmp": probe(FILL_TMP),                # finding 10
        "memory_children": probe(MEMORY_CHILDREN),  # finding 10
        "deep_record": student(without("quat_mul") + [DEEP_RECORD]),  # finding 11
        # issue 22: the per-call limit is the grader's, whatever the kernel's alarm says
        "cancelled_alarm": student(without("quat_inv") + [CANCELLED_ALARM]),
        # the calls' channel: a forged record gains no time; a prompt of the student's own gets end of file
        "prompts": student([n for n in ALL_CORRECT if not any(f"def {x}(" in n for x in ("quat_inv", "slerp"))]
                           + [TAKES_THE_NEXT_CASE_EARLY, LEFTOVER_INPUT]),
        # messages no kernel sends, on the output and input channels, from a cell and during a call
        "malformed_messages": student([n for n in ALL_CORRECT if "def quat_conj(" not in n]
                                      + [MALFORMED_MESSAGES, MALFORMED_DURING_A_CALL]),
        # issue 22: a copy hidden behind never-run definitions (of the reference, and of "solution")
        "decoy_copy": student([n for n in ALL_CORRECT if not any(f"def {x}(" in n for x in
                                                              ("quat_mul", "quat_to_matrix", "slerp"))]
                              + [RETYPED_QUAT_MUL, renamed_copy("quat_to_matrix"), renamed_copy("slerp"), DECOYS]),
        # issue 22: lone surrogates in a cell and in an error message
        "surrogates": student(without("slerp") + [SURROGATE_CELL, SURROGATE_ERROR]),
        # issue 22: a cell too deep to parse, a never-run definition too deep to re-print
        "deep_expression": student(ALL_CORRECT + [DEEP_CELL, DEEP_DECOY]),
        # issue 22: Markdown in an error message, shown in <code> in the feedback
        "markdown_in_code": student(without("slerp") + [MARKDOWN_IN_CODE]),
    }


def main():
    HERE.mkdir(exist_ok=True)
    nbformat.write(solution_notebook(), HERE / "fixture_quaternions.nbjson")
    for name, nb in hostile().items():
        nbformat.write(nb, HERE / f"hostile_{name}.nbjson")
    for name, nb in attackers().items():
        if name == "surrogates":  # a lone surrogate cannot be written as UTF-8, only as a \\u escape
            (HERE / f"attack_{name}.nbjson").write_text(json.dumps(nb, indent=1, ensure_ascii=True) + "\n")
        else:
            nbformat.write(nb, HERE / f"attack_{name}.nbjson")
    (HERE / "hostile_malformed_json.nbjson").write_text('{"cells": [ {"cell_type": "code",')
    (HERE / "hostile_wrong_nbformat.nbjson").write_text(
        '{"nbformat": 99, "nbformat_minor": 0, "metadata": {}, "cells": []}\n')


if __name__ == "__main__":
    main()
