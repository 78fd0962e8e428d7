"""Short, rounded text for values shown in feedback and check tables."""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np

MAX_VALUE_CHARS = 240
MAX_DETAIL_CHARS = 600
"""Longest detail (what differs, and where) shown for one failing case."""


def short(value, max_chars: int = MAX_VALUE_CHARS, digits: int = 4) -> str:
    """A one-line, rounded rendering of ``value``, cut to ``max_chars``."""
    text = _render(value, digits)
    text = re.sub(r"\s+", " ", text).strip()
    if len(text) > max_chars:
        text = text[: max_chars - 1] + "…"
    return text


def _render(value, digits: int) -> str:
    if isinstance(value, np.ndarray) or isinstance(value, np.generic):
        arr = np.asarray(value)
        if arr.dtype.kind == "f":
            # Significant digits, not decimals, so a 1e-8 entry does not print as 0; rounding
            # noise (below 1e-12 of the largest entry) and -0 print as 0.
            finite = np.abs(arr[np.isfinite(arr)])
            noise = 1e-12 * (finite.max() if finite.size else 0.0)

            def fmt(x):
                return "0" if abs(x) <= noise else f"{x:.{digits}g}"

            return np.array2string(arr, formatter={"float_kind": fmt}, threshold=24, edgeitems=2, separator=", ")
        if arr.dtype.kind == "c":
            return np.array2string(arr, precision=digits, threshold=24, edgeitems=2, separator=", ")
        return np.array2string(arr, threshold=24, edgeitems=2, separator=", ")
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    if isinstance(value, tuple):
        inner = ", ".join(_render(v, digits) for v in value)
        return f"({inner}{',' if len(value) == 1 else ''})"
    if isinstance(value, list):
        return "[" + ", ".join(_render(v, digits) for v in value[:8]) + (", …]" if len(value) > 8 else "]")
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k!r}: {_render(v, digits)}" for k, v in list(value.items())[:8]) + "}"
    if isinstance(value, str):
        return repr(value)
    return repr(value)


def short_args(args: tuple, kwargs: dict, max_chars: int = MAX_VALUE_CHARS) -> str:
    """The arguments of a call, as ``f(...)`` would show them."""
    parts = [short(a, max_chars) for a in args] + [f"{k}={short(v, max_chars)}" for k, v in kwargs.items()]
    return short_text(", ".join(parts), max_chars * 2)


def short_text(text: str, max_chars: int) -> str:
    """``text`` cut to ``max_chars`` characters."""
    return text if len(text) <= max_chars else text[: max_chars - 1] + "…"


def angle(radians: float, digits: int = 3) -> str:
    """An angle as every message of the course writes it: degrees first, radians in parentheses.

    Examples
    --------
    >>> angle(0.4363323)
    '25° (0.436 rad)'
    >>> angle(-np.pi)
    '-180° (-3.14 rad)'
    """
    value = float(radians)
    return f"{np.degrees(value):.{digits}g}° ({value:.{digits}g} rad)"


# -- where two answers differ ------------------------------------------------------------------
MAX_DIFFERENCES_SHOWN = 3
"""How many differing entries (joints, rows, columns) a message names before it says how many in all."""

_AXIS_SEQUENCE = re.compile(r"^[xyz]{3}$")
_PLURAL = {"entry": "entries", "matrix": "matrices", "vertex": "vertices"}


def _index(idx: tuple) -> str:
    return "[" + ", ".join(str(int(i)) for i in idx) + "]"


def _pair(expected, received, digits: int = 4) -> str:
    """``expected …, received …``, with the difference when both round to the same text."""
    exp, rec = short(np.asarray(expected), 120, digits), short(np.asarray(received), 120, digits)
    text = f"expected {exp}, received {rec}"
    if exp == rec:
        gap = float(np.max(np.abs(np.asarray(received, dtype=float) - np.asarray(expected, dtype=float))))
        text += f" (they differ by {gap:.2g})"
    return text


