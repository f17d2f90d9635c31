"""Contract clauses in the front end and the IR (docs/language.md, "Contracts"): where each may
stand, what it may read (E0500 for every misuse), units checked as everywhere, and the IR text."""

import pytest
from aerolang.ir.interpreter import Interpreter
from aerolang.ir.printer import print_module

from aerolang.compiler import compile_source

HEADER = "COMPONENT C\n  PARAM K: F32@m = 1.0[m]\n  INPUT u: F32@m\n  OUTPUT y: F32@m = 0\n  STATE s: F32@m = 0\n  STATE log: LIST<F32@m>\n  INSTANCE sub: Sub()\n"
LOOP = "  LOOP l PERIOD 10[ms]\n    y = y + clamp(u - y, -K, K)\n  END\n"
SUB = "COMPONENT Sub\n  OUTPUT z: F32@m = 0\n  PROC f() -> BOOL\n    RETURN TRUE\n  END\nEND\n"


PRELUDE = "MODULE m\n" + SUB + HEADER
# Lines are counted so that the first member after the fields is line 7.
OFFSET = PRELUDE.count("\n") - 6


def errors(members: str, loop: str = LOOP) -> list[tuple[str, int, int, str]]:
    source = PRELUDE + members + loop + "END\n"
    result = compile_source(source.encode(), "t.aero")
    return [
        (d.code, d.span.line - OFFSET, d.span.col, d.message)
        for d in result.diagnostics.sorted()
        if d.severity == "error"
    ]


def test_well_formed_clauses_compile_and_print_in_the_ir():
    members = (
        "  REQUIRE abs(u) <= 100[m] AND K > 0.0[m]\n"
        "  ENSURE abs(y - OLD(y)) <= K\n"
        "  INVARIANT abs(y) <= 100[m] OR is_nan(y)\n"
        "  PROC half(x: F32@m) -> F32@m\n"
        "    REQUIRE is_finite(x)\n"
        "    ENSURE abs(RESULT) <= abs(x)\n"
        "    ASSERT x == x\n"
        "    RETURN x / 2.0\n"
        "  END\n"
    )
    assert errors(members) == []
    result = compile_source((PRELUDE + members + LOOP + "END\n").encode(), "t.aero")
    text = print_module(result.module)
    assert 'require #1 "is_finite(x)" {' in text
    assert 'ensure #2 "abs(RESULT) <= abs(x)" {' in text
    assert "%2: F32@m = call abs(result)" in text
    assert 'assert #3 "x == x" {' in text
    assert 'ensure #5 "abs(y - OLD(y)) <= K" {' in text
    assert "sub self.y, old(self.y)" in text
    comp = result.module.components[1]
    assert [c.kind for c in comp.clauses] == ["REQUIRE", "ENSURE", "INVARIANT"]
    assert [c.kind for c in comp.procs[0].clauses] == ["REQUIRE", "ENSURE"]


def test_quantified_invariant_over_a_pool():
    source = (
        "MODULE m\nCOMPONENT C\n  STATE buf: POOL<F32@m, 16>\n"
        "  INVARIANT FOR i IN 0..16: buf[i] < 3.0[m]\n"
        "  LOOP l PERIOD 1[s]\n    buf[0] = 1.0[m]\n  END\nEND\n"
    )
    result = compile_source(source.encode(), "t.aero")
    assert result.ok, result.diagnostics.items
    (clause,) = result.module.components[0].clauses
    assert (clause.range.var.name, clause.range.start, clause.range.stop) == ("i", 0, 16)
    assert 'invariant #1 for i in 0..16 "buf[i] < 3.0[m]" {' in print_module(result.module)


