"""Python expressions for single IR instructions: precedence, literals, and the semantics of
docs/language.md ("Execution model") spelled with plain operators wherever they are exact and
with a runtime helper only where they are not (I32 wrap-around, floor division, a float divisor that may be zero, math functions,
I32() conversion and, under --exact, rounding to binary32)."""

import math
from dataclasses import dataclass

from aerolang.backends.python.names import python_name
from aerolang.ir import nodes
from aerolang.ir.builtins import PORTABLE
from aerolang.ir.magnitude import Magnitude
from aerolang.ir.ops import Builtin, Op
from aerolang.ir.semantics import float_value
from aerolang.ir.types import F64, Bool, Enum, Float, Int, Pool

# Python precedence, loosest first.
OR, AND, NOT, CMP, ADD, MUL, UNARY, ATOM = 3, 4, 5, 6, 11, 12, 13, 16

COMPARE = {Op.LT: "<", Op.LE: "<=", Op.GT: ">", Op.GE: ">=", Op.EQ: "==", Op.NE: "!="}
ARITH = {Op.ADD: ("+", ADD), Op.SUB: ("-", ADD), Op.MUL: ("*", MUL), Op.DIV: ("/", MUL)}


@dataclass(frozen=True, slots=True)
class Expr:
    text: str
    prec: int
    events: tuple = ()  # field reads ("r", key) and PROC calls ("c", key) in evaluation order
    ring: "Expr | None" = (
        None  # for wrap_i32(e) of + - * or neg: e, which another + - * may use unwrapped
    )


def parens(e: Expr, below: int) -> Expr:
    """`e` as an operand of an operator of precedence `below`: parenthesised when it binds looser."""
    return Expr(f"({e.text})", ATOM, e.events) if e.prec <= below else e


def binary(op: str, prec: int, a: Expr, b: Expr) -> Expr:
    left = parens(a, prec - 1)  # left-associative: an equal-precedence left operand needs none
    return Expr(f"{left.text} {op} {parens(b, prec).text}", prec, a.events + b.events)


def compare(op: str, a: Expr, b: Expr) -> Expr:
    """Python chains `a < b == c`; AeroLang compares the BOOL `a < b` with c, so both sides of a
    comparison that are themselves comparisons are parenthesised."""
    return Expr(f"{parens(a, CMP).text} {op} {parens(b, CMP).text}", CMP, a.events + b.events)


def logical(op: Op, a: Expr, b: Expr) -> Expr:
    prec = AND if op is Op.AND else OR
    return binary("and" if op is Op.AND else "or", prec, a, b)


def call(func: str, args: list[Expr], own: tuple = ()) -> Expr:
    events = tuple(e for a in args for e in a.events) + own
    return Expr(f"{func}({', '.join(a.text for a in args)})", ATOM, events)


def own_events(instr, key) -> list:
    """What an instruction itself does, beyond reading its operands."""
    if isinstance(instr, nodes.Load):
        return [("r", (key, "load"))]
    if isinstance(instr, nodes.ProcCall):
        return [("c", key)]
    return []


def enum_member(t: Enum, member: str) -> str:
    """The IntEnum member of an enumerator: its name, unless Python or Enum reserves it."""
    return python_name(member, {"name", "value"} | {"mro"})


def factor_value(factor: Magnitude, bits: int, exact: bool) -> float:
    """A TO factor: the exact scale rounded once to the operand's precision (binary32 for an F32
    operand under --exact; in the default mode F32 computes in binary64)."""
    return factor.rounded(32 if exact and bits == 32 else 64)


