"""POOL index checks (E0304): a constant index out of range is an error everywhere; in @EMBEDDED
code every index must be provably in range by interval reasoning over constants, FOR ranges,
`e % N`, `clamp(e, lo, hi)`, min/max, + - * with constants, and I32 STATEs whose initial value and
every assigned value are provably in range (docs/language.md, "@EMBEDDED"). Elsewhere a non-constant index is checked
at run time by the backends."""

import math
from dataclasses import dataclass

from aerolang.ir import nodes
from aerolang.ir.builtins import BUILTINS
from aerolang.ir.ops import Op
from aerolang.ir.passes.embedded import embedded_reach
from aerolang.ir.semantics import I32_MAX, I32_MIN
from aerolang.ir.types import Int, Pool
from aerolang.ir.walk import bodies, nested_blocks

from aerolang.diagnostics import Diagnostics, help_, note


@dataclass(frozen=True, slots=True)
class Interval:
    lo: int
    hi: int

    def __add__(self, o):
        return Interval(self.lo + o.lo, self.hi + o.hi)

    def __sub__(self, o):
        return Interval(self.lo - o.hi, self.hi - o.lo)

    def __mul__(self, o):
        products = [a * b for a in (self.lo, self.hi) for b in (o.lo, o.hi)]
        return Interval(min(products), max(products))

    def join(self, o):
        return Interval(min(self.lo, o.lo), max(self.hi, o.hi))

    @property
    def bounds(self) -> tuple[int, int]:
        return self.lo, self.hi


I32_RANGE = Interval(I32_MIN, I32_MAX)


@dataclass(frozen=True, slots=True, eq=False)
class Assigned:
    """A value given to a local or a STATE, with what it means where it was given: the definitions
    and locals of its body and the FOR loops around it (read anywhere else, `i` or `t` would be
    another FOR's variable or another body's LET)."""

    value: nodes.Operand
    defs: dict
    local_values: dict
    fors: tuple[nodes.For, ...]


