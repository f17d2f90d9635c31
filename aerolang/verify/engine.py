"""Proofs and counterexamples for one component instance (docs/verification.md).

1. Invariant inference: candidate facts about every scalar STATE and OUTPUT (finite; above or below
   each constant of the program near its initial value; the I32 ones within constant bounds) are
   filtered Houdini-style: kept when they hold initially and the whole kept set is preserved by one
   step under the REQUIREs. What survives is a true invariant of every run, handed on as lemmas.
2. BMC from the initial state to depth `bmc_depth`: a violation at depth d is a concrete INPUT
   sequence of d steps (the counterexample).
3. k-induction, k = 1..max_k, from any state that meets the lemmas: the obligations not refuted
   are assumed for k - 1 steps and checked at step k; those that fail are set aside and the rest
   retried (a set that is k-inductive together, with BMC covering the first k steps, holds for
   every run). What neither refutes nor proves is undecided (W0501), with the BMC depth reached.
"""

import math
import struct
import time
from dataclasses import dataclass, field

import z3

from aerolang.ir import nodes
from aerolang.ir.types import Bool, Float, Int, Pool
from aerolang.verify import semantics as sem
from aerolang.verify.encode import Model, Obligation, Target
from aerolang.verify.solvers import check

# Candidate bounds per side of a field's initial value: the nearest constants of the program.
MAX_BOUNDS = 12


@dataclass(slots=True)
class Verdict:
    target: Target
    status: str  # proved violated unknown
    method: str = ""
    seconds: float = 0.0
    depth: int = 0  # violated: steps of the counterexample; unknown: BMC depth without violation
    inputs: list[dict] | None = None  # violated: INPUT values of each step, from the start
    params: dict = field(default_factory=dict)  # violated: values of PARAMs left free
    reason: str = ""
    replay_note: str = ""  # violated: what the replay through the three engines showed


@dataclass(slots=True)
class Limits:
    deadline: float  # time.perf_counter() value
    bmc_depth: int = 0  # 0: chosen from the schedule
    max_k: int = 4
    solver: str = "z3"

    def remaining(self) -> float:
        return self.deadline - time.perf_counter()


