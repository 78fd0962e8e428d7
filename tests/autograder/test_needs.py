"""``%%needs``: in a class handout a demo cell says in one line which function to write first, then runs on the
student's own; in the full course and while grading it runs as written."""

from __future__ import annotations

import types

import numpy as np
import pytest
from IPython.core.interactiveshell import InteractiveShell

from autograder.student import needs, stored


class FakeSealed:
    """What a handout's ``artanim_ref._sealed`` offers: withheld names, and the student's functions provided."""

    DELEGATE = True

    def __init__(self, names, assignment):
        self.SEALED, self.ASSIGNMENT, self._provided = frozenset(names), assignment, {}

    def provide(self, name, fn):
        self._provided[name] = fn

    def provided(self, name):
        return self._provided.get(name)


@pytest.fixture
def handout(monkeypatch):
    sealed = FakeSealed({"quat_mul", "quat_conj", "quat_to_matrix", "squad"}, "03_quaternions")
    monkeypatch.setattr(needs, "_sealed_module", lambda: sealed)
    return sealed


def _right_conj(q):
    q = np.asarray(q, dtype=float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def test_an_unwritten_function_of_the_notebook_is_named_with_the_check_to_pass(handout):
    assert needs.missing(["quat_mul"], {}) == ["This cell uses your `quat_mul`: it runs once `check(quat_mul)` passes."]
    assert needs.missing(["quat_mul", "quat_conj"], {}) == [
        "This cell uses your `quat_mul` and `quat_conj`: it runs once `check(quat_mul)` and `check(quat_conj)` pass."]


def test_a_function_that_passes_is_provided_and_no_longer_missing(handout):
    def wrong(q):
        return np.asarray(q, dtype=float)

    assert needs.missing(["quat_conj"], {"quat_conj": wrong}) != []
    assert handout.provided("quat_conj") is None
    assert needs.missing(["quat_conj"], {"quat_conj": _right_conj}) == []
    assert handout.provided("quat_conj") is _right_conj


def test_another_notebooks_or_a_later_function_says_where_it_comes_from(handout):
    assert needs.missing(["quat_to_matrix"], {"__session__": "notebooks/02_euler_angles.ipynb"}) == [
        "This cell uses `quat_to_matrix` of 03_quaternions: it runs once a handout with that reference is given out."]
    assert stored.find("squad") is not None  # 04's exercise: its cases are in the full course
    text = needs.missing(["quat_mul", "squad"], {})
    assert text == ["This cell uses your `quat_mul`: it runs once `check(quat_mul)` passes.",
                    "It also uses `squad` of 04_keyframes: it runs once a handout with that reference is given out."]


def test_a_module_a_handout_leaves_out(handout):
    assert needs.missing(["autograder.no_such_module"], {}) == [
        "This cell uses `autograder.no_such_module`, which a class handout leaves out (the full course has it)."]
    assert needs.missing(["numpy.linalg"], {}) == []


def test_in_the_full_course_nothing_is_missing(monkeypatch):
    monkeypatch.setattr(needs, "_sealed_module", lambda: None)
    assert needs.missing(["quat_mul", "squad"], {}) == []
    graded = types.SimpleNamespace(DELEGATE=False, SEALED=frozenset({"quat_mul"}))  # while grading: sealed, no say
    monkeypatch.setattr(needs, "_sealed_module", lambda: graded)
    assert needs.missing(["quat_mul"], {}) == []


@pytest.fixture
def shell():
    shell = InteractiveShell.instance()
    needs.register(shell)
    yield shell
    InteractiveShell.clear_instance()  # later tests must not find an IPython (get_ipython() would return it)


def test_the_magic_skips_the_cell_in_one_line_then_runs_it_with_its_last_value_shown(handout, shell, capsys):
    result = shell.run_cell("%%needs quat_conj\nran = True\n21 * 2", store_history=True)
    assert result.success and result.result is None and "ran" not in shell.user_ns
    assert "This cell uses your `quat_conj`" in capsys.readouterr().out
    shell.user_ns["quat_conj"] = _right_conj
    result = shell.run_cell("%%needs quat_conj\nran = True\n21 * 2", store_history=True)
    assert result.success and result.result == 42 and shell.user_ns["ran"] is True


def test_a_cell_that_stops_on_the_students_function_says_so_in_one_line(handout, shell, capsys):
    shell.user_ns["quat_conj"] = _right_conj
    result = shell.run_cell("%%needs quat_conj\nraise TypeError('quat_conj() got an unexpected keyword')")
    out = capsys.readouterr().out
    assert result.success and "Traceback" not in out
    assert out.startswith("This cell ran on your `quat_conj` and stopped (TypeError: quat_conj() got an unexpected")
    result = shell.run_cell("%%needs quat_conj\nprint(undefined_name)")
    assert result.success and "An earlier cell that waits for your functions defines it" in capsys.readouterr().out


def test_in_the_full_course_an_error_is_an_error(monkeypatch, shell):
    monkeypatch.setattr(needs, "_sealed_module", lambda: None)
    result = shell.run_cell("%%needs quat_conj\nraise TypeError('a real bug')")
    assert not result.success and isinstance(result.error_in_exec, TypeError)
