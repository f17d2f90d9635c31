"""One program per diagnostic code the compiler reports (the registry, aerolang/diagnostic_codes.py),
each asserting code, line and column."""

import re
from pathlib import Path

import pytest

from aerolang.compiler import compile_source
from aerolang.diagnostic_codes import CODES, RAISED

HERE = Path(__file__).parent / "diagnostics"
CASES = sorted(HERE.glob("[EW]*.aero"))
EXPECT = re.compile(r"# expect: ([EW]\d{4}) at (\d+):(\d+)(?: with --target (\w+))?")
# The codes the compiler reports (aerolang/diagnostic_codes.py); each has a case here.
SECTION_10_CODES = RAISED


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_code_at_location(path: Path):
    code, line, col, target = EXPECT.match(path.read_text()).groups()
    result = compile_source(path.read_bytes(), str(path), target)
    severity = CODES[code].severity
    found = [
        (d.code, d.span.line, d.span.col)
        for d in result.diagnostics.items
        if d.severity == severity
    ]
    assert (code, int(line), int(col)) in found, found
    assert all(c == code for c, _, _ in found), f"unexpected extra diagnostics: {found}"
    if severity == "warning":
        assert result.ok, "a warning's example has no error"


def test_every_code_has_a_case():
    covered = {p.stem for p in CASES} | {"E0002"}  # E0002 needs bytes, see test_frontend.py
    missing = RAISED - covered
    assert not missing, f"no case under tests/core/diagnostics/ for {sorted(missing)}"
    unregistered = covered - set(CODES)
    assert not unregistered, f"cases for codes the registry does not know: {unregistered}"
