"""`aerolangc analyze FILE --cpu CPU --clock FREQ`: worst-case timing, stack and both readings of
the schedule (docs/timing.md). Exit status: 0 every loop meets its deadline, 1 the program has
errors, a loop cannot be bounded (E0511) or the schedule fails (E0510), 2 bad command line."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from fractions import Fraction
from pathlib import Path

from aerolang.compiler import compile_source, run_with_deep_stack
from aerolang.diagnostics import Diagnostic, Diagnostics, help_, note, render_json, render_text
from aerolang.timing import analyze

RMS_WARNING = (
    "reading (b) runs each `_step_<loop>` as its own preemptive task: the loops then share "
    "STATE without the tick order of the generated step(), so the proofs of `aerolangc verify` "
    "do not carry over"
)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="aerolangc analyze",
        description="Worst-case execution time, stack and schedulability of every LOOP on a Cortex-M core.",
    )
    p.add_argument("file", help="the .aero source file")
    p.add_argument("--cpu", required=True, choices=tuple(analyze.CPUS), help="the target core")
    p.add_argument("--clock", required=True, metavar="FREQ", help="core clock, such as 168MHz")
    p.add_argument(
        "--wait-states", type=int, default=0, metavar="N",
        help="flash wait states (Cortex-M3/M4F; default 0; no accelerator credit)",
    )  # fmt: skip
    p.add_argument("--json", action="store_true", help="print every figure as JSON")
    p.add_argument(
        "--schedule", choices=("executive", "rms"), default="executive",
        help="the reading that decides E0510: the generated executive (default) or one RMS task per LOOP",
    )  # fmt: skip
    p.add_argument(
        "--measure",
        action="store_true",
        help="also run each loop under QEMU and report the largest instruction count",
    )
    p.add_argument("--plot", metavar="PNG", help="write a Gantt chart of the hyperperiod")
    p.add_argument(
        "--diagnostics", choices=("text", "json"), default="text", help="diagnostic format"
    )
    return p


def main(argv: list[str]) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        clock = analyze.parse_clock(args.clock)
    except analyze.ClockError as err:
        parser.error(f"--clock: {err}")
    if args.wait_states < 0:
        parser.error("--wait-states: must be 0 or more")
    if args.cpu == "cortex-m7" and args.wait_states:
        parser.error(
            "--wait-states: the Cortex-M7 model places code and data in TCM (no wait states)"
        )
    try:
        data = Path(args.file).read_bytes()
    except OSError as err:
        print(f"aerolangc: cannot read {args.file}: {err.strerror}", file=sys.stderr)
        return 2
    return run_with_deep_stack(_run, args, data, clock)


def _fmt_time(seconds: Fraction | float) -> str:
    s = float(seconds)
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if abs(s) >= scale or unit == "ns":
            return f"{s / scale:.4g} {unit}"
    return f"{s} s"


def _fmt_hz(hz: Fraction) -> str:
    for unit, scale in (("GHz", 10**9), ("MHz", 10**6), ("kHz", 10**3)):
        if hz >= scale:
            return f"{float(hz / scale):g} {unit}"
    return f"{float(hz):g} Hz"


def _run(args, data: bytes, clock: Fraction) -> int:
    result = compile_source(data, args.file, "c")
    diags = result.diagnostics
    if not result.ok:
        _emit(diags, result, args.diagnostics)
        return 1
    module = result.module
    assert module is not None  # no errors
    if not any(c.loops for c in module.components):
        print(f"{args.file}: no component with a LOOP: nothing to analyze", file=sys.stderr)
        return 0
    with tempfile.TemporaryDirectory(prefix="aero-analyze-") as tmp:
        work = Path(tmp)
        main_c = None
        if args.measure:
            from aerolang.timing import measure

            main_c = measure.main_c(module)
        try:
            timing = analyze.analyze_module(module, args.cpu, clock, args.wait_states, work, main_c)
        except analyze.BuildError as err:
            print(
                f"{args.file}: error: the generated C does not build for {args.cpu}:\n{err}",
                file=sys.stderr,
            )
            return 1
        for r in timing.refused:
            diags.error(
                "E0511",
                f"timing: {r.message}",
                r.span,
                note(r.detail),
                help_(
                    "give the loop constant bounds (a FOR over constants), or keep the routine out of the LOOP"
                ),
            )
        measured: dict[tuple[str, str], int] = {}
        if args.measure and not timing.refused:
            from aerolang.timing import disasm, measure

            assert timing.elf is not None  # built, nothing refused
            image = disasm.read_image(timing.elf)
            for comp in timing.components:
                for lp in comp.loops:
                    try:
                        measured[(comp.name, lp.name)] = measure.measure(
                            timing.elf, image, lp.function, work
                        ).most
                    except measure.MeasureError as err:
                        print(f"{args.file}: error: --measure: {err}", file=sys.stderr)
                        return 1
        figs = [analyze.figures(c, clock) for c in timing.components]
        for f in figs:
            _judge(f, args, diags, clock)
        if args.plot and figs:
            from aerolang.timing import plot

            try:
                plot.gantt(figs, timing, Path(args.plot))
            except OSError as err:
                print(
                    f"aerolangc: cannot write {args.plot}: {err.strerror or err}", file=sys.stderr
                )
                return 2
    if args.json:
        print(json.dumps(_json(timing, figs, measured, args), indent=2))
    elif figs:
        _text(timing, figs, measured, args)
    _emit(diags, result, args.diagnostics)
    return 1 if diags.has_errors else 0


def _judge(f: analyze.ComponentFigures, args, diags: Diagnostics, clock: Fraction) -> None:
    c = f.timing
    base_s = c.base_tick_s
    busy_s = Fraction(f.busiest.cycles) / clock
    if args.schedule == "executive" and not f.executive_ok:
        diags.error(
            "E0510",
            f"timing: {c.name}.step() overloads the processor: at tick {f.busiest.tick} it runs "
            f"{', '.join(f.busiest.loops)} for up to {f.busiest.cycles} cycles ({_fmt_time(busy_s)}), "
            f"more than the base tick of {_fmt_time(base_s)} ({float(f.base_tick_cycles):g} cycles at {_fmt_hz(clock)})",
            c.span,
            note(f"load {float(busy_s / base_s):.1%} of the base tick on {args.cpu}"),
            help_(
                "lengthen the loop periods, move work to a slower loop, or choose a faster core or clock"
            ),
        )
    if args.schedule == "rms" and not f.rms_ok:
        for lf in f.loops:
            if lf.response_cycles is None:
                diags.error(
                    "E0510",
                    f"timing: LOOP {lf.timing.name} misses its deadline under rate-monotonic scheduling: "
                    f"its response time exceeds its period of {_fmt_time(lf.timing.period_s)}",
                    lf.timing.span,
                    note(
                        f"utilisation {float(f.utilisation):.1%}, Liu-Layland bound {f.liu_layland:.1%}"
                    ),
                    note(RMS_WARNING),
                )


def _emit(diags: Diagnostics, result, fmt: str) -> None:
    items: list[Diagnostic] = diags.sorted()
    if fmt == "json":
        if items:
            print(render_json(items, result.source), file=sys.stderr)
        return
    for d in items:
        print(render_text(d, result.source), file=sys.stderr)


def _loop_json(lf: analyze.LoopFigures, clock: Fraction, measured: dict, comp: str) -> dict:
    b = lf.timing.bound
    out = {
        "name": lf.timing.name,
        "period_s": float(lf.timing.period_s),
        "wcet_cycles": b.cycles,
        "wcet_instructions": b.instructions,
        "wcet_s": float(lf.wcet_s),
        "stack_bytes": b.stack,
        "response_time_s": None
        if lf.response_cycles is None
        else float(lf.response_cycles / clock),
        "utilisation": float(lf.utilisation),
    }
    if (comp, lf.timing.name) in measured:
        out["measured_instructions"] = measured[(comp, lf.timing.name)]
    return out


def _json(timing: analyze.ModuleTiming, figs, measured, args) -> dict:
    comps = []
    for f in figs:
        c = f.timing
        comps.append(
            {
                "component": c.name,
                "base_tick_s": float(c.base_tick_s),
                "utilisation": float(f.utilisation),
                "liu_layland_bound": f.liu_layland,
                "schedulable": f.executive_ok if args.schedule == "executive" else f.rms_ok,
                "executive_schedulable": f.executive_ok,
                "rms_schedulable": f.rms_ok,
                "busiest_tick": {
                    "tick": f.busiest.tick,
                    "loops": list(f.busiest.loops),
                    "cycles": f.busiest.cycles,
                    "time_s": float(Fraction(f.busiest.cycles) / timing.clock_hz),
                    "load": float(Fraction(f.busiest.cycles) / f.base_tick_cycles),
                },
                "hyperperiod_ticks": f.hyperperiod,
                "step": {
                    "wcet_cycles": c.step.cycles,
                    "wcet_instructions": c.step.instructions,
                    "stack_bytes": c.step.stack,
                },
                "loops": [_loop_json(lf, timing.clock_hz, measured, c.name) for lf in f.loops],
            }
        )
    return {
        "file": args.file,
        "cpu": timing.cpu,
        "clock_hz": float(timing.clock_hz),
        "wait_states": timing.wait_states,
        "schedule": args.schedule,
        "model": timing.model.describe(),
        "assumptions": timing.assumptions,
        "rms_warning": RMS_WARNING,
        "components": comps,
    }


def _text(timing: analyze.ModuleTiming, figs, measured, args) -> None:
    out = sys.stdout
    ws = f", {timing.wait_states} flash wait state(s)" if timing.cpu != "cortex-m7" else ""
    print(f"{args.file}: {timing.cpu} at {_fmt_hz(timing.clock_hz)}{ws}", file=out)
    print("cost model:", file=out)
    for line in timing.model.describe():
        print(f"  - {line}", file=out)
    if timing.assumptions:
        print(
            "assumptions (library loops bounded by shipped annotations, docs/timing.md):", file=out
        )
        for a in timing.assumptions:
            print(f"  - {a}", file=out)
    for f in figs:
        c = f.timing
        print(file=out)
        print(
            f"component {c.name}: base tick {_fmt_time(c.base_tick_s)} = {float(f.base_tick_cycles):g} cycles, "
            f"hyperperiod {f.hyperperiod} tick(s)",
            file=out,
        )
        head = f"  {'loop':<16}{'period':>10}{'wcet cycles':>13}{'wcet insns':>12}{'wcet':>12}{'stack':>8}{'util':>9}{'R (RMS)':>12}"
        if measured:
            head += f"{'measured':>10}{'ratio':>7}"
        print(head, file=out)
        for lf in f.loops:
            b = lf.timing.bound
            r = (
                "miss"
                if lf.response_cycles is None
                else _fmt_time(lf.response_cycles / timing.clock_hz)
            )
            row = (
                f"  {lf.timing.name:<16}{_fmt_time(lf.timing.period_s):>10}{b.cycles:>13}{b.instructions:>12}"
                f"{_fmt_time(lf.wcet_s):>12}{b.stack:>6} B{float(lf.utilisation):>9.2%}{r:>12}"
            )
            got = measured.get((c.name, lf.timing.name))
            if got:
                row += f"{got:>10}{b.instructions / got:>7.2f}"
            print(row, file=out)
        busy = Fraction(f.busiest.cycles)
        verdict = "meets the base tick" if f.executive_ok else "OVERLOADS the base tick (E0510)"
        print(
            f"  (a) generated executive: busiest tick {f.busiest.tick} runs {', '.join(f.busiest.loops)}: "
            f"{f.busiest.cycles} cycles = {_fmt_time(busy / timing.clock_hz)}, "
            f"{float(busy / f.base_tick_cycles):.2%} of the base tick: {verdict}; step() stack {c.step.stack} B",
            file=out,
        )
        rms = "schedulable" if f.rms_ok else "NOT schedulable"
        ll = (
            "passes"
            if f.utilisation <= Fraction(f.liu_layland).limit_denominator(10**12)
            else "fails (not decisive)"
        )
        print(
            f"  (b) rate-monotonic, one task per LOOP: U = {float(f.utilisation):.2%}, Liu-Layland bound "
            f"{f.liu_layland:.2%} ({ll}); response-time analysis: {rms}",
            file=out,
        )
        print(f"      warning: {RMS_WARNING}", file=out)
