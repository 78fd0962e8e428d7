# ruff: noqa: F821  (encode, loads and MAX_BYTES come from the codec source sent first)
# Kernel-side helper of the grader.
#
# The grader sends this file's source (after the codec's) to the student's
# kernel and executes it in a fresh namespace for every call, so nothing the
# student's code redefined can stand in for it. It calls the student's
# function on one case and writes one JSON line to a results file: the
# answer (or the error), whether the exercise's own reference ran, and where
# the code of the function that ran was defined. Nothing here judges an answer
# or decides a timeout: the grader does, by its own clock. The alarm set here
# only stops a slow call early; a student who cancels it gains nothing.

import hashlib as _hashlib
import json as _json
import os as _os
import signal as _signal
import sys as _sys


class _ArtanimCallTimeout(BaseException):
    pass


def _alarm(signum, frame):
    raise _ArtanimCallTimeout


def _code_of(fn):
    """Where the code of ``fn`` was defined: its file's base name, first line, and a digest of its bytecode."""
    code = getattr(fn, "__code__", None)
    if code is None or not isinstance(getattr(code, "co_code", None), bytes):
        return None
    try:
        return {"file": _os.path.basename(str(code.co_filename))[:200], "line": int(code.co_firstlineno),
                "bytecode": _hashlib.sha256(code.co_code).hexdigest()[:16]}
    except Exception:
        return None


def run_case(user_ns, name, index, case_json, out_path, timeout, ref_file, ref_line):
    """Call ``user_ns[name]`` on one case; write its record (or ``{"missing": true}``) to ``out_path``."""
    with open(out_path, "w") as out:
        fn = user_ns.get(name)
        if fn is None or not callable(fn):
            out.write(_json.dumps({"missing": True}) + "\n")
            return
        args, kwargs = loads(case_json)
        previous = _signal.signal(_signal.SIGALRM, _alarm)
        try:
            record = _run_one(fn, args, kwargs, timeout, ref_file, ref_line)
        finally:
            _signal.setitimer(_signal.ITIMER_REAL, 0)
            _signal.signal(_signal.SIGALRM, previous)
        record["i"] = index
        record["code"] = _code_of(fn)
        line = _json.dumps(record)
        if len(line) > MAX_BYTES:
            line = _json.dumps({"i": index, "status": "error", "code": record["code"],
                                "error": "returned a value too large to send back"})
        out.write(line + "\n")


def _run_one(fn, args, kwargs, timeout, ref_file, ref_line):
    called_reference = []

    def profile(frame, event, arg):
        code = frame.f_code
        if event == "call" and code.co_firstlineno == ref_line and code.co_filename == ref_file:
            called_reference.append(True)

    record = {"status": "ok"}
    before = _fingerprints(args, kwargs)
    try:
        _sys.setprofile(profile)
        _signal.setitimer(_signal.ITIMER_REAL, timeout)
        value = fn(*args, **kwargs)
    except _ArtanimCallTimeout:
        record = {"status": "timeout", "error": f"took longer than {timeout:g} s"}
    except KeyboardInterrupt:
        record = {"status": "timeout", "error": "interrupted after running too long"}
    except NotImplementedError as exc:
        record = {"status": "not_implemented", "error": str(exc)[:300]}
    except BaseException as exc:  # the student's code may raise anything, even SystemExit
        record = {"status": "error", "error": f"{type(exc).__name__}: {str(exc)[:300]}"}
    finally:
        _signal.setitimer(_signal.ITIMER_REAL, 0)
        _sys.setprofile(None)
    if record["status"] == "ok":
        try:
            record["value"] = encode(value)
        except Exception as exc:
            record = {"status": "error", "error": f"returned a value the grader cannot read: {exc}"}
    if record["status"] == "ok":
        after = _fingerprints(args, kwargs)
        keys = list(range(len(args))) + list(kwargs)
        record["changed"] = [keys[i] for i in range(len(keys)) if before[i] is not None and before[i] != after[i]]
    record["called_reference"] = bool(called_reference)
    return record


_MISSING = object()


def with_reference(user_ns, substitutes, call):
    """Run ``call()`` with some of the student's functions replaced by ``artanim_ref``'s, then put them back.

    ``substitutes`` maps a name in the student's namespace to the reference
    function that stands in for it (the grader asks only for functions that
    are not sealed in this kernel).
    """
    import artanim_ref

    saved = {name: user_ns.get(name, _MISSING) for name in substitutes}
    try:
        for name, reference in substitutes.items():
            user_ns[name] = getattr(artanim_ref, reference)
        return call()
    finally:
        for name, value in saved.items():
            if value is _MISSING:
                user_ns.pop(name, None)
            else:
                user_ns[name] = value


def _fingerprints(args, kwargs):
    """One text per argument that changes whenever the argument does (the grader reports arguments
    the student's function changed in place)."""
    found = []
    for value in list(args) + list(kwargs.values()):
        try:
            found.append(_json.dumps(encode(value), sort_keys=True))
        except Exception:
            found.append(None)
    return found
