"""Python statements for one PROC or LOOP body, from the three-address IR.

Single-use temporaries are folded back into expressions, so `rate_cmd = saturate(KP * err + KI *
integral, RATE_MAX)` reads like its source. Folding must not change when anything happens: in the
IR a variable operand is read when its instruction runs, while Python evaluates an expression left
to right. So each statement's reads and PROC calls are listed in both orders; when a PROC call
(which may write fields) would move across a read, that statement is emitted unfolded, one
temporary per instruction in IR order. Multi-use temporaries become `_t<n>` locals.
"""

import re
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field

from aerolang.backends.python import operators
from aerolang.backends.python.limits import PYTHON_MAX_BLOCK_DEPTH
from aerolang.backends.python.operators import ATOM, Expr
from aerolang.backends.python.text import string
from aerolang.ir import nodes
from aerolang.ir.ops import Op
from aerolang.ir.walk import instructions

EXPRESSION_INSTRS = (
    nodes.BinOp,
    nodes.UnOp,
    nodes.Convert,
    nodes.Cast,
    nodes.Call,
    nodes.Lookup,
    nodes.Load,
    nodes.ProcCall,
    nodes.Logical,
)
INDENT = "    "
_ABSENT = object()
# Python refuses more than 200 nested brackets in one expression; a deeper expression is cut into
# `_t<n>` statements well before that.
MAX_NESTING = 40


class NestingError(ValueError):
    """Blocks nested deeper than Python can indent: the checker reports this first (E0400, see
    backends/python/limits.py), so reaching it means the two disagree."""


def temp_uses(block: nodes.Block) -> Counter:
    """How many times each temporary of a body is read."""
    uses: Counter = Counter()
    for instr in instructions(block):
        for op in instr_operands(instr):
            if isinstance(op, nodes.Temp):
                uses[op.id] += 1
    return uses


def instr_operands(instr) -> tuple:
    match instr:
        case nodes.BinOp(left=a, right=b):
            return (a, b)
        case (
            nodes.UnOp(operand=a)
            | nodes.Convert(operand=a)
            | nodes.Cast(operand=a)
            | nodes.Lookup(operand=a)
        ):
            return (a,)
        case nodes.Call(args=args) | nodes.ProcCall(args=args):
            return args
        case nodes.Load(index=i):
            return (i,)
        case nodes.Store(index=i, value=v):
            return (i, v)
        case nodes.Copy(value=v) | nodes.Declare(value=v):
            return (v,)
        case nodes.Return(value=v):
            return (v,) if v is not None else ()
        case nodes.Logical(left=a, right=b):
            return (a, b)
        case nodes.Branch(condition=c):
            return (c,)
        case nodes.If(branches=branches):
            return tuple(br.condition for br in branches)
        case nodes.For(start=a, stop=b):
            return (a, b)
        case nodes.While(condition=c):
            return (c,)
    return ()


def _is_expression(instr) -> bool:
    return isinstance(instr, EXPRESSION_INSTRS) and not (
        isinstance(instr, nodes.ProcCall) and instr.dest is None
    )


@dataclass(slots=True)
class Rendered:
    """A group of expression instructions rendered for one consumer."""

    prelude: list[str] = field(default_factory=list)  # statements to run first
    events: list = field(default_factory=list)  # reads and calls of the prelude, in order
    operands: list[Expr] = field(default_factory=list)