class Engine:
    def __init__(self, model: Model, limits: Limits):
        self.model = model
        self.limits = limits
        self.verdicts: dict[str, Verdict] = {}
        self.lemmas: list[tuple[str, object]] = []  # (description, state -> BoolRef)
        self.lemma_seconds = 0.0
        self.reason = ""

    def query(self, assertions, want_model=False):
        facts = list(self.model.functions.facts)
        return check(assertions + facts, self.limits.solver, self.limits.remaining(), want_model)

    # --- 1. invariant inference ---------------------------------------------------------------
    def infer_invariants(self) -> None:
        start = time.perf_counter()
        candidates = self.candidates()
        init = self.model.initial_state()
        kept = []
        for desc, fact in candidates:
            if z3.is_true(z3.simplify(fact(init))):
                kept.append((desc, fact))
        s0, cons = self.model.free_state("h")
        inputs = self.model.inputs(0)
        s1, _, assume = self.model.step(s0, inputs)
        before = {d: f(s0) for d, f in kept}
        after = {d: f(s1) for d, f in kept}
        while kept and self.limits.remaining() > 0:
            names = [d for d, _ in kept]
            answer = self.query(
                [
                    *cons,
                    *assume,
                    *(before[d] for d in names),
                    sem.disj(*(z3.Not(after[d]) for d in names)),
                ],
                want_model=True,
            )
            if answer.status == "unsat":
                break
            if answer.status != "sat":
                kept = []  # undecided: no lemma rather than an unproved one
                break
            m = answer.model
            kept = [(d, f) for d, f in kept if z3.is_true(m.eval(after[d], model_completion=True))]
        self.lemmas = kept
        self.lemma_seconds = time.perf_counter() - start

    def candidates(self) -> list[tuple[str, object]]:
        thresholds = sorted(self.constants())
        out = []
        for key, f in self.model.fields.items():
            if f.kind == "PARAM" or f.kind == "INPUT" or isinstance(f.type, (Pool, Bool)):
                continue
            name = ".".join(key)
            if isinstance(f.type, Float):
                bits = f.type.bits
                out.append((f"is_finite({name})", lambda s, k=key: _finite(s[k])))
                init = float(f.init.value) if f.init is not None else 0.0
                below = [c for c in thresholds if c <= init][-MAX_BOUNDS:]
                above = [c for c in thresholds if c >= init][:MAX_BOUNDS]
                for c in below:
                    out.append(
                        (
                            f"{name} >= {c:g}",
                            lambda s, k=key, c=c, b=bits: z3.fpGEQ(s[k], _lit(c, b, "down")),
                        )
                    )
                for c in above:
                    out.append(
                        (
                            f"{name} <= {c:g}",
                            lambda s, k=key, c=c, b=bits: z3.fpLEQ(s[k], _lit(c, b, "up")),
                        )
                    )
            elif isinstance(f.type, Int):
                init = int(f.init.value) if f.init is not None else 0
                ints = sorted({int(c) for c in thresholds if c == int(c) and abs(c) < 2**31})
                for c in [c for c in ints if c <= init][-2:]:
                    out.append((f"{name} >= {c}", lambda s, k=key, c=c: s[k] >= c))
                for c in [c for c in ints if c >= init][:2]:
                    out.append((f"{name} <= {c}", lambda s, k=key, c=c: s[k] <= c))
        return out

    def constants(self) -> set[float]:
        """Every constant of the program (literals, CONSTs, PARAM values, initial values) and its
        negation: the thresholds of the candidate bounds."""
        found: set[float] = {0.0}

        def add(v):
            try:
                x = float(v)
            except (TypeError, ValueError, OverflowError):
                return
            if math.isfinite(x):
                found.update((x, -x))

        for c in self.model.module.consts:
            add(c.value.value)
        for f in self.model.fields.values():
            if f.init is not None:
                add(f.init.value)
        for _key, term in self.model.param_values.items():
            simplified = z3.simplify(term)
            if z3.is_fp_value(simplified) and not simplified.isNaN() and not simplified.isInf():
                add(_fp_to_float(simplified))
            elif z3.is_bv_value(simplified):
                add(simplified.as_signed_long())
        for comp in self.model.components.values():
            for body in (
                [p.body for p in comp.procs]
                + [lp.body for lp in comp.loops]
                + [c.block for c in comp.clauses]
            ):
                for op in _constants_in(body):
                    add(op.value)
        return found

    # --- 2. bounded model checking ---------------------------------------------------------
    def bmc(self, targets: list[Target], depth_limit: int) -> int:
        """Search for violations up to `depth_limit` steps; returns the depth fully checked. At each
        depth one query asks whether any pending obligation fails; a model names those that do."""
        state = self.model.initial_state()
        path: list[z3.BoolRef] = [f(state) for _, f in self.lemmas]
        inputs_per_step: list[dict] = []
        pending = {t.key for t in targets}
        obligations = self.model.state_obligations(state)
        checked = -1
        for depth in range(depth_limit + 1):
            if depth > 0:
                inputs = self.model.inputs(depth - 1)
                inputs_per_step.append(inputs)
                state, obligations, assume = self.model.step(state, inputs)
                path += assume + [f(state) for _, f in self.lemmas]
            while True:
                here = [ob for ob in obligations if ob.target.key in pending]
                if not here:
                    break
                if self.limits.remaining() <= 0:
                    return checked
                answer = self.query(
                    [*path, sem.disj(*(z3.Not(ob.holds()) for ob in here))], want_model=True
                )
                keys = sorted({ob.target.key for ob in here}, key=_order)
                for key in keys:
                    self.verdicts.setdefault(
                        key, Verdict(self.model.targets[key], "unknown")
                    ).seconds += answer.seconds / len(keys)
                if answer.status == "unsat":
                    break
                if answer.status != "sat":
                    for key in keys:
                        self.verdicts[key].reason = answer.reason
                    return checked
                m = answer.model
                failing = {
                    ob.target.key
                    for ob in here
                    if not z3.is_true(m.eval(ob.holds(), model_completion=True))
                }
                if not failing:  # a model that refutes nothing: the solvers disagree; stop here
                    return checked
                for key in failing:
                    verdict = self.verdicts[key]
                    verdict.status = "violated"
                    verdict.depth = depth
                    verdict.method = f"bounded model checking, depth {depth}"
                    verdict.inputs = [self.values(m, inp) for inp in inputs_per_step]
                    verdict.params = self.values(
                        m, {k: self.model.param_values[k] for k, _ in self.model.free_params}
                    )
                    pending.discard(key)
            checked = depth
        return checked

    def values(self, m: z3.ModelRef, terms: dict) -> dict:
        out = {}
        for key, term in terms.items():
            name = ".".join(key)
            out[name] = _python_value(m, term, self.model.fields[key].type)
        return out

    # --- 3. k-induction ---------------------------------------------------------------------
    def induction(self, targets: list[Target], proved_before: list[Target]) -> None:
        open_targets = [t for t in targets]
        for k in range(1, self.limits.max_k + 1):
            if not open_targets or self.limits.remaining() <= 0:
                return
            state, cons = self.model.free_state(f"k{k}")
            assumptions = list(cons)
            steps: list[list[Obligation]] = [self.model.state_obligations(state)]
            states = [state]
            for j in range(k):
                state, obs, assume = self.model.step(state, self.model.inputs(j))
                states.append(state)
                assumptions += assume
                steps.append(obs)
            for s in states:
                assumptions += [f(s) for _, f in self.lemmas]
            proved_keys = {t.key for t in proved_before}
            for obs in steps:
                assumptions += [ob.holds() for ob in obs if ob.target.key in proved_keys]
            candidates = list(open_targets)
            while candidates and self.limits.remaining() > 0:
                keys = {t.key for t in candidates}
                hyp = [ob.holds() for obs in steps[:-1] for ob in obs if ob.target.key in keys]
                goal = [ob for ob in steps[-1] if ob.target.key in keys]
                # targets with no obligation at the last step: their earlier ones are the same
                # obligations (the step is the same), so they are k-inductive as well
                answer = self.query(
                    [*assumptions, *hyp, sem.disj(*(z3.Not(ob.holds()) for ob in goal))]
                    if goal
                    else [z3.BoolVal(False)],
                    want_model=True,
                )
                share = answer.seconds / max(len(candidates), 1)
                for t in candidates:
                    self.verdicts.setdefault(t.key, Verdict(t, "unknown")).seconds += share
                if answer.status == "unsat":
                    for t in candidates:
                        v = self.verdicts[t.key]
                        v.status = "proved"
                        lemma_note = (
                            f", {len(self.lemmas)} inferred invariant{'s' * (len(self.lemmas) != 1)}"
                            if self.lemmas
                            else ""
                        )
                        v.method = f"k-induction, k = {k}{lemma_note}"
                        proved_before.append(t)
                    open_targets = [t for t in open_targets if t.key not in keys]
                    break
                if answer.status != "sat":
                    for t in candidates:
                        self.verdicts[t.key].reason = answer.reason
                    return
                m = answer.model
                failing = {
                    ob.target.key
                    for ob in goal
                    if not z3.is_true(m.eval(ob.holds(), model_completion=True))
                }
                if not failing:
                    return
                candidates = [t for t in candidates if t.key not in failing]


