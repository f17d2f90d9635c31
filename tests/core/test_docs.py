"""docs/language.md: every diagnostic code has an example on the page, and each example gives it."""

import re
from pathlib import Path

import pytest

from aerolang.compiler import compile_source
from aerolang.diagnostic_codes import CODES, RAISED
from aerolang.diagnostics import render_text

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
HEADINGS = dict(re.findall(r"^### ([EW]\d{4}): (.*)$", DOC, flags=re.M))
SECTIONS = dict(re.findall(r"^### ([EW]\d{4}):.*?\n(.*?)(?=^### |^## |\Z)", DOC, flags=re.M | re.S))


def test_every_code_is_documented():
    """Every code the compiler reports has a section with its meaning as the registry gives it
    (planned codes get theirs with their feature); the table lists every registered code."""
    missing = RAISED - set(SECTIONS)
    assert not missing, f"docs/language.md has no section for {sorted(missing)}"
    unknown = set(SECTIONS) - set(CODES)
    assert not unknown, f"docs/language.md documents unregistered codes {sorted(unknown)}"
    wrong = {c: h for c, h in HEADINGS.items() if h != CODES[c].meaning}
    assert not wrong, f"headings differ from the registry's meanings: {wrong}"
    for code in RAISED - {"E0002"}:  # E0002 needs bytes, not an example program
        assert "```aero\n" in SECTIONS[code], f"the section of {code} has no example"


@pytest.mark.parametrize("code", sorted(c for c in SECTIONS if "```aero\n" in SECTIONS[c]))
def test_documented_example_gives_its_code(code):
    (program,) = re.findall(r"```aero\n(.*?)```", SECTIONS[code], flags=re.S)
    target = "c" if "--target c" in SECTIONS[code] else None
    result = compile_source(program.encode(), f"{code}.aero", target)
    severity = CODES[code].severity
    assert {d.code for d in result.diagnostics.items if d.severity == severity} == {code}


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
