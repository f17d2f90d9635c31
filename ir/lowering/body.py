"""Lowering of PROC and LOOP bodies (and constant expressions) to typed three-address IR.

This is where types are inferred: a LET takes the type of its value, a literal takes the
precision (and, for zero, the unit) its context needs, and a generic PROC's unit variables are
solved at each call. The rules themselves (T-ADD, T-MUL, T-DIV, assignment, calls) are checked
here as each instruction is built, so each diagnostic points at the operator or operand at fault.
"""

from collections.abc import Callable
from functools import partial
from typing import TypeVar

from aerolang.frontend import ast
from aerolang.ir import nodes
from aerolang.ir.context import ComponentInfo, ModuleContext, ProcSig
from aerolang.ir.lowering.calls import CallLowering
from aerolang.ir.lowering.contracts import ContractLowering
from aerolang.ir.lowering.expressions import ExpressionLowering
from aerolang.ir.lowering.literals import OpenLiterals
from aerolang.ir.lowering.rules import TypingRules
from aerolang.ir.lowering.symbols import Symbol
from aerolang.ir.types import BOOL, ERROR, I32, Bool, Error, Int, List, Pool, Type

from aerolang.diagnostics import Diagnostics, Note, help_, note
from aerolang.source import Span

T = TypeVar("T")
READ_ONLY = {"PARAM": "a PARAM", "INPUT": "an INPUT"}


