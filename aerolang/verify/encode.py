"""A component's step as a transition relation: the IR executed symbolically into SMT terms.

State is every field of the instance tree (keyed by its path, `("sub", "y")`) plus the tick counter
modulo the hyperperiod. `step()` runs, as section 8 says, every loop whose `every` divides the tick,
in schedule order; each assignment is guarded by the path condition (`x := ite(active, new, x)`),
so IF branches, AND/OR short circuits and RETURN are exact without path splitting. PROC calls are
inlined (a PROC's REQUIREs become obligations at the call, its ENSUREs at its end with RESULT bound),
FOR loops with constant bounds are unrolled, WHILE is Unsupported. Every clause, every POOL index
and every PROC REQUIRE met on the way becomes an Obligation: `guard -> condition`.
"""

from dataclasses import dataclass, field
from math import lcm

import z3

from aerolang.ir import nodes
from aerolang.ir.interpreter import round_to
from aerolang.ir.types import Float, Pool, Type
from aerolang.verify import semantics as sem
from aerolang.verify.semantics import Unsupported

MAX_UNROLLED_ITERATIONS = 4096


@dataclass(frozen=True, slots=True)
class Target:
    """What an obligation is about: a written clause, or an implicit POOL index obligation."""

    key: str  # "clause 3" or "index 12:9"
    kind: str  # REQUIRE (of a PROC) ENSURE INVARIANT ASSERT INDEX
    text: str
    span: object
    clause: nodes.Clause | None = None

    @property
    def title(self) -> str:
        if self.kind == "INDEX":
            return f"POOL index in bounds ({self.text})"
        return f"{self.kind} {self.text}"


@dataclass(slots=True)
class Obligation:
    target: Target
    guard: z3.BoolRef
    condition: z3.BoolRef

    def holds(self) -> z3.BoolRef:
        return self.condition if z3.is_true(self.guard) else z3.Implies(self.guard, self.condition)


@dataclass(slots=True)
class Frame:
    prefix: tuple[str, ...]  # the instance whose body runs
    component: nodes.Component
    locals: dict[str, z3.ExprRef] = field(default_factory=dict)
    temps: dict[int, z3.ExprRef] = field(default_factory=dict)
    returned: z3.BoolRef = field(default_factory=lambda: z3.BoolVal(False))
    broken: z3.BoolRef = field(default_factory=lambda: z3.BoolVal(False))  # a BREAK of the FOR
    result: z3.ExprRef | None = None
    old: dict | None = None  # OLD(x) values, in a component's ENSURE
    in_clause: Target | None = None  # a clause's condition: index checks make it false instead
    clause_ok: list = field(default_factory=list)


