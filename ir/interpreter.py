"""The reference interpreter: executes the typed IR with the exact semantics of docs/language.md
("Execution model"), one instruction at a time, so the generated Python and C can be checked against it.

It is deliberately plain. Values are Python objects: an F32 is a Python float that always holds
a binary32 value (every F32 operation is done in binary64 and rounded once, which is correctly
rounded for + - * / and sqrt because binary64 has more than 2*24+2 significand bits), an F64 is a
float, an I32 an int kept in range by wrap-around, a BOOL a bool, a POOL a Python list.
Functions use the portable implementations, never the platform's libm.
"""

import math
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from math import lcm

from aerolang.ir import nodes
from aerolang.ir.floats import round_binary32, round_binary64, to_binary32
from aerolang.ir.semantics import (
    float_div,
    i32_arith,
    i32_from_float,
    portable_function,
    table_lookup,
    wrap_i32,
)
from aerolang.ir.types import Bool, Enum, Float, Int, List, Pool, Type


class InterpreterError(RuntimeError):
    """A run-time error of the program (an out-of-range POOL index outside @EMBEDDED code)."""


@dataclass(slots=True)
class Instance:
    """One component instance: its fields by name and its sub-instances by name."""

    component: nodes.Component
    fields: dict[str, object]
    subs: dict[str, "Instance"]
    tick: int = 0


@dataclass(slots=True)
class _Frame:
    instance: Instance
    temps: dict[int, object]
    locals: dict[str, object]


class _Broken(Exception):
    """Unwinds a loop body on BREAK (a control signal, not an error)."""


class _Returned(Exception):
    """Unwinds a PROC body on RETURN (a control signal, not an error)."""

    def __init__(self, value):
        self.value = value


def _bits(t: Type) -> int:
    return t.bits if isinstance(t, Float) else 0


def round_to(value, t: Type):
    """A number as a value of scalar type t (rounded to binary32 for F32)."""
    if isinstance(t, Float):
        if t.bits == 32:
            return (
                to_binary32(value) if isinstance(value, float) else round_binary32(Fraction(value))
            )
        return round_binary64(value)  # total: beyond binary64 is an infinity
    if isinstance(t, (Int, Enum)):
        return int(value)
    if isinstance(t, Bool):
        return bool(value)
    raise AssertionError(t)


@lru_cache(maxsize=65536)
def _const_value(c: nodes.Const):
    """A constant rounded once to its precision (cached: rounding a Fraction exactly is slow)."""
    return round_to(c.value, c.type)


def zero(t: Type):
    if isinstance(t, Float):
        return 0.0
    if isinstance(t, (Int, Enum)):
        return 0  # an ENUM's first enumerator
    if isinstance(t, Bool):
        return False
    if isinstance(t, List):
        return []
    raise AssertionError(t)


