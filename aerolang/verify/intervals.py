"""Interval abstract interpretation of a component's step: for every scalar STATE and OUTPUT, a range
with a NaN flag that holds after every step, per tick phase, from the initial state.

Floats are [lo, hi] (infinities allowed) plus "may be NaN"; each operation is computed on the
bounds in binary64, pushed outward by one ulp, and rounded outward to binary32 for F32, so the
result contains every value the rounded operation can give. I32 is [lo, hi], the whole range once
an operation may wrap. BOOL is the set of its possible values; a POOL is one summary of all its
elements. IF conditions refine the variables they compare with constants (`x < c`, `is_finite(x)`,
AND, NOT). RETURN and BREAK end their path (the states that reach the end are joined). The step
is iterated from the initial state, one abstract state per tick phase, joined and widened to the
program's constants, then to infinity.

The ranges are candidates for the SMT stage (engine.py), which proves them before any is used:
a mistake here can cost a lemma, never a verdict.
"""

import math
import struct
from dataclasses import dataclass

from aerolang.ir import nodes
from aerolang.ir.interpreter import round_to
from aerolang.ir.types import Bool, Float, Int, Pool

INF = math.inf
I32_LO, I32_HI = -(2**31), 2**31 - 1


class Unanalysable(Exception):
    pass


@dataclass(frozen=True, slots=True)
class F:
    lo: float
    hi: float
    nan: bool
    bits: int

    def join(self, o: "F") -> "F":
        return F(min(self.lo, o.lo), max(self.hi, o.hi), self.nan or o.nan, self.bits)


@dataclass(frozen=True, slots=True)
class Ints:
    lo: int
    hi: int

    def join(self, o: "Ints") -> "Ints":
        return Ints(min(self.lo, o.lo), max(self.hi, o.hi))


@dataclass(frozen=True, slots=True)
class B:
    t: bool
    f: bool

    def join(self, o: "B") -> "B":
        return B(self.t or o.t, self.f or o.f)


TOP_B = B(True, True)


def _f32(x: float) -> float:
    return (
        struct.unpack("<f", struct.pack("<f", x))[0]
        if math.isfinite(x) and abs(x) < 3.5e38
        else (INF if x > 0 else -INF)
        if not math.isnan(x)
        else x
    )


def _down(x: float, bits: int) -> float:
    if math.isnan(x):
        return -INF
    x = math.nextafter(x, -INF)
    if bits == 32 and math.isfinite(x):
        r = _f32(x)
        if r > x:
            r = _f32(math.nextafter(r, -INF)) if math.isfinite(r) else r
        return r
    return x


def _up(x: float, bits: int) -> float:
    if math.isnan(x):
        return INF
    x = math.nextafter(x, INF)
    if bits == 32 and math.isfinite(x):
        r = _f32(x)
        if r < x:
            r = _f32(math.nextafter(r, INF)) if math.isfinite(r) else r
        return r
    return x


def _const(c: nodes.Const):
    t = c.type
    if isinstance(t, Float):
        x = round_to(c.value, t)
        return F(x, x, math.isnan(x), t.bits) if not math.isnan(x) else F(INF, -INF, True, t.bits)
    if isinstance(t, Int):
        return Ints(int(c.value), int(c.value))
    return B(bool(c.value), not bool(c.value))


def _products(a: F, b: F, op) -> list[float]:
    out = []
    for x in (a.lo, a.hi):
        for y in (b.lo, b.hi):
            try:
                r = op(x, y)
            except (ZeroDivisionError, OverflowError):
                r = math.nan
            out.append(r)
    return out


