"""`--contracts check`: the clauses compiled into ordinary IR, so both backends check them at run
time with nothing to learn but one instruction (ContractFailed) and three PROC names.

- a PROC's REQUIREs are checked on entry; its ENSUREs before every RETURN, with RESULT the value
  about to be returned (held in a local named RESULT, a keyword no user name can be);
- an ASSERT becomes `IF NOT cond: fail` where it stands;
- a component's clauses become PROCs named by keywords, which no user PROC can be: `REQUIRE()`,
  called by step() before the loops; `ENSURE(x, ...)`, called by step() after them with the values
  the STATE/OUTPUT fields `x` had before (each parameter is named after the field it snapshots, OLD(x)
  reads it), checking the ENSUREs and the INVARIANTs of the component and its sub-instances; and
  `INVARIANT()`, also called at the end of initialisation.
- a quantified clause is a FOR over its constant range; a POOL index in a clause that is out of range
  fails the clause and reads element 0 instead (clamped), never outside the pool.

Without `--contracts check` nothing of this exists: ASSERT instructions are skipped by both
backends and the clauses generate no code.
"""

from dataclasses import replace

from aerolang.ir import nodes
from aerolang.ir.ops import Builtin, Op
from aerolang.ir.types import BOOL, I32, Pool
from aerolang.ir.walk import instructions

# The PROC names the backends call from step() and init (keywords: no user PROC has them).
REQUIRE, ENSURE, INVARIANT = "REQUIRE", "ENSURE", "INVARIANT"
RESULT = "RESULT"
SYNTHESIZED = frozenset((REQUIRE, ENSURE, INVARIANT))


def check_contracts(module: nodes.Module) -> nodes.Module:
    comps = {c.name: c for c in module.components}
    return replace(module, components=tuple(_component(c, comps) for c in module.components))


class _Temps:
    """Fresh temporary ids above those a body already uses."""

    def __init__(self, *blocks: nodes.Block):
        self.next = 1 + max(
            (
                dest.id
                for b in blocks
                for i in instructions(b)
                if isinstance(dest := getattr(i, "dest", None), nodes.Temp)
            ),
            default=0,
        )

    def temp(self, t) -> nodes.Temp:
        self.next += 1
        return nodes.Temp(self.next, t)


def _component(comp: nodes.Component, comps: dict) -> nodes.Component:
    procs = [_proc(p) for p in comp.procs]
    requires = [c for c in comp.clauses if c.kind == "REQUIRE"]
    ensures = [c for c in comp.clauses if c.kind == "ENSURE"]
    if requires:
        procs.append(_synthesized(REQUIRE, (), requires, comp.span))
    if ensures or _has_invariants(comp, comps):
        olds = sorted(
            {
                op.field.name
                for c in ensures
                for op in _clause_operands(c)
                if isinstance(op, nodes.Old)
            }
        )
        fields = {f.name: f for f in comp.fields}
        params = tuple(nodes.Local(name, fields[name].type) for name in olds)
        old_of = {name: local for name, local in zip(olds, params)}
        ensures = [
            _substituted(c, lambda op: old_of[op.field.name] if isinstance(op, nodes.Old) else op)
            for c in ensures
        ]
        invariant_calls = _invariant_calls(comp, comps)
        procs.append(_synthesized(ENSURE, params, ensures, comp.span, invariant_calls))
        procs.append(_synthesized(INVARIANT, (), [], comp.span, invariant_calls))
    loops = tuple(
        replace(lp, body=_rewrite(lp.body, [], None, _Temps(lp.body))) for lp in comp.loops
    )
    return replace(comp, procs=tuple(procs), loops=loops, clauses=())


def _has_invariants(comp: nodes.Component, comps: dict) -> bool:
    if any(c.kind == "INVARIANT" for c in comp.clauses):
        return True
    return any(_has_invariants(comps[i.component], comps) for i in comp.instances)


