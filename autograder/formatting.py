"""Short, rounded text for values shown in feedback and check tables."""

from __future__ import annotations

import re

import numpy as np

MAX_VALUE_CHARS = 240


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
