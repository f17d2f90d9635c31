"""The SMT semantics (aerolang/verify/semantics.py) against the reference semantics (ir/semantics.py), operation by
operation on random and special operands; the range facts of the portable functions against the
implementations; and the interval analysis against concrete runs."""

import math
import random
import struct

import pytest
import z3
from aerolang.ir import interpreter, nodes, portable_math, semantics
from aerolang.ir.ops import Builtin, Op
from aerolang.ir.types import F32, F64, I32

from aerolang.verify import semantics as sem
from aerolang.verify.engine import _python_value

SPECIAL = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    3.0,
    1e-45,
    -1e-45,
    3.4e38,
    -3.4e38,
    math.inf,
    -math.inf,
    math.nan,
]
INTS = [0, 1, -1, 7, -7, 2**31 - 1, -(2**31), 12345, -98765]


def f32(x: float) -> float:
    return struct.unpack("<f", struct.pack("<f", x))[0]


def floats(rng: random.Random, n: int, bits: int) -> list[float]:
    out = [f32(x) if bits == 32 and math.isfinite(x) else x for x in SPECIAL]
    for _ in range(n):
        x = rng.choice([rng.uniform(-10, 10), rng.uniform(-1e30, 1e30), rng.uniform(-1e-30, 1e-30)])
        out.append(f32(x) if bits == 32 else x)
    return out


class _Model:
    def eval(self, term, model_completion=True):
        return z3.simplify(term)


def smt(term, t):
    return _python_value(_Model(), term, t)


def same(a, b) -> bool:
    if isinstance(a, float) and math.isnan(a):
        return isinstance(b, float) and math.isnan(b)
    if isinstance(a, float):
        return a == b and math.copysign(1, a) == math.copysign(1, b)
    return a == b


@pytest.mark.parametrize("t", [F32, F64], ids=["F32", "F64"])
@pytest.mark.parametrize("op", ["add", "sub", "mul", "div", "lt", "le", "gt", "ge", "eq", "ne"])
def test_float_operations_match_the_interpreter(op, t):
    rng = random.Random(f"{op}{t}")
    values = floats(rng, 12, t.bits)
    for x in values:
        for y in rng.sample(values, 8):
            want = semantics.binary(Op(op), x, y, t)
            got_term = sem.binop(op, sem.constant(x, t), sem.constant(y, t), t)
            got = z3.is_true(z3.simplify(got_term)) if isinstance(want, bool) else smt(got_term, t)
            assert same(want, got), (op, x, y, want, got)


@pytest.mark.parametrize("op", ["add", "sub", "mul", "div", "mod", "lt", "ge", "eq"])
def test_i32_operations_match_the_interpreter(op):
    for x in INTS:
        for y in INTS:
            want = semantics.binary(Op(op), x, y, I32)
            term = sem.binop(op, z3.BitVecVal(x, 32), z3.BitVecVal(y, 32), I32)
            got = z3.is_true(z3.simplify(term)) if isinstance(want, bool) else smt(term, I32)
            assert want == got, (op, x, y)


@pytest.mark.parametrize(
    "func", ["min", "max", "clamp", "abs", "floor", "sqrt", "is_nan", "is_finite"]
)
def test_builtins_match_the_interpreter(func):
    rng = random.Random(func)
    values = floats(rng, 10, 32)
    arity = {"min": 2, "max": 2, "clamp": 3}.get(func, 1)
    for _ in range(200):
        args = [rng.choice(values) for _ in range(arity)]
        want = semantics.call(Builtin(func), args, F32)
        term = sem.builtin(
            func, [sem.constant(a, F32) for a in args], [F32] * arity, sem.Functions()
        )
        got = z3.is_true(z3.simplify(term)) if isinstance(want, bool) else smt(term, F32)
        assert same(want, got), (func, args, want, got)


def test_casts_match_the_interpreter():
    for x in floats(random.Random(3), 30, 32) + [2147483520.0, 2147483648.0, -2147483648.0, 2.9e9]:
        want = semantics.cast(x, F32, I32)
        assert smt(sem.cast(sem.constant(x, F32), F32, I32), I32) == want, x
        assert same(semantics.cast(x, F64, F32), smt(sem.cast(sem.constant(x, F64), F64, F32), F32))
    for i in INTS:
        assert same(semantics.cast(i, I32, F32), smt(sem.cast(z3.BitVecVal(i, 32), I32, F32), F32))


@pytest.mark.parametrize("name", sorted(sem.FUNCTION_RANGES))
def test_range_facts_hold_of_the_portable_functions(name):
    lo, hi = sem.FUNCTION_RANGES[name]
    rng = random.Random(name)
    arity = 2 if name in ("atan2", "hypot") else 1
    for suffix, bits in (("", 64), ("f", 32)):
        fn = getattr(portable_math, name + suffix)
        values = floats(rng, 400, bits)
        for _ in range(1500):
            args = [rng.choice(values) for _ in range(arity)]
            r = fn(*args)
            assert math.isnan(r) or lo <= r <= hi, (name + suffix, args, r)


def test_interval_analysis_contains_every_concrete_run():
    from aerolang.compiler import compile_source
    from aerolang.verify.encode import Model
    from aerolang.verify.engine import Engine
    from aerolang.verify.intervals import Analysis, F, Ints
    from aerolang.verify.run import make_limits

    source = """MODULE ai
COMPONENT C
  INPUT u: F32
  INPUT k: I32
  OUTPUT y: F32 = 0
  STATE n: I32 = 0
  STATE m: I32 = 0
  OUTPUT s: F32 = 0
  REQUIRE abs(u) <= 4.0
  LOOP l PERIOD 10[ms]
    n = (n + 1) % 8
    IF k > 3 AND k < 9
      m = k
    END
    s = clamp(u * 2.0, -1.0, 1.0)
    y = y + 0.5 * (u - y)
  END
END
"""
    module = compile_source(source.encode(), "ai.aero").module
    model = Model(module, "C", {})
    ranges = Analysis(model).run(sorted(Engine(model, make_limits(10)).constants()))
    assert ranges[("n",)] == Ints(0, 7)
    assert ranges[("m",)] == Ints(0, 8)
    assert ranges[("s",)].lo >= -1.0 and ranges[("s",)].hi <= 1.0 and not ranges[("s",)].nan
    interp = interpreter.Interpreter(module)
    rng = random.Random(5)
    inst = interp.instantiate("C")
    for _ in range(2000):
        interp.write(inst, "u", rng.uniform(-4, 4))
        interp.write(inst, "k", rng.randint(-20, 20))
        interp.step(inst)
        for name, value in inst.fields.items():
            if (name,) in ranges:
                r = ranges[(name,)]
                if isinstance(r, F):
                    assert (math.isnan(value) and r.nan) or r.lo <= value <= r.hi, (name, value, r)
                elif isinstance(r, Ints):
                    assert r.lo <= value <= r.hi, (name, value, r)


def test_constants_are_rounded_once_as_the_backends_round_them():
    from fractions import Fraction

    c = nodes.Const(Fraction(1, 10), F32)
    assert smt(sem.constant(c.value, F32), F32) == f32(0.1)
