"""Front end: lexing rules of docs/language.md ("Programs"), syntax errors in words, E0002 for bytes and nesting."""

import time

from aerolang.frontend import ast

from aerolang.compiler import compile_source


def check(text: str | bytes):
    data = text.encode() if isinstance(text, str) else text
    return compile_source(data, "t.aero")


def errors(text):
    return [
        (d.code, d.span.line, d.span.col, d.message)
        for d in check(text).diagnostics.items
        if d.severity == "error"
    ]


def parse_only(text: str) -> ast.Module:
    from aerolang.frontend.parse import decode, parse

    from aerolang.diagnostics import Diagnostics

    diags = Diagnostics()
    tree = parse(decode(text.encode(), "t.aero", diags), diags)
    assert tree is not None, diags.items
    return tree


def test_newlines_inside_brackets_do_not_end_statements():
    tree = parse_only("MODULE m\nCONST A: F32 = (1.0 +\n  2.0)\nCONST B: POOL<F32@m,\n 4> = 0\n")
    assert [i.name for i in tree.items] == ["A", "B"]


def test_range_lexes_as_two_integers():
    tree = parse_only(
        "MODULE m\nCOMPONENT C\n LOOP l PERIOD 1[s]\n  FOR i IN 0..8\n  END\n END\nEND\n"
    )
    loop = tree.items[0].members[0]
    for_stmt = loop.body[0]
    assert (for_stmt.start.text, for_stmt.stop.text) == ("0", "8")


def test_numbers_with_units_need_no_space():
    tree = parse_only("MODULE m\nCONST G: F32@m/s^2 = 9.81[m/s^2]\nCONST T: F32@ms = 2.5E+2[ms]\n")
    assert tree.items[0].value.text == "9.81" and tree.items[1].value.text == "2.5E+2"


def test_micro_and_ohm_spellings():
    assert not errors("MODULE m\nCONST A: F32@µs = 1[us]\nCONST R: F32@kΩ = 1[kohm]\n")


def test_keyword_is_not_a_name():
    ((code, line, col, message),) = errors("MODULE m\nCONST END: F32 = 1.0\n")
    assert (code, line, col) == ("E0001", 2, 7) and "reserved keyword" in message


def test_lower_case_keyword_gets_a_hint():
    result = check("MODULE m\nlet x = 1\n")
    (d,) = result.diagnostics.items
    assert d.code == "E0001" and any("did you mean 'LET'" in n.message for n in d.notes)


def test_syntax_error_says_what_was_expected_in_words():
    ((code, _, _, message),) = errors("MODULE m\nCONST A: F32@ = 1\n")
    assert code == "E0001" and "expected a unit after '@'" in message
    assert "__ANON" not in message and "unit_expr" not in message


def test_missing_end_is_reported_at_the_end():
    ((code, _, _, _message),) = errors("MODULE m\nCOMPONENT C\n LOOP l PERIOD 1[s]\n")
    assert code == "E0001"


def test_invalid_utf8_is_E0002():
    ((code, line, col, _),) = errors(b"MODULE m\n# caf\xe9\n")
    assert (code, line, col) == ("E0002", 2, 6)


def test_deep_parentheses_are_E0002_quickly():
    depth = 100_000
    source = "MODULE m\nCONST A: F32 = " + "(" * depth + "1.0" + ")" * depth + "\n"
    start = time.perf_counter()
    found = errors(source)
    elapsed = time.perf_counter() - start
    assert [c for c, *_ in found] == ["E0002"]
    assert elapsed < 30.0, elapsed  # a hang guard (the refusal is immediate), not a speed test


def test_deep_unary_chain_is_E0002():
    found = errors("MODULE m\nCONST A: F32 = " + "- " * 50_000 + "1.0\n")
    assert [c for c, *_ in found] == ["E0002"]


def test_256_levels_are_accepted():
    depth = 256
    source = "MODULE m\nCONST A: F32 = " + "(" * depth + "1.0" + ")" * depth + "\n"
    assert not errors(source)
    body = "".join("  " * k + "IF TRUE\n" for k in range(1, 257)) + "".join(
        "  " * k + "END\n" for k in range(256, 0, -1)
    )
    deep = f"MODULE m\nCOMPONENT C\nLOOP l PERIOD 1[s]\n{body}END\nEND\n"
    assert not errors(deep)


