"""`aerolangc verify`: every clause of every component with LOOPs, proved, refuted or undecided.

Which instance is checked: each module-level INSTANCE of the component (its PARAM values), or the
component with its PARAM defaults when no INSTANCE names it; a PARAM without a value ranges over
every value its REQUIREs allow. Counterexamples are replayed (replay.py) before they are reported.
"""

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

from aerolang.diagnostics import Diagnostic, Note, help_, note
from aerolang.ir import nodes
from aerolang.verify.encode import Model, Target
from aerolang.verify.engine import Engine, Limits, Verdict
from aerolang.verify.semantics import Unsupported


@dataclass(slots=True)
class Outcome:
    """The verdicts of one checked instance, in source order."""

    component: str
    instance: str | None
    verdicts: list[Verdict] = field(default_factory=list)
    lemmas: list[str] = field(default_factory=list)
    lemma_seconds: float = 0.0
    bmc_depth: int = 0
    problem: str = ""  # an Unsupported construct: every clause undecided with this reason
    span: object = None


def subjects(
    module: nodes.Module, component: str | None
) -> list[tuple[nodes.Component, str | None, dict]]:
    out = []
    for comp in module.components:
        if component is not None and comp.name != component:
            continue
        if not comp.loops:
            continue
        instances = [i for i in module.instances if i.component == comp.name]
        if instances:
            out += [(comp, i.name, {n: c.value for n, c in i.args}) for i in instances]
        else:
            out.append((comp, None, {}))
    return out


def verify_component(
    module: nodes.Module,
    comp: nodes.Component,
    instance: str | None,
    params: dict,
    limits: Limits,
    replay=None,
) -> Outcome:
    outcome = Outcome(comp.name, instance, span=comp.span)
    try:
        model = Model(module, comp.name, params)
        engine = Engine(model, limits)
        # every obligation the step can meet: found by building one step (and the initial state)
        s, _ = model.free_state("scan")
        _, obs, _ = model.step(s, model.inputs(0))
        obs += model.state_obligations(model.initial_state())
    except Unsupported as err:
        outcome.problem = str(err)
        for clause in _all_clauses(module, comp):
            outcome.verdicts.append(
                Verdict(
                    Target(f"clause {clause.id}", clause.kind, clause.text, clause.span, clause),
                    "unknown",
                    reason=f"not encoded: {err}",
                )
            )
        return outcome
    targets = _unique(ob.target for ob in obs)
    vacuous = _unsatisfiable_requires(model, engine, comp)
    if vacuous is not None:
        outcome.verdicts.append(vacuous)
    for t in targets:
        engine.verdicts[t.key] = Verdict(t, "unknown")
    try:
        # cheap invariants first (finiteness, I32 bounds); float bounds only if they are needed
        engine.infer_invariants(tiers=(0, 1))
        # k-induction with its base case interleaved: BMC to depth k - 1, then the step case at k;
        # then, for what is left, BMC deeper for a counterexample
        proved: list[Target] = []
        checked = -1
        for k in range(1, limits.max_k + 1):
            checked = engine.bmc(targets, k - 1)
            if checked < k - 1:
                break
            engine.induction(targets, proved, ks=[k])
            if all(engine.verdicts[t.key].status != "unknown" for t in targets):
                break
        if any(engine.verdicts[t.key].status == "unknown" for t in targets):
            engine.infer_invariants(tiers=(2,))
            engine.induction(targets, proved, ks=range(1, max(checked, 0) + 2))
        outcome.lemmas = [d for d, _ in engine.lemmas]
        outcome.lemma_seconds = engine.lemma_seconds
        depth = limits.bmc_depth or max(2, model.hyperperiod + 1)
        if any(engine.verdicts[t.key].status == "unknown" for t in targets) and checked < depth:
            checked = engine.bmc(targets, max(depth, checked))
        outcome.bmc_depth = checked
    except Unsupported as err:
        outcome.problem = str(err)
    for t in targets:
        v = engine.verdicts[t.key]
        if v.status == "unknown" and not v.reason:
            v.reason = (
                "time limit reached"
                if limits.remaining() <= 0
                else f"not {limits.max_k}-inductive with the inferred invariants"
            )
            v.depth = outcome.bmc_depth
        if v.status == "violated" and replay is not None:
            replay(model, v)
        outcome.verdicts.append(v)
    # clauses no step reaches (a PROC nobody calls): say so rather than leave them out
    seen = {t.key for t in targets}
    for clause in _all_clauses(module, comp):
        if f"clause {clause.id}" not in seen:
            outcome.verdicts.append(
                Verdict(
                    Target(f"clause {clause.id}", clause.kind, clause.text, clause.span, clause),
                    "unknown",
                    reason="not reached from the step (use --proc for a PROC on its own)",
                )
            )
    outcome.verdicts.sort(key=lambda v: (v.target.span.line, v.target.span.col))
    return outcome