class IndexRanges:
    """Interval facts about the I32 operands of one component. Temporaries and locals belong to one
    body: call `enter(body)` before asking about an operand of that body. PROC parameters are
    unknown; FOR variables are known only while `loop_vars` holds them (the walk below sets it)."""

    def __init__(self, comp: nodes.Component, consts: dict[str, nodes.Const]):
        self.consts = consts
        # Temporaries are numbered per body, so each value is kept with the definitions of its body.
        self.defs: dict[int, nodes.Instr] = {}
        self.loop_vars: dict[str, Interval | None] = {}  # the FOR variables in scope where we look
        self.local_values: dict[str, list[Assigned]] = {}  # of the entered body
        self.state_values: dict[str, list[Assigned]] = {}
        self.fields = {f.name: f for f in comp.fields}
        self.tables = {t.name: t for t in comp.tables}
        self.in_progress: set = set()  # locals and STATEs being bounded now (cycle guard)
        self.known: dict = {}  # bounds of locals already worked out, by body
        self.known_states: dict = {}  # and of STATEs
        self.body_defs: dict[int, dict[int, nodes.Instr]] = {}
        self.body_locals: dict[int, dict[str, list[Assigned]]] = {}
        for _, body in bodies(comp):
            self.body_defs[id(body)], self.body_locals[id(body)] = {}, {}
            self._record(body, self.body_defs[id(body)], self.body_locals[id(body)], ())

    def _record(
        self, block: nodes.Block, defs: dict, local_values: dict, fors: tuple[nodes.For, ...]
    ) -> None:
        for i in block.body:
            match i:
                case (
                    nodes.BinOp(dest=d)
                    | nodes.UnOp(dest=d)
                    | nodes.Call(dest=d)
                    | nodes.Cast(dest=d)
                    | nodes.Load(dest=d)
                    | nodes.Lookup(dest=d)
                ):
                    defs[d.id] = i
                case nodes.Declare(local=v, value=value):
                    local_values.setdefault(v.name, []).append(
                        Assigned(value, defs, local_values, fors)
                    )
                case nodes.Copy(dest=nodes.Local(name=n), value=value):
                    local_values.setdefault(n, []).append(Assigned(value, defs, local_values, fors))
                case nodes.Copy(dest=nodes.FieldRef(path=(), name=n), value=value):
                    self.state_values.setdefault(n, []).append(
                        Assigned(value, defs, local_values, fors)
                    )
                case nodes.For():
                    self._record(i.bounds_block, defs, local_values, fors)
                    self._record(i.body, defs, local_values, (*fors, i))
                    continue
            for nested in nested_blocks(i):
                self._record(nested, defs, local_values, fors)

    def enter(self, body: nodes.Block) -> None:
        self.defs = self.body_defs[id(body)]
        self.local_values = self.body_locals[id(body)]

    def of(self, op: nodes.Operand, depth: int = 0) -> Interval | None:
        if depth > 64:
            return None
        match op:
            case nodes.Const(value=v) if isinstance(op.type, Int):
                return Interval(int(v), int(v))
            case nodes.ConstRef(name=n) if isinstance(op.type, Int):
                v = self.consts[n].value
                return Interval(int(v), int(v))
            case nodes.Temp(id=i) if i in self.defs:
                return self.of_instr(self.defs[i], depth + 1)
            case nodes.Local(name=n) if n in self.loop_vars:
                return self.loop_vars[n]
            case nodes.Local(name=n) if n in self.local_values:
                # A local whose value depends on itself (`i = i + 1`) has no bound without a
                # fixpoint: unknown. The guard also keeps the search linear in the assignments.
                key = (id(self.local_values), n)
                if key not in self.known and key not in self.in_progress:
                    self.known[key] = self.guarded(
                        key, lambda: self.join_all(self.local_values[n], depth)
                    )
                return self.known.get(key)
            case nodes.FieldRef(path=(), name=n, kind="STATE") if isinstance(op.type, Int):
                return self.of_state(n, depth)
        return None

    def join_all(self, values: list[Assigned], depth) -> Interval | None:
        """The join of the values, each bounded where it was assigned."""
        result = None
        outer = self.defs, self.local_values, self.loop_vars
        try:
            for a in values:
                self.defs, self.local_values = a.defs, a.local_values
                self.loop_vars = self.for_ranges(a.fors, depth)
                r = self.of(a.value, depth + 1)
                if r is None:
                    return None
                result = r if result is None else result.join(r)
        finally:
            self.defs, self.local_values, self.loop_vars = outer
        return result

    def for_ranges(self, fors: tuple[nodes.For, ...], depth) -> dict[str, Interval | None]:
        """The FOR variables in scope inside these loops (outermost first), each bounded by its
        loop's start and stop as seen from outside it."""
        self.loop_vars = {}
        for f in fors:
            self.loop_vars = {
                **self.loop_vars,
                f.var.name: self.of_loop_variable(f.start, f.stop, depth + 1),
            }
        return self.loop_vars

    def of_loop_variable(
        self, start: nodes.Operand, stop: nodes.Operand, depth: int = 0
    ) -> Interval | None:
        """A FOR variable's range, start .. stop - 1, when both bounds are known."""
        low, high = self.of(start, depth), self.of(stop, depth)
        return Interval(low.lo, high.hi - 1) if low is not None and high is not None else None

    def guarded(self, key, bound):
        """bound() with `key` marked as being bounded: asked for again meanwhile (a value that
        depends on itself), it is unknown."""
        self.in_progress.add(key)
        try:
            return bound()
        finally:
            self.in_progress.discard(key)

    def of_state(self, name: str, depth: int) -> Interval | None:
        if name in self.in_progress:
            return None
        if name in self.known_states:
            return self.known_states[name]
        init = self.fields[name].init
        start = Interval(int(init.value), int(init.value)) if init is not None else Interval(0, 0)
        assigned = self.guarded(name, lambda: self.join_all(self.state_values.get(name, []), depth))
        if self.state_values.get(name) and assigned is None:
            result = None
        else:
            result = start if assigned is None else start.join(assigned)
        # Kept only when worked out from the top, where no cycle was cut short to get it: every
        # index of a STATE asks again, and joining all its assignments each time was quadratic.
        if not self.in_progress:
            self.known_states[name] = result
        return result

    def of_instr(self, instr: nodes.Instr, depth: int) -> Interval | None:
        match instr:
            case nodes.BinOp(op=Op.MOD, right=right):
                r = self.of(right, depth)
                if r is not None and r.lo == r.hi and r.lo > 0:
                    return Interval(0, r.lo - 1)  # floor modulo by a positive constant
                return None
            case nodes.BinOp(op=op, left=a, right=b) if op in (Op.ADD, Op.SUB, Op.MUL):
                x, y = self.of(a, depth), self.of(b, depth)
                if x is None or y is None:
                    return None
                r = {Op.ADD: x + y, Op.SUB: x - y, Op.MUL: x * y}[op]
                return r if -(2**31) <= r.lo and r.hi < 2**31 else None  # no wrap-around
            case nodes.Cast(dest=d, operand=nodes.Temp(id=t)) if isinstance(
                d.type, Int
            ) and isinstance(lookup := self.defs.get(t), nodes.Lookup):
                return self.of_table_index(self.tables[lookup.table])
            case nodes.Call(func=func, args=args) if BUILTINS[
                func
            ].bounds is not None and isinstance(args[0].type, Int):
                # the function's bounds fact (ir/builtins.py); an unknown operand is still an I32
                known = [self.of(a, depth) for a in args]
                if all(k is None for k in known):
                    return None
                bounds = BUILTINS[func].bounds
                assert bounds is not None  # the case's guard
                lo, hi = bounds(*((k or I32_RANGE).bounds for k in known))
                return Interval(lo, hi)
        return None

    @staticmethod
    def of_table_index(table: nodes.TableDef) -> Interval:
        """I32() of a TABLE's result: the values lie between the smallest and largest entry, up to
        the rounding of the interpolation (a relative 2^-20 covers one ulp of binary32), and a
        NaN argument gives NaN, which I32() makes 0."""
        low, high = min(table.ys), max(table.ys)
        margin = 2.0**-20 * max(abs(low), abs(high)) + 2.0**-126
        if not (math.isfinite(low - margin) and math.isfinite(high + margin)):
            return Interval(I32_MIN, I32_MAX)
        lo, hi = math.trunc(low - margin), math.trunc(high + margin)
        return Interval(max(I32_MIN, min(lo, 0)), min(I32_MAX, max(hi, 0)))  # I32() saturates


