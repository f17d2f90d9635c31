"""IR bodies to C statements.

The IR is three-address code; C written that way is hard to read, so a temporary used once is
folded into the expression that uses it. That is only sound while nothing with an effect runs
between the temporary's definition and its use: every instruction with an effect (assignment,
PROC call, control flow) first writes the still-pending temporaries out as `const` locals, in
their original order. Nested operators are fully parenthesised (MISRA C:2012 rule 12.1); a cast
never applies to a composite expression (rule 10.8); a PROC call is a statement of its own, or
the whole right side of the assignment, RETURN or condition that uses its result right after
it, so no expression depends on the order of evaluation (rule 13.2).
"""

import re
from collections import Counter
from dataclasses import dataclass
from typing import TypeGuard

from aerolang.backends.c.literals import (
    c_type,
    const_literal,
    float_literal,
    value_literal,
)
from aerolang.backends.c.operands import operands
from aerolang.backends.c.symbols import ComponentSymbols, ModuleSymbols
from aerolang.ir import nodes, semantics
from aerolang.ir.builtins import PORTABLE
from aerolang.ir.ops import Builtin, Op
from aerolang.ir.types import Bool, Enum, Error, Float, Int, Pool
from aerolang.ir.walk import instructions, loop_breaks

INDENT = "    "
_COMMENT = re.compile(r"/\*.*?\*/")
# MISRA deviations, documented in docs/misra-deviations.md
SECOND_BREAK = "DEV-C003 a BREAK of the source beside the loop's own exit"
EARLY_RETURN = "DEV-C002 a RETURN before the end of a PROC is an early return in C too"
FLOAT_OPS = {Op.ADD: "+", Op.SUB: "-", Op.MUL: "*", Op.DIV: "/"}
COMPARE_OPS = {Op.LT: "<", Op.LE: "<=", Op.GT: ">", Op.GE: ">=", Op.EQ: "==", Op.NE: "!="}
I32_OPS = {Op.ADD: "add", Op.SUB: "sub", Op.MUL: "mul", Op.DIV: "div", Op.MOD: "mod"}
# exact in every libm
IEEE_FUNCTIONS = {Builtin.SQRT: "sqrt", Builtin.FLOOR: "floor", Builtin.ABS: "fabs"}
RUNTIME_FUNCTIONS = {
    Builtin.MIN: "min",
    Builtin.MAX: "max",
    Builtin.CLAMP: "clamp",
    Builtin.IS_NAN: "is_nan",
    Builtin.IS_FINITE: "is_finite",
}


@dataclass(frozen=True, slots=True)
class Expr:
    text: str
    composite: bool  # has a top-level operator: parenthesise when nested

    def nested(self) -> str:
        return f"({self.text})" if self.composite else self.text


def _read(name: str, lines: list[str]) -> bool:
    """Whether `name` is read in these lines (being assigned, `name = ...;`, is not a read)."""
    target = re.compile(rf"^\s*{name} = ")
    word = re.compile(rf"\b{name}\b")
    return any(word.search(target.sub("", text, count=1)) for text in lines)


def _suffix(t) -> str:
    if isinstance(t, Float):
        return f"f{t.bits}"
    if isinstance(t, Int):
        return "i32"
    raise ValueError(f"no runtime function for {t}")