class Model:
    """The transition system of one instance of a component with LOOPs."""

    def __init__(self, module: nodes.Module, component: str, params: dict[str, object]):
        self.module = module
        self.given_params = dict(params)
        self.components = {c.name: c for c in module.components}
        self.root = self.components[component]
        self.consts = {c.name: c for c in module.consts}
        self.functions = sem.Functions()
        self.every = [loop.every for loop in self.root.loops]
        self.hyperperiod = lcm(*self.every) if self.every else 1
        # field path -> (type, initial value term); PARAMs are constants of the run
        self.fields: dict[tuple[str, ...], nodes.Field] = {}
        self.param_values: dict[tuple[str, ...], z3.ExprRef] = {}
        self.free_params: list[tuple[tuple[str, ...], nodes.Field]] = []
        self._collect((), self.root, params, top=True)
        self.state_keys = [k for k, f in self.fields.items() if f.kind != "PARAM"]
        self.input_keys = [
            k for k in self.state_keys if len(k) == 1 and self.fields[k].kind == "INPUT"
        ]
        self.targets: dict[str, Target] = {}

    def _collect(self, prefix, comp: nodes.Component, params: dict, top: bool) -> None:
        for f in comp.fields:
            key = (*prefix, f.name)
            self.fields[key] = f
            if f.kind == "PARAM":
                if f.name in params:
                    self.param_values[key] = _value_term(params[f.name], f.type)
                elif f.init is not None:
                    self.param_values[key] = _init_term(f)
                elif top:
                    self.param_values[key] = z3.Const("param_" + "_".join(key), sem.sort_of(f.type))
                    self.free_params.append((key, f))
                else:
                    raise Unsupported(f"PARAM {'.'.join(key)} has no value")
        for inst in comp.instances:
            self._collect(
                (*prefix, inst.name),
                self.components[inst.component],
                dict((n, c.value) for n, c in inst.args),
                top=False,
            )

    # --- states ---------------------------------------------------------------------------------
    def initial_state(self) -> dict:
        state = {k: _init_term(self.fields[k]) for k in self.state_keys}
        state["tick"] = z3.BitVecVal(0, 32)
        return state

    def free_state(self, name: str) -> tuple[dict, list]:
        """Any state: every field a fresh constant, the tick anywhere in the hyperperiod."""
        state = {
            k: z3.Const(f"{name}_{'_'.join(k)}", sem.sort_of(self.fields[k].type))
            for k in self.state_keys
        }
        state["tick"] = z3.BitVec(f"{name}_tick", 32)
        return state, [z3.ULT(state["tick"], self.hyperperiod)]

    def inputs(self, step: int) -> dict:
        return {
            k: z3.Const(f"in{step}_{k[0]}", sem.sort_of(self.fields[k].type))
            for k in self.input_keys
        }

    # --- the step ----------------------------------------------------------------------------
    def step(self, state: dict, inputs: dict) -> tuple[dict, list[Obligation], list[z3.BoolRef]]:
        """The state after one step from `state` with these INPUT values, the obligations met on
        the way, and the assumptions (the component's REQUIREs on these inputs)."""
        run = _Run(self, dict(state))
        run.state.update(inputs)
        assumptions = [
            run.clause(c, Frame((), self.root), z3.BoolVal(True))
            for c in self.root.clauses
            if c.kind == "REQUIRE"
        ]
        for loop, every in zip(self.root.loops, self.every):
            due = z3.BoolVal(True) if every == 1 else z3.URem(state["tick"], every) == 0
            run.block(loop.body, Frame((), self.root), due)
        before = state
        tick = state["tick"]
        run.state["tick"] = (
            z3.BitVecVal(0, 32) if self.hyperperiod == 1 else z3.URem(tick + 1, self.hyperperiod)
        )
        after = run.state
        for c in self.root.clauses:
            if c.kind == "ENSURE":
                frame = Frame((), self.root, old={k: before[k] for k in self.state_keys})
                run.obligation(
                    self.target_of(c), z3.BoolVal(True), run.clause(c, frame, z3.BoolVal(True))
                )
        run.obligations += self.state_obligations(after)
        return after, run.obligations, assumptions

    def state_obligations(self, state: dict) -> list[Obligation]:
        """The INVARIANTs of the component and of every sub-instance, on `state`."""
        run = _Run(self, dict(state))
        self._invariants(run, (), self.root)
        return run.obligations

    def _invariants(self, run: "_Run", prefix, comp: nodes.Component) -> None:
        for c in comp.clauses:
            if c.kind == "INVARIANT":
                cond = run.clause(c, Frame(prefix, comp), z3.BoolVal(True))
                run.obligation(self.target_of(c), z3.BoolVal(True), cond)
        for inst in comp.instances:
            self._invariants(run, (*prefix, inst.name), self.components[inst.component])

    def proc_conditions(self, proc: nodes.Proc, state: dict):
        """One PROC on its own (`verify --proc`): its arguments free, `state` as given. Returns the
        argument constants, the assumptions (its REQUIREs) and the obligations (its ENSUREs, and
        what its body meets: ASSERTs, indices, the REQUIREs of the PROCs it calls)."""
        run = _Run(self, dict(state))
        args = {p.name: z3.Const(f"arg_{p.name}", sem.sort_of(p.type)) for p in proc.params}
        frame = Frame((), self.root, locals=dict(args))
        assumptions = [
            run.clause(c, frame, z3.BoolVal(True)) for c in proc.clauses if c.kind == "REQUIRE"
        ]
        run.block(proc.body, frame, z3.BoolVal(True))
        for c in proc.clauses:
            if c.kind == "ENSURE":
                if proc.result is not None and frame.result is None:
                    raise Unsupported(f"PROC {proc.name} returns no value")
                run.obligation(
                    self.target_of(c), z3.BoolVal(True), run.clause(c, frame, z3.BoolVal(True))
                )
        return args, assumptions, run.obligations

    def target_of(self, c: nodes.Clause) -> Target:
        key = f"clause {c.id}"
        if key not in self.targets:
            self.targets[key] = Target(key, c.kind, c.text, c.span, c)
        return self.targets[key]

    def index_target(self, span, pool: str, size: int) -> Target:
        key = f"index {span.line}:{span.col}"
        if key not in self.targets:
            self.targets[key] = Target(
                key, "INDEX", f"'{pool}' has {size} elements, line {span.line}", span
            )
        return self.targets[key]


def _not(term):
    return z3.BoolVal(True) if z3.is_false(term) else z3.Not(term)


def _active(guard, frame: Frame):
    """Where an assignment takes effect: on the path, and not after a RETURN."""
    return sem.conj(guard, _not(frame.returned), _not(frame.broken))


