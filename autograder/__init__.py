"""The artanim autograder.

Student notebooks use :func:`check`, :func:`hint`, :func:`student_or_reference`
and :func:`from_notebook`, from :mod:`autograder.student` (the code that runs
in a student's kernel); instructors use the command line
(``python -m autograder --help``). Importing this package stays light: the
grading machinery (suites, kernels, sandbox) is imported only by the command
line.
"""

from autograder.student import CheckResult, check, from_notebook, hint, student_or_reference

__all__ = ["CheckResult", "check", "from_notebook", "hint", "student_or_reference"]