def _unsatisfiable_requires(model: Model, engine: Engine, comp: nodes.Component) -> Verdict | None:
    """REQUIREs that no INPUT can meet at the first step make every clause hold vacuously: W0501."""
    requires = [c for c in comp.clauses if c.kind == "REQUIRE"]
    if not requires:
        return None
    _, _, assume = model.step(model.initial_state(), model.inputs(0))
    answer = engine.query(list(assume))
    if answer.status != "unsat":
        return None
    first = requires[0]
    target = Target(f"clause {first.id}", "REQUIRE", first.text, first.span, first)
    return Verdict(
        target,
        "unknown",
        seconds=answer.seconds,
        reason="no INPUT value meets the REQUIREs together, so every clause holds vacuously",
    )


def verify_proc(
    module: nodes.Module, comp: nodes.Component, proc_name: str, limits: Limits
) -> Outcome:
    """`verify --proc Comp.proc`: for every argument meeting its REQUIREs and every state meeting
    the component's INVARIANTs."""
    import z3

    from aerolang.verify import semantics as sem

    outcome = Outcome(comp.name, None, span=comp.span)
    proc = next(p for p in comp.procs if p.name == proc_name)
    try:
        model = Model(module, comp.name, {})
        engine = Engine(model, limits)
        state, cons = model.free_state("p")
        invariants = [ob.holds() for ob in model.state_obligations(state)]
        args, assume, obligations = model.proc_conditions(proc, state)
    except Unsupported as err:
        for c in proc.clauses:
            outcome.verdicts.append(
                Verdict(
                    Target(f"clause {c.id}", c.kind, c.text, c.span, c),
                    "unknown",
                    reason=f"not encoded: {err}",
                )
            )
        return outcome
    base = [*cons, *invariants, *assume]
    if assume and engine.query(base).status == "unsat":
        first = next(c for c in proc.clauses if c.kind == "REQUIRE")
        outcome.verdicts.append(
            Verdict(
                Target(f"clause {first.id}", "REQUIRE", first.text, first.span, first),
                "unknown",
                reason="no argument meets the REQUIREs together, so every clause holds vacuously",
            )
        )
    for t in _unique(ob.target for ob in obligations):
        if t.clause is not None and t.clause.kind == "REQUIRE" and t.clause in proc.clauses:
            continue
        here = [ob for ob in obligations if ob.target.key == t.key]
        answer = engine.query(
            [*base, sem.disj(*(z3.Not(ob.holds()) for ob in here))], want_model=True
        )
        v = Verdict(t, "unknown", seconds=answer.seconds)
        if answer.status == "unsat":
            v.status, v.method = (
                "proved",
                "SMT, every argument and every state meeting the INVARIANTs",
            )
        elif answer.status == "sat":
            v.status, v.method = "violated", "SMT"
            v.inputs = []
            v.params = {
                f"argument {n}": _value_of(answer.model, a, p.type)
                for (n, a), p in zip(args.items(), proc.params)
            }
        else:
            v.reason = answer.reason
        outcome.verdicts.append(v)
    outcome.verdicts.sort(key=lambda v: (v.target.span.line, v.target.span.col))
    return outcome


def _value_of(m, term, t):
    from aerolang.verify.engine import _python_value

    return _python_value(m, term, t)


def _all_clauses(module: nodes.Module, comp: nodes.Component) -> list[nodes.Clause]:
    """The clauses of the component and of the components below it."""
    from aerolang.ir.walk import instructions

    comps = {c.name: c for c in module.components}
    out, stack, seen = [], [comp], set()
    while stack:
        c = stack.pop()
        if c.name in seen:
            continue
        seen.add(c.name)
        # a component's REQUIREs are assumptions, not obligations (unsatisfiable ones: W0501)
        out += [
            cl for cl in c.clauses if (c is comp and cl.kind != "REQUIRE") or cl.kind == "INVARIANT"
        ]
        for p in c.procs:
            out += list(p.clauses)
        for body in [p.body for p in c.procs] + [lp.body for lp in c.loops if c is comp]:
            out += [i.clause for i in instructions(body) if isinstance(i, nodes.Assert)]
        stack += [comps[i.component] for i in c.instances]
    return out


def _unique(targets) -> list[Target]:
    seen: dict[str, Target] = {}
    for t in targets:
        seen.setdefault(t.key, t)
    return list(seen.values())


