"""`aerolangc verify`: the case study's clauses (goal: all proved in under 60 s on the project's
2-core machine) per obligation with method and time, on Bitwuzla and on Z3; and the rate limiter
of the issue beside a hand-written Z3 encoding of the same property (the peer), as a ratio.
Writes docs/bench-verify.md."""

import time
from pathlib import Path

import z3

from aerolang.compiler import compile_source, run_with_deep_stack
from aerolang.verify import run

ROOT = Path(__file__).resolve().parents[2]
GOAL_S = 60.0
RATE_LIMITER = """MODULE rl
COMPONENT Limiter
  INPUT u: F32@m
  OUTPUT y: F32@m = 0
  REQUIRE abs(u) <= 100[m]
  INVARIANT abs(y) <= 100[m]
  ENSURE abs(y - OLD(y)) <= 0.011[m]
  ENSURE abs(y - OLD(y)) <= 0.01[m]
  LOOP l PERIOD 10[ms]
    y = y + clamp(u - y, -0.01[m], 0.01[m])
  END
END
"""


def verify(text: str, solver: str, timeout: float = 600):
    result = compile_source(text.encode(), "bench.aero")
    out = []
    wall, cpu = time.perf_counter(), time.process_time()
    for comp, inst, params in run.subjects(result.module, None):
        limits = run.make_limits(timeout, solver)
        out.append(
            run_with_deep_stack(
                run.verify_component, result.module, comp, inst, params, limits, None
            )
        )
    return out, time.perf_counter() - wall, time.process_time() - cpu


def hand_written_peer() -> tuple[float, float]:
    """The same two questions asked of Z3 directly, as one would write them by hand: BMC depth 2
    for the 0.01 limit, and 1-induction of the 0.011 limit with |y| <= 100 assumed."""
    f32, rne = z3.Float32(), z3.RNE()
    d = z3.FPVal(0.01, f32)

    def step(y, u):
        delta = z3.fpSub(rne, u, y)
        lo = z3.If(z3.fpLT(delta, z3.fpNeg(d)), z3.fpNeg(d), delta)
        return z3.fpAdd(rne, y, z3.If(z3.fpLT(d, lo), d, lo))

    def bounded(x, c):
        return z3.fpLEQ(z3.fpAbs(x), z3.FPVal(c, f32))

    start = time.perf_counter()
    s = z3.Solver()
    u1, u2 = z3.FP("u1", f32), z3.FP("u2", f32)
    y1 = step(z3.FPVal(0.0, f32), u1)
    y2 = step(y1, u2)
    s.add(bounded(u1, 100.0), bounded(u2, 100.0), z3.Not(bounded(z3.fpSub(rne, y2, y1), 0.01)))
    assert s.check() == z3.sat
    bmc = time.perf_counter() - start
    start = time.perf_counter()
    s = z3.Solver()
    y, u = z3.FP("y", f32), z3.FP("u", f32)
    s.add(
        bounded(y, 100.0), bounded(u, 100.0), z3.Not(bounded(z3.fpSub(rne, step(y, u), y), 0.011))
    )
    assert s.check() == z3.unsat
    return bmc, time.perf_counter() - start


FRAMA_C_HARNESS = """#include "__fc_builtin.h"
#include "rl.h"

/* One step from any state with |y| <= 100 and any input with |u| <= 100: the 1-induction of
   `abs(y - OLD(y)) <= 0.011` and of `abs(y) <= 100`, asked of Frama-C EVA. */
int main(void)
{
    rl_Limiter_t obj;
    obj.y = Frama_C_float_interval(-100.0f, 100.0f);
    obj.u = Frama_C_float_interval(-100.0f, 100.0f);
    float old = obj.y;
    rl_Limiter_step(&obj);
    float change = obj.y - old;
    /*@ assert rate: -0.011f <= change <= 0.011f; */
    /*@ assert bounded: -100.0f <= obj.y <= 100.0f; */
    return 0;
}
"""


