"""The morphing-wing case study end to end (CASE_STUDY.md): the AeroLang controller in
examples/morphing_wing.aero, compiled to Python and to C, flown in the simulator beside the rigid
wing, with Table 1 printed next to the paper's figures.

    python -m aerolang.case_study [-o out] [--duration 120]

Flights: the rigid baseline (no controller), the generated controller from the Python backend
(default mode, then --exact), from the C backend loaded through cffi, and the hand-written
reference controller (for the overhead comparison). The --exact Python controller and the C one
must give bit-identical time series: the simulator is deterministic, so any difference in a
command would show.
"""

import argparse
import dataclasses
import sys
import types
from pathlib import Path

import numpy as np

from aerolang.backends.python.emit import module_text
from aerolang.compiler import compile_source
from aerolang.diagnostics import render_text

ROOT = Path(__file__).resolve().parent.parent
CONTROLLER = ROOT / "examples" / "morphing_wing.aero"
COMPONENT = "MorphingWingController"
# The sensitivity row: the paper's integral gain beside one that reaches its 4.2 s settling time
# (docs/case-study.md: with KP = 0.5 m the integral time constant is (1 + KP g) / (KI g), g = CL/b).
FAST_INTEGRAL_GAIN = "0.6m/s"


def compiled_module(target: str):
    result = compile_source(CONTROLLER.read_bytes(), str(CONTROLLER.relative_to(ROOT)), target)
    if not result.ok:
        text = "\n".join(render_text(d, result.source) for d in result.diagnostics.sorted())
        raise SystemExit(f"the controller does not compile:\n{text}")
    return result.module


def python_controller(exact: bool):
    """An instance of the generated Python class, from the text the backend writes."""
    code = module_text(compiled_module("py"), exact=exact)
    generated = types.ModuleType(f"morphing_wing_{'exact' if exact else 'default'}")
    exec(compile(code, generated.__name__, "exec"), generated.__dict__)
    return getattr(generated, COMPONENT)()


def c_controller(out: Path):
    from aerolang.toolchain.loader import load_module

    loaded = load_module(compiled_module("c"), opt="-O2", cache_dir=out / "c-build")
    return getattr(loaded, COMPONENT)()


def _with_duration(scenario, duration: float | None):
    if duration is None:
        return scenario
    return dataclasses.replace(
        scenario, simulation=dataclasses.replace(scenario.simulation, duration=duration)
    )


def fast_gain_controller():
    """The generated C controller with span_loop.KI = FAST_INTEGRAL_GAIN (a PARAM written before
    the first step, as the sweep does; every other gain the paper's)."""
    from aerolang.sim.sweep import compile_controller, make_controller, param_value

    build = compile_controller(CONTROLLER, COMPONENT, "c")
    value = param_value(build, "span_loop.KI", FAST_INTEGRAL_GAIN)
    return make_controller(build, {"span_loop.KI": value})


def sensitivity_table(paper, fast) -> str:
    """The gains' row: Table 1's morphing figures at the paper's gains and at the fast KI."""

    def settling(m) -> str:
        return ", ".join("never" if t is None else f"{t:.2f}" for t in m.settling_times)

    rows = [
        "| gains (generated C controller) | mean L/D | CL RMSE | mean span (m) | settling (s), "
        "30 s / 80 s step |",
        "| --- | --- | --- | --- | --- |",
    ]
    for label, result in (
        ("paper: KP 0.5 m, KI 0.1 m/s", paper),
        (f"KP 0.5 m, KI {FAST_INTEGRAL_GAIN.replace('m/s', ' m/s')}", fast),
    ):
        m = result.metrics
        rows.append(
            f"| {label} | {m.mean_lift_to_drag:.3f} | {m.cl_rmse:.4f} | {m.mean_span:.3f} | "
            f"{settling(m)} |"
        )
    p, f = paper.metrics, fast.metrics
    rows.append(
        f"| change | {100 * (f.mean_lift_to_drag / p.mean_lift_to_drag - 1):+.2f} % | "
        f"{100 * (f.cl_rmse / p.cl_rmse - 1):+.1f} % | | |"
    )
    return "\n".join(rows)


def identical(a, b) -> bool:
    """Every recorded column equal bit for bit (NaNs compared by class)."""
    return all(
        np.array_equal(a.series.data[k], b.series.data[k], equal_nan=True) for k in a.series.data
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="aerolang-case-study", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("-o", "--output", type=Path, default=ROOT / "out", help="output directory")
    parser.add_argument(
        "--duration", type=float, help="seconds to fly (default: the scenario's 120 s)"
    )
    args = parser.parse_args(argv)

    from aerolang.sim.__main__ import ProgressBar, table1
    from aerolang.sim.plots import write_plots
    from aerolang.sim.reference_controller import ReferenceController
    from aerolang.sim.run import simulate
    from aerolang.sim.scenario import Scenario, ScenarioError

    out = args.output
    out.mkdir(parents=True, exist_ok=True)
    try:
        rigid = _with_duration(Scenario.from_toml(ROOT / "scenarios" / "rigid.toml"), args.duration)
        morphing = _with_duration(
            Scenario.from_toml(ROOT / "scenarios" / "morphing.toml"), args.duration
        )
    except ScenarioError as error:
        print(f"aerolang-case-study: error: {error}", file=sys.stderr)
        return 2
    controllers = {
        "aerolang py": lambda: python_controller(exact=False),
        "aerolang py --exact": lambda: python_controller(exact=True),
        "aerolang c (cffi)": lambda: c_controller(out),
        "hand-written py": lambda: ReferenceController(morphing.simulation.controller_period),
    }
    results = {"rigid": simulate(rigid, None, ProgressBar("rigid"))}
    for name, make in controllers.items():
        results[name] = simulate(morphing, make(), ProgressBar(name))
    fast = simulate(morphing, fast_gain_controller(), ProgressBar(f"KI {FAST_INTEGRAL_GAIN}"))

    print()
    print(
        table1({"rigid": results["rigid"], "morphing (AeroLang C)": results["aerolang c (cffi)"]})
    )
    print()
    print("the same controller from each backend, and the hand-written one:")
    for name in controllers:
        m = results[name].metrics
        print(
            f"  {name:22s} L/D {m.mean_lift_to_drag:.4f}  CL RMSE {m.cl_rmse:.5f}  span {m.mean_span:.4f} m  "
            f"camber {m.mean_camber:.4f}"
        )
    print()
    print("sensitivity to the span loop's integral gain (settling band 2 % of CL*):")
    print(sensitivity_table(results["aerolang c (cffi)"], fast))
    agree = identical(results["aerolang py --exact"], results["aerolang c (cffi)"])
    print(
        f"backends agree: Python --exact and C (cffi, -O2) time series are "
        f"{'bit-identical' if agree else 'DIFFERENT'} over {morphing.n_steps} steps"
    )
    overhead = {
        name: r.controller_time / max(r.wall_time - r.controller_time, 1e-12)
        for name, r in results.items()
        if r.controller_calls
    }
    print(
        "computational overhead (controller step() time / rest of the simulation): "
        + ", ".join(f"{name} {100 * value:.2f} %" for name, value in overhead.items())
    )
    for name, result in results.items():
        result.series.write_csv(
            out / f"{name.replace(' ', '_').replace('(', '').replace(')', '')}.csv"
        )
    plots = write_plots(
        {
            "rigid": results["rigid"].series,
            "morphing (AeroLang)": results["aerolang c (cffi)"].series,
        },
        out,
        morphing.flight.target_cl,
    )
    print(f"wrote CSV and {len(plots)} plots to {out}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
