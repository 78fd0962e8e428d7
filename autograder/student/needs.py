"""Demo cells that need the student's own functions: the ``%%needs`` cell magic.

A demo cell that calls a reference function which is also an exercise starts
with ``%%needs slerp`` (several names are separated by blanks). In the full
course, and while a notebook is graded, the line does nothing: the cell
runs as written, on the reference. In a class handout, where
``artanim_ref.slerp`` is withheld, the cell runs only once the student's own
``slerp`` passes its check: then ``artanim_ref.slerp`` runs the student's
function (inside the package too, so a reference function built on it works)
and the figure is drawn with it. Until then the cell prints one line that
says which function to write first, and nothing else: no traceback, and
"Run All" goes on. A demo may ask more of a function than its exercise does
(a batch of times, a keyword only the reference has); when the cell then
raises while it runs on the student's functions, it says so in one line.

A dotted name (``%%needs autograder.suites``) is a module the cell imports
that a class handout leaves out (the suites hold the wrong variants the
"common mistakes" figures draw): there the cell says so and does not run.

``check(fn)`` does the same when it passes: from then on the withheld
``artanim_ref.<name>`` runs the student's ``fn`` (:func:`provide`).
"""

from __future__ import annotations

import ast

MAGIC = "needs"


def _sealed_module():
    try:
        from artanim_ref import _sealed
    except ImportError:
        return None
    return _sealed


def _placeholder(name: str):
    """The withheld placeholder ``artanim_ref.<name>`` of a class handout, or ``None``."""
    sealed = _sealed_module()
    if sealed is None or not getattr(sealed, "DELEGATE", False) or name not in sealed.SEALED:
        return None
    return sealed


def provide(name: str, fn) -> bool:
    """Let the withheld ``artanim_ref.<name>`` of a class handout run ``fn``; whether it did."""
    sealed = _placeholder(name)
    if sealed is None:
        return False
    sealed.provide(name, fn)
    return sealed.provided(name) is fn


def missing(names, namespace: dict) -> list[str]:
    """What the cell cannot run without yet, as one or two sentences (empty: the cell can run).

    A function name is missing only in a class handout, where its reference
    function is withheld, and only while the student's function of that name
    does not pass its stored cases (a function that passes is provided on the
    spot). A dotted name is missing when that module cannot be imported.
    """
    import importlib.util

    from autograder.student import stored
    from autograder.student.check import passes_silently

    yours, elsewhere, modules = [], [], []
    for name in names:
        if "." in name:
            try:
                found = importlib.util.find_spec(name) is not None
            except (ImportError, ValueError):
                found = False
            if not found:
                modules.append(name)
            continue
        sealed = _placeholder(name)
        if sealed is None or sealed.provided(name) is not None:
            continue
        exercise = stored.find(name)
        here = _notebook_of(namespace) or getattr(sealed, "ASSIGNMENT", "")
        if exercise is None or exercise.assignment != here:
            elsewhere.append((name, exercise.assignment if exercise is not None else ""))
            continue
        own = namespace.get(name)
        if callable(own) and passes_silently(exercise, own) == "passed":
            provide(name, own)
            continue
        yours.append(name)
    sentences = []
    if yours:
        checks = _names([f"check({n})" for n in yours], quote=True)
        sentences.append(f"This cell uses your {_names(yours)}: it runs once {checks} "
                         + ("passes." if len(yours) == 1 else "pass."))
    if elsewhere:
        owners = sorted({a for _, a in elsewhere if a})
        which = f" of {', '.join(owners)}" if owners else ", which a later notebook asks you to write"
        sentences.append(("It also uses " if sentences else "This cell uses ") + _names([n for n, _ in elsewhere])
                         + which + ": it runs once a handout with " + ("that reference" if len(elsewhere) == 1
                                                                       else "those references") + " is given out.")
    if modules:
        sentences.append(("It also uses " if sentences else "This cell uses ") + _names(modules)
                         + ", which a class handout leaves out (the full course has it).")
    return sentences


def _notebook_of(namespace: dict) -> str:
    """The stem of the notebook this kernel runs, when the front end says (JupyterLab sets ``__session__``)."""
    session = namespace.get("__session__") or namespace.get("__vsc_ipynb_file__") or ""
    name = str(session).rsplit("/", 1)[-1]
    return name[: -len(".ipynb")] if name.endswith(".ipynb") else ""


def _names(names: list[str], quote: bool = True) -> str:
    quoted = [f"`{n}`" if quote else n for n in names]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " and " + quoted[-1]


def run_body(shell, body: str):
    """Run ``body`` in the notebook's namespace as a cell would, returning its last expression's value."""
    source = shell.transform_cell(body)
    tree = ast.parse(source)
    last = None
    if tree.body and isinstance(tree.body[-1], ast.Expr):
        last = ast.Expression(tree.body.pop().value)
    filename = shell.compile.cache(source)
    exec(compile(tree, filename, "exec"), shell.user_ns)
    if last is not None:
        return eval(compile(last, filename, "eval"), shell.user_ns)
    return None


def needs(line: str, cell: str):
    """``%%needs name ...``: run the cell once the named functions can run it (see the module docstring)."""
    from IPython import get_ipython

    shell = get_ipython()
    names = line.replace(",", " ").split()
    sentences = missing(names, shell.user_ns)
    if sentences:
        print(" ".join(sentences))
        return None
    yours = [n for n in names if "." not in n and _placeholder(n) is not None]
    if not yours:
        return run_body(shell, cell)
    try:
        return run_body(shell, cell)
    except NameError as exc:  # an earlier cell that waited for the student's functions did not run
        print(f"This cell stopped: {exc}. An earlier cell that waits for your functions defines it: run that "
              "cell again now that they pass, then this one.")
        return None
    except Exception as exc:  # the cell ran on the student's functions, which need not do all the reference does
        print(f"This cell ran on your {_names(yours)} and stopped ({type(exc).__name__}: {str(exc)[:200]}): "
              "it asks more of them than their exercises do; the full course runs it on the reference.")
        return None


def register(shell=None) -> bool:
    """Make ``%%needs`` available in the running IPython (once); whether there is one."""
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    shell = shell or get_ipython()
    if shell is None:
        return False
    if MAGIC not in shell.magics_manager.magics.get("cell", {}):
        shell.register_magic_function(needs, "cell", MAGIC)
    return True