def test_garbage_never_raises():
    for data in (
        b"",
        b"\x00\x01",
        b"MODULE",
        b"@@@@",
        "MODULE m\n°".encode(),
        b"MODULE m\nCONST A: F32 = 1e999999\n",
    ):
        result = check(data)
        assert all(d.code.startswith("E") for d in result.diagnostics.items)


def test_a_form_feed_is_blank_space_not_a_line_break():
    ((code, line, _, _),) = errors("MODULE m\f\nCONST A: F32 = 1.0\f\nCONST B: F32@m = 1.0[s]\n")
    assert (code, line) == ("E0101", 3)
    assert check("MODULE m\n\fCONST A: F32 = 1.0\n").source.line_text(2) == "\fCONST A: F32 = 1.0"


def test_a_long_line_is_shown_around_the_mistake():
    from aerolang.diagnostics import MAX_EXCERPT_WIDTH, render_text

    result = check("MODULE m\nCONST A: F32@m = " + "1.0[m] + " * 1000 + "2.0[s]\n")
    (d,) = [d for d in result.diagnostics.items if d.code == "E0100"]
    _, _, source_line, carets = render_text(d, result.source).splitlines()[:4]
    assert len(source_line) <= MAX_EXCERPT_WIDTH + 12 and source_line.split(" | ", 1)[1].startswith(
        "..."
    )
    assert carets.endswith("^") and source_line[len(carets) - 1] == "+"
    assert source_line.endswith("+ 2.0[s]")


def test_statement_start_is_described_as_a_statement():
    ((code, _, _, message),) = errors(
        "MODULE m\nCOMPONENT C\n LOOP l PERIOD 1[s]\n  ) \n END\nEND\n"
    )
    assert code == "E0001" and "expected a statement or 'END'" in message


def test_first_mistake_in_the_file_is_reported():
    """A keyword used as a name early in the file is reported, not a later syntax error."""
    found = errors("MODULE m\nCONST END: F32 = 1.0\nCONST B: = 2\n")
    assert [(code, line) for code, line, _, _ in found] == [("E0001", 2)]


def test_empty_file_points_at_its_start():
    ((code, line, col, _),) = errors("")
    assert (code, line, col) == ("E0001", 1, 1)


def test_a_huge_name_is_elided_in_the_text_but_whole_in_json():
    from aerolang.diagnostics import MAX_MESSAGE_WIDTH, render_json, render_text

    result = check("MODULE m\nCONST A: F32@" + "k" * 100_000 + " = 0\n")
    (d,) = result.diagnostics.items
    header = render_text(d, result.source).splitlines()[0]
    assert d.code == "E0107" and len(header) < MAX_MESSAGE_WIDTH + 60 and " ... " in header
    assert len(render_json([d], result.source)) > 100_000


def _loop_body(line: str) -> str:
    return f"MODULE m\nCOMPONENT C\n  INPUT x: F32\n  OUTPUT y: F32 = 0\n  LOOP l PERIOD 1[s]\n    {line}\n  END\nEND\n"


def test_expected_tokens_are_those_the_parser_could_take_here():
    """LALR(1) merges states: the state after `1.0` also lists ')' and ',' (an IF condition never
    takes them); the message names only what could follow, and says that the line may end."""
    ((code, line, col, message),) = errors(_loop_body("IF x > 1.0 THEN"))
    assert (code, line, col) == ("E0001", 6, 16)
    assert message.endswith("expected an operator, '[' or the end of the line")


def test_a_misplaced_keyword_is_named_at_its_place():
    result = check(_loop_body("ELSE"))
    (d,) = result.diagnostics.items
    assert (d.code, d.span.line, d.span.col, d.message) == (
        "E0001",
        6,
        5,
        "'ELSE' cannot stand here",
    )
    assert any("IF a ... ELSE ... END" in n.message for n in d.notes)


def test_a_statement_outside_a_loop_says_where_statements_go():
    result = check("MODULE m\nCOMPONENT C\n  LET y = 1\nEND\n")
    (d,) = result.diagnostics.items
    assert (
        d.code == "E0001"
        and "expected a member (PARAM, INPUT, OUTPUT, STATE, INSTANCE, PROC or LOOP)" in d.message
    )
    assert any("statements belong in a LOOP or a PROC" in n.message for n in d.notes)
