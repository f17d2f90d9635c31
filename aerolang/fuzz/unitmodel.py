"""The program generator's own model of units, independent of the compiler's (ir/units.py), so a
unit-algebra bug in the compiler shows up as a generated program it wrongly rejects.

A generated unit is a monomial over spelled atoms (`km*s^-2`); its meaning is a dimension vector
and an exact scale, a product of primes and pi raised to rational powers.
"""

from dataclasses import dataclass
from fractions import Fraction

DIMS = ("L", "M", "T", "I", "K")


def _factor(n: int) -> dict[int, int]:
    out: dict[int, int] = {}
    p = 2
    while p * p <= n:
        while n % p == 0:
            out[p] = out.get(p, 0) + 1
            n //= p
        p += 1
    if n > 1:
        out[n] = out.get(n, 0) + 1
    return out


@dataclass(frozen=True, slots=True)
class Meaning:
    dims: tuple[Fraction, ...]
    scale: tuple[tuple[object, Fraction], ...]  # sorted (prime or "pi", exponent), no zeros

    @staticmethod
    def of(dims: dict[str, int], factor: Fraction = Fraction(1), pi: int = 0) -> "Meaning":
        exps: dict[object, Fraction] = {}
        for p, e in _factor(factor.numerator).items():
            exps[p] = exps.get(p, Fraction(0)) + e
        for p, e in _factor(factor.denominator).items():
            exps[p] = exps.get(p, Fraction(0)) - e
        if pi:
            exps["pi"] = Fraction(pi)
        return Meaning(tuple(Fraction(dims.get(d, 0)) for d in DIMS), _norm(exps))

    def __mul__(self, o: "Meaning") -> "Meaning":
        exps = dict(self.scale)
        for b, e in o.scale:
            exps[b] = exps.get(b, Fraction(0)) + e
        return Meaning(tuple(a + b for a, b in zip(self.dims, o.dims)), _norm(exps))

    def __pow__(self, r: Fraction) -> "Meaning":
        return Meaning(tuple(a * r for a in self.dims), _norm({b: e * r for b, e in self.scale}))

    @property
    def dimensionless(self) -> bool:
        return not any(self.dims)

    @property
    def is_one(self) -> bool:
        return self.dimensionless and not self.scale

    @property
    def rational_scale(self) -> bool:
        return all(b != "pi" and e.denominator == 1 for b, e in self.scale)


def _norm(exps: dict) -> tuple:
    return tuple(sorted(((b, e) for b, e in exps.items() if e != 0), key=lambda be: str(be[0])))


F = Fraction
# name: (dimension, exact factor to SI, power of pi); only built-in atoms of docs/language.md, "Units".
BUILTIN_ATOMS: dict[str, Meaning] = {
    "m": Meaning.of({"L": 1}),
    "s": Meaning.of({"T": 1}),
    "kg": Meaning.of({"M": 1}),
    "A": Meaning.of({"I": 1}),
    "K": Meaning.of({"K": 1}),
    "rad": Meaning.of({}),
    "N": Meaning.of({"M": 1, "L": 1, "T": -2}),
    "J": Meaning.of({"M": 1, "L": 2, "T": -2}),
    "W": Meaning.of({"M": 1, "L": 2, "T": -3}),
    "Pa": Meaning.of({"M": 1, "L": -1, "T": -2}),
    "Hz": Meaning.of({"T": -1}),
    "V": Meaning.of({"M": 1, "L": 2, "T": -3, "I": -1}),
    "km": Meaning.of({"L": 1}, F(1000)),
    "mm": Meaning.of({"L": 1}, F(1, 1000)),
    "ft": Meaning.of({"L": 1}, F("0.3048")),
    "in": Meaning.of({"L": 1}, F("0.0254")),
    "nmi": Meaning.of({"L": 1}, F(1852)),
    "ms": Meaning.of({"T": 1}, F(1, 1000)),
    "us": Meaning.of({"T": 1}, F(1, 10**6)),
    "min": Meaning.of({"T": 1}, F(60)),
    "h": Meaning.of({"T": 1}, F(3600)),
    "g": Meaning.of({"M": 1}, F(1, 1000)),
    "lb": Meaning.of({"M": 1}, F("0.45359237")),
    "deg": Meaning.of({}, F(1, 180), 1),
    "rev": Meaning.of({}, F(2), 1),
    "rpm": Meaning.of({"T": -1}, F(1, 30), 1),
    "kt": Meaning.of({"L": 1, "T": -1}, F(1852, 3600)),
    "kN": Meaning.of({"M": 1, "L": 1, "T": -2}, F(1000)),
    "lbf": Meaning.of({"M": 1, "L": 1, "T": -2}, F("0.45359237") * F("9.80665")),
    "bar": Meaning.of({"M": 1, "L": -1, "T": -2}, F(100000)),
    "kPa": Meaning.of({"M": 1, "L": -1, "T": -2}, F(1000)),
    "mA": Meaning.of({"I": 1}, F(1, 1000)),
}

# Atoms that may replace each other in a TO (same dimension, usually a different scale).
RESCALE_GROUPS = (
    ("m", "km", "mm", "ft", "in", "nmi"),
    ("s", "ms", "us", "min", "h"),
    ("kg", "g", "lb"),
    ("rad", "deg", "rev"),
    ("N", "kN", "lbf"),
    ("Pa", "bar", "kPa"),
    ("A", "mA"),
)


@dataclass(frozen=True, slots=True)
class GUnit:
    """A spelled unit: atoms with rational exponents, in a fixed order."""

    atoms: tuple[tuple[str, Fraction], ...] = ()

    @staticmethod
    def of(*pairs) -> "GUnit":
        return GUnit._make({a: Fraction(e) for a, e in pairs})

    @staticmethod
    def _make(exps: dict) -> "GUnit":
        return GUnit(tuple(sorted((a, e) for a, e in exps.items() if e != 0)))

    def __mul__(self, o: "GUnit") -> "GUnit":
        exps = dict(self.atoms)
        for a, e in o.atoms:
            exps[a] = exps.get(a, Fraction(0)) + e
        return GUnit._make(exps)

    def __truediv__(self, o: "GUnit") -> "GUnit":
        return self * o**-1

    def __pow__(self, r) -> "GUnit":
        return GUnit._make({a: e * Fraction(r) for a, e in self.atoms})

    def meaning(self, atoms: dict[str, Meaning]) -> Meaning:
        result = Meaning.of({})
        for a, e in self.atoms:
            result = result * atoms[a] ** e
        return result

    def spell(self) -> str:
        """Source text: `km*s^-2` is spelled `km/s^2`; no atoms is `1`."""
        pos = [_atom(a, e) for a, e in self.atoms if e > 0]
        neg = [_atom(a, -e) for a, e in self.atoms if e < 0]
        text = "*".join(pos) or "1"
        return text + "".join("/" + n for n in neg)

    @property
    def bare(self) -> bool:
        return not self.atoms


def _atom(a: str, e: Fraction) -> str:
    if e == 1:
        return a
    if e.denominator == 1:
        return f"{a}^{e.numerator}"
    return f"{a}^({e.numerator}/{e.denominator})"


ONE = GUnit()
