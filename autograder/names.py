"""Students' names: the submission folder's name as the student, a safe derived name for the output folder.

The student is the name of the submission's folder, kept as it is (Unicode,
NFC-normalised; bytes that are not UTF-8 become U+FFFD): that is ``student``
in ``result.json``, ``gradebook.csv`` and the feedback. Only the folder the
grader writes the student's files into needs a safe name:
:func:`folder_name` keeps ASCII letters, digits and ``._@-``, takes accents
off letters (``zoë_ñúñez`` becomes ``zoe_nunez``) and replaces everything
else by ``_``. When names clash, :func:`assign_folders` gives a short hash of
the student's name only to the names it had to change: a folder whose name
was already clean keeps it.
"""

from __future__ import annotations

import hashlib
import re
import unicodedata

from autograder.files import text_safe

FALLBACK = "student"
"""The folder of a student whose name has no safe character at all."""


def student_name(raw: str) -> str:
    """The student's name from a folder name: NFC-normalised, undecodable bytes as U+FFFD.

    Examples
    --------
    >>> student_name("zoe\\u0308")            # e + combining diaeresis
    'zoë'
    >>> student_name("b\\udce9a")             # a byte that was not UTF-8 (os.listdir's surrogateescape)
    'b�a'
    """
    return unicodedata.normalize("NFC", text_safe(raw))


def folder_name(student: str) -> str:
    """A folder name made of ``[A-Za-z0-9._@-]`` only, derived from ``student``.

    Examples
    --------
    >>> folder_name("zoë_ñúñez"), folder_name("carol."), folder_name("李雷"), folder_name("-2+3")
    ('zoe_nunez', 'carol', '__', '-2_3')
    """
    ascii_letters = "".join(c for c in unicodedata.normalize("NFKD", student) if not unicodedata.combining(c))
    return re.sub(r"[^A-Za-z0-9._@-]", "_", ascii_letters).strip(".") or FALLBACK


def short_hash(student: str) -> str:
    """Eight hex digits that tell apart two students whose folders would clash."""
    return hashlib.sha256(student.encode("utf-8", "surrogatepass")).hexdigest()[:8]


def assign_folders(students: list[str], reserved: frozenset[str] = frozenset()) -> dict[str, tuple[str, str]]:
    """Each student's output folder, and why it is not simply :func:`folder_name` (``""`` when it is).

    A student whose name is already a clean folder name keeps it. A name
    that had to be cleaned gets ``-<hash>`` appended when its clean form is
    taken by another student, or is one of ``reserved`` (the grader's own
    files, compared without case).

    Examples
    --------
    >>> folders = assign_folders(["alice", "alice.", "zoë", "zoé"])
    >>> folders["alice"], folders["alice."][0]
    (('alice', ''), 'alice-aa3bed7f')
    >>> sorted(f for f, _ in (folders["zoë"], folders["zoé"]))
    ['zoe-2752b886', 'zoe-33b40fa2']
    """
    by_folder: dict[str, list[str]] = {}
    for student in dict.fromkeys(students):
        by_folder.setdefault(folder_name(student), []).append(student)
    assigned = {}
    for clean, names in by_folder.items():
        for student in names:
            keeps = student == clean and clean.lower() not in reserved
            if keeps or (len(names) == 1 and clean.lower() not in reserved):
                assigned[student] = (clean, "")
                continue
            others = [n for n in names if n != student]
            why = ("is reserved for the grader's own files" if clean.lower() in reserved
                   else f"is also the cleaned name of {', '.join(repr(n) for n in others)}")
            assigned[student] = (f"{clean}-{short_hash(student)}", f"{clean!r} {why}")
    return assigned