def _listing(expected, received, bad, unit: str, label=lambda idx: _index(idx)) -> str:
    """``n of N <unit>s differ: <label> expected …, received …; …`` for the first few."""
    where = list(zip(*np.nonzero(bad), strict=True)) if bad.ndim else ([()] if bool(bad) else [])
    shown = "; ".join(f"{label(idx)}: {_pair(expected[idx], received[idx])}"
                      for idx in where[:MAX_DIFFERENCES_SHOWN])
    more = "; …" if len(where) > MAX_DIFFERENCES_SHOWN else ""
    total = int(np.prod(bad.shape)) if bad.ndim else 1
    plural = _PLURAL.get(unit, unit + "s")
    if len(where) == total and total > 1:
        head = f"all {total} {plural} differ"
    else:
        head = f"{len(where)} of {total} {plural} " + ("differs" if len(where) == 1 else "differ")
    return f"{head}: {shown}{more}"


def _joint_table(case) -> tuple[list[int], list[str] | None] | None:
    """Parents (and names, from a skeleton) among the case's arguments, if any."""
    if case is None:
        return None
    for arg in list(case.args) + list(case.kwargs.values()):
        names = None
        parents = arg
        if hasattr(arg, "parents") and hasattr(arg, "names"):
            parents, names = arg.parents, [str(n) for n in arg.names]
        if isinstance(parents, (list, tuple, np.ndarray)):
            values = np.asarray(parents)
            if (values.ndim == 1 and values.size >= 2 and values.dtype.kind in "iu" and values[0] == -1
                    and all(0 <= p < j for j, p in enumerate(values[1:], start=1))):
                return [int(p) for p in values], names
    return None


def _joint_axis(shape: tuple, n_joints: int) -> int | None:
    """The axis of an answer that runs over the joints: ``(..., J, 4, 4)``, ``(..., J, 3)`` or ``(..., J)``."""
    candidates = []
    if len(shape) >= 3 and shape[-2:] in ((4, 4), (3, 3)):
        candidates.append(len(shape) - 3)
    if len(shape) >= 2 and shape[-1] in (2, 3, 4):
        candidates.append(len(shape) - 2)
    if len(shape) >= 1:
        candidates.append(len(shape) - 1)
    return next((axis for axis in candidates if shape[axis] == n_joints), None)


def _batch_prefix(batch: tuple, batch_shape: tuple, what: str) -> str:
    if not batch_shape:
        return ""
    return f"in {what} {_index(batch)} of the batch, "


def _joints(expected, received, bad, parents, names, axis: int) -> str:
    """Name the first joint that differs."""
    lead = bad.shape[:axis]
    per_joint = bad.reshape(bad.shape[: axis + 1] + (-1,)).any(axis=-1) if bad.ndim > axis + 1 else bad
    first = tuple(np.argwhere(per_joint)[0])
    batch, joint = first[:-1], int(first[-1])
    count = int(per_joint[batch].sum())
    name = f" `{names[joint]}`" if names else ""
    parent = parents[joint]
    relation = "the root" if parent < 0 else f"parent {parent}" + (f" `{names[parent]}`" if names else "")
    others = "" if count == 1 else f" ({count} of {len(parents)} joints differ)"
    return (f"{_batch_prefix(batch, lead, 'pose')}joint {joint}{name} ({relation}) is the first that "
            f"differs{others}: {_joint_value(expected[first], received[first], bad[first])}")


def _joint_value(expected, received, bad) -> str:
    """One joint's value; of a transform, the part that differs (its position, else a row of its rotation)."""
    if expected.shape in ((4, 4), (3, 3)) and bad.shape == expected.shape:
        if expected.shape == (4, 4) and bad[:3, 3].any():
            return f"its position (column 3) {_pair(expected[:3, 3], received[:3, 3])}"
        r = int(np.nonzero(bad[:3].any(axis=-1))[0][0]) if bad[:3].any() else 3
        part = "its rotation" if r < 3 else "the last row"
        cols = slice(0, 3) if r < 3 else slice(None)
        return f"{part}, row {r}: {_pair(expected[r, cols], received[r, cols])}"
    return _pair(expected, received)


