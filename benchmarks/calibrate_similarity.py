"""Calibration of the copy detector: the figures behind its thresholds, on the fixture functions.

    python benchmarks/calibrate_similarity.py [--rows]

Prints, as the Markdown table that docs/grading.md quotes (a test keeps the
two equal), the highest figure reached by independent solutions and the
lowest reached by copies, for pairs of students (short and long functions
apart) and against the reference, with the threshold in between. ``--rows``
also prints every pair measured.

The functions are those of ``tests/autograder/fixtures/similarity`` (each
file one writer, see its first line) and of the course solutions of
notebooks 03 and 05 (two more writers):

- independent solutions: dana, emil (03), hana, ivan, jules (03's short
  functions and 05), the solutions of 03 and 05, and each copier against
  everyone but whom it copied;
- copies of a classmate: frank (the 03 solution renamed and reordered), kim
  (a near copy of the 05 solution), leo (a near copy of ivan's short
  functions);
- retypes of the reference: gina (renamed, reordered), lena (with the
  reference's helpers inlined).
"""

from __future__ import annotations

import argparse
import ast
import itertools
import json
from pathlib import Path

from autograder.ran_code import compared_code
from autograder.similarity import (
    LONG_LENGTH,
    MIN_LENGTH,
    PAIR_THRESHOLD,
    REFERENCE_THRESHOLD,
    SHORT_PAIR_THRESHOLD,
    SHORT_REFERENCE_LENGTH,
    SHORT_REFERENCE_THRESHOLD,
    comparable,
    pair_threshold,
    reference_figure,
    reference_fingerprint,
    similarity,
)

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "autograder" / "fixtures" / "similarity"
ORIGIN = {"frank": "solution 03", "kim": "solution 05", "leo": "ivan"}
"""The copiers, and whose work each one copied; every other writer wrote their own."""
CLASSMATES = ("dana", "emil", "hana", "ivan", "jules", "solution 03", "solution 05", *ORIGIN)
RETYPES = ("gina", "lena")


def _exercises() -> set[str]:
    from autograder.suites import get_suite

    return {e.name for stem in ("03_quaternions", "05_joint_constraints") for e in get_suite(stem).exercises}


EXERCISES = _exercises()


def _functions(tree: ast.Module) -> dict[str, str]:
    found = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            code = compared_code(node)
            if code:
                found[node.name] = code
    return found


def writers() -> dict[str, dict[str, str]]:
    """Writer -> function name -> the function's code as compared."""
    found = {path.stem: _functions(ast.parse(path.read_text())) for path in sorted(FIXTURES.glob("*.py"))}
    for number, stem in (("03", "03_quaternions"), ("05", "05_joint_constraints")):
        cells = json.loads((ROOT / "solutions" / f"{stem}.ipynb").read_text())["cells"]
        functions: dict[str, str] = {}
        for cell in cells:
            if cell["cell_type"] == "code":
                try:
                    functions.update(_functions(ast.parse("".join(cell["source"]))))
                except SyntaxError:
                    continue
        found[f"solution {number}"] = functions
    return found


def _fingerprint(code: str):
    fps = comparable([code])
    return fps[0] if fps else None


def pair_rows(found: dict[str, dict[str, str]]) -> list[dict]:
    """Every pair of the same function by two classmates: a copy when one copied the other (or both the
    same work), independent otherwise (a copier against anyone but whom it copied included)."""
    rows = []
    for a, b in itertools.combinations(CLASSMATES, 2):
        kind = "copy" if ORIGIN.get(a, a) == ORIGIN.get(b, b) else "independent"
        for name in sorted(set(found[a]) & set(found[b]) & EXERCISES):
            fa, fb = _fingerprint(found[a][name]), _fingerprint(found[b][name])
            if fa is None or fb is None:
                continue
            rows.append({"kind": kind, "a": a, "b": b, "function": name, "length": min(fa.length, fb.length),
                         "figure": similarity(fa, fb), "threshold": pair_threshold(fa, fb)})
    return rows


def reference_rows(found: dict[str, dict[str, str]]) -> list[dict]:
    """Every function of every writer against ``artanim_ref``'s function of the same name."""
    rows = []
    for writer, functions in found.items():
        kind = "retype" if writer in RETYPES else "independent"
        for name, code in sorted(functions.items()):
            ref, fp = reference_fingerprint(name), _fingerprint(code)
            if ref is None or fp is None:
                continue
            rows.append({"kind": kind, "a": writer, "b": "reference", "function": name,
                         "length": ref.length, "figure": reference_figure(fp, ref)})
    return rows


def _extreme(rows: list[dict], kind: str, best: bool) -> tuple[float, str, int]:
    chosen = [r for r in rows if r["kind"] == kind]
    row = (max if best else min)(chosen, key=lambda r: r["figure"])
    return row["figure"], f"`{row['function']}` ({row['a']}, {row['b']})", len(chosen)


def table() -> str:
    """The calibration as the Markdown table of docs/grading.md."""
    found = writers()
    pairs, refs = pair_rows(found), reference_rows(found)
    long_pairs = [r for r in pairs if r["length"] >= LONG_LENGTH]
    short_pairs = [r for r in pairs if r["length"] < LONG_LENGTH]
    long_refs = [r for r in refs if r["length"] >= SHORT_REFERENCE_LENGTH]
    short_refs = [r for r in refs if r["length"] < SHORT_REFERENCE_LENGTH]
    lines = ["| what | compared | pairs | figure | threshold |", "| --- | --- | --- | --- | --- |"]

    def line(what: str, rows: list[dict], kind: str, best: bool, threshold: float) -> None:
        figure, where, n = _extreme(rows, kind, best)
        lines.append(f"| {what} | {where} | {n} | {figure:.3f} | {threshold:.2f} |")

    line(f"independent solutions, length {LONG_LENGTH} or more: highest", long_pairs, "independent", True,
         PAIR_THRESHOLD)
    line("renamed, reordered and near copies, long: lowest", long_pairs, "copy", False, PAIR_THRESHOLD)
    line(f"independent solutions, length {MIN_LENGTH} to {LONG_LENGTH - 1}: highest", short_pairs, "independent",
         True, SHORT_PAIR_THRESHOLD)
    line("near copies, short: lowest", short_pairs, "copy", False, SHORT_PAIR_THRESHOLD)
    listed = [r for r in short_pairs if r["kind"] == "copy" and r["figure"] >= SHORT_PAIR_THRESHOLD]
    lines.append(f"| near copies, short: listed | | {len([r for r in short_pairs if r['kind'] == 'copy'])} | "
                 f"{len(listed)} | {SHORT_PAIR_THRESHOLD:.2f} |")
    line(f"independent solutions against the reference (length {SHORT_REFERENCE_LENGTH} or more): highest",
         long_refs, "independent", True, REFERENCE_THRESHOLD)
    line("retypes of the reference, helpers inlined or not: lowest", long_refs, "retype", False, REFERENCE_THRESHOLD)
    line(f"independent solutions against a reference of length under {SHORT_REFERENCE_LENGTH}: highest", short_refs,
         "independent", True, SHORT_REFERENCE_THRESHOLD)
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rows", action="store_true", help="also print every pair measured")
    args = parser.parse_args()
    print(table())
    if args.rows:
        found = writers()
        for row in sorted(pair_rows(found) + reference_rows(found), key=lambda r: (r["kind"], -r["figure"])):
            print(f"{row['kind']:12s} {row['figure']:.3f} {row['function']:20s} {row['a']} / {row['b']} "
                  f"(length {row['length']})")


if __name__ == "__main__":
    main()
