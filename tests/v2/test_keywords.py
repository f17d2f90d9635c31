"""The keywords of v2 (docs/language.md, "Language v2"): a v1 program that uses one as a name gets
E0001 at that name, saying it is a keyword since v2; lower-case keywords get the upper-case hint."""

import pytest

from aerolang.compiler import compile_source

V2 = ("OLD", "RESULT", "IMPORT", "ENUM", "TABLE", "BREAK", "FRAME", "V3", "ROT")


def _diagnostics(text: str):
    result = compile_source(text.encode(), "v1.aero")
    return [(d.code, d.span.line, d.span.col, d.message, d.notes) for d in result.diagnostics.items]


@pytest.mark.parametrize("word", V2)
@pytest.mark.parametrize(
    "template, line, col",
    [
        ("MODULE t\nCOMPONENT C\n  STATE {w}: F32 = 0\nEND\n", 3, 9),
        ("MODULE t\nCONST {w}: I32 = 3\n", 2, 7),
        ("MODULE t\nCOMPONENT C\n  LOOP l PERIOD 1[s]\n    LET {w} = 1\n  END\nEND\n", 4, 9),
        ("MODULE t\nCOMPONENT C\n  PROC {w}(x: F32) -> F32\n    RETURN x\n  END\nEND\n", 3, 8),
        ("MODULE t\nCOMPONENT C\n  PROC p({w}: F32) -> F32\n    RETURN 1\n  END\nEND\n", 3, 10),
        ("MODULE {w}\n", 1, 8),
        (
            "MODULE t\nCOMPONENT C\n  OUTPUT y: F32 = 0\n  LOOP l PERIOD 1[s]\n"
            "    FOR {w} IN 0..3\n      y = y + 1\n    END\n  END\nEND\n",
            5,
            9,
        ),
    ],
)
def test_a_v2_keyword_used_as_a_name_is_E0001(word, template, line, col):
    found = _diagnostics(template.format(w=word))
    assert [d[:3] for d in found] == [("E0001", line, col)], found
    assert f"'{word}' is a keyword since v2" in found[0][3]


@pytest.mark.parametrize("word", V2)
def test_a_v2_keyword_assigned_to_as_a_name_is_E0001(word):
    text = (
        f"MODULE t\nCOMPONENT C\n  STATE x: F32 = 0\n  LOOP l PERIOD 1[s]\n"
        f"    {word} = 1\n  END\nEND\n"
    )
    found = _diagnostics(text)
    assert [d[:3] for d in found] == [("E0001", 5, 5)], found
    assert "keyword since v2" in found[0][3]


@pytest.mark.parametrize(
    "statement, word", [("let x = 1", "LET"), ("if x > 0", "IF"), ("while x < 1", "WHILE")]
)
def test_lower_case_keyword_gets_the_upper_case_hint(statement, word):
    text = (
        f"MODULE t\nCOMPONENT C\n  STATE x: F32 = 0\n  LOOP l PERIOD 1[s]\n    {statement}\n"
        "  END\nEND\n"
    )
    ((code, line, col, _, notes),) = _diagnostics(text)
    assert (code, line, col) == ("E0001", 5, 5)
    assert any(f"did you mean '{word}'" in n.message for n in notes), notes
