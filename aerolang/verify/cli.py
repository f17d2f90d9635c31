"""`aerolangc verify FILE ...`, `aerolangc replay FILE VECTOR` and `--emit smt2` (section 11).

Exit status of verify: 0 every clause proved, 1 a violation (or an error in the program), 4 nothing
violated but something undecided; 2 bad command-line use, as everywhere.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

from aerolang.compiler import compile_source, run_with_deep_stack
from aerolang.diagnostics import Diagnostic, note, render_json, render_text
from aerolang.verify import run
from aerolang.verify.solvers import SOLVERS

DEFAULT_TIMEOUT = 600.0
# Measured (docs/verification.md): Bitwuzla decides the FloatingPoint queries fastest here.
DEFAULT_SOLVER = "bitwuzla"


def verify_main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(
        prog="aerolangc verify",
        description="Prove the contract clauses of each component with LOOPs (LANGUAGE.md section 11).",
    )
    p.add_argument("file")
    p.add_argument("--component", metavar="NAME", help="only this component")
    p.add_argument("--proc", metavar="COMP.PROC", help="prove one PROC on its own")
    p.add_argument(
        "--timeout",
        type=float,
        default=DEFAULT_TIMEOUT,
        metavar="S",
        help="limit for the whole run (default 600 s)",
    )
    p.add_argument(
        "--counterexamples", metavar="DIR", help="write each counterexample as a JSON test vector"
    )
    p.add_argument("--solver", choices=SOLVERS, default=DEFAULT_SOLVER)
    p.add_argument("--diagnostics", choices=("text", "json"), default="text")
    args = p.parse_args(argv)
    if not args.timeout > 0 or not math.isfinite(args.timeout):
        p.error("--timeout must be a positive number of seconds")
    try:
        data = Path(args.file).read_bytes()
    except OSError as err:
        print(f"aerolangc: cannot read {args.file}: {err.strerror}", file=sys.stderr)
        return 2
    result = compile_source(data, args.file)
    if not result.ok:
        _print(result.diagnostics.sorted(), result.source, args.diagnostics)
        return 1
    module = result.module
    names = {c.name for c in module.components}
    if args.component is not None and args.component not in names:
        p.error(
            f"--component {args.component}: the module has no such component ({', '.join(sorted(names))})"
        )
    limits = run.make_limits(args.timeout, args.solver)
    if args.proc is not None:
        comp_name, _, proc_name = args.proc.partition(".")
        comp = next((c for c in module.components if c.name == comp_name), None)
        if comp is None or not any(q.name == proc_name for q in comp.procs):
            p.error(f"--proc {args.proc}: no such PROC (write Component.proc)")
        outcomes = [run.verify_proc(module, comp, proc_name, limits)]
    else:
        subjects = run.subjects(module, args.component)
        if not subjects:
            print(f"{args.file}: no component with LOOPs to verify", file=sys.stderr)
            return 0
        outcomes = []
        for comp, instance, params in subjects:
            outcomes.append(
                run_with_deep_stack(
                    run.verify_component,
                    module,
                    comp,
                    instance,
                    params,
                    limits,
                    run.replayer(module),
                )
            )
    diags: list[Diagnostic] = []
    written = []
    for outcome in outcomes:
        diags += run.diagnostics(outcome)
        if args.counterexamples:
            for k, v in enumerate(
                x for x in outcome.verdicts if x.status == "violated" and x.inputs is not None
            ):
                written.append(
                    run.write_vector(
                        Path(args.counterexamples), run.vector(module, outcome, v), k + 1
                    )
                )
    _print(diags, result.source, args.diagnostics, outcomes)
    for path in written:
        print(f"wrote {path}", file=sys.stderr)
    if any(d.code == "E0501" for d in diags):
        return 1
    if any(d.code == "W0501" for d in diags):
        return 4
    return 0


def _print(diags, source, fmt: str, outcomes=()) -> None:
    if fmt == "json":
        print(render_json(diags, source))
        return
    for d in diags:
        if d.severity == "note":
            print(f"{source.path}:{d.span.line}:{d.span.col}: {d.message}")
        else:
            print(render_text(d, source), file=sys.stdout)
    for o in outcomes:
        lemma = (
            f"; inferred invariants: {', '.join(o.lemmas)} ({o.lemma_seconds:.2f} s)"
            if o.lemmas
            else ""
        )
        print(f"{o.component}: {len(o.verdicts)} obligation{'s' * (len(o.verdicts) != 1)}{lemma}")


def replay_main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(
        prog="aerolangc replay",
        description="Replay a counterexample vector through the interpreter, Python --exact and C.",
    )
    p.add_argument("file")
    p.add_argument("vector")
    args = p.parse_args(argv)
    try:
        data = Path(args.file).read_bytes()
        vec = json.loads(Path(args.vector).read_text(encoding="utf-8"))
    except OSError as err:
        print(f"aerolangc: cannot read: {err}", file=sys.stderr)
        return 2
    except json.JSONDecodeError as err:
        print(f"aerolangc: {args.vector} is not JSON: {err}", file=sys.stderr)
        return 2
    result = compile_source(data, args.file)
    if not result.ok:
        _print(result.diagnostics.sorted(), result.source, "text")
        return 1
    try:
        component, params, steps, clause_id = run.read_vector(result.module, vec)
    except ValueError as err:
        print(f"aerolangc: {args.vector}: {err}", file=sys.stderr)
        return 2
    from aerolang.verify import replay

    ok, failures, sentence = replay.replay(result.module, component, params, steps, clause_id)
    _, states = replay.run_reference(result.module, component, params, steps)
    for k, inputs in enumerate(steps):
        shown = ", ".join(f"{n} = {run.show(v)}" for n, v in inputs.items())
        print(f"step {k + 1}: {shown or '(no INPUTs)'}")
        state = states[k] if k < len(states) else None
        if state is not None:
            print("  " + ", ".join(f"{n} = {run.show(v)}" for n, v in state.items()))
        for f in failures:
            if f.step == k + 1:
                print(f"  fails: {f.message}")
    print(sentence)
    return 0 if ok else 1


def emit_smt2(module, out) -> None:
    """Every verification condition, each a script of its own separated by (reset): unsat means
    the obligation holds (for the base case: in the first step; for the step case: is preserved
    by one step from any state meeting the INVARIANTs)."""
    from aerolang.verify.vcs import conditions

    started = time.perf_counter()
    for title, text in conditions(module):
        out.write(f"; {title}\n{text}(reset)\n")
    out.write(f"; generated in {time.perf_counter() - started:.2f} s\n")


__all__ = ["emit_smt2", "note", "replay_main", "verify_main"]
