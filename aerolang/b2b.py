"""`aerolangc b2b FILE`: the back-to-back run of the test suite as a user command.

Every component of the program (and every module-level INSTANCE) is driven from its initial state
with the same inputs in each chosen target, and the bits of every OUTPUT and STATE (sub-instances
included) are compared after every step; NaNs compare by class (docs/language.md section 8). The
inputs and the traces are those of the C harness (aerolang.backends.c.harness): a xorshift32
generator written in Python and in C, moderate values for the first 80 % of the steps, then also
huge and tiny exponents, zeros, infinities and NaNs, so a bare-metal run needs no input data.

Targets: `interp` the reference interpreter (ir/interpreter.py); `py` the Python backend with
--exact; `c` the C backend built with the host gcc (-O2) and loaded through cffi; `m3`, `m4f`,
`m7` the C backend cross-compiled for that Cortex-M core and run under QEMU. Every target is
compared with the first one given. Exit status: 0 every target bit-identical, 1 a difference, a
failure inside a target, or errors in the program, 2 bad usage or a target that cannot run here.
"""

import argparse
import dataclasses
import importlib.util
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from aerolang.ir import nodes
from aerolang.ir.types import Float
from aerolang.toolchain import harness

TARGETS = ("interp", "py", "c", "m3", "m4f", "m7")
DEFAULT_TARGETS = ("interp", "py", "c")
CORTEX = {"m3": "cortex-m3", "m4f": "cortex-m4", "m7": "cortex-m7"}


class TargetUnavailable(Exception):
    """The target cannot run on this machine (no cross compiler, no QEMU); the reason."""


@dataclass(frozen=True, slots=True)
class Difference:
    target: str
    subject: str
    step: int  # 0-based; -1: the run failed or the trace has the wrong length
    value: str  # which value: a field path, or a PROC's result
    expected: str  # as the reference target printed it
    actual: str


@dataclass(frozen=True, slots=True)
class TargetRun:
    target: str
    seconds: float
    difference: Difference | None


def reseeded(subjects: list[harness.Subject], seed: int) -> list[harness.Subject]:
    """The subjects with their input streams moved by `seed` (0 keeps the harness's seeds); the
    C harness reads the same seeds, so every target still sees the same inputs."""
    if seed == 0:
        return subjects
    return [
        dataclasses.replace(s, seed=(s.seed ^ (seed * 0x9E3779B1)) & 0xFFFFFFFF or 1)
        for s in subjects
    ]


def subject_label(s: harness.Subject) -> str:
    return s.instance if s.instance is not None else f"{s.component}()"


# --- running one target --------------------------------------------------------------------------
Trace = list[str]  # one line per step, "end" after each subject
STOPPED = "!stopped"  # a trace line: the step failed at run time (a POOL index out of range)


def _run_time_errors() -> tuple[type[BaseException], ...]:
    from aerolang.backends.python.runtime import PoolIndexError
    from aerolang.ir.interpreter import InterpreterError

    return (InterpreterError, PoolIndexError)


class _Guarded:
    """A driven object whose step (or PROC call) may fail at run time, as the language defines
    for an out-of-range POOL index outside @EMBEDDED: the failure is recorded with its step, and
    the object is not stepped again (after it the targets may legitimately differ)."""

    def __init__(self, obj):
        object.__setattr__(self, "_obj", obj)
        object.__setattr__(self, "_calls", 0)
        object.__setattr__(self, "failed", None)  # (call number, message)

    def __getattr__(self, name: str):
        value = getattr(object.__getattribute__(self, "_obj"), name)
        return self._guard(value) if callable(value) and not isinstance(value, type) else value

    def __setattr__(self, name: str, value) -> None:
        setattr(object.__getattribute__(self, "_obj"), name, value)

    def _guard(self, function):
        def guarded(*args):
            calls = object.__getattribute__(self, "_calls")
            object.__setattr__(self, "_calls", calls + 1)
            if object.__getattribute__(self, "failed") is not None:
                return None
            try:
                return function(*args)
            except _run_time_errors() as err:
                object.__setattr__(self, "failed", (calls, str(err)))
                return None

        return guarded


def _driven(obj, subject: harness.Subject, steps: int) -> Trace:
    """harness.run_python on a guarded object: the trace up to a run-time failure, then one
    STOPPED line naming it (the step it happened in is the line's position)."""
    guarded = _Guarded(obj)
    lines = harness.run_python(guarded, subject, steps)
    if guarded.failed is None:
        return lines + ["end"]
    calls, message = guarded.failed
    per_step = max(1, len(subject.procs)) if subject.procs else 1
    step = calls // per_step
    return lines[:step] + [f"{STOPPED} {message}", "end"]


