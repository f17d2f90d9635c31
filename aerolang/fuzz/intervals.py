"""Interval soundness (ir/passes/bounds.py): random I32 programs in which every interval the bounds
proof gives an operand or a result must contain every value the reference interpreter computes for
it. The proof decides which @EMBEDDED POOL accesses go unchecked in C and which I32 operations the
Python backend leaves unwrapped, so an interval that misses a value is a memory error or a wrong
result; this checks every rule (constants, FOR variables, `%`, `+ - *`, min/max/clamp, LET locals,
STATEs) against its definition, the interpreter being the definition.

`random_program(rng)` takes any random.Random, so a test can hand it Hypothesis's `st.randoms()`
(shrinkable) and `make fuzz` a seeded one."""

import random
from dataclasses import dataclass, field

from aerolang.compiler import compile_source
from aerolang.ir import nodes
from aerolang.ir.interpreter import Interpreter, InterpreterError
from aerolang.ir.passes.bounds import IndexRanges, Interval
from aerolang.ir.types import Int
from aerolang.ir.walk import bodies, nested_blocks

EDGES = (0, 1, -1, 2, 7, 8, 13, -5, 2147483647, -2147483647, 2147483646, 65536, -65536)


@dataclass(slots=True)
class _Gen:
    rng: random.Random
    lines: list[str] = field(default_factory=list)
    names: int = 0

    def literal(self) -> str:
        v = self.rng.choice(EDGES) if self.rng.random() < 0.5 else self.rng.randint(-20, 20)
        return f"({v})" if v < 0 else str(v)

    def expr(self, scope: list[str], depth: int) -> str:
        r = self.rng.random()
        if depth <= 0 or r < 0.25:
            return self.rng.choice(scope) if scope and self.rng.random() < 0.7 else self.literal()
        e = lambda: self.expr(scope, depth - 1)  # noqa: E731
        kind = self.rng.choice(
            ["+", "-", "*", "%", "/", "neg", "abs", "min", "max", "clamp", "clamp", "%c", "+c"]
        )
        if kind in ("+", "-", "*", "/", "%"):
            return f"({e()} {kind} {e()})"
        if kind == "%c":  # the rule the proof is built on: a positive constant divisor
            return f"({e()} % {self.rng.choice((1, 2, 3, 8, 13, 100))})"
        if kind == "+c":
            return f"({e()} + {self.literal()})"
        if kind == "neg":
            return f"(-{e()})"
        if kind == "abs":
            return f"abs({e()})"
        if kind == "clamp":
            return f"clamp({e()}, {e()}, {e()})"
        return f"{kind}({e()}, {e()})"

    def fresh(self, prefix: str) -> str:
        self.names += 1
        return f"{prefix}{self.names}"

    def block(self, scope: list[str], states: list[str], depth: int, pad: str) -> None:
        scope = list(scope)
        for _ in range(self.rng.randint(1, 4)):
            r = self.rng.random()
            if r < 0.35:
                name = self.fresh("v")
                self.lines.append(f"{pad}LET {name}: I32 = {self.expr(scope, 3)}")
                scope.append(name)
            elif r < 0.5 and any(s.startswith("v") for s in scope):
                target = self.rng.choice([s for s in scope if s.startswith("v")])
                self.lines.append(f"{pad}{target} = {self.expr(scope, 3)}")
            elif r < 0.65:
                self.lines.append(f"{pad}{self.rng.choice(states)} = {self.expr(scope, 3)}")
            elif r < 0.8 and depth > 0:
                var = self.fresh("i")
                # Short loops: the bounds are clamped to a few iterations (the proof still has to
                # bound the clamps), or constant.
                lo = f"clamp({self.expr(scope, 2)}, -3, 3)" if self.rng.random() < 0.6 else "0"
                hi = f"clamp({self.expr(scope, 2)}, -2, 5)" if self.rng.random() < 0.6 else "4"
                self.lines.append(f"{pad}FOR {var} IN {lo}..{hi}")
                self.block([*scope, var], states, depth - 1, pad + "  ")
                self.lines.append(f"{pad}END")
            elif r < 0.9 and depth > 0:
                self.lines.append(f"{pad}IF {self.expr(scope, 2)} < {self.expr(scope, 2)}")
                self.block(scope, states, depth - 1, pad + "  ")
                self.lines.append(f"{pad}ELSE")
                self.block(scope, states, depth - 1, pad + "  ")
                self.lines.append(f"{pad}END")
            else:
                self.lines.append(f"{pad}y = y + {self.expr(scope, 3)}")


def random_program(rng: random.Random) -> str:
    """A component of I32 arithmetic: two INPUTs, STATEs with initial values, LET locals that are
    reassigned, FOR loops with computed bounds, IF, a PROC, and two LOOPs that share the STATEs."""
    g = _Gen(rng)
    states = ["s1", "s2"]
    g.lines += ["MODULE iv", "CONST N: I32 = " + g.literal(), "COMPONENT C"]
    g.lines += ["  INPUT k1: I32", "  INPUT k2: I32", "  OUTPUT y: I32 = 0"]
    g.lines += [f"  STATE {s}: I32 = {g.literal()}" for s in states]
    inputs = ["k1", "k2", "N", *states]
    g.lines += ["  PROC f(p: I32) -> I32", f"    RETURN {g.expr([*inputs, 'p'], 3)}", "  END"]
    for name, period in (("a", 1), ("b", 2)):
        g.lines.append(f"  LOOP {name} PERIOD {period}[s]")
        if rng.random() < 0.5:
            g.lines.append(f"    y = y + f({g.expr(inputs, 2)})")
        g.block(inputs, states, 2, "    ")
        g.lines.append("  END")
    g.lines.append("END")
    return "\n".join(g.lines) + "\n"


