"""A submitted notebook is read in a child process under limits: what does not fit is refused, never the grader's
memory; only the code comes back."""

from __future__ import annotations

import json
import os
import resource

import pytest

from autograder import intake
from autograder.intake import IntakeError, read_code_cells


def _notebook(cells, version=4) -> str:
    return json.dumps({"nbformat": version, "nbformat_minor": 5, "metadata": {}, "cells": cells})


def _code(source, outputs=()):
    return {"cell_type": "code", "metadata": {}, "execution_count": None, "source": source, "outputs": list(outputs)}


def test_only_the_code_comes_back_in_notebook_order(tmp_path):
    path = tmp_path / "a.ipynb"
    big = {"output_type": "stream", "name": "stdout", "text": "x" * 10_000}
    path.write_text(_notebook([{"cell_type": "markdown", "metadata": {}, "source": "# title"},
                               _code(["def f(x):\n", "    return x\n"], [big]), _code("f(1)")]))
    assert read_code_cells(path) == [(1, "def f(x):\n    return x\n"), (2, "f(1)")]


def test_a_version_3_notebook_is_read_from_its_worksheet(tmp_path):
    path = tmp_path / "old.ipynb"
    path.write_text(json.dumps({"nbformat": 3, "nbformat_minor": 0, "metadata": {},
                                "worksheets": [{"cells": [{"cell_type": "code", "input": "x = 1", "outputs": []}]}]}))
    assert read_code_cells(path) == [(0, "x = 1")]


@pytest.mark.parametrize(("content", "message"), [
    ("{ not json", "is not a notebook: invalid JSON"),
    ('{"nbformat": 4}', "is not a notebook: no cells"),
    ('{"nbformat": 99, "cells": []}', "has nbformat version 99"),
    ("[" * 100_000 + "]" * 100_000, "invalid JSON"),
])
def test_a_broken_notebook_gets_a_clear_message(tmp_path, content, message):
    path = tmp_path / "b.ipynb"
    path.write_text(content)
    with pytest.raises(IntakeError, match=message):
        read_code_cells(path)


def test_links_fifos_and_oversized_files_are_refused_unread(tmp_path):
    real = tmp_path / "real.ipynb"
    real.write_text(_notebook([]))
    (tmp_path / "link.ipynb").symlink_to(real)
    with pytest.raises(IntakeError, match="symbolic link"):
        read_code_cells(tmp_path / "link.ipynb")
    os.mkfifo(tmp_path / "fifo.ipynb")
    with pytest.raises(IntakeError, match="not a regular file"):
        read_code_cells(tmp_path / "fifo.ipynb")
    huge = tmp_path / "huge.ipynb"
    with open(huge, "wb") as fh:
        fh.truncate(intake.MAX_NOTEBOOK_BYTES + 1)
    with pytest.raises(IntakeError, match="larger than 32 MiB"):
        read_code_cells(huge)


def test_a_notebook_too_big_to_parse_is_refused_and_the_grader_keeps_its_memory(tmp_path, monkeypatch):
    # a notebook of many small outputs: the child is given too little memory for it on purpose
    out = {"output_type": "stream", "name": "stdout", "text": ["0.1 0.2\n"] * 4}
    path = tmp_path / "outputs.ipynb"
    path.write_text(_notebook([_code("print(x)", [out] * 8)] * 16_000))
    assert 8 * 2**20 < path.stat().st_size < intake.MAX_NOTEBOOK_BYTES
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    monkeypatch.setattr(intake, "PARSE_MEMORY_BYTES", 96 * 2**20)
    with pytest.raises(IntakeError, match="could not be read within 96 MiB"):
        read_code_cells(path)
    monkeypatch.undo()
    cells = read_code_cells(path)
    assert len(cells) == 16_000
    grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) * 1024
    assert grown < 64 * 2**20, f"the grader's own process grew by {grown >> 20} MiB"


def test_too_much_code_is_refused(tmp_path, monkeypatch):
    monkeypatch.setattr(intake, "MAX_CODE_BYTES", 1000)
    path = tmp_path / "code.ipynb"
    path.write_text(_notebook([_code("x = 1\n" * 300)]))
    with pytest.raises(IntakeError, match="of code"):
        read_code_cells(path)