class Printer:
    """Renders the instructions of one body. The callables give it what it cannot know itself:
    Python names (`local_name`, `field_path` for a FieldRef -> "self.sub.x", `const_name`,
    `proc_method` for a ProcCall -> "self.sub.reset"), facts from the bounds proof (`fits_i32`: an
    I32 + - * that cannot wrap; `in_range`: an index known to lie inside its POOL) and module
    CONST values. A Printer without them renders literals only. `used` collects the runtime names
    the module must import (shared by every Printer of a module)."""

    def __init__(
        self,
        exact: bool,
        used: set[str],
        *,
        local_name=None,
        field_path=None,
        const_name=None,
        enum_class=None,
        table_method=None,
        proc_method=None,
        const_value=None,
        fits_i32=None,
        in_range=None,
    ):
        self.exact = exact
        self.used = used
        self.local_name = local_name
        self.field_path = field_path
        self.const_name = const_name
        self.enum_class = enum_class or (lambda name: name)
        self.table_method = table_method
        self.proc_method = proc_method
        self.const_value = const_value or (lambda name: None)
        self.fits_i32 = fits_i32 or (lambda instr: False)
        self.in_range = in_range or (lambda index, size: False)

    def need(self, name: str) -> str:
        self.used.add(name)
        return name

    def f32(self, e: Expr) -> Expr:
        return call(self.need("f32"), [e])

    def rounded(self, e: Expr, t) -> Expr:
        """Round a float result to binary32 under --exact when its type is F32."""
        return self.f32(e) if self.exact and isinstance(t, Float) and t.bits == 32 else e

    # --- operands -------------------------------------------------------------------------------
    def literal(self, c: nodes.Const) -> Expr:
        t = c.type
        if isinstance(t, Bool):
            return Expr("True" if c.value else "False", ATOM)
        if isinstance(t, Int):
            return Expr(str(c.value), ATOM if c.value >= 0 else UNARY)
        if isinstance(t, Enum):
            return Expr(
                f"{self.enum_class(t.name)}.{enum_member(t, t.members[int(c.value)])}", ATOM
            )
        assert isinstance(t, Float)  # code is generated for programs without errors
        return self.float_literal(float_const(c.value, t.bits, self.exact))

    def float_literal(self, x: float) -> Expr:
        if math.isinf(x):
            self.need("inf")
            return Expr("inf", ATOM) if x > 0 else Expr("-inf", UNARY)
        text = repr(x)
        return Expr(text, UNARY if text.startswith("-") else ATOM)

    def field_text(self, ref: nodes.FieldRef) -> str:
        return self.field_path(ref)

    def operand(self, op, key) -> Expr:
        match op:
            case nodes.Const():
                return self.literal(op)
            case nodes.Local(name=n):
                return Expr(self.local_name(n), ATOM)
            case nodes.ConstRef(name=n):
                return Expr(self.const_name(n), ATOM)
            case nodes.FieldRef():
                return Expr(self.field_path(op), ATOM, (("r", key),))
        raise AssertionError(op)

    # --- instructions -----------------------------------------------------------------------
    def instr(self, instr, args: list[Expr]) -> Expr:
        key = instr.dest.id
        match instr:
            case nodes.BinOp():
                return self.binop(instr, args[0], args[1])
            case nodes.UnOp(op=Op.NOT):
                return Expr(f"not {parens(args[0], CMP).text}", NOT, args[0].events)
            case nodes.UnOp(operand=a):
                inner = args[0].ring or args[0] if isinstance(a.type, Int) else args[0]
                neg = Expr(f"-{parens(inner, UNARY).text}", UNARY, args[0].events)
                return self.wrap(neg) if isinstance(a.type, Int) else neg
            case nodes.Convert(operand=a, factor=f):
                if f.is_one:
                    return args[0]
                assert isinstance(a.type, Float)  # a unit conversion scales a float
                factor = self.float_literal(factor_value(f, a.type.bits, self.exact))
                return self.rounded(binary("*", MUL, args[0], factor), a.type)
            case nodes.Cast(operand=a, dest=d):
                return self.cast(a.type, d.type, args[0])
            case nodes.Call():
                return self.builtin(instr, args)
            case nodes.Lookup(table=name):
                return call(f"self.{self.table_method(name)}", args)
            case nodes.Load(pool=pool, index=index):
                own = tuple(own_events(instr, key))
                if self.proved(pool, index):
                    return Expr(
                        f"{self.field_path(pool)}.items[{args[0].text}]", ATOM, args[0].events + own
                    )
                return Expr(
                    f"{self.field_path(pool)}.get({args[0].text}, line={instr.span.line})",
                    ATOM,
                    args[0].events + own,
                )
            case nodes.ProcCall():
                return self.proc_call(instr, args)
        raise AssertionError(instr)

    def proc_call(self, instr: nodes.ProcCall, args: list[Expr]) -> Expr:
        key = instr.dest.id if instr.dest is not None else id(instr)
        return call(self.proc_method(instr), args, tuple(own_events(instr, key)))

    def proved(self, pool, index) -> bool:
        """Whether the index is known to lie inside the POOL (emit._unchecked_index)."""
        if not isinstance(pool.type, Pool):
            return False  # a LIST's length is only known at run time
        return self.in_range(index, pool.type.size)

    def store(self, pool, index_operand, index: Expr, value: Expr, line: int) -> str:
        if self.proved(pool, index_operand):
            return f"{self.field_path(pool)}.items[{index.text}] = {value.text}"
        return f"{self.field_path(pool)}.set({index.text}, {value.text}, line={line})"

    def wrap(self, e: Expr) -> Expr:
        wrapped = call(self.need("wrap_i32"), [e])
        return Expr(wrapped.text, wrapped.prec, wrapped.events, e)

    def binop(self, instr: nodes.BinOp, a: Expr, b: Expr) -> Expr:
        op, t = instr.op, instr.left.type
        if op in COMPARE:
            if isinstance(t, Bool) and (
                isinstance(instr.left, nodes.Const) or isinstance(instr.right, nodes.Const)
            ):
                return self.bool_compare(instr, a, b)
            return compare(COMPARE[op], a, b)
        divisor = (
            instr.right.value
            if isinstance(instr.right, nodes.Const)
            else self.const_value(instr.right.name)
            if isinstance(instr.right, nodes.ConstRef)
            else None
        )
        if isinstance(t, Int):
            if op is Op.DIV:
                if divisor not in (None, 0, -1):  # Python's // is floor division; no wrap possible
                    return binary("//", MUL, a, b)
                return call(self.need("floor_div_i32"), [a, b])
            if op is Op.MOD:
                if divisor not in (None, 0):  # Python's % is floor modulo (sign of the divisor)
                    return binary("%", MUL, a, b)
                return call(self.need("floor_mod_i32"), [a, b])
            symbol, prec = ARITH[op]
            if self.fits_i32(instr):  # interval analysis: this result never wraps
                return binary(symbol, prec, a, b)
            # Wrapping modulo 2^32 commutes with + - *, so one wrap at the end of a chain suffices.
            return self.wrap(binary(symbol, prec, a.ring or a, b.ring or b))
        assert isinstance(t, Float)  # the arithmetic of the other types returned above
        if divisor is not None:  # the divisor as the generated code holds it, rounded once
            divisor = float_const(divisor, t.bits, self.exact)
        if op is Op.DIV and divisor in (None, 0):  # Python raises on a zero divisor; IEEE does not
            result = call(self.need("float_div"), [a, b])
        else:
            symbol, prec = ARITH[op]
            result = binary(symbol, prec, a, b)
        return self.rounded(result, t)

    def bool_compare(self, instr: nodes.BinOp, a: Expr, b: Expr) -> Expr:
        """`x == TRUE` is `x` (ruff E712 forbids comparing with True); both operands are BOOL."""
        left, right = instr.left, instr.right
        if isinstance(left, nodes.Const) and isinstance(right, nodes.Const):
            equal = left.value == right.value
            return Expr(str(equal if instr.op is Op.EQ else not equal), ATOM)
        if isinstance(left, nodes.Const):
            value, other = left.value, b
        else:
            assert isinstance(right, nodes.Const)  # the caller checked that one operand is
            value, other = right.value, a
        keep = bool(value) == (instr.op is Op.EQ)
        return other if keep else Expr(f"not {parens(other, CMP).text}", NOT, other.events)

    def cast(self, source, dest, a: Expr) -> Expr:
        if isinstance(dest, Int):
            return call(self.need("i32_from_float"), [a])
        if isinstance(source, Int):
            if self.exact and dest.bits == 32:
                return self.f32(a)  # the int converts exactly to binary64, then rounds once
            return call("float", [a])
        if dest.bits == 32 and source.bits == 64:
            return self.rounded(a, dest)
        return a

    def builtin(self, instr: nodes.Call, args: list[Expr]) -> Expr:
        func, t = instr.func, instr.args[0].type
        bits = t.bits if isinstance(t, Float) else 64
        match func:
            case _ if func in PORTABLE:
                name = func.value + ("f" if self.exact and bits == 32 else "")
                return call(self.need(name), args)
            case Builtin.SQRT:
                return self.rounded(call(self.need("sqrt"), args), t)
            case Builtin.ABS:  # abs(I32_MIN) wraps to I32_MIN
                return self.wrap(call("abs", args)) if isinstance(t, Int) else call("abs", args)
            case Builtin.FLOOR:
                return call(self.need("floor"), args)
            case Builtin.MIN | Builtin.MAX:
                return call(func.value, args)
            case Builtin.CLAMP:
                return call("min", [call("max", args[:2]), args[2]])
            case Builtin.IS_NAN:
                return call(self.need("isnan"), args)
            case Builtin.IS_FINITE:
                return call(self.need("isfinite"), args)
            case Builtin.LEN:
                return call("len", args)
        raise AssertionError(func)


def float_const(value, bits: int, exact: bool) -> float:
    """A constant rounded once from its exact value: to binary32 for F32 under --exact, else to
    binary64 (the default mode computes F32 in binary64)."""
    return float_value(nodes.Const(value, Float(32) if exact and bits == 32 else F64))
