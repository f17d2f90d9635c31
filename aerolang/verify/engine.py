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
# The share of the remaining time one tier of invariant inference may take.
INFERENCE_SHARE = 0.25
# After simulation, the tightest bounds kept per side of a field for the SMT filter.
KEPT_PER_SIDE = 4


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
        self._bmc: dict | None = None
        self._inference = None  # (candidates after simulation, states and base of the queries)
        self._lemma_candidates: list[Candidate] = []

    def query(self, assertions, want_model=False):
        facts = list(self.model.functions.facts)
        return check(assertions + facts, self.limits.solver, self.limits.remaining(), want_model)

    # --- 1. invariant inference ---------------------------------------------------------------
    def infer_invariants(self, tiers=(0, 1, 2)) -> None:
        """Houdini in tiers, each assuming the invariants of the tiers before it: finiteness, then
        I32 bounds, then float bounds. A tier that does not finish in its share of the time is
        dropped whole (its survivors would not be proved yet); the earlier tiers stand."""
        start = time.perf_counter()
        if self._inference is None:
            init = self.model.initial_state()
            found = [c for c in self.candidates() if z3.is_true(z3.simplify(c.term(init)))]
            s0, cons = self.model.free_state("h")
            s1, _, assume = self.model.step(s0, self.model.inputs(0))
            self._inference = (self.simulate(found), s0, s1, [*cons, *assume])
        candidates, s0, s1, base = self._inference
        lemmas: list[Candidate] = self._lemma_candidates
        all_tiers = [
            [c for c in candidates if c.kind == "finite"],
            [c for c in candidates if c.kind != "finite" and c.bits == 0],
            [c for c in candidates if c.kind != "finite" and c.bits != 0],
        ]
        for index in tiers:
            budget = time.perf_counter() + INFERENCE_SHARE * max(self.limits.remaining(), 0)
            known = [c.term(s0) for c in lemmas]
            lemmas += _tightest(self._houdini(all_tiers[index], [*base, *known], s0, s1, budget))
        self.lemmas = [(c.text, c.term) for c in lemmas]
        self.lemma_seconds += time.perf_counter() - start

    def _houdini(self, candidates, base, s0, s1, budget: float) -> list["Candidate"]:
        before = {c.text: c.term(s0) for c in candidates}
        after = {c.text: c.term(s1) for c in candidates}
        kept = list(candidates)
        while kept:
            left = budget - time.perf_counter()
            if left <= 0:
                return []
            answer = check(
                [
                    *base,
                    *self.model.functions.facts,
                    *(before[c.text] for c in kept),
                    sem.disj(*(z3.Not(after[c.text]) for c in kept)),
                ],
                self.limits.solver,
                min(left, self.limits.remaining()),
                True,
            )
            if answer.status == "unsat":
                return kept
            if answer.status != "sat":
                return []  # undecided: no lemma rather than an unproved one
            m = answer.model
            kept = [c for c in kept if z3.is_true(m.eval(after[c.text], model_completion=True))]
        return kept

    def simulate(
        self, candidates: list["Candidate"], runs: int = 8, steps: int = 200
    ) -> list["Candidate"]:
        """Drop the candidates that concrete runs falsify (the reference interpreter on INPUTs drawn,
        from a fixed seed, among the program's constants, extremes, NaN and infinities, and meeting
        the REQUIREs), then keep the two tightest bounds left on each side of each field: SMT then
        checks far fewer, and far fewer false, candidates. Dropping a candidate is always sound."""
        import random

        from aerolang.verify.replay import ClauseInterpreter

        if self.model.free_params or not candidates:
            return candidates
        interp = ClauseInterpreter(self.model.module)
        rng = random.Random(1)
        pool = sorted(self.constants())
        span = min(max((abs(c) for c in pool), default=1.0), 1e6)
        requires = [c for c in self.model.root.clauses if c.kind == "REQUIRE"]
        alive = list(candidates)
        params = self.model.given_params
        for _ in range(runs):
            try:
                inst = interp.instantiate(self.model.root.name, **params)
            except Exception:
                return candidates
            current = {
                k: _draw(rng, self.model.fields[k].type, pool, span) for k in self.model.input_keys
            }
            for _ in range(steps):
                for _attempt in range(20):
                    # signals persist and drift (a sensor is continuous), with jumps, NaN and
                    # infinities now and then
                    for key in self.model.input_keys:
                        t = self.model.fields[key].type
                        if (
                            rng.random() < 0.1
                            or not isinstance(t, Float)
                            or not math.isfinite(current[key])
                        ):
                            current[key] = _draw(rng, t, pool, span)
                        else:
                            current[key] *= 1 + rng.gauss(0, 0.02)
                        interp.write(inst, key[0], current[key])
                    if all(interp.holds(c, inst, {}) for c in requires):
                        break
                else:
                    break
                try:
                    interp.step(inst)
                except Exception:  # an index error ends the run; the obligation says so
                    break
                alive = [c for c in alive if c.holds(_field(inst, c.key))]
        by_side: dict = {}
        for c in alive:
            by_side.setdefault((c.key, c.kind), []).append(c)
        out = []
        for (_key, kind), group in by_side.items():
            if kind == "ge":
                group.sort(key=lambda c: -c.bound)
            elif kind == "le":
                group.sort(key=lambda c: c.bound)
            out += group[:KEPT_PER_SIDE]
        return out

    def analysed(self, thresholds: list[float]) -> list["Candidate"]:
        """The interval analysis's ranges (intervals.py) as candidates: tight where it succeeds."""
        from aerolang.verify.intervals import Analysis, F, Ints

        try:
            ranges = Analysis(self.model).run(thresholds)
        except Exception:  # no range rather than a wrong one; the templates remain
            return []
        out = []
        for key, v in sorted(ranges.items()):
            f = self.model.fields[key]
            if isinstance(f.type, Pool):
                continue
            if isinstance(v, F):
                if not v.nan and v.lo <= v.hi and math.isfinite(v.lo) and math.isfinite(v.hi):
                    out.append(Candidate(key, "finite", 0.0, v.bits))
                if v.lo > -math.inf and v.lo <= v.hi:
                    out.append(Candidate(key, "ge", v.lo, v.bits))
                if v.hi < math.inf and v.lo <= v.hi:
                    out.append(Candidate(key, "le", v.hi, v.bits))
            elif isinstance(v, Ints):
                out += [Candidate(key, "ge", v.lo, 0), Candidate(key, "le", v.hi, 0)]
        return out

    def candidates(self) -> list["Candidate"]:
        thresholds = sorted(self.constants())
        out = self.analysed(thresholds)
        for key, f in self.model.fields.items():
            if f.kind == "PARAM" or f.kind == "INPUT" or isinstance(f.type, (Pool, Bool)):
                continue
            if isinstance(f.type, Float):
                bits = f.type.bits
                out.append(Candidate(key, "finite", 0.0, bits))
                init = float(f.init.value) if f.init is not None else 0.0
                values = sorted({_outward(c, bits, "down") for c in thresholds if c <= init})
                out += [Candidate(key, "ge", c, bits) for c in values[-MAX_BOUNDS:]]
                values = sorted({_outward(c, bits, "up") for c in thresholds if c >= init})
                out += [Candidate(key, "le", c, bits) for c in values[:MAX_BOUNDS]]
            elif isinstance(f.type, Int):
                init = int(f.init.value) if f.init is not None else 0
                ints = sorted({int(c) for c in thresholds if c == int(c) and abs(c) < 2**31})
                out += [
                    Candidate(key, "ge", c, 0) for c in [c for c in ints if c <= init][-MAX_BOUNDS:]
                ]
                out += [
                    Candidate(key, "le", c, 0) for c in [c for c in ints if c >= init][:MAX_BOUNDS]
                ]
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
        if self._bmc is None:  # resumable: a later call goes on from the depth reached
            state = self.model.initial_state()
            self._bmc = {
                "state": state,
                "path": [f(state) for _, f in self.lemmas],
                "inputs": [],
                "obligations": self.model.state_obligations(state),
                "depth": 0,
                "checked": -1,
            }
        run = self._bmc
        path, inputs_per_step = run["path"], run["inputs"]
        pending = {t.key for t in targets if self.verdicts[t.key].status == "unknown"}
        checked = run["checked"]
        for depth in range(run["depth"], depth_limit + 1):
            if depth > 0 and depth > len(inputs_per_step):
                inputs = self.model.inputs(depth - 1)
                inputs_per_step.append(inputs)
                run["state"], run["obligations"], assume = self.model.step(run["state"], inputs)
                path += assume + [f(run["state"]) for _, f in self.lemmas]
            obligations = run["obligations"]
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
            checked = run["checked"] = depth
            run["depth"] = depth + 1
        return checked

    def values(self, m: z3.ModelRef, terms: dict) -> dict:
        out = {}
        for key, term in terms.items():
            name = ".".join(key)
            out[name] = _python_value(m, term, self.model.fields[key].type)
        return out

    # --- 3. k-induction ---------------------------------------------------------------------
    def induction(self, targets: list[Target], proved_before: list[Target], ks=None) -> None:
        open_targets = [t for t in targets if self.verdicts[t.key].status == "unknown"]
        for k in ks if ks is not None else range(1, self.limits.max_k + 1):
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


