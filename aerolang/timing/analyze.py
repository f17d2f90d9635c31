"""`aerolangc analyze`: the worst-case timing and stack of every LOOP on a Cortex-M core, from
the code that runs (docs/timing.md).

The generated C and the runtime are compiled with the project's flags for the core (the same
as `aerolangc --target c` users build with: arm-none-eabi-gcc -O2, ISO C99, no FMA
contraction) plus `-g` for the line table, and linked with libgcc and newlib into one image
with a small main that references every step function. Each `_step_<loop>` and `_step` is
then bounded from its disassembly (aerolang.timing.paths), loop bounds from the IR and the
shipped annotations (aerolang.timing.loops), and the schedule read both ways
(aerolang.timing.schedule).
"""

from __future__ import annotations

import re
import subprocess
import tempfile
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from aerolang.backends.c import emit
from aerolang.backends.c import symbols as c_symbols
from aerolang.ir import nodes
from aerolang.source import Span
from aerolang.timing import costs, disasm, library, loops, paths, schedule
from aerolang.toolchain import cortexm

CPUS = {"cortex-m3": "cortex-m3", "cortex-m4f": "cortex-m4", "cortex-m7": "cortex-m7"}
OPT = "-O2"
_CLOCK = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*(hz|khz|mhz|ghz)?\s*$", re.IGNORECASE)
_SCALE = {"hz": 1, "khz": 10**3, "mhz": 10**6, "ghz": 10**9}


class ClockError(ValueError):
    pass


def parse_clock(text: str) -> Fraction:
    """`168MHz`, `480 MHz`, `16000000`, `32.768kHz` -> Hz (exact)."""
    m = _CLOCK.match(text)
    if m is None:
        raise ClockError(
            f"bad clock {text!r}: expected a frequency such as 168MHz, 480MHz or 16000000Hz"
        )
    hz = Fraction(m.group(1)) * _SCALE[(m.group(2) or "hz").lower()]
    if hz <= 0:
        raise ClockError(f"bad clock {text!r}: the frequency must be positive")
    return hz


class BuildError(RuntimeError):
    """The generated C does not build for the core (the cross compiler's message)."""


@dataclass(frozen=True, slots=True)
class Refused:
    """E0511: where in the .aero file, what, and where in the machine code."""

    span: Span
    message: str
    detail: str


@dataclass(frozen=True, slots=True)
class LoopTiming:
    name: str
    span: Span
    period_s: Fraction
    every: int
    function: str
    bound: paths.FunctionBound


@dataclass(frozen=True, slots=True)
class ComponentTiming:
    name: str
    span: Span
    base_tick_s: Fraction
    loops: tuple[LoopTiming, ...]
    step: paths.FunctionBound
    dispatch: paths.FunctionBound  # step() with its calls to the loops counted as nothing
    step_function: str


@dataclass(slots=True)
class ModuleTiming:
    cpu: str
    clock_hz: Fraction
    wait_states: int
    model: costs.CostModel
    components: list[ComponentTiming] = field(default_factory=list)
    refused: list[Refused] = field(default_factory=list)
    elf: Path | None = None
    work: Path | None = None

    @property
    def assumptions(self) -> list[str]:
        found: set[str] = set()
        for c in self.components:
            found |= c.step.assumptions
            for lp in c.loops:
                found |= lp.bound.assumptions
        return sorted(found)


def _main_c(module: nodes.Module, syms: c_symbols.ModuleSymbols) -> str:
    lines = [f'#include "{syms.header}"', "", "int main(void);", ""]
    calls = []
    for comp in module.components:
        if not comp.loops:
            continue
        cs = syms.components[comp.name]
        obj = f"obj_{comp.name}"
        lines.append(f"static {cs.c_type} {obj};")
        calls.append(f"    {cs.init}(&{obj});")
        calls += [f"    {cs.loops[lp.name]}(&{obj});" for lp in comp.loops]
        calls.append(f"    {cs.step}(&{obj});")
    lines += ["", "int main(void)", "{", *calls, "    return 0;", "}", ""]
    return "\n".join(lines)


def gcc_version() -> str:
    done = subprocess.run(
        [disasm.tool("arm-none-eabi-gcc"), "--version"], capture_output=True, text=True, check=False
    )
    return done.stdout.splitlines()[0] if done.stdout else ""


def build(module: nodes.Module, cpu: str, work: Path, main_c: str | None = None) -> Path:
    """Generate the C, compile and link it for `cpu` (a CPUS key); returns the ELF."""
    syms = c_symbols.build(module)
    src = work / "c"
    emit.emit_module(module, src)
    main = src / "aero_timing_main.c"
    main.write_text(main_c if main_c is not None else _main_c(module, syms))
    try:
        return cortexm.build_elf(
            [main, src / f"{module.name}.c", src / "aero_math.c"],
            [src],
            work / CPUS[cpu],
            cpu=CPUS[cpu],
            opt=OPT,
            extra_cflags=("-g",),
        )
    except cortexm.CortexMError as err:
        raise BuildError(str(err)) from None


