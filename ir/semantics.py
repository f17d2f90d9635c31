"""The run-time semantics (docs/language.md, "Execution model") that are not plain IEEE arithmetic, in one place: the
constant evaluator uses them, and the Python backend's runtime and the C runtime mirror them."""

import bisect
import math

from aerolang.ir import portable_math

I32_MIN = -(2**31)
I32_MAX = 2**31 - 1


def wrap_i32(x: int) -> int:
    """Two's-complement wrap-around modulo 2^32."""
    return (x + 2**31) % 2**32 - 2**31


def floor_div_i32(a: int, b: int) -> int:
    """I32 division rounds toward minus infinity (pairs with floor modulo); x / 0 is 0."""
    return 0 if b == 0 else wrap_i32(a // b)


def floor_mod_i32(a: int, b: int) -> int:
    """Floor modulo: the result has the sign of the divisor; x % 0 is 0."""
    return 0 if b == 0 else a % b


def i32_arith(op: str, a: int, b: int) -> int:
    """An I32 arithmetic instruction of the IR (`add sub mul div mod`)."""
    match op:
        case "add":
            return wrap_i32(a + b)
        case "sub":
            return wrap_i32(a - b)
        case "mul":
            return wrap_i32(a * b)
        case "div":
            return floor_div_i32(a, b)
        case "mod":
            return floor_mod_i32(a, b)
    raise ValueError(f"not an I32 arithmetic operation: {op}")


def i32_from_float(x: float) -> int:
    """I32(x): truncate toward zero, saturate outside the I32 range, NaN gives 0."""
    if math.isnan(x):
        return 0
    if x >= I32_MAX:
        return I32_MAX
    if x <= I32_MIN:
        return I32_MIN
    return int(x)


def float_div(a: float, b: float) -> float:
    """IEEE division, including by zero (Python raises ZeroDivisionError instead)."""
    if b != 0.0:
        return a / b
    if a != a or a == 0.0:
        return math.nan
    negative = (a < 0) != (math.copysign(1.0, b) < 0)
    return -math.inf if negative else math.inf


def portable_function(name: str):
    """AeroLang's own implementation of a function (docs/language.md, "Execution model"): never the platform's libm."""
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