@dataclass(frozen=True, slots=True)
class Candidate:
    """A candidate invariant: field `key` is finite, or >= / <= `bound` (I32 when bits == 0)."""

    key: tuple[str, ...]
    kind: str  # finite ge le
    bound: float
    bits: int

    @property
    def text(self) -> str:
        name = ".".join(self.key)
        if self.kind == "finite":
            return f"is_finite({name})"
        bound = int(self.bound) if self.bits == 0 else f"{self.bound:.9g}"
        return f"{name} {'>=' if self.kind == 'ge' else '<='} {bound}"

    def term(self, state):
        x = state[self.key]
        if self.kind == "finite":
            return _finite(x)
        if self.bits == 0:
            return x >= int(self.bound) if self.kind == "ge" else x <= int(self.bound)
        c = sem.float_value(self.bound, self.bits)
        return z3.fpGEQ(x, c) if self.kind == "ge" else z3.fpLEQ(x, c)

    def holds(self, value) -> bool:
        if self.kind == "finite":
            return math.isfinite(value)
        return value >= self.bound if self.kind == "ge" else value <= self.bound


def _tightest(found: list[Candidate]) -> list[Candidate]:
    """One bound per side of each field: a looser proved bound adds nothing to a tighter one."""
    best: dict = {}
    for c in found:
        side = (c.key, c.kind)
        keep = best.get(side)
        if (
            keep is None
            or (c.kind == "ge" and c.bound > keep.bound)
            or (c.kind == "le" and c.bound < keep.bound)
        ):
            best[side] = c
    return list(best.values())