def _matrices(expected, received, bad, columns: str | None, sequence: str | None) -> str:
    """Name the first row or column (or the one entry) of a matrix that differs."""
    lead = bad.shape[:-2]
    per_matrix = bad.reshape(lead + (-1,)).any(axis=-1)
    batch = tuple(np.argwhere(per_matrix)[0]) if lead else ()
    prefix = ""
    if lead:
        count, total = int(per_matrix.sum()), per_matrix.size
        head = (f"all {total} matrices differ" if count == total
                else f"{count} of {total} matrices " + ("differs" if count == 1 else "differ"))
        prefix = f"{head}; in matrix {_index(batch)}, "
    E, R, B = expected[batch], received[batch], bad[batch]
    rows, cols = np.nonzero(B.any(axis=1))[0], np.nonzero(B.any(axis=0))[0]
    n_bad = int(B.sum())
    if n_bad == 1 and columns is None:
        r, c = int(rows[0]), int(cols[0])
        return f"{prefix}only entry {_index((r, c))} (row {r}, column {c}) differs: {_pair(E[r, c], R[r, c])}"
    by_column = columns is not None or len(cols) < len(rows)
    if by_column:
        c = int(cols[0])
        label = f"column {c}"
        if columns == "joint":
            label += (f" (angle {c}, axis {sequence[c]})" if sequence and c < len(sequence)
                      else f" (joint {c})")
        also = "" if len(cols) == 1 else f" (columns {', '.join(str(int(k)) for k in cols)} differ)"
        return f"{prefix}{label} is the first that differs{also}: {_pair(E[:, c], R[:, c])}"
    r = int(rows[0])
    also = "" if len(rows) == 1 else f" (rows {', '.join(str(int(k)) for k in rows)} differ)"
    return f"{prefix}row {r} is the first that differs{also}: {_pair(E[r], R[r])}"


def _unit_of(expected, bad) -> str:
    if bad.ndim == expected.ndim - 1:
        return {2: "point", 3: "vector", 4: "quaternion"}.get(expected.shape[-1], "row")
    return "block"


SAMPLE_PARAMETERS = frozenset({"t", "s", "h", "u", "seconds", "phase", "phases", "time", "times"})
"""Argument names that sample a curve or a motion: one value per unit of the answer. Another argument
of the same shape (a target point beside three joints) is a coincidence and labels nothing."""


def _aligned_input_label(case, shape: tuple, arg_names) -> Callable | None:
    """Label ``[i] (t = 0.5)`` when exactly one sampling argument has one value per differing unit."""
    if case is None or not shape or not arg_names:
        return None
    found = []
    for i, arg in enumerate(case.args):
        if i >= len(arg_names) or arg_names[i] not in SAMPLE_PARAMETERS:
            continue
        if isinstance(arg, (np.ndarray, list, tuple)) and not isinstance(arg, str):
            try:
                values = np.asarray(arg, dtype=float)
            except (TypeError, ValueError):
                continue
            if values.shape == shape:
                found.append((arg_names[i], values))
    if len(found) != 1:
        return None
    name, values = found[0]
    return lambda idx: f"{_index(idx)} ({name} = {short(values[idx])})"


