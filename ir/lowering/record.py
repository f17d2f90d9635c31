"""What the lowering saw, kept for tools (the language server): the type of each expression and
the symbol each name resolved to, by source span. Off (None) for a normal compilation."""

from dataclasses import dataclass, field

from aerolang.ir.lowering.symbols import Symbol
from aerolang.ir.types import Type

from aerolang.source import Span


@dataclass(slots=True)
class LoweringRecord:
    expressions: list[tuple[Span, Type]] = field(default_factory=list)
    # Each reference to a name and each declaration of a local, with the symbol it stands for.
    names: list[tuple[Span, str, Symbol]] = field(default_factory=list)
