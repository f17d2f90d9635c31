"""Run-time support imported by the Python that `aerolangc --target py` generates.

Only what plain Python operators get wrong lives here (docs/language.md, "Execution model"): I32 wrap-around,
floor division and modulo with x/0 = x%0 = 0, IEEE division by zero, I32() conversion, binary32
rounding for `--exact`, math functions that return inf/nan where the math module raises, and the
bounds-checked POOL/LIST containers. The non-IEEE rules come from aerolang.ir.semantics, so the
constant evaluator and generated code cannot disagree.
"""

import math
import struct
from operator import attrgetter, index

from aerolang.ir.semantics import (
    I32_MAX,
    I32_MIN,
    float_div,
    floor_div_i32,
    floor_mod_i32,
    i32_from_float,
    table_lookup,
    wrap_i32,
)

__all__ = [
    "I32_MAX",
    "I32_MIN",
    "ContractError",
    "List",
    "Pool",
    "PoolIndexError",
    "acos",
    "asin",
    "atan",
    "atan2",
    "binary32_field",
    "bool_field",
    "cos",
    "exp",
    "f32",
    "float_div",
    "floor",
    "floor_div_i32",
    "floor_mod_i32",
    "hypot",
    "i32_field",
    "i32_from_float",
    "inf",
    "isfinite",
    "isnan",
    "log",
    "sin",
    "sqrt",
    "table_lookup",
    "tan",
    "wrap_i32",
]

inf = math.inf
isnan = math.isnan
isfinite = math.isfinite
atan = math.atan  # total on binary64: never raises
atan2 = math.atan2
hypot = math.hypot

_binary32 = struct.Struct("<f")
_pack32 = _binary32.pack
_unpack32 = _binary32.unpack


def f32(x: float) -> float:
    """Round to the nearest binary32 (ties to even), as C's (float)x: the --exact mode's rounding."""
    try:
        return _unpack32(_pack32(x))[0]
    except OverflowError:  # rounds beyond FLT_MAX: IEEE gives an infinity of the same sign
        return math.copysign(inf, x)


def binary32_field(slot: str) -> property:
    """Under --exact, an F32 PARAM or INPUT: what the environment writes is stored rounded to
    binary32 in `slot`, as C stores a float; reading it is a C-level attribute fetch."""

    def store(obj, value: float) -> None:
        setattr(obj, slot, f32(value))

    return property(attrgetter(slot), store)


def i32_field(slot: str) -> property:
    """An I32 PARAM or INPUT: the environment may store what a C int32_t holds, nothing else, as
    the cffi loader's field refuses it (TypeError for a float, OverflowError beyond the range);
    reading it is a C-level attribute fetch, and the generated code reads the slot itself."""

    def store(obj, value) -> None:
        number = index(value)  # TypeError for 1.5, as cffi gives
        if not -(2**31) <= number < 2**31:
            raise OverflowError(f"integer {number} does not fit I32")
        setattr(obj, slot, number)

    return property(attrgetter(slot), store)


def bool_field(slot: str) -> property:
    """A BOOL PARAM or INPUT: True, False, 1 or 0 (stored as a bool), as cffi's `bool` field."""

    def store(obj, value) -> None:
        number = index(value)
        if number not in (0, 1):
            raise OverflowError(f"integer {number} does not fit BOOL")
        setattr(obj, slot, number == 1)

    return property(attrgetter(slot), store)


# Math-module functions for the default (fast) mode. The math module raises ValueError or
# OverflowError where IEEE-754 returns a NaN or an infinity; these return the IEEE value.


def sqrt(x: float) -> float:
    return math.sqrt(x) if x >= 0.0 else math.nan  # NaN falls through to the else branch too


def sin(x: float) -> float:
    return math.sin(x) if x - x == 0.0 else math.nan  # inf - inf and nan - nan are NaN


def cos(x: float) -> float:
    return math.cos(x) if x - x == 0.0 else math.nan


