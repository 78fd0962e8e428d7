"""Every example in the conventions page and in the package docstrings runs.

Every public function has an Examples section: the names in ``artanim_ref.__all__``,
the assertion helpers of ``artanim_ref.testing`` and the public functions of the
``artanim_ref.viz`` modules.
"""

import doctest
import importlib
import inspect
import pkgutil
from pathlib import Path

import pytest

import artanim_ref
import artanim_ref.testing

ROOT = Path(__file__).resolve().parents[1]
MODULES = sorted(m.name for m in pkgutil.walk_packages(artanim_ref.__path__, "artanim_ref."))
MATH_MODULES = [name for name in MODULES if not name.startswith("artanim_ref.viz")]
VIZ_MODULES = [name for name in MODULES if name.startswith("artanim_ref.viz.")]


def public_functions() -> dict[str, object]:
    """``{qualified name: function}`` of every public function of the package."""
    found = {}
    for name in artanim_ref.__all__:
        obj = getattr(artanim_ref, name)
        if inspect.isfunction(obj):
            found[f"artanim_ref.{name}"] = obj
    for name in artanim_ref.testing.__all__:
        found[f"artanim_ref.testing.{name}"] = getattr(artanim_ref.testing, name)
    for module_name in VIZ_MODULES:
        module = importlib.import_module(module_name)
        for name, obj in vars(module).items():
            if not name.startswith("_") and inspect.isfunction(obj) and obj.__module__ == module_name:
                found[f"{module_name}.{name}"] = obj
    return found


def test_every_public_function_has_a_runnable_examples_section():
    functions = public_functions()
    assert len(functions) > 120, "the public functions were not found"
    lacking = [name for name, fn in functions.items()
               if "\nExamples\n--------\n" not in (inspect.getdoc(fn) or "")
               or ">>> " not in (inspect.getdoc(fn) or "").split("\nExamples\n--------\n", 1)[-1]]
    assert not lacking, f"{len(lacking)} public function(s) lack an Examples section with >>> lines: {lacking}"
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def test_conventions_page_examples_run():
    result = doctest.testfile(str(ROOT / "docs" / "conventions.md"), module_relative=False, optionflags=FLAGS)
    assert result.attempted > 20, "the conventions page lost its examples"
    assert result.failed == 0, f"{result.failed} example(s) in docs/conventions.md failed (see output above)"


def test_conventions_table_is_checked_against_the_real_libraries():
    page = (ROOT / "docs" / "conventions.md").read_text()
    table = page.split("## Other software's conventions", 1)[1].split("\n```", 1)[0]
    for software in ("scipy", "pytransform3d", "numpy-quaternion", "Blender", "Unity", "ROS / Eigen"):
        assert f"\n| {software}" in table or f"\n| **{software}" in table, f"the table lacks a row for {software}"
    real_imports = ("from scipy.spatial.transform import Rotation", "import pytransform3d.rotations",
                    ">>> import quaternion")
    for real in real_imports:
        assert real in page, f"the conventions page no longer runs {real!r}"


@pytest.mark.parametrize("name", ["artanim_ref", *MATH_MODULES, *VIZ_MODULES])
def test_docstring_examples_run(name):
    import matplotlib.pyplot as plt

    result = doctest.testmod(importlib.import_module(name), optionflags=FLAGS)
    plt.close("all")
    assert result.failed == 0, f"{result.failed} docstring example(s) in {name} failed (see output above)"


def test_math_never_imports_the_plotting_subpackage():
    import subprocess
    import sys

    code = "import sys, artanim_ref; print(any(m.startswith(('artanim_ref.viz', 'matplotlib')) for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
