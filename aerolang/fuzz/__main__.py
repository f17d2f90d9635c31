"""`python -m aerolang.fuzz [--long]` (`make fuzz`): a robustness campaign.

1. random well-typed programs through every engine (interpreter, Python --exact, C -O0/-O2),
   each mismatch shrunk and saved as a regression program;
2. mutation mode: one injected unit error per mutant, the right E01xx code at the right line;
3. front-end fuzzing: random bytes, token soup and mutated programs through `aerolangc check`,
   plus 1 MB inputs;
4. interval soundness: random I32 programs whose every value the interpreter computes must lie in
   the interval the bounds proof gives it (intervals.py);
5. text injection: every byte and hostile Unicode in every place text reaches generated code,
   then random strings of them (injection.py).
The figures are printed and, with --report, written as JSON.
"""

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from aerolang.fuzz.differential import ENGINES, run_program
from aerolang.fuzz.generate import generate
from aerolang.fuzz.mutate import check_mutants
from aerolang.fuzz.shrink import save_regression, shrink

ROOT = Path(__file__).resolve().parents[2]


def _one_program(job):
    seed, steps, engines, size = job
    source = generate(seed, size=size)
    outcome = run_program(source, seed, steps=steps, engines=engines)
    return seed, source, outcome


def programs_phase(args) -> dict:
    seeds = range(args.seed, args.seed + args.programs)
    c_every = max(1, args.programs // max(1, args.c_programs)) if args.c_programs else 0
    jobs = []
    for k, seed in enumerate(seeds):
        engines = tuple(
            e for e in args.engines if not e.startswith("c-") or (c_every and k % c_every == 0)
        )
        jobs.append((seed, args.steps, engines, args.size))
    figures = {
        "programs": 0,
        "rejected": 0,
        "mismatching": 0,
        "steps": args.steps,
        "engine_runs": {},
        "skipped": set(),
        "findings": [],
    }
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for seed, source, outcome in pool.map(_one_program, jobs, chunksize=4):
            figures["programs"] += 1
            figures["skipped"].update(outcome.skipped)
            for e in outcome.engines:
                figures["engine_runs"][e] = figures["engine_runs"].get(e, 0) + 1
            if not outcome.compiled:
                figures["rejected"] += 1
                figures["findings"].append(
                    f"seed {seed}: generated program rejected: {outcome.rejected[:300]}"
                )
                print(f"REJECTED seed {seed}: {outcome.rejected[:300]}", flush=True)
                continue
            if outcome.mismatches:
                figures["mismatching"] += 1
                first = outcome.mismatches[0]
                print(f"MISMATCH seed {seed}: {first.describe()[:300]}", flush=True)
                saved = _shrink_and_save(seed, source, first.engine, args)
                figures["findings"].append(f"seed {seed}: {first.describe()[:300]} -> {saved}")
    figures["skipped"] = sorted(figures["skipped"])
    return figures


def _shrink_and_save(seed: int, source: str, engine: str, args) -> str:
    def still_fails(text: str) -> bool:
        o = run_program(text, seed, steps=args.steps, engines=(engine,))
        return o.compiled and any(m.engine == engine for m in o.mismatches)

    small = shrink(source, still_fails, max_attempts=args.shrink_attempts)
    outcome = run_program(small, seed, steps=args.steps, engines=(engine,))
    what = outcome.mismatches[0].describe() if outcome.mismatches else "mismatch"
    path = save_regression(
        small,
        Path(args.save),
        f"fz{seed}_{engine.replace('-', '')}",
        f"xfail: {what}\nfound by `python -m aerolang.fuzz`, seed {seed}, shrunk from "
        f"{len(source.splitlines())} to {len(small.splitlines())} lines",
    )
    return str(path)


def mutation_phase(args) -> dict:
    figures = {"programs": 0, "mutants": 0, "wrong": 0, "by_kind": {}, "findings": []}
    seeds = range(args.seed, args.seed + args.mutation_programs)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        checked = list(pool.map(check_mutants, seeds, [args.size] * len(seeds), chunksize=4))
    for seed, (compiled, results) in zip(seeds, checked):
        figures["programs"] += 1
        if not compiled:
            figures["findings"].append(f"seed {seed}: unmutated program rejected")
            continue
        for r in results:
            figures["mutants"] += 1
            kind = figures["by_kind"].setdefault(r.mutation.kind, [0, 0])
            kind[0] += 1
            if not r.ok:
                kind[1] += 1
                figures["wrong"] += 1
                figures["findings"].append(r.describe())
                print(f"MUTANT {r.describe()}", flush=True)
    return figures


def frontend_phase(args) -> dict:
    from aerolang.fuzz.frontend import Checker, big_inputs, campaign

    checker = Checker(time_limit=5.0)
    try:
        n, problems = campaign(args.inputs, args.seed, checker, ROOT)
        big = {}
        inputs = {f"1 MB of {shape}": data for shape, data in big_inputs(1 << 20).items()}
        inputs["1 MB of comments"] = b"MODULE t\n" + (b"#" * 99 + b"\n") * 10500
        for label, data in inputs.items():
            verdict = checker.check(data)
            big[label] = {
                "exit": verdict.exit_code,
                "seconds": round(verdict.seconds, 2),
                "problem": verdict.problem(5.0),
            }
    finally:
        checker.close()
    for data, problem in problems[:20]:
        print(f"FRONTEND {problem[:200]} on {data[:120]!r}", flush=True)
    return {
        "inputs": n,
        "problems": len(problems),
        "examples": [f"{p[:200]} on {d[:120]!r}" for d, p in problems[:20]],
        "big_inputs": big,
    }


def intervals_phase(args) -> dict:
    from aerolang.fuzz.intervals import campaign

    figures = campaign(args.seed, args.interval_programs)
    for v in figures["violations"][:20]:
        print(f"INTERVAL {v[:300]}", flush=True)
    return figures


def injection_phase(args) -> dict:
    from aerolang.fuzz.injection import campaign

    figures = campaign(args.injection_strings, args.seed)
    for failure in figures.failures[:20]:
        print(f"INJECTION {failure[:300]}", flush=True)
    return {"cases": figures.cases, "refused": figures.refused, "failures": figures.failures}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m aerolang.fuzz",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--long", action="store_true", help="a long campaign (make fuzz)")
    p.add_argument("--seed", type=int, default=0, help="first seed")
    p.add_argument("--programs", type=int, help="random programs to run differentially")
    p.add_argument("--c-programs", type=int, help="how many of them also run in C (-O0 and -O2)")
    p.add_argument("--steps", type=int, help="steps per program")
    p.add_argument("--size", type=int, default=1, help="program size (0 small, 1 normal, 2 large)")
    p.add_argument("--mutation-programs", type=int, help="programs to mutate")
    p.add_argument("--inputs", type=int, help="front-end fuzz inputs")
    p.add_argument("--interval-programs", type=int, help="programs for the interval campaign")
    p.add_argument("--injection-strings", type=int, help="random strings for the injection one")
    p.add_argument("--engines", nargs="+", default=list(ENGINES), choices=ENGINES)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--shrink-attempts", type=int, default=400)
    p.add_argument(
        "--save", default="build/fuzz-findings", help="directory for shrunk mismatching programs"
    )
    p.add_argument("--report", help="write the figures as JSON here")
    args = p.parse_args(argv)
    defaults = {
        "programs": (600, 150),
        "c_programs": (100, 15),
        "steps": (100, 40),
        "mutation_programs": (200, 40),
        "inputs": (10000, 1500),
        "interval_programs": (5000, 300),
        "injection_strings": (3000, 200),
    }
    for name, (long_value, short_value) in defaults.items():
        if getattr(args, name) is None:
            setattr(args, name, long_value if args.long else short_value)
    start = time.time()
    report = {"seed": args.seed}
    report["differential"] = programs_phase(args)
    report["mutation"] = mutation_phase(args)
    report["frontend"] = frontend_phase(args)
    report["intervals"] = intervals_phase(args)
    report["injection"] = injection_phase(args)
    report["seconds"] = round(time.time() - start)
    d, m, f = report["differential"], report["mutation"], report["frontend"]
    print(
        f"\nprograms: {d['programs']} generated, {d['rejected']} rejected by the compiler, {d['mismatching']} "
        f"mismatching; engine runs {d['engine_runs']}; {d['steps']} steps each"
    )
    if d["skipped"]:
        print(f"skipped engines: {d['skipped']}")
    print(
        f"mutation: {m['mutants']} mutants of {m['programs']} programs, {m['wrong']} wrong diagnostics; {m['by_kind']}"
    )
    print(f"front end: {f['inputs']} inputs, {f['problems']} problems; 1 MB: {f['big_inputs']}")
    iv, inj = report["intervals"], report["injection"]
    print(
        f"intervals: {iv['programs']} programs, {iv['values_checked']} values checked, "
        f"{len(iv['violations'])} outside their interval"
    )
    print(
        f"injection: {inj['cases']} cases, {inj['refused']} refused, {len(inj['failures'])} failures"
    )
    print(f"{report['seconds']} s")
    if args.report:
        Path(args.report).write_text(json.dumps(report, indent=2) + "\n")
    bad = d["rejected"] + d["mismatching"] + m["wrong"] + f["problems"]
    bad += iv["rejected"] + len(iv["violations"]) + len(inj["failures"])
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
