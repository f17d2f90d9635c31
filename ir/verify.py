"""The IR verifier: structural and type invariants every pass must preserve.

Run after lowering and after each pass in the tests; a violation is a compiler bug, never a user
error, so it raises instead of reporting a diagnostic.
"""

from fractions import Fraction
from typing import NoReturn

from aerolang.ir import nodes
from aerolang.ir.ops import Builtin, Op
from aerolang.ir.semantics import I32_MAX, I32_MIN
from aerolang.ir.types import Bool, Enum, Error, Float, Int, List, Pool, Type


class VerifyError(AssertionError):
    pass


def check_constant(const: nodes.Const, where: str) -> None:
    """A constant holds a value of its type: an I32 within the I32 range (a constant that escaped
    the wrap-around would be a different number in every backend), a BOOL a bool, a float an
    exact rational or a binary64 value."""
    value, t = const.value, const.type
    match t:
        case Int():
            ok = type(value) is int and I32_MIN <= value <= I32_MAX
        case Bool():
            ok = type(value) is bool
        case Enum(members=members):
            ok = type(value) is int and 0 <= value < len(members)
        case Float():
            ok = type(value) in (Fraction, int, float)
        case _:
            ok = False
    if not ok:
        raise VerifyError(f"{where}: constant {value!r} is not a value of type {t}")


def _check_typed_constant(const: nodes.Const, expected: Type, where: str) -> None:
    check_constant(const, where)
    if const.type != expected:
        raise VerifyError(f"{where}: constant of type {const.type}, declared {expected}")


def verify_module(module: nodes.Module, scheduled: bool = True) -> None:
    """Raise VerifyError at the first broken invariant. Before the rates pass (`scheduled`
    False) the loops are in source order with no schedule yet."""
    comps = {c.name: c for c in module.components}
    for c in module.consts:
        _check_typed_constant(c.value, c.type, f"CONST {c.name}")
    for comp in module.components:
        _verify_declarations(comp, comps, scheduled)
    for inst in module.instances:
        _verify_instance(inst, comps, f"INSTANCE {inst.name}")
    for comp in module.components:
        fields = {f.name: f for f in comp.fields}
        subs = {i.name: comps[i.component] for i in comp.instances}
        procs = {p.name for p in comp.procs}
        for p in comp.procs:
            _Verifier(comp, fields, subs, procs, p.result).block(
                p.body, {q.name for q in p.params}, set()
            )
        for loop in comp.loops:
            if scheduled and loop.every < 1:
                raise VerifyError(f"{comp.name}.{loop.name}: every must be >= 1")
            _Verifier(comp, fields, subs, procs, None).block(loop.body, set(), set())
        periods = [loop.period_seconds for loop in comp.loops]
        if scheduled and periods != sorted(periods):
            raise VerifyError(f"{comp.name}: loops are not in schedule order")


def _verify_declarations(
    comp: nodes.Component, comps: dict[str, nodes.Component], scheduled: bool
) -> None:
    for f in comp.fields:
        if f.init is not None:
            element = f.type.element if isinstance(f.type, (Pool, List)) else f.type
            _check_typed_constant(f.init, element, f"{comp.name}.{f.name}")
    for inst in comp.instances:
        _verify_instance(inst, comps, f"{comp.name}.{inst.name}")
    for loop in comp.loops:
        check_constant(loop.period, f"{comp.name}.{loop.name} PERIOD")
        if scheduled and (not isinstance(loop.period.type, Float) or loop.period_seconds <= 0):
            raise VerifyError(f"{comp.name}.{loop.name}: the period is not a positive time")


def _verify_instance(inst: nodes.Instance, comps: dict[str, nodes.Component], where: str) -> None:
    if inst.component not in comps:
        raise VerifyError(f"{where}: unknown component {inst.component}")
    params = {f.name: f.type for f in comps[inst.component].fields if f.kind == "PARAM"}
    for name, value in inst.args:
        if name not in params:
            raise VerifyError(f"{where}: {inst.component} has no PARAM {name}")
        _check_typed_constant(value, params[name], f"{where}({name})")


