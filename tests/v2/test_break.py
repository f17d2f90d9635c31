"""BREAK (docs/language.md, "Language v2"): leaves the innermost FOR or WHILE, in every engine."""

from pathlib import Path

import pytest
from engines import runs, same_everywhere

from aerolang.compiler import compile_source

ROOT = Path(__file__).resolve().parents[2]
BREAKS = (ROOT / "tests" / "programs" / "py" / "breaks.aero").read_text()


@pytest.fixture(scope="module")
def search(tmp_path_factory):
    return runs(BREAKS, "Search", tmp_path_factory.mktemp("breaks"))


@pytest.mark.parametrize(
    "limit, first_square, spins, inner_runs",
    [
        (10, 4, 10, 1 + 2 + 3 + 4 + 5 * 6),  # spins 1..10; the FOR over j stops at j == spins
        (0, 1, 1, 1),
        (399, -1, 399, 1 + 2 + 3 + 4 + 5 * 395),  # no i < 20 has i*i > 399
        (2000, -1, 1000, 1 + 2 + 3 + 4 + 5 * 996),  # the WHILE ends by its condition
    ],
)
def test_break_leaves_the_innermost_loop(search, limit, first_square, spins, inner_runs):
    for engine in search:
        engine["limit"] = limit
        engine["level"] = 1.2
        engine.step()
    assert same_everywhere(search, "first_square") == first_square
    assert same_everywhere(search, "spins") == spins
    # inner_runs counts the FOR's iterations, then the PROC above() adds one per test
    runs_ = same_everywhere(search, "inner_runs")
    depth = same_everywhere(search, "depth")
    assert depth == 1.5  # table[k] = 0.5 k exceeds 1.2 m first at k = 3
    assert runs_ == inner_runs + 4  # above() ran for k = 0, 1, 2, 3


def test_break_in_a_while_whose_condition_never_fails(search):
    """Through the BREAK at k == 8 when no table entry is above the level."""
    for engine in search:
        engine["limit"] = 1
        engine["level"] = 100.0
        engine.step()
    assert same_everywhere(search, "depth") == 4.0


def _errors(text: str):
    result = compile_source(text.encode(), "t.aero")
    return [(d.code, d.span.line, d.span.col, d.message) for d in result.diagnostics.items]


def test_break_outside_a_loop_is_E0001():
    text = "MODULE t\nCOMPONENT C\n  LOOP l PERIOD 1[s]\n    IF TRUE\n      BREAK\n    END\n  END\nEND\n"
    ((code, line, col, message),) = _errors(text)
    assert (code, line, col) == ("E0001", 5, 7) and "outside a FOR or WHILE" in message


def test_break_in_a_proc_does_not_leave_the_callers_loop():
    text = (
        "MODULE t\nCOMPONENT C\n  PROC p()\n    BREAK\n  END\n"
        "  LOOP l PERIOD 1[s]\n    FOR i IN 0..2\n      p()\n    END\n  END\nEND\n"
    )
    assert [e[:3] for e in _errors(text)] == [("E0001", 4, 5)]


def test_break_is_allowed_in_embedded_code(tmp_path):
    text = (
        "@EMBEDDED\nMODULE t\nCOMPONENT C\n  OUTPUT n: I32 = 0\n  LOOP l PERIOD 1[s]\n"
        "    n = 0\n    FOR i IN 0..100\n      IF i == 7\n        BREAK\n      END\n"
        "      n = n + 1\n    END\n  END\nEND\n"
    )
    engines = runs(text, "C", tmp_path)
    for e in engines:
        e.step()
    assert same_everywhere(engines, "n") == 7