def _invariant_calls(comp: nodes.Component, comps: dict) -> list:
    """The component's own INVARIANT checks and a call of each sub-instance's INVARIANT()."""
    out: list = [c for c in comp.clauses if c.kind == "INVARIANT"]
    for inst in comp.instances:
        if _has_invariants(comps[inst.component], comps):
            out.append(nodes.ProcCall(None, (inst.name,), inst.component, INVARIANT, (), inst.span))
    return out


def _synthesized(name, params, clauses, span, extra=()) -> nodes.Proc:
    body = nodes.Block(())
    temps = _Temps(*(c.block for c in clauses if isinstance(c, nodes.Clause)))
    code: list = []
    for item in [*clauses, *extra]:
        if isinstance(item, nodes.Clause):
            code += _check(item, temps)
        else:
            code.append(item)
    body = nodes.Block(tuple(code))
    return nodes.Proc(name, tuple(params), None, (), body, span)


def _proc(p: nodes.Proc) -> nodes.Proc:
    if not p.clauses and not any(isinstance(i, nodes.Assert) for i in instructions(p.body)):
        return replace(p, clauses=())
    temps = _Temps(p.body, *(c.block for c in p.clauses))
    requires = [c for c in p.clauses if c.kind == "REQUIRE"]
    ensures = [c for c in p.clauses if c.kind == "ENSURE"]
    result = nodes.Local(RESULT, p.result) if p.result is not None else None
    if result is not None:
        ensures = [
            _substituted(c, lambda op: result if isinstance(op, nodes.Result) else op)
            for c in ensures
        ]
    body = _rewrite(p.body, ensures, result, temps)
    head: list = [i for c in requires for i in _check(c, temps)]
    if result is not None and ensures:
        head.append(nodes.Declare(result, _zero(p.result), p.span))
    tail: list = []
    if p.result is None:  # the end of a PROC without result is a RETURN too
        tail = [i for c in ensures for i in _check(c, temps)]
    return replace(p, body=nodes.Block((*head, *body.body, *tail)), clauses=())


def _rewrite(block: nodes.Block, ensures, result, temps: _Temps) -> nodes.Block:
    out: list = []
    for i in block.body:
        match i:
            case nodes.Assert(clause=c):
                out += _check(c, temps)
            case nodes.Return(value=v) if ensures:
                if v is not None and result is not None:
                    out.append(nodes.Copy(result, v, i.span))
                    out += [x for c in ensures for x in _check(c, temps)]
                    out.append(nodes.Return(result, i.span))
                else:
                    out += [x for c in ensures for x in _check(c, temps)]
                    out.append(i)
            case nodes.If(branches=branches, orelse=orelse):
                out.append(
                    replace(
                        i,
                        branches=tuple(
                            replace(b, body=_rewrite(b.body, ensures, result, temps))
                            for b in branches
                        ),
                        orelse=_rewrite(orelse, ensures, result, temps)
                        if orelse is not None
                        else None,
                    )
                )
            case nodes.For(body=body) | nodes.While(body=body):
                out.append(replace(i, body=_rewrite(body, ensures, result, temps)))
            case _:
                out.append(i)
    return nodes.Block(tuple(out))


def _check(c: nodes.Clause, temps: _Temps) -> list:
    """`IF NOT cond: fail` for one clause, its temporaries renumbered (a clause is checked at
    every RETURN, so its code may appear more than once in a body)."""
    block, cond, guards = _fresh(c.block, c.condition, temps, c.span)
    negated = temps.temp(BOOL)
    fail = nodes.ContractFailed(c, c.span)
    checks = [
        nodes.If(
            (
                nodes.Branch(
                    nodes.Block((*block.body, nodes.UnOp(negated, Op.NOT, cond, c.span))),
                    negated,
                    nodes.Block((fail,)),
                    c.span,
                ),
            ),
            None,
            c.span,
        )
    ]
    checks = guards + checks
    if c.range is None:
        return checks
    return [
        nodes.For(
            c.range.var,
            nodes.Const(c.range.start, I32),
            nodes.Const(c.range.stop, I32),
            nodes.Block(()),
            nodes.Block(tuple(checks)),
            c.span,
        )
    ]


