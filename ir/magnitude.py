"""Exact unit scales: a product of primes and pi raised to rational powers (as mp-units does).

ft = 2^-2 * 3 * 5^-4 * 127 (0.3048), deg = pi * 2^-2 * 3^-2 * 5^-1 (pi/180); a square root of a
scale stays exact (2^(1/2)). Equality is exact; only `value()` rounds, once, to binary64.
"""

import math
from dataclasses import dataclass
from decimal import MAX_EMAX, MIN_EMIN, Context, Decimal, localcontext
from fractions import Fraction
from functools import cache
from math import gcd, isqrt

from aerolang.ir.floats import round_binary32, round_binary64
from aerolang.ir.numbers import MAX_EXACT_BITS

PI = "pi"
_PI_DIGITS = Decimal(  # 120 digits: enough for the 100-digit constant evaluation
    "3.14159265358979323846264338327950288419716939937510582097494459230781640628620899862803482534211706798214808651328230664709"
)


@dataclass(frozen=True, slots=True)
class Magnitude:
    """Factors as sorted (base, exponent) pairs; base is a prime int or PI."""

    factors: tuple[tuple[int | str, Fraction], ...] = ()

    @staticmethod
    def of(value: Fraction | int) -> "Magnitude":
        value = Fraction(value)
        if value <= 0:
            raise ValueError("a unit scale must be positive")
        exps: dict[int | str, Fraction] = {}
        for p, e in _factorize(value.numerator).items():
            exps[p] = exps.get(p, Fraction(0)) + e
        for p, e in _factorize(value.denominator).items():
            exps[p] = exps.get(p, Fraction(0)) - e
        return Magnitude._make(exps)

    @staticmethod
    def pi(power: Fraction | int = 1) -> "Magnitude":
        return Magnitude._make({PI: Fraction(power)})

    @staticmethod
    def _make(exps: dict) -> "Magnitude":
        items = [(b, e) for b, e in exps.items() if e != 0]
        items.sort(key=lambda be: (be[0] == PI, be[0] if be[0] != PI else 0))
        return Magnitude(tuple(items))

    def __mul__(self, other: "Magnitude") -> "Magnitude":
        if not other.factors or not self.factors:  # most scales are 1
            return self if not other.factors else other
        exps = dict(self.factors)
        for b, e in other.factors:
            exps[b] = exps.get(b, Fraction(0)) + e
        return Magnitude._make(exps)

    def __truediv__(self, other: "Magnitude") -> "Magnitude":
        return self * other**-1

    def __pow__(self, power: Fraction | int) -> "Magnitude":
        if not self.factors:
            return self
        return Magnitude._make({b: e * Fraction(power) for b, e in self.factors})

    @property
    def is_one(self) -> bool:
        return not self.factors

    def decades(self) -> float:
        """log10 of the scale, from the factors (the exact value may have a million digits)."""
        return sum(
            float(e) * math.log10(math.pi if isinstance(b, str) else b) for b, e in self.factors
        )

    @property
    def exact_bits(self) -> int:
        """About how many bits the exact value's numerator and denominator take together."""
        return sum(
            int(abs(e) * (2 if isinstance(b, str) else b.bit_length())) for b, e in self.factors
        )

    @property
    def rational(self) -> Fraction | None:
        """The exact value when it is rational (integer exponents, no pi) and of a size exact
        arithmetic handles (MAX_EXACT_BITS: `ft^1000000` is not computed out), else None."""
        if self.exact_bits > MAX_EXACT_BITS:
            return None
        numerator = denominator = 1
        for b, e in self.factors:
            if isinstance(b, str) or e.denominator != 1:  # pi is the one base that is not a prime
                return None
            if e > 0:
                numerator *= b ** int(e)
            else:
                denominator *= b ** int(-e)
        return Fraction(numerator, denominator)

    def value(self) -> float:
        """The nearest binary64 to the exact scale."""
        return self.rounded(64)

    def rounded(self, bits: int) -> float:
        """The binary32 or binary64 value nearest to the exact scale: rounded once, never through
        binary64 on the way to binary32."""
        exact = self.rational
        if exact is None:
            approximation = self.decimal(60)
            if approximation.adjusted() > 400:  # beyond binary64: IEEE rounds to infinity
                return math.inf
            if approximation.adjusted() < -400:
                return 0.0
            exact = Fraction(approximation)
        return round_binary32(exact) if bits == 32 else round_binary64(exact)

    def decimal(self, digits: int) -> Decimal:
        """The scale to `digits` significant digits, with an unbounded exponent: with 60, far
        closer than any binary64 rounding boundary could require for the scales of real units."""
        with localcontext() as ctx:
            ctx.prec, ctx.Emax, ctx.Emin = digits + 5, MAX_EMAX, MIN_EMIN
            total = Decimal(1)
            for b, e in self.factors:
                base = _PI_DIGITS if b == PI else Decimal(b)
                if e.denominator == 1:
                    total *= base ** int(e)
                else:
                    total *= (base.ln() * Decimal(e.numerator) / Decimal(e.denominator)).exp()
            ctx.prec = digits
            return +total

    def __str__(self) -> str:
        """`0.3048`, `1/3`, `pi/180`, `2^(1/2)`: exact, readable."""
        rational = Fraction(1)
        irrational = []
        for b, e in self.factors:
            if b != PI and e.denominator == 1:
                rational *= Fraction(b) ** int(e)
            else:
                name = "pi" if b == PI else str(b)
                irrational.append((name, e))
        num_parts: list[str] = []
        den_parts: list[str] = []
        if rational != 1 or not irrational:
            text = _decimal_or_int(rational)
            if "/" in text:
                if rational.numerator != 1 or not irrational:
                    num_parts.append(str(rational.numerator))
                den_parts.append(str(rational.denominator))
            else:
                num_parts.append(text)
        for name, e in irrational:
            target, e = (num_parts, e) if e > 0 else (den_parts, -e)
            target.append(name if e == 1 else f"{name}^{_exp(e)}")
        text = "*".join(num_parts) or "1"
        if den_parts:
            text += "/" + "/".join(den_parts)
        return text