def frama_c_peer() -> list[str]:
    """The same step case on the generated C under Frama-C EVA (Debian frama-c-base), if present."""
    import re
    import shutil
    import subprocess
    import tempfile

    from aerolang.backends.c.emit import emit_module

    if shutil.which("frama-c") is None:
        return ["Frama-C is not installed (Debian `frama-c-base`): no EVA comparison.", ""]
    with tempfile.TemporaryDirectory() as tmp:
        result = compile_source(RATE_LIMITER.encode(), "rl.aero", "c")
        emit_module(result.module, Path(tmp))
        (Path(tmp) / "peer.c").write_text(FRAMA_C_HARNESS)
        start = time.perf_counter()
        out = subprocess.run(
            # absolute paths: the frama-c launcher does not run the kernel in this directory
            ["frama-c", "-eva", f"-cpp-extra-args=-I{tmp}", f"{tmp}/peer.c", f"{tmp}/rl.c"],
            cwd=tmp,
            capture_output=True,
            text=True,
            timeout=600,
        )
        seconds = time.perf_counter() - start
    text = out.stdout + out.stderr
    statuses = dict(re.findall(r"assertion '(\w+)' got status (\w+)", text))
    if out.returncode != 0:
        return [f"Frama-C failed: {text.strip()[:300]}", ""]
    for name in ("rate", "bounded"):
        # EVA reports alarms only; an assertion it proves is listed in its final report
        statuses.setdefault(
            name, "valid" if re.search(rf"{name}.*[Vv]alid", text) else "not reported"
        )
    return [
        "## The same step case under Frama-C EVA (abstract interpretation of the generated C)",
        "",
        "The generated C of the rate limiter, one step from any |y| <= 100 with any |u| <= 100,",
        "the two properties as ACSL assertions (`frama-c -eva`, default precision):",
        "",
        "| property | Frama-C EVA | aerolangc verify |",
        "| --- | --- | --- |",
        f"| `abs(y - OLD(y)) <= 0.011` | {statuses['rate']} | proved (1-induction) |",
        f"| `abs(y) <= 100` | {statuses['bounded']} | proved (1-induction) |",
        "",
        f"Frama-C took {seconds:.1f} s. EVA's intervals give y after the step within +-100.01: the",
        "bound needs y's relation to u, which intervals lose; the SMT encoding keeps it.",
        "",
    ]


def main() -> None:
    lines = [
        "# `aerolangc verify`: measured figures",
        "",
        "Written by `make bench` (aerolang/bench/bench_verify.py). Wall time on the project's 2-core",
        "machine as it was during the run (shared: the load average is printed), and the CPU time of",
        "the process (the solvers run in it).",
        "",
    ]
    import os

    lines.append(f"Load average at the start: {os.getloadavg()[0]:.1f}.")
    lines.append("")
    study = (ROOT / "examples" / "morphing_wing.aero").read_text()
    for solver in ("bitwuzla", "z3"):
        outcomes, wall, cpu = verify(study, solver)
        proved = sum(v.status == "proved" for o in outcomes for v in o.verdicts)
        total = sum(len(o.verdicts) for o in outcomes)
        verdict = "meets" if wall < GOAL_S else "misses"
        lines += [
            f"## Case study on {solver}: {proved}/{total} proved in {wall:.1f} s wall, {cpu:.1f} s CPU "
            f"({verdict} the {GOAL_S:.0f} s goal)",
            "",
            f"Inferred invariants ({outcomes[0].lemma_seconds:.1f} s): {', '.join(outcomes[0].lemmas)}",
            "",
            "| line | obligation | verdict | method | time (s) |",
            "| --- | --- | --- | --- | --- |",
        ]
        for o in outcomes:
            for v in o.verdicts:
                title = v.target.title.replace("|", "\\|")
                lines.append(
                    f"| {v.target.span.line} | `{title}` | {v.status} | {v.method or v.reason} | {v.seconds:.2f} |"
                )
        lines.append("")
        print(
            f"case study on {solver}: {proved}/{total} proved, {wall:.1f} s wall, {cpu:.1f} s CPU",
            flush=True,
        )
    bmc, induction = hand_written_peer()
    outcomes, wall, cpu = verify(RATE_LIMITER, "z3")
    by_text = {v.target.text: v for v in outcomes[0].verdicts}
    ours_bmc = by_text["abs(y - OLD(y)) <= 0.01[m]"].seconds
    ours_ind = by_text["abs(y - OLD(y)) <= 0.011[m]"].seconds
    lines += [
        "## Rate limiter against a hand-written Z3 encoding (the peer)",
        "",
        "The same solver (Z3) on the same two questions; ours goes through the IR, infers invariants",
        "and runs BMC before the induction, so its clause times include that work's share.",
        "",
        "| question | hand-written Z3 (s) | aerolangc verify on Z3 (s) | ratio |",
        "| --- | --- | --- | --- |",
        f"| BMC, depth 2: `abs(y - OLD(y)) <= 0.01` fails | {bmc:.2f} | {ours_bmc:.2f} | {ours_bmc / bmc:.1f} |",
        f"| 1-induction: `abs(y - OLD(y)) <= 0.011` holds | {induction:.2f} | {ours_ind:.2f} | {ours_ind / induction:.1f} |",
        "",
        f"The whole `verify` run of the rate limiter on Z3: {wall:.1f} s wall, {cpu:.1f} s CPU.",
        "",
    ]
    print(
        f"peer: BMC {bmc:.2f} s vs {ours_bmc:.2f} s; induction {induction:.2f} s vs {ours_ind:.2f} s"
    )
    (ROOT / "docs" / "bench-verify.md").write_text("\n".join(lines))
