"""Where a compile-time constant must stand, a PARAM, INPUT or STATE is E0206 (E0302 in a LOOP
period) saying a constant is needed, never "undefined name"."""

from aerolang.compiler import compile_source


def _errors(text: str):
    result = compile_source(text.encode(), "t.aero")
    return [(d.code, d.span.line, d.span.col, d.message) for d in result.diagnostics.items]


def test_period_that_is_a_param_is_E0302_saying_a_constant_is_needed():
    text = "MODULE t\nCOMPONENT C\n  PARAM T: F32@s = 0.01[s]\n  LOOP l PERIOD T\n  END\nEND\n"
    ((code, line, col, message),) = _errors(text)
    assert (code, line, col) == ("E0302", 4, 17)
    assert "'T' is a PARAM" in message and "must be a constant" in message


def test_initial_values_and_defaults_that_read_fields_are_E0206():
    text = (
        "MODULE t\nCOMPONENT Sub\n  PARAM G: F32 = 1\nEND\nCOMPONENT C\n  PARAM K: F32 = 2\n"
        "  PARAM J: F32 = K\n  INPUT u: F32\n  STATE x: F32 = u\n  OUTPUT y: F32 = K\n"
        "  INSTANCE s: Sub()\n  STATE z: F32 = s.G\nEND\n"
    )
    assert [e[:3] for e in _errors(text)] == [
        ("E0206", 7, 18),
        ("E0206", 9, 18),
        ("E0206", 10, 19),
        ("E0206", 12, 18),
    ]


def test_an_undefined_name_in_a_constant_is_still_E0200():
    text = "MODULE t\nCOMPONENT C\n  STATE x: F32 = nothing\nEND\n"
    assert [e[:3] for e in _errors(text)] == [("E0200", 3, 18)]
