"""Aerodynamics speed: the steady lattice solve on the 20 x 4 full-wing mesh (geometry, influence
matrix, factorisation and loads included), the re-solves the coupled simulation relies on, and
one free-wake time step; beside AeroSandbox's VLM and pterasoftware's free-wake solver on the same
mesh when `make validate` has built .venv-validate (the peers are timed in that environment, in a
subprocess of this run, one after the other)."""

import json
import os
import subprocess
import time
from pathlib import Path

import numpy as np

from aerolang.sim.loads import ElasticShape
from aerolang.sim.mesh import LatticeSettings
from aerolang.sim.planform import Planform
from aerolang.sim.uvlm import FreeWakeUVLM, WakeSettings
from aerolang.sim.vlm import SteadyVLM

REPO = Path(__file__).resolve().parents[2]
PEER_PYTHON = REPO / ".venv-validate" / "bin" / "python"
V, ALPHA, RHO, DT = 12.0, np.radians(5.0), 1.225, 0.01
WAKE_ROWS = 40  # 40 * V * dt = 4.8 m, six spans behind the wing


def best_of(call, repeats: int = 7, number: int = 200) -> float:
    """Best mean CPU time of one call [s] over `repeats` batches. CPU time of the process (all its
    threads), not wall time: the figures then hold on a machine shared with other jobs, and a peer
    that runs threads is charged for all of them."""
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(number):
            call()
        best = min(best, (time.process_time() - start) / number)
    return best


def steady_rebuild(settings: LatticeSettings) -> float:
    """A new geometry every call (the span moves by 1 um), so nothing is cached."""
    counter = iter(range(10**9))
    return best_of(
        lambda: SteadyVLM(Planform(0.8 + 1e-6 * next(counter)), 0.18, settings).solve(V, ALPHA, RHO)
    )


def own_figures() -> dict[str, float]:
    half, full = LatticeSettings(20, 4), LatticeSettings(20, 4, symmetric=False)
    figures = {
        "steady_full_ms": 1e3 * steady_rebuild(full),
        "steady_half_ms": 1e3 * steady_rebuild(half),
    }
    solver = SteadyVLM(Planform(0.8), 0.18, half)
    solver.solve(V, ALPHA, RHO)
    figures["cached_trim_us"] = 1e6 * best_of(lambda: solver.trim(V, RHO, 12.3), number=2000)
    y = np.linspace(0.0, 0.4, 21)
    counter = iter(range(10**9))
    linear = SteadyVLM(Planform(0.8), 0.18, LatticeSettings(20, 4, elastic_geometry="linearised"))

    def elastic_trim(model: SteadyVLM) -> None:
        tip = 1e-3 + 1e-9 * next(counter)  # a new shape every call
        model.trim(V, RHO, 12.3, ElasticShape(y, tip * (y / 0.4) ** 2, -tip * y))

    figures["elastic_trim_exact_us"] = 1e6 * best_of(lambda: elastic_trim(solver), number=500)
    figures["elastic_trim_linearised_us"] = 1e6 * best_of(lambda: elastic_trim(linear), number=2000)
    for name, settings in (("uvlm_half_ms", half), ("uvlm_full_ms", full)):
        model = FreeWakeUVLM(Planform(0.8), 0.18, settings, WakeSettings(max_rows=WAKE_ROWS))
        for _ in range(WAKE_ROWS + 2):
            model.step(DT, V, ALPHA, RHO)
        figures[name] = 1e3 * best_of(
            lambda model=model: model.step(DT, V, ALPHA, RHO), repeats=5, number=20
        )
    return figures


def peer_figures() -> dict[str, float] | str:
    if not PEER_PYTHON.exists():
        return "peers skipped: run `make validate` once to build .venv-validate"
    figures: dict[str, float] = {}
    for key, script, args in (
        ("aerosandbox_vlm_ms", "peer_aerosandbox.py", ["--timing-only"]),
        (
            "pterasoftware_step_ms",
            "peer_pterasoftware.py",
            ["--timing-only", "--wake-rows", str(WAKE_ROWS)],
        ),
    ):
        result = subprocess.run(
            [str(PEER_PYTHON), str(REPO / "validate" / script), *args],
            cwd=REPO / "validate",
            capture_output=True,
            text=True,
            timeout=1800,
        )
        if result.returncode == 0:
            measured = json.loads(result.stdout.strip().splitlines()[-1])
            figures[key] = measured["time_ms" if "time_ms" in measured else "step_ms"]
        else:
            figures[key + "_error"] = (
                "failed: " + (result.stderr.strip().splitlines() or ["no output"])[-1]
            )
    return figures


def main() -> None:
    ours = own_figures()
    peers = peer_figures()
    rows = [
        (
            "steady solve, 20 x 4 full wing (no symmetry), new geometry",
            ours["steady_full_ms"],
            "ms",
        ),
        (
            "steady solve, 20 x 4 full wing as 10 x 4 half + image, new geometry",
            ours["steady_half_ms"],
            "ms",
        ),
        ("trim on a cached geometry", ours["cached_trim_us"], "us"),
        ("trim on a new elastic shape, exact geometry", ours["elastic_trim_exact_us"], "us"),
        (
            "trim on a new elastic shape, linearised geometry",
            ours["elastic_trim_linearised_us"],
            "us",
        ),
        (f"free-wake step, half + image, {WAKE_ROWS} wake rows", ours["uvlm_half_ms"], "ms"),
        (f"free-wake step, full wing, {WAKE_ROWS} wake rows", ours["uvlm_full_ms"], "ms"),
    ]
    lines = ["| case | time | unit |", "| --- | --- | --- |"]
    lines += [f"| {name} | {value:.3g} | {unit} |" for name, value, unit in rows]
    if isinstance(peers, str):
        lines += ["", peers]
    else:
        lines += [
            "",
            "| peer, same mesh | peer time [ms] | ours [ms] | ratio | target |",
            "| --- | --- | --- | --- | --- |",
        ]
        for key, label, own, target in (
            (
                "aerosandbox_vlm_ms",
                "AeroSandbox VortexLatticeMethod, 20 x 4 full wing",
                ours["steady_full_ms"],
                10,
            ),
            (
                "pterasoftware_step_ms",
                f"pterasoftware free-wake UVLM step, 20 x 4, {WAKE_ROWS} rows",
                ours["uvlm_full_ms"],
                5,
            ),
        ):
            if key in peers:
                ratio = peers[key] / own
                lines.append(
                    f"| {label} | {peers[key]:.3g} | {own:.3g} | {ratio:.1f}x | >= {target}x "
                    f"{'met' if ratio >= target else 'NOT met'} |"
                )
            else:
                lines.append(f"| {label} | {peers.get(key + '_error', 'not measured')} | | | |")
    table = "\n".join(lines)
    print(table)
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    (REPO / "docs" / "bench-aero.md").write_text(
        "# Aerodynamics benchmark (`make bench`, aerolang/bench/bench_aero.py)\n\n"
        f"Latest run: {stamp}, 1-min load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} "
        f"CPUs; process CPU time, best batch of several, ours and the peers alike (V = {V} m/s, "
        f"alpha = 5 deg, span 0.8 m, camber 0.18).\n\n{table}\n"
    )