def _exp(e: Fraction) -> str:
    return str(e.numerator) if e.denominator == 1 else f"({e.numerator}/{e.denominator})"


# A scale with more digits than this is shown to 17 significant digits (`1e300` to the power
# 1000 has 300,001; Python refuses to print an int of more than 4,300).
_MAX_EXACT_DIGITS = 1000


def _decimal_or_int(value: Fraction) -> str:
    """A terminating decimal when the denominator is 2^a*5^b, else `n/d`; beyond
    _MAX_EXACT_DIGITS digits, `3.3333333333333333e+299999`."""
    if max(value.numerator.bit_length(), value.denominator.bit_length()) > _MAX_EXACT_DIGITS * 3.33:
        quotient = Context(prec=17).divide(Decimal(value.numerator), Decimal(value.denominator))
        return format(quotient, "e")
    d = value.denominator
    for p in (2, 5):
        while d % p == 0:
            d //= p
    if d != 1:
        return f"{value.numerator}/{value.denominator}"
    if value.denominator == 1:
        return str(value.numerator)
    digits = 0
    scaled = value
    while scaled.denominator != 1:
        scaled *= 10
        digits += 1
    text = str(scaled.numerator).rjust(digits + 1, "0")
    return f"{text[:-digits]}.{text[-digits:]}"


@cache
def _factorize(n: int) -> dict[int, int]:
    factors: dict[int, int] = {}
    stack = [n]
    while stack:
        m = stack.pop()
        if m == 1:
            continue
        for p in (2, 3, 5, 7, 11, 13):
            while m % p == 0:
                factors[p] = factors.get(p, 0) + 1
                m //= p
        if m == 1:
            continue
        if _is_prime(m):
            factors[m] = factors.get(m, 0) + 1
            continue
        d = _pollard_rho(m)
        stack.extend((d, m // d))
    return factors


def _is_prime(n: int) -> bool:
    if n < 2:
        return False
    small = (2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37)
    if n in small:
        return True
    if any(n % p == 0 for p in small):
        return False
    d, r = n - 1, 0
    while d % 2 == 0:
        d //= 2
        r += 1
    for a in small:  # deterministic for n < 3.3e24; beyond that a strong probable-prime test
        x = pow(a, d, n)
        if x in (1, n - 1):
            continue
        for _ in range(r - 1):
            x = x * x % n
            if x == n - 1:
                break
        else:
            return False
    return True


def _pollard_rho(n: int) -> int:
    if isqrt(n) ** 2 == n:
        return isqrt(n)
    c = 1
    while True:
        x = y = 2
        d = 1
        while d == 1:
            x = (x * x + c) % n
            y = (y * y + c) % n
            y = (y * y + c) % n
            d = gcd(abs(x - y), n)
        if d != n:
            return d
        c += 1