def _operands(instr) -> tuple:
    """The operands an instruction reads before it runs (structured ones read theirs from nested
    blocks, whose instructions are checked themselves)."""
    match instr:
        case nodes.BinOp(left=a, right=b):
            return (a, b)
        case nodes.UnOp(operand=a) | nodes.Convert(operand=a) | nodes.Cast(operand=a):
            return (a,)
        case nodes.Call(args=args) | nodes.ProcCall(args=args):
            return tuple(args)
        case nodes.Load(index=i):
            return (i,)
        case nodes.Store(index=i, value=v):
            return (i, v)
        case nodes.Copy(value=v) | nodes.Declare(value=v):
            return (v,)
        case nodes.Return(value=v) if v is not None:
            return (v,)
    return ()


@dataclass(slots=True)
class Facts:
    """The intervals the proof gives each I32 operand (by instruction and position) and each I32
    result (by instruction), each asked where the bounds pass asks: inside its body, with the FOR
    variables around it in scope."""

    operands: dict[tuple[int, int], Interval] = field(default_factory=dict)
    results: dict[int, Interval] = field(default_factory=dict)
    rules: dict[int, str] = field(default_factory=dict)  # what each result's rule is, for reports


def _rule(instr) -> str:
    match instr:
        case nodes.BinOp(op=op):
            return op
        case nodes.Call(func=f):
            return f
    return type(instr).__name__


def facts(module: nodes.Module) -> Facts:
    out = Facts()
    consts = {c.name: c.value for c in module.consts}
    for comp in module.components:
        ranges = IndexRanges(comp, consts)
        for _, body in bodies(comp):
            ranges.enter(body)
            _collect(body, ranges, out)
    return out


def _collect(block: nodes.Block, ranges: IndexRanges, out: Facts) -> None:
    for instr in block.body:
        for k, op in enumerate(_operands(instr)):
            if isinstance(op.type, Int) and (r := ranges.of(op)) is not None:
                out.operands[(id(instr), k)] = r
        dest = getattr(instr, "dest", None)
        is_i32_result = isinstance(dest, nodes.Temp) and isinstance(dest.type, Int)
        if is_i32_result and (r := ranges.of_instr(instr, 0)) is not None:
            out.results[id(instr)] = r
            out.rules[id(instr)] = _rule(instr)
        if isinstance(instr, nodes.For):
            _collect(instr.bounds_block, ranges, out)
            outer = ranges.loop_vars.get(instr.var.name, _ABSENT)
            ranges.loop_vars[instr.var.name] = ranges.of_loop_variable(instr.start, instr.stop)
            _collect(instr.body, ranges, out)
            if outer is _ABSENT:
                del ranges.loop_vars[instr.var.name]
            else:
                ranges.loop_vars[instr.var.name] = outer
            continue
        for nested in nested_blocks(instr):
            _collect(nested, ranges, out)


_ABSENT = object()


class Violation(AssertionError):
    pass


class _Observer(Interpreter):
    """The reference interpreter, checking each I32 value it reads or computes against the
    proof's interval for it."""

    def __init__(self, module: nodes.Module, known: Facts):
        super().__init__(module)
        self.known = known
        self.checked = 0

    def _instr(self, frame, instr) -> None:
        for k, op in enumerate(_operands(instr)):
            r = self.known.operands.get((id(instr), k))
            if r is not None:
                self._check(r, self._value(frame, op), f"operand {op} of {instr}")
        super()._instr(frame, instr)
        r = self.known.results.get(id(instr))
        if r is not None:
            rule = self.known.rules[id(instr)]
            self._check(r, frame.temps[instr.dest.id], f"result of the {rule} rule, {instr}")

    def _check(self, r: Interval, value: int, what: str) -> None:
        self.checked += 1
        if not r.lo <= value <= r.hi:
            raise Violation(f"{value} outside [{r.lo}, {r.hi}]: {what}")


@dataclass(slots=True)
class Outcome:
    compiled: bool
    checked: int = 0  # values compared with their interval
    violation: str | None = None


def check_program(source: str, rng: random.Random, steps: int = 6) -> Outcome:
    """Run the program `steps` ticks with random (often extreme) inputs, checking every value."""
    result = compile_source(source.encode(), "iv.aero", "py")
    if not result.ok:
        return Outcome(False)
    interp = _Observer(result.module, facts(result.module))
    inst = interp.instantiate("C")
    try:
        for _ in range(steps):
            for name in ("k1", "k2"):
                interp.write(inst, name, rng.choice(EDGES + (rng.randint(-(2**31), 2**31 - 1),)))
            interp.step(inst)
    except Violation as v:
        return Outcome(True, interp.checked, str(v))
    except InterpreterError:
        pass  # an index outside its POOL (none is generated), or nothing further to check
    return Outcome(True, interp.checked)


def campaign(seed: int, programs: int) -> dict:
    """`make fuzz`: `programs` random programs from `seed`, with the figures."""
    figures = {"programs": 0, "rejected": 0, "values_checked": 0, "violations": []}
    for s in range(seed, seed + programs):
        rng = random.Random(s)
        source = random_program(rng)
        outcome = check_program(source, rng)
        figures["programs"] += 1
        figures["rejected"] += not outcome.compiled
        figures["values_checked"] += outcome.checked
        if outcome.violation:
            figures["violations"].append(f"seed {s}: {outcome.violation}")
    return figures
