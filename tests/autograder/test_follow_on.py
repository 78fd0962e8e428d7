"""Follow-on failures: a function that fails because it uses the student's own failing exercise
function says so first, in ``check()`` (the function's code, resolved in its notebook's globals)
and in the grader (the submission's code, read statically by :mod:`autograder.analysis`)."""

import textwrap

from autograder import check
from autograder.analysis import analyze, exercise_functions_used

FORGOT_TO_NEGATE = '''
import numpy as np

def quat_conj(q):
    return np.asarray(q, float)          # forgot to negate the vector part
'''
RIGHT_CONJ = '''
import numpy as np

def quat_conj(q):
    q = np.asarray(q, float)
    return np.concatenate([q[..., :1], -q[..., 1:]], axis=-1)
'''
INV = '''
def quat_inv(q):
    q = np.asarray(q, float)
    return quat_conj(q) / np.sum(q * q, axis=-1, keepdims=True)
'''


def _notebook(*sources):
    """Run cells in one namespace, as a notebook's kernel does; return that namespace."""
    namespace = {"__name__": "__main__"}
    for source in sources:
        exec(compile(textwrap.dedent(source), "<cell>", "exec"), namespace)
    return namespace


def test_check_names_the_broken_function_used_first_and_drops_the_misleading_hint(capsys):
    nb = _notebook(FORGOT_TO_NEGATE, INV)
    result = check(nb["quat_inv"])
    text = result.text()
    assert result.status == "failed"
    assert "`quat_inv` uses your `quat_conj`, which fails its check: fix that one first." in text
    # the first message line comes before the failing case
    assert text.index("uses your `quat_conj`") < text.index("  case ")
    # q / |q|² matches the known mistake "not conjugated", but that is quat_conj's fault here
    assert result.failure.misconception is None and "hint " not in text
    assert "uses your" in capsys.readouterr().out


def test_a_right_helper_is_not_blamed():
    nb = _notebook(RIGHT_CONJ, INV)
    assert check(nb["quat_inv"]).status == "passed"
    nb = _notebook(RIGHT_CONJ, "def quat_inv(q):\n    return quat_conj(q)")   # its own mistake
    result = check(nb["quat_inv"])
    assert result.status == "failed" and "uses your" not in result.text()
    assert result.failure.misconception is not None


def test_the_reference_function_is_not_the_students():
    nb = _notebook("from artanim_ref import quat_conj\nimport numpy as np", "def quat_inv(q):\n    return quat_conj(q)")
    assert "uses your" not in check(nb["quat_inv"]).text()


def test_uses_inside_nested_code_and_through_own_helpers_are_found():
    nested = _notebook(FORGOT_TO_NEGATE, '''
        def quat_inv(q):
            flip = lambda x: quat_conj(x)
            return np.stack([flip(p) / np.dot(p, p) for p in np.atleast_2d(q)]).reshape(np.shape(q))
        ''')
    assert "uses your `quat_conj`" in check(nested["quat_inv"]).text()
    helper = _notebook(FORGOT_TO_NEGATE, '''
        def _norm2(q):
            return np.sum(q * q, axis=-1, keepdims=True)

        def _conjugate(q):
            return quat_conj(q)

        def quat_inv(q):
            q = np.asarray(q, float)
            return _conjugate(q) / _norm2(q)
        ''')
    assert "uses your `quat_conj`" in check(helper["quat_inv"]).text()


def test_several_broken_functions_are_named_together():
    nb = _notebook(FORGOT_TO_NEGATE, '''
        def quat_mul(p, q):                    # the cross product reversed: q ⊗ p
            p, q = np.asarray(p, float), np.asarray(q, float)
            w = p[..., :1] * q[..., :1] - np.sum(p[..., 1:] * q[..., 1:], axis=-1, keepdims=True)
            v = p[..., :1] * q[..., 1:] + q[..., :1] * p[..., 1:] - np.cross(p[..., 1:], q[..., 1:])
            return np.concatenate([w, v], axis=-1)

        def quat_rotate(q, v):
            v = np.asarray(v, float)
            pure = np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], axis=-1)
            return quat_mul(quat_mul(q, pure), quat_conj(q))[..., 1:]
        ''')
    text = check(nb["quat_rotate"]).text()
    assert "`quat_rotate` uses your `quat_conj` and `quat_mul`, which fail their checks: fix those first." in text


def test_an_unwritten_helper_is_named_when_the_function_itself_is_written(capsys):
    nb = _notebook('''
        import numpy as np

        def quat_conj(q):
            raise NotImplementedError("quat_conj: write your solution here")
        ''', INV)
    result = check(nb["quat_inv"])
    assert result.status == "not implemented"
    out = capsys.readouterr().out
    assert "`quat_inv` uses your `quat_conj`, which is not written yet: write that one first." in out


# --------------------------------------------------------------------------- static reading (the grader's side)

def _cells(*sources):
    return [(i, textwrap.dedent(s)) for i, s in enumerate(sources)]


def test_analysis_knows_which_exercise_functions_a_definition_uses():
    analysis = analyze(_cells(FORGOT_TO_NEGATE, '''
        def _conjugate(q):
            return quat_conj(q)

        def quat_inv(q):
            inner = lambda x: _conjugate(x)
            return inner(q) / np.sum(q * q)

        def quat_mul(p, q):
            quat_conj = lambda x: x            # a local name, not the student's function
            return quat_conj(p)
        '''))
    exercises = {"quat_conj", "quat_inv", "quat_mul"}
    assert exercise_functions_used(analysis, "quat_inv", exercises) == ["quat_conj"]
    assert exercise_functions_used(analysis, "quat_mul", exercises) == []
    assert exercise_functions_used(analysis, "quat_conj", exercises) == []


def test_analysis_ignores_names_bound_to_the_reference():
    analysis = analyze(_cells("from artanim_ref import quat_conj", INV))
    assert exercise_functions_used(analysis, "quat_inv", {"quat_conj", "quat_inv"}) == []


def test_the_html_table_shows_the_names_as_code():
    nb = _notebook(FORGOT_TO_NEGATE, INV)
    page = check(nb["quat_inv"]).html()
    assert "<code>quat_inv</code> uses your <code>quat_conj</code>, which fails its check" in page


def test_a_function_bound_to_an_exercise_name_counts_by_that_name():
    nb = _notebook("import numpy as np\nquat_conj = lambda q: np.asarray(q, float)", INV)
    assert "uses your `quat_conj`, which fails its check" in check(nb["quat_inv"]).text()