class BodyEmitter:
    """Emits one body: `printer` (operators.Printer) renders single instructions and operands;
    this class decides what is folded, what is named, and the statement structure."""

    def __init__(
        self,
        printer: "operators.Printer",
        uses: Counter,
        local_name: Callable[[str], str],
        ranges=None,
        source: str = "",
        trace: str | None = None,
    ):
        self.p = printer
        self.source = source  # the source path, for errors
        # The source file's name, escaped for a comment: each statement ends `# FILE:LINE`.
        self.trace = trace
        self.ranges = (
            ranges  # interval facts; FOR variables are entered while their body is emitted
        )
        self.uses = uses
        self.local_name = local_name
        self.unread_locals: set[str] = set()

    # --- statements -------------------------------------------------------------------------
    def block(self, block: nodes.Block, depth: int) -> list[str]:
        lines: list[str] = []
        group: list = []
        for instr in block.body:
            if isinstance(instr, nodes.Assert):
                continue  # --contracts off: no code (under check, ir/contracts.py rewrote it)
            if _is_expression(instr):
                group.append(instr)
                continue
            if group and isinstance(instr, (nodes.If, nodes.For, nodes.While)):
                # PROC calls whose results are unused: IF/FOR/WHILE consume nothing of the group
                lines += self.simple(group, (), lambda ops: [], depth)
                group = []
            lines += self.traced(self.statement(group, instr, depth), instr, depth)
            group = []
        if group:  # PROC calls whose results are not used end the block
            lines += self.simple(group, (), lambda ops: [], depth)
        return lines or [INDENT * depth + "pass"]

    def traced(self, lines: list[str], instr, depth: int) -> list[str]:
        """The lines of one statement at this depth (its temporaries, the statement, a compound
        statement's head) with the source line they come from; nested blocks trace their own."""
        if self.trace is None:
            return lines
        pad = INDENT * depth
        mark = f"  # {self.trace}:{instr.span.line}"
        out = []
        for line in lines:
            if line.startswith(pad) and not line.startswith(pad + " ") and "  # " not in line:
                line += mark
            elif line.startswith(pad) and not line.startswith(pad + " ") and "  # noqa" in line:
                code, _, noqa = line.partition("  # noqa")
                line = f"{code}{mark}  # noqa{noqa}"
            out.append(line)
        return out

    def simple(self, group, operands, build, depth) -> list[str]:
        r = self.render(group, operands)
        pad = INDENT * depth
        return [pad + line for line in r.prelude] + [pad + line for line in build(r.operands)]

    def statement(self, group: list, instr, depth: int) -> list[str]:
        if depth > PYTHON_MAX_BLOCK_DEPTH:
            raise NestingError(
                f"{self.source}:{instr.span.line}: blocks nested {depth} deep inside a PROC or LOOP "
                f"cannot be written in Python (at most {PYTHON_MAX_BLOCK_DEPTH}: Python allows 100 levels of "
                "indentation); the C backend has no such limit"
            )
        pad = INDENT * depth
        match instr:
            case nodes.Copy(dest=d, value=v):
                target = self.target(d)
                note = self.unread_note(d) if isinstance(d, nodes.Local) else ""
                return self.simple(
                    group, (v,), lambda ops: [f"{target} = {ops[0].text}{note}"], depth
                )
            case nodes.Declare(local=local, value=v):
                name = self.local_name(local.name)
                return self.simple(
                    group,
                    (v,),
                    lambda ops: [f"{name} = {ops[0].text}{self.unread_note(local)}"],
                    depth,
                )
            case nodes.Store(pool=pool, index=i, value=v):
                return self.simple(
                    group,
                    (i, v),
                    lambda ops: [self.p.store(pool, i, ops[0], ops[1], instr.span.line)],
                    depth,
                )
            case nodes.Return(value=v):
                if v is None:
                    return self.simple(group, (), lambda ops: ["return"], depth)
                return self.simple(group, (v,), lambda ops: [f"return {ops[0].text}"], depth)
            case nodes.ProcCall(args=args):
                return self.simple(
                    group, args, lambda ops: [self.p.proc_call(instr, ops).text], depth
                )
            case nodes.If():
                return self.if_(instr, depth)
            case nodes.ContractFailed(clause=c):
                message = f"{c.kind} #{c.id} at {self.source}:{c.span.line}: {c.text}"
                return [f"{pad}raise {self.p.need('ContractError')}({string(message)})"]
            case nodes.Break():
                return self.simple(group, (), lambda ops: ["break"], depth)
            case nodes.For(var=var, start=a, stop=b, bounds_block=bounds, body=body):
                head = self.condition_group(bounds, (a, b))
                name = self.local_name(var.name)
                start, stop = head.operands
                rng = (
                    f"range({stop.text})"
                    if start.text == "0"
                    else f"range({start.text}, {stop.text})"
                )
                return (
                    [pad + s for s in head.prelude]
                    + [f"{pad}for {name} in {rng}:"]
                    + self.for_body(var, a, b, body, depth + 1)
                )
            case nodes.While(condition_block=cb, condition=c, body=body):
                head = self.condition_group(cb, (c,))
                if not head.prelude:
                    return [f"{pad}while {head.operands[0].text}:"] + self.block(body, depth + 1)
                inner = pad + INDENT
                return (
                    [f"{pad}while True:"]
                    + [inner + s for s in head.prelude]
                    + [
                        f"{inner}if not {operators.parens(head.operands[0], operators.CMP).text}:",
                        f"{inner}{INDENT}break",
                    ]
                    + self.block(body, depth + 1)
                )
        raise AssertionError(instr)

    def for_body(self, var: nodes.Local, start, stop, body: nodes.Block, depth: int) -> list[str]:
        if self.ranges is None:
            return self.block(body, depth)
        outer = self.ranges.loop_vars.get(var.name, _ABSENT)
        self.ranges.loop_vars[var.name] = self.ranges.of_loop_variable(start, stop)
        try:
            return self.block(body, depth)
        finally:
            if outer is _ABSENT:
                del self.ranges.loop_vars[var.name]
            else:
                self.ranges.loop_vars[var.name] = outer

    def if_(self, instr: nodes.If, depth: int) -> list[str]:
        pad = INDENT * depth
        lines: list[str] = []
        for k, br in enumerate(instr.branches):
            head = self.condition_group(br.condition_block, (br.condition,))
            cond = head.operands[0].text
            if k == 0:
                lines += [pad + s for s in head.prelude] + [f"{pad}if {cond}:"]
            elif not head.prelude:
                lines.append(f"{pad}elif {cond}:")
            else:  # the condition needs statements first: they run only when earlier branches failed
                rest = nodes.If(instr.branches[k:], instr.orelse, instr.span)
                return lines + [f"{pad}else:"] + self.if_(rest, depth + 1)
            lines += self.block(br.body, depth + 1)
        if instr.orelse is not None:
            lines += [f"{pad}else:"] + self.block(instr.orelse, depth + 1)
        return lines

    def condition_group(self, block: nodes.Block, operands) -> Rendered:
        assert all(_is_expression(i) for i in block.body), "condition blocks hold expressions only"
        return self.render(list(block.body), operands)

    def unread_note(self, local: nodes.Local) -> str:
        return "  # noqa: F841 (never read)" if local.name in self.unread_locals else ""

    def target(self, dest) -> str:
        if isinstance(dest, nodes.Local):
            return self.local_name(dest.name)
        return self.p.field_text(dest)

    # --- expression groups --------------------------------------------------------------------
    def render(self, group: list, operands) -> Rendered:
        """Fold everything; else name the PROC results first; else one statement per instruction."""
        if not _has_call(group):
            return self._render(group, operands, fold=True)
        expected = _ir_events(group, operands)
        calls = {i.dest.id for i in group if isinstance(i, nodes.ProcCall) and i.dest is not None}
        for attempt in (
            self._render(group, operands, fold=True),
            self._render(group, operands, fold=True, named=calls),
        ):
            if _same_order(
                attempt.events + [e for o in attempt.operands for e in o.events], expected
            ):
                return attempt
        return self._render(group, operands, fold=False)

    def _render(
        self, group: list, operands, fold: bool, consumer="consumer", named=frozenset()
    ) -> Rendered:
        out = Rendered()
        env: dict[int, Expr] = {}
        for instr in group:
            if isinstance(instr, nodes.Logical):
                expr, as_local = self._logical(instr, env, out, fold, named)
                if as_local:
                    env[instr.dest.id] = expr
                    continue
            else:
                args = [
                    self._operand(op, env, (instr.dest.id, k))
                    for k, op in enumerate(instr_operands(instr))
                ]
                expr = self.p.instr(instr, args)
            n = self.uses[instr.dest.id]
            if (
                fold
                and n == 1
                and instr.dest.id not in named
                and _nests_below(expr.text, MAX_NESTING)
            ):
                env[instr.dest.id] = expr
                continue
            name = f"_t{instr.dest.id}"
            out.prelude.append(f"{name} = {expr.text}" if n else expr.text)
            out.events += expr.events
            env[instr.dest.id] = Expr(name, ATOM)
        out.operands = [self._operand(op, env, (consumer, k)) for k, op in enumerate(operands)]
        return out

    def _logical(
        self, instr: nodes.Logical, env: dict, out: Rendered, fold: bool, named
    ) -> tuple[Expr, bool]:
        """`a and b` folded, or (True) as statements into out.prelude with its result in `_t<n>`."""
        left = self._operand(instr.left, env, (instr.dest.id, 0))
        right = self._render(
            list(instr.right_block.body), (instr.right,), fold, (instr.dest.id, "right"), named
        )
        if fold and not right.prelude:
            return operators.logical(instr.op, left, right.operands[0]), False
        name = f"_t{instr.dest.id}"  # AND/OR as statements: the right side runs only when needed
        test = name if instr.op is Op.AND else f"not {name}"
        out.prelude += [f"{name} = {left.text}", f"if {test}:"]
        out.prelude += [INDENT + s for s in right.prelude] + [
            f"{INDENT}{name} = {right.operands[0].text}"
        ]
        out.events += list(left.events) + right.events + list(right.operands[0].events)
        return Expr(name, ATOM), True

    def _operand(self, op, env: dict, key) -> Expr:
        if isinstance(op, nodes.Temp):
            return env[op.id]
        return self.p.operand(op, key)


