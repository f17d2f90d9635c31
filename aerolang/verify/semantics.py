"""Section 8 in SMT-LIB terms (through Z3's term API): every IR operation as the solver must see it.

Each function mirrors the reference interpreter (ir/interpreter.py, ir/semantics.py) operation for
operation, so a proof is about the bits the generated code computes: binary32/binary64 with
round-to-nearest-even after every operation (SMT-LIB FloatingPoint), no fused multiply-add, I32 as
32-bit vectors that wrap, floor division and floor modulo with x / 0 == x % 0 == 0, min/max/clamp
with the language's NaN behaviour, and I32(x) truncating, saturating and mapping NaN to 0. The
portable functions are uninterpreted functions (the same argument gives the same result, as the
deterministic implementations do) constrained by range facts that hold for every argument
(docs/verification.md lists them and tests/verify checks them against the implementation).
"""

import math
import struct
from fractions import Fraction

import z3

from aerolang.ir import nodes
from aerolang.ir.floats import round_binary32
from aerolang.ir.types import Bool, Float, Int, Pool, Type

RNE = z3.RNE()
I32_SORT = z3.BitVecSort(32)
FLOAT_SORTS = {32: z3.Float32(), 64: z3.Float64()}


class Unsupported(Exception):
    """A construct the encoding does not cover; every clause it touches is W0501 with this reason."""


def conj(*terms) -> z3.BoolRef:
    """AND of any number of terms, printed as SMT-LIB allows (`and` takes two or more)."""
    terms = [t for t in terms if not z3.is_true(t)]
    if not terms:
        return z3.BoolVal(True)
    return terms[0] if len(terms) == 1 else z3.And(*terms)


def disj(*terms) -> z3.BoolRef:
    terms = [t for t in terms if not z3.is_false(t)]
    if not terms:
        return z3.BoolVal(False)
    return terms[0] if len(terms) == 1 else z3.Or(*terms)


def sort_of(t: Type) -> z3.SortRef:
    if isinstance(t, Float):
        return FLOAT_SORTS[t.bits]
    if isinstance(t, Int):
        return I32_SORT
    if isinstance(t, Bool):
        return z3.BoolSort()
    if isinstance(t, Pool):
        return z3.ArraySort(I32_SORT, sort_of(t.element))
    raise Unsupported(f"values of type {t}")


def float_value(x: float, bits: int) -> z3.ExprRef:
    """The binary32/binary64 value x (already of that precision) as an exact FP literal."""
    sort = FLOAT_SORTS[bits]
    if math.isnan(x):
        return z3.fpNaN(sort)
    if bits == 32:
        raw = struct.unpack("<I", struct.pack("<f", x))[0]
        return z3.fpBVToFP(z3.BitVecVal(raw, 32), sort)
    raw = struct.unpack("<Q", struct.pack("<d", x))[0]
    return z3.fpBVToFP(z3.BitVecVal(raw, 64), sort)


def constant(value: Fraction | int | bool | float, t: Type) -> z3.ExprRef:
    """A constant of the IR, rounded once to its precision (as the backends round it)."""
    if isinstance(t, Bool):
        return z3.BoolVal(bool(value))
    if isinstance(t, Int):
        return z3.BitVecVal(int(value), 32)
    if isinstance(t, Float):
        if isinstance(value, float):
            x = value
        else:
            x = round_binary32(Fraction(value)) if t.bits == 32 else float(Fraction(value))
        return float_value(x, t.bits)
    raise Unsupported(f"constants of type {t}")


def zero(t: Type) -> z3.ExprRef:
    if isinstance(t, Pool):
        return z3.K(I32_SORT, zero(t.element))
    return constant(0, t)


_FP_COMPARE = {
    "lt": z3.fpLT,
    "le": z3.fpLEQ,
    "gt": z3.fpGT,
    "ge": z3.fpGEQ,
    "eq": z3.fpEQ,
}
_BV_COMPARE = {
    "lt": lambda a, b: a < b,
    "le": lambda a, b: a <= b,
    "gt": lambda a, b: a > b,
    "ge": lambda a, b: a >= b,
    "eq": lambda a, b: a == b,
    "ne": lambda a, b: a != b,
}


def binop(op: str, a: z3.ExprRef, b: z3.ExprRef, operand_type: Type) -> z3.ExprRef:
    if isinstance(operand_type, Bool):
        return {"eq": lambda: a == b, "ne": lambda: a != b}[op]()
    if isinstance(operand_type, Int):
        if op in _BV_COMPARE:
            return _BV_COMPARE[op](a, b)
        return i32_arith(op, a, b)
    if op == "ne":
        return z3.Not(z3.fpEQ(a, b))
    if op in _FP_COMPARE:
        return _FP_COMPARE[op](a, b)
    return {"add": z3.fpAdd, "sub": z3.fpSub, "mul": z3.fpMul, "div": z3.fpDiv}[op](RNE, a, b)