def _arith(op: str, a: F, b: F) -> F:
    bits = a.bits
    if a.lo > a.hi or b.lo > b.hi:  # only NaN on one side
        return F(INF, -INF, True, bits)
    nan = a.nan or b.nan
    if op in ("add", "sub"):
        y_lo, y_hi = (b.lo, b.hi) if op == "add" else (-b.hi, -b.lo)
        lo, hi = a.lo + y_lo, a.hi + y_hi
        if (
            (a.hi == INF and y_lo == -INF)
            or (a.lo == -INF and y_hi == INF)
            or math.isnan(lo)
            or math.isnan(hi)
        ):
            return F(-INF, INF, True, bits)
        return F(_down(lo, bits), _up(hi, bits), nan, bits)
    if op == "mul":
        zero_inf = (a.lo <= 0 <= a.hi and (b.lo == -INF or b.hi == INF)) or (
            b.lo <= 0 <= b.hi and (a.lo == -INF or a.hi == INF)
        )
        values = [v for v in _products(a, b, lambda x, y: x * y) if not math.isnan(v)]
        if not values:
            return F(-INF, INF, True, bits)
        return F(_down(min(values), bits), _up(max(values), bits), nan or zero_inf, bits)
    if op == "div":
        if b.lo <= 0 <= b.hi:
            return F(-INF, INF, True, bits)
        values = [v for v in _products(a, b, lambda x, y: x / y) if not math.isnan(v)]
        inf_inf = (a.lo == -INF or a.hi == INF) and (b.lo == -INF or b.hi == INF)
        if not values:
            return F(-INF, INF, True, bits)
        return F(_down(min(values), bits), _up(max(values), bits), nan or inf_inf, bits)
    raise Unanalysable(op)


def _compare(op: str, a, b) -> B:
    if isinstance(a, B):  # BOOL == BOOL, BOOL != BOOL
        return TOP_B
    if isinstance(a, F) and (a.nan or b.nan or a.lo > a.hi or b.lo > b.hi):
        return TOP_B
    lo_a, hi_a, lo_b, hi_b = a.lo, a.hi, b.lo, b.hi
    decide = {
        "lt": (hi_a < lo_b, lo_a >= hi_b),
        "le": (hi_a <= lo_b, lo_a > hi_b),
        "gt": (lo_a > hi_b, hi_a <= lo_b),
        "ge": (lo_a >= hi_b, hi_a < lo_b),
    }
    if op in decide:
        always, never = decide[op]
        return B(not never, not always)
    return TOP_B


def _int(op: str, a: Ints, b: Ints) -> Ints:
    if op == "add":
        lo, hi = a.lo + b.lo, a.hi + b.hi
    elif op == "sub":
        lo, hi = a.lo - b.hi, a.hi - b.lo
    elif op == "mul":
        ps = [x * y for x in (a.lo, a.hi) for y in (b.lo, b.hi)]
        lo, hi = min(ps), max(ps)
    elif op == "mod" and b.lo > 0:
        lo, hi = 0, b.hi - 1
    elif op == "mod" and b.hi < 0:
        lo, hi = b.lo + 1, 0
    else:
        return Ints(I32_LO, I32_HI)
    if lo < I32_LO or hi > I32_HI:
        return Ints(I32_LO, I32_HI)  # may wrap
    return Ints(lo, hi)


BOTTOM = None  # a path that no execution takes (after RETURN or BREAK)