def _field(inst, key):
    for name in key[:-1]:
        inst = inst.subs[name]
    return inst.fields[key[-1]]


def _draw(rng, t, pool: list[float], span: float):
    if isinstance(t, Bool):
        return rng.random() < 0.5
    if isinstance(t, Int):
        choice = rng.random()
        if choice < 0.3:
            ints = [int(c) for c in pool if c == int(c) and abs(c) < 2**31] or [0]
            return rng.choice(ints) + rng.choice((-1, 0, 0, 1))
        if choice < 0.35:
            return rng.choice((-(2**31), 2**31 - 1))
        return rng.randint(-1000, 1000)
    if isinstance(t, Pool):
        return [_draw(rng, t.element, pool, span) for _ in range(t.size)]
    choice = rng.random()
    if choice < 0.05:
        return math.nan
    if choice < 0.1:
        return rng.choice((math.inf, -math.inf))
    if choice < 0.3 and pool:
        c = rng.choice(pool)
        return c * (1 + rng.uniform(-0.01, 0.01))
    if choice < 0.9 and pool:  # between two constants: inside the ranges the program checks
        return rng.uniform(rng.choice(pool), rng.choice(pool))
    return rng.uniform(-2 * span, 2 * span) * rng.choice((1.0, 1e-2, 1e-4))


def _outward(c: float, bits: int, direction: str) -> float:
    """c as a float of that precision, rounded outward so a bound stays the stated one or looser."""
    if bits == 64:
        return c
    r = struct.unpack("<f", struct.pack("<f", c))[0]
    if direction == "down" and r > c:
        r = struct.unpack("<f", struct.pack("<f", math.nextafter(r, -math.inf)))[0]
    if direction == "up" and r < c:
        r = struct.unpack("<f", struct.pack("<f", math.nextafter(r, math.inf)))[0]
    return r


def _order(key: str):
    kind, _, rest = key.partition(" ")
    return (kind, rest)


def _finite(x):
    return z3.Not(z3.Or(z3.fpIsNaN(x), z3.fpIsInf(x)))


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
