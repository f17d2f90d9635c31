"""C spellings of AeroLang types and constants: exact hex-float literals, typed integers."""

import math

from aerolang.ir import nodes
from aerolang.ir.semantics import float_value
from aerolang.ir.types import Bool, Enum, Float, Int, Pool, Type


def c_type(t: Type) -> str:
    """The runtime typedef of a scalar (a POOL's element type for a POOL)."""
    if isinstance(t, Pool):
        return c_type(t.element)
    if isinstance(t, Float):
        return "float32_t" if t.bits == 32 else "float64_t"
    if isinstance(t, Int):
        return "int32_t"
    if isinstance(t, Bool):
        return "bool"
    if isinstance(t, Enum):
        return f"{enum_prefix(t)}_t"
    raise ValueError(f"the C backend has no type for {t}")


def enum_prefix(t: Enum) -> str:
    """`<module>_<Enum>`: the module's whole dotted name, so two modules' ENUMs never collide."""
    return f"{t.module.replace('.', '_')}_{t.name}"


def enum_constant(t: Enum, index: int) -> str:
    return f"{enum_prefix(t)}_{t.members[index]}"


def enum_storage(t: Enum) -> str:
    """The fixed-width unsigned integer that holds every value of the ENUM."""
    n = len(t.members)
    return "uint8_t" if n <= 1 << 8 else "uint16_t" if n <= 1 << 16 else "uint32_t"


def float_literal(x: float, bits: int) -> str:
    """A C99 hex-float literal of exactly x (with the `f` suffix for binary32), in parentheses
    when negative; infinities use <math.h>'s HUGE_VAL(F), a NaN its NAN."""
    suffix = "f" if bits == 32 else ""
    if math.isnan(x):
        return "NAN" if bits == 32 else "(float64_t)NAN"
    if math.isinf(x):
        name = "HUGE_VALF" if bits == 32 else "HUGE_VAL"
        return f"(-{name})" if x < 0 else name
    text = abs(x).hex()  # 0x1.8000000000000p+1
    mantissa, exponent = text.split("p")
    head, _, fraction = mantissa.partition(".")
    fraction = fraction.rstrip("0")
    mantissa = f"{head}.{fraction}" if fraction else head
    literal = f"{mantissa}p{exponent}{suffix}"
    return f"(-{literal})" if math.copysign(1.0, x) < 0 else literal


def int_literal(value: int) -> str:
    if value == -(2**31):
        return "AERO_I32_MIN"
    return f"({value})" if value < 0 else str(value)


def value_literal(value, t: Type) -> str:
    """The literal of a run-time value (a float already rounded to t's precision)."""
    if isinstance(t, Float):
        return float_literal(value, t.bits)
    if not isinstance(t, (Int, Bool)):
        raise ValueError(f"the C backend has no constant of type {t}")
    return const_literal(nodes.Const(value, t))


def const_literal(c: nodes.Const) -> str:
    t = c.type
    if isinstance(t, Bool):
        return "true" if c.value else "false"
    if isinstance(t, Int):
        return int_literal(int(c.value))
    if isinstance(t, Float):
        return float_literal(float_value(c), t.bits)
    if isinstance(t, Enum):
        return enum_constant(t, int(c.value))
    raise ValueError(f"the C backend has no constant of type {t}")


def zero_literal(t: Type) -> str:
    """The initial value of a field without one."""
    scalar = t.element if isinstance(t, Pool) else t
    if not isinstance(scalar, (Float, Int, Bool, Enum)):
        raise ValueError(f"the C backend has no constant of type {t}")
    return const_literal(nodes.Const(False if isinstance(scalar, Bool) else 0, scalar))