def differences(expected, received, bad, case=None, *, columns: str | None = None,
                unit: str | None = None, arg_names=None) -> str:
    """Where ``received`` differs from ``expected``, in words a student can act on.

    Parameters
    ----------
    expected, received : array_like, same shape ``S``
        The reference answer and the student's, as the comparator saw them.
    bad : array_like of bool, shape ``S[:k]``
        Which entries (``k = len(S)``) or which sub-arrays (``k < len(S)``,
        e.g. one flag per quaternion) differ beyond the tolerance.
    case : Case, optional
        The case; a ``parents`` list or a skeleton among its arguments lets the
        message name the first joint that differs.
    columns : {None, "joint"}
        ``"joint"`` for a Jacobian: its columns are joints (or Euler angles).
    unit : str, optional
        What one flag of ``bad`` stands for, e.g. ``"joint"`` for joint
        positions ``(..., J, 2)``; by default named from the shape.
    arg_names : sequence of str, optional
        The exercise's parameter names: when one argument has one value per
        differing entry (the times ``t`` of an interpolation), each entry is
        labelled with it, ``[8] (t = 1)``.

    Returns
    -------
    str
        ``""`` when nothing differs. Otherwise, depending on the answer: the
        first differing joint of a skeleton-valued answer, the first row or
        column of a matrix, the first few differing rows of a batch of
        vectors, or the first few differing entries, each with its index and
        both values, and how many differ in all.

    Examples
    --------
    >>> e = np.array([0.0, 0.5, 1.0, 1.0])
    >>> r = np.array([0.0, 0.25, 1.0, 0.5])
    >>> differences(e, r, np.abs(r - e) > 1e-9)
    '2 of 4 entries differ: [1]: expected 0.5, received 0.25; [3]: expected 1, received 0.5'
    """
    expected = np.asarray(expected, dtype=float)
    received = np.asarray(received, dtype=float)
    bad = np.asarray(bad, dtype=bool)
    if expected.shape != received.shape or bad.shape != expected.shape[: bad.ndim] or not bad.any():
        return ""
    table = _joint_table(case)
    if table is not None:
        parents, names = table
        axis = _joint_axis(expected.shape, len(parents))
        if axis is not None and axis < bad.ndim:
            return _joints(expected, received, bad, parents, names, axis)
    sequence = None
    if case is not None:
        sequence = next((a for a in case.args if isinstance(a, str) and _AXIS_SEQUENCE.match(a)), None)
    if bad.ndim == expected.ndim and expected.ndim >= 2 and min(expected.shape[-2:]) >= 2 and (
            expected.shape[-1] > 4 or expected.shape[-2] == expected.shape[-1] or columns is not None):
        return _matrices(expected, received, bad, columns, sequence)
    if bad.ndim == expected.ndim and expected.ndim >= 2:
        bad = bad.any(axis=-1)
    if bad.ndim == 0:
        return ""  # a single value, already shown in full
    if unit == "joint":
        return _listing(expected, received, bad, unit, label=lambda idx: (
            f"pose {_index(idx[:-1])}, " if len(idx) > 1 else "") + f"joint {int(idx[-1])}")
    label = None
    if bad.ndim < expected.ndim or bad.shape[0] > 4:  # not a short vector of the same kind as an input
        label = _aligned_input_label(case, bad.shape, arg_names)
    if bad.ndim < expected.ndim:
        return _listing(expected, received, bad, unit or _unit_of(expected, bad), label=label or _index)
    return _listing(expected, received, bad, unit or "entry", label=label or _index)


def _names(names: list[str]) -> str:
    quoted = [f"`{n}`" for n in names]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " and " + quoted[-1]


def follow_on(name: str, failing: list[str], unwritten: list[str] = ()) -> str:
    """The sentence that puts a failing function's own failing helpers first.

    ``failing`` are the student's exercise functions that ``name`` uses and
    that fail their own checks; ``unwritten`` those not written yet.

    Examples
    --------
    >>> follow_on("quat_inv", ["quat_conj"])
    '`quat_inv` uses your `quat_conj`, which fails its check: fix that one first.'
    >>> follow_on("quat_rotate", ["quat_mul", "quat_conj"])
    '`quat_rotate` uses your `quat_mul` and `quat_conj`, which fail their checks: fix those first.'
    """
    parts = []
    if failing:
        one = len(failing) == 1
        parts.append(f"`{name}` uses your {_names(list(failing))}, "
                     + ("which fails its check: fix that one first." if one
                        else "which fail their checks: fix those first."))
    if unwritten:
        one = len(unwritten) == 1
        parts.append(f"`{name}` uses your {_names(list(unwritten))}, "
                     + ("which is not written yet: write that one first." if one
                        else "which are not written yet: write those first."))
    return " ".join(parts)


# -- answers of a declared kind: points of a chain, booleans, steps of an iterative solver ----------
def _plural(count: int, word: str) -> str:
    return f"{count} {word}" if count == 1 else f"{count} {_PLURAL.get(word, word + 's')}"


def _differ(count: int, total: int, word: str) -> str:
    """``"2 of 5 poses differ"``, ``"1 of 5 poses differs"``, ``"all 5 poses differ"``."""
    if count == total and total > 1:
        return f"all {total} {_PLURAL.get(word, word + 's')} differ"
    return f"{count} of {_plural(total, word)} " + ("differs" if count == 1 else "differ")


