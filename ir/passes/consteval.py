"""Constant evaluation: run a straight-line IR block whose operands are constants.

Arithmetic is exact (rationals) wherever it can be, so `CONST C: F32 = 0.1 + 0.2` is rounded to
binary32 once, at the end; functions without exact results (sin, sqrt, ...) are computed in
binary64 by the portable implementations, like the generated code does.
"""

import math
from fractions import Fraction

from aerolang.ir import nodes
from aerolang.ir.semantics import float_div, i32_arith, i32_from_float, wrap_i32
from aerolang.ir.types import Bool, Enum, Float, Int


class NotConstant(Exception):
    pass


def evaluate_block(
    block: list[nodes.Instr], result: nodes.Operand, consts: dict[str, nodes.Const]
) -> nodes.Const:
    values: dict[int, object] = {}

    def val(op: nodes.Operand):
        match op:
            case nodes.Const(value=v):
                return v
            case nodes.Temp(id=i):
                return values[i]
            case nodes.ConstRef(name=name):
                return consts[name].value
        raise NotConstant("it reads a variable")

    for instr in block:
        match instr:
            case nodes.BinOp(dest=d, op=op, left=a, right=b):
                values[d.id] = _binop(op, val(a), val(b), d.type, a.type)
            case nodes.UnOp(dest=d, op=op, operand=a):
                x = val(a)
                values[d.id] = (
                    (not x) if op == "not" else (wrap_i32(-x) if isinstance(d.type, Int) else -x)
                )
            case nodes.Convert(dest=d, operand=a, factor=f):
                x = val(a)
                exact = f.rational
                values[d.id] = (
                    x * exact
                    if exact is not None and isinstance(x, Fraction)
                    else float(x) * f.value()
                )
            case nodes.Cast(dest=d, operand=a):
                x = val(a)
                values[d.id] = (
                    i32_from_float(float(x))
                    if isinstance(d.type, Int)
                    else (Fraction(x) if isinstance(x, int) else x)
                )
            case nodes.Call(dest=d, func=func, args=args):
                values[d.id] = _call(func, [val(a) for a in args])
            case _:
                raise NotConstant(f"{type(instr).__name__.lower()} is not allowed in a constant")
    value = val(result)
    if isinstance(result.type, Float) and not isinstance(value, Fraction):
        value = Fraction(value) if math.isfinite(value) else value
    assert isinstance(result.type, (Float, Int, Bool, Enum))  # a constant is a scalar
    return nodes.Const(value, result.type)


def _binop(op, x, y, dest_type, operand_type):
    if isinstance(operand_type, Int) and op in ("add", "sub", "mul", "div", "mod"):
        return i32_arith(op, x, y)
    match op:
        case "add":
            return x + y
        case "sub":
            return x - y
        case "mul":
            return x * y
        case "div":
            return x / y if y != 0 else float_div(float(x), 0.0)
        case "lt":
            return x < y
        case "le":
            return x <= y
        case "gt":
            return x > y
        case "ge":
            return x >= y
        case "eq":
            return x == y
        case "ne":
            return x != y
    raise NotConstant(op)


def _call(func: str, args: list):
    match func:
        case "min":
            return min(args)
        case "max":
            return max(args)
        case "clamp":
            return min(max(args[0], args[1]), args[2])
        case "abs":
            return abs(args[0])  # a float NaN stays NaN, inf becomes +inf
        case "floor":
            x = args[0]
            return x if isinstance(x, float) and not math.isfinite(x) else Fraction(math.floor(x))
        case "is_nan":
            return isinstance(args[0], float) and math.isnan(args[0])
        case "is_finite":
            return not isinstance(args[0], float) or math.isfinite(args[0])
        case "sqrt":
            x = args[0]
            if isinstance(x, Fraction) and x >= 0:
                n, d = math.isqrt(x.numerator), math.isqrt(x.denominator)
                if n * n == x.numerator and d * d == x.denominator:
                    return Fraction(n, d)
            return math.sqrt(float(x)) if x >= 0 else math.nan
    from aerolang.ir.semantics import portable_function

    return portable_function(func)(*[float(a) for a in args])
