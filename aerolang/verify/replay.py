"""A counterexample replayed through the reference interpreter, Python `--exact` and C (cffi).

The interpreter runs the INPUT sequence with every clause evaluated where section 11 places it (a
component's REQUIREs before each step, its ENSUREs with OLD after it, INVARIANTs after
initialisation and each step, ASSERTs where reached, a PROC's REQUIREs at each call and ENSUREs at
its end) and says which clause fails first, at which step. The two backends run the same sequence
and must reach the same state, bit for bit (NaN by class), after every step up to that one, and
fail the same way on a POOL index out of range (their PoolIndexError); the clause, evaluated on
their state, then fails identically. A counterexample that does not replay is not reported as one.
"""

import copy
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

from aerolang.ir import nodes
from aerolang.ir.interpreter import Instance, Interpreter, InterpreterError, _Frame
from aerolang.ir.types import Pool


@dataclass(slots=True)
class Failure:
    step: int  # 1-based; 0 = after initialisation
    clause_id: int | None  # None for a POOL index out of range
    message: str


class ClauseInterpreter(Interpreter):
    """The reference interpreter, also evaluating the clauses it meets (contracts change no result:
    a clause is evaluated in a scratch frame and never writes)."""

    def __init__(self, module: nodes.Module):
        super().__init__(module)
        self.failures: list[Failure] = []
        self.step_number = 0
        self._old: dict | None = None
        self._result = None

    def holds(self, clause: nodes.Clause, inst: Instance, local_values: dict) -> bool:
        values = (
            range(clause.range.start, clause.range.stop) if clause.range is not None else [None]
        )
        for v in values:
            frame = _Frame(inst, {}, dict(local_values))
            if clause.range is not None:
                frame.locals[clause.range.var.name] = v
            try:
                self._block(frame, clause.block)
            except InterpreterError:
                return False  # an index out of range makes the clause false
            if not self._value(frame, clause.condition):
                return False
        return True

    def fail(self, clause: nodes.Clause, where: str = "") -> None:
        self.failures.append(
            Failure(self.step_number, clause.id, f"{clause.kind} {clause.text}{where}")
        )

    def _value(self, frame, op):
        if isinstance(op, nodes.Old):
            return self._old[op.field.name]
        if isinstance(op, nodes.Result):
            return self._result
        return super()._value(frame, op)

    def _instr(self, frame, instr):
        if isinstance(instr, nodes.Assert):
            if not self.holds(instr.clause, frame.instance, frame.locals):
                self.fail(instr.clause)
            return
        if isinstance(instr, nodes.ProcCall):
            self._checked_call(frame, instr)
            return
        super()._instr(frame, instr)

    def _checked_call(self, frame, instr: nodes.ProcCall) -> None:
        owner = self._owner(frame.instance, instr.path)
        proc = next(p for p in owner.component.procs if p.name == instr.proc)
        args = [self._value(frame, a) for a in instr.args]
        bound = {p.name: a for p, a in zip(proc.params, args)}
        for c in proc.clauses:
            if c.kind == "REQUIRE" and not self.holds(c, owner, bound):
                self.fail(c, f" (at the call on line {instr.span.line})")
        result = self._run_body(owner, proc.body, bound)
        saved, self._result = self._result, result
        try:
            for c in proc.clauses:
                if c.kind == "ENSURE" and not self.holds(c, owner, bound):
                    self.fail(c)
        finally:
            self._result = saved
        if instr.dest is not None:
            frame.temps[instr.dest.id] = result

    def checked_step(self, inst: Instance) -> None:
        self.step_number += 1
        for c in inst.component.clauses:
            if c.kind == "REQUIRE" and not self.holds(c, inst, {}):
                self.fail(c, " (the INPUTs break an assumption)")
        self._old = {k: copy.copy(v) for k, v in inst.fields.items()}
        self.step(inst)
        for c in inst.component.clauses:
            if c.kind == "ENSURE" and not self.holds(c, inst, {}):
                self.fail(c)
        self.invariants(inst)

    def invariants(self, inst: Instance) -> None:
        for c in inst.component.clauses:
            if c.kind == "INVARIANT" and not self.holds(c, inst, {}):
                self.fail(c)
        for sub in inst.subs.values():
            self.invariants(sub)


