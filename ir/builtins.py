"""Typing rules of the built-in functions (docs/language.md, "Built-in functions")."""

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

from aerolang.ir.types import BOOL, ERROR, Error, Float, Int, Type
from aerolang.ir.units import ONE, Unit, format_unit

from aerolang.diagnostics import Note, help_
from aerolang.source import Span


@dataclass(frozen=True, slots=True)
class Arg:
    type: Type
    span: Span
    text: str  # source text, for help lines


Report = Callable[..., None]  # report(code, message, span, *notes)

ARITY = {
    "sin": 1,
    "cos": 1,
    "tan": 1,
    "asin": 1,
    "acos": 1,
    "atan": 1,
    "exp": 1,
    "log": 1,
    "sqrt": 1,
    "abs": 1,
    "floor": 1,
    "is_nan": 1,
    "is_finite": 1,
    "len": 1,
    "atan2": 2,
    "hypot": 2,
    "min": 2,
    "max": 2,
    "clamp": 3,
}
# Arguments of these functions must have equal units; the first decides literal types.
SAME_UNIT = {"atan2", "hypot", "min", "max", "clamp"}
TRANSCENDENTAL = {"sin", "cos", "tan", "asin", "acos", "atan", "exp", "log"}
# Functions defined on floats only: an integer literal argument is read as a float.
FLOAT_ONLY = TRANSCENDENTAL | {"sqrt", "floor", "atan2", "hypot"}


def result_type(
    func: str, args: list[Arg], span: Span, report: Report, unit_check: Callable
) -> Type:
    """The result type of a built-in call whose arity is already checked; reports what is wrong."""
    if any(isinstance(a.type, Error) for a in args):
        return ERROR
    first = args[0]
    if func in SAME_UNIT:
        numeric = Float if func in ("atan2", "hypot") else (Float, Int)
        for a in args:
            if not isinstance(a.type, numeric):
                report(
                    "E0203",
                    f"{func}() takes {'floats' if numeric is Float else 'numbers'}, not {a.type}",
                    a.span,
                )
                return ERROR
        for a in args[1:]:
            unit_check("E0100", first, a, f"the arguments of {func}()")
        if func in ("atan2",):
            assert isinstance(first.type, Float)  # checked above
            return Float(first.type.bits, ONE)
        return first.type
    if func in ("is_nan", "is_finite"):
        if not isinstance(first.type, Float):
            report("E0203", f"{func}() takes a float, not {first.type}", first.span)
        return BOOL
    if func == "len":
        return Int()  # the caller checks that the argument is a POOL
    if func == "abs":
        if not isinstance(first.type, (Float, Int)):
            report("E0203", f"abs() takes a number, not {first.type}", first.span)
            return ERROR
        return first.type
    if not isinstance(first.type, Float):
        report(
            "E0203",
            f"{func}() takes a float, not {first.type}",
            first.span,
            *([help_(f"convert with F32({first.text})")] if isinstance(first.type, Int) else []),
        )
        return ERROR
    unit = first.type.unit
    if func == "floor":
        return first.type
    if func == "sqrt":
        return Float(first.type.bits, unit ** Fraction(1, 2))
    if func in TRANSCENDENTAL:
        if not (unit.is_dimensionless and unit.scale.is_one):
            report(
                "E0104",
                f"{func}() needs a dimensionless argument (rad or 1), but {first.text} has unit "
                f"{format_unit(unit)}",
                first.span,
                *_angle_help(func, unit, first.text),
            )
        return Float(first.type.bits, ONE)
    raise AssertionError(func)


def _angle_help(func: str, unit: Unit, text: str) -> list[Note]:
    if unit.is_dimensionless:  # deg, rev: an angle with another scale
        return [help_(f"convert the angle first: {func}({text} TO rad)")]
    if func in ("exp", "log"):
        return [
            help_(
                f"divide by a reference value to make the argument dimensionless, e.g. "
                f"{func}({text} / 1[{format_unit(unit.dimension)}])"
            )
        ]
    return []
