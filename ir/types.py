"""AeroLang value types: quantities (F32@unit, F64@unit), I32, BOOL, ENUMs, POOL<T, N>, LIST<T>."""

from dataclasses import dataclass

from aerolang.ir.units import ONE, Unit, format_unit


@dataclass(frozen=True, slots=True)
class Float:
    bits: int  # 32 or 64
    unit: Unit = ONE

    def __str__(self) -> str:
        return f"F{self.bits}" if self.unit.is_one else f"F{self.bits}@{format_unit(self.unit)}"


@dataclass(frozen=True, slots=True)
class Int:
    def __str__(self) -> str:
        return "I32"


@dataclass(frozen=True, slots=True)
class Bool:
    def __str__(self) -> str:
        return "BOOL"


@dataclass(frozen=True, slots=True)
class Enum:
    """An ENUM of a module: its values are the indices 0, 1, ... of `members`; only `==`, `!=` and
    assignment apply (docs/language.md, "ENUM")."""

    module: str  # the declaring module's name (dotted for an imported module)
    name: str
    members: tuple[str, ...]

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True, slots=True)
class Pool:
    element: "Scalar"
    size: int

    def __str__(self) -> str:
        return f"POOL<{self.element}, {self.size}>"


@dataclass(frozen=True, slots=True)
class List:
    element: "Scalar"

    def __str__(self) -> str:
        return f"LIST<{self.element}>"


@dataclass(frozen=True, slots=True)
class Error:
    """The type of an expression that already has a diagnostic: compatible with everything, so
    one mistake is reported once, not again at every use."""

    def __str__(self) -> str:
        return "<error>"


Scalar = Float | Int | Bool | Enum
Type = Float | Int | Bool | Enum | Pool | List | Error

F32 = Float(32)
F64 = Float(64)
I32 = Int()
BOOL = Bool()
ERROR = Error()