def _order(key: str):
    kind, _, rest = key.partition(" ")
    return (kind, rest)


def _finite(x):
    return z3.Not(z3.Or(z3.fpIsNaN(x), z3.fpIsInf(x)))


def _lit(c: float, bits: int, direction: str):
    """c as a float of that precision, rounded outward so the bound stays the stated one or looser."""
    if bits == 64:
        return sem.float_value(c, 64)
    r = struct.unpack("<f", struct.pack("<f", c))[0]
    if direction == "down" and r > c:
        r = math.nextafter(r, -math.inf)
        r = struct.unpack("<f", struct.pack("<f", r))[0]
    if direction == "up" and r < c:
        r = struct.unpack("<f", struct.pack("<f", math.nextafter(r, math.inf)))[0]
    return sem.float_value(r, 32)


def _fp_to_float(v) -> float:
    bits = z3.simplify(z3.fpToIEEEBV(v)).as_long()
    ebits, _sbits = v.ebits(), v.sbits()
    if ebits == 8:
        return struct.unpack("<f", struct.pack("<I", bits))[0]
    return struct.unpack("<d", struct.pack("<Q", bits))[0]


def _python_value(m: z3.ModelRef, term, t):
    if isinstance(t, Bool):
        return z3.is_true(m.eval(term, model_completion=True))
    if isinstance(t, Int):
        return m.eval(term, model_completion=True).as_signed_long()
    if isinstance(t, Float):
        if z3.is_true(m.eval(z3.fpIsNaN(term), model_completion=True)):
            return math.nan
        bits = m.eval(z3.fpToIEEEBV(term), model_completion=True).as_long()
        if t.bits == 32:
            return struct.unpack("<f", struct.pack("<I", bits))[0]
        return struct.unpack("<d", struct.pack("<Q", bits))[0]
    if isinstance(t, Pool):
        return [_python_value(m, z3.Select(term, k), t.element) for k in range(t.size)]
    raise AssertionError(t)


def _constants_in(block: nodes.Block):
    from aerolang.ir.walk import instructions

    for instr in instructions(block):
        for name in ("left", "right", "operand", "value", "index"):
            op = getattr(instr, name, None)
            if isinstance(op, nodes.Const) and not isinstance(op.type, Bool):
                yield op
        for op in getattr(instr, "args", ()) or ():
            if isinstance(op, nodes.Const) and not isinstance(op.type, Bool):
                yield op
