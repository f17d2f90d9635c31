"""Reading number literals exactly, without letting a pathological literal cost unbounded time.

A literal is an exact decimal (`0.1` is 1/10, rounded once where it is used). A literal with more
than MAX_EXACT_DIGITS significant digits or a decimal exponent beyond MAX_EXACT_EXPONENT is far
outside binary64's range or precision anyway; it is read as the nearest binary64 (inf or 0 beyond
the range), which is what rounding the exact value would give.
"""

import re
from fractions import Fraction
from functools import lru_cache

MAX_EXACT_DIGITS = 400
# Exact constant arithmetic keeps a rational while its numerator and denominator together need
# at most this many bits (ir/semantics.py; unit scales, ir/magnitude.py): far beyond binary64's
# range and precision, and cheap to compute with.
MAX_EXACT_BITS = 4096
MAX_EXACT_EXPONENT = 400
_NUMBER = re.compile(r"(?P<int>[0-9]+)(?:\.(?P<frac>[0-9]+))?(?:[eE](?P<exp>[+-]?[0-9]+))?")


@lru_cache(maxsize=4096)  # programs repeat their literals; parsing one exactly is not cheap
def literal_value(text: str) -> Fraction | float:
    m = _NUMBER.fullmatch(text)
    assert m is not None, text  # the lexer's number token has this form
    digits = (m.group("int") + (m.group("frac") or "")).lstrip("0")
    exponent_text = m.group("exp") or "0"
    exponent_too_large = (
        len(exponent_text.lstrip("+-0")) > 6 or abs(int(exponent_text)) > MAX_EXACT_EXPONENT
    )
    if len(digits) > MAX_EXACT_DIGITS or exponent_too_large:
        return float(text)  # correctly rounded by CPython, and fast whatever the length
    return Fraction(text)
