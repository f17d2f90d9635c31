"""What a name in a body refers to."""

from dataclasses import dataclass

from aerolang.ir import nodes
from aerolang.ir.types import Type

from aerolang.source import Span


@dataclass(frozen=True, slots=True)
class Symbol:
    kind: str  # local, param, loopvar, field, const, instance
    operand: nodes.Operand | None
    type: Type
    span: Span
    written: str  # the type as the user wrote it, for notes
    component: str | None = None  # for instances: the component name