def tan(x: float) -> float:
    return math.tan(x) if x - x == 0.0 else math.nan


def asin(x: float) -> float:
    return math.asin(x) if -1.0 <= x <= 1.0 else math.nan


def acos(x: float) -> float:
    return math.acos(x) if -1.0 <= x <= 1.0 else math.nan


def exp(x: float) -> float:
    try:
        return math.exp(x)
    except OverflowError:
        return inf


def log(x: float) -> float:
    if x > 0.0:
        return math.log(x)
    if x == 0.0:
        return -inf  # both signs of zero
    return math.nan  # negative or NaN


def floor(x: float) -> float:
    """IEEE floor as a float: keeps inf, NaN and the sign of zero (math.floor returns an int)."""
    if x - x != 0.0:  # inf or NaN
        return x
    result = float(math.floor(x))
    return result if result != 0.0 else math.copysign(0.0, x)


# --- POOL and LIST ----------------------------------------------------------------------------


class ContractError(AssertionError):
    """--contracts check: a REQUIRE, ENSURE, INVARIANT or ASSERT does not hold (the message names
    it: kind, id, source line and the condition as written)."""


class PoolIndexError(IndexError):
    """An index outside a POOL or LIST: outside @EMBEDDED code this is a run-time error."""


class Pool:
    """A POOL<T, N>: N elements, fixed length. Indexing checks 0 <= index < N (a negative index
    never counts from the end). Generated code uses `get`/`set` with the source line of the access
    (or `items` directly where @EMBEDDED has proved every index in range); the environment uses
    `pool[i]`. `convert` rounds values the environment writes (binary32 under --exact)."""

    __slots__ = ("_convert", "items", "name", "source")
    kind = "POOL"

    def __init__(self, name: str, source: str, size: int, init, convert=None, values=None) -> None:
        self.name = name
        self.source = source
        self._convert = convert
        if values is None:
            self.items = [init] * size
            return
        items = [v if convert is None else convert(v) for v in values]
        if len(items) != size:
            raise ValueError(
                f"{self.kind} '{name}' holds {size} elements, but {len(items)} values were given"
            )
        self.items = items

    def _error(self, index, line: int | None) -> PoolIndexError:
        where = f"{self.source}:{line}: " if line is not None else ""
        if isinstance(index, int):
            return PoolIndexError(
                f"{where}index {index} is outside {self.kind} '{self.name}' "
                f"(valid indices 0..{len(self.items) - 1}, length {len(self.items)})"
            )
        return PoolIndexError(
            f"{where}{self.kind} '{self.name}' is indexed by an int, not {type(index).__name__}"
        )

    def get(self, index: int, line: int):
        if index.__class__ is not int or not 0 <= index < len(self.items):
            raise self._error(index, line)
        return self.items[index]

    def set(self, index: int, value, line: int) -> None:
        if index.__class__ is not int or not 0 <= index < len(self.items):
            raise self._error(index, line)
        self.items[index] = value

    def __getitem__(self, index: int):
        if index.__class__ is not int or not 0 <= index < len(self.items):
            raise self._error(index, None)
        return self.items[index]

    def __setitem__(self, index: int, value) -> None:
        if index.__class__ is not int or not 0 <= index < len(self.items):
            raise self._error(index, None)
        self.items[index] = value if self._convert is None else self._convert(value)

    def __len__(self) -> int:
        return len(self.items)

    def __iter__(self):
        return iter(self.items)

    def __repr__(self) -> str:
        return f"{self.kind}({self.name}: {self.items!r})"


class List(Pool):
    """A LIST<T>: like a POOL, but it starts empty and the environment may grow it."""

    __slots__ = ()
    kind = "LIST"

    def __init__(self, name: str, source: str, convert=None) -> None:
        super().__init__(name, source, 0, None, convert)

    def append(self, value) -> None:
        self.items.append(value if self._convert is None else self._convert(value))

    def extend(self, values) -> None:
        for value in values:
            self.append(value)

    def clear(self) -> None:
        self.items.clear()