def _init_term(f: nodes.Field) -> z3.ExprRef:
    if isinstance(f.type, Pool):
        element = (
            sem.constant(f.init.value, f.type.element)
            if f.init is not None
            else sem.zero(f.type.element)
        )
        return z3.K(sem.I32_SORT, element)
    if f.init is None:
        return sem.zero(f.type)
    return sem.constant(f.init.value, f.type)


def _value_term(value, t: Type) -> z3.ExprRef:
    return sem.constant(round_to(value, t) if isinstance(t, Float) else value, t)


class _Run:
    """Symbolic execution of bodies over one state (mutated in place)."""

    def __init__(self, model: Model, state: dict):
        self.model = model
        self.state = state
        self.obligations: list[Obligation] = []

    def obligation(self, target: Target, guard, condition) -> None:
        self.obligations.append(Obligation(target, guard, condition))

    # --- operands -------------------------------------------------------------------------------
    def value(self, frame: Frame, op: nodes.Operand):
        match op:
            case nodes.Const(value=v, type=t):
                return sem.constant(v, t)
            case nodes.Temp(id=i):
                return frame.temps[i]
            case nodes.Local(name=n):
                return frame.locals[n]
            case nodes.FieldRef(path=path, name=n):
                return self.read((*frame.prefix, *path, n))
            case nodes.ConstRef(name=n):
                c = self.model.consts[n]
                return sem.constant(c.value.value, c.type)
            case nodes.Old(field=f):
                return frame.old[(*frame.prefix, f.name)]
            case nodes.Result():
                return frame.result
        raise Unsupported(f"operand {op}")

    def read(self, key):
        if key in self.model.param_values:
            return self.model.param_values[key]
        return self.state[key]

    def assign(self, frame: Frame, dest: nodes.Variable, value, guard) -> None:
        active = _active(guard, frame)
        if isinstance(dest, nodes.Local):
            old = frame.locals.get(dest.name)
            frame.locals[dest.name] = value if old is None else z3.If(active, value, old)
        else:
            key = (*frame.prefix, *dest.path, dest.name)
            self.state[key] = z3.If(active, value, self.state[key])

    # --- clauses ------------------------------------------------------------------------------
    def clause(self, c: nodes.Clause, frame: Frame, guard) -> z3.BoolRef:
        """The clause's condition in this frame (a quantified clause: the conjunction over its range;
        an index out of range makes it false)."""
        frame.in_clause = self.model.target_of(c)
        values = range(c.range.start, c.range.stop) if c.range is not None else [None]
        parts = []
        try:
            for v in values:
                if c.range is not None:
                    frame.locals[c.range.var.name] = z3.BitVecVal(v, 32)
                frame.clause_ok = []
                self.block(c.block, frame, guard)
                parts.append(sem.conj(*frame.clause_ok, self.value(frame, c.condition)))
        finally:
            frame.in_clause = None
            frame.clause_ok = []
        return sem.conj(*parts) if parts else z3.BoolVal(True)

    # --- instructions -----------------------------------------------------------------------
    def block(self, block: nodes.Block, frame: Frame, guard) -> None:
        for instr in block.body:
            self.instr(instr, frame, guard)

    def instr(self, i: nodes.Instr, frame: Frame, guard) -> None:
        val = lambda op: self.value(frame, op)  # noqa: E731
        match i:
            case nodes.BinOp(dest=d, op=op, left=a, right=b):
                frame.temps[d.id] = sem.binop(op, val(a), val(b), a.type)
            case nodes.UnOp(dest=d, op="not", operand=a):
                frame.temps[d.id] = z3.Not(val(a))
            case nodes.UnOp(dest=d, op="neg", operand=a):
                frame.temps[d.id] = sem.negate(val(a), a.type)
            case nodes.Convert(dest=d, operand=a, factor=f):
                frame.temps[d.id] = sem.convert(val(a), f, a.type)
            case nodes.Cast(dest=d, operand=a):
                frame.temps[d.id] = sem.cast(val(a), a.type, d.type)
            case nodes.Call(dest=d, func=func, args=args):
                if func == "len":
                    frame.temps[d.id] = z3.BitVecVal(args[0].type.size, 32)
                else:
                    frame.temps[d.id] = sem.builtin(
                        func, [val(a) for a in args], [a.type for a in args], self.model.functions
                    )
            case nodes.ProcCall():
                self.proc_call(i, frame, guard)
            case nodes.Copy(dest=dest, value=v):
                self.assign(frame, dest, val(v), guard)
            case nodes.Declare(local=local, value=v):
                self.assign(frame, local, val(v), guard)
            case nodes.Load(dest=d, pool=p, index=x):
                index = self.index(i, frame, p, val(x), guard)
                frame.temps[d.id] = z3.Select(val(p), index)
            case nodes.Store(pool=p, index=x, value=v):
                index = self.index(i, frame, p, val(x), guard)
                key = (*frame.prefix, *p.path, p.name)
                active = _active(guard, frame)
                self.state[key] = z3.If(
                    active, z3.Store(self.state[key], index, val(v)), self.state[key]
                )
            case nodes.Logical(dest=d, op=op, left=a, right_block=rb, right=b):
                left = val(a)
                decided = left if op == "or" else z3.Not(left)
                self.block(rb, frame, sem.conj(guard, z3.Not(decided)))
                right = val(b)
                frame.temps[d.id] = z3.Or(left, right) if op == "or" else z3.And(left, right)
            case nodes.If(branches=branches, orelse=orelse):
                taken = z3.BoolVal(False)
                for br in branches:
                    self.block(br.condition_block, frame, sem.conj(guard, _not(taken)))
                    cond = val(br.condition)
                    here = sem.conj(guard, _not(taken), cond)
                    self.block(br.body, frame, here)
                    taken = sem.disj(taken, cond)
                if orelse is not None:
                    self.block(orelse, frame, sem.conj(guard, _not(taken)))
            case nodes.For(var=v, start=a, stop=b, bounds_block=bb, body=body):
                self.block(bb, frame, guard)
                start, stop = z3.simplify(val(a)), z3.simplify(val(b))
                if not (z3.is_bv_value(start) and z3.is_bv_value(stop)):
                    raise Unsupported(
                        f"the FOR at line {i.span.line} has bounds that are not constant"
                    )
                lo, hi = start.as_signed_long(), stop.as_signed_long()
                if hi - lo > MAX_UNROLLED_ITERATIONS:
                    raise Unsupported(
                        f"the FOR at line {i.span.line} runs more than {MAX_UNROLLED_ITERATIONS} times"
                    )
                outer, frame.broken = frame.broken, z3.BoolVal(False)
                for k in range(lo, hi):
                    frame.locals[v.name] = z3.BitVecVal(k, 32)
                    self.block(body, frame, guard)
                frame.broken = outer
            case nodes.Break():
                frame.broken = sem.disj(frame.broken, _active(guard, frame))
            case nodes.While():
                raise Unsupported(f"the WHILE at line {i.span.line} (unbounded)")
            case nodes.Return(value=v):
                active = _active(guard, frame)
                if v is not None:
                    value = val(v)
                    frame.result = (
                        value if frame.result is None else z3.If(active, value, frame.result)
                    )
                frame.returned = sem.disj(frame.returned, active)
            case nodes.Assert(clause=c):
                active = _active(guard, frame)
                saved = frame.in_clause, frame.clause_ok
                cond = self.clause(c, frame, active)
                frame.in_clause, frame.clause_ok = saved
                self.obligation(self.model.target_of(c), active, cond)
            case _:
                raise Unsupported(f"instruction {type(i).__name__}")

    def index(self, i, frame: Frame, pool: nodes.Variable, index, guard):
        size = pool.type.size if isinstance(pool.type, Pool) else None
        if size is None:
            raise Unsupported("LIST values")
        ok = z3.And(index >= 0, index < size)
        if z3.is_true(z3.simplify(ok)):
            return index
        if frame.in_clause is not None:
            frame.clause_ok.append(ok)
        else:
            target = self.model.index_target(i.span, pool.name, size)
            self.obligation(target, _active(guard, frame), ok)
        return index

    def proc_call(self, call: nodes.ProcCall, frame: Frame, guard) -> None:
        prefix = (*frame.prefix, *call.path)
        comp = self.model.components[call.component]
        proc = next(p for p in comp.procs if p.name == call.proc)
        args = [self.value(frame, a) for a in call.args]
        active = _active(guard, frame)
        inner = Frame(prefix, comp, locals={p.name: a for p, a in zip(proc.params, args)})
        for c in proc.clauses:
            if c.kind == "REQUIRE":
                self.obligation(self.model.target_of(c), active, self.clause(c, inner, active))
        depth = getattr(self, "_depth", 0)
        if depth > 64:
            raise Unsupported(f"calls nested more than 64 deep (recursion through '{proc.name}')")
        self._depth = depth + 1
        try:
            self.block(proc.body, inner, active)
        finally:
            self._depth = depth
        for c in proc.clauses:
            if c.kind == "ENSURE":
                self.obligation(self.model.target_of(c), active, self.clause(c, inner, active))
        if call.dest is not None:
            if inner.result is None:
                raise Unsupported(f"PROC {proc.name} returns no value")
            frame.temps[call.dest.id] = inner.result


def step_count_for_schedule(model: Model) -> int:
    return model.hyperperiod
