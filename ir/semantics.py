"""What every IR operation computes: the one definition (docs/language.md, "Types and literals",
"Built-in functions" and "Execution model").

`+` on F32 is `binary(Op.ADD, x, y, F32)` below: IEEE binary32 addition with one rounding to
nearest, computed here in binary64 and rounded once (correctly rounded for + - * / and sqrt,
because binary64 has more than 2*24+2 significand bits). Every engine takes its meaning from
this module:

- constant evaluation (ir/consteval.py: CONSTs, PARAM defaults, initial values, periods, POOL
  sizes, FOR bounds) calls it with `exact=True`: float arithmetic on exact rationals, rounded
  once to the declared precision at the end (`round_to`), I32 arithmetic wrapping as at run time;
- the reference interpreter (ir/interpreter.py) and the C backend's folding of constant
  operands call it with `exact=False`: run-time values (an F32 is a Python float holding a
  binary32 value, an F64 a float, an I32 an int in range, a BOOL a bool);
- the generated Python and C spell the same rules (backends/python/runtime.py and
  runtime_c/aero_rt.h), tested against these functions.

Exact arithmetic is bounded: a rational whose numerator and denominator together need more than
MAX_EXACT_BITS bits (`1.0000001 ^ 100000000`, `2.0 ^ 2147483647`, `ft^1000000 TO m^1000000`) goes
on as a decimal floating-point number of WIDE_DIGITS significant digits and an unbounded
exponent, each operation correctly rounded to those digits; the final value is rounded once to
the declared precision (an infinity or a zero when far outside its range). So a constant costs
microseconds per operation whatever it computes, and its result is within a few units of the
100th digit of the exact one before the one rounding to binary32/binary64.
"""

import bisect
import math
from collections.abc import Callable
from decimal import MAX_EMAX, MIN_EMIN, ROUND_FLOOR, ROUND_HALF_EVEN, Context, Decimal
from fractions import Fraction
from functools import lru_cache
from math import isqrt

from aerolang.ir import nodes, portable_math
from aerolang.ir.floats import round_binary32, round_binary64, to_binary32
from aerolang.ir.magnitude import Magnitude
from aerolang.ir.numbers import MAX_EXACT_BITS
from aerolang.ir.ops import Builtin, Op
from aerolang.ir.types import Bool, Enum, Float, Int, List, Pool, Type

I32_MIN = -(2**31)
I32_MAX = 2**31 - 1
WIDE_DIGITS = 100
_WIDE = Context(prec=WIDE_DIGITS, rounding=ROUND_HALF_EVEN, Emax=MAX_EMAX, Emin=MIN_EMIN, traps=[])
# Beyond these decimal exponents a value rounds to an infinity or a zero in binary64 and binary32.
_OUT_OF_RANGE = 400

# A constant's value while it is computed: exact (Fraction, int, bool), wide (Decimal, past the
# size bound), or binary64 (float: inf, NaN, and the results of the portable functions).
Exact = Fraction | int | bool | float | Decimal
Scalar = float | int | bool  # a run-time value of F32/F64, I32, BOOL
Value = Scalar | list  # a POOL or LIST is a list of scalars


# --- I32 (wrap-around modulo 2^32; floor division and modulo) ---------------------------------
def wrap_i32(x: int) -> int:
    """Two's-complement wrap-around modulo 2^32."""
    return (x + 2**31) % 2**32 - 2**31


