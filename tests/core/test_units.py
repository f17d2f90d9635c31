"""Unit algebra: exact scales, the built-in table, prefixes, printing; group laws by hypothesis."""

from fractions import Fraction

from aerolang.frontend.parse import decode, parse
from aerolang.ir.magnitude import Magnitude
from aerolang.ir.unit_resolve import UnitScope
from aerolang.ir.unit_table import builtin_unit
from aerolang.ir.units import BASE_SYMBOLS, ONE, Unit, format_unit
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aerolang.diagnostics import Diagnostics

exponents = st.fractions(min_value=-4, max_value=4, max_denominator=3)
scales = st.fractions(min_value=Fraction(1, 10**4), max_value=10**6, max_denominator=10**4)


@st.composite
def units(draw):
    u = Unit.scaled(draw(scales))
    for symbol in BASE_SYMBOLS:
        u = u * Unit.base(symbol) ** draw(exponents)
    if draw(st.booleans()):
        u = u * builtin_unit("deg") ** draw(st.integers(-2, 2))
    return u


@given(units(), units(), units())
@settings(suppress_health_check=[HealthCheck.too_slow])  # factoring random scales, on a busy CI
def test_group_laws(a, b, c):
    assert (a * b) * c == a * (b * c)
    assert a * b == b * a
    assert a * ONE == a
    assert a * a**-1 == ONE
    assert (a * b) ** Fraction(1, 2) == a ** Fraction(1, 2) * b ** Fraction(1, 2)
    assert a / b == a * b**-1


def resolve(text: str) -> Unit:
    diags = Diagnostics()
    tree = parse(decode(f"MODULE m\nUNIT x = {text}\n".encode(), "t", diags), diags)
    assert tree is not None, [d.message for d in diags.items]
    scope = UnitScope()
    scope.declare(tree.items[0], diags)
    assert not diags.items, [d.message for d in diags.items]
    return scope.aliases["x"][0]


@given(units())
def test_printing_then_parsing_is_identity(u):
    if u.scale.rational is None:  # pi and irrational scales print exactly but are not source syntax
        u = u.dimension * Unit.scaled(Fraction(3, 8))
    assert resolve(format_unit(u)) == u


@given(
    st.sampled_from(
        [
            "ft",
            "in",
            "mi",
            "nmi",
            "kt",
            "lb",
            "lbf",
            "psi",
            "deg",
            "rev",
            "rpm",
            "km",
            "ms",
            "bar",
            "L",
        ]
    ),
    st.sampled_from(
        [
            "ft",
            "in",
            "mi",
            "nmi",
            "kt",
            "lb",
            "lbf",
            "psi",
            "deg",
            "rev",
            "rpm",
            "km",
            "ms",
            "bar",
            "L",
        ]
    ),
)
def test_conversion_factors_multiply_along_chains(a, b):
    ua, ub = builtin_unit(a), builtin_unit(b)
    factor_ab = ua.scale / ub.scale
    si = ua.dimension
    assert factor_ab == (ua.scale / si.scale) * (si.scale / ub.scale)
    assert (factor_ab * (ub.scale / ua.scale)).is_one


def test_exact_scales_of_section_3():
    assert builtin_unit("ft").scale == Magnitude.of(Fraction(3048, 10000))
    assert builtin_unit("deg").scale == Magnitude.pi() / Magnitude.of(180)
    assert builtin_unit("rev").scale == Magnitude.pi() * Magnitude.of(2)
    assert builtin_unit("rpm") == builtin_unit("rev") / builtin_unit("min")
    assert builtin_unit("kt") == builtin_unit("nmi") / builtin_unit("h")
    assert builtin_unit("psi") == builtin_unit("lbf") / builtin_unit("in") ** 2
    assert builtin_unit("lbf").scale.value() == 4.4482216152605
    assert builtin_unit("rad") == ONE and builtin_unit("sr") == ONE
    assert builtin_unit("deg").is_dimensionless and not builtin_unit("deg").scale.is_one


def test_prefixes_and_exact_names():
    assert builtin_unit("km") == Unit.scaled(1000, Unit.base("m"))
    assert (
        builtin_unit("us") == builtin_unit("µs") == Unit.scaled(Fraction(1, 10**6), Unit.base("s"))
    )
    assert builtin_unit("mg") == Unit.scaled(Fraction(1, 10**6), Unit.base("kg"))
    assert builtin_unit("min") == Unit.scaled(60, Unit.base("s"))  # minute, not milli-inch
    assert builtin_unit("cd") == Unit.base("cd")  # candela
    assert builtin_unit("kt") == builtin_unit("nmi") / builtin_unit("h")  # knot, not kilo-tonne
    assert builtin_unit("kΩ") == builtin_unit("kohm")
    assert not isinstance(builtin_unit("mkg"), Unit) and not isinstance(builtin_unit("kft"), Unit)


def test_canonical_printing():
    N = builtin_unit("N")
    assert format_unit(N) == "kg*m/s^2"
    assert format_unit(Unit.base("m") ** Fraction(1, 2)) == "m^(1/2)"
    assert format_unit(ONE / Unit.base("s")) == "1/s"
    assert (
        format_unit(builtin_unit("Pa")) == "kg/m/s^2"
    )  # left-associative, so it reads back the same
    assert format_unit(builtin_unit("ft")) == "0.3048*m"
    assert format_unit(builtin_unit("deg")) == "pi/180"


def test_user_scaled_unit_is_exact():
    assert resolve("0.0000254 * m") == Unit.scaled(Fraction(254, 10**7), Unit.base("m"))
    assert resolve("N*m/rad") == builtin_unit("J")
    assert resolve("m/s/s") == resolve("m/s^2")
