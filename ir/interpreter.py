"""The reference interpreter: executes the typed IR with the exact semantics of docs/language.md
("Execution model"), one instruction at a time, so the generated Python and C can be checked against it.

It is deliberately plain: it walks the structure (scheduling, calls, control flow, POOL
accesses) and leaves what each operation computes to ir/semantics.py, the one definition, in its
run-time mode. Values are Python objects: an F32 is a Python float that always holds a binary32
value, an F64 a float, an I32 or ENUM an int, a BOOL a bool, a POOL a list.
"""

from dataclasses import dataclass
from math import lcm

from aerolang.ir import nodes, semantics
from aerolang.ir.floats import to_binary32
from aerolang.ir.ops import Op
from aerolang.ir.semantics import constant_value, round_to, table_lookup, zero
from aerolang.ir.types import Pool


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


class Interpreter:
    """Runs the components of one checked module."""

    def __init__(self, module: nodes.Module):
        self.module = module
        self.components = {c.name: c for c in module.components}
        self.consts = {c.name: constant_value(c.value) for c in module.consts}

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
                return constant_value(op)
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
            case (
                nodes.BinOp(dest=d)
                | nodes.UnOp(dest=d)
                | nodes.Convert(dest=d)
                | nodes.Cast(dest=d)
                | nodes.Call(dest=d)
            ):
                frame.temps[d.id] = semantics.evaluate(instr, val, exact=False)
            case nodes.Lookup(dest=d, table=name, operand=a):
                t = next(t for t in frame.instance.component.tables if t.name == name)
                rounding = to_binary32 if t.result_type.bits == 32 else None
                frame.temps[d.id] = table_lookup(val(a), t.xs, t.dxs, t.ys, t.dys, rounding)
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
                if left == (op is Op.OR):  # `TRUE OR _` and `FALSE AND _` are decided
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
