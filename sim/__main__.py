"""aerolang-sim: fly one or more scenarios, print Table 1, write CSV time series and PNG plots.

    aerolang-sim                                    # the default (morphing) scenario
    aerolang-sim scenarios/rigid.toml scenarios/morphing.toml -o out/sim
    aerolang-sim scenarios/morphing.toml --controller my_package.ctrl:Controller
    aerolang-sim scenarios/morphing.toml --controller examples/morphing_wing.aero --backend c
    aerolang-sim sweep scenarios/morphing.toml --param flight.mass=1.2kg,1.3kg -o out/sweep
    aerolang-sim jsbsim scenarios/jsbsim/c172_climb_turn.toml --controller examples/c172_autopilot.aero

A controller given as FILE.aero[:Component] is compiled and flown directly (--backend py, py-exact,
or c: the C build loaded through cffi); every controller is bound by name and unit through its
interface (docs/interface.md) before the first run starts.

Each run writes OUT/NAME.csv (one column per recorded quantity, unit in the header) and
OUT/NAME.scenario.toml (every field, as flown); OUT/*.png overlay all runs.
"""

import argparse
import importlib
import os
import sys
import time
import types
from collections.abc import Callable
from pathlib import Path

from aerolang.sim.controller_io import ControllerInterfaceError, bind
from aerolang.sim.run import SimulationError, SimulationResult, simulate
from aerolang.sim.scenario import Scenario, ScenarioError

# Table 1 of the paper: (rigid, morphing).
PAPER_TABLE1 = {
    "mean L/D": (14.2, 15.8),
    "CL RMSE about CL*": (0.087, 0.031),
    "mean span [m]": (0.800, 0.871),
    "mean camber": (0.180, 0.193),
    "settling time [s]": (None, 4.2),
}


class ProgressBar:
    """A progress bar on stderr: redrawn in place on a terminal, one line per 10 % otherwise."""

    def __init__(self, label: str, stream=None, width: int = 30):
        self.label, self.width = label, width
        self.stream = stream or sys.stderr
        self.interactive = self.stream.isatty()
        self.started = time.perf_counter()
        self._last_tenth = -1

    def __call__(self, fraction: float) -> None:
        tenth = int(fraction * 10.0)
        if not self.interactive and tenth == self._last_tenth:
            return
        self._last_tenth = tenth
        filled = round(fraction * self.width)
        elapsed = time.perf_counter() - self.started
        line = f"{self.label:>12} [{'#' * filled}{'.' * (self.width - filled)}] {fraction:6.1%} {elapsed:6.1f} s"
        end = "\n" if fraction >= 1.0 or not self.interactive else ""
        self.stream.write(("\r" if self.interactive else "") + line + end)
        self.stream.flush()


BACKENDS = ("py", "py-exact", "c", "qemu-m7")


class ControllerSourceError(Exception):
    """The controller's AeroLang source has errors (the diagnostics are the message)."""


def load_controller(spec: str) -> object:
    """'package.module:Name' -> Name() (a class or a factory taking no arguments)."""
    return controller_factory(spec)()


def is_source(spec: str) -> bool:
    return spec.partition(":")[0].endswith(".aero") or spec.endswith(".aero")


def controller_factory(spec: str, backend: str | None = None) -> Callable[[], object]:
    """A maker of fresh controllers: FILE.aero[:Component] compiled for `backend`, or
    MODULE:NAME imported."""
    if is_source(spec):
        path, _, component = spec.partition(".aero")
        return _compiled(Path(path + ".aero"), component.removeprefix(":") or None, backend or "py")
    if backend is not None:
        raise ControllerInterfaceError(
            f"--backend applies to a controller given as FILE.aero[:Component], not to {spec!r}"
        )
    module_name, _, attribute = spec.partition(":")
    if not module_name or not attribute:
        raise ControllerInterfaceError(
            f"--controller expects FILE.aero[:Component] or MODULE:NAME, got {spec!r}"
        )
    try:
        factory = getattr(importlib.import_module(module_name), attribute)
    except (ImportError, AttributeError) as error:
        raise ControllerInterfaceError(f"cannot load controller {spec!r}: {error}") from None
    return factory