def check(module: nodes.Module, diags: Diagnostics) -> None:
    consts = {c.name: c.value for c in module.consts}
    reach = embedded_reach(module)  # PROCs of other components that embedded code calls
    for comp in module.components:
        ranges = IndexRanges(comp, consts)
        for proc in comp.procs:
            ranges.enter(proc.body)
            _walk(proc.body, ranges, comp.embedded or (comp.name, proc.name) in reach, diags)
        for loop in comp.loops:
            ranges.enter(loop.body)
            _walk(loop.body, ranges, comp.embedded, diags)


def _walk(block: nodes.Block, ranges: IndexRanges, embedded: bool, diags: Diagnostics) -> None:
    """Check each access with the FOR variables in scope at that point."""
    for instr in block.body:
        if isinstance(instr, (nodes.Load, nodes.Store)) and isinstance(instr.pool.type, Pool):
            _check_access(instr, ranges, embedded, diags)
        if isinstance(instr, nodes.For):
            _walk(instr.bounds_block, ranges, embedded, diags)
            shadowed = instr.var.name in ranges.loop_vars
            outer = ranges.loop_vars.get(instr.var.name)
            ranges.loop_vars[instr.var.name] = ranges.of_loop_variable(instr.start, instr.stop)
            _walk(instr.body, ranges, embedded, diags)
            if shadowed:
                ranges.loop_vars[instr.var.name] = outer
            else:
                del ranges.loop_vars[instr.var.name]
            continue
        for nested in nested_blocks(instr):
            _walk(nested, ranges, embedded, diags)


def _check_access(instr, ranges: IndexRanges, embedded: bool, diags: Diagnostics) -> None:
    size = instr.pool.type.size
    name = instr.pool.name
    index = instr.index
    if isinstance(index, (nodes.Const, nodes.ConstRef)):
        r = ranges.of(index)
        if r is not None and not 0 <= r.lo <= r.hi < size:
            diags.error(
                "E0304",
                f"index {r.lo} is out of bounds for '{name}' (POOL of {size}: 0..{size - 1})",
                instr.span,
            )
        return
    if not embedded:
        return
    r = ranges.of(index)
    if r is None:
        diags.error(
            "E0304",
            f"@EMBEDDED: cannot prove this index is within '{name}' (0..{size - 1})",
            instr.span,
            help_(
                f"index with a FOR variable whose range fits, `e % {size}`, or `clamp(e, 0, {size - 1})`"
            ),
        )
    elif not (0 <= r.lo and r.hi < size):
        diags.error(
            "E0304",
            f"@EMBEDDED: this index ranges over {r.lo}..{r.hi}, outside '{name}' (0..{size - 1})",
            instr.span,
            note(f"'{name}' has {size} elements"),
        )
