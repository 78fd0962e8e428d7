"""``python -m autograder.student.report NOTEBOOK``: the checks of an executed notebook, as text.

``make check NB=...`` in a class handout runs the notebook from a fresh kernel
(``jupyter nbconvert --execute``) and then prints, with this module, what each
check cell said, in notebook order, and the errors of cells that raised. It
reads the notebook's JSON only.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def _text(output: dict) -> str:
    if output.get("output_type") == "stream":
        text = output.get("text", "")
    elif output.get("output_type") == "error":
        text = f"{output.get('ename', 'Error')}: {output.get('evalue', '')}"
    else:
        text = output.get("data", {}).get("text/plain", "")
    return "".join(text) if isinstance(text, list) else str(text)


def report(path: Path) -> tuple[list[str], int]:
    """Lines to print, and the number of cells that raised."""
    nb = json.loads(Path(path).read_text(encoding="utf-8"))
    lines, raised = [], 0
    code_number = 0
    for cell in nb.get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        code_number += 1
        source = "".join(cell.get("source", "")) if isinstance(cell.get("source"), list) else cell.get("source", "")
        outputs = cell.get("outputs", [])
        errors = [_text(o) for o in outputs if o.get("output_type") == "error"]
        if errors:
            raised += 1
            first = next((line for line in source.splitlines() if line.strip()), "")
            lines.append(f"code cell {code_number} ({first[:60]}) raised {errors[0][:300]}")
        elif source.strip().startswith("check("):
            shown = "".join(_text(o) for o in outputs).strip()
            lines.append(shown or f"{source.strip()}: (no output)")
    return lines, raised


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m autograder.student.report EXECUTED_NOTEBOOK.ipynb", file=sys.stderr)
        return 2
    try:
        lines, raised = report(Path(args[0]))
    except (OSError, ValueError) as exc:
        print(f"cannot read {args[0]}: {exc}", file=sys.stderr)
        return 2
    print("\n".join(lines))
    print(f"\n{sum(1 for line in lines if ': passed' in line)} checks passed"
          + (f"; {raised} cells raised an error" if raised else ""))
    return 1 if raised else 0


if __name__ == "__main__":
    sys.exit(main())
