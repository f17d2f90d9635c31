"""Simulator speed: the whole 120 s case study (12,000 steps) on one core, and the free-wake mode.

Each case runs in a fresh interpreter pinned to one CPU (os.sched_setaffinity) with single-threaded
OpenBLAS, so it uses one core, independent of what the parent process has loaded. Wall and CPU
time are both reported; the targets are judged on CPU time, which equals the one-core wall time
on an otherwise idle machine and is not inflated when other jobs share the core (the load average
is recorded). Targets: quasi-steady coupled case study <= 12 s (10x real time); free-wake mode at
least real time. Beside them, in the same run, the peers' own step times on the same 20 x 4 mesh
(AeroSandbox's steady VLM solve, pterasoftware's free-wake step, timed in .venv-validate by
aerolang/bench/bench_aero.py): one whole simulated step of ours (lattice, beam coupling, polar,
controller, RK4) against one bare solve or step of theirs, as a ratio. Results go to
docs/bench-sim.md.
"""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
CASES = {
    # name: (scenario file, simulated-seconds override or None, target wall time per simulated second)
    "morphing, coupled, quasi-steady (120 s)": ("scenarios/morphing.toml", None, 0.1),
    "rigid baseline, quasi-steady (120 s)": ("scenarios/rigid.toml", None, 0.1),
    "morphing, coupled, free wake (120 s)": ("scenarios/morphing_free_wake.toml", None, 1.0),
}

_CHILD = """
import json, os, sys, time
os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
from aerolang.sim.scenario import Scenario
from aerolang.sim.run import simulate
scenario = Scenario.from_toml(sys.argv[1])
if sys.argv[2] != "None":
    steps = [{"time": s.time, "airspeed": s.airspeed} for s in scenario.flight.steps if s.time < float(sys.argv[2])]
    scenario = scenario.with_changes(simulation={"duration": float(sys.argv[2])}, flight={"steps": steps})
started, cpu_started = time.perf_counter(), time.process_time()
result = simulate(scenario)
wall, cpu = time.perf_counter() - started, time.process_time() - cpu_started
print(json.dumps({"wall": wall, "cpu": cpu, "simulated": scenario.simulation.duration, "steps": scenario.n_steps,
                  "max_iterations": result.metrics.max_iterations,
                  "unconverged": result.metrics.unconverged_steps, "mean_ld": result.metrics.mean_lift_to_drag,
                  "mean_iterations": float(result.series.iterations.mean())}))
"""


def run_case(path: str, duration: float | None) -> dict:
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    done = subprocess.run(
        [sys.executable, "-c", _CHILD, str(REPO / path), str(duration)],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        return {"error": done.stderr.strip().splitlines()[-1] if done.stderr.strip() else "failed"}
    return json.loads(done.stdout.strip().splitlines()[-1])


PEER_OF_CASE = {
    # case -> (peer figure key, what the peer's time is)
    "morphing, coupled, quasi-steady (120 s)": ("aerosandbox_vlm_ms", "AeroSandbox VLM solve"),
    "rigid baseline, quasi-steady (120 s)": ("aerosandbox_vlm_ms", "AeroSandbox VLM solve"),
    "morphing, coupled, free wake (120 s)": (
        "pterasoftware_step_ms",
        "pterasoftware free-wake step",
    ),
}


def peer_lines(rows: list) -> list[str]:
    from aerolang.bench.bench_aero import peer_figures

    peers = peer_figures()
    if isinstance(peers, str):
        return ["", peers]
    lines = [
        "",
        "One simulated step of ours (CPU, everything included) against the peer's bare solve or "
        "step on the same mesh (CPU, best batch), measured in this run:",
        "",
        "| case | ours per step [ms] | peer | peer per solve or step [ms] | peer / ours |",
        "| --- | --- | --- | --- | --- |",
    ]
    for name, figures, _target in rows:
        key, label = PEER_OF_CASE.get(name, (None, None))
        if figures is None or "error" in figures or key is None:
            continue
        ours = 1e3 * figures["cpu"] / figures["steps"]
        if key in peers:
            lines.append(
                f"| {name} | {ours:.3f} | {label} | {peers[key]:.3g} | {peers[key] / ours:.1f}x |"
            )
        else:
            lines.append(f"| {name} | {ours:.3f} | {label} | {peers.get(key + '_error')} | |")
    return lines


def main() -> None:
    rows = []
    for name, (path, duration, target) in CASES.items():
        if not (REPO / path).exists():
            rows.append((name, None, f"skipped: {path} missing"))
            continue
        figures = run_case(path, duration)
        rows.append((name, figures, target))
    lines = [
        (
            "| case | steps | wall [s] | CPU [s] | x real time (CPU) | lattice solves / step (mean, max) "
            "| unconverged steps | mean L/D | target | met (CPU) |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, figures, target in rows:
        if figures is None or "error" in figures:
            why = target if figures is None else figures["error"]
            lines.append(f"| {name} | | | | | | | | | {why} |")
            continue
        speed = figures["simulated"] / figures["cpu"]
        met = figures["cpu"] <= target * figures["simulated"]
        lines.append(
            f"| {name} | {figures['steps']} | {figures['wall']:.2f} | {figures['cpu']:.2f} | {speed:.1f} | "
            f"{figures['mean_iterations']:.3f}, {figures['max_iterations']} | {figures['unconverged']} | "
            f"{figures['mean_ld']:.3f} | "
            f"<= {target * figures['simulated']:.1f} s | {'yes' if met else 'NO'} |"
        )
    lines += peer_lines(rows)
    table = "\n".join(lines)
    print(table)
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    load = os.getloadavg()[0]
    (REPO / "docs" / "bench-sim.md").write_text(
        "# Simulator benchmark (`make bench`, aerolang/bench/bench_sim.py)\n\n"
        f"Latest run: {stamp}, one core (sched_setaffinity), single-threaded OpenBLAS, "
        f"1-min load average at the end {load:.2f} on {os.cpu_count()} CPUs.\n\n{table}\n"
    )