class BodyWriter:
    """Writes one C function body; `checked` means POOL indices are checked at run time."""

    def __init__(
        self,
        symbols: ModuleSymbols,
        component: ComponentSymbols,
        locals_map: dict[str, str],
        body: nodes.Block,
        checked: bool,
        params: tuple[nodes.Local, ...] = (),
        depth: int = 1,
        trace: str | None = None,
    ):
        # The source file's name, escaped for a comment: each statement ends /* FILE:LINE */.
        self.trace = trace
        self.trace_line: int | None = None  # the line of the instruction being written
        self.final_return = (
            body.body[-1] if body.body and isinstance(body.body[-1], nodes.Return) else None
        )
        self.symbols = symbols
        self.component = component
        self.locals_map = locals_map
        self.checked = checked
        self.lines: list[str] = []
        self.depth = depth
        self.pending: dict[int, tuple[nodes.Temp, Expr]] = {}
        self.for_ranges: dict[str, tuple[int, int]] = {}  # FOR variables with constant bounds
        self.const_temps: dict[int, object] = {}  # temporaries folded to a constant (casts, -CONST)
        # (line of the declaration, C name) per open block, innermost last; parameters at line -1
        self.scopes: list[list[tuple[int, str]]] = [[(-1, locals_map[p.name]) for p in params]]
        self.declarations: list[tuple[int, str, int]] = []  # (line, C name, end of its block)
        self.uses = Counter(
            op.id for i in instructions(body) for op in operands(i) if isinstance(op, nodes.Temp)
        )

        self.next_fresh = 1 + max(
            (
                dest.id
                for i in instructions(body)
                if isinstance(dest := getattr(i, "dest", None), nodes.Temp)
            ),
            default=0,
        )

    # --- output ---------------------------------------------------------------------------
    def line(self, text: str) -> None:
        if (
            self.trace is not None
            and self.trace_line is not None
            and text.endswith((";", "{"))
            and not text.startswith(("/*", "}"))
        ):
            text += f" /* {self.trace}:{self.trace_line} */"
        self.lines.append(INDENT * self.depth + text)

    def child(self) -> "BodyWriter":
        """A writer sharing this one's state, to find out whether a block needs statements."""
        other = object.__new__(BodyWriter)
        other.symbols, other.component, other.locals_map = (
            self.symbols,
            self.component,
            self.locals_map,
        )
        other.checked, other.uses, other.next_fresh = self.checked, self.uses, self.next_fresh
        other.final_return = self.final_return
        other.lines, other.depth, other.pending = [], self.depth, dict(self.pending)
        other.for_ranges, other.const_temps = self.for_ranges, self.const_temps
        other.scopes, other.declarations = self.scopes, self.declarations
        other.trace, other.trace_line = self.trace, self.trace_line
        return other

    def adopt(self, other: "BodyWriter") -> None:
        self.pending, self.next_fresh = other.pending, other.next_fresh

    def fresh(self) -> str:
        name = f"t{self.next_fresh}"
        self.next_fresh += 1
        return name

    def flush(self) -> None:
        """Write out the pending temporaries before an instruction with an effect."""
        for temp, expr in self.pending.values():
            self.line(f"const {c_type(temp.type)} t{temp.id} = {expr.text};")
        self.pending = {}

    # --- operands -------------------------------------------------------------------------
    def val(self, op: nodes.Operand) -> Expr:
        match op:
            case nodes.Const():
                return Expr(const_literal(op), False)
            case nodes.Temp(id=i) if i in self.const_temps:
                return Expr(value_literal(self.const_temps[i], op.type), False)
            case nodes.Temp(id=i):
                if i in self.pending:
                    return self.pending.pop(i)[1]
                return Expr(f"t{i}", False)
            case nodes.Local(name=n):
                return Expr(self.locals_map[n], False)
            case nodes.FieldRef():
                return Expr(self.field(op), False)
            case nodes.ConstRef(name=n, type=t):
                assert not isinstance(t, Error)  # code is generated for programs without errors
                return Expr(const_literal(nodes.Const(self.symbols.consts[n].value, t)), False)
        raise AssertionError(op)

    def simple(self, op: nodes.Operand) -> Expr:
        """The operand as a name or literal (a composite expression becomes a const local)."""
        expr = self.val(op)
        if not expr.composite:
            return expr
        name = f"t{op.id}" if isinstance(op, nodes.Temp) else self.fresh()
        self.line(f"const {c_type(op.type)} {name} = {expr.text};")
        return Expr(name, False)

    def field(self, ref: nodes.FieldRef) -> str:
        if not ref.path:
            return f"self->{self.component.fields[ref.name]}"
        sub = self.component.instances[ref.path[0]]
        return f"self->{sub.c_name}.{self.symbols.components[sub.component].fields[ref.name]}"

    def define(self, dest: nodes.Temp, expr: Expr) -> None:
        """A pure result: folded into its single use, else a const local at this point (a
        constant result is written as its literal at every use)."""
        if dest.id in self.const_temps:
            return
        if self.uses[dest.id] == 1:
            self.pending[dest.id] = (dest, expr)
        else:
            self.line(f"const {c_type(dest.type)} t{dest.id} = {expr.text};")

    def index(self, pool: nodes.Variable, index: nodes.Operand, line: int) -> str:
        assert isinstance(pool.type, Pool)
        size = pool.type.size
        i = self.val(index)
        base = self.field(pool) if isinstance(pool, nodes.FieldRef) else self.locals_map[pool.name]
        if self.needs_check(index, size):
            return f"{base}[aero_index({i.text}, {size}, {line}, &self->aero_fault)]"
        return f"{base}[{i.text}]"

    def fold(self, i: nodes.BinOp | nodes.UnOp | nodes.Call) -> bool:
        """A pure instruction of constant operands becomes the literal of its result, computed
        by the IR's semantics at run-time precision, so folding never changes a result bit.
        Folding keeps constant subexpressions out of the C: gcc would fold them too, but
        cppcheck's value-flow reports a call such as `sqrt(-0.999)` (always NaN in AeroLang) as
        an invalid argument. The portable functions stay calls of the portable library."""
        if isinstance(i, nodes.Call) and i.func in PORTABLE:
            return False
        ops = operands(i)
        values = {id(op): self.runtime_value(op) for op in ops}
        if None in values.values():
            return False
        value = semantics.evaluate(i, lambda op: values[id(op)], exact=False)
        for op in ops:
            self.val(op)  # consumed
        self.const_temps[i.dest.id] = value
        self.define(i.dest, Expr(value_literal(value, i.dest.type), False))
        return True

    def runtime_value(self, op: nodes.Operand):
        """The value an operand has at run time when it is a constant: a float already rounded
        to its precision, an int, a bool; None otherwise."""
        if isinstance(op, nodes.Temp):
            return self.const_temps.get(op.id)
        value = self.constant_value(op)
        return None if value is None else semantics.round_to(value, op.type)

    def constant_value(self, op: nodes.Operand):
        """The exact value of a Const or CONST operand (None for anything else)."""
        if isinstance(op, nodes.Const):
            return op.value
        if isinstance(op, nodes.ConstRef):
            return self.symbols.consts[op.name].value
        if isinstance(op, nodes.Temp):
            return self.const_temps.get(op.id)
        return None

    def constant(self, op: nodes.Operand) -> int | None:
        """The value of an I32 operand known at compile time."""
        value = self.constant_value(op) if isinstance(op.type, Int) else None
        return None if value is None else int(value)

    def needs_check(self, index: nodes.Operand, size: int) -> bool:
        """Outside @EMBEDDED an index is checked unless it is a constant or the variable of an
        enclosing FOR whose constant range lies inside the pool (a FOR cannot assign it)."""
        if not self.checked or isinstance(index, nodes.Const):
            return False
        if isinstance(index, nodes.Local) and index.name in self.for_ranges:
            lo, hi = self.for_ranges[index.name]
            return not (0 <= lo and hi <= size)
        return True

    # --- instructions ---------------------------------------------------------------------
    def block(self, block: nodes.Block, tail_call: bool = False) -> None:
        """The block's statements; with `tail_call`, a closing PROC call whose result the caller
        uses at once (a condition, the right side of AND/OR) stays pending as an expression."""
        self.open_scope()
        body = block.body
        k = 0
        while k < len(body):
            instr = body[k]
            if k + 1 < len(body) and self.call_into(instr, body[k + 1]):
                k += 2
                continue
            if tail_call and k == len(body) - 1 and self.single_use_call(instr):
                call = self.proc_call(instr)
                self.flush()  # everything before the call is evaluated before it
                assert instr.dest is not None  # a single use of its result
                self.pending[instr.dest.id] = (instr.dest, Expr(call, False))
            else:
                self.instr(instr)
            k += 1
        self.close_scope()

    # --- locals nobody reads --------------------------------------------------------------
    # gcc -Wall -Werror refuses an unused variable or parameter. Whether one is read is decided
    # on the C as written (folding drops reads: FALSE AND x, x == x): each LET records its line
    # and the end of its block, and `(void)x;` follows every LET (and starts the body for
    # every parameter) whose name is not read in that range (an assignment to it is no read).
    def open_scope(self) -> None:
        self.scopes.append([])

    def close_scope(self) -> None:
        for line, name in self.scopes.pop():
            self.declarations.append((line, name, len(self.lines)))

    def declare(self, source_name: str) -> None:
        self.scopes[-1].append((len(self.lines) - 1, self.locals_map[source_name]))

    def finish(self) -> list[str]:
        """The body's lines, with `(void)x;` after each unread LET and for each unread parameter."""
        while self.scopes:
            self.close_scope()
        code = [_COMMENT.sub("", line) for line in self.lines]
        unread = [
            (line, name)
            for line, name, end in self.declarations
            if not _read(name, code[line + 1 : end])
        ]
        lines = list(self.lines)
        for line, name in sorted(unread, reverse=True):
            indent = (
                lines[line][: len(lines[line]) - len(lines[line].lstrip())] if line >= 0 else INDENT
            )
            lines.insert(line + 1, f"{indent}(void){name};")
        return lines

    def single_use_call(self, i: nodes.Instr) -> TypeGuard[nodes.ProcCall]:
        return isinstance(i, nodes.ProcCall) and i.dest is not None and self.uses[i.dest.id] == 1

    def call_into(self, call: nodes.Instr, use: nodes.Instr) -> bool:
        """`x = f(...)` / `T x = f(...)` / `return f(...)` for a PROC result used once, at once."""
        if not (
            self.single_use_call(call)
            and isinstance(use, (nodes.Copy, nodes.Declare, nodes.Return))
            and use.value == call.dest
        ):
            return False
        assert call.dest is not None  # a single use of its result
        self.pending[call.dest.id] = (call.dest, Expr(self.proc_call(call), False))
        self.instr(use)
        return True

    def nested(self, block: nodes.Block) -> None:
        self.depth += 1
        self.block(block)
        self.flush()
        self.depth -= 1

    def instr(self, i: nodes.Instr) -> None:
        self.trace_line = i.span.line
        if isinstance(i, (nodes.BinOp, nodes.UnOp, nodes.Call)) and self.fold(i):
            return
        match i:
            case nodes.BinOp():
                self.define(i.dest, self.binop(i))
            case nodes.UnOp(dest=d, op=Op.NOT, operand=a):
                self.define(d, Expr(f"!{self.val(a).nested()}", True))
            case nodes.UnOp(dest=d, op=Op.NEG, operand=a):
                if isinstance(d.type, Int):
                    self.define(d, Expr(f"aero_neg_i32({self.val(a).text})", False))
                else:
                    self.define(d, Expr(f"-{self.val(a).nested()}", True))
            case nodes.Convert(dest=d, operand=a, factor=f):
                x = self.val(a)
                if f.is_one:
                    self.define(d, x)
                else:
                    assert isinstance(a.type, Float)  # a unit conversion scales a float
                    factor = float_literal(f.rounded(a.type.bits), a.type.bits)
                    self.define(d, Expr(f"{x.nested()} * {factor}", True))
            case nodes.Cast(dest=d, operand=a):
                self.define(d, self.cast(d, a))
            case nodes.Call():
                self.define(i.dest, self.call(i))
            case nodes.Lookup(dest=d, table=name, operand=a):
                function = self.symbols.components[self.component.name].tables[name]
                self.define(d, Expr(f"{function}({self.val(a).text})", False))
            case nodes.Load(dest=d, pool=p, index=x, span=span):
                access = self.index(p, x, span.line)
                assert isinstance(p.type, Pool)
                if self.needs_check(x, p.type.size):
                    # records a fault: never reordered against another access
                    self.flush()
                    self.line(f"const {c_type(d.type)} t{d.id} = {access};")
                else:
                    self.define(d, Expr(access, False))
            case nodes.Store(pool=p, index=x, value=v, span=span):
                value = self.val(v)
                access = self.index(p, x, span.line)
                self.flush()
                self.line(f"{access} = {value.text};")
            case nodes.Copy(dest=d, value=v):
                value = self.val(v)
                self.flush()
                target = self.field(d) if isinstance(d, nodes.FieldRef) else self.locals_map[d.name]
                self.line(f"{target} = {value.text};")
            case nodes.Declare(local=v, value=value):
                expr = self.val(value)
                self.flush()
                self.line(f"{c_type(v.type)} {self.locals_map[v.name]} = {expr.text};")
                self.declare(v.name)
            case nodes.ProcCall(dest=d):
                call = self.proc_call(i)
                self.flush()
                if d is None:
                    self.line(f"{call};")
                elif self.uses[d.id] == 0:
                    self.line(
                        f"(void){call};"
                    )  # a call on its own line: result discarded (rule 17.7)
                else:
                    self.line(f"const {c_type(d.type)} t{d.id} = {call};")
            case nodes.Return(value=v):
                returned = self.val(v).text if v is not None else None
                self.flush()
                if i is not self.final_return:
                    self.line(f"/* cppcheck-suppress misra-c2012-15.5 ; {EARLY_RETURN} */")
                self.line(f"return {returned};" if returned is not None else "return;")
            case nodes.Logical():
                self.logical(i)
            case nodes.If():
                self.if_chain(i.branches, i.orelse)
            case nodes.For():
                self.for_loop(i)
            case nodes.While():
                self.while_loop(i)
            case nodes.Assert():
                pass  # --contracts off: no code (under check, ir/contracts.py rewrote it)
            case nodes.ContractFailed(clause=c):
                self.flush()
                self.line(f"aero_contract_failed({c.id});")
            case nodes.Break():
                self.flush()
                self.line("break;")
            case _:
                raise AssertionError(i)

    def proc_call(self, i: nodes.ProcCall) -> str:
        values = [self.val(a).text for a in i.args]
        callee = self.symbols.components[i.component].procs[i.proc]
        if callee.takes_self:
            values.insert(
                0, f"&self->{self.component.instances[i.path[0]].c_name}" if i.path else "self"
            )
        return f"{callee.c_name}({', '.join(values)})"

    def binop(self, i: nodes.BinOp) -> Expr:
        t = i.left.type
        if isinstance(t, Bool):
            # a comparison as an operand of == / != is named first: cppcheck's MISRA addon gives a
            # comparison the essential type int, so `b != (x > y)` would read as rule 10.4
            a, b = self.simple(i.left), self.simple(i.right)
        else:
            a, b = self.val(i.left), self.val(i.right)
        if isinstance(t, (Int, Bool, Enum)) and i.op in COMPARE_OPS and a.text == b.text:
            # x == x of an I32 or BOOL (pure operands) is a constant, and gcc -Wall -Werror
            # refuses the self-comparison
            return Expr("true" if i.op in (Op.EQ, Op.LE, Op.GE) else "false", False)
        if i.op in COMPARE_OPS:
            return Expr(f"{a.nested()} {COMPARE_OPS[i.op]} {b.nested()}", True)
        if isinstance(t, Int):
            return Expr(f"aero_{I32_OPS[i.op]}_i32({a.text}, {b.text})", False)
        if i.op in FLOAT_OPS:
            return Expr(f"{a.nested()} {FLOAT_OPS[i.op]} {b.nested()}", True)
        raise AssertionError(f"{i.op} on {t}")

    def cast(self, dest: nodes.Temp, operand: nodes.Operand) -> Expr:
        """An explicit cast; a constant operand is converted here, exactly as C would at run
        time (round to nearest; I32() truncates and saturates)."""
        source, target = operand.type, dest.type
        assert isinstance(source, (Int, Float)) and isinstance(target, (Int, Float))
        value = self.constant_value(operand)
        if value is not None:
            self.val(operand)  # consumed
            result = semantics.cast(semantics.round_to(value, source), source, target)
            self.const_temps[dest.id] = result
            return Expr(value_literal(result, target), False)
        x = self.simple(operand)
        if isinstance(target, Int):
            assert isinstance(source, Float)  # I32() of an I32 is no cast
            return Expr(f"aero_i32_from_f{source.bits}({x.text})", False)
        return Expr(f"({c_type(target)}){x.text}", False)

    def call(self, i: nodes.Call) -> Expr:
        args = [self.val(a).text for a in i.args]
        t = i.args[0].type
        if i.func in PORTABLE:
            name = f"aero_{i.func.value}" + ("f" if isinstance(t, Float) and t.bits == 32 else "")
        elif i.func in IEEE_FUNCTIONS and isinstance(t, Float):
            name = IEEE_FUNCTIONS[i.func] + ("f" if t.bits == 32 else "")
        elif i.func is Builtin.ABS:
            name = "aero_abs_i32"
        elif i.func in RUNTIME_FUNCTIONS:
            name = f"aero_{RUNTIME_FUNCTIONS[i.func]}_{_suffix(t)}"
        else:
            raise AssertionError(f"the C backend has no built-in {i.func}")
        return Expr(f"{name}({', '.join(args)})", False)

    def pure(self, block: nodes.Block, result: nodes.Operand, tail_call: bool) -> Expr | None:
        """`result` as one expression when `block` needs no statement of its own, else None."""
        trial = self.child()
        trial.block(block, tail_call)
        if trial.lines:
            return None
        expr = trial.val(result)
        self.adopt(trial)
        return expr

    def logical(self, i: nodes.Logical) -> None:
        if isinstance(i.left, nodes.Const):  # TRUE AND x is x; FALSE AND x is FALSE (x not run)
            if i.left.value == (i.op is Op.AND):
                self.block(i.right_block)
                self.define(i.dest, self.val(i.right))
            else:
                self.define(i.dest, Expr(const_literal(i.left), False))
            return
        left = self.val(i.left)
        right = self.pure(i.right_block, i.right, tail_call=False)  # no effect in && (rule 13.5)
        operator = "&&" if i.op is Op.AND else "||"
        if right is not None:
            self.define(i.dest, Expr(f"{left.nested()} {operator} {right.nested()}", True))
            return
        self.flush()
        name = f"t{i.dest.id}"
        self.line(f"bool {name} = {left.text};")
        self.line(f"if ({name if i.op is Op.AND else '!' + name}) {{")
        self.depth += 1
        self.block(i.right_block, tail_call=True)
        value = self.val(i.right)
        self.flush()
        self.line(f"{name} = {value.text};")
        self.depth -= 1
        self.line("}")

    def if_chain(self, branches: tuple[nodes.Branch, ...], orelse: nodes.Block | None) -> None:
        first, rest = branches[0], list(branches[1:])
        self.block(first.condition_block, tail_call=True)
        condition = self.val(first.condition)
        self.flush()
        self.line(f"if ({condition.text}) {{")
        self.nested(first.body)
        chained = False
        while rest:
            pure = self.pure(rest[0].condition_block, rest[0].condition, tail_call=True)
            if pure is None:
                break
            self.line(f"}} else if ({pure.text}) {{")
            self.nested(rest.pop(0).body)
            chained = True
        if rest:  # the next condition needs statements: they run only when it is reached
            self.line("} else {")
            self.depth += 1
            self.if_chain(tuple(rest), orelse)
            self.depth -= 1
            self.line("}")
        elif orelse is not None:
            self.line("} else {")
            self.nested(orelse)
            self.line("}")
        elif chained:
            self.line("} else {")
            self.line(INDENT + "/* no branch applies */")
            self.line("}")
        else:
            self.line("}")

    def for_loop(self, i: nodes.For) -> None:
        self.block(i.bounds_block)
        start = self.val(i.start)
        stop = self.val(i.stop)
        if not isinstance(
            i.stop, (nodes.Const, nodes.ConstRef)
        ):  # evaluated once, before the first iteration
            name = f"t{i.stop.id}" if isinstance(i.stop, nodes.Temp) else self.fresh()
            self.flush()
            self.line(f"const int32_t {name} = {stop.text};")
            stop = Expr(name, False)
        self.flush()
        var = self.locals_map[i.var.name]
        self.several_breaks(loop_breaks(i.body))
        self.line(f"for (int32_t {var} = {start.text}; {var} < {stop.text}; {var}++) {{")
        lo, hi = self.constant(i.start), self.constant(i.stop)
        if lo is not None and hi is not None:
            self.for_ranges[i.var.name] = (lo, hi)
        self.nested(i.body)
        self.for_ranges.pop(i.var.name, None)
        self.line("}")

    def several_breaks(self, count: int) -> None:
        if count > 1:  # MISRA 15.4 allows one break per loop
            self.line(f"/* cppcheck-suppress misra-c2012-15.4 ; {SECOND_BREAK} */")

    def while_loop(self, i: nodes.While) -> None:
        self.flush()
        condition = self.pure(i.condition_block, i.condition, tail_call=True)
        if condition is not None:
            self.several_breaks(loop_breaks(i.body))
            self.line(f"while ({condition.text}) {{")
            self.nested(i.body)
            self.line("}")
            return
        self.several_breaks(loop_breaks(i.body) + 1)
        self.line("for (;;) {")
        self.depth += 1
        self.block(i.condition_block, tail_call=True)
        condition = self.val(i.condition)
        self.flush()
        self.line(f"if (!{condition.nested()}) {{")
        self.line(INDENT + "break;")
        self.line("}")
        self.block(i.body)
        self.flush()
        self.depth -= 1
        self.line("}")
