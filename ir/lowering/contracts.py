"""Lowering of contract clauses (docs/language.md, "Contracts"): REQUIRE, ENSURE, INVARIANT and
ASSERT, `OLD(x)` and `RESULT`, with the rules of what each clause may read (E0500).

A clause is lowered like a condition, into a block of its own that the body never runs: clauses
change no result. What a clause reads is checked on the lowered block, so the rule is stated once
over IR operands whatever expression produced them."""

from aerolang.frontend import ast
from aerolang.ir import nodes
from aerolang.ir.lowering.host import LoweringHost
from aerolang.ir.lowering.symbols import Symbol
from aerolang.ir.types import BOOL, ERROR, I32, Bool, Error, Int, List
from aerolang.ir.walk import instructions

from aerolang.diagnostics import help_, note
from aerolang.source import Span

# Where each clause kind may stand, for the message when it stands elsewhere.
_PLACE = {
    "REQUIRE": "among a component's members or before the first statement of a PROC",
    "ENSURE": "among a component's members or before the first statement of a PROC",
    "INVARIANT": "among a component's members",
    "ASSERT": "in a PROC or LOOP body, as a statement",
}


class ContractLowering(LoweringHost):
    """Mixed into BodyLowerer. `clause_kind` is the kind of the clause being lowered, and
    `clause_owner` "component" or "proc", while one is; None otherwise."""

    clause_kind: str | None = None
    clause_owner: str | None = None

    def old(self, e: ast.Old) -> nodes.Operand:
        if self.clause_kind != "ENSURE" or self.clause_owner != "component":
            self.error(
                "E0500",
                "OLD(...) may be used only in a component's ENSURE",
                e.span,
                help_("OLD(x) is the value x had before the step that the ENSURE is checked after"),
            )
            return nodes.Const(0, ERROR)
        var, sym = self.variable(e.name)
        if var is None:
            return nodes.Const(0, ERROR)
        if not (
            isinstance(var, nodes.FieldRef)
            and var.path == ()
            and var.kind in ("STATE", "OUTPUT")
            and not isinstance(var.type, List)
        ):
            self.error(
                "E0500",
                f"OLD takes a STATE or OUTPUT of this component, but '{e.name.name}' is "
                f"{_what(var, sym)}",
                e.name.span,
                *([note("declared here", sym.span)] if sym is not None else []),
            )
            return nodes.Const(0, ERROR)
        return nodes.Old(var)

    def result_value(self, e: ast.Result) -> nodes.Operand:
        if self.clause_kind != "ENSURE" or self.clause_owner != "proc":
            self.error(
                "E0500",
                "RESULT may be used only in a PROC's ENSURE",
                e.span,
                help_("RESULT is the value the PROC returns"),
            )
            return nodes.Const(0, ERROR)
        assert self.proc is not None  # a PROC's ENSURE is lowered with its signature
        result = self.proc.result
        if result is None:
            self.error(
                "E0500",
                f"RESULT in PROC '{self.proc.name}', which returns nothing",
                e.span,
                note(f"'{self.proc.name}' is declared here", self.proc.span),
            )
            return nodes.Const(0, ERROR)
        return nodes.Result(result)

    def clause_stmt(self, s: ast.Clause) -> None:
        """A clause met among a body's statements: an ASSERT, or one in the wrong place."""
        if s.kind != "ASSERT":
            self.error(
                "E0500",
                f"{s.kind} cannot stand here: it belongs {_PLACE[s.kind]}",
                s.span,
                *(
                    [help_("move it before the PROC's first statement")]
                    if self.mode == "proc" and s.kind != "INVARIANT"
                    else []
                ),
            )
            return
        clause = self.clause(s, "body")
        if clause is not None:
            self.emit(nodes.Assert(clause, s.span))

    def clause(self, s: ast.Clause, owner: str) -> nodes.Clause | None:
        """Lower one clause; `owner` is "component", "proc" (a PROC's leading clause) or "body"."""
        if s.range is not None and s.kind in ("REQUIRE", "ASSERT"):
            self.error(
                "E0500",
                f"{_a(s.kind)} cannot quantify over a range",
                s.range.span,
                help_("only an INVARIANT or an ENSURE may say `FOR i IN a..b: ...`"),
            )
            return None
        saved = self.clause_kind, self.clause_owner
        self.clause_kind, self.clause_owner = s.kind, owner
        errors_before = len(self.diags.items)
        self.scopes.append({})
        try:
            clause_range = self._clause_range(s.range) if s.range is not None else None
            block, condition = self.sub_block(lambda: self.expr(s.condition, BOOL))
        finally:
            self.scopes.pop()
            self.clause_kind, self.clause_owner = saved
        if not isinstance(condition.type, (Bool, Error)):
            self.error(
                "E0203",
                f"{_a(s.kind)} condition must be BOOL, but this is {condition.type}",
                s.condition.span,
                help_("compare it, e.g. `x > 0`"),
            )
        self._check_reads(s, owner, block, condition)
        if any(d.severity == "error" for d in self.diags.items[errors_before:]):
            return None
        self.m.clause_count += 1
        return nodes.Clause(
            self.m.clause_count,
            s.kind,
            self.text(s.condition.span),
            clause_range,
            block,
            condition,
            s.span,
        )

    def _clause_range(self, r: ast.ClauseRange) -> nodes.ClauseRange | None:
        bounds = []
        for e in (r.start, r.stop):
            value = self.m.evaluate(e, I32)
            if value is not None and not isinstance(value.type, Int):
                self.error("E0203", f"a range bound must be I32, but this is {value.type}", e.span)
                value = None
            bounds.append(value)
        var = nodes.Local(r.var, I32)
        self.declare(r.var, Symbol("loopvar", var, I32, r.var_span, "I32"))
        if bounds[0] is None or bounds[1] is None:
            return None
        return nodes.ClauseRange(var, int(bounds[0].value), int(bounds[1].value))

    def _check_reads(
        self, s: ast.Clause, owner: str, block: nodes.Block, condition: nodes.Operand
    ) -> None:
        """What the clause reads and calls, against the rules for its kind (docs/language.md, "Contracts")."""
        reported: set[str] = set()
        for instr in instructions(block):
            if isinstance(instr, nodes.ProcCall):
                self.error(
                    "E0500",
                    f"{_a(s.kind)} condition cannot call a PROC ('{instr.proc}')",
                    instr.span,
                    help_("conditions may use built-in functions only; compute it in a LET"),
                )
            for op in _operands(instr):
                self._check_operand(s, owner, op, instr.span, reported)
        self._check_operand(s, owner, condition, s.condition.span, reported)

    def _check_operand(self, s: ast.Clause, owner: str, op, span: Span, reported: set[str]) -> None:
        if not isinstance(op, nodes.FieldRef):
            return
        name = ".".join((*op.path, op.name))
        if name in reported:
            return
        problem = None
        if isinstance(op.type, List):
            problem = f"{_a(s.kind)} condition cannot use the LIST '{name}'"
        elif owner == "component" and s.kind == "REQUIRE":
            if op.path or op.kind not in ("INPUT", "PARAM"):
                problem = (
                    f"a component's REQUIRE may read only its INPUTs and PARAMs, "
                    f"but '{name}' is {_article(op.kind)}"
                    + (" of a sub-instance" if op.path else "")
                )
        elif owner == "component" and s.kind == "INVARIANT" and op.kind == "INPUT" and not op.path:
            problem = f"an INVARIANT may read PARAMs, STATE and OUTPUTs, but '{name}' is an INPUT"
        if problem is not None:
            reported.add(name)
            self.error("E0500", problem, _name_span(s.condition, op) or span)


