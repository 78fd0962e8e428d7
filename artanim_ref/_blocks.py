"""Evaluate element-wise functions over large batches in cache-sized blocks.

numpy evaluates an expression such as ``1.0 - 2.0 * (y * y + z * z)`` one
operation at a time, each writing a temporary as long as the batch. For a
million quaternions every temporary is 8 MB, far larger than the CPU caches,
so the time goes to moving memory. Evaluating the same function on blocks of
``BLOCK`` elements keeps the temporaries in cache; the results are bitwise the
same, because every element is computed by the same operations.
"""

from __future__ import annotations

import functools
import math

import numpy as np

BLOCK = 8192
"""Elements per block (every temporary of a block fits in a 256 KB L2 cache)."""


def blockwise(*tails: tuple[int, ...]):
    """Decorator: run ``fn`` block by block on large batches.

    ``tails[i]`` is the trailing shape of the i-th positional argument (``(4,)``
    for quaternions, ``(3, 3)`` for matrices, ``()`` for scalars such as ``t``).
    Blocks are used only when those arguments are numeric arrays with the right
    trailing shapes and one common leading shape of more than ``2 * BLOCK``
    elements; anything else (broadcasting, bad input, keyword arguments) goes
    to ``fn`` unchanged, so its checks and messages stay the same.
    """

    def decorate(fn):
        @functools.wraps(fn)
        def wrapper(*args, **kwargs):
            if len(args) < len(tails):
                return fn(*args, **kwargs)
            arrays, lead = [], None
            for a, tail in zip(args, tails, strict=False):
                if not isinstance(a, np.ndarray) or a.dtype.kind not in "biuf":
                    return fn(*args, **kwargs)
                k = len(tail)
                if a.ndim < k or a.shape[a.ndim - k :] != tail or (lead is not None and a.shape[: a.ndim - k] != lead):
                    return fn(*args, **kwargs)
                lead = a.shape[: a.ndim - k]
                arrays.append(a)
            n = math.prod(lead)
            if n <= 2 * BLOCK:
                return fn(*args, **kwargs)
            flat = [a.reshape((n,) + tail) for a, tail in zip(arrays, tails, strict=True)]
            rest = args[len(tails) :]
            outs = None
            for start in range(0, n, BLOCK):
                part = fn(*(f[start : start + BLOCK] for f in flat), *rest, **kwargs)
                parts = part if isinstance(part, tuple) else (part,)
                if outs is None:
                    outs = [np.empty((n,) + p.shape[1:], dtype=p.dtype) for p in parts]
                for out, p in zip(outs, parts, strict=True):
                    out[start : start + BLOCK] = p
            outs = tuple(out.reshape(lead + out.shape[1:]) for out in outs)
            return outs if isinstance(part, tuple) else outs[0]

        return wrapper

    return decorate