def _python_module(module: nodes.Module, work: Path):
    from aerolang.backends.python.emit import emit_module

    (path,) = emit_module(module, work / "py", exact=True)
    name = f"_aerolang_b2b_{module.name}_{abs(hash(str(work))) % 10**8}"
    spec = importlib.util.spec_from_file_location(name, path)
    loaded = importlib.util.module_from_spec(spec)
    sys.modules[name] = loaded
    try:
        spec.loader.exec_module(loaded)
    finally:
        del sys.modules[name]
    return loaded


def _objects_trace(module: nodes.Module, loaded, chosen, steps: int) -> Trace:
    """Drive the Python backend's classes or the C loader's wrappers (one attribute interface)."""
    from aerolang.backends.python.emit import ModuleEmitter

    py = ModuleEmitter(module, exact=True)
    lines: Trace = []
    for s in chosen:
        if s.instance is not None:
            obj = getattr(loaded, py.module_scope[s.instance])
        else:
            comp = next(c for c in module.components if c.name == s.component)
            members = py.names[comp.name]
            required = {
                members[f.name]: 0 for f in comp.fields if f.kind == "PARAM" and f.init is None
            }
            obj = getattr(loaded, py.module_scope[s.component])(**required)
        lines += _driven(obj, s, steps)
    return lines


class _InterpreterObject:
    """An interpreter instance behind the Python backend's attribute names, so the harness drives
    it as it drives a generated object."""

    def __init__(self, it, instance, module: nodes.Module):
        from aerolang.backends.python.emit import ModuleEmitter

        names = ModuleEmitter(module, exact=True).names[instance.component.name]
        source = {names[f.name]: f.name for f in instance.component.fields}
        subs = {names[i.name]: i.name for i in instance.component.instances}
        procs = {names[p.name]: p.name for p in instance.component.procs}
        object.__setattr__(self, "_state", (it, instance, module, source, subs, procs))

    def __getattr__(self, name: str):
        it, instance, module, source, subs, procs = object.__getattribute__(self, "_state")
        if name in source:
            return instance.fields[source[name]]
        if name in subs:
            return _InterpreterObject(it, instance.subs[subs[name]], module)
        if name in procs:
            return lambda *args: it.call(instance, procs[name], *args)
        raise AttributeError(name)

    def __setattr__(self, name: str, value) -> None:
        it, instance, _, source, _, _ = object.__getattribute__(self, "_state")
        it.write(instance, source[name], value)

    def step(self) -> None:
        it, instance, *_ = object.__getattribute__(self, "_state")
        it.step(instance)


def _interpreter_trace(module: nodes.Module, chosen, steps: int) -> Trace:
    from aerolang.ir.interpreter import Interpreter

    it = Interpreter(module)
    instances = it.module_instances()
    lines: Trace = []
    for s in chosen:
        if s.instance is not None:
            instance = instances[s.instance]
        else:
            comp = next(c for c in module.components if c.name == s.component)
            required = {f.name: 0 for f in comp.fields if f.kind == "PARAM" and f.init is None}
            instance = it.instantiate(s.component, **required)
        lines += _driven(_InterpreterObject(it, instance, module), s, steps)
    return lines


def _cortexm_trace(module: nodes.Module, chosen, steps: int, cpu: str, work: Path) -> Trace:
    from aerolang.backends.c.emit import emit_module
    from aerolang.toolchain import cortexm

    for tool in ("arm-none-eabi-gcc", "qemu-system-arm"):
        if __import__("shutil").which(tool) is None:
            raise TargetUnavailable(f"{tool} not found on PATH (`make toolchain` installs it)")
    out = work / cpu
    emit_module(module, out)
    main = out / "harness_main.c"
    main.write_text(harness.harness_main(module, chosen, steps))
    sources = [out / f"{module.name}.c", out / "aero_math.c", main]
    try:
        elf = cortexm.build_elf(sources, [out], out / "elf", cpu=cpu, opt="-O2", name="b2b")
        status, output = cortexm.run_qemu(elf, timeout_s=max(120.0, steps / 50.0))
    except cortexm.CortexMError as err:
        raise RuntimeError(str(err)) from None
    if status != 0:
        raise RuntimeError(f"the harness on {cpu} returned {status}")
    return _canonical(output, chosen)


