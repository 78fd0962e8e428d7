"""The class seed: one seed of the graded random cases per assignment, derived from a course secret.

A grade must be a function of the notebook and the assignment: the same
notebook graded twice, in two batches, on Gradescope or under nbgrader, meets
the same cases and gets the same score. The seed of those cases is therefore
not drawn at random but derived, with HMAC-SHA256, from the assignment's name
and a *course secret* that the instructor creates once
(``python -m autograder secret``) and shares with everyone who grades the
class. Without the secret nobody can compute the seed, so students cannot
prepare answers for the graded cases at home; with it every grader computes
the same one. ``--seed`` still overrides it (to reproduce a grade of an
earlier term, or in tests).

Where the secret is read from, first match wins:

1. the file named by ``--secret-file`` (passed here as ``secret_file``);
2. the file named by ``$ARTANIM_COURSE_SECRET_FILE``;
3. ``~/.config/artanim/course-secret`` (:data:`DEFAULT_SECRET_FILE`).

Without any secret the seed is derived from the assignment's name alone: the
grade is still the same everywhere, but anyone can compute the cases, and
:func:`class_seed` says so in its ``origin``.
"""

from __future__ import annotations

import hashlib
import hmac
import os
import secrets
from dataclasses import dataclass
from pathlib import Path

from autograder.student.case import PUBLIC_SEED

SECRET_FILE_ENV = "ARTANIM_COURSE_SECRET_FILE"
DEFAULT_SECRET_FILE = Path("~/.config/artanim/course-secret")
MIN_SECRET_CHARS = 16
"""A shorter secret could be guessed by trying every value."""
_CONTEXT = b"artanim class seed\0"

ORIGIN_SECRET = "class seed (assignment and course secret)"
ORIGIN_NAME_ONLY = "class seed (assignment only: no course secret was set, anyone can compute it)"
ORIGIN_GIVEN = "--seed"


class SecretError(ValueError):
    """The course secret cannot be read or is unusable (the message says why and what to do)."""


@dataclass(frozen=True)
class Seed:
    """The seed a batch grades with, and where it came from (``result.json``'s ``seed_origin``)."""

    value: int
    origin: str


def secret_path(secret_file: str | os.PathLike | None = None) -> Path:
    """The file the course secret is read from (it need not exist)."""
    chosen = secret_file or os.environ.get(SECRET_FILE_ENV) or DEFAULT_SECRET_FILE
    return Path(chosen).expanduser()


def read_secret(secret_file: str | os.PathLike | None = None) -> bytes | None:
    """The course secret, or ``None`` when no secret file exists where it is looked for.

    Raises
    ------
    SecretError
        When a secret file was named explicitly (argument or environment) but
        does not exist, cannot be read, or holds fewer than
        :data:`MIN_SECRET_CHARS` characters.
    """
    path = secret_path(secret_file)
    named = bool(secret_file or os.environ.get(SECRET_FILE_ENV))
    if not path.exists() and not named:
        return None
    try:
        text = path.read_text(encoding="utf-8").strip()
    except (OSError, UnicodeDecodeError) as exc:
        raise SecretError(f"cannot read the course secret {path}: {exc}; create one with "
                          f"`python -m autograder secret --secret-file {path}`") from exc
    if len(text) < MIN_SECRET_CHARS:
        raise SecretError(f"the course secret in {path} has {len(text)} characters; it needs at least "
                          f"{MIN_SECRET_CHARS} (create a new one with `python -m autograder secret`)")
    return text.encode("utf-8")


def derive(assignment: str, secret: bytes | None) -> int:
    """The class seed of ``assignment``: a 31-bit integer, never the public seed of ``check()``.

    Examples
    --------
    >>> secret = b"a course secret of ours"
    >>> derive("03_quaternions", secret) == derive("03_quaternions", secret)
    True
    >>> derive("03_quaternions", secret) != derive("05_joint_constraints", secret)
    True
    >>> 0 <= derive("03_quaternions", None) < 2**31
    True
    """
    digest = hmac.new(secret or b"", _CONTEXT + assignment.encode("utf-8"), hashlib.sha256).digest()
    seed = int.from_bytes(digest[:4], "big") & 0x7FFFFFFF
    return seed ^ 1 if seed == PUBLIC_SEED else seed


def class_seed(assignment: str, seed: int | None = None, secret_file: str | os.PathLike | None = None) -> Seed:
    """The seed to grade ``assignment`` with: ``seed`` when given, else the class seed.

    Raises
    ------
    SecretError
        See :func:`read_secret`.
    """
    if seed is not None:
        return Seed(int(seed), ORIGIN_GIVEN)
    secret = read_secret(secret_file)
    return Seed(derive(assignment, secret), ORIGIN_SECRET if secret else ORIGIN_NAME_ONLY)


def create_secret(secret_file: str | os.PathLike | None = None) -> Path:
    """Write a new random course secret (readable by its owner only); never replaces one.

    Raises
    ------
    SecretError
        When the file already exists (every grade of the class depends on it).
    """
    path = secret_path(secret_file)
    if path.exists():
        raise SecretError(f"{path} already exists; every class seed depends on it, so it is never replaced "
                          "(remove it yourself only if no grade of this course needs to be reproduced)")
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        fh.write(secrets.token_urlsafe(32) + "\n")
    return path
