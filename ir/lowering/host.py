"""What the lowering mixins (expressions, calls, typing rules, contracts) use of the body lowerer
that combines them (body.BodyLowerer): its state, its plumbing and each other's entry points,
declared once for the type checker, which then checks every mixin against it. At run time the
class adds nothing: the attributes are set by BodyLowerer, the methods defined by the mixins."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, TypeVar

from aerolang.frontend import ast
from aerolang.ir import nodes
from aerolang.ir.context import ComponentInfo, ModuleContext, ProcSig
from aerolang.ir.lowering.literals import OpenLiterals
from aerolang.ir.lowering.symbols import Symbol
from aerolang.ir.types import Enum, Type

from aerolang.diagnostics import Diagnostics, Note
from aerolang.source import Span

T = TypeVar("T")


class LoweringHost:
    m: ModuleContext
    diags: Diagnostics
    component: ComponentInfo | None
    mode: str  # "proc", "loop" or "const"
    period: nodes.Const | None
    proc: ProcSig | None
    scopes: list[dict[str, Symbol]]
    calls: list[tuple[tuple[str, ...], str, str, Span]]  # (path, component, proc, span)
    is_open: OpenLiterals
    constant_code: str  # the diagnostic for what a constant expression may not contain
    constant_what: str
    constant_why: str

    if TYPE_CHECKING:
        # body.BodyLowerer
        @property
        def unit_vars(self) -> frozenset[str]: ...
        def error(self, code: str, message: str, span: Span, *notes: Note) -> None: ...
        def emit(self, instr: nodes.Instr) -> None: ...
        def temp(self, t: Type) -> nodes.Temp: ...
        def text(self, span: Span) -> str: ...
        def sub_block(self, fn: Callable[[], T]) -> tuple[nodes.Block, T]: ...
        def declare(self, name: str, sym: Symbol) -> None: ...
        def lookup(self, name: str) -> Symbol | None: ...

        # expressions.ExpressionLowering
        def expr(self, e: ast.Expr, hint: Type | None) -> nodes.Operand: ...
        def variable(
            self, e: ast.Name | ast.Member
        ) -> tuple[nodes.Variable | nodes.ConstRef | nodes.Const | None, Symbol | None]: ...
        def _undefined(self, name: str, span: Span, detail: str = "") -> None: ...
        def _not_an_instance(self, base: ast.Name, sym: Symbol | None) -> None: ...
        def enumerator(self, e: ast.Member) -> nodes.Const | None: ...
        def enum_misuse(self, what: str, t: Enum, span: Span) -> nodes.Const: ...

        # calls.CallLowering
        def call(
            self, e: ast.Call, hint: Type | None, want_value: bool
        ) -> nodes.Operand | None: ...

        # contracts.ContractLowering
        def old(self, e: ast.Old) -> nodes.Operand: ...
        def result_value(self, e: ast.Result) -> nodes.Operand: ...

        # rules.TypingRules
        def mixed_precision(self, e: ast.Binary, lt: Type, rt: Type) -> None: ...
        def require_same_unit(
            self,
            code: str,
            a: tuple[nodes.Operand, ast.Expr],
            b: tuple[nodes.Operand, ast.Expr],
            span: Span,
            what: str,
        ) -> bool: ...
        def operand_notes(self, e: ast.Expr, value: nodes.Operand) -> list[Note]: ...
        def check_assignable(
            self,
            value: nodes.Operand,
            value_ast: ast.Expr,
            target: Type,
            span: Span,
            unit_code: str,
            target_desc: str,
            notes: Callable[[], list[Note]],
            written: str | None = None,
        ) -> bool: ...
