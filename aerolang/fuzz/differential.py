"""The differential runner: one program, every execution engine, the same random inputs, and a
bit-for-bit comparison of every field after every step (NaNs compare by class, not payload).

Engines: the reference interpreter (ir/interpreter.py), the Python backend under --exact, and the
C backend built with gcc at -O0 and -O2 and loaded through cffi. An engine whose backend is not
installed is skipped and reported as such, never silently counted as agreeing.
"""

import math
import os
import random
import signal
import struct
import tempfile
import threading
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from aerolang.compiler import compile_source
from aerolang.ir import nodes
from aerolang.ir.floats import to_binary32
from aerolang.ir.interpreter import Instance, Interpreter, InterpreterError
from aerolang.ir.types import Bool, Enum, Float, Int, Pool
from aerolang.toolchain.generated import import_file

ENGINES = ("py", "c-O0", "c-O2")
SPECIAL_FLOATS = (0.0, -0.0, math.inf, -math.inf, math.nan, 1e38, -3.4e38, 1e-40, 1e300, 5e-324)
SPECIAL_INTS = (0, -1, 2**31 - 1, -(2**31), 2**31 - 2, -(2**31) + 1)


@dataclass(frozen=True, slots=True)
class Mismatch:
    engine: str
    instance: str
    step: int
    field: str  # dotted path, with [k] for a POOL element
    expected: object  # the interpreter's value
    actual: object

    def describe(self) -> str:
        return (
            f"{self.engine}: {self.instance}.{self.field} after step {self.step}: "
            f"interpreter {self.expected!r}, {self.engine} {self.actual!r}"
        )


@dataclass(frozen=True, slots=True)
class Outcome:
    compiled: bool  # False: the compiler rejected the program (its diagnostics are in `rejected`)
    rejected: str
    engines: tuple[str, ...]  # the engines that ran
    skipped: tuple[str, ...]  # engines not available, with the reason
    mismatches: tuple[Mismatch, ...]
    steps: int

    @property
    def ok(self) -> bool:
        return self.compiled and not self.mismatches


class StepTimeout(Exception):
    """A program ran longer than its time budget (a hang in some engine)."""


@contextmanager
def _time_limit(seconds: float):
    """Raise StepTimeout in whatever Python code runs after `seconds` (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def expire(signum, frame):
        raise StepTimeout(f"still running after {seconds:.0f} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


class Unavailable(Exception):
    """A backend is not installed (yet); its engine is skipped."""


# --- values -----------------------------------------------------------------------------------
def random_value(rng: random.Random, t):
    if isinstance(t, Bool):
        return rng.random() < 0.5
    if isinstance(t, Enum):
        return rng.randrange(len(t.members))
    if isinstance(t, Int):
        return rng.choice(SPECIAL_INTS) if rng.random() < 0.1 else rng.randint(-200, 200)
    x = (
        rng.choice(SPECIAL_FLOATS)
        if rng.random() < 0.04
        else rng.uniform(-1, 1) * 10.0 ** rng.randint(-3, 3)
    )
    return to_binary32(x) if t.bits == 32 else x


def same_value(t, a, b) -> bool:
    """Bit-identical, except that any two NaNs are equal (docs/language.md, "Execution model": NaNs compare by class)."""
    if isinstance(t, Float):
        if not isinstance(a, float) or not isinstance(b, float):
            return False
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        return struct.pack("<d", a) == struct.pack("<d", b)
    if isinstance(t, Bool):
        return isinstance(b, (bool, int)) and bool(a) == bool(b) and b in (0, 1)
    return isinstance(b, int) and a == b


def snapshot_fields(
    comp: nodes.Component, components: dict[str, nodes.Component], read, prefix: tuple = ()
):
    """(path, type, value) for every field of an instance and its sub-instances; `read(path)`
    reads one attribute path such as ("sub3", "o_5")."""
    for f in comp.fields:
        value = read((*prefix, f.name))
        if isinstance(f.type, Pool):
            values = list(value)
            for k in range(f.type.size):
                yield (
                    f"{'.'.join((*prefix, f.name))}[{k}]",
                    f.type.element,
                    values[k] if k < len(values) else None,
                )
        else:
            yield ".".join((*prefix, f.name)), f.type, value
    for inst in comp.instances:
        yield from snapshot_fields(
            components[inst.component], components, read, (*prefix, inst.name)
        )


# --- engines ----------------------------------------------------------------------------------
class Engine:
    """The interface every engine presents: make instances, write INPUTs, step, read fields."""

    name = "?"

    def module_instance(self, name: str):
        raise NotImplementedError

    def new(self, component: str):
        raise NotImplementedError

    def write(self, obj, field: str, value) -> None:
        raise NotImplementedError

    def read(self, obj, path: tuple[str, ...]):
        raise NotImplementedError

    def step(self, obj) -> None:
        raise NotImplementedError


class InterpreterEngine(Engine):
    name = "interpreter"

    def __init__(self, module: nodes.Module):
        self.it = Interpreter(module)
        self.instances = self.it.module_instances()

    def module_instance(self, name: str):
        return self.instances[name]

    def new(self, component: str):
        return self.it.instantiate(component)

    def write(self, obj: Instance, field: str, value) -> None:
        self.it.write(obj, field, value)

    def read(self, obj: Instance, path):
        for sub in path[:-1]:
            obj = obj.subs[sub]
        return obj.fields[path[-1]]

    def step(self, obj) -> None:
        self.it.step(obj)


class ObjectEngine(Engine):
    """Python backend classes and the C loader's wrappers share the same attribute interface."""

    def __init__(self, name: str, namespace, names):
        self.name = name
        self.ns = namespace
        self.names = names  # the Python backend's ModuleEmitter: source names -> Python names

    def module_instance(self, name: str):
        return getattr(self.ns, self.names.module_scope[name])

    def new(self, component: str):
        return getattr(self.ns, self.names.module_scope[component])()

    def write(self, obj, field: str, value) -> None:
        setattr(obj, self._field_name(obj, field), value)

    def _field_name(self, obj, field):
        return self.names.names[self.component_of[type(obj).__name__]][field]

    def read(self, obj, path):
        for sub in path[:-1]:
            obj = getattr(obj, self._field_name(obj, sub))
        return getattr(obj, self._field_name(obj, path[-1]))

    def step(self, obj) -> None:
        obj.step()