def _canonical(text: str, chosen) -> Trace:
    """The C harness's trace with every NaN written `nan`, as the Python side writes it."""
    subjects = iter(chosen)
    current = next(subjects, None)
    lines: Trace = []
    for line in text.splitlines():
        if line == "end":
            lines.append(line)
            current = next(subjects, None)
        elif current is not None:
            lines.append(harness.canonical(line, current))
    return lines


def trace(target: str, module: nodes.Module, chosen, steps: int, work: Path) -> Trace:
    if target == "interp":
        return _interpreter_trace(module, chosen, steps)
    if target == "py":
        return _objects_trace(module, _python_module(module, work), chosen, steps)
    if target == "c":
        from aerolang.toolchain.loader import CLoadError, load_module

        try:
            loaded = load_module(module, "-O2", work / "cffi")
        except CLoadError as err:
            raise RuntimeError(str(err)) from None
        return _objects_trace(module, loaded, chosen, steps)
    return _cortexm_trace(module, chosen, steps, CORTEX[target], work)


# --- comparing --------------------------------------------------------------------------------------
def _value_names(s: harness.Subject) -> list[str]:
    results = [f"{d.name}() result" for d in s.procs if d.result is not None]
    return results + [v.c_path for v in s.traced]


def _decoded(token: str, t) -> str:
    """A trace token as a number (the bits beside a float)."""
    if token in ("nan", "?"):
        return token
    if isinstance(t, Float):
        import struct

        bits = int(token, 16)
        value = struct.unpack("<f" if t.bits == 32 else "<d", bits.to_bytes(t.bits // 8, "little"))
        return f"{value[0]!r} (0x{token})"
    if len(token) == 8:
        n = int(token, 16)
        return str(n - (1 << 32) if n >= 1 << 31 else n)
    return "TRUE" if token == "1" else "FALSE"


def first_difference(target: str, chosen, expected: Trace, actual: Trace) -> Difference | None:
    """The first value that differs, subject by subject. Where the reference stopped at run time
    the target must stop at the same step (a Python-side target) or, on bare metal, where the
    harness cannot report it and the C code carries on with the nearest element, is compared up
    to that step only."""
    e, a = iter(expected), iter(actual)
    for s in chosen:
        names, types = _value_names(s), s.tokens
        step = 0
        while True:
            want, got = next(e, None), next(a, None)
            if want is not None and want.startswith(STOPPED):
                if got is not None and not got.startswith(STOPPED) and target in CORTEX:
                    while got not in (None, "end"):  # the rest of this subject is not compared
                        got = next(a, None)
                    next(e, None)
                    break
                if got is not None and got.startswith(STOPPED):
                    got, want = STOPPED, STOPPED  # the messages differ by engine, not the event
            if want != got:
                stopped = [x for x in (want, got) if x is not None and x.startswith(STOPPED)]
                if stopped or want in (None, "end") or got in (None, "end"):
                    what = "<stopped at run time>" if stopped else "<trace length>"
                    return Difference(target, subject_label(s), step, what, str(want), str(got))
                w, g = want.split(), got.split()
                k = next(i for i in range(max(len(w), len(g))) if w[i : i + 1] != g[i : i + 1])
                t = types[k] if k < len(types) else None
                name = names[k] if k < len(names) else "?"
                return Difference(
                    target,
                    subject_label(s),
                    step,
                    name,
                    _decoded(w[k] if k < len(w) else "?", t),
                    _decoded(g[k] if k < len(g) else "?", t),
                )
            if want == STOPPED:
                next(e, None), next(a, None)  # both "end"
                break
            if want == "end":
                break
            step += 1
    return None


def stops(chosen, trace_: Trace) -> list[str]:
    """The run-time failures of a trace: subject, step and message."""
    found, k, step = [], 0, 0
    for line in trace_:
        if line == "end":
            k, step = k + 1, 0
        elif line.startswith(STOPPED):
            found.append(
                f"{subject_label(chosen[k])} stopped in step {step + 1}: {line[len(STOPPED) + 1 :]}"
            )
        else:
            step += 1
    return found


# --- the command --------------------------------------------------------------------------------
def run(
    module: nodes.Module,
    targets: tuple[str, ...],
    steps: int,
    report: Callable[[str], None] = print,
    seed: int = 0,
) -> int:
    """Run and report; `seed` changes every subject's input stream (0: the harness's own seeds,
    those of the test suite)."""
    chosen = reseeded(harness.subjects(module), seed)
    if not chosen:
        report(f"b2b: module {module.name} has no component to drive (no LOOP and no PROC)")
        return 0
    labels = ", ".join(subject_label(s) for s in chosen)
    report(
        f"b2b: module {module.name}: {len(chosen)} subject(s) ({labels}), {steps} steps each "
        f"({int(steps * harness.CALM_FRACTION)} moderate, then adversarial: huge and tiny "
        "exponents, zeros, infinities, NaNs); every OUTPUT and STATE compared bit for bit after "
        f"every step, NaNs by class; reference: {targets[0]}; seed {seed}"
    )
    runs: list[TargetRun] = []
    reference: Trace | None = None
    failed = False
    with tempfile.TemporaryDirectory(prefix="aerolang-b2b-") as tmp:
        for target in targets:
            started = time.perf_counter()
            try:
                lines = trace(target, module, chosen, steps, Path(tmp))
            except TargetUnavailable as why:
                report(f"  {target:7s} cannot run here: {why}")
                return 2
            except Exception as err:  # the generated code or a build failed: a finding, reported
                report(f"  {target:7s} FAILED: {type(err).__name__}: {err}")
                failed = True
                continue
            seconds = time.perf_counter() - started
            if reference is None:
                reference = lines
                report(f"  {target:7s} reference ({seconds:.2f} s)")
                for stop in stops(chosen, lines):
                    report(
                        f"          {stop} (a run-time error the language defines: every target "
                        "must agree up to it and, where it can tell, stop there too)"
                    )
                continue
            diff = first_difference(target, chosen, reference, lines)
            runs.append(TargetRun(target, seconds, diff))
            if diff is None:
                report(f"  {target:7s} bit-identical to {targets[0]} ({seconds:.2f} s)")
            else:
                failed = True
                report(
                    f"  {target:7s} DIFFERS from {targets[0]}: {diff.subject} after step "
                    f"{diff.step + 1}, {diff.value}: {targets[0]} {diff.expected}, "
                    f"{target} {diff.actual}"
                )
    report("b2b: " + ("DIFFERENCES FOUND" if failed else f"all {len(targets)} targets agree"))
    return 1 if failed else 0


def parse_targets(text: str) -> tuple[str, ...]:
    chosen = tuple(t.strip() for t in text.split(",") if t.strip())
    unknown = [t for t in chosen if t not in TARGETS]
    if unknown or not chosen:
        raise argparse.ArgumentTypeError(
            f"unknown target {', '.join(unknown) or '(none)'}; choose from {','.join(TARGETS)}"
        )
    if len(set(chosen)) != len(chosen):
        raise argparse.ArgumentTypeError("a target is named twice")
    return chosen


def main(argv: list[str]) -> int:
    from aerolang.compiler import compile_source, run_with_deep_stack
    from aerolang.diagnostics import render_text

    p = argparse.ArgumentParser(
        prog="aerolangc b2b",
        description="Back-to-back: drive every component with the same random and adversarial "
        "inputs in each target and require bit-identical OUTPUTs and STATEs after every step.",
    )
    p.add_argument("file", help="the .aero source file")
    p.add_argument("--steps", type=int, default=10_000, help="steps per subject (default 10000)")
    p.add_argument(
        "--seed",
        type=int,
        default=0,
        help="another stream of inputs (default 0: the test suite's); a run is reproducible",
    )
    p.add_argument(
        "--targets",
        type=parse_targets,
        default=DEFAULT_TARGETS,
        help=f"comma-separated, the first is the reference: {','.join(TARGETS)} "
        f"(default {','.join(DEFAULT_TARGETS)})",
    )
    args = p.parse_args(argv)
    if args.steps < 1:
        p.error("--steps must be at least 1")
    try:
        data = Path(args.file).read_bytes()
    except OSError as err:
        print(f"aerolangc b2b: cannot read {args.file}: {err.strerror}", file=sys.stderr)
        return 2
    needs_c = any(t not in ("interp", "py") for t in args.targets)
    result = compile_source(data, args.file, "c" if needs_c else "py")
    errors = [d for d in result.diagnostics.sorted() if d.severity == "error"]
    if errors:
        for d in errors:
            print(render_text(d, result.source), file=sys.stderr)
        return 1
    return run_with_deep_stack(run, result.module, args.targets, args.steps, print, args.seed)