class Interpreter:
    """Runs the components of one checked module."""

    def __init__(self, module: nodes.Module):
        self.module = module
        self.components = {c.name: c for c in module.components}
        self.consts = {c.name: round_to(c.value.value, c.type) for c in module.consts}

    # --- instances ------------------------------------------------------------------------
    def instantiate(self, component: str, **params) -> Instance:
        """A fresh instance; `params` override PARAM defaults (values in the declared unit)."""
        comp = self.components[component]
        fields: dict[str, object] = {}
        for f in comp.fields:
            if isinstance(f.type, Pool):
                element = (
                    round_to(f.init.value, f.type.element)
                    if f.init is not None
                    else zero(f.type.element)
                )
                fields[f.name] = [element] * f.type.size
            elif f.kind == "PARAM" and f.name in params:
                fields[f.name] = round_to(params[f.name], f.type)
            else:
                fields[f.name] = (
                    round_to(f.init.value, f.type) if f.init is not None else zero(f.type)
                )
        unknown = set(params) - {f.name for f in comp.fields if f.kind == "PARAM"}
        if unknown:
            raise TypeError(f"{component} has no PARAM {', '.join(sorted(unknown))}")
        subs = {
            i.name: self.instantiate(i.component, **{n: c.value for n, c in i.args})
            for i in comp.instances
        }
        return Instance(comp, fields, subs)

    def write(self, inst: Instance, name: str, value) -> None:
        """Set an INPUT (or any scalar field) as the environment does, rounded to its type."""
        field = next(f for f in inst.component.fields if f.name == name)
        inst.fields[name] = round_to(value, field.type)

    def module_instances(self) -> dict[str, Instance]:
        return {
            i.name: self.instantiate(i.component, **{n: c.value for n, c in i.args})
            for i in self.module.instances
        }

    # --- scheduling -----------------------------------------------------------------------
    def step(self, inst: Instance) -> None:
        """One base tick: every loop whose `every` divides the tick, in schedule order."""
        loops = inst.component.loops
        for loop in loops:
            if inst.tick % loop.every == 0:
                self._run_body(inst, loop.body, {})
        if loops:
            inst.tick = (inst.tick + 1) % lcm(*(loop.every for loop in loops))

    def step_loop(self, inst: Instance, name: str) -> None:
        loop = next(lp for lp in inst.component.loops if lp.name == name)
        self._run_body(inst, loop.body, {})

    def call(self, inst: Instance, proc: str, *args):
        p = next(q for q in inst.component.procs if q.name == proc)
        return self._call_proc(inst, p, [round_to(a, q.type) for a, q in zip(args, p.params)])

    # --- execution ------------------------------------------------------------------------
    def _run_body(self, inst: Instance, body: nodes.Block, params: dict[str, object]):
        frame = _Frame(inst, {}, dict(params))
        try:
            self._block(frame, body)
        except _Returned as r:
            return r.value
        return None

    def _call_proc(self, inst: Instance, proc: nodes.Proc, args: list):
        return self._run_body(inst, proc.body, {p.name: a for p, a in zip(proc.params, args)})

    def _block(self, frame: _Frame, block: nodes.Block) -> None:
        for instr in block.body:
            self._instr(frame, instr)

    def _value(self, frame: _Frame, op: nodes.Operand):
        match op:
            case nodes.Const():
                return _const_value(op)
            case nodes.Temp(id=i):
                return frame.temps[i]
            case nodes.Local(name=n):
                return frame.locals[n]
            case nodes.FieldRef(path=path, name=n):
                return self._owner(frame.instance, path).fields[n]
            case nodes.ConstRef(name=n):
                return self.consts[n]
        raise AssertionError(op)

    @staticmethod
    def _owner(inst: Instance, path: tuple[str, ...]) -> Instance:
        for name in path:
            inst = inst.subs[name]
        return inst

    def _assign(self, frame: _Frame, dest: nodes.Variable, value) -> None:
        if isinstance(dest, nodes.Local):
            frame.locals[dest.name] = value
        else:
            self._owner(frame.instance, dest.path).fields[dest.name] = value

    def _instr(self, frame: _Frame, instr: nodes.Instr) -> None:
        val = lambda op: self._value(frame, op)  # noqa: E731 - keeps the cases below one line each
        match instr:
            case nodes.BinOp(dest=d, op=op, left=a, right=b):
                frame.temps[d.id] = binop(op, val(a), val(b), a.type)
            case nodes.UnOp(dest=d, op="not", operand=a):
                frame.temps[d.id] = not val(a)
            case nodes.UnOp(dest=d, op="neg", operand=a):
                x = val(a)
                frame.temps[d.id] = wrap_i32(-x) if isinstance(d.type, Int) else -x
            case nodes.Convert(dest=d, operand=a, factor=f):
                x = val(a)
                frame.temps[d.id] = (
                    x if f.is_one else _arith("mul", x, f.rounded(_bits(a.type)), _bits(a.type))
                )
            case nodes.Cast(dest=d, operand=a):
                frame.temps[d.id] = cast(val(a), a.type, d.type)
            case nodes.Lookup(dest=d, table=name, operand=a):
                t = next(t for t in frame.instance.component.tables if t.name == name)
                rounding = to_binary32 if t.result_type.bits == 32 else None
                frame.temps[d.id] = table_lookup(val(a), t.xs, t.dxs, t.ys, t.dys, rounding)
            case nodes.Call(dest=d, func=func, args=args):
                frame.temps[d.id] = builtin(func, [val(a) for a in args], args[0].type)
            case nodes.ProcCall(dest=d, path=path, proc=name, args=args):
                owner = self._owner(frame.instance, path)
                proc = next(p for p in owner.component.procs if p.name == name)
                result = self._call_proc(owner, proc, [val(a) for a in args])
                if d is not None:
                    frame.temps[d.id] = result
            case nodes.Copy(dest=dest, value=v):
                self._assign(frame, dest, val(v))
            case nodes.Declare(local=local, value=v):
                frame.locals[local.name] = val(v)
            case nodes.Load(dest=d, pool=p, index=i):
                pool = val(p)
                frame.temps[d.id] = pool[_checked_index(pool, val(i), p, instr.span)]
            case nodes.Store(pool=p, index=i, value=v):
                pool = val(p)
                pool[_checked_index(pool, val(i), p, instr.span)] = val(v)
            case nodes.Logical(dest=d, op=op, left=a, right_block=rb, right=b):
                left = val(a)
                if left == (op == "or"):  # `TRUE OR _` and `FALSE AND _` are decided
                    frame.temps[d.id] = left
                else:
                    self._block(frame, rb)
                    frame.temps[d.id] = val(b)
            case nodes.If(branches=branches, orelse=orelse):
                for br in branches:
                    self._block(frame, br.condition_block)
                    if val(br.condition):
                        self._block(frame, br.body)
                        break
                else:
                    if orelse is not None:
                        self._block(frame, orelse)
            case nodes.For(var=v, start=a, stop=b, bounds_block=bb, body=body):
                self._block(frame, bb)
                try:
                    for k in range(val(a), val(b)):
                        frame.locals[v.name] = k
                        self._block(frame, body)
                except _Broken:
                    pass
            case nodes.While(condition_block=cb, condition=c, body=body):
                try:
                    while True:
                        self._block(frame, cb)
                        if not val(c):
                            break
                        self._block(frame, body)
                except _Broken:
                    pass
            case nodes.Break():
                raise _Broken
            case nodes.Return(value=v):
                raise _Returned(None if v is None else val(v))
            case nodes.Assert():
                pass  # clauses change no result (ir/contracts.py compiles them into checks)
            case nodes.ContractFailed(clause=c):
                raise InterpreterError(f"line {c.span.line}: {c.kind} {c.text} does not hold")
            case _:
                raise AssertionError(instr)