class Analysis:
    def __init__(self, model):
        self.model = model
        self.components = model.components
        self.consts = model.consts

    # --- the fixpoint over steps ----------------------------------------------------------
    def run(self, thresholds: list[float], iterations: int = 60) -> dict:
        m = self.model
        init = {k: self._init(m.fields[k]) for k in m.state_keys if k not in m.input_keys}
        phases = [dict(init)] + [None] * (m.hyperperiod - 1)  # the state before step at tick t
        seen = [dict(init)] + [None] * (m.hyperperiod - 1)
        for iteration in range(iterations):
            changed = False
            for t in range(m.hyperperiod):
                if phases[t] is None:
                    continue
                after = self.step(phases[t], t)
                nxt = (t + 1) % m.hyperperiod
                merged = after if seen[nxt] is None else _join_states(seen[nxt], after)
                if iteration >= 3 and seen[nxt] is not None:
                    # to the next constant of the program, then (late) straight to infinity
                    merged = _widen(seen[nxt], merged, thresholds if iteration < 30 else [])
                if seen[nxt] is None or merged != seen[nxt]:
                    seen[nxt] = merged
                    phases[nxt] = merged
                    changed = True
            if not changed:
                break
        else:
            raise Unanalysable("no fixpoint")
        out: dict = {}
        for s in seen:
            if s is not None:
                out = s if not out else _join_states(out, s)
        return out

    def _init(self, f: nodes.Field):
        t = f.type
        element = t.element if isinstance(t, Pool) else t
        if f.init is not None:
            return _const(nodes.Const(f.init.value, element))
        return _const(nodes.Const(0, element))

    def _input(self, t):
        element = t.element if isinstance(t, Pool) else t
        if isinstance(element, Float):
            return F(-INF, INF, True, element.bits)
        if isinstance(element, Int):
            return Ints(I32_LO, I32_HI)
        return TOP_B

    def step(self, state: dict, tick: int) -> dict:
        m = self.model
        st = dict(state)
        for k in m.input_keys:
            st[k] = self._input(m.fields[k].type)
        for c in m.root.clauses:  # the REQUIREs hold of the INPUTs: refine by them
            if c.kind == "REQUIRE" and c.range is None:
                env: dict = {}
                self.block(c.block, st, env, ())
                st = self.refine(c.condition, True, st, env, ())
        for loop, every in zip(m.root.loops, m.every):
            if tick % every == 0:
                st = self.block(loop.body, st, {}, ())
                if st is BOTTOM:
                    raise Unanalysable("a loop body that never ends")
        return {k: v for k, v in st.items() if k not in m.input_keys}

    # --- bodies ---------------------------------------------------------------------------
    def value(self, op, st, env, prefix):
        match op:
            case nodes.Const():
                return _const(op)
            case nodes.Temp(id=i) | nodes.Local(name=i):
                return env[i]
            case nodes.FieldRef(path=path, name=n):
                key = (*prefix, *path, n)
                if key in self.model.param_values:
                    f = self.model.fields[key]
                    import z3

                    from aerolang.verify.engine import _fp_to_float

                    term = z3.simplify(self.model.param_values[key])
                    if isinstance(f.type, Float) and z3.is_fp_value(term):
                        x = _fp_to_float(term)
                        return (
                            F(x, x, False, f.type.bits)
                            if not math.isnan(x)
                            else F(INF, -INF, True, f.type.bits)
                        )
                    if isinstance(f.type, Int) and z3.is_bv_value(term):
                        return Ints(term.as_signed_long(), term.as_signed_long())
                    if isinstance(f.type, Bool) and z3.is_bool(term):
                        return B(z3.is_true(term), z3.is_false(term))
                    return self._input(f.type)
                return st[key]
            case nodes.ConstRef(name=n):
                c = self.consts[n]
                return _const(nodes.Const(c.value.value, c.type))
        raise Unanalysable(str(op))

    def block(self, block: nodes.Block, st, env, prefix, exits=None):
        for i in block.body:
            if st is BOTTOM:
                return BOTTOM
            st = self.instr(i, st, env, prefix, exits)
        return st

    def instr(self, i, st, env, prefix, exits):
        val = lambda op: self.value(op, st, env, prefix)  # noqa: E731
        match i:
            case nodes.BinOp(dest=d, op=op, left=a, right=b):
                x, y = val(a), val(b)
                if op in ("lt", "le", "gt", "ge", "eq", "ne"):
                    env[d.id] = _compare(op, x, y)
                elif isinstance(x, F):
                    env[d.id] = _arith(op, x, y)
                else:
                    env[d.id] = _int(op, x, y)
                env[("def", d.id)] = i
            case nodes.UnOp(dest=d, op="not", operand=a):
                x = val(a)
                env[d.id] = B(x.f, x.t)
                env[("def", d.id)] = i
            case nodes.UnOp(dest=d, operand=a):
                x = val(a)
                env[d.id] = (
                    F(-x.hi, -x.lo, x.nan, x.bits)
                    if isinstance(x, F)
                    else _int("sub", Ints(0, 0), x)
                )
            case nodes.Convert(dest=d, operand=a, factor=f):
                x = val(a)
                env[d.id] = (
                    x
                    if f.is_one
                    else _arith(
                        "mul",
                        x,
                        _const(
                            nodes.Const(
                                f.rational if f.rational is not None else f.rounded(64), a.type
                            )
                        ),
                    )
                )
            case nodes.Cast(dest=d, operand=a):
                x = val(a)
                if isinstance(d.type, Int):
                    env[d.id] = Ints(I32_LO, I32_HI) if not isinstance(x, Ints) else x
                elif isinstance(x, Ints):
                    env[d.id] = F(
                        _down(float(x.lo), d.type.bits),
                        _up(float(x.hi), d.type.bits),
                        False,
                        d.type.bits,
                    )
                else:
                    env[d.id] = F(
                        _down(x.lo, d.type.bits) if x.lo > -INF else -INF,
                        _up(x.hi, d.type.bits) if x.hi < INF else INF,
                        x.nan,
                        d.type.bits,
                    )
            case nodes.Call(dest=d, func=func, args=args):
                env[d.id] = self.call(func, [val(a) for a in args], args, d.type)
                env[("def", d.id)] = i
            case nodes.ProcCall(dest=d, path=path, component=comp_name, proc=name, args=args):
                comp = self.components[comp_name]
                proc = next(p for p in comp.procs if p.name == name)
                inner = {p.name: val(a) for p, a in zip(proc.params, args)}
                exits_inner: list = []
                end = self.block(proc.body, st, inner, (*prefix, *path), exits_inner)
                states = [s for s, _ in exits_inner] + ([end] if end is not BOTTOM else [])
                if not states:
                    return BOTTOM
                st = states[0]
                for s in states[1:]:
                    st = _join_states(st, s)
                if d is not None:
                    results = [r for _, r in exits_inner if r is not None]
                    if not results:
                        raise Unanalysable("a PROC without a value")
                    r = results[0]
                    for x in results[1:]:
                        r = r.join(x)
                    env[d.id] = r
            case nodes.Copy(dest=dest, value=v) | nodes.Declare(local=dest, value=v):
                x = val(v)
                if isinstance(dest, nodes.Local):
                    env[dest.name] = x
                else:
                    st = dict(st)
                    st[(*prefix, *dest.path, dest.name)] = x
            case nodes.Load(dest=d, pool=p):
                env[d.id] = val(p)
            case nodes.Store(pool=p, value=v):
                key = (*prefix, *p.path, p.name) if isinstance(p, nodes.FieldRef) else None
                if key is None:
                    raise Unanalysable("a local POOL")
                st = dict(st)
                st[key] = st[key].join(val(v))  # the summary of all elements
            case nodes.Logical(dest=d, op=op, left=a, right_block=rb, right=b):
                left = val(a)
                right_state = self.block(rb, st, env, prefix, exits)
                right = (
                    self.value(b, right_state, env, prefix)
                    if right_state is not BOTTOM
                    else B(False, False)
                )
                if op == "and":
                    env[d.id] = B(left.t and right.t, left.f or right.f)
                else:
                    env[d.id] = B(left.t or right.t, left.f and right.f)
                if right_state is not BOTTOM:
                    st = _join_states(st, right_state)
                env[("def", d.id)] = i
            case nodes.If(branches=branches, orelse=orelse):
                results = []
                current = st
                for br in branches:
                    current = self.block(br.condition_block, current, env, prefix, exits)
                    if current is BOTTOM:
                        break
                    cond = self.value(br.condition, current, env, prefix)
                    if cond.t:
                        taken = self.refine(br.condition, True, current, env, prefix)
                        results.append(self.block(br.body, taken, env, prefix, exits))
                    if not cond.f:
                        current = BOTTOM
                        break
                    current = self.refine(br.condition, False, current, env, prefix)
                if current is not BOTTOM:
                    results.append(
                        self.block(orelse, current, env, prefix, exits)
                        if orelse is not None
                        else current
                    )
                live = [r for r in results if r is not BOTTOM]
                if not live:
                    return BOTTOM
                st = live[0]
                for r in live[1:]:
                    st = _join_states(st, r)
            case nodes.For(var=v, start=a, stop=b, bounds_block=bb, body=body):
                st = self.block(bb, st, env, prefix, exits)
                lo, hi = val(a), val(b)
                if (
                    not (isinstance(lo, Ints) and lo.lo == lo.hi and hi.lo == hi.hi)
                    or hi.lo - lo.lo > 4096
                ):
                    raise Unanalysable("a FOR whose bounds are not constant")
                breaks: list = []
                for k in range(lo.lo, hi.lo):
                    env[v.name] = Ints(k, k)
                    st = self.block(body, st, env, prefix, breaks) if st is not BOTTOM else BOTTOM
                # BREAK exits are (state, "break") entries: join them into the state after the loop
                outs = [s for s, tag in breaks if tag == "break"] + (
                    [st] if st is not BOTTOM else []
                )
                returns = [(s, r) for s, r in breaks if r != "break"]
                if exits is not None:
                    exits.extend(returns)
                elif returns:
                    raise Unanalysable("RETURN in a LOOP")
                if not outs:
                    return BOTTOM
                st = outs[0]
                for s in outs[1:]:
                    st = _join_states(st, s)
            case nodes.Break():
                exits.append((st, "break"))
                return BOTTOM
            case nodes.Return(value=v):
                if exits is None:
                    raise Unanalysable("RETURN outside a PROC")
                exits.append((st, val(v) if v is not None else None))
                return BOTTOM
            case nodes.Assert():
                pass
            case _:
                raise Unanalysable(type(i).__name__)
        return st

    def call(self, func, args, operands, dest_type):
        x = args[0]
        if func in ("min", "max", "clamp"):
            if isinstance(x, F):
                # NaN in the first argument passes through; a NaN later argument is ignored
                others = args[1:]
                lo, hi = x.lo, x.hi
                if func == "min":
                    lo, hi = min(x.lo, others[0].lo), min(x.hi, others[0].hi)
                elif func == "max":
                    lo, hi = max(x.lo, others[0].lo), max(x.hi, others[0].hi)
                else:
                    lo = min(max(x.lo, others[0].lo), others[1].lo)
                    hi = min(max(x.hi, others[0].hi), others[1].hi)
                    lo = min(lo, others[1].lo)
                if any(o.nan for o in others):
                    return F(-INF, INF, True, x.bits)
                if x.lo > x.hi:  # only NaN
                    return F(INF, -INF, True, x.bits)
                return F(lo, hi, x.nan, x.bits)
            if func == "min":
                return Ints(min(x.lo, args[1].lo), min(x.hi, args[1].hi))
            if func == "max":
                return Ints(max(x.lo, args[1].lo), max(x.hi, args[1].hi))
            return Ints(
                min(max(x.lo, args[1].lo), args[2].lo), min(max(x.hi, args[1].hi), args[2].hi)
            )
        if func == "is_nan":
            return B(x.nan, x.lo <= x.hi)
        if func == "is_finite":
            finite_part = x.lo <= x.hi and not (x.lo == x.hi and math.isinf(x.lo))
            return B(finite_part, x.nan or x.lo == -INF or x.hi == INF)
        if func == "abs" and isinstance(x, F):
            if x.lo > x.hi:
                return x
            lo = 0.0 if x.lo <= 0 <= x.hi else min(abs(x.lo), abs(x.hi))
            return F(lo, max(abs(x.lo), abs(x.hi)), x.nan, x.bits)
        if func == "len":
            return Ints(operands[0].type.size, operands[0].type.size)
        if isinstance(dest_type, Float):
            return F(-INF, INF, True, dest_type.bits)
        if isinstance(dest_type, Int):
            return Ints(I32_LO, I32_HI)
        return TOP_B

    # --- guards ------------------------------------------------------------------------------
    def refine(self, cond, truth: bool, st, env, prefix):
        """The state where `cond` is `truth`: `x < c`, `c < x`, `is_finite(x)`, AND, OR, NOT."""
        if st is BOTTOM or not isinstance(cond, nodes.Temp):
            return st
        d = env.get(("def", cond.id))
        match d:
            case nodes.UnOp(op="not", operand=a):
                return self.refine(a, not truth, st, env, prefix)
            case nodes.Logical(op=op, left=a, right=b) if (op == "and") == truth:
                return self.refine(b, truth, self.refine(a, truth, st, env, prefix), env, prefix)
            case nodes.Call(func="is_finite", args=(x,)) if truth:
                return self._narrow(
                    x,
                    lambda v: F(
                        max(v.lo, -1.7976931348623157e308),
                        min(v.hi, 1.7976931348623157e308),
                        False,
                        v.bits,
                    ),
                    st,
                    env,
                    prefix,
                )
            case nodes.BinOp(op=op, left=a, right=b) if op in ("lt", "le", "gt", "ge"):
                if not truth:
                    op = {"lt": "ge", "le": "gt", "gt": "le", "ge": "lt"}[op]
                    if isinstance(self.value(a, st, env, prefix), F):
                        return st  # NOT (x < c) also holds for NaN: no narrowing
                bound = self.value(b, st, env, prefix)
                inner = env.get(("def", a.id)) if isinstance(a, nodes.Temp) else None
                if isinstance(inner, nodes.Call) and inner.func == "abs" and op in ("lt", "le"):
                    if isinstance(bound, F) and not bound.nan:  # abs(x) <= c: x within [-c, c]
                        c = bound.hi
                        return self._narrow(
                            inner.args[0],
                            lambda v: F(max(v.lo, -c), min(v.hi, c), False, v.bits),
                            st,
                            env,
                            prefix,
                        )
                    return st  # (I32: abs(INT32_MIN) wraps to itself, so no narrowing)
                if isinstance(bound, F) and not bound.nan:
                    if op in ("lt", "le"):
                        st = self._narrow(
                            a,
                            lambda v: F(v.lo, min(v.hi, bound.hi), False, v.bits),
                            st,
                            env,
                            prefix,
                        )
                    else:
                        st = self._narrow(
                            a,
                            lambda v: F(max(v.lo, bound.lo), v.hi, False, v.bits),
                            st,
                            env,
                            prefix,
                        )
                elif isinstance(bound, Ints):
                    if op in ("lt", "le"):
                        top = bound.hi - (op == "lt")
                        st = self._narrow(a, lambda v: Ints(v.lo, min(v.hi, top)), st, env, prefix)
                    else:
                        bottom = bound.lo + (op == "gt")
                        st = self._narrow(
                            a, lambda v: Ints(max(v.lo, bottom), v.hi), st, env, prefix
                        )
                return st
        return st

    def _narrow(self, op, fn, st, env, prefix):
        if isinstance(op, nodes.FieldRef):
            key = (*prefix, *op.path, op.name)
            if key in st and not isinstance(self.model.fields[key].type, Pool):
                st = dict(st)
                st[key] = fn(st[key])
        return st  # locals are not narrowed: the environment is shared by the branches


def _join_states(a: dict, b: dict) -> dict:
    return {k: a[k].join(b[k]) if k in b else a[k] for k in a}


def _widen(old: dict, new: dict, thresholds: list[float]) -> dict:
    out = {}
    for k, v in new.items():
        o = old.get(k)
        if isinstance(v, F) and isinstance(o, F):
            lo = v.lo if v.lo >= o.lo else max([t for t in thresholds if t <= v.lo], default=-INF)
            hi = v.hi if v.hi <= o.hi else min([t for t in thresholds if t >= v.hi], default=INF)
            out[k] = F(lo, hi, v.nan, v.bits)
        elif isinstance(v, Ints) and isinstance(o, Ints):
            lo = (
                v.lo
                if v.lo >= o.lo
                else max([int(t) for t in thresholds if t <= v.lo and t == int(t)], default=I32_LO)
            )
            hi = (
                v.hi
                if v.hi <= o.hi
                else min([int(t) for t in thresholds if t >= v.hi and t == int(t)], default=I32_HI)
            )
            out[k] = Ints(max(lo, I32_LO), min(hi, I32_HI))
        else:
            out[k] = v
    return out
