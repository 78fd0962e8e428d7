"""What runs in a student's kernel: ``check``, ``hint``, ``student_or_reference`` and ``from_notebook``.

Everything in this subpackage is feedback for the student and imports
nothing of the grader (suites, sandbox, seal, batch, Gradescope): a class
handout ships this folder as it is. Importing it under IPython also makes
the ``%%needs`` cell magic of the demo cells available
(:mod:`autograder.student.needs`).
"""

from autograder.student import needs
from autograder.student.check import CheckResult, check, from_notebook, hint, student_or_reference

needs.register()  # the %%needs cell magic of the demo cells, when running under IPython

__all__ = ["CheckResult", "check", "from_notebook", "hint", "student_or_reference"]
