"""The built-in unit atoms and SI prefixes of docs/language.md, "Units", and name lookup."""

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

from aerolang.ir.magnitude import Magnitude
from aerolang.ir.units import ONE, Unit

_b = Unit.base
_N = _b("kg") * _b("m") / _b("s") ** 2
_J = _N * _b("m")
_W = _J / _b("s")
_C = _b("A") * _b("s")
_V = _W / _b("A")
_Wb = _V * _b("s")
_PI = Unit.scaled(Magnitude.pi())
_LB = Unit.scaled(Fraction("0.45359237"), _b("kg"))
_LBF = _LB * Unit.scaled(Fraction("9.80665"), _b("m") / _b("s") ** 2)
_IN = Unit.scaled(Fraction("0.0254"), _b("m"))

COHERENT: dict[str, Unit] = {
    "m": _b("m"),
    "kg": _b("kg"),
    "s": _b("s"),
    "A": _b("A"),
    "K": _b("K"),
    "mol": _b("mol"),
    "cd": _b("cd"),
    "N": _N,
    "Pa": _N / _b("m") ** 2,
    "J": _J,
    "W": _W,
    "C": _C,
    "V": _V,
    "F": _C / _V,
    "ohm": _V / _b("A"),
    "S": _b("A") / _V,
    "Wb": _Wb,
    "T": _Wb / _b("m") ** 2,
    "H": _Wb / _b("A"),
    "Hz": ONE / _b("s"),
    "rad": ONE,
    "sr": ONE,
    "lm": _b("cd"),
    "lx": _b("cd") / _b("m") ** 2,
    "Bq": ONE / _b("s"),
    "Gy": _J / _b("kg"),
    "Sv": _J / _b("kg"),
    "kat": _b("mol") / _b("s"),
}

SCALED: dict[str, Unit] = {
    "g": Unit.scaled(Fraction(1, 1000), _b("kg")),
    "min": Unit.scaled(60, _b("s")),
    "h": Unit.scaled(3600, _b("s")),
    "deg": _PI * Unit.scaled(Fraction(1, 180)),
    "rev": _PI * Unit.scaled(2),
    "rpm": _PI * Unit.scaled(Fraction(1, 30), ONE / _b("s")),
    "L": Unit.scaled(Fraction(1, 1000), _b("m") ** 3),
    "bar": Unit.scaled(100000, _N / _b("m") ** 2),
    "ft": Unit.scaled(Fraction("0.3048"), _b("m")),
    "in": _IN,
    "mi": Unit.scaled(Fraction("1609.344"), _b("m")),
    "nmi": Unit.scaled(1852, _b("m")),
    "kt": Unit.scaled(Fraction(1852, 3600), _b("m") / _b("s")),
    "lb": _LB,
    "lbf": _LBF,
    "psi": _LBF / _IN**2,
}

# Greek capital omega and the OHM SIGN (U+2126, which looks the same) both mean ohm; µ (and the
# Greek μ people type for it) are prefix spellings of u.
ALIASES = {"\u03a9": "ohm", "\u2126": "ohm"}

PREFIXES: dict[str, int] = {
    "q": -30,
    "r": -27,
    "y": -24,
    "z": -21,
    "a": -18,
    "f": -15,
    "p": -12,
    "n": -9,
    "u": -6,
    "µ": -6,
    "μ": -6,
    "m": -3,
    "c": -2,
    "d": -1,
    "da": 1,
    "h": 2,
    "k": 3,
    "M": 6,
    "G": 9,
    "T": 12,
    "P": 15,
    "E": 18,
    "Z": 21,
    "Y": 24,
    "R": 27,
    "Q": 30,
}
PREFIXABLE = (set(COHERENT) - {"kg"}) | {"g", "L", "bar"}

OFFSET_UNITS = {"degC", "degF", "°C", "°F", "celsius", "fahrenheit", "Celsius", "Fahrenheit"}


@dataclass(frozen=True, slots=True)
class LookupError_:
    """Why a unit name did not resolve: the E0107 message and an optional help line."""

    message: str
    help: str | None = None


@lru_cache(maxsize=1024)  # a program names the same few units over and over
def builtin_unit(name: str) -> Unit | LookupError_:
    """The built-in meaning of `name`: an exact atom wins over a prefix reading (`min`, `cd`)."""
    name = ALIASES.get(name, name)
    for table in (COHERENT, SCALED):
        if name in table:
            return table[name]
    if name in OFFSET_UNITS:
        return LookupError_(
            f"'{name}' is an offset unit; offset units are not units in AeroLang",
            "write temperatures in K (a temperature difference in degC is the same size as in K)",
        )
    for prefix in sorted(PREFIXES, key=len, reverse=True):
        if not name.startswith(prefix) or len(name) == len(prefix):
            continue
        rest = ALIASES.get(name[len(prefix) :], name[len(prefix) :])
        if rest in PREFIXABLE:
            base = COHERENT.get(rest) or SCALED[rest]
            return Unit.scaled(Fraction(10) ** PREFIXES[prefix], base)
        if rest in COHERENT or rest in SCALED:
            return LookupError_(
                f"the prefix '{prefix}' does not apply to '{rest}'",
                "SI prefixes apply to the coherent SI units and to g, L and bar",
            )
    return LookupError_(f"unknown unit '{name}'", _suggest(name))


def _suggest(name: str) -> str | None:
    import difflib

    known = sorted(set(COHERENT) | set(SCALED))
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
    if close:
        return f"did you mean '{close[0]}'?"
    return "declare it with `UNIT name = ...`, or use a built-in unit such as m, s, kg, N, rad"