def input_labeller(case, arg_names, inputs, batch_shape: tuple) -> Callable[[tuple], str]:
    """Label one entry of a batch by the inputs it came from: ``"(theta1 = 0.3, theta2 = -1.2)"``.

    ``inputs`` names the parameters that run over the batch; an argument labels
    the entry ``idx`` when its leading axes are the batch's (a scalar argument,
    the same for every entry, labels nothing).
    """
    found = []
    if case is not None and batch_shape:
        names = list(arg_names or [])
        for name in inputs or ():
            if name in case.kwargs:
                value = case.kwargs[name]
            elif name in names and names.index(name) < len(case.args):
                value = case.args[names.index(name)]
            else:
                continue
            try:
                values = np.asarray(value, dtype=float)
            except (TypeError, ValueError):
                continue
            if values.shape[: len(batch_shape)] == tuple(batch_shape):
                found.append((name, values))

    def label(idx: tuple) -> str:
        if not found:
            return ""
        return " (" + ", ".join(f"{name} = {short(values[idx], 80)}" for name, values in found) + ")"

    return label


def point_differences(expected, received, bad, names=None, batch: str = "pose", label=None) -> str:
    """Where points of a chain differ, named as the chain's points: "in pose [1], the knee (point 1) …".

    Parameters
    ----------
    expected, received : ndarray, shape ``(..., P, d)``
    bad : ndarray of bool, shape ``(..., P)``
        Which points differ.
    names : sequence of str, optional
        The ``P`` points' names, e.g. ``("hip", "knee", "foot")``.
    batch : str
        What one entry of the leading axes is (``"pose"``, ``"leg"``).
    label : callable, optional
        ``label(batch_index) -> str``, e.g. :func:`input_labeller`'s.

    Examples
    --------
    >>> e = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    >>> r = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    >>> point_differences(e, r, np.array([False, False, True]), ["hip", "knee", "foot"])
    'the foot (point 2) is the first point that differs (1 of 3 points): expected [2, 0], received [1, 1]'
    """
    expected, received, bad = np.asarray(expected, float), np.asarray(received, float), np.asarray(bad, bool)
    if not bad.any() or expected.ndim < 2 or bad.shape != expected.shape[:-1]:
        return ""
    lead = bad.shape[:-1]
    first = tuple(int(i) for i in np.argwhere(bad)[0])
    where, point = first[:-1], first[-1]
    n_points = bad.shape[-1]
    prefix = ""
    if lead:
        per_entry = bad.any(axis=-1)
        prefix = (f"{_differ(int(per_entry.sum()), per_entry.size, batch)}; in {batch} {_index(where)}"
                  f"{label(where) if label else ''}, ")
    name = f"the {names[point]} (point {point})" if names and point < len(names) else f"point {point}"
    count = int(bad[where].sum())
    return (f"{prefix}{name} is the first point that differs ({count} of {n_points} points): "
            f"{_pair(expected[first], received[first])}")


def boolean_differences(expected, received, true: str = "", false: str = "", label=None) -> str:
    """A wrong yes/no answer in words: "returned False (not locked) where True (locked) is expected".

    For a batch, the first few wrong entries, each with its index and the inputs ``label`` names.

    Examples
    --------
    >>> boolean_differences(np.array(True), np.array(False), "locked", "not locked")
    'returned False (not locked) where True (locked) is expected'
    >>> boolean_differences(np.array([True, False]), np.array([True, True]))
    '1 of 2 answers is wrong: [1]: True where False is expected'
    """
    expected = np.asarray(expected)
    received = np.asarray(received)

    def word(value) -> str:
        value = float(value)
        if value not in (0.0, 1.0):
            return f"{short(value)} (not a boolean)"
        meaning = true if value == 1.0 else false
        return ("True" if value == 1.0 else "False") + (f" ({meaning})" if meaning else "")

    if expected.shape != received.shape:
        return ""
    wrong = np.asarray(received, dtype=float) != np.asarray(expected, dtype=float)
    if not wrong.any():
        return ""
    if expected.ndim == 0:
        return f"returned {word(received)} where {word(expected)} is expected"
    where = [tuple(int(i) for i in idx) for idx in np.argwhere(wrong)]
    shown = "; ".join(f"{_index(idx)}{label(idx) if label else ''}: {word(received[idx])} where "
                      f"{word(expected[idx])} is expected" for idx in where[:MAX_DIFFERENCES_SHOWN])
    more = "; …" if len(where) > MAX_DIFFERENCES_SHOWN else ""
    count = len(where)
    head = f"{count} of {wrong.size} answers " + ("is wrong" if count == 1 else "are wrong")
    return f"{head}: {shown}{more}"


