"""The numbers a notebook's text quotes, and whether the cells beside them print (or set) them.

A number "quoted" in a markdown cell is a decimal (``0.0735``) or a whole number with a unit
(``35°``, ``4 cm``, ``11 iterations``), outside LaTeX (``$...$``), code spans and code blocks, which
name formulas and code rather than results. It is "printed next to it" when one of the code cells
nearest to that markdown cell (``before`` code cells above it, ``after`` below) prints a number that
rounds to it at the precision the text uses, or sets it in its source (a parameter such as the
``4.0`` of "4 cm lower").
"""

from __future__ import annotations

import re

UNITS = r"(?:°|%|cm/s|cm|mm|m/s|m\b|ms\b|s\b|rad\b|frames?\b|iterations?\b)"
QUOTED = re.compile(r"(?<![\w.\-])(\d+\.\d+|\d+(?=\s?" + UNITS + r"))")
PRINTED = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def prose(markdown: str) -> str:
    """The text of a markdown cell without code blocks, code spans and math."""
    text = re.sub(r"```.*?```", " ", markdown, flags=re.DOTALL)
    text = re.sub(r"\$\$.*?\$\$", " ", text, flags=re.DOTALL)
    text = re.sub(r"\$[^$]*\$", " ", text)
    return re.sub(r"`[^`]*`", " ", text)


def quoted_numbers(markdown: str) -> list[str]:
    return QUOTED.findall(prose(markdown))


def cell_output_text(cell) -> str:
    parts = []
    for out in cell.get("outputs", []):
        if out.get("output_type") == "stream":
            parts.append(out.get("text", ""))
        elif "text/plain" in out.get("data", {}):
            parts.append(out["data"]["text/plain"])
    return "\n".join(parts)


def shown(number: str, values: list[float]) -> bool:
    decimals = len(number.split(".")[1]) if "." in number else 0
    x = float(number)
    return any(abs(round(v, decimals) - x) < 1e-9 for v in values)


def unbacked_numbers(nb, before: int = 2, after: int = 3) -> list[tuple[int, str]]:
    """``(markdown cell index, number)`` for every quoted number no nearby code cell prints or sets."""
    code = [i for i, c in enumerate(nb.cells) if c.cell_type == "code"]
    missing = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "markdown":
            continue
        near = [j for j in code if j < i][-before:] + [j for j in code if j > i][:after]
        values = [abs(float(v)) for j in near
                  for v in PRINTED.findall(cell_output_text(nb.cells[j]) + "\n" + nb.cells[j].source)]
        missing += [(i, n) for n in quoted_numbers(cell.source) if not shown(n, values)]
    return missing
