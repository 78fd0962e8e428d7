"""Comparators: how a received answer is judged against the expected one.

Each factory returns a :class:`Comparator`, called as
``compare(expected, received, case) -> Comparison``. Comparators never raise
on a bad answer (wrong type, wrong shape, NaN): they say what is wrong in
``Comparison.detail``.

A comparator made here carries its *spec*, the factory's name and
arguments as plain data (``{"name": "allclose", "atol": 1e-9, "rtol":
1e-9}``), so the stored cases of an exercise (:mod:`autograder.student.stored`)
name it and :func:`from_spec` rebuilds the same comparator in a student's
kernel. Comparisons that need to turn an answer into something else first
(Euler angles into a matrix, joint angles into joint positions) name a
*converter* of :data:`CONVERTERS` rather than holding a function.

The comparators also say *where* a wrong answer differs: each carries a
``mismatch`` function (the arrays as compared and which entries differ)
that :func:`explain` turns into words (the first differing joint, row,
column or entries, see :func:`autograder.student.formatting.differences`).
:func:`autograder.student.judge.judge` adds that to the detail of every
failure, so ``check()`` and the grader's feedback show the same. A comparator
can be told what the answer is (``answer=``, see :data:`ANSWER_KINDS`: points
of a chain, a boolean, the step of an iterative solver), so that a difference
is said in those terms, and says how far a wrong answer is from right
(:meth:`Comparator.severity`), so that the case shown first is the most
telling one.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from autograder.student.case import Case, Comparison
from autograder.student.formatting import (
    angle,
    angle_step_differences,
    boolean_differences,
    differences,
    input_labeller,
    point_differences,
    quaternion_step_differences,
    short,
)


class Comparator:
    """A comparison rule: ``comparator(expected, received, case) -> Comparison``.

    Parameters
    ----------
    spec : dict or None
        ``{"name": factory, **arguments}``, from which :func:`from_spec`
        rebuilds it; ``None`` for a comparator built from a function (it
        grades, but its exercise's cases cannot be stored).
    compare : callable
        ``compare(expected, received, case) -> Comparison``.
    mismatch : callable, optional
        ``mismatch(expected, received, case, columns, arg_names)``: ``None``,
        a sentence, or ``(expected array, received array, bad mask)`` for
        :func:`autograder.student.formatting.differences`.
    severity : callable, optional
        ``severity(expected, received, case) -> float``: how far a failing
        answer is from being accepted, in units of the tolerance (see
        :meth:`severity`).
    answer : dict, optional
        What the answer is (one of :data:`ANSWER_KINDS`, checked by the factory), kept in ``spec``.
    """

    def __init__(self, spec: dict | None, compare: Callable, mismatch: Callable | None = None,
                 severity: Callable | None = None, answer: dict | None = None):
        self.spec = spec if answer is None else {**spec, "answer": answer}
        self._compare = compare
        self.mismatch = mismatch
        self._severity = severity
        self.answer = answer

    def __call__(self, expected, received, case: Case) -> Comparison:
        return self._compare(expected, received, case)

    def severity(self, expected, received, case: Case) -> float:
        """How telling a failing answer is: its largest error divided by the error allowed there.

        ``inf`` for an answer that cannot be compared at all (wrong type or
        shape: nothing about it is close), ``0`` for one that contains NaN or
        inf (it says only that something broke), 1 when the comparator
        cannot tell. The judge shows the most telling failing case first
        (:func:`autograder.student.judge.most_telling_first`), so a sign slip
        is shown on a case where it moves the answer by a lot, not on a tiny
        angle where it is a rounding-sized difference.
        """
        if self._severity is None:
            return 1.0
        try:
            value = float(self._severity(expected, received, case))
        except Exception:  # ranking must never cost the student the verdict itself
            return 1.0
        return value if value == value else 0.0

    def __repr__(self) -> str:
        return f"<comparator {self.spec!r}>"


NOT_COMPARABLE = float("inf")
"""Severity of an answer of the wrong type or shape."""
NOT_FINITE = 0.0
"""Severity of an answer that contains NaN or inf."""


def _ratio(err, allowed) -> float:
    """``max(err / allowed)`` over the entries that exceed what is allowed (a zero tolerance gives a huge ratio)."""
    err = np.asarray(err, dtype=float)
    allowed = np.broadcast_to(np.asarray(allowed, dtype=float), err.shape)
    over = err > allowed
    if not over.any():
        return 0.0
    return float(np.max(err[over] / np.maximum(allowed[over], 1e-300)))


def _float_severity(expected, received, error) -> float:
    """Severity of an array answer: ``error(exp, arr)`` (a ratio) once it is an array of the expected shape."""
    exp = np.asarray(expected, dtype=float)
    try:
        arr = np.asarray(received, dtype=float)
    except (TypeError, ValueError):
        return NOT_COMPARABLE
    if arr.shape != exp.shape:
        return NOT_COMPARABLE
    if not np.all(np.isfinite(arr)):
        return NOT_FINITE
    return error(exp, arr)


ANSWER_KINDS = ("points", "boolean", "step")
"""What an answer can be declared to be, so that a difference is told in its own terms.

``{"kind": "points", "names": [...], "batch": "pose", "inputs": [...]}``: points of a
chain, ``(..., P, d)``, named (``["hip", "knee", "foot"]``); the leading axes are a
batch of ``batch`` (``"pose"``), each labelled by the ``inputs`` parameters it came from.
``{"kind": "boolean", "true": "locked", "false": "not locked", "inputs": [...]}``: a
yes/no answer, said in words. ``{"kind": "step", "start": 1, "count": "iterations", "unit": "sweep"}``:
the answer is where an iterative solver gets from the start in argument ``start``; a
case whose keyword ``count`` is 1 asks for one step (called ``unit``, default "step"),
and a wrong one is told as the step it takes (:func:`autograder.student.formatting.angle_step_differences`,
:func:`autograder.student.formatting.quaternion_step_differences`).
"""


def _answer(answer: dict | None) -> dict | None:
    if answer is None:
        return None
    if not isinstance(answer, dict) or answer.get("kind") not in ANSWER_KINDS:
        raise ValueError(f"an answer's kind is one of {ANSWER_KINDS}, not {answer!r}")
    return dict(answer)


def _step_start(answer: dict | None, case: Case):
    """The start of a step-kind answer's case, or ``None``."""
    if not answer or answer.get("kind") != "step":
        return None
    start = answer.get("start", 0)
    if isinstance(start, int) and start < len(case.args):
        return case.args[start]
    return case.kwargs.get(start)


def one_step(answer: dict | None, case: Case) -> bool:
    """Whether ``case`` asks a step-kind answer for a single step of its solver."""
    if not answer or answer.get("kind") != "step" or not answer.get("count"):
        return False
    count = case.kwargs.get(answer["count"])
    return count is not None and not isinstance(count, bool) and count == 1


_FACTORIES: dict[str, Callable[..., Comparator]] = {}


def _factory(fn):
    _FACTORIES[fn.__name__] = fn
    return fn


def from_spec(spec: dict) -> Comparator:
    """The comparator a spec names (see :class:`Comparator`).

    Examples
    --------
    >>> compare = from_spec({"name": "allclose", "atol": 0.1, "rtol": 0.0})
    >>> compare(np.zeros(2), np.array([0.05, 0.0]), Case("c")).ok
    True
    >>> from_spec({"name": "nonsense"})
    Traceback (most recent call last):
    ...
    ValueError: unknown comparator 'nonsense' (known: allclose, each, ...)
    """
    if not isinstance(spec, dict) or spec.get("name") not in _FACTORIES:
        name = spec.get("name") if isinstance(spec, dict) else spec
        raise ValueError(f"unknown comparator {name!r} (known: {', '.join(sorted(_FACTORIES))})")
    arguments = {k: v for k, v in spec.items() if k != "name"}
    if spec["name"] == "each":
        return each(*(from_spec(part) for part in arguments["parts"]), names=arguments.get("names"))
    return _FACTORIES[spec["name"]](**arguments)


def _as_float_array(received, expected_shape) -> tuple[np.ndarray | None, str]:
    try:
        arr = np.asarray(received, dtype=float)
    except (TypeError, ValueError):
        return None, f"expected an array of shape {expected_shape}, got {type(received).__name__}"
    if arr.shape != tuple(expected_shape):
        return None, f"expected shape {tuple(expected_shape)}, got shape {arr.shape}"
    if not np.all(np.isfinite(arr)):
        return None, f"the answer contains NaN or inf ({_non_finite_entries(arr)})"
    return arr, ""


def _non_finite_entries(arr: np.ndarray) -> str:
    """``"entry [1] is nan"`` or ``"3 entries are NaN or inf, the first [0, 2] (nan)"``."""
    where = np.argwhere(~np.isfinite(arr))
    first = tuple(int(i) for i in where[0])
    label = "[" + ", ".join(map(str, first)) + "]" if first else "the value"
    value = arr[first] if first else arr
    if len(where) == 1:
        return f"{'entry ' if first else ''}{label} is {value}"
    return f"{len(where)} entries are NaN or inf, the first {label} ({value})"


def explain(comparator: Comparator, expected, received, case: Case, *, columns: str | None = None,
            arg_names=None) -> str:
    """Where ``received`` differs from ``expected``, as ``comparator`` judges them.

    ``""`` when the comparator does not say (a suite's own comparator), when
    the answer could not be compared at all (its detail says why), or when the
    answer is a single value already shown in full. ``columns="joint"`` labels
    the columns of a Jacobian.

    Examples
    --------
    >>> compare = allclose(atol=1e-9)
    >>> explain(compare, np.eye(2), np.array([[1.0, 0.0], [0.5, 1.0]]), Case("c"))
    'only entry [1, 0] (row 1, column 0) differs: expected 0, received 0.5'
    """
    mismatch = getattr(comparator, "mismatch", None)
    if mismatch is None:
        return ""
    try:
        found = mismatch(expected, received, case, columns, arg_names)
        if found is None or isinstance(found, str):
            return found or ""
        exp, rec, bad = found
        return differences(exp, rec, bad, case, columns=columns, arg_names=arg_names)
    except Exception:  # explaining must never cost the student the verdict itself
        return ""


# -- converters: what an answer is turned into before it is compared ---------------------------
def _extrinsic(case: Case) -> bool:
    if "extrinsic" in case.kwargs:
        return bool(case.kwargs["extrinsic"])
    return bool(case.args[2]) if len(case.args) > 2 else False


def _euler_matrix(angles, case: Case):
    """Euler angles of the case's sequence (``case.args[1]``) as rotation matrices."""
    import artanim_ref

    return artanim_ref.euler_to_matrix(angles, case.args[1], _extrinsic(case))


def _planar_rotation(angles, case: Case):
    """Angles in the plane as rotations about z."""
    import artanim_ref

    return artanim_ref.rot_z(angles)


def _planar_arm(angles, case: Case, lengths=0):
    """Joint angles of a planar arm as its joint positions; ``lengths`` is the argument index (or indices)
    that hold the link lengths."""
    import artanim_ref

    links = [case.args[i] for i in lengths] if isinstance(lengths, (list, tuple)) else case.args[lengths]
    return artanim_ref.planar_fk(links, angles)


CONVERTERS: dict[str, Callable] = {
    "euler_matrix": _euler_matrix,
    "planar_rotation": _planar_rotation,
    "planar_arm": _planar_arm,
}
"""Named conversions for :func:`same_rotation_via` and :func:`same_points_via`: ``convert(answer, case, **options)``."""


def _converter(via, options: dict) -> tuple[Callable, str | None]:
    if callable(via):
        return (lambda answer, case: via(answer, case)), None
    if via not in CONVERTERS:
        raise ValueError(f"unknown converter {via!r} (known: {', '.join(sorted(CONVERTERS))})")
    convert = CONVERTERS[via]
    return (lambda answer, case: convert(answer, case, **options)), via


# -- the comparators ---------------------------------------------------------------------------
@_factory
def allclose(atol: float = 1e-9, rtol: float = 1e-9, answer: dict | None = None) -> Comparator:
    """Element-wise closeness, ``|r - e| <= atol + rtol |e|``, with equal shapes.

    ``answer`` declares what the answer is (see :data:`ANSWER_KINDS`): points of a
    chain or a boolean, so that a difference is told in those terms.

    Examples
    --------
    >>> locked = allclose(atol=0.0, rtol=0.0, answer={"kind": "boolean", "true": "locked", "false": "not locked"})
    >>> locked(np.array(True), np.array(False), Case("c")).detail
    'returned False (not locked) where True (locked) is expected'
    """
    kind = _answer(answer)
    is_boolean = kind is not None and kind["kind"] == "boolean"

    def compare(expected, received, case: Case) -> Comparison:
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return Comparison(False, why)
        err = np.abs(arr - exp)
        ok = bool(np.all(err <= atol + rtol * np.abs(exp)))
        if ok:
            return Comparison(True)
        if is_boolean:
            if exp.ndim == 0:
                return Comparison(False, boolean_differences(exp, arr, kind.get("true", ""), kind.get("false", "")))
            wrong = int(np.sum(arr != exp))
            return Comparison(False, f"{wrong} of {exp.size} answers " + ("is wrong" if wrong == 1 else "are wrong"))
        return Comparison(False, f"largest difference {err.max():.3g}")

    def mismatch(expected, received, case, columns=None, arg_names=None):
        exp = np.asarray(expected, dtype=float)
        arr, _ = _as_float_array(received, exp.shape)
        if arr is None:
            return None
        bad = np.abs(arr - exp) > atol + rtol * np.abs(exp)
        if kind is None:
            return exp, arr, bad
        if is_boolean:
            if exp.ndim == 0:
                return ""  # the detail says it all
            label = input_labeller(case, arg_names, kind.get("inputs"), exp.shape)
            return boolean_differences(exp, arr, kind.get("true", ""), kind.get("false", ""), label)
        if kind["kind"] == "points" and exp.ndim >= 2:
            label = input_labeller(case, arg_names, kind.get("inputs"), exp.shape[:-2])
            return point_differences(exp, arr, bad.any(axis=-1), kind.get("names"), kind.get("batch", "pose"),
                                     label)
        return exp, arr, bad

    def severity(expected, received, case):
        return _float_severity(expected, received, lambda e, r: _ratio(np.abs(r - e), atol + rtol * np.abs(e)))

    return Comparator({"name": "allclose", "atol": atol, "rtol": rtol}, compare, mismatch, severity, answer=kind)


@_factory
def same_quaternion_rotation(atol: float = 1e-9, answer: dict | None = None) -> Comparator:
    """Quaternions ``(..., 4)`` compared as rotations: ``q`` and ``-q`` are equal.

    With ``answer={"kind": "step", "start": k}`` the answer is one step of a solver
    from the rotations in argument ``k`` (e.g. new joint rotations ``(J, 4)``), and a
    wrong one is told joint by joint as the turn the step makes.
    """
    kind = _answer(answer)

    def _errors(exp, arr):
        return np.minimum(np.abs(arr - exp).max(axis=-1), np.abs(arr + exp).max(axis=-1))

    def compare(expected, received, case: Case) -> Comparison:
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return Comparison(False, why)
        err = _errors(exp, arr)
        ok = bool(np.all(err <= atol))
        return Comparison(ok, "" if ok else f"largest difference (up to sign) {err.max():.3g}")

    def mismatch(expected, received, case, columns=None, arg_names=None):
        exp = np.asarray(expected, dtype=float)
        arr, _ = _as_float_array(received, exp.shape)
        if arr is None:
            return None
        bad = _errors(exp, arr) > atol
        start = _step_start(kind, case)
        if start is not None:
            return quaternion_step_differences(start, exp, arr, bad)
        if exp.shape == (4,):   # one quaternion: which of w, x, y, z differ, with the sign that fits best
            same_sign = arr if np.abs(arr - exp).max() <= np.abs(arr + exp).max() else -arr
            wrong = np.abs(same_sign - exp) > atol
            flipped = "" if same_sign is arr else " (your answer negated, -q being the same rotation)"
            shown = "; ".join(f"{c}: expected {short(exp[i])}, received {short(same_sign[i])}"
                              for i, c in enumerate("wxyz") if wrong[i])
            count = int(wrong.sum())
            head = "all 4 components differ" if count == 4 else (
                f"{count} of 4 components " + ("differs" if count == 1 else "differ"))
            return f"{head}{flipped}: {shown}"
        return exp, arr, bad

    def severity(expected, received, case):
        return _float_severity(expected, received, lambda e, r: _ratio(_errors(e, r), atol))

    return Comparator({"name": "same_quaternion_rotation", "atol": atol}, compare, mismatch, severity, answer=kind)


def _rotation_angle(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray | None:
    """Angle of ``Ra^T Rb`` for rotation matrices ``(..., 3, 3)``; ``None`` if they are not rotations."""
    if Ra.shape[-2:] != (3, 3) or Rb.shape != Ra.shape:
        return None
    eye = np.eye(3)
    for R in (Ra, Rb):
        if np.abs(np.swapaxes(R, -1, -2) @ R - eye).max() > 1e-6:
            return None
    cos = (np.trace(np.swapaxes(Ra, -1, -2) @ Rb, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.arccos(np.clip(cos, -1.0, 1.0))


@_factory
def same_rotation_via(via, atol: float = 1e-9, **options) -> Comparator:
    """Compare answers by the rotation matrices they give.

    ``via`` names a converter of :data:`CONVERTERS` (``"euler_matrix"``:
    Euler angles of the case's sequence; ``"planar_rotation"``: angles about
    z), called as ``convert(answer, case, **options)``; a function
    ``via(answer, case)`` also works, but then the exercise's cases cannot be
    stored. Use for representations with several valid answers, e.g. Euler
    angles at gimbal lock.
    """
    to_matrix, name = _converter(via, options)

    def compare(expected, received, case: Case) -> Comparison:
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return Comparison(False, why)
        Mr, Me = np.asarray(to_matrix(arr, case)), np.asarray(to_matrix(exp, case))
        err = np.abs(Mr - Me).max()
        ok = bool(err <= atol)
        if ok:
            return Comparison(True)
        turn = _rotation_angle(Me, Mr)
        if turn is None:
            return Comparison(False, f"the rotations differ by up to {err:.3g}")
        return Comparison(False, f"your answer's rotation is {angle(turn.max())} away from the expected one")

    def mismatch(expected, received, case, columns=None, arg_names=None):
        exp = np.asarray(expected, dtype=float)
        arr, _ = _as_float_array(received, exp.shape)
        if arr is None:
            return None
        Mr, Me = np.asarray(to_matrix(arr, case)), np.asarray(to_matrix(exp, case))
        bad = (np.abs(Mr - Me) > atol).any(axis=(-1, -2))
        if bad.shape != exp.shape[: bad.ndim]:
            return None
        return exp, arr, bad

    def severity(expected, received, case):
        def error(exp, arr):
            return _ratio(np.abs(np.asarray(to_matrix(arr, case)) - np.asarray(to_matrix(exp, case))), atol)

        return _float_severity(expected, received, error)

    spec = None if name is None else {"name": "same_rotation_via", "via": name, "atol": atol, **options}
    return Comparator(spec, compare, mismatch, severity)


@_factory
def same_points_via(via, atol: float = 1e-9, what: str = "joint positions", **options) -> Comparator:
    """Compare answers by the points they give, e.g. IK angles by joint positions.

    ``via`` names a converter of :data:`CONVERTERS` (``"planar_arm"``: joint
    angles of a planar arm whose link lengths are the case's argument
    ``lengths``, an index or a list of indices), or is a function
    ``via(answer, case)`` (then the cases cannot be stored). Several answers
    can be right (``θ`` and ``θ + 2π`` put the arm in the same place), so the
    answers are judged by the points, ``(..., P, d)``, and a wrong answer is
    explained by the points: "joint positions differ by up to 0.3: point 2
    expected …, received …".
    """
    to_points, name = _converter(via, options)

    def _points(expected, received, case):
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return None, None, why
        return np.asarray(to_points(exp, case), dtype=float), np.asarray(to_points(arr, case), dtype=float), ""

    def compare(expected, received, case: Case) -> Comparison:
        Pe, Pr, why = _points(expected, received, case)
        if Pe is None:
            return Comparison(False, why)
        err = np.abs(Pr - Pe).max()
        ok = bool(err <= atol)
        return Comparison(ok, "" if ok else f"{what} differ by up to {err:.3g} (answers are compared by "
                                            f"the {what} they give)")

    def mismatch(expected, received, case, columns=None, arg_names=None):
        Pe, Pr, _ = _points(expected, received, case)
        if Pe is None:
            return None
        bad = (np.abs(Pr - Pe) > atol).any(axis=-1)
        return differences(Pe, Pr, bad, None, unit="joint" if what == "joint positions" else None)

    def severity(expected, received, case):
        def error(exp, arr):
            return _ratio(np.abs(np.asarray(to_points(arr, case), float) - np.asarray(to_points(exp, case), float)),
                          atol)

        return _float_severity(expected, received, error)

    spec = None if name is None else {"name": "same_points_via", "via": name, "atol": atol, "what": what,
                                      **options}
    return Comparator(spec, compare, mismatch, severity)


@_factory
def same_angle(atol: float = 1e-9, rtol_small: float | None = None) -> Comparator:
    """Angles compared element-wise; +π and -π count as the same half turn.

    With ``rtol_small``, expected angles below ``atol / rtol_small`` must also
    be right to that relative error (a formula that loses every digit of a
    tiny angle fails, though its error is below ``atol``).
    """

    def compare(expected, received, case: Case) -> Comparison:
        try:
            r = np.asarray(received, dtype=float)
        except (TypeError, ValueError):
            return Comparison(False, f"expected a number, got {type(received).__name__}")
        e = np.asarray(expected, dtype=float)
        if r.shape != e.shape:
            return Comparison(False, f"expected shape {e.shape}, got shape {r.shape}")
        if not np.all(np.isfinite(r)):
            return Comparison(False, "the answer contains NaN or inf")
        err, allowed = _errors(e, r)
        ok = bool(np.all(err <= allowed))
        return Comparison(ok, "" if ok else f"differs by {angle(err.max())}")

    def _errors(e, r):
        err = np.abs(r - e)
        half_turn = np.abs(np.abs(e) - np.pi) < 1e-9
        err = np.where(half_turn, np.minimum(err, np.abs(r + e)), err)
        allowed = atol if rtol_small is None else np.minimum(atol, 1e-15 + rtol_small * np.abs(e))
        return err, allowed

    def severity(expected, received, case):
        return _float_severity(expected, received, lambda e, r: _ratio(*_errors(e, r)))

    return Comparator({"name": "same_angle", "atol": atol, "rtol_small": rtol_small}, compare, severity=severity)


@_factory
def same_angle_on_circle(atol: float = 1e-9) -> Comparator:
    """Angles compared on the circle: α and α ± 2π are equal."""

    def compare(expected, received, case):
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return Comparison(False, why)
        err = np.abs(np.angle(np.exp(1j * (arr - exp))))
        ok = bool(np.all(err <= atol))
        return Comparison(ok, "" if ok else f"the angles differ by up to {angle(err.max())}")

    def severity(expected, received, case):
        return _float_severity(expected, received, lambda e, r: _ratio(np.abs(np.angle(np.exp(1j * (r - e)))), atol))

    return Comparator({"name": "same_angle_on_circle", "atol": atol}, compare, severity=severity)


@_factory
def same_axis_angle(atol: float = 1e-7) -> Comparator:
    """``(axis, angle)`` answers compared by the rotation they describe; the axis must be a unit vector.

    Any equivalent answer passes: ``(-axis, -angle)``, ``angle + 2π``, or any
    axis when the angle is 0.
    """
    same = same_quaternion_rotation(atol)

    def compare(expected, received, case: Case) -> Comparison:
        import artanim_ref

        if not isinstance(received, (tuple, list)) or len(received) != 2:
            return Comparison(False, "expected a tuple (axis, angle)")
        try:
            axis = np.asarray(received[0], dtype=float)
            turn = np.asarray(received[1], dtype=float)
        except (TypeError, ValueError):
            return Comparison(False, "axis and angle must be numbers")
        want_axis, want_angle = np.shape(expected[0]), np.shape(expected[1])
        if axis.shape != want_axis or turn.shape != want_angle:
            return Comparison(False, f"expected an axis of shape {want_axis} and an angle of shape {want_angle}, "
                                     f"got shapes {axis.shape} and {turn.shape}")
        if not (np.all(np.isfinite(axis)) and np.all(np.isfinite(turn))):
            return Comparison(False, "the answer contains NaN or inf")
        norm = np.linalg.norm(axis, axis=-1)
        if np.any(np.abs(norm - 1.0) > 1e-6):
            return Comparison(False, f"the axis must be a unit vector (|axis| = {np.max(norm):.6g})")
        verdict = same(artanim_ref.axis_angle_to_quat(*expected), artanim_ref.axis_angle_to_quat(axis, turn), case)
        tiny = np.abs(np.asarray(expected[1], dtype=float)) < 1e-4
        if verdict.ok and np.any(tiny):
            reduced = np.abs((turn + np.pi) % (2 * np.pi) - np.pi)   # angle + 2πk and -angle are equivalent
            want = np.abs(np.asarray(expected[1], dtype=float))
            if np.any(tiny & (np.abs(reduced - want) > 1e-6 * want + 1e-300)):
                return Comparison(False, f"the angle of a tiny rotation lost its digits: expected "
                                         f"{np.max(want):.6e} rad, received {np.max(reduced):.6e} rad")
        if verdict.ok:
            return verdict
        return Comparison(False, f"axis and angle describe a different rotation: {verdict.detail}")

    def severity(expected, received, case):
        import artanim_ref

        verdict = compare(expected, received, case)
        if verdict.ok:
            return 0.0
        if "NaN" in verdict.detail:
            return NOT_FINITE
        if "different rotation" not in verdict.detail:
            return NOT_COMPARABLE if "digits" not in verdict.detail else 1e6
        return same.severity(artanim_ref.axis_angle_to_quat(*expected),
                             artanim_ref.axis_angle_to_quat(np.asarray(received[0], dtype=float),
                                                            np.asarray(received[1], dtype=float)), case)

    return Comparator({"name": "same_axis_angle", "atol": atol}, compare, severity=severity)


@_factory
def reaches_target(atol: float = 1e-4, answer: dict | None = None) -> Comparator:
    """Iterative planar IK ``(lengths, angles, target, ...)`` judged by the tip: on the target where the
    reference arrives, else on the reference's tip.

    With ``answer={"kind": "step", "start": 1, "count": "iterations"}`` a case with
    ``iterations=1`` asks for one step from the start angles, and a wrong one is told
    as that step: "your step is Δθ = …, the reference's Δθ = …".
    """
    kind = _answer(answer)

    def _tips(expected, arr, case):
        import artanim_ref

        exp = np.asarray(expected, dtype=float)
        L, target = case.args[0], np.asarray(case.args[2], dtype=float)
        tip_r = artanim_ref.planar_fk(L, arr)[..., -1, :]
        tip_e = artanim_ref.planar_fk(L, exp)[..., -1, :]
        return exp, tip_r, tip_e, np.linalg.norm(tip_r - target, axis=-1), np.linalg.norm(tip_e - target, axis=-1)

    def _errors(expected, arr, case):
        """How far each answer is from being accepted (0 where it is)."""
        _, tip_r, tip_e, miss_r, miss_e = _tips(expected, arr, case)
        arrived = miss_e <= atol       # then any tip as close to the target will do
        apart = np.linalg.norm(tip_r - tip_e, axis=-1)
        return np.where(arrived, np.minimum(np.maximum(miss_r - miss_e, 0.0), apart), apart)

    def compare(expected, received, case):
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return Comparison(False, why)
        _, tip_r, tip_e, miss_r, miss_e = _tips(expected, arr, case)
        ok = bool(np.all(_errors(expected, arr, case) <= atol))
        if ok:
            return Comparison(True)
        if one_step(kind, case):
            unit = kind.get("unit", "step")
            return Comparison(False, f"after one {unit} your tip is at {short(tip_r, 80)}, the reference's at "
                                     f"{short(tip_e, 80)}: the {unit} itself differs")
        return Comparison(False, f"your tip {np.round(tip_r, 4).tolist()} is {miss_r.max():.3g} from the target; "
                                 f"the reference gets within {miss_e.max():.3g}")

    def mismatch(expected, received, case, columns=None, arg_names=None):
        exp = np.asarray(expected, dtype=float)
        arr, _ = _as_float_array(received, exp.shape)
        start = _step_start(kind, case)
        if arr is None or start is None:
            return None
        return angle_step_differences(start, exp, arr, kind.get("unit", "step"))

    def severity(expected, received, case):
        if one_step(kind, case) and not compare(expected, received, case).ok:
            return NOT_COMPARABLE   # a wrong first step explains every later miss: show it first
        return _float_severity(expected, received, lambda e, r: _ratio(_errors(e, r, case), atol))

    return Comparator({"name": "reaches_target", "atol": atol}, compare, mismatch, severity, answer=kind)


@_factory
def each(*parts: Comparator, names=None) -> Comparator:
    """Compare a tuple answer element by element, one comparator per element.

    ``names`` says what each element is (``("the new middle joint", "the new tip")``), so
    that a failure names it; without them it is "element 0".

    Examples
    --------
    >>> pair = each(allclose(), allclose(), names=("the body", "the legs"))
    >>> pair((np.zeros(3), np.ones(2)), (np.zeros(3), np.zeros(2)), Case("c")).detail
    'the legs: largest difference 1'
    """
    names = None if names is None else [str(n) for n in names]
    if names is not None and len(names) != len(parts):
        raise ValueError(f"each: {len(parts)} parts but {len(names)} names")

    def label(i: int) -> str:
        return names[i] if names else f"element {i}"

    def compare(expected, received, case: Case) -> Comparison:
        if not isinstance(received, (tuple, list)) or len(received) != len(parts):
            return Comparison(False, f"expected a tuple of {len(parts)} values"
                                     + (f" ({', '.join(names)})" if names else ""))
        for i, (part, exp, rec) in enumerate(zip(parts, expected, received, strict=True)):
            result = part(exp, rec, case)
            if not result.ok:
                return Comparison(False, f"{label(i)}: {result.detail}")
        return Comparison(True)

    def mismatch(expected, received, case, columns=None, arg_names=None):
        if not isinstance(received, (tuple, list)) or len(received) != len(parts):
            return None
        for part, exp, rec in zip(parts, expected, received, strict=True):
            if not part(exp, rec, case).ok:
                return explain(part, exp, rec, case, columns=columns, arg_names=arg_names)
        return None

    def severity(expected, received, case):
        if not isinstance(received, (tuple, list)) or len(received) != len(parts):
            return NOT_COMPARABLE
        found = [part.severity(exp, rec, case) for part, exp, rec in zip(parts, expected, received, strict=True)
                 if not part(exp, rec, case).ok]
        return max(found, default=0.0)

    specs = [getattr(part, "spec", None) for part in parts]
    spec = None if any(s is None for s in specs) else {"name": "each", "parts": specs}
    if spec is not None and names is not None:
        spec["names"] = names
    return Comparator(spec, compare, mismatch, severity)


def normalise_choice(answer) -> str:
    """How a prediction's answer is read: case, surrounding blanks and quotes do not matter.

    Examples
    --------
    >>> normalise_choice(" 'B' ")
    'b'
    """
    return str(answer).strip().strip("'\"").lower()


@_factory
def prediction_answer(choices=None, tolerance: float = 0.0, numeric: bool = False) -> Comparator:
    """A prediction's answer: one of ``choices`` (read by :func:`normalise_choice`), or a number within
    ``tolerance``. An answer that is not one of the choices, or not a finite number, is refused whatever
    the expected answer (so a check that does not know the answer still refuses it)."""
    choices = None if choices is None else tuple(normalise_choice(c) for c in choices)

    def compare(expected, received, case) -> Comparison:
        refused = refusal(received)
        if refused:
            return Comparison(False, refused)
        if numeric:
            return Comparison(abs(float(received) - float(expected)) <= tolerance, "")
        return Comparison(normalise_choice(received) == normalise_choice(expected), "")

    def refusal(received) -> str:
        if numeric:
            try:
                value = float(received)
            except (TypeError, ValueError):
                return f"answer with a number, not {received!r}"
            return "" if np.isfinite(value) else f"answer with a finite number, not {received!r}"
        if choices is not None and normalise_choice(received) not in choices:
            return f"{received!r} is not one of the choices: {', '.join(choices)}"
        return ""

    def severity(expected, received, case):
        return NOT_COMPARABLE if refusal(received) else 1.0

    comparator = Comparator({"name": "prediction_answer", "choices": None if choices is None else list(choices),
                             "tolerance": tolerance, "numeric": numeric}, compare, severity=severity)
    comparator.refusal = refusal
    return comparator