_INNERMOST_BRACKETS = re.compile(r"\([^()\[\]]*\)|\[[^()\[\]]*\]")


def _nests_below(text: str, limit: int) -> bool:
    """Whether the brackets of `text` nest fewer than `limit` deep. Each pass removes the innermost
    pairs, one level, in C: a scan in Python at every fold of a long chain `a + b + ...` took
    quadratic time."""
    for _ in range(limit):
        text, removed = _INNERMOST_BRACKETS.subn("", text)
        if not removed:
            return True
    return False


def _has_call(group: list) -> bool:
    for instr in group:
        if isinstance(instr, nodes.ProcCall):
            return True
        if isinstance(instr, nodes.Logical) and _has_call(list(instr.right_block.body)):
            return True
    return False


def _ir_events(group: list, operands, consumer="consumer") -> list:
    """Reads of fields and PROC calls in the order the IR performs them."""
    events: list = []
    for instr in group:
        key = instr.dest.id
        if isinstance(instr, nodes.Logical):
            if isinstance(instr.left, nodes.FieldRef):
                events.append(("r", (key, 0)))
            events += _ir_events(list(instr.right_block.body), (instr.right,), (key, "right"))
            continue
        for k, op in enumerate(instr_operands(instr)):
            if isinstance(op, nodes.FieldRef):
                events.append(("r", (key, k)))
        events += operators.own_events(instr, key)
    for k, op in enumerate(operands):
        if isinstance(op, nodes.FieldRef):
            events.append(("r", (consumer, k)))
    return events


def _same_order(python_events: list, ir_events: list) -> bool:
    """Equal up to reordering reads between the same two calls."""
    return _segments(python_events) == _segments(ir_events)


def _segments(events: list) -> tuple:
    calls: list = []
    reads: list[frozenset] = []
    current: set = set()
    for kind, key in events:
        if kind == "c":
            calls.append(key)
            reads.append(frozenset(current))
            current = set()
        else:
            current.add(key)
    reads.append(frozenset(current))
    return tuple(calls), tuple(reads)
