"""The artanim autograder.

Student notebooks use :func:`check` and :func:`student_or_reference`;
instructors use the command line (``python -m autograder --help``).
Importing this package stays light: the grading machinery (kernels,
sandbox) is imported only by the command line.
"""

from autograder.notebook import CheckResult, check, student_or_reference

__all__ = ["CheckResult", "check", "student_or_reference"]
