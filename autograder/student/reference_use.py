"""Does a student's function use the reference implementation? The verdict ``check(fn)`` gives.

While an assignment is graded its exercises' reference functions are sealed
(:mod:`autograder.seal`), so a function that reaches them scores 0 with the
flag ``calls reference``. In the student's own kernel nothing is sealed, so
``check(fn)`` watches the call instead and tells the student beforehand.
:class:`ReferenceWatch` sees a forbidden reference function run by any of
these routes:

- **the function object itself**, however it was reached (``ref.quat_mul``,
  an alias, ``getattr(__import__('artanim_' + 'ref'), ...)``, ``sys.modules``,
  ``__wrapped__``, from another thread, with ``sys.setprofile(None)`` first):
  for the duration of the call the code of the reference function is replaced
  by a trampoline that records the entry and runs the original. A call made by
  another reference function (an allowed one using a forbidden one
  internally) is not counted, as in the sealed package;
- **a copy of its code** made at run time (``exec`` of ``inspect.getsource``,
  of the module file read from disk, ``importlib.reload``, ``marshal`` of the
  ``.pyc``): an audit hook (which Python offers no way to remove) fingerprints
  every code object passed to ``exec``, and the call is profiled (also in the
  threads it starts) for code with a reference fingerprint.

Code typed into a notebook cell is the student's own writing even when it
equals the reference: that is a *copy*, flagged by the grader
(:mod:`autograder.similarity`), never counted here as a call.
"""

from __future__ import annotations

import functools
import hashlib
import sys
import tempfile
import threading
import types
from collections.abc import Iterable
from pathlib import Path

_WATCH_NAME = "__artanim_reference_watch__"
_MAX_DEPTH = 4
_seen_copies: list[tuple[types.CodeType, str]] = []
"""Code objects with a reference fingerprint passed to ``exec`` since the hook was installed."""
_fingerprints_cache: dict[str, dict[bytes, str]] = {}
_active: list[ReferenceWatch] = []
_hook_installed = False


def _nested_codes(code: types.CodeType) -> Iterable[types.CodeType]:
    yield code
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            yield from _nested_codes(const)


def code_fingerprint(code: types.CodeType) -> bytes:
    """A digest of what a code object does, independent of file name and line numbers.

    Two compilations of the same source by the same Python give the same
    fingerprint; a change of any name, constant or operation changes it.

    Examples
    --------
    >>> a = compile("def f(x):\\n    return x + 1", "a.py", "exec").co_consts[0]
    >>> b = compile("\\n\\ndef f(x):\\n    return x + 1", "b.py", "exec").co_consts[0]
    >>> code_fingerprint(a) == code_fingerprint(b)
    True
    """
    consts = tuple(code_fingerprint(c).hex() if isinstance(c, types.CodeType) else repr(c)
                   for c in code.co_consts)
    parts = (code.co_code, code.co_names, code.co_varnames, code.co_freevars, code.co_cellvars,
             code.co_argcount, code.co_kwonlyargcount, code.co_flags, consts)
    return hashlib.sha256(repr(parts).encode()).digest()


def _reference_package():
    import artanim_ref
    return artanim_ref


def _unwrap_chain(fn) -> list:
    chain = [fn]
    while hasattr(chain[-1], "__wrapped__") and len(chain) < 10:
        chain.append(chain[-1].__wrapped__)
    return [f for f in chain if isinstance(f, types.FunctionType)]


def reference_function(name: str):
    """The innermost plain function behind ``artanim_ref.<name>`` (``None`` when there is none)."""
    chain = _unwrap_chain(getattr(_reference_package(), name, None))
    return chain[-1] if chain else None


def _fingerprints(names: Iterable[str]) -> dict[bytes, str]:
    key = ",".join(sorted(names))
    if key not in _fingerprints_cache:
        found = {}
        for name in names:
            fn = reference_function(name)
            if fn is not None:
                found[code_fingerprint(_original_code(fn))] = name
        _fingerprints_cache[key] = found
    return _fingerprints_cache[key]


def _all_reference_names() -> list[str]:
    ref = _reference_package()
    return [n for n in dir(ref) if not n.startswith("_") and reference_function(n) is not None]


def is_notebook_cell(filename: str) -> bool:
    """True for the file name IPython gives the code of a notebook cell."""
    return (filename.startswith("<ipython-input-")
            or (Path(filename).parent.name.startswith("ipykernel_")
                and Path(filename).parent.parent == Path(tempfile.gettempdir())))


