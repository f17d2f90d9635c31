"""Compile-time evaluation of an instruction whose operands are all constants, with exactly the
run-time semantics (IEEE binary32/binary64 with one rounding per operation, wrapping I32, floor
division, the contract's min/max/clamp), so folding never changes a result bit.

Folding keeps constant subexpressions out of the C: gcc would fold them too, but cppcheck's
value-flow reports a call such as `sqrt(-0.999)` (always NaN in AeroLang) as an invalid
argument. Binary32 results are computed in binary64 and rounded once: exact for + - * / and
sqrt, whose binary64 result rounds to the same binary32 as the exact one (53 >= 2 * 24 + 2).
The transcendental functions are never folded (they stay calls of the portable library).
"""

import math

from aerolang.ir import nodes
from aerolang.ir.floats import to_binary32
from aerolang.ir.semantics import float_div, floor_div_i32, floor_mod_i32, wrap_i32
from aerolang.ir.types import Bool, Float, Int

Value = float | int | bool


def evaluate(instr: nodes.Instr, values: list[Value]) -> Value | None:
    """The result of `instr` given its operands' run-time values, or None if not folded."""
    match instr:
        case nodes.BinOp(op=op, left=left, dest=dest):
            return _binop(op, left.type, dest.type, *values)
        case nodes.UnOp(op="not"):
            return not values[0]
        case nodes.UnOp(op="neg", dest=dest):
            x = values[0]
            return wrap_i32(-x) if isinstance(dest.type, Int) and isinstance(x, int) else -x
        case nodes.Call(func=func, dest=dest, args=args):
            return _call(func, args[0].type, dest.type, values)
    return None


def _round(x: float, t) -> float:
    return to_binary32(x) if isinstance(t, Float) and t.bits == 32 else x


def _binop(op: str, t, result_type, a, b) -> Value | None:
    compare = {"lt": a < b, "le": a <= b, "gt": a > b, "ge": a >= b, "eq": a == b, "ne": a != b}
    if op in compare:
        return compare[op]
    if isinstance(t, Int):
        return {
            "add": lambda: wrap_i32(a + b),
            "sub": lambda: wrap_i32(a - b),
            "mul": lambda: wrap_i32(a * b),
            "div": lambda: floor_div_i32(a, b),
            "mod": lambda: floor_mod_i32(a, b),
        }[op]()
    if isinstance(t, Bool) or op not in ("add", "sub", "mul", "div"):
        return None
    exact = {
        "add": lambda: a + b,
        "sub": lambda: a - b,
        "mul": lambda: a * b,
        "div": lambda: float_div(a, b),
    }
    try:
        return _round(exact[op](), result_type)
    except OverflowError:  # binary64 overflow: IEEE gives an infinity
        return None


def _call(func: str, t, result_type, values: list[Value]) -> Value | None:
    x = values[0]
    if func == "sqrt" and isinstance(t, Float):
        return math.nan if x < 0 else _round(math.sqrt(x), result_type) if x == x else x
    if func == "abs":
        return wrap_i32(abs(x)) if isinstance(t, Int) and isinstance(x, int) else math.fabs(x)
    if func == "floor" and isinstance(t, Float):
        return x if x == 0 or not math.isfinite(x) else float(math.floor(x))
    if func == "min":
        return values[1] if values[1] < x else x
    if func == "max":
        return values[1] if values[1] > x else x
    if func == "clamp":
        low = values[1] if values[1] > x else x
        return values[2] if values[2] < low else low
    if func == "is_nan":
        return x != x
    if func == "is_finite":
        return math.isfinite(x)
    return None
