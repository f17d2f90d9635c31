"""One program per diagnostic code of docs/language.md, "Diagnostics", each asserting code, line and column."""

import re
from pathlib import Path

import pytest

from aerolang.compiler import compile_source

HERE = Path(__file__).parent / "diagnostics"
CASES = sorted(HERE.glob("E*.aero"))
EXPECT = re.compile(r"# expect: (E\d{4}) at (\d+):(\d+)(?: with --target (\w+))?")
SECTION_10_CODES = {
    "E0001",
    "E0002",
    "E0100",
    "E0101",
    "E0102",
    "E0103",
    "E0104",
    "E0105",
    "E0106",
    "E0107",
    "E0200",
    "E0201",
    "E0202",
    "E0203",
    "E0204",
    "E0205",
    "E0207",
    "E0208",
    "E0300",
    "E0301",
    "E0302",
    "E0303",
    "E0304",
    "E0400",
    "E0500",
}


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_code_at_location(path: Path):
    code, line, col, target = EXPECT.match(path.read_text()).groups()
    result = compile_source(path.read_bytes(), str(path), target)
    found = [
        (d.code, d.span.line, d.span.col) for d in result.diagnostics.items if d.severity == "error"
    ]
    assert (code, int(line), int(col)) in found, found
    assert all(c == code for c, _, _ in found), f"unexpected extra diagnostics: {found}"


def test_every_code_has_a_case():
    covered = {p.stem for p in CASES} | {"E0002"}  # E0002 needs bytes, see test_frontend.py
    assert covered == SECTION_10_CODES