def floor_div_i32(a: int, b: int) -> int:
    """I32 division rounds toward minus infinity (pairs with floor modulo); x / 0 is 0."""
    return 0 if b == 0 else wrap_i32(a // b)


def floor_mod_i32(a: int, b: int) -> int:
    """Floor modulo: the result has the sign of the divisor; x % 0 is 0."""
    return 0 if b == 0 else a % b


_I32_ARITHMETIC: dict[Op, Callable[[int, int], int]] = {
    Op.ADD: lambda a, b: wrap_i32(a + b),
    Op.SUB: lambda a, b: wrap_i32(a - b),
    Op.MUL: lambda a, b: wrap_i32(a * b),
    Op.DIV: floor_div_i32,
    Op.MOD: floor_mod_i32,
}


def i32_arith(op: Op, a: int, b: int) -> int:
    """An I32 arithmetic instruction of the IR (`add sub mul div mod`)."""
    try:
        return _I32_ARITHMETIC[op](a, b)
    except KeyError:
        raise ValueError(f"not an I32 arithmetic operation: {op}") from None


def i32_from_float(x: float | Fraction) -> int:
    """I32(x): truncate toward zero, saturate outside the I32 range, NaN gives 0."""
    if x != x:
        return 0
    if x >= I32_MAX:
        return I32_MAX
    if x <= I32_MIN:
        return I32_MIN
    return int(x)


# --- floats (IEEE-754, one rounding per operation) --------------------------------------------
def float_div(a: float, b: float) -> float:
    """IEEE division, including by zero (Python raises ZeroDivisionError instead)."""
    if b != 0.0:
        return a / b
    if a != a or a == 0.0:
        return math.nan
    negative = (a < 0) != (math.copysign(1.0, b) < 0)
    return -math.inf if negative else math.inf


def to_float(x: Exact) -> float:
    """The binary64 value nearest to an exact value (an infinity beyond the range)."""
    if isinstance(x, float):
        return x
    x = settle(x)
    if isinstance(x, float):
        return x
    try:
        return round_binary64(Fraction(x))
    except OverflowError:
        return math.inf if x > 0 else -math.inf


def settle(x: Exact) -> Fraction | int | bool | float:
    """A constant's final value: a wide decimal becomes the exact rational it stands for, or an
    infinity or a signed zero when it lies beyond any binary format's range."""
    if not isinstance(x, Decimal):
        return x
    if x.is_infinite():
        return math.inf if x > 0 else -math.inf
    if x.is_zero() or x.adjusted() < -_OUT_OF_RANGE:
        return -0.0 if x.is_signed() else 0.0
    if x.adjusted() > _OUT_OF_RANGE:
        return -math.inf if x.is_signed() else math.inf
    return Fraction(x)


def _wide(x: Exact) -> Decimal:
    if isinstance(x, Decimal):
        return x
    if isinstance(x, Fraction):
        return _WIDE.divide(Decimal(x.numerator), Decimal(x.denominator))
    return _WIDE.plus(Decimal(x))


def round_to(value: Exact, t: Type) -> Scalar:
    """A number as a value of scalar type t: an exact value or a binary64 one rounded once (to
    binary32 for F32, never through binary64)."""
    value = settle(value)
    if isinstance(t, Float):
        if isinstance(value, float):
            return to_binary32(value) if t.bits == 32 else value
        if t.bits == 32:
            return round_binary32(Fraction(value))
        return to_float(value)
    if isinstance(t, (Int, Enum)):
        return int(value)
    if isinstance(t, Bool):
        return bool(value)
    raise AssertionError(t)


def _rounded(x: float, t: Type) -> float:
    return to_binary32(x) if isinstance(t, Float) and t.bits == 32 else x


def _bounded(x: Fraction | int) -> Exact:
    """An exact result kept exact while it is small, else wide (see above)."""
    if isinstance(x, int):
        return x if x.bit_length() <= MAX_EXACT_BITS else _wide(x)
    if x.numerator.bit_length() + x.denominator.bit_length() <= MAX_EXACT_BITS:
        return x
    return _wide(x)


def _is_exact(x: Exact) -> bool:
    return not isinstance(x, float)


def _alike(values: list[Exact]) -> list[Exact]:
    """Operands of one operation in one domain: binary64 as soon as one of them is a float (inf,
    NaN), so a wide decimal never meets a float NaN."""
    if any(isinstance(v, float) for v in values):
        return [to_float(v) for v in values]
    return values


_WIDE_ARITHMETIC: dict[Op, Callable[[Decimal, Decimal], Decimal]] = {
    Op.ADD: _WIDE.add,
    Op.SUB: _WIDE.subtract,
    Op.MUL: _WIDE.multiply,
    Op.DIV: _WIDE.divide,
}


_COMPARE: dict[Op, Callable[[Exact, Exact], bool]] = {
    Op.LT: lambda x, y: x < y,
    Op.LE: lambda x, y: x <= y,
    Op.GT: lambda x, y: x > y,
    Op.GE: lambda x, y: x >= y,
    Op.EQ: lambda x, y: x == y,
    Op.NE: lambda x, y: x != y,
}
_FLOAT_ARITHMETIC: dict[Op, Callable[[float, float], float]] = {
    Op.ADD: lambda x, y: x + y,
    Op.SUB: lambda x, y: x - y,
    Op.MUL: lambda x, y: x * y,
    Op.DIV: float_div,
}


# --- the operations -----------------------------------------------------------------------------
def binary(op: Op, x: Exact, y: Exact, operand_type: Type, exact: bool = False) -> Exact:
    """`x op y` for operands of `operand_type` (comparisons give a BOOL). Comparisons are IEEE
    (a NaN is unordered), exact rationals compare exactly."""
    if exact:
        x, y = _alike([x, y])
    compare = _COMPARE.get(op)
    if compare is not None:
        return compare(x, y)
    if isinstance(operand_type, Int):
        return i32_arith(op, x, y)
    if exact:
        if isinstance(x, float):  # inf or NaN involved: IEEE
            return _FLOAT_ARITHMETIC[op](x, y)
        if op is Op.DIV and y == 0:
            return float_div(to_float(x), 0.0)
        if isinstance(x, Decimal) or isinstance(y, Decimal):
            return _WIDE_ARITHMETIC[op](_wide(x), _wide(y))
        if op is Op.DIV:
            return _bounded(Fraction(x) / y)
        return _bounded(_FLOAT_ARITHMETIC[op](x, y))
    return _rounded(_FLOAT_ARITHMETIC[op](x, y), operand_type)


def unary(op: Op, x: Exact, t: Type, exact: bool = False) -> Exact:
    """NOT on BOOL; negation (I32 wraps: -I32_MIN is I32_MIN; floats flip the sign)."""
    if op is Op.NOT:
        return not x
    if op is Op.NEG:
        if isinstance(t, Int):
            return wrap_i32(-x)
        return _WIDE.minus(x) if isinstance(x, Decimal) else -x
    raise ValueError(f"not a unary operation: {op}")


def convert(x: Exact, factor: Magnitude, t: Float, exact: bool = False) -> Exact:
    """`x TO unit`: one multiplication by the exact factor, rounded to x's precision (none when
    the factor is 1). Exactly, when both are rational."""
    if factor.is_one:
        return x
    if exact:
        if not _is_exact(x):
            return x * factor.rounded(64)
        rational = factor.rational
        if rational is not None and not isinstance(x, Decimal):
            return _bounded(Fraction(x) * rational)
        return _WIDE.multiply(_wide(x), factor.decimal(WIDE_DIGITS))
    return _rounded(x * factor.rounded(t.bits), t)


def cast(x: Exact, source: Type, dest: Type, exact: bool = False) -> Exact:
    """F32()/F64()/I32(): I32() truncates toward zero, saturates and maps NaN to 0; an I32 to a
    float is exact, rounded once; between floats, the precision changes."""
    if isinstance(dest, Int):
        return x if isinstance(source, Int) else i32_from_float(x)
    if exact:
        return Fraction(x) if isinstance(x, int) else x
    if isinstance(source, Int):
        return round_to(x, dest)
    return _rounded(x, dest)


def portable_function(name: str) -> Callable[..., float]:
    """AeroLang's own implementation of a function ("Execution model"): never the platform's libm."""
    return getattr(portable_math, name)


def table_lookup(x: float, xs, dxs, ys, dys, round_=None) -> float:
    """A TABLE at x (docs/language.md, "TABLE"): a NaN gives NaN; at or below the first breakpoint
    the first value, at or above the last the last value; else, with i the last breakpoint at or
    below x, `ys[i] + ((x - xs[i]) / dxs[i]) * dys[i]` in this order, every operation rounded by
    `round_` (to binary32 for an F32 table; None: binary64). Both backends spell this order."""
    if x != x:
        return x
    last = len(xs) - 1
    if x <= xs[0]:
        return ys[0]
    if x >= xs[last]:
        return ys[last]
    i = bisect.bisect_right(xs, x) - 1  # the same i as C's scan: xs[i] <= x < xs[i + 1]
    r = round_ or _unrounded
    t = r(r(x - xs[i]) / dxs[i])
    return r(ys[i] + r(t * dys[i]))


def _unrounded(x: float) -> float:
    return x


def _min(a, b):
    return b if b < a else a


def _max(a, b):
    return b if b > a else a


def _floor(x: Exact) -> Exact:
    if isinstance(x, float):
        return x if x == 0 or not math.isfinite(x) else float(math.floor(x))  # keeps -0.0
    if isinstance(x, Decimal):
        return x.to_integral_value(rounding=ROUND_FLOOR)
    return Fraction(math.floor(x))


def _sqrt_exact(x: Exact) -> Exact:
    """The square root of an exact value: exact when it is a rational square, else its
    correctly rounded binary64 value (the midpoint trick below never lands on a tie)."""
    if not _is_exact(x):
        return math.sqrt(x) if x >= 0 or x != x else math.nan
    if x < 0:
        return math.nan
    if isinstance(x, Decimal):
        return _WIDE.sqrt(x)
    x = Fraction(x)
    n, d = isqrt(x.numerator), isqrt(x.denominator)
    if n * n == x.numerator and d * d == x.denominator:
        return Fraction(n, d)
    # 2^k * sqrt(x) to >= 128 bits: s <= it < s + 1, so the true root lies strictly between
    # s/2^k and (s+1)/2^k, and their midpoint rounds to binary64 as the root does.
    k = max(0, 64 + (x.denominator.bit_length() - x.numerator.bit_length()) // 2 + 64)
    s = isqrt((x.numerator << (2 * k)) // x.denominator)
    return to_float(Fraction(2 * s + 1, 2 ** (k + 1)))


def _sqrt(x: float, t: Type) -> float:
    return _rounded(math.sqrt(x) if x >= 0 or x != x else math.nan, t)


def call(func: Builtin, args: list[Exact], first: Type, exact: bool = False) -> Exact:
    """A built-in function, for arguments whose first has type `first` ("Built-in functions")."""
    if exact:
        args = _alike(args)
    x = args[0]
    match func:
        case Builtin.MIN:
            return _min(x, args[1])
        case Builtin.MAX:
            return _max(x, args[1])
        case Builtin.CLAMP:
            return _min(_max(x, args[1]), args[2])
        case Builtin.IS_NAN:
            return isinstance(x, float) and math.isnan(x)
        case Builtin.IS_FINITE:
            return not isinstance(x, float) or math.isfinite(x)
        case Builtin.LEN:
            return len(x)
        case Builtin.ABS:
            if isinstance(first, Int):
                return wrap_i32(abs(x))  # abs(I32_MIN) is I32_MIN
            if isinstance(x, Decimal):
                return _WIDE.abs(x)
            return math.fabs(x) if isinstance(x, float) else abs(x)
        case Builtin.FLOOR:
            return _floor(x)
        case Builtin.SQRT:
            return _sqrt_exact(x) if exact else _sqrt(x, first)
    # The portable functions: in binary64 for constants (rounded once at the end), else the
    # variant of the argument's precision.
    name = func.value + ("f" if not exact and isinstance(first, Float) and first.bits == 32 else "")
    floats = [to_float(a) for a in args] if exact else args
    return portable_function(name)(*floats)


Computation = nodes.BinOp | nodes.UnOp | nodes.Convert | nodes.Cast | nodes.Call
COMPUTATIONS = (nodes.BinOp, nodes.UnOp, nodes.Convert, nodes.Cast, nodes.Call)


def evaluate(instr: Computation, value: Callable[[nodes.Operand], Exact], exact: bool) -> Exact:
    """The result of one computing instruction, given how to read its operands: the evaluator
    of constants (exact=True), of the interpreter and of every backend's folding."""
    match instr:
        case nodes.BinOp(op=op, left=a, right=b):
            return binary(op, value(a), value(b), a.type, exact)
        case nodes.UnOp(op=op, operand=a, dest=d):
            return unary(op, value(a), d.type, exact)
        case nodes.Convert(operand=a, factor=f):
            return convert(value(a), f, a.type, exact)
        case nodes.Cast(operand=a, dest=d):
            return cast(value(a), a.type, d.type, exact)
        case nodes.Call(func=func, args=args):
            return call(func, [value(a) for a in args], args[0].type, exact)
    raise AssertionError(instr)


# --- constants as run-time values ---------------------------------------------------------------
@lru_cache(maxsize=65536)
def _constant_value(value: Fraction | int | bool, t: Type) -> Scalar:
    return round_to(value, t)


def float_value(c: nodes.Const) -> float:
    """The run-time value of a float constant."""
    value = constant_value(c)
    assert isinstance(value, float), c
    return value


def constant_value(c: nodes.Const) -> Scalar:
    """The run-time value of a constant: rounded once from its exact value (cached: rounding a
    Fraction exactly is slow, and programs repeat their constants; a float is not cached, as
    -0.0 and 0.0 would share an entry)."""
    if isinstance(c.value, float):
        return round_to(c.value, c.type)
    return _constant_value(c.value, c.type)


def zero(t: Type) -> Value:
    """The value of a field without an initial value (a LIST starts empty)."""
    if isinstance(t, Float):
        return 0.0
    if isinstance(t, (Int, Enum)):
        return 0  # an ENUM's first enumerator
    if isinstance(t, Bool):
        return False
    if isinstance(t, List):
        return []
    if isinstance(t, Pool):
        return [zero(t.element)] * t.size
    raise AssertionError(t)