class BodyLowerer(ExpressionLowering, CallLowering, TypingRules, ContractLowering):
    """Lowers one body. `mode` is "proc", "loop" or "const" (a constant expression). Statements and
    scopes are here; expressions, calls and the typing rules are in the mixins beside this file."""

    def __init__(
        self,
        module: ModuleContext,
        component: ComponentInfo | None,
        mode: str,
        period: nodes.Const | None = None,
        proc: ProcSig | None = None,
    ):
        self.m = module
        self.diags: Diagnostics = module.diags
        self.component = component
        self.mode = mode
        self.period = period
        self.proc = proc
        self.blocks: list[list[nodes.Instr]] = [[]]
        self.scopes: list[dict[str, Symbol]] = [{}]
        self.next_temp = 0
        self.calls: list[
            tuple[tuple[str, ...], str, str, Span]
        ] = []  # (path, component, proc, span)
        self.is_open = OpenLiterals()
        self.loop_depth = 0  # FOR and WHILE bodies around the statement (for BREAK)
        # In "const" mode: the code and the words for a name that is not a constant (E0206).
        self.constant_code, self.constant_what = "E0206", "a constant expression"
        self.constant_why = ""  # why it must be one, for the note

    # --- plumbing ---------------------------------------------------------------------------

    def error(self, code: str, message: str, span: Span, *notes: Note) -> None:
        self.diags.error(code, message, span, *notes)

    def emit(self, instr: nodes.Instr) -> None:
        self.blocks[-1].append(instr)

    def temp(self, t: Type) -> nodes.Temp:
        self.next_temp += 1
        return nodes.Temp(self.next_temp, t)

    def text(self, span: Span) -> str:
        return self.m.snippet(span)

    def block(self, stmts) -> nodes.Block:
        self.blocks.append([])
        self.scopes.append({})
        for s in stmts:
            self.stmt(s)
        self.scopes.pop()
        return nodes.Block(tuple(self.blocks.pop()))

    def loop_body(self, stmts) -> nodes.Block:
        self.loop_depth += 1
        try:
            return self.block(stmts)
        finally:
            self.loop_depth -= 1

    def sub_block(self, fn: Callable[[], T]) -> tuple[nodes.Block, T]:
        """Run `fn` with instructions collected into their own block (conditions, AND/OR)."""
        self.blocks.append([])
        result = fn()
        return nodes.Block(tuple(self.blocks.pop())), result

    def declare(self, name: str, sym: Symbol) -> None:
        existing = self.lookup(name)
        if existing is not None and existing.kind in (
            "local",
            "param",
            "loopvar",
            "field",
            "instance",
            "const",
        ):
            self.error(
                "E0201",
                f"'{name}' is already defined",
                sym.span,
                note("first defined here", existing.span),
            )
            return
        self.scopes[-1][name] = sym
        if self.m.record is not None:
            self.m.record.names.append((sym.span, name, sym))

    def lookup(self, name: str) -> Symbol | None:
        for scope in reversed(self.scopes):
            if name in scope:
                return scope[name]
        if self.component is not None:
            sym = self.component.symbol(name)
            if sym is not None:
                return sym
        return self.m.const_symbol(name)

    # --- statements -------------------------------------------------------------------------

    def stmt(self, s: ast.Stmt) -> None:
        self.m.position = s.span  # where an internal compiler error would be reported
        match s:
            case ast.Let():
                self.let(s)
            case ast.Assign():
                self.assign(s)
            case ast.If():
                self.if_(s)
            case ast.For():
                self.for_(s)
            case ast.While():
                cond_block, cond = self.sub_block(lambda: self.condition(s.condition))
                body = self.loop_body(s.body)
                self.emit(nodes.While(cond_block, cond, body, s.span))
            case ast.Break():
                if not self.loop_depth:
                    self.error(
                        "E0001",
                        "BREAK outside a FOR or WHILE",
                        s.span,
                        help_("BREAK leaves the innermost FOR or WHILE; to leave a PROC, RETURN"),
                    )
                else:
                    self.emit(nodes.Break(s.span))
            case ast.Return():
                self.return_(s)
            case ast.ExprStmt(call=call):
                self.call(call, None, want_value=False)
            case ast.Clause():
                self.clause_stmt(s)

    def let(self, s: ast.Let) -> None:
        declared = self.m.resolve_type(s.type, self.unit_vars) if s.type is not None else None
        value = self.expr(s.value, declared)
        t = declared if declared is not None else value.type
        if declared is not None:
            assert s.type is not None  # declared comes from it
            type_span = s.type.span
            self.check_assignable(
                value,
                s.value,
                declared,
                s.value.span,
                "E0101",
                f"'{s.name}'",
                lambda: [note(f"'{s.name}' is declared {self.text(type_span)}", type_span)],
                self.text(type_span),
            )
        if isinstance(t, (Pool, List)):
            self.error("E0203", "a LET cannot hold a whole POOL or LIST", s.span)
            t = ERROR
        local = nodes.Local(s.name, t)
        written = self.text(s.type.span) if s.type is not None else str(t)
        self.declare(s.name, Symbol("local", local, t, s.name_span, written))
        self.emit(nodes.Declare(local, value, s.span))

    def assign(self, s: ast.Assign) -> None:
        target = s.target
        if isinstance(target, ast.Index):
            access = self.pool_access(target)
            if access is None:
                self.expr(s.value, None)
                return
            pool, index = access
            elem = pool.type.element if isinstance(pool.type, (Pool, List)) else ERROR
            if isinstance(pool, nodes.FieldRef):
                self.check_writable(pool, target.base, s.target.span)
            value = self.expr(s.value, elem)
            self.check_assignable(
                value,
                s.value,
                elem,
                s.value.span,
                "E0101",
                f"an element of '{self.text(target.base.span)}'",
                list,
            )
            self.emit(nodes.Store(pool, index, value, s.span))
            return
        var, sym = self.variable(target)
        if var is None:
            self.expr(s.value, None)
            return
        if isinstance(var.type, (Pool, List)):
            self.error("E0203", "a whole POOL cannot be assigned; assign its elements", target.span)
            return
        self.check_writable(var, target, target.span, sym)
        value = self.expr(s.value, var.type)
        self.check_assignable(
            value,
            s.value,
            var.type,
            s.value.span,
            "E0101",
            f"'{self.text(target.span)}'",
            lambda: self.decl_notes(target, sym),
            sym.written if sym is not None else None,
        )
        if isinstance(var, (nodes.Local, nodes.FieldRef)):  # a CONST or ENUM value: reported above
            self.emit(nodes.Copy(var, value, s.span))

    def check_writable(self, var, target, span: Span, sym: Symbol | None = None) -> None:
        name = self.text(target.span) if hasattr(target, "span") else str(target)
        if isinstance(var, nodes.FieldRef):
            if var.path:
                if var.kind != "INPUT":
                    self.error(
                        "E0202",
                        f"'{name}' is {_article(var.kind)} of the sub-instance and is read-only to its parent",
                        span,
                        help_("a parent may write only the INPUTs of its sub-instances"),
                    )
                return
            if var.kind in READ_ONLY:
                self.error(
                    "E0202",
                    f"cannot write to '{name}': it is {READ_ONLY[var.kind]}",
                    span,
                    *self.decl_notes(target, sym),
                    help_(
                        "PARAMs are set when an instance is made"
                        if var.kind == "PARAM"
                        else "INPUTs are written by the environment before each step"
                    ),
                )
            return
        if sym is not None and sym.kind in ("param", "loopvar", "const"):
            what = {"param": "a PROC parameter", "loopvar": "a FOR variable", "const": "a CONST"}[
                sym.kind
            ]
            self.error(
                "E0202",
                f"cannot write to '{name}': it is {what}",
                span,
                note("declared here", sym.span),
                *(
                    [help_(f"copy it first: LET {name}_value = {name}")]
                    if sym.kind == "param"
                    else []
                ),
            )

    def if_(self, s: ast.If) -> None:
        branches = []
        for br in s.branches:
            cond_block, cond = self.sub_block(partial(self.condition, br.condition))
            branches.append(nodes.Branch(cond_block, cond, self.block(br.body), br.span))
        orelse = self.block(s.orelse) if s.orelse is not None else None
        self.emit(nodes.If(tuple(branches), orelse, s.span))

    def for_(self, s: ast.For) -> None:
        def bounds():
            return self.expr(s.start, I32), self.expr(s.stop, I32)

        bounds_block, (start, stop) = self.sub_block(bounds)
        for bound, e in ((start, s.start), (stop, s.stop)):
            if not isinstance(bound.type, (Int, Error)):
                self.error("E0203", f"FOR bounds must be I32, but this is {bound.type}", e.span)
        var = nodes.Local(s.var, I32)
        self.scopes.append({})
        self.declare(s.var, Symbol("loopvar", var, I32, s.var_span, "I32"))
        body = self.loop_body(s.body)
        self.scopes.pop()
        self.emit(nodes.For(var, start, stop, bounds_block, body, s.span))

    def return_(self, s: ast.Return) -> None:
        result = self.proc.result if self.proc is not None else None
        if s.value is None:
            if result is not None:
                self.error("E0205", f"RETURN needs a value of type {result}", s.span)
            self.emit(nodes.Return(None, s.span))
            return
        value = self.expr(s.value, result)
        if self.mode != "proc" or result is None:
            what = (
                "a LOOP"
                if self.mode == "loop" or self.proc is None
                else f"PROC '{self.proc.name}', which declares no result"
            )
            self.error(
                "E0106",
                f"RETURN with a value in {what}",
                s.value.span,
                *(
                    [help_(f"declare the result: PROC {self.proc.name}(...) -> {value.type}")]
                    if self.proc
                    else []
                ),
            )
            self.emit(nodes.Return(None, s.span))
            return
        proc = self.proc
        assert proc is not None  # result comes from it
        self.check_assignable(
            value,
            s.value,
            result,
            s.value.span,
            "E0106",
            "the PROC's result",
            lambda: [note(f"'{proc.name}' is declared to return {proc.result_written}", proc.span)],
            proc.result_written,
        )
        self.emit(nodes.Return(value, s.span))

    def condition(self, e: ast.Expr) -> nodes.Operand:
        value = self.expr(e, BOOL)
        if not isinstance(value.type, (Bool, Error)):
            self.error(
                "E0203",
                f"a condition must be BOOL, but this is {value.type}",
                e.span,
                help_("compare it, e.g. `x > 0`"),
            )
        return value

    # --- expressions --------------------------------------------------------------------------

    @property
    def unit_vars(self) -> frozenset[str]:
        return frozenset(self.proc.unit_vars) if self.proc is not None else frozenset()


def _article(kind: str) -> str:
    return {"PARAM": "a PARAM", "INPUT": "an INPUT", "OUTPUT": "an OUTPUT", "STATE": "a STATE"}[
        kind
    ]
