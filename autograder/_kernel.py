# ruff: noqa: F821  (encode, loads and MAX_BYTES come from the codec source sent first)
# Kernel-side helper of the grader.
#
# Every exercise's calls are one execution: the grader loads this file's code
# (after the codec's) afresh into a new namespace, so nothing the student's
# code redefined can stand in for it, and ``serve`` asks the grader for each
# case with ``input()`` (the kernel's stdin channel): the grader's reply is
# the case, the next prompt carries its record, one JSON object: the answer
# (or the error), whether the exercise's own reference ran, and where the code
# of the function that ran was defined. Nothing here judges an answer or
# decides a timeout: the grader does, by its own clock, from the reply that
# sent a case to the prompt that brings its record; no case is sent before
# the record of the one before it came. The alarm set here only stops a slow
# call early; a student who cancels it gains nothing.

import builtins as _builtins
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


PROMPT = "artanim-record "
"""What every prompt of :func:`serve` starts with; the rest is a record (JSON)."""


def serve(user_ns, name, timeout, ref_file, ref_line):
    """Ask the grader for cases and call ``user_ns[name]`` on each, until the grader's reply is empty.

    The first prompt carries no record; each later one the record of the case
    the grader's last reply held (``"<index> <case JSON>"``).
    """
    ask = _builtins.input  # the kernel's, for this execution (the grader allows stdin for it alone)
    reply = ask(PROMPT + "{}")
    while reply:
        index, _, case_json = reply.partition(" ")
        record = run_case(user_ns, name, int(index), case_json, timeout, ref_file, ref_line)
        line = _json.dumps(record)
        if len(line) > MAX_BYTES:
            line = _json.dumps({"i": record["i"], "status": "error", "code": record.get("code"),
                                "error": "returned a value too large to send back"})
        reply = ask(PROMPT + line)


def run_case(user_ns, name, index, case_json, timeout, ref_file, ref_line):
    """Call ``user_ns[name]`` on one case: its record (``{"missing": true}`` when there is no such function)."""
    fn = user_ns.get(name)
    if fn is None or not callable(fn):
        return {"i": index, "missing": True}
    args, kwargs = loads(case_json)
    previous = _signal.signal(_signal.SIGALRM, _alarm)
    try:
        record = _run_one(fn, args, kwargs, timeout, ref_file, ref_line)
    finally:
        _signal.setitimer(_signal.ITIMER_REAL, 0)
        _signal.signal(_signal.SIGALRM, previous)
    record["i"] = index
    record["code"] = _code_of(fn)
    return record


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
        raise  # the grader's interrupt at its deadline: it no longer answers, so the calls end here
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