def _compiled(path: Path, component: str | None, backend: str) -> Callable[[], object]:
    from aerolang.backends.python.emit import ModuleEmitter, module_text

    from aerolang.compiler import compile_source, run_with_deep_stack
    from aerolang.diagnostics import render_text

    try:
        data = path.read_bytes()
    except OSError as error:
        raise ControllerInterfaceError(f"cannot read {path}: {error.strerror}") from None
    target = "c" if backend in ("c", "qemu-m7") else "py"
    result = compile_source(data, str(path), target)
    if not result.ok:
        raise ControllerSourceError(
            "\n".join(render_text(d, result.source) for d in result.diagnostics.sorted())
        )
    module = result.module
    doc = run_with_deep_stack(ModuleEmitter(module, backend == "py-exact").interface)
    names = [c["name"] for c in doc["components"]]
    if component is None:
        looped = [c["name"] for c in doc["components"] if c["loops"]]
        if len(looped) != 1:
            raise ControllerInterfaceError(
                f"{path} has {len(looped)} components with a LOOP "
                f"({', '.join(looped) or 'none'}): name one, {path}:Component"
            )
        component = looped[0]
    elif component not in names:
        raise ControllerInterfaceError(
            f"{path} has no component {component!r} (it has {', '.join(names) or 'none'})"
        )
    class_name = next(c for c in doc["components"] if c["name"] == component)["access"]["class"]
    startup_errors: tuple[type[Exception], ...] = ()
    if backend == "qemu-m7":  # processor-in-the-loop (docs/timing.md)
        from aerolang.timing.pil import PilError, controller_class

        startup_errors = (PilError,)
        try:
            cls = controller_class(module, component, doc, class_name)
        except PilError as error:
            raise ControllerInterfaceError(
                f"cannot fly {component} of {path} on {backend}: {error}"
            ) from None
    elif backend == "c":
        from aerolang.toolchain.loader import CLoadError, load_module

        try:
            cls = getattr(load_module(module, "-O2"), class_name)
        except CLoadError as error:
            raise ControllerInterfaceError(str(error)) from None
    else:
        code = run_with_deep_stack(module_text, module, backend == "py-exact")
        generated = types.ModuleType(f"{module.name}_{backend.replace('-', '_')}")
        exec(compile(code, str(path), "exec"), generated.__dict__)
        cls = getattr(generated, class_name)

    def make() -> object:
        try:
            return cls()
        except TypeError as error:  # a PARAM without default
            raise ControllerInterfaceError(f"cannot make {component} of {path}: {error}") from None
        except startup_errors as error:  # qemu-m7: the guest would not build or start
            raise ControllerInterfaceError(
                f"cannot fly {component} of {path} on {backend}: {error}"
            ) from None

    return make


def _format(value, digits: int = 3) -> str:
    if value is None:
        return "-"
    if isinstance(value, tuple):
        return ", ".join(_format(v, 1) for v in value) or "-"
    return f"{value:.{digits}f}"


def _change(before, after) -> str:
    if not isinstance(before, float) or not isinstance(after, float) or before == 0.0:
        return "-"
    return f"{100.0 * (after - before) / before:+.1f} %"


def table1(results: dict[str, SimulationResult]) -> str:
    """Table 1 rows for each run, then the paper's figures."""
    names = list(results)
    with_change = len(results) == 2  # baseline first: the paper's "change" column
    rows = [
        (
            "metric",
            *names,
            *(("change",) if with_change else ()),
            "paper rigid",
            "paper morphing",
            "paper change",
        )
    ]
    for metric, paper in PAPER_TABLE1.items():
        cells = []
        for result in results.values():
            m = result.metrics
            value = {
                "mean L/D": m.mean_lift_to_drag,
                "CL RMSE about CL*": m.cl_rmse,
                "mean span [m]": m.mean_span,
                "mean camber": m.mean_camber,
                "settling time [s]": m.settling_times if result.scenario.control.enabled else None,
            }[metric]
            cells.append(value)
        change = ()
        if with_change:
            change = (_change(cells[0], cells[1]),)
        text = [_format(v, 4 if metric.startswith("CL") else 3) for v in cells]
        rows.append((metric, *text, *change, _format(paper[0]), _format(paper[1]), _change(*paper)))
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)) for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    first = next(iter(results.values())).metrics
    lines.append(f"settling band: |CL - CL*| <= {first.settling_band:.3f}; times per airspeed step")
    for name, result in results.items():
        m = result.metrics
        lines.append(
            f"{name}: {result.scenario.n_steps} steps in {result.wall_time:.2f} s wall, "
            f"aeroelastic iterations <= {m.max_iterations}, unconverged steps {m.unconverged_steps}, "
            f"invalid commands {m.invalid_commands}"
        )
        if result.controller_calls:
            per_call = result.controller_time / result.controller_calls
            lines.append(
                f"{name}: controller step() {result.controller_calls} calls, {per_call * 1e6:.1f} us each, "
                f"{100.0 * result.controller_time / result.wall_time:.2f} % of the run's wall time"
            )
    return "\n".join(lines)