def i32_arith(op: str, a, b):
    zero32 = z3.BitVecVal(0, 32)
    match op:
        case "add":
            return a + b
        case "sub":
            return a - b
        case "mul":
            return a * b
        case "div":  # floor division; x / 0 == 0
            q, r = a / b, z3.SRem(a, b)  # z3's `/` on bit-vectors is bvsdiv (toward zero)
            adjust = z3.And(r != 0, (r < 0) != (b < 0))
            return z3.If(b == 0, zero32, z3.If(adjust, q - 1, q))
        case "mod":  # floor modulo: bvsmod has the sign of the divisor; x % 0 == 0
            return z3.If(b == 0, zero32, a % b)  # z3 spells bvsmod `%`
    raise Unsupported(f"I32 operation {op}")


def negate(a, t: Type):
    return -a if isinstance(t, Int) else z3.fpNeg(a)


def cast(x, source: Type, dest: Type):
    if isinstance(dest, Int):
        if isinstance(source, Int):
            return x
        wide = z3.fpFPToFP(RNE, x, FLOAT_SORTS[64]) if source.bits == 32 else x
        top, bottom = float_value(2147483647.0, 64), float_value(-2147483648.0, 64)
        return z3.If(
            z3.fpIsNaN(x),
            z3.BitVecVal(0, 32),
            z3.If(
                z3.fpGEQ(wide, top),
                z3.BitVecVal(2**31 - 1, 32),
                z3.If(
                    z3.fpLEQ(wide, bottom),
                    z3.BitVecVal(-(2**31), 32),
                    z3.fpToSBV(z3.RTZ(), wide, I32_SORT),
                ),
            ),
        )
    if isinstance(source, Int):
        return z3.fpSignedToFP(RNE, x, FLOAT_SORTS[dest.bits])
    if source.bits == dest.bits:
        return x
    return z3.fpFPToFP(RNE, x, FLOAT_SORTS[dest.bits])


def convert(x, factor, t: Float):
    return x if factor.is_one else z3.fpMul(RNE, x, float_value(factor.rounded(t.bits), t.bits))


def _less(a, b, t: Type):
    return (a < b) if isinstance(t, Int) else z3.fpLT(a, b)


def minimum(a, b, t: Type):
    return z3.If(_less(b, a, t), b, a)  # `b if b < a else a`: min(NaN, b) is NaN, min(a, NaN) is a


def maximum(a, b, t: Type):
    return z3.If(_less(a, b, t), b, a)  # `b if b > a else a`


# The portable functions (ir/portable_math.py): what holds of every result, whatever the argument.
# A bound is [lo, hi] for results that are not NaN; tests/verify/test_semantics.py checks each
# against the implementation on special values and random arguments of both precisions.
FUNCTION_RANGES: dict[str, tuple[float, float]] = {
    # |sin| <= 1 exactly, widened by far more than the < 1 ulp measured (docs/portable-math.md)
    "sin": (-1.000001, 1.000001),
    "cos": (-1.000001, 1.000001),
    "atan": (-1.5708, 1.5708),
    "asin": (-1.5708, 1.5708),
    "acos": (0.0, 3.1416),
    "atan2": (-3.1416, 3.1416),
    "exp": (0.0, math.inf),
    "hypot": (0.0, math.inf),
}


class Functions:
    """One uninterpreted function per portable function and precision, with its range facts."""

    def __init__(self):
        self.declared: dict[tuple[str, int], z3.FuncDeclRef] = {}
        self.facts: list[z3.BoolRef] = []

    def apply(self, name: str, args: list, bits: int):
        sort = FLOAT_SORTS[bits]
        key = (name, bits)
        if key not in self.declared:
            self.declared[key] = z3.Function(f"aero_{name}_f{bits}", *([sort] * len(args)), sort)
        result = self.declared[key](*args)
        if name in FUNCTION_RANGES:
            lo, hi = FUNCTION_RANGES[name]
            inside = [z3.fpGEQ(result, float_value(lo, bits))]
            if hi != math.inf:
                inside.append(z3.fpLEQ(result, float_value(hi, bits)))
            self.facts.append(z3.Or(z3.fpIsNaN(result), conj(*inside)))
        return result


def builtin(func: str, args: list, types: list[Type], functions: Functions):
    x, t = args[0], types[0]
    match func:
        case "min":
            return minimum(x, args[1], t)
        case "max":
            return maximum(x, args[1], t)
        case "clamp":
            return minimum(maximum(x, args[1], t), args[2], t)
        case "is_nan":
            return z3.fpIsNaN(x)
        case "is_finite":
            return z3.Not(z3.Or(z3.fpIsNaN(x), z3.fpIsInf(x)))
        case "abs":
            return z3.If(x < 0, -x, x) if isinstance(t, Int) else z3.fpAbs(x)
        case "floor":
            return z3.fpRoundToIntegral(z3.RTN(), x)
        case "sqrt":
            return z3.fpSqrt(RNE, x)
        case "len":
            return z3.BitVecVal(t.size, 32)
    if func in ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "log", "hypot"):
        return functions.apply(func, args, t.bits)
    raise Unsupported(f"the function {func}")


def operand_type(op: nodes.Operand) -> Type:
    return op.type
