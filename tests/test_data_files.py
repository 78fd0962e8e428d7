"""Every data file the package ships is listed in ``artanim_ref/data/README.md`` with its source, its terms and
its sha256, and the bytes on disk are those the README names (so line endings were not converted either)."""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import pytest

DATA = Path(__file__).resolve().parents[1] / "artanim_ref" / "data"
README = (DATA / "README.md").read_text()
FILES = sorted(p.name for p in DATA.iterdir() if p.is_file() and p.name != "README.md")


def table_rows() -> dict[str, list[str]]:
    """``{file: [what, frames, source, terms]}`` from the README's table."""
    rows = {}
    for line in README.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        name = re.fullmatch(r"`([^`]+)`", cells[0])
        if name and len(cells) == 5:
            rows[name.group(1)] = cells[1:]
    return rows


def stated_sha256(name: str) -> str:
    """The sha256 given in the README's section of ``name``."""
    section = README.split(f"## `{name}`", 1)
    assert len(section) == 2, f"README.md has no section '## `{name}`'"
    found = re.findall(r"\*\*sha256\*\*: `([0-9a-f]{64})`", section[1].split("\n## ", 1)[0])
    assert len(found) == 1, f"the section of {name} must give exactly one sha256, found {found}"
    return found[0]


def test_the_readme_lists_exactly_the_files_in_the_folder():
    assert FILES, "artanim_ref/data/ holds no data file"
    assert sorted(table_rows()) == FILES


@pytest.mark.parametrize("name", FILES)
def test_each_file_has_a_source_and_terms(name):
    what, frames, source, terms = table_rows()[name]
    assert what and frames and source and terms
    section = README.split(f"## `{name}`", 1)[1].split("\n## ", 1)[0]
    assert "**Terms of the data**" in section and "**Obtained from**" in section


@pytest.mark.parametrize("name", FILES)
def test_each_file_has_the_sha256_its_readme_states(name):
    digest = hashlib.sha256((DATA / name).read_bytes()).hexdigest()
    assert digest == stated_sha256(name), f"{name}: sha256 {digest} is not the README's {stated_sha256(name)}"


def test_the_cmu_clip_carries_the_acknowledgement_cmu_asks_for():
    text = " ".join(README.split())
    assert ("The data used in this project was obtained from mocap.cs.cmu.edu. The database was created with "
            "funding from NSF EIA-0196217.") in text