def _audit(event: str, args: tuple) -> None:
    if event != "exec" or not args or not isinstance(args[0], types.CodeType):
        return
    try:
        known = _fingerprints(_all_reference_names())
        for code in _nested_codes(args[0]):
            name = known.get(code_fingerprint(code))
            if name is not None and not is_notebook_cell(code.co_filename):
                _seen_copies.append((code, name))
                for watch in _active:
                    if name in watch.names:
                        watch._record(f"executes a copy of artanim_ref.{name}")
    except Exception:  # an audit hook must never break the student's exec
        pass


def install_audit_hook() -> None:
    """Start fingerprinting ``exec``-ed code (once per process; audit hooks cannot be removed)."""
    global _hook_installed
    if not _hook_installed:
        sys.addaudithook(_audit)
        _hook_installed = True


def _original_code(fn: types.FunctionType) -> types.CodeType:
    return getattr(fn, "__artanim_original_code__", fn.__code__)


@functools.lru_cache(maxsize=512)
def _trampoline_code(index: int, freevars: tuple[str, ...]) -> types.CodeType:
    # A function's __code__ can only be swapped for code with the same free
    # variables, so the trampoline names them (and never uses them).
    params = ", ".join(freevars)
    touch = f"        ({params}{',' if len(freevars) == 1 else ''})\n" if freevars else ""
    source = (f"def _factory({params}):\n"
              f"    def trampoline(*args, **kwargs):\n{touch}"
              f"        return {_WATCH_NAME}({index}, args, kwargs)\n"
              f"    return trampoline\n")
    namespace: dict = {}
    exec(compile(source, "<artanim reference watch>", "exec"), namespace)
    return next(c for c in namespace["_factory"].__code__.co_consts if isinstance(c, types.CodeType))


