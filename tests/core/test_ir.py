"""The typed IR of every example: golden text, verifier invariants, and lowering details."""

from fractions import Fraction
from pathlib import Path

import pytest
from aerolang.ir import nodes
from aerolang.ir.printer import print_module
from aerolang.ir.types import Float, Int
from aerolang.ir.verify import verify_module

from aerolang.compiler import compile_source

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.aero"))


def compile_ok(path_or_text) -> nodes.Module:
    if isinstance(path_or_text, Path):
        data, name = path_or_text.read_bytes(), str(path_or_text.relative_to(ROOT))
    else:
        data, name = path_or_text.encode(), "t.aero"
    result = compile_source(data, name)
    assert result.ok, [(d.code, d.message) for d in result.diagnostics.items]
    return result.module


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_ir_is_golden_and_verifies(path, golden):
    module = compile_ok(path)
    verify_module(module)
    golden.check(Path(__file__).parent / "golden_ir" / f"{path.stem}.ir", print_module(module))


def test_first_program_of_language_md():
    module = compile_ok(ROOT / "examples" / "pitch.aero")
    (comp,) = module.components
    assert comp.base_tick_seconds == Fraction(1, 100)
    (loop,) = comp.loops
    assert loop.period.value == 10 and str(loop.period.type.unit) == "0.001*s"
    (inst,) = module.instances
    assert inst.args[0][0] == "KP" and inst.args[0][1].value == Fraction(5, 2)


def loop_body(src: str) -> tuple:
    module = compile_ok(src)
    verify_module(module)
    return module.components[0].loops[0].body.body


def test_literal_precision_follows_context():
    body = loop_body(
        "MODULE m\nCOMPONENT C\n OUTPUT y: F64@m = 0\n LOOP l PERIOD 1[s]\n  y = y * 2.0 + 0\n END\nEND\n"
    )
    mul = body[0]
    assert mul.right == nodes.Const(2, Float(64))
    add = body[1]
    assert add.right.type == Float(64, mul.dest.type.unit)  # the zero took the unit m


def test_let_without_context_is_f32_or_i32():
    body = loop_body(
        "MODULE m\nCOMPONENT C\n LOOP l PERIOD 1[s]\n  LET k = 0.5\n  LET n = 3\n END\nEND\n"
    )
    assert [d.local.type for d in body] == [Float(32), Int()]


def test_period_inside_loop_is_in_the_written_unit():
    body = loop_body(
        "MODULE m\nCOMPONENT C\n OUTPUT t: F32@ms = 0\n LOOP l PERIOD 10[ms]\n  t = PERIOD\n END\nEND\n"
    )
    assert body[0].value.value == 10


def test_generic_proc_instantiates_units_per_call():
    src = """MODULE m
COMPONENT C
  INPUT a: F32@ft
  INPUT w: F32@rad/s
  OUTPUT x: F32@ft = 0
  OUTPUT y: F32@rad/s = 0
  PROC sat<u>(v: F32@u, lim: F32@u) -> F32@u
    RETURN clamp(v, -lim, lim)
  END
  LOOP l PERIOD 1[s]
    x = sat(a, 3[ft])
    y = sat(w, 1[rad/s])
  END
END
"""
    body = loop_body(src)
    calls = [i for i in body if isinstance(i, nodes.ProcCall)]
    assert [str(c.dest.type) for c in calls] == ["F32@0.3048*m", "F32@1/s"]


def test_rational_power_expands_to_sqrt():
    body = loop_body(
        "MODULE m\nCOMPONENT C\n INPUT a: F32@m^2\n OUTPUT r: F32@m^3 = 0\n LOOP l PERIOD 1[s]\n"
        "  r = a ^ (3/2)\n END\nEND\n"
    )
    assert [type(i).__name__ for i in body] == ["Call", "BinOp", "BinOp", "Copy"]
    assert body[0].func == "sqrt"


def test_rate_groups_order_and_base_tick():
    src = """MODULE m
COMPONENT C
  LOOP slow PERIOD 50[ms]
  END
  LOOP fast PERIOD 0.01[s]
  END
  LOOP mid PERIOD 20[ms]
  END
  LOOP fast2 PERIOD 10[ms]
  END
END
"""
    comp = compile_ok(src).components[0]
    assert [(loop.name, loop.every) for loop in comp.loops] == [
        ("fast", 1),
        ("fast2", 1),
        ("mid", 2),
        ("slow", 5),
    ]
    assert comp.base_tick_seconds == comp.loops[0].period_seconds


def test_logical_operators_short_circuit():
    body = loop_body(
        "MODULE m\nCOMPONENT C\n INPUT i: I32\n STATE p: POOL<F32, 4>\n OUTPUT b: BOOL = FALSE\n"
        " LOOP l PERIOD 1[s]\n  b = i < 4 AND p[i] > 0.0\n END\nEND\n"
    )
    logical = body[1]
    assert isinstance(logical, nodes.Logical)
    assert any(isinstance(i, nodes.Load) for i in logical.right_block.body)


def test_verifier_rejects_broken_ir():
    import dataclasses

    from aerolang.ir.verify import VerifyError

    module = compile_ok(ROOT / "examples" / "pitch.aero")
    comp = module.components[0]
    loop = comp.loops[0]
    first, *rest = loop.body.body
    broken_loop = dataclasses.replace(
        loop, body=nodes.Block(tuple(rest) + (first,))
    )  # a use before its definition
    broken = dataclasses.replace(
        module, components=(dataclasses.replace(comp, loops=(broken_loop,)),)
    )
    with pytest.raises(VerifyError):
        verify_module(broken)
