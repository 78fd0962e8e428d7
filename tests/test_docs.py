"""Every example in the conventions page and in the package docstrings runs."""

import doctest
import importlib
import pkgutil
from pathlib import Path

import pytest

import artanim_ref

ROOT = Path(__file__).resolve().parents[1]
MATH_MODULES = sorted(
    m.name
    for m in pkgutil.walk_packages(artanim_ref.__path__, "artanim_ref.")
    if not m.name.startswith("artanim_ref.viz")
)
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


@pytest.mark.parametrize("name", ["artanim_ref", *MATH_MODULES])
def test_docstring_examples_run(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=FLAGS)
    assert result.failed == 0, f"{result.failed} docstring example(s) in {name} failed (see output above)"


def test_math_never_imports_the_plotting_subpackage():
    import subprocess
    import sys

    code = "import sys, artanim_ref; print(any(m.startswith(('artanim_ref.viz', 'matplotlib')) for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