def _fresh(block: nodes.Block, cond, temps: _Temps, span):
    """The clause's block with new temporary ids. A POOL index that is not a constant inside the
    pool is tested first: out of range, the clause is false and the rest of it is not evaluated
    (the test short-circuits, as AND does); in range, the access reads through clamp(index, 0, N-1),
    the form every backend knows to be inside the pool."""
    mapping: dict[int, nodes.Temp] = {}

    def op(o):
        if isinstance(o, nodes.Temp):
            if o.id not in mapping:
                mapping[o.id] = temps.temp(o.type)
            return mapping[o.id]
        return o

    renamed = [_map_operands(i, op) for i in block.body]
    final = op(cond)

    def build(instrs: list) -> tuple[list, nodes.Operand]:
        for k, i in enumerate(instrs):
            if (
                isinstance(i, nodes.Load)
                and isinstance(i.pool.type, Pool)
                and not _constant_inside(i.index, i.pool.type.size)
            ):
                size = i.pool.type.size
                low, high, ok = temps.temp(BOOL), temps.temp(BOOL), temps.temp(BOOL)
                safe = temps.temp(I32)
                test = nodes.BinOp(high, Op.LT, i.index, nodes.Const(size, I32), i.span)
                clamped = nodes.Call(
                    safe,
                    Builtin.CLAMP,
                    (i.index, nodes.Const(0, I32), nodes.Const(size - 1, I32)),
                    i.span,
                )
                rest, value = build(instrs[k + 1 :])
                both = temps.temp(BOOL)
                inner = nodes.Block((clamped, replace(i, index=safe), *rest))
                return [
                    *instrs[:k],
                    nodes.BinOp(low, Op.GE, i.index, nodes.Const(0, I32), i.span),
                    nodes.Logical(ok, Op.AND, low, nodes.Block((test,)), high, i.span),
                    nodes.Logical(both, Op.AND, ok, inner, value, span),
                ], both
        return list(instrs), final

    body, value = build(renamed)
    return nodes.Block(tuple(body)), value, []


def _constant_inside(index, size: int) -> bool:
    return isinstance(index, nodes.Const) and 0 <= index.value < size


def _map_operands(i, fn):
    match i:
        case nodes.BinOp():
            return replace(i, left=fn(i.left), right=fn(i.right), dest=fn(i.dest))
        case nodes.UnOp() | nodes.Convert() | nodes.Cast():
            return replace(i, operand=fn(i.operand), dest=fn(i.dest))
        case nodes.Call():
            return replace(i, args=tuple(fn(a) for a in i.args), dest=fn(i.dest))
        case nodes.Load():
            return replace(i, index=fn(i.index), pool=fn(i.pool), dest=fn(i.dest))
        case nodes.Logical():
            return replace(
                i,
                left=fn(i.left),
                right=fn(i.right),
                dest=fn(i.dest),
                right_block=nodes.Block(tuple(_map_operands(x, fn) for x in i.right_block.body)),
            )
    return i


def _substituted(c: nodes.Clause, fn) -> nodes.Clause:
    return replace(
        c,
        block=nodes.Block(tuple(_map_operands(i, fn) for i in c.block.body)),
        condition=fn(c.condition),
    )


def _clause_operands(c: nodes.Clause):
    found = []

    def collect(o):
        found.append(o)
        return o

    for i in instructions(c.block):
        _map_operands(i, collect)
    collect(c.condition)
    return found


def _zero(t):
    from fractions import Fraction

    from aerolang.ir.types import Bool, Float

    if isinstance(t, Bool):
        return nodes.Const(False, t)
    if isinstance(t, Float):
        return nodes.Const(Fraction(0), t)
    return nodes.Const(0, t)