def _write_atomically(path: Path, write: Callable[[Path], object]) -> None:
    """Write through a temporary file: an interrupted write never leaves a partial result."""
    partial = path.with_name(f".{path.name}.partial")
    write(partial)
    os.replace(partial, path)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["sweep"]:
        from aerolang.sim.sweep import main as sweep

        return sweep(argv[1:])
    if argv[:1] == ["jsbsim"]:
        from aerolang.sim.sixdof import main as jsbsim

        return jsbsim(argv[1:])
    parser = argparse.ArgumentParser(prog="aerolang-sim", description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "scenarios", nargs="*", type=Path, help="scenario TOML files (default: built-in defaults)"
    )
    parser.add_argument(
        "-o", "--output", type=Path, default=Path("out/sim"), help="output directory"
    )
    parser.add_argument(
        "--controller",
        help="the controller to fly instead of the reference one: FILE.aero[:Component] "
        "(compiled) or MODULE:NAME (imported)",
    )
    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        help="how to build a FILE.aero controller: py (default), py-exact (bit-identical to C), "
        "c (the C build through cffi) or qemu-m7 (the C on an emulated Cortex-M7)",
    )
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        scenarios = {path.stem: Scenario.from_toml(path) for path in args.scenarios} or {
            "default": Scenario()
        }
        make = controller_factory(args.controller, args.backend) if args.controller else None
        controllers = {}
        bindings = []
        for name, scenario in scenarios.items():  # every binding checked before any flight
            if make is not None and scenario.control.enabled:
                controllers[name] = make()
                binding = bind(controllers[name], scenario.simulation.controller_period)
                if binding.describe() not in bindings:
                    bindings.append(binding.describe())
        results = {}
        for name, scenario in scenarios.items():
            progress = None if args.quiet else ProgressBar(name)
            results[name] = simulate(scenario, controllers.get(name), progress)
    except ScenarioError as error:
        print(f"aerolang-sim: error: {error}", file=sys.stderr)
        return 2
    except ControllerInterfaceError as error:
        print(f"aerolang-sim: error: {error}", file=sys.stderr)
        return 2
    except ControllerSourceError as error:
        print(f"{error}\naerolang-sim: error: the controller does not compile", file=sys.stderr)
        return 1
    except SimulationError as error:
        print(f"aerolang-sim: the simulation failed {error}", file=sys.stderr)
        return 1
    args.output.mkdir(parents=True, exist_ok=True)
    for name, result in results.items():
        _write_atomically(args.output / f"{name}.csv", result.series.write_csv)
        _write_atomically(
            args.output / f"{name}.scenario.toml",
            lambda p, r=result: p.write_text(r.scenario.to_toml()),
        )
    if not args.no_plots:
        from aerolang.sim.plots import write_plots

        target = next(iter(results.values())).scenario.flight.target_cl
        write_plots({name: r.series for name, r in results.items()}, args.output, target)
        if args.backend == "qemu-m7":
            from aerolang.timing.pil import plot_instructions

            for name, result in results.items():
                bound = getattr(controllers.get(name), "step_bound_instructions", None)
                title = f"{name}: step() of the controller on an emulated Cortex-M7 (mps2-an500)"
                plot_instructions(
                    result.series, bound, args.output / f"{name}.instructions.png", title
                )
    print(table1(results))
    for line in bindings:
        print(line)
    print(f"wrote {args.output}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