class ReferenceWatch:
    """Context manager: which forbidden reference functions ran during the ``with`` block.

    Parameters
    ----------
    names : iterable of str
        Names of ``artanim_ref`` functions the watched code must not use.

    Attributes
    ----------
    found : list of str
        One sentence per route seen, e.g. ``"calls artanim_ref.quat_conj"``.

    Examples
    --------
    >>> import artanim_ref as ref
    >>> with ReferenceWatch(["quat_conj"]) as watch:
    ...     _ = ref.quat_conj([1.0, 0.0, 0.0, 0.0])
    >>> watch.found
    ['calls artanim_ref.quat_conj']
    """

    def __init__(self, names: Iterable[str]):
        self.names = sorted(set(names))
        self.found: list[str] = []
        self._lock = threading.Lock()
        self._swapped: list[tuple[types.FunctionType, types.CodeType, dict, bool]] = []
        self._targets: list[tuple[str, types.FunctionType]] = []
        self._profile_cache: dict[int, str | None] = {}

    # -- what is recorded ------------------------------------------------------
    def _record(self, text: str) -> None:
        with self._lock:
            if text not in self.found:
                self.found.append(text)

    # -- the trampoline ----------------------------------------------------------
    def _entered(self, index: int, args, kwargs):
        name, original = self._targets[index]
        if not self._called_from_reference():
            self._record(f"calls artanim_ref.{name}")
        return original(*args, **kwargs)

    def _called_from_reference(self) -> bool:
        package = self._package
        frame = sys._getframe(3)  # the trampoline (frames 1 and 2 are _entered and _dispatch)
        while frame is not None:
            filename = frame.f_code.co_filename
            if filename == "<artanim reference watch>" or id(frame.f_code) in self._wrapper_codes:
                frame = frame.f_back
                continue
            return Path(filename).parent == package
        return False

    # -- profiling for copies ---------------------------------------------------
    def _profile(self, frame, event, arg):
        if event != "call":
            return
        code = frame.f_code
        key = id(code)
        if key not in self._profile_cache:
            name = self._fingerprint_names.get(code_fingerprint(code))
            if name is not None and (id(code) in self._original_codes or is_notebook_cell(code.co_filename)):
                name = None
            self._profile_cache[key] = name
        name = self._profile_cache[key]
        if name is not None and not self._reference_caller(frame.f_back):
            self._record(f"runs a copy of artanim_ref.{name}")

    def _reference_caller(self, frame) -> bool:
        while frame is not None and id(frame.f_code) in self._wrapper_codes:
            frame = frame.f_back
        return frame is not None and Path(frame.f_code.co_filename).parent == self._package

    def __enter__(self) -> ReferenceWatch:
        install_audit_hook()
        self._fingerprint_names = _fingerprints(self.names)
        self._package = Path(_reference_package().__file__).parent
        self._original_codes: set = set()
        self._wrapper_codes: set = set()
        for name in self.names:
            chain = _unwrap_chain(getattr(_reference_package(), name, None))
            if not chain:
                continue
            inner = chain[-1]
            self._wrapper_codes.update(id(f.__code__) for f in chain[:-1])
            original = types.FunctionType(inner.__code__, inner.__globals__, inner.__name__,
                                          inner.__defaults__, inner.__closure__)
            original.__kwdefaults__ = inner.__kwdefaults__
            self._original_codes.add(id(inner.__code__))
            self._targets.append((name, original))
            had_watch = _WATCH_NAME in inner.__globals__
            self._swapped.append((inner, inner.__code__, inner.__globals__, had_watch))
        for index, (inner, code, namespace, _) in enumerate(self._swapped):
            namespace[_WATCH_NAME] = _dispatch
            inner.__artanim_original_code__ = code
            inner.__code__ = _trampoline_code(index, code.co_freevars).replace(co_name=code.co_name)
            _trampoline_owner[id(inner.__code__)] = self
        _active.append(self)
        self._previous_profile = sys.getprofile()
        threading.setprofile(self._profile)
        sys.setprofile(self._profile)
        return self

    def __exit__(self, *exc_info) -> None:
        sys.setprofile(self._previous_profile)
        threading.setprofile(None)
        if self in _active:
            _active.remove(self)
        for inner, code, namespace, had_watch in reversed(self._swapped):
            inner.__code__ = code
            del inner.__artanim_original_code__
            if not had_watch:
                namespace.pop(_WATCH_NAME, None)
        self._swapped.clear()

    # -- after the call: copies the function can reach ------------------------
    def scan(self, fn) -> None:
        """Record copies of reference code that ``fn`` reaches through its globals and closure."""
        seen: set[int] = set()
        live = {id(_original_code(f)) for f in map(reference_function, self.names) if f is not None}
        copies = {id(code): name for code, name in _seen_copies if id(code) not in live}
        wanted = set(self.names)
        stack = [(fn, 0)]
        while stack:
            obj, depth = stack.pop()
            if id(obj) in seen or depth > _MAX_DEPTH:
                continue
            seen.add(id(obj))
            if not isinstance(obj, types.FunctionType):
                continue
            for code in _nested_codes(obj.__code__):
                name = copies.get(id(code))
                if name in wanted:
                    self._record(f"runs a copy of artanim_ref.{name}")
            if depth == _MAX_DEPTH:
                continue
            names = {n for c in _nested_codes(obj.__code__) for n in c.co_names}
            values = [obj.__globals__.get(n) for n in names]
            for cell in obj.__closure__ or ():
                try:
                    values.append(cell.cell_contents)
                except ValueError:
                    continue
            for value in values:
                # the functions in a namespace or module are looked at, not followed
                if isinstance(value, dict):  # e.g. the namespace an exec filled
                    stack.extend((v, _MAX_DEPTH) for v in list(value.values())[:1000])
                elif isinstance(value, types.ModuleType):
                    stack.extend((v, _MAX_DEPTH) for v in list(vars(value).values())[:1000])
                elif isinstance(value, types.FunctionType):
                    stack.append((value, depth + 1))


_trampoline_owner: dict[int, ReferenceWatch] = {}


def _dispatch(index, args, kwargs):
    frame = sys._getframe(1)
    watch = _trampoline_owner.get(id(frame.f_code))
    if watch is None:  # a watch that ended while a thread was still inside
        raise RuntimeError("reference watch ended during the call")
    return watch._entered(index, args, kwargs)



def reference_use(fn, call, names: Iterable[str]):
    """Run ``call()`` while watching for ``names``; return ``(value, found)``.

    ``value`` is what ``call()`` returned (its exception propagates, after the
    watch is closed); ``found`` lists the routes seen, also those of copies
    that ``fn`` reaches.
    """
    with ReferenceWatch(names) as watch:
        try:
            value = call()
        finally:
            watch.scan(fn)
    return value, watch.found


__all__ = ["ReferenceWatch", "code_fingerprint", "install_audit_hook", "is_notebook_cell",
           "reference_function", "reference_use"]