# --- reporting ------------------------------------------------------------------------------------
def diagnostics(outcome: Outcome) -> list[Diagnostic]:
    out = []
    where = f"{outcome.component}" + (f" (INSTANCE {outcome.instance})" if outcome.instance else "")
    for v in outcome.verdicts:
        t = v.target
        timing = f"{v.seconds:.2f} s"
        if v.status == "proved":
            out.append(
                Diagnostic(
                    "", f"proved: {t.title} in {where} ({v.method}; {timing})", t.span, (), "note"
                )
            )
        elif v.status == "violated":
            notes: list[Note] = [
                note(
                    f"counterexample: {v.depth} step{'s' * (v.depth != 1)} from the initial state ({v.method}; {timing})"
                )
            ]
            if v.params:
                notes.append(note("PARAMs: " + _values(v.params)))
            for k, inputs in enumerate(v.inputs or []):
                notes.append(note(f"step {k + 1}: " + (_values(inputs) or "(no INPUTs)")))
            if getattr(v, "replay_note", ""):
                notes.append(note(v.replay_note))
            out.append(
                Diagnostic("E0501", f"{t.title} is violated in {where}", t.span, tuple(notes))
            )
        else:
            depth = (
                f"; no violation within {v.depth} step{'s' * (v.depth != 1)} from the initial state"
                if v.depth > 0
                else ""
            )
            out.append(
                Diagnostic(
                    "W0501",
                    f"{t.title} in {where} is not proved and not refuted: {v.reason}{depth} ({timing})",
                    t.span,
                    (
                        help_(
                            "add an INVARIANT that bounds the STATE it depends on, or a REQUIRE on the INPUTs"
                        ),
                    ),
                    "warning",
                )
            )
    return out


def _values(values: dict) -> str:
    return ", ".join(f"{k} = {show(v)}" for k, v in values.items())


def show(v) -> str:
    if isinstance(v, bool):
        return "TRUE" if v else "FALSE"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list):
        return "[" + ", ".join(show(x) for x in v) + "]"
    return str(v)


def vector(module: nodes.Module, outcome: Outcome, v: Verdict) -> dict:
    """A counterexample as a replayable test vector (`aerolangc replay FILE VECTOR`)."""
    return {
        "format": "aerolang-counterexample-1",
        "module": module.name,
        "component": outcome.component,
        "instance": outcome.instance,
        "clause": v.target.title,
        "clause_id": v.target.clause.id if v.target.clause is not None else None,
        "line": v.target.span.line,
        "col": v.target.span.col,
        "params": {k: _json_value(x) for k, x in v.params.items()},
        "steps": [{k: _json_value(x) for k, x in inputs.items()} for inputs in v.inputs or []],
    }


def _json_value(x):
    """Floats as their exact hex spelling (NaN and infinities included), others as they are."""
    if isinstance(x, float):
        return {"float": x.hex() if x == x else "nan"}
    if isinstance(x, list):
        return [_json_value(e) for e in x]
    return x


def write_vector(directory: Path, data: dict, index: int) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{data['component']}_{index}.json"
    path.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    return path


def replayer(module: nodes.Module):
    """The check every counterexample passes before it is reported: replayed through the
    interpreter, Python --exact and C; one that does not replay becomes undecided (W0501)."""
    from aerolang.verify import replay

    def check(model, verdict: Verdict) -> None:
        clause = verdict.target.clause
        ok, _failures, sentence = replay.replay(
            module,
            model.root.name,
            model.given_params | verdict.params,
            verdict.inputs or [],
            clause.id if clause is not None else None,
        )
        verdict.replay_note = sentence
        if not ok:
            verdict.status = "unknown"
            verdict.reason = f"a counterexample was found that does not replay ({sentence})"

    return check


def read_vector(module: nodes.Module, vec: dict):
    """(component, params, steps, clause id) of a test vector, checked against the module."""
    if not isinstance(vec, dict) or vec.get("format") != "aerolang-counterexample-1":
        raise ValueError("not an AeroLang counterexample vector (format aerolang-counterexample-1)")
    comp = next((c for c in module.components if c.name == vec.get("component")), None)
    if comp is None:
        raise ValueError(f"the module has no component {vec.get('component')!r}")
    fields = {f.name: f for f in comp.fields}
    steps = []
    for k, step in enumerate(vec.get("steps", [])):
        if not isinstance(step, dict):
            raise ValueError(f"step {k + 1} is not an object")
        for name in step:
            if name not in fields or fields[name].kind != "INPUT":
                raise ValueError(f"step {k + 1}: {name!r} is not an INPUT of {comp.name}")
        steps.append({n: _from_json(v) for n, v in step.items()})
    params = {n: _from_json(v) for n, v in (vec.get("params") or {}).items()}
    for name in params:
        if name not in fields or fields[name].kind != "PARAM":
            raise ValueError(f"{name!r} is not a PARAM of {comp.name}")
    inst = next((i for i in module.instances if i.name == vec.get("instance")), None)
    base = {n: c.value for n, c in inst.args} if inst is not None else {}
    return comp.name, base | params, steps, vec.get("clause_id")


def _from_json(x):
    if isinstance(x, dict) and "float" in x:
        return float("nan") if x["float"] == "nan" else float.fromhex(x["float"])
    if isinstance(x, list):
        return [_from_json(e) for e in x]
    return x


def make_limits(timeout: float, solver: str = "z3") -> Limits:
    return Limits(deadline=time.perf_counter() + timeout, solver=solver)
