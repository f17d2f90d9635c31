"""Rate groups (docs/language.md, "Rate groups"): each LOOP's period in exact seconds, the base tick (their greatest
common divisor) and the schedule order (increasing period, ties in source order)."""

from dataclasses import replace
from fractions import Fraction
from math import gcd, lcm

from aerolang.ir import nodes
from aerolang.ir.types import Float
from aerolang.ir.unit_table import COHERENT
from aerolang.ir.units import format_unit

from aerolang.diagnostics import Diagnostics, help_
from aerolang.source import Span

SECOND = COHERENT["s"]
# The tick counter of step() is a 32-bit integer that wraps at the schedule's repeat length.
MAX_TICKS = 2**31 - 1


def period_seconds(period: nodes.Const, span: Span, diags: Diagnostics) -> Fraction | None:
    """The period in seconds as an exact rational, or None after E0302."""
    t = period.type
    if not isinstance(t, Float) or not t.unit.same_dimension(SECOND):
        unit = format_unit(t.unit) if isinstance(t, Float) else str(t)
        diags.error(
            "E0302",
            f"a LOOP period must be a time, but this has unit {unit}",
            span,
            help_("give the period with a time unit, e.g. PERIOD 10[ms]"),
        )
        return None
    value = period.value
    scale = t.unit.scale.rational
    if not isinstance(value, Fraction | int) or scale is None:
        diags.error(
            "E0302",
            "a LOOP period must be an exact rational number of seconds",
            span,
            help_("periods must be rational multiples of each other; write e.g. 10[ms]"),
        )
        return None
    seconds = Fraction(value) * scale
    if seconds <= 0:
        diags.error(
            "E0302", f"a LOOP period must be positive, but this is {float(seconds)} s", span
        )
        return None
    return seconds


def _gcd(a: Fraction, b: Fraction) -> Fraction:
    return Fraction(gcd(a.numerator, b.numerator), lcm(a.denominator, b.denominator))


def schedule(
    component: nodes.Component, diags: Diagnostics
) -> tuple[tuple[nodes.Loop, ...], Fraction | None]:
    """The component's loops (as lowered, in source order) scheduled: each with its period in
    seconds and its `every`, in schedule order, and the base tick; a loop whose period is not a
    positive time is dropped after E0302."""
    valid = [
        (loop, seconds)
        for loop in component.loops
        if (seconds := period_seconds(loop.period, loop.period_span, diags)) is not None
    ]
    if not valid:
        return (), None
    base = valid[0][1]
    for _, seconds in valid[1:]:
        base = _gcd(base, seconds)
    hyperperiod = lcm(*(int(seconds / base) for _, seconds in valid))
    if hyperperiod > MAX_TICKS:
        slowest = max(valid, key=lambda v: v[1])
        diags.error(
            "E0302",
            f"the LOOP periods are too far apart: their schedule repeats only every "
            f"{hyperperiod} base ticks of {float(base):g} s (at most {MAX_TICKS})",
            slowest[0].period_span,
            help_(
                "make the periods simple multiples of a common tick, e.g. 10 ms, 20 ms and 50 ms"
            ),
        )
        return (), None
    ordered = sorted(enumerate(valid), key=lambda iv: (iv[1][1], iv[0]))
    return tuple(
        replace(loop, period_seconds=seconds, every=int(seconds / base))
        for _, (loop, seconds) in ordered
    ), base


def run(module: nodes.Module, diags: Diagnostics, target: str | None = None) -> nodes.Module:
    """The pass: every component scheduled."""
    components = []
    for comp in module.components:
        loops, base = schedule(comp, diags)
        components.append(replace(comp, loops=loops, base_tick_seconds=base))
    return replace(module, components=tuple(components))