def python_engine(module: nodes.Module, workdir: Path) -> ObjectEngine:
    try:
        from aerolang.backends.python.emit import ModuleEmitter, emit_module
    except ImportError as err:
        raise Unavailable(f"Python backend not installed ({err})") from None
    out = workdir / "py"
    out.mkdir(parents=True, exist_ok=True)
    (path,) = emit_module(module, out, exact=True)
    name = f"_aerofuzz_{module.name}_{abs(hash(str(workdir))) % 10**8}"
    mod = import_file(path, name, keep=False)
    return _with_components(ObjectEngine("py", mod, ModuleEmitter(module, exact=True)), module)


def c_engine(module: nodes.Module, opt: str, cache_dir: Path) -> ObjectEngine:
    try:
        from aerolang.backends.python.emit import ModuleEmitter
        from aerolang.toolchain.loader import load_module
    except ImportError as err:
        raise Unavailable(f"C loader not installed ({err})") from None
    with _quiet_stderr():  # gcc's warnings about generated code are the C backend's to judge
        loaded = load_module(module, opt, cache_dir)
    return _with_components(
        ObjectEngine(f"c{opt}", loaded, ModuleEmitter(module, exact=True)), module
    )


@contextmanager
def _quiet_stderr():
    saved = os.dup(2)
    with open(os.devnull, "wb") as null:
        os.dup2(null.fileno(), 2)
    try:
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def _with_components(engine: ObjectEngine, module: nodes.Module) -> ObjectEngine:
    engine.component_of = {engine.names.module_scope[c.name]: c.name for c in module.components}
    return engine


# --- the run ------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class Subject:
    """One instance under test: a module INSTANCE, or a fresh instance of a component."""

    label: str
    component: nodes.Component
    module_instance: str | None


def subjects(module: nodes.Module) -> list[Subject]:
    found = [
        Subject(i.name, next(c for c in module.components if c.name == i.component), i.name)
        for i in module.instances
    ]
    for comp in module.components:
        if comp.loops and all(f.init is not None for f in comp.fields if f.kind == "PARAM"):
            found.append(Subject(f"{comp.name}()", comp, None))
    return [s for s in found if s.component.loops]