def analyze_module(
    module: nodes.Module,
    cpu: str,
    clock_hz: Fraction,
    wait_states: int = 0,
    work: Path | None = None,
    main_c: str | None = None,
) -> ModuleTiming:
    model = costs.CostModel(CPUS[cpu], wait_states if cpu != "cortex-m7" else 0)
    result = ModuleTiming(cpu, clock_hz, model.wait_states, model)
    tmp = None
    if work is None:
        tmp = tempfile.TemporaryDirectory(prefix="aero-timing-")
        work = Path(tmp.name)
    try:
        elf = build(module, cpu, work, main_c)
        result.elf, result.work = elf, work
        image = disasm.read_image(elf)
        c_file = f"{module.name}.c"
        bounds = loops.LoopBounds(
            c_file,
            loops.generated_loops(module, (work / "c" / c_file).read_text()),
            loops.runtime_lines((work / "c" / library.RUNTIME_FILE).read_text()),
            library.GCC_VERSION in gcc_version(),
        )
        syms = c_symbols.build(module)
        analysis = paths.Analysis(image, model, bounds)
        for comp in module.components:
            if not comp.loops:
                continue
            cs = syms.components[comp.name]
            timed: list[LoopTiming] = []
            failed = False
            for lp in comp.loops:
                fn = cs.loops[lp.name]
                try:
                    fb = analysis.function(fn)
                except loops.Refusal as err:
                    result.refused.append(
                        Refused(
                            err.span or lp.span,
                            f"LOOP {lp.name} cannot be bounded: {err.message}",
                            err.detail,
                        )
                    )
                    failed = True
                    continue
                except paths.Unbounded as err:
                    result.refused.append(
                        Refused(lp.span, f"LOOP {lp.name} cannot be bounded", str(err))
                    )
                    failed = True
                    continue
                timed.append(LoopTiming(lp.name, lp.span, lp.period_seconds, lp.every, fn, fb))
            if failed:
                continue
            loop_fns = {cs.loops[lp.name] for lp in comp.loops}
            try:
                step = analysis.function(cs.step)
                nothing = {
                    f: paths.FunctionBound(f, 0, 0, 0, frozenset(), frozenset(), 0)
                    for f in loop_fns
                }
                dispatch = paths.Analysis(image, model, bounds, overrides=nothing).function(cs.step)
            except (loops.Refusal, paths.Unbounded) as err:
                result.refused.append(
                    Refused(comp.span, f"{comp.name}: step() cannot be bounded", str(err))
                )
                continue
            result.components.append(
                ComponentTiming(
                    comp.name,
                    comp.span,
                    comp.base_tick_seconds or Fraction(0),
                    tuple(timed),
                    step,
                    dispatch,
                    cs.step,
                )
            )
    finally:
        if tmp is not None:
            result.work = None
            tmp.cleanup()
    return result


# --- the figures of one component ------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class LoopFigures:
    timing: LoopTiming
    wcet_s: Fraction
    utilisation: Fraction
    response_cycles: Fraction | None  # RMS response time; None: misses its period


@dataclass(frozen=True, slots=True)
class ComponentFigures:
    timing: ComponentTiming
    base_tick_cycles: Fraction
    loops: tuple[LoopFigures, ...]
    utilisation: Fraction
    liu_layland: float
    ticks: tuple[schedule.Tick, ...]
    hyperperiod: int
    busiest: schedule.Tick
    executive_ok: bool
    rms_ok: bool


def figures(comp: ComponentTiming, clock_hz: Fraction) -> ComponentFigures:
    tasks = [schedule.Task(lp.name, lp.period_s * clock_hz, lp.bound.cycles) for lp in comp.loops]
    order = schedule.rate_monotonic(tasks)
    rts = dict(zip([t.name for t in order], schedule.response_times(order), strict=True))
    figs = tuple(
        LoopFigures(
            lp,
            Fraction(lp.bound.cycles) / clock_hz,
            Fraction(lp.bound.cycles) / (lp.period_s * clock_hz),
            rts[lp.name],
        )
        for lp in comp.loops
    )
    every = [(lp.name, lp.every, lp.bound.cycles) for lp in comp.loops]
    ticks = schedule.executive(every, comp.dispatch.cycles, comp.step.cycles)
    busiest = max(ticks, key=lambda t: (t.cycles, -t.tick))
    base = comp.base_tick_s * clock_hz
    return ComponentFigures(
        comp,
        base,
        figs,
        schedule.utilisation(tasks),
        schedule.liu_layland_bound(len(tasks)),
        tuple(ticks),
        schedule.hyperperiod(every),
        busiest,
        busiest.cycles <= base,
        all(f.response_cycles is not None for f in figs),
    )
