"""The registry of diagnostic codes (aerolang/diagnostic_codes.py) against the tree, the language
definition and the docs: one list, and every consumer follows it."""

import re
from pathlib import Path

from aerolang.diagnostic_codes import CODES, RAISED, docs_table

ROOT = Path(__file__).resolve().parents[2]
COMPILER = ("frontend", "ir", "backends")
LITERAL = re.compile(r"[\"']([EW]\d{4})[\"']")


def code_literals() -> dict[str, set[str]]:
    """Each code literal of the compiler's packages, with the modules it stands in."""
    found: dict[str, set[str]] = {}
    for package in COMPILER:
        for path in sorted((ROOT / package).rglob("*.py")):
            for code in LITERAL.findall(path.read_text(encoding="utf-8")):
                found.setdefault(code, set()).add(str(path.relative_to(ROOT)))
    return found


def test_every_code_in_the_compiler_is_registered():
    unknown = set(code_literals()) - set(CODES)
    assert not unknown, f"register these codes in aerolang/diagnostic_codes.py: {sorted(unknown)}"


def test_raise_sites_are_the_registered_ones():
    found = code_literals()
    stale = {
        code: (sorted(CODES[code].raised_by), sorted(found.get(code, ())))
        for code in RAISED
        if set(CODES[code].raised_by) != found.get(code, set())
    }
    assert not stale, f"registry (raised_by) vs the tree: {stale}"


def test_planned_codes_are_not_raised_yet_or_are_registered_as_raised():
    # a planned code may already stand in the tree while its feature is built; once its example
    # and case exist it is to be marked raised (then the raise-site check above applies)
    cases = {p.stem for p in (ROOT / "tests" / "core" / "diagnostics").glob("*.aero")}
    ready = {c for c in CODES if CODES[c].status == "planned" and c in cases}
    assert not ready, f"these codes have a test case: mark them raised in the registry: {ready}"


def test_every_code_of_the_language_definition_is_registered():
    language = ROOT.parent / "shared" / "LANGUAGE.md"
    if not language.exists():  # a clone of the repository alone: the docs table stands for it
        language = ROOT / "docs" / "language.md"
    defined = set(re.findall(r"^\| (?:\[)?([EW]\d{4})", language.read_text(), flags=re.M))
    assert defined <= set(CODES), sorted(defined - set(CODES))


def test_codes_mean_one_thing_each():
    meanings = [c.meaning for c in CODES.values()]
    assert len(set(meanings)) == len(meanings)
    assert all(re.fullmatch(r"[EW]\d{4}", c) for c in CODES)


def test_the_docs_table_is_generated_from_the_registry(request):
    doc_path = ROOT / "docs" / "language.md"
    doc = doc_path.read_text(encoding="utf-8")
    table = re.search(r"^\| code \| since \| meaning \|\n(?:\|.*\n)+", doc, flags=re.M)
    assert table is not None, "docs/language.md has no table of codes"
    if table.group(0) != docs_table():
        if request.config.getoption("--update-golden"):
            doc_path.write_text(doc.replace(table.group(0), docs_table()), encoding="utf-8")
            return
        raise AssertionError("docs/language.md's table of codes is stale: pytest --update-golden")