class _Verifier:
    def __init__(self, comp, fields, subs, procs, result):
        self.comp, self.fields, self.subs, self.procs, self.result = (
            comp,
            fields,
            subs,
            procs,
            result,
        )
        self.defined_temps: set[int] = set()
        self.loop_depth = 0

    def fail(self, instr, why: str) -> NoReturn:
        raise VerifyError(
            f"{self.comp.name}: {why} in {type(instr).__name__} at line {instr.span.line}"
        )

    def block(self, block: nodes.Block, locals_: set[str], temps: set[int]) -> None:
        locals_, temps = set(locals_), set(temps)
        for instr in block.body:
            self.instr(instr, locals_, temps)

    def operand(self, instr, op, locals_, temps) -> None:
        match op:
            case nodes.Const():
                check_constant(op, f"{self.comp.name}, line {instr.span.line}")
            case nodes.Temp(id=i) if i not in temps:
                self.fail(instr, f"temporary %{i} used before its definition")
            case nodes.Local(name=n) if n not in locals_:
                self.fail(instr, f"local '{n}' used outside its scope")
            case nodes.FieldRef(path=(), name=n) if n not in self.fields:
                self.fail(instr, f"unknown field '{n}'")
            case nodes.FieldRef(path=(sub,), name=n) if sub not in self.subs:
                self.fail(instr, f"unknown sub-instance '{sub}'")
        if isinstance(op.type, Error):
            self.fail(instr, "an error type survived checking")

    def define(self, instr, dest, temps) -> None:
        if dest.id in self.defined_temps:
            self.fail(instr, f"temporary %{dest.id} defined twice")
        self.defined_temps.add(dest.id)
        temps.add(dest.id)

    def instr(self, instr: nodes.Instr, locals_: set[str], temps: set[int]) -> None:
        # Operands evaluated before the instruction's own regions run; the others are checked below,
        # inside the region that computes them.
        for field in ("left", "operand", "value", "index"):
            op = getattr(instr, field, None)
            if op is not None:
                self.operand(instr, op, locals_, temps)
        # the operation is a member of the IR's vocabulary (ir/ops.py), never a bare string
        if isinstance(instr, (nodes.BinOp, nodes.UnOp, nodes.Logical)) and type(instr.op) is not Op:
            self.fail(instr, f"operation {instr.op!r} is not an Op")
        if isinstance(instr, nodes.Call) and type(instr.func) is not Builtin:
            self.fail(instr, f"function {instr.func!r} is not a Builtin")
        match instr:
            case nodes.BinOp(dest=d, op=op, left=a, right=b):
                self.operand(instr, b, locals_, temps)
                _check_binop(self, instr, op, a.type, b.type, d.type)
                self.define(instr, d, temps)
            case nodes.UnOp(dest=d) | nodes.Convert(dest=d) | nodes.Cast(dest=d):
                self.define(instr, d, temps)
            case nodes.Lookup(dest=d, table=name, operand=a):
                self.operand(instr, a, locals_, temps)
                table = next((t for t in self.comp.tables if t.name == name), None)
                if table is None or a.type != table.arg_type or d.type != table.result_type:
                    self.fail(instr, f"lookup of TABLE {name} with {a.type}")
                self.define(instr, d, temps)
            case nodes.Call(dest=d, args=args):
                for a in args:
                    self.operand(instr, a, locals_, temps)
                self.define(instr, d, temps)
            case nodes.ProcCall(dest=d, path=path, proc=p, args=args):
                for a in args:
                    self.operand(instr, a, locals_, temps)
                if not path and p not in self.procs:
                    self.fail(instr, f"call to unknown PROC '{p}'")
                if d is not None:
                    self.define(instr, d, temps)
            case nodes.Copy(dest=d, value=v):
                self.operand(instr, d, locals_, temps)
                if d.type != v.type:
                    self.fail(instr, f"copy of {v.type} into {d.type}")
            case nodes.Declare(local=l, value=v):
                if l.type != v.type and not isinstance(v, nodes.Const):
                    self.fail(instr, f"LET of {v.type} into {l.type}")
                locals_.add(l.name)
            case nodes.Load(dest=d, pool=p):
                self.operand(instr, p, locals_, temps)
                if not isinstance(p.type, (Pool, List)) or p.type.element != d.type:
                    self.fail(instr, "load type differs from the pool element")
                self.define(instr, d, temps)
            case nodes.Store(pool=p, value=v):
                self.operand(instr, p, locals_, temps)
                if not isinstance(p.type, (Pool, List)) or p.type.element != v.type:
                    self.fail(instr, "store type differs from the pool element")
            case nodes.Break():
                if not self.loop_depth:
                    self.fail(instr, "break outside a loop")
            case nodes.Return(value=v):
                if (v is None) != (self.result is None) and v is not None:
                    self.fail(instr, "RETURN value in a body without result")
                if v is not None and v.type != self.result:
                    self.fail(instr, f"RETURN of {v.type}, declared {self.result}")
            case nodes.Logical(dest=d, left=a, right_block=rb, right=b):
                inner = set(temps)
                self.block_into(rb, locals_, inner)
                self.operand(instr, b, locals_, inner)
                self.define(instr, d, temps)
            case nodes.If(branches=branches, orelse=orelse):
                scope = set(
                    temps
                )  # condition temps of branch k are visible to later branches' blocks
                for br in branches:
                    self.block_into(br.condition_block, locals_, scope)
                    self.operand(instr, br.condition, locals_, scope)
                    if not isinstance(br.condition.type, Bool):
                        self.fail(instr, "condition is not BOOL")
                    self.block(br.body, locals_, scope)
                if orelse is not None:
                    self.block(orelse, locals_, scope)
            case nodes.For(var=v, start=a, stop=b, bounds_block=bb, body=body):
                scope = set(temps)
                self.block_into(bb, locals_, scope)
                for op in (a, b):
                    self.operand(instr, op, locals_, scope)
                    if not isinstance(op.type, Int):
                        self.fail(instr, "FOR bound is not I32")
                self.loop_depth += 1
                self.block(body, locals_ | {v.name}, scope)
                self.loop_depth -= 1
            case nodes.While(condition_block=cb, condition=c, body=body):
                scope = set(temps)
                self.block_into(cb, locals_, scope)
                self.operand(instr, c, locals_, scope)
                self.loop_depth += 1
                self.block(body, locals_, scope)
                self.loop_depth -= 1

    def block_into(self, block: nodes.Block, locals_: set[str], temps: set[int]) -> None:
        """A block whose temporaries stay visible afterwards (condition and bounds blocks)."""
        for instr in block.body:
            self.instr(instr, locals_, temps)


def _check_binop(v: _Verifier, instr, op: Op, a: Type, b: Type, d: Type) -> None:
    if op.is_comparison:
        if not isinstance(d, Bool) or (
            a != b and not (isinstance(a, Float) and isinstance(b, Float) and a.unit == b.unit)
        ):
            v.fail(instr, f"comparison of {a} and {b}")
        return
    if isinstance(a, Int) and isinstance(b, Int) and isinstance(d, Int):
        return
    if (
        not (isinstance(a, Float) and isinstance(b, Float) and isinstance(d, Float))
        or not a.bits == b.bits == d.bits
    ):
        v.fail(instr, f"'{op}' of {a} and {b} giving {d}")
    if op in (Op.ADD, Op.SUB) and not a.unit == b.unit == d.unit:
        v.fail(instr, f"'{op}' of different units")
    if (op is Op.MUL and d.unit != a.unit * b.unit) or (op is Op.DIV and d.unit != a.unit / b.unit):
        v.fail(instr, f"'{op}' result unit is wrong")