def _name_span(e, ref: nodes.FieldRef) -> Span | None:
    """Where the condition names `ref`, for the caret (the instruction's span is its operator)."""
    stack = [e]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Member) and (node.base.name, node.member) == (*ref.path, ref.name):
            return node.span
        if isinstance(node, ast.Name) and not ref.path and node.name == ref.name:
            return node.span
        if isinstance(node, ast.Old):
            continue
        for child in getattr(node, "__slots__", ()):
            value = getattr(node, child)
            if isinstance(value, tuple):
                stack.extend(
                    reversed([v.value if isinstance(v, ast.Argument) else v for v in value])
                )
            elif hasattr(value, "span") and not isinstance(value, Span):
                stack.append(value)
    return None


def _operands(instr: nodes.Instr) -> tuple:
    match instr:
        case nodes.BinOp(left=a, right=b):
            return (a, b)
        case nodes.UnOp(operand=a) | nodes.Convert(operand=a) | nodes.Cast(operand=a):
            return (a,)
        case nodes.Call(args=args) | nodes.ProcCall(args=args):
            return args
        case nodes.Load(pool=p, index=i):
            return (p, i)
        case nodes.Logical(left=a, right=b):
            return (a, b)
    return ()


def _a(kind: str) -> str:
    return ("an " if kind[0] in "AEIOU" else "a ") + kind


def _article(kind: str) -> str:
    return {"PARAM": "a PARAM", "INPUT": "an INPUT", "OUTPUT": "an OUTPUT", "STATE": "a STATE"}.get(
        kind, kind
    )


def _what(var, sym: Symbol | None) -> str:
    if isinstance(var, nodes.FieldRef):
        return _article(var.kind) + (" of a sub-instance" if var.path else "")
    if sym is not None and sym.kind == "const":
        return "a CONST"
    return "a local value"