def run_reference(module: nodes.Module, component: str, params: dict, steps: list[dict]):
    """The failures the interpreter sees and the state after each step (or the index error)."""
    interp = ClauseInterpreter(module)
    inst = interp.instantiate(component, **params)
    interp.invariants(inst)
    states = []
    for k, inputs in enumerate(steps):
        for name, value in inputs.items():
            interp.write(inst, name, value)
        try:
            interp.checked_step(inst)
        except InterpreterError as err:
            interp.failures.append(Failure(k + 1, None, str(err)))
            states.append(None)
            break
        states.append(_snapshot(inst))
    return interp.failures, states


def _snapshot(inst: Instance) -> dict:
    out = {}
    for name, value in inst.fields.items():
        out[name] = list(value) if isinstance(value, list) else value
    for name, sub in inst.subs.items():
        for key, value in _snapshot(sub).items():
            out[f"{name}.{key}"] = value
    return out


def _same(a, b) -> bool:
    if isinstance(a, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and math.isnan(a):
        return isinstance(b, float) and math.isnan(b)
    if isinstance(a, float):
        return a == b and math.copysign(1, a) == math.copysign(1, float(b))
    return a == b


def _backend_states(obj_factory, component: nodes.Component, module: nodes.Module, names, steps):
    """Run a backend object (Python class or cffi wrapper) and read its state after each step."""
    from aerolang.backends.python.runtime import PoolIndexError

    obj = obj_factory()
    comps = {c.name: c for c in module.components}
    states = []
    for inputs in steps:
        for name, value in inputs.items():
            setattr(obj, names[component.name][name], value)
        try:
            obj.step()
        except PoolIndexError:
            states.append(None)
            break
        states.append(_read(obj, component, comps, names))
    return states


def _read(obj, comp: nodes.Component, comps, names) -> dict:
    out = {}
    for f in comp.fields:
        value = getattr(obj, names[comp.name][f.name])
        out[f.name] = (
            [float(x) if isinstance(x, float) else x for x in value]
            if isinstance(f.type, Pool)
            else value
        )
    for inst in comp.instances:
        sub = getattr(obj, names[comp.name][inst.name])
        for key, value in _read(sub, comps[inst.component], comps, names).items():
            out[f"{inst.name}.{key}"] = value
    return out


def replay(
    module: nodes.Module, component: str, params: dict, steps: list[dict], clause_id, backends=True
):
    """Replay through the three engines. Returns (ok, failures of the interpreter, a sentence)."""
    failures, reference = run_reference(module, component, params, steps)
    wanted = [f for f in failures if f.clause_id == clause_id]
    if not wanted:
        return (
            False,
            failures,
            "the reference interpreter does not fail this clause on these INPUTs",
        )
    step = wanted[0].step
    if not backends:
        return True, failures, f"replayed by the interpreter: fails at step {step}"
    from aerolang.backends.python.emit import ModuleEmitter, emit_module

    comp = next(c for c in module.components if c.name == component)
    py = ModuleEmitter(module, True)
    names = {c.name: py.names[c.name] for c in module.components}
    engines = []
    with tempfile.TemporaryDirectory() as tmp:
        (path,) = emit_module(module, Path(tmp), exact=True)
        import importlib.util
        import sys

        spec = importlib.util.spec_from_file_location(f"_aero_replay_{id(steps)}", path)
        pymod = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = pymod
        spec.loader.exec_module(pymod)
        cls = getattr(pymod, names[component].class_name)
        kwargs = {names[component][k]: v for k, v in params.items()}
        engines.append(
            ("Python --exact", _backend_states(lambda: cls(**kwargs), comp, module, names, steps))
        )
    try:
        from aerolang.backends.c.loader import CLoadError, load_module

        cmod = load_module(module)
        ccls = getattr(cmod, names[component].class_name)
        engines.append(("C", _backend_states(lambda: ccls(**kwargs), comp, module, names, steps)))
    except CLoadError as err:
        return False, failures, f"the C backend could not be built: {err}"
    upto = reference[:step]
    for label, states in engines:
        for k, (ref, got) in enumerate(zip(upto, states[:step])):
            if (ref is None) != (got is None) or (ref is not None and not _same_state(ref, got)):
                return False, failures, f"{label} differs from the interpreter after step {k + 1}"
        if len(states) < len(upto):
            return False, failures, f"{label} stopped early"
    return (
        True,
        failures,
        f"replayed: the interpreter, Python --exact and C reach the same state at every step; the clause fails at step {step}",
    )


def _same_state(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
