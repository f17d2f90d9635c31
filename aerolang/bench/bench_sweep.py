"""Sweeps on Dask: a 16-flight sweep of the case study's controller (KI x mass x 2 seeds, 30 s
flights with sensor noise) flown serially in this process and on a 2-worker LocalCluster, side by
side in one run; the speed-up (goal: at least 1.7x on 2 cores) and the scheduler overhead per
flight (the sweep's wall time times its workers, less the time spent flying, per flight)."""

import os
import time
from pathlib import Path

from aerolang.sim.scenario import Scenario
from aerolang.sim.sweep import compile_controller, fly, parse_parameter, plan, run_sweep

ROOT = Path(__file__).resolve().parents[2]
GOAL = 1.7


def main() -> None:
    base = Scenario().with_changes(
        simulation={"duration": 30.0}, flight={"steps": []}, sensors={"cl_noise": 0.01}
    )
    build = compile_controller(ROOT / "examples" / "morphing_wing.aero", None, "py-exact")
    params = [
        parse_parameter("controller.span_loop.KI=0.1m/s,0.3m/s,0.6m/s,0.9m/s"),
        parse_parameter("flight.mass=1.2kg,1.3kg"),
    ]
    flights = plan(params, 2)
    started = time.perf_counter()
    serial_rows = [fly(base, build, f) for f in flights]
    serial = time.perf_counter() - started
    swept = run_sweep(base, flights, build, workers=2)
    assert all(r["status"] == "ok" for r in serial_rows + swept.rows)
    speedup = serial / swept.wall_time
    lines = [
        "# Sweep benchmark (`make bench`, aerolang/bench/bench_sweep.py)",
        "",
        f"{len(flights)} flights of 30 s (the case study's controller, Python --exact), measured side "
        "by side in one run:",
        "",
        "| how | wall time [s] |",
        "| --- | --- |",
        f"| serial, one process | {serial:.1f} |",
        f"| Dask LocalCluster, 2 workers (cluster start included) | {swept.wall_time:.1f} |",
        "",
        f"Speed-up {speedup:.2f}x (goal: at least {GOAL}x on 2 cores); scheduler overhead "
        f"{swept.scheduler_overhead_s_per_flight:.2f} s per flight (wall time x workers - flying time, "
        "per flight: cluster start, shipping the scenario and the controller, results).",
        "",
        f"Load average during the run: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores.",
        "",
    ]
    (ROOT / "docs" / "bench-sweep.md").write_text("\n".join(lines), encoding="utf-8")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
