"""Writing the grader's files: atomically, and never stopped by a string a student chose.

Every file is written to a temporary file next to the target, then renamed,
so readers see the old or the new file, never half. Text is UTF-8 with lone
surrogates (a notebook's ``"\\ud800"``, a folder name that was not UTF-8, an
exception message built from either) replaced by U+FFFD: a string a student
controls can change what a file says, never whether it is written.
"""

from __future__ import annotations

import json
import os
import re
import tempfile
from pathlib import Path

_SURROGATE = re.compile("[\ud800-\udfff]")


def text_safe(text: str) -> str:
    """``text`` with every lone surrogate replaced by U+FFFD, so it can be encoded as UTF-8.

    Examples
    --------
    >>> text_safe("ok \\ud800 and \\udce9"), text_safe("zoë")
    ('ok � and �', 'zoë')
    """
    return _SURROGATE.sub("\ufffd", text)


def json_safe(value):
    """``value`` (JSON data) with :func:`text_safe` applied to every string in it, keys included."""
    if isinstance(value, str):
        return text_safe(value)
    if isinstance(value, dict):
        return {json_safe(k) if isinstance(k, str) else k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def write_atomic(path: Path, data: str | bytes) -> None:
    """Replace ``path`` by ``data`` so readers see the old or the new file, never half."""
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = text_safe(data).encode("utf-8") if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json(path: Path, value) -> None:
    write_atomic(path, json.dumps(json_safe(value), indent=2, ensure_ascii=False) + "\n")
