"""Units: a dimension (rational exponents over the seven SI base dimensions), an exact scale, and
the exponents of any unit variables of a generic PROC (`u^2/v`), all in one abelian group."""

from dataclasses import dataclass
from fractions import Fraction

from aerolang.ir.magnitude import Magnitude

# SI base units, in the order canonical printing uses (kg*m/s^2).
BASE_SYMBOLS = ("kg", "m", "s", "A", "K", "mol", "cd")
_ZERO = (0,) * len(BASE_SYMBOLS)

# An exponent: an int when integral, which almost every one is. The two are interchangeable (equal,
# same hash, both have numerator and denominator), and checking a large program compares and adds
# exponents millions of times, where int is many times cheaper than Fraction.
Exponent = int | Fraction


def _exponent(x: Exponent) -> Exponent:
    return x.numerator if x.denominator == 1 else x


@dataclass(frozen=True, slots=True)
class Unit:
    dims: tuple[Exponent, ...] = _ZERO
    scale: Magnitude = Magnitude()  # noqa: RUF009 (Magnitude is frozen: one shared one is safe)
    variables: tuple[tuple[str, Exponent], ...] = ()

    @staticmethod
    def base(symbol: str) -> "Unit":
        i = BASE_SYMBOLS.index(symbol)
        return Unit(tuple(int(j == i) for j in range(len(BASE_SYMBOLS))))

    @staticmethod
    def variable(name: str) -> "Unit":
        return Unit(variables=((name, 1),))

    @staticmethod
    def scaled(factor: Fraction | int | Magnitude, unit: "Unit | None" = None) -> "Unit":
        mag = factor if isinstance(factor, Magnitude) else Magnitude.of(factor)
        return Unit(scale=mag) * (unit or ONE)

    def __mul__(self, other: "Unit") -> "Unit":
        # Identities first: a generic PROC call substitutes and multiplies many units by 1.
        if other.is_one:
            return self
        if self.is_one:
            return other
        return Unit(
            tuple(_exponent(a + b) for a, b in zip(self.dims, other.dims)),
            self.scale * other.scale,
            _merge(self.variables, other.variables, 1),
        )

    def __truediv__(self, other: "Unit") -> "Unit":
        return self * other**-1

    def __pow__(self, power: Fraction | int) -> "Unit":
        if power == 1:
            return self
        power = _exponent(Fraction(power))
        return Unit(
            tuple(_exponent(a * power) for a in self.dims),
            self.scale**power,
            tuple((n, _exponent(e * power)) for n, e in self.variables if e * power != 0),
        )

    @property
    def dimension(self) -> "Unit":
        """The coherent SI unit of the same dimension (scale 1)."""
        return Unit(self.dims, Magnitude(), self.variables)

    def same_dimension(self, other: "Unit") -> bool:
        return self.dims == other.dims and self.variables == other.variables

    @property
    def is_dimensionless(self) -> bool:
        return self.dims == _ZERO and not self.variables

    @property
    def is_one(self) -> bool:
        return self.is_dimensionless and self.scale.is_one

    @property
    def has_variables(self) -> bool:
        return bool(self.variables)

    def substitute(self, binding: dict[str, "Unit"]) -> "Unit":
        if not self.variables or not binding:
            return self
        result = Unit(self.dims, self.scale)
        for name, e in self.variables:
            result = result * (binding[name] ** e if name in binding else Unit.variable(name) ** e)
        return result

    def __str__(self) -> str:
        return format_unit(self)


ONE = Unit()


def _merge(a, b, sign):
    exps = dict(a)
    for n, e in b:
        exps[n] = _exponent(exps.get(n, 0) + sign * e)
    return tuple(sorted((n, e) for n, e in exps.items() if e != 0))


def _power(symbol: str, e: Exponent) -> str:
    if e == 1:
        return symbol
    if e.denominator == 1:
        return f"{symbol}^{e.numerator}"
    return f"{symbol}^({e.numerator}/{e.denominator})"


def format_dimension(unit: Unit) -> str:
    """Canonical SI form of the dimension: `kg*m/s^2`, `1/s`, `m^(1/2)`, `1`."""
    atoms = [(s, e) for s, e in zip(BASE_SYMBOLS, unit.dims) if e != 0] + list(unit.variables)
    positive = [_power(s, e) for s, e in atoms if e > 0]
    negative = [_power(s, -e) for s, e in atoms if e < 0]
    text = "*".join(positive) or "1"
    for atom in negative:
        text += "/" + atom
    return text


def format_unit(unit: Unit) -> str:
    """Canonical form with the scale in front when it is not 1: `m/s`, `0.3048*m`, `pi/180`."""
    dims = format_dimension(unit)
    if unit.scale.is_one:
        return dims
    scale = str(unit.scale)
    if dims == "1":
        return scale
    if dims.startswith("1/"):
        return f"{scale}{dims[1:]}"
    if "/" in scale or "^" in scale or "*" in scale:
        scale = f"({scale})"
    return f"{scale}*{dims}"
