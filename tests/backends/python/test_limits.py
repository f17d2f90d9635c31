"""Nesting the language allows (docs/language.md, "Programs": at least 256 levels) against Python's
own limits: 200 nested brackets in an expression, 100 levels of indentation."""

import re

from aerolang.backends.python.emit import emit_module
from hypothesis import given
from hypothesis import strategies as st
from pybackend_support import import_file

from aerolang.compiler import compile_source, run_with_deep_stack


def _generate(text: str, tmp_path):
    result = run_with_deep_stack(compile_source, text.encode(), "deep.aero", "py")
    assert result.ok, [d.message for d in result.diagnostics.sorted()]
    return run_with_deep_stack(emit_module, result.module, tmp_path, False)


def test_an_expression_256_deep_is_cut_into_statements(tmp_path):
    expr = "x"
    for _ in range(256):
        expr = f"(1.0 - {expr})"
    text = f"MODULE deep\nCOMPONENT E\n  INPUT x: F64\n  OUTPUT y: F64 = 0\n  LOOP l PERIOD 1[s]\n    y = {expr}\n  END\nEND\n"
    (path,) = _generate(text, tmp_path)
    e = import_file(path).E()
    e.x = 0.25
    e.step()
    assert e.y == 0.25  # an even number of (1 - x)


def test_a_long_flat_chain_is_one_expression(tmp_path):
    """2,000 terms, as deep as a chain may be: folded into one expression (no brackets to count)."""
    text = (
        "MODULE chain\nCOMPONENT S\n  INPUT x: F64\n  OUTPUT y: F64 = 0\n  LOOP l PERIOD 1[s]\n"
        f"    y = {' + '.join(['x'] * 2000)}\n  END\nEND\n"
    )
    (path,) = _generate(text, tmp_path)
    assert re.search(r"\b_t\d", path.read_text()) is None  # no temporaries
    s = import_file(path).S()
    s.x = 0.5
    s.step()
    assert s.y == 1000.0


@given(
    st.recursive(
        st.sampled_from(["x", "1.0"]),
        lambda inner: st.one_of(
            st.builds("({} + {})".format, inner, inner),
            st.builds("f[{}]".format, inner),
            st.builds("{} * {}".format, inner, inner),
        ),
        max_leaves=60,
    ),
    st.integers(1, 45),
)
def test_bracket_depth_by_innermost_pairs_is_the_depth(text, limit):
    from aerolang.backends.python.body import _nests_below

    depth = deepest = 0
    for ch in text:
        depth += ch in "(["
        depth -= ch in ")]"
        deepest = max(deepest, depth)
    assert _nests_below(text, limit) == (deepest < limit)


def _nested_ifs(depth: int) -> str:
    lines = ["MODULE deep", "COMPONENT D", "  STATE s: I32 = 0", "  LOOP l PERIOD 1[s]"]
    lines += ["  " * (i + 2) + f"IF s < {i + 1}" for i in range(depth)]
    lines.append("  " * (depth + 2) + "s = s + 1")
    lines += ["  " * (i + 2) + "END" for i in reversed(range(depth))]
    return "\n".join(lines + ["  END", "END"]) + "\n"


def test_blocks_nested_as_deep_as_python_can_indent(tmp_path):
    (path,) = _generate(_nested_ifs(96), tmp_path)
    d = import_file(path).D()
    d.step()
    d.step()
    assert d.s == 1  # s < 1 holds once


def test_deeper_blocks_are_a_clear_error():
    result = run_with_deep_stack(compile_source, _nested_ifs(97).encode(), "deep.aero", "py")
    (d,) = result.diagnostics.items
    assert d.code == "E0400" and "nest blocks 97 deep (at most 96" in d.message
