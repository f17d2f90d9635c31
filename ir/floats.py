"""Exact rounding of rationals to IEEE binary32/binary64, shared by every backend, so the C and
Python code start from the same bits."""

import math
import struct
from fractions import Fraction


def round_binary64(value: Fraction | float) -> float:
    """Correctly rounded (round-half-even) by CPython; beyond the largest binary64 the nearest
    IEEE value is an infinity (CPython raises OverflowError instead)."""
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def round_binary32(value: Fraction | float) -> float:
    """The binary32 value nearest to `value` (round half to even), as a Python float. A constant
    is exact (a Fraction) unless it is inf, NaN or the result of a function (a binary64 float)."""
    if isinstance(value, float) and not math.isfinite(value):
        return value
    value = Fraction(value)
    if value == 0:
        return 0.0
    sign = -1.0 if value < 0 else 1.0
    mag = abs(value)
    exponent = mag.numerator.bit_length() - mag.denominator.bit_length()
    if Fraction(2) ** exponent > mag:
        exponent -= 1
    exponent = max(exponent, -126)  # subnormals keep the minimum exponent
    scaled = mag / Fraction(2) ** (exponent - 23)
    significand = round(scaled)  # Python's round() on Fraction is round-half-even
    if significand >= 2**24:
        significand //= 2  # rounding carried into the next binade (exact: it was even)
        exponent += 1
    if exponent > 127:
        return sign * float("inf")
    return sign * float(Fraction(significand) * Fraction(2) ** (exponent - 23))


def to_binary32(x: float) -> float:
    """Round a binary64 value to binary32 (the same as C's (float)x)."""
    try:
        return struct.unpack("<f", struct.pack("<f", x))[0]
    except OverflowError:
        return float("inf") if x > 0 else float("-inf")