def _quat_mul(p, q):
    pw, pv, qw, qv = p[..., :1], p[..., 1:], q[..., :1], q[..., 1:]
    return np.concatenate([pw * qw - np.sum(pv * qv, -1, keepdims=True),
                           pw * qv + qw * pv + np.cross(pv, qv)], -1)


def _turn(q) -> tuple[float, np.ndarray]:
    """Angle and axis of the rotation of a quaternion (any norm, either sign)."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q)
    q = -q if q[0] < 0 else q
    sine = np.linalg.norm(q[1:])
    return 2.0 * float(np.arctan2(sine, q[0])), (q[1:] / sine if sine > 1e-12 else np.zeros(3))


def _describe_turn(q) -> str:
    theta, axis = _turn(q)
    if theta < 1e-12:
        return "does not turn it"
    return f"turns it by {angle(theta)} about {short(axis, 60, 3)}"


def quaternion_step_differences(start, expected, received, bad, unit: str = "joint") -> str:
    """One step of a solver on rotations, ``(..., J, 4)``: how the student's step turns each joint.

    The step of joint ``j`` is ``start_j* ⊗ new_j``, the change of its rotation.

    Examples
    --------
    >>> start = np.array([[1.0, 0.0, 0.0, 0.0]])
    >>> right = np.array([[np.cos(0.1), 0.0, 0.0, np.sin(0.1)]])
    >>> point = quaternion_step_differences(start, right, start, np.array([True]))
    >>> point.startswith("joint 0: your step does not turn it; the reference's step turns it by 11.5°")
    True
    """
    start, expected, received = (np.asarray(x, dtype=float) for x in (start, expected, received))
    bad = np.asarray(bad, dtype=bool)
    if start.shape != expected.shape or received.shape != expected.shape or not bad.any():
        return ""
    conj = start * np.array([1.0, -1.0, -1.0, -1.0])
    mine, theirs = _quat_mul(conj, received), _quat_mul(conj, expected)
    where = [tuple(int(i) for i in idx) for idx in np.argwhere(bad)]
    head = _differ(len(where), bad.size, unit) + ": " if bad.size > 1 else ""
    parts = []
    for idx in where[:MAX_DIFFERENCES_SHOWN - 1]:
        name = f"{unit} {_index(idx) if len(idx) > 1 else idx[-1]}"
        parts.append(f"{name}: your step {_describe_turn(mine[idx])}; the reference's step "
                     f"{_describe_turn(theirs[idx])}")
    more = "; …" if len(where) > MAX_DIFFERENCES_SHOWN - 1 else ""
    return head + "; ".join(parts) + more


def angle_step_differences(start, expected, received, unit: str = "step") -> str:
    """One step of a solver on joint angles: the student's step and the reference's, joint by joint.

    Examples
    --------
    >>> print(angle_step_differences(np.zeros(3), np.array([0.1, 0.2, 0.0]), np.array([0.1, -0.2, 0.0])))
    from the start angles [0, 0, 0] your step is Δθ = [0.1, -0.2, 0], the reference's Δθ = [0.1, 0.2, 0]:
    joint 1 differs most
    """
    start, expected, received = (np.asarray(x, dtype=float) for x in (start, expected, received))
    if start.shape != expected.shape or received.shape != expected.shape or start.ndim != 1:
        return ""
    mine, theirs = received - start, expected - start
    gap = np.abs(np.angle(np.exp(1j * (mine - theirs))))
    return (f"from the start angles {short(start, 80)} your {unit} is Δθ = {short(mine, 80)}, the reference's "
            f"Δθ = {short(theirs, 80)}: joint {int(np.argmax(gap))} differs most")