def run_program(
    source: str,
    seed: int,
    steps: int = 40,
    engines=ENGINES,
    workdir: Path | None = None,
    path: str = "fuzz.aero",
    time_limit: float = 120.0,
) -> Outcome:
    """Compile `source`, run it in every engine with the same inputs, compare after every step."""
    data = source.encode()
    checked = compile_source(data, path, "c")
    if not checked.ok:
        errors = [
            f"{d.span.line}:{d.span.col} {d.code} {d.message}"
            for d in checked.diagnostics.sorted()
            if d.severity == "error"
        ]
        return Outcome(False, "\n".join(errors), (), (), (), 0)
    module = checked.module
    with tempfile.TemporaryDirectory(prefix="aerofuzz-") as tmp:
        work = Path(workdir or tmp)
        others, skipped, failures = [], [], []
        for name in engines:
            try:
                if name == "py":
                    others.append(python_engine(module, work))
                else:
                    others.append(
                        c_engine(
                            module, name[1:] if name.startswith("c-") else "-O2", work / "c-cache"
                        )
                    )
            except Unavailable as why:
                skipped.append(f"{name}: {why}")
            except Exception as err:
                failures.append(
                    Mismatch(
                        name, "*", -1, "<build>", "generated code", f"{type(err).__name__}: {err}"
                    )
                )
        try:
            with _time_limit(time_limit):
                mismatches = failures + _compare(
                    module, seed, steps, InterpreterEngine(module), others
                )
        except StepTimeout as err:  # outside any one engine's step (a snapshot, a constructor)
            mismatches = failures + [
                Mismatch("?", "*", -1, "<timeout>", f"under {time_limit:.0f} s", str(err))
            ]
    engines_run = tuple(e.name for e in others) + tuple(m.engine for m in failures)
    return Outcome(True, "", engines_run, tuple(skipped), tuple(mismatches), steps)


def _compare(
    module: nodes.Module, seed: int, steps: int, ref: InterpreterEngine, others: list[Engine]
) -> list[Mismatch]:
    components = {c.name: c for c in module.components}
    mismatches: list[Mismatch] = []
    for subject in subjects(module):
        rng = random.Random(f"{seed}:{subject.label}")
        objs = {}
        failed: set[str] = set()
        for engine in [ref, *others]:
            try:
                objs[engine.name] = (
                    engine.module_instance(subject.module_instance)
                    if subject.module_instance
                    else engine.new(subject.component.name)
                )
            except Exception as err:
                mismatches.append(
                    Mismatch(
                        engine.name, subject.label, -1, "<construct>", "an instance", repr(err)
                    )
                )
                failed.add(engine.name)
        inputs = [f for f in subject.component.fields if f.kind == "INPUT"]
        for k in range(steps if ref.name not in failed else 0):
            values = {f.name: random_value(rng, f.type) for f in inputs}
            errors: dict[str, str] = {}
            for engine in [ref, *others]:
                if engine.name in failed:
                    continue
                obj = objs[engine.name]
                try:
                    for name, value in values.items():
                        engine.write(obj, name, value)
                    engine.step(obj)
                except (InterpreterError, IndexError) as err:
                    errors[engine.name] = type(err).__name__
                except Exception as err:
                    mismatches.append(
                        Mismatch(engine.name, subject.label, k, "<step>", "no exception", repr(err))
                    )
                    failed.add(engine.name)
            if ref.name in failed:
                break  # nothing to compare against; the interpreter's failure is the finding
            if errors:
                for engine in others:
                    if engine.name not in failed and (engine.name in errors) != (
                        "interpreter" in errors
                    ):
                        mismatches.append(
                            Mismatch(
                                engine.name,
                                subject.label,
                                k,
                                "<pool index error>",
                                "interpreter" in errors,
                                engine.name in errors,
                            )
                        )
                break  # after a run-time error the engines may legitimately differ
            ref_fields = list(
                snapshot_fields(
                    subject.component,
                    components,
                    lambda p, objs=objs: ref.read(objs["interpreter"], p),
                )
            )
            for engine in others:
                if engine.name in failed:
                    continue
                try:
                    actual = list(
                        snapshot_fields(
                            subject.component,
                            components,
                            lambda p, e=engine, objs=objs: e.read(objs[e.name], p),
                        )
                    )
                except Exception as err:
                    mismatches.append(
                        Mismatch(engine.name, subject.label, k, "<read>", "fields", repr(err))
                    )
                    failed.add(engine.name)
                    continue
                for (path, t, want), (_, _, got) in zip(ref_fields, actual):
                    if not same_value(t, want, got):
                        mismatches.append(Mismatch(engine.name, subject.label, k, path, want, got))
                        failed.add(
                            engine.name
                        )  # the first difference is the finding; the rest follow from it
                        break
            if len(failed) == len(others) and others:
                break
    return mismatches
