"""The built-in functions (docs/language.md, "Built-in functions"): the table of what each one is (arity,
typing, bounds facts) and the typing rule of a call. What each computes: ir/semantics.py."""

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

from aerolang.ir.ops import Builtin
from aerolang.ir.semantics import I32_MAX, I32_MIN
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

Bounds = tuple[int, int]  # an I32 interval lo..hi, both included


def _min_bounds(x: Bounds, y: Bounds) -> Bounds:
    return min(x[0], y[0]), min(x[1], y[1])


def _max_bounds(x: Bounds, y: Bounds) -> Bounds:
    return max(x[0], y[0]), max(x[1], y[1])


def _clamp_bounds(x: Bounds, lo: Bounds, hi: Bounds) -> Bounds:
    return _min_bounds(_max_bounds(x, lo), hi)  # clamp(x, lo, hi) is min(max(x, lo), hi)


def _abs_bounds(x: Bounds) -> Bounds:
    lo, hi = x
    if lo == I32_MIN:  # abs(I32_MIN) wraps to I32_MIN
        return I32_MIN, I32_MAX
    if lo >= 0:
        return lo, hi
    if hi <= 0:
        return -hi, -lo
    return 0, max(-lo, hi)


@dataclass(frozen=True, slots=True)
class BuiltinInfo:
    """One built-in function ("Built-in functions"). Its value is computed by ir/semantics.py `call`."""

    arity: int
    same_unit: bool = False  # arguments need equal units; the first typed one decides literals
    float_only: bool = False  # defined on floats only: an integer literal argument is a float
    portable: bool = False  # computed by the portable library ("Execution model"), never libm
    dimensionless: bool = False  # takes a dimensionless scale-1 argument (E0104 otherwise)
    open: bool = True  # literal-only arguments leave the result's precision to the context
    # The interval of an I32 result from its arguments' intervals, for the bounds proof.
    bounds: Callable[..., Bounds] | None = None


_TRANSCENDENTAL = BuiltinInfo(1, float_only=True, portable=True, dimensionless=True)
BUILTINS: dict[Builtin, BuiltinInfo] = {
    Builtin.SIN: _TRANSCENDENTAL,
    Builtin.COS: _TRANSCENDENTAL,
    Builtin.TAN: _TRANSCENDENTAL,
    Builtin.ASIN: _TRANSCENDENTAL,
    Builtin.ACOS: _TRANSCENDENTAL,
    Builtin.ATAN: _TRANSCENDENTAL,
    Builtin.EXP: _TRANSCENDENTAL,
    Builtin.LOG: _TRANSCENDENTAL,
    Builtin.ATAN2: BuiltinInfo(2, same_unit=True, float_only=True, portable=True),
    Builtin.HYPOT: BuiltinInfo(2, same_unit=True, float_only=True, portable=True),
    Builtin.SQRT: BuiltinInfo(1, float_only=True),
    Builtin.FLOOR: BuiltinInfo(1, float_only=True),
    Builtin.ABS: BuiltinInfo(1, bounds=_abs_bounds),
    Builtin.MIN: BuiltinInfo(2, same_unit=True, bounds=_min_bounds),
    Builtin.MAX: BuiltinInfo(2, same_unit=True, bounds=_max_bounds),
    Builtin.CLAMP: BuiltinInfo(3, same_unit=True, bounds=_clamp_bounds),
    Builtin.IS_NAN: BuiltinInfo(1, open=False),
    Builtin.IS_FINITE: BuiltinInfo(1, open=False),
    Builtin.LEN: BuiltinInfo(1, open=False),
}
# Views of the table, by source name (a Builtin is its own name).
ARITY = {f: info.arity for f, info in BUILTINS.items()}
SAME_UNIT = frozenset(f for f, info in BUILTINS.items() if info.same_unit)
TRANSCENDENTAL = frozenset(f for f, info in BUILTINS.items() if info.dimensionless)
PORTABLE = frozenset(f for f, info in BUILTINS.items() if info.portable)
FLOAT_ONLY = frozenset(f for f, info in BUILTINS.items() if info.float_only)


def builtin(name: str) -> Builtin | None:
    """The built-in function a name in the source calls, if any."""
    try:
        return Builtin(name)
    except ValueError:
        return None


def result_type(
    func: Builtin, args: list[Arg], span: Span, report: Report, unit_check: Callable
) -> Type:
    """The result type of a built-in call whose arity is already checked; reports what is wrong."""
    if any(isinstance(a.type, Error) for a in args):
        return ERROR
    first = args[0]
    if func in SAME_UNIT:
        numeric = Float if BUILTINS[func].float_only else (Float, Int)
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
        if func is Builtin.ATAN2:
            assert isinstance(first.type, Float)  # checked above
            return Float(first.type.bits, ONE)
        return first.type
    if func in (Builtin.IS_NAN, Builtin.IS_FINITE):
        if not isinstance(first.type, Float):
            report("E0203", f"{func}() takes a float, not {first.type}", first.span)
        return BOOL
    if func is Builtin.LEN:
        return Int()  # the caller checks that the argument is a POOL
    if func is Builtin.ABS:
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
    if func is Builtin.FLOOR:
        return first.type
    if func is Builtin.SQRT:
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


def _angle_help(func: Builtin, unit: Unit, text: str) -> list[Note]:
    if unit.is_dimensionless:  # deg, rev: an angle with another scale
        return [help_(f"convert the angle first: {func}({text} TO rad)")]
    if func in (Builtin.EXP, Builtin.LOG):
        return [
            help_(
                f"divide by a reference value to make the argument dimensionless, e.g. "
                f"{func}({text} / 1[{format_unit(unit.dimension)}])"
            )
        ]
    return []