def _checked_index(pool: list, index: int, ref: nodes.Variable, span) -> int:
    if not 0 <= index < len(pool):
        raise InterpreterError(
            f"line {span.line}: index {index} is out of range for POOL '{ref.name}' "
            f"({len(pool)} elements)"
        )
    return index


def _arith(op: str, x: float, y: float, bits: int) -> float:
    """IEEE + - * / in binary64, rounded once to binary32 when bits == 32."""
    if op == "add":
        r = x + y
    elif op == "sub":
        r = x - y
    elif op == "mul":
        r = x * y
    else:
        r = float_div(x, y)
    return to_binary32(r) if bits == 32 else r


_COMPARE = {
    "lt": lambda x, y: x < y,
    "le": lambda x, y: x <= y,
    "gt": lambda x, y: x > y,
    "ge": lambda x, y: x >= y,
    "eq": lambda x, y: x == y,
    "ne": lambda x, y: x != y,
}


def binop(op: str, x, y, operand_type: Type):
    if op in _COMPARE:
        return _COMPARE[op](x, y)  # Python float comparisons are IEEE (NaN is unordered)
    if isinstance(operand_type, Int):
        return i32_arith(op, x, y)
    assert isinstance(operand_type, Float)  # BOOL has only comparisons
    return _arith(op, x, y, operand_type.bits)


def cast(x, source: Type, dest: Type):
    if isinstance(dest, Int):
        return i32_from_float(x)
    if isinstance(source, Int):
        return round_to(x, dest)  # exact integer, rounded once (C: (float)i32)
    assert isinstance(dest, Float)  # a cast is to I32, F32 or F64
    return to_binary32(x) if dest.bits == 32 else x


def _min(a, b):
    return b if b < a else a


def _max(a, b):
    return b if b > a else a


_PORTABLE = ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "log", "hypot")


def builtin(func: str, args: list, first: Type):
    """A built-in function on values whose first argument has type `first`."""
    x = args[0]
    match func:
        case "min":
            return _min(x, args[1])
        case "max":
            return _max(x, args[1])
        case "clamp":
            return _min(_max(x, args[1]), args[2])
        case "is_nan":
            return math.isnan(x)
        case "is_finite":
            return math.isfinite(x)
        case "len":
            return len(x)
        case "abs":
            return wrap_i32(abs(x)) if isinstance(first, Int) else math.fabs(x)
        case "floor":
            return (
                x if x == 0 or not math.isfinite(x) else float(math.floor(x))
            )  # keeps -0.0, inf, nan
        case "sqrt":
            r = math.sqrt(x) if x >= 0 or math.isnan(x) else math.nan
            return to_binary32(r) if isinstance(first, Float) and first.bits == 32 else r
    if func in _PORTABLE:
        single = isinstance(first, Float) and first.bits == 32
        return portable_function(func + ("f" if single else ""))(*args)
    raise AssertionError(func)