@pytest.mark.parametrize(
    "members, loop, expected",
    [
        # a component's REQUIRE reads only INPUTs and PARAMs
        ("  REQUIRE s > 0.0[m]\n", LOOP, (2, 11, "REQUIRE may read only its INPUTs and PARAMs")),
        ("  REQUIRE y > 0.0[m]\n", LOOP, (2, 11, "but 'y' is an OUTPUT")),
        ("  REQUIRE sub.z > 0.0[m]\n", LOOP, (2, 11, "of a sub-instance")),
        # OLD outside a component's ENSURE
        ("  INVARIANT OLD(y) > 0.0[m]\n", LOOP, (2, 13, "OLD(...) may be used only")),
        (
            "",
            "  LOOP l PERIOD 10[ms]\n    y = OLD(y)\n  END\n",
            (3, 9, "OLD(...) may be used only"),
        ),
        (
            "  PROC p(x: F32@m) -> F32@m\n    ENSURE RESULT > OLD(y)\n    RETURN x\n  END\n",
            LOOP,
            (3, 21, "OLD(...) may be used only"),
        ),
        ("  ENSURE OLD(K) > 0.0[m]\n", LOOP, (2, 14, "OLD takes a STATE or OUTPUT")),
        ("  ENSURE OLD(u) > 0.0[m]\n", LOOP, (2, 14, "but 'u' is an INPUT")),
        # RESULT outside a PROC's ENSURE
        ("  ENSURE RESULT > 0.0[m]\n", LOOP, (2, 10, "RESULT may be used only in a PROC's ENSURE")),
        (
            "  PROC p(x: F32@m) -> F32@m\n    REQUIRE RESULT > x\n    RETURN x\n  END\n",
            LOOP,
            (3, 13, "RESULT may be used only"),
        ),
        ("  PROC p(x: F32@m)\n    ENSURE RESULT\n  END\n", LOOP, (3, 12, "which returns nothing")),
        # a PROC call in a condition
        ("  ENSURE sub.f()\n", LOOP, (2, 10, "cannot call a PROC ('f')")),
        # an INVARIANT does not read INPUTs
        ("  INVARIANT u > 0.0[m]\n", LOOP, (2, 13, "but 'u' is an INPUT")),
        # a LIST in a condition
        ("  ENSURE len(log) > 0\n", LOOP, (2, 14, "cannot use the LIST 'log'")),
        # clauses where they cannot stand
        ("  ASSERT y > 0.0[m]\n", LOOP, (2, 3, "ASSERT is a statement")),
        (
            "",
            "  LOOP l PERIOD 10[ms]\n    REQUIRE u > 0.0[m]\n  END\n",
            (3, 5, "REQUIRE cannot stand here"),
        ),
        (
            "  PROC p(x: F32@m)\n    y = x\n    ENSURE y > 0.0[m]\n  END\n",
            LOOP,
            (4, 5, "ENSURE cannot stand here"),
        ),
        (
            "  PROC p(x: F32@m)\n    INVARIANT y > 0.0[m]\n  END\n",
            LOOP,
            (3, 5, "INVARIANT cannot stand here"),
        ),
        ("  REQUIRE FOR i IN 0..2: u > 0.0[m]\n", LOOP, (2, 11, "cannot quantify")),
    ],
)
def test_each_misuse_is_E0500(members, loop, expected):
    found = errors(members, loop)
    line, col, words = expected
    assert any(
        code == "E0500" and (ln, c) == (line + 5, col) and words in message
        for code, ln, c, message in found
    ), found
    assert all(code == "E0500" for code, *_ in found), found


def test_units_are_checked_in_a_clause():
    ((code, line, col, message),) = errors("  ENSURE y <= 1.0[s]\n")
    assert (code, line, col) == ("E0100", 7, 12), message


def test_a_clause_condition_is_bool():
    ((code, _, _, message),) = errors("  INVARIANT y\n")
    assert code == "E0203" and "must be BOOL" in message


@pytest.mark.parametrize("word", ["OLD", "RESULT"])
def test_v1_program_using_a_v2_keyword_as_a_name(word):
    source = f"MODULE m\nCOMPONENT C\n  STATE {word}: F32 = 0\nEND\n"
    result = compile_source(source.encode(), "t.aero")
    ((d),) = result.diagnostics.items
    assert (d.code, d.span.line, d.span.col) == ("E0001", 3, 9)
    assert f"'{word}' is a keyword since v2" in d.message


def test_clauses_change_no_result():
    with_clauses = (
        "MODULE m\nCOMPONENT C\n  INPUT u: F32@m\n  OUTPUT y: F32@m = 0\n"
        "  REQUIRE abs(u) <= 1[m]\n  ENSURE y >= -1.0[m]\n  INVARIANT is_finite(y)\n"
        "  PROC f(x: F32@m) -> F32@m\n    REQUIRE x == x\n    ENSURE RESULT == x\n"
        "    ASSERT x > 10[m]\n    RETURN x\n  END\n"
        "  LOOP l PERIOD 1[s]\n    ASSERT u > 100[m]\n    y = f(y + u)\n  END\nEND\n"
    )
    without = "\n".join(
        line
        for line in with_clauses.split("\n")
        if not line.strip().startswith(("REQUIRE", "ENSURE", "INVARIANT", "ASSERT"))
    )
    outputs = []
    for text in (with_clauses, without):
        result = compile_source(text.encode(), "t.aero")
        assert result.ok, result.diagnostics.items
        interp = Interpreter(result.module)
        inst = interp.instantiate("C")
        trace = []
        for k in range(5):
            interp.write(inst, "u", 0.25 * k)
            interp.step(inst)
            trace.append(inst.fields["y"])
        outputs.append(trace)
    assert outputs[0] == outputs[1]
