"""JSON-only encoding of the values that cross between a kernel and the grader.

Nothing read here can run code: values are plain JSON, numpy arrays travel
as base64 of their raw bytes with an explicit numeric dtype and shape, and
``artanim_ref.Skeleton`` travels as ``Skeleton.to_dict()``. Pickles and any
tag this module does not know are refused.

Encoded forms::

    array  -> {"__ndarray__": "<base64>", "dtype": "float64", "shape": [2, 4]}
    tuple  -> {"__tuple__": [...]}
    dict   -> {"__dict__": {"key": ...}}          (keys must be str)
    Skeleton -> {"__type__": "Skeleton", "data": {...}}
    list, str, int, float (NaN/inf allowed), bool, None -> themselves
"""

from __future__ import annotations

import base64
import json
import math
from typing import Any

import numpy as np

MAX_BYTES = 16 * 2**20
"""Largest encoded payload accepted, in bytes of JSON text."""

MAX_ELEMENTS = 2_000_000
"""Largest number of elements accepted in one array."""

MAX_DEPTH = 32
"""Deepest nesting of lists, tuples and dicts accepted."""

MAX_JOINTS = 10_000
"""Most joints accepted in one decoded skeleton."""

_DTYPES = {"float64", "float32", "float16", "int64", "int32", "int16", "int8",
           "uint64", "uint32", "uint16", "uint8", "bool", "complex128", "complex64"}


class CodecError(ValueError):
    """A value cannot be encoded, or a payload is not a valid encoding."""


def encode(value: Any, _depth: int = 0) -> Any:
    """Turn ``value`` into a structure of JSON types (see module docstring)."""
    if _depth > MAX_DEPTH:
        raise CodecError(f"value is nested more than {MAX_DEPTH} levels deep")
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (int, float)) and not isinstance(value, np.generic):
        return value
    if isinstance(value, (np.ndarray, np.generic)):
        return _encode_array(np.asarray(value))
    if isinstance(value, tuple):
        return {"__tuple__": [encode(v, _depth + 1) for v in value]}
    if isinstance(value, list):
        return [encode(v, _depth + 1) for v in value]
    if isinstance(value, dict):
        if not all(isinstance(k, str) for k in value):
            raise CodecError("only dicts with string keys can be sent")
        return {"__dict__": {k: encode(v, _depth + 1) for k, v in value.items()}}
    if type(value).__name__ == "Skeleton" and hasattr(value, "to_dict"):
        return {"__type__": "Skeleton", "data": encode(value.to_dict(), _depth + 1)}
    raise CodecError(f"a value of type {type(value).__name__} cannot be sent to the grader")


def _encode_array(arr: np.ndarray) -> dict:
    if arr.dtype.name not in _DTYPES:
        raise CodecError(f"arrays of dtype {arr.dtype} cannot be sent to the grader")
    if arr.size > MAX_ELEMENTS:
        raise CodecError(f"array with {arr.size} elements is larger than {MAX_ELEMENTS}")
    little = arr.astype(arr.dtype.newbyteorder("<"), copy=False)
    raw = np.ascontiguousarray(little).tobytes()
    return {"__ndarray__": base64.b64encode(raw).decode("ascii"),
            "dtype": arr.dtype.name, "shape": list(arr.shape)}


def decode(data: Any, _depth: int = 0) -> Any:
    """Inverse of :func:`encode`; raises :class:`CodecError` on anything unknown."""
    if _depth > MAX_DEPTH:
        raise CodecError(f"payload is nested more than {MAX_DEPTH} levels deep")
    if data is None or isinstance(data, (bool, str, int, float)):
        return data
    if isinstance(data, list):
        return [decode(v, _depth + 1) for v in data]
    if not isinstance(data, dict):
        raise CodecError(f"unexpected JSON value of type {type(data).__name__}")
    if "__ndarray__" in data:
        return _decode_array(data)
    if set(data) == {"__tuple__"} and isinstance(data["__tuple__"], list):
        return tuple(decode(v, _depth + 1) for v in data["__tuple__"])
    if set(data) == {"__dict__"} and isinstance(data["__dict__"], dict):
        return {k: decode(v, _depth + 1) for k, v in data["__dict__"].items()}
    if data.get("__type__") == "Skeleton" and set(data) == {"__type__", "data"}:
        return _decode_skeleton(decode(data["data"], _depth + 1))
    raise CodecError(f"unknown encoded object with keys {sorted(data)[:5]}")


def _decode_array(data: dict) -> np.ndarray:
    if set(data) != {"__ndarray__", "dtype", "shape"}:
        raise CodecError("malformed array: expected keys __ndarray__, dtype, shape")
    dtype, shape, payload = data["dtype"], data["shape"], data["__ndarray__"]
    if dtype not in _DTYPES:
        raise CodecError(f"arrays of dtype {dtype!r} are not accepted")
    if (not isinstance(shape, list) or len(shape) > MAX_DEPTH
            or not all(isinstance(n, int) and not isinstance(n, bool) and n >= 0 for n in shape)):
        raise CodecError("malformed array shape")
    size = math.prod(shape)
    if size > MAX_ELEMENTS:
        raise CodecError(f"array with {size} elements is larger than {MAX_ELEMENTS}")
    if not isinstance(payload, str):
        raise CodecError("malformed array data")
    try:
        raw = base64.b64decode(payload, validate=True)
    except (ValueError, TypeError) as exc:
        raise CodecError("array data is not valid base64") from exc
    little = np.dtype(dtype).newbyteorder("<")
    if len(raw) != size * little.itemsize:
        raise CodecError("array data does not match its shape and dtype")
    return np.frombuffer(raw, dtype=little).astype(np.dtype(dtype)).reshape(shape)


def _decode_skeleton(data: Any):
    try:
        from artanim_ref import Skeleton
    except ImportError as exc:
        raise CodecError("artanim_ref.Skeleton is not available to decode a skeleton") from exc
    if not isinstance(data, dict):
        raise CodecError("malformed skeleton")
    names = data.get("names")
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise CodecError("malformed skeleton: names must be a list of strings")
    if len(names) > MAX_JOINTS:
        raise CodecError(f"skeleton with {len(names)} joints is larger than {MAX_JOINTS}")
    seen: set[str] = set()
    for name in names:  # linear; the constructor's own message costs O(J^2) to find the name
        if name in seen:
            raise CodecError(f"malformed skeleton: joint name {name[:40]!r} appears more than once")
        seen.add(name)
    try:
        return Skeleton.from_dict(data)
    except (TypeError, ValueError, KeyError) as exc:
        raise CodecError(f"malformed skeleton: {exc}") from exc


def dumps(value: Any) -> str:
    """Encode ``value`` to JSON text; raises :class:`CodecError` if it is too large."""
    text = json.dumps(encode(value), separators=(",", ":"))
    if len(text) > MAX_BYTES:
        raise CodecError(f"value is {len(text)} bytes once encoded, more than {MAX_BYTES}")
    return text


def loads(text: str | bytes, max_bytes: int = MAX_BYTES) -> Any:
    """Decode JSON text made by :func:`dumps`; refuses oversized or non-JSON payloads."""
    if len(text) > max_bytes:
        raise CodecError(f"payload of {len(text)} bytes is larger than {max_bytes}")
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise CodecError("payload is not UTF-8 JSON text") from exc
    try:
        data = json.loads(text)
    except (ValueError, RecursionError) as exc:
        raise CodecError(f"payload is not valid JSON: {exc}") from exc
    return decode(data)
