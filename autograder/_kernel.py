# ruff: noqa: F821  (encode, loads and MAX_BYTES come from the codec source sent first)
# Kernel-side helper of the grader.
#
# The grader sends this file's source (after the codec's) to the student's
# kernel and executes it in a fresh namespace before every batch of calls, so
# nothing the student's code redefined can stand in for it. It calls the
# student's function on each case with a time limit and appends one JSON line
# per case to a results file. Nothing here judges an answer: the grader does.

import json as _json
import signal as _signal
import sys as _sys


class _ArtanimCallTimeout(BaseException):
    pass


def _alarm(signum, frame):
    raise _ArtanimCallTimeout


def run_cases(user_ns, name, cases_json, out_path, timeout, ref_file, ref_line):
    """Call ``user_ns[name]`` on every case; write results to ``out_path``."""
    with open(out_path, "w") as out:
        fn = user_ns.get(name)
        if fn is None or not callable(fn):
            out.write(_json.dumps({"missing": True}) + "\n")
            return
        cases = loads(cases_json)
        previous = _signal.signal(_signal.SIGALRM, _alarm)
        try:
            for index, (args, kwargs) in enumerate(cases):
                record = _run_one(fn, args, kwargs, timeout, ref_file, ref_line)
                record["i"] = index
                line = _json.dumps(record)
                if len(line) > MAX_BYTES:
                    line = _json.dumps({"i": index, "status": "error",
                                        "error": "returned a value too large to send back"})
                out.write(line + "\n")
                out.flush()
                if record["status"] == "timeout":
                    break
        finally:
            _signal.setitimer(_signal.ITIMER_REAL, 0)
            _signal.signal(_signal.SIGALRM, previous)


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
