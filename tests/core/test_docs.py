"""docs/language.md: every diagnostic code has an example on the page, and each example gives it."""

import re
from pathlib import Path

import pytest

from aerolang.compiler import compile_source
from aerolang.diagnostics import render_text

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
SECTIONS = dict(re.findall(r"^### (E\d{4}):.*?\n(.*?)(?=^### |\Z)", DOC, flags=re.M | re.S))
CODES = (
    set(
        re.findall(
            r"^\| (E\d{4}) \|",
            (ROOT.parent / "shared" / "LANGUAGE.md").read_text(encoding="utf-8"),
            flags=re.M,
        )
    )
    if (ROOT.parent / "shared" / "LANGUAGE.md").exists()
    else set()
)


def test_every_code_is_documented():
    from test_diagnostic_codes import SECTION_10_CODES

    assert set(SECTIONS) == SECTION_10_CODES
    if CODES:
        assert CODES == SECTION_10_CODES


@pytest.mark.parametrize("code", sorted(set(SECTIONS) - {"E0002"}))
def test_documented_example_gives_its_code(code):
    (program,) = re.findall(r"```aero\n(.*?)```", SECTIONS[code], flags=re.S)
    target = "c" if "--target c" in SECTIONS[code] else None
    result = compile_source(program.encode(), f"{code}.aero", target)
    assert {d.code for d in result.diagnostics.items if d.severity == "error"} == {code}


def rendered(code: str, program: str) -> str:
    """What `aerolangc` prints for a documented example, as the page shows it."""
    target = "c" if "--target c" in SECTIONS[code] else None
    result = compile_source(program.encode(), f"{code}.aero", target)
    return "\n".join(render_text(d, result.source) for d in result.diagnostics.sorted())


def test_documented_output_is_what_the_compiler_prints(request):
    """The `gives:` blocks are the compiler's real output (`pytest --update-golden` rewrites them)."""
    doc = DOC
    stale = []
    for code, section in SECTIONS.items():
        programs = re.findall(r"```aero\n(.*?)```", section, flags=re.S)
        shown = re.findall(r"```text\n(.*?)\n```", section, flags=re.S)
        if not programs:
            continue
        actual = rendered(code, programs[0])
        if shown and shown[0] != actual:
            stale.append(code)
            doc = doc.replace(f"```text\n{shown[0]}\n```", f"```text\n{actual}\n```", 1)
    if stale and request.config.getoption("--update-golden"):
        (ROOT / "docs" / "language.md").write_text(doc, encoding="utf-8")
        return
    assert not stale, f"docs/language.md shows stale output for {stale}; run pytest --update-golden"


def test_first_example_compiles():
    program = re.search(r"```aero\n(.*?)```", DOC, flags=re.S).group(1)
    assert compile_source(program.encode(), "doc.aero").ok
