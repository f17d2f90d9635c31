"""Sweeps and Monte Carlo studies: every combination of the swept values (times the seeds), one
flight each, on a Dask cluster (a LocalCluster by default, or an existing scheduler).

    aerolang-sim sweep SCENARIO --param KEY=V1,V2,... [--param ...] [--seeds N] -o DIR

KEY is `section.field` of the scenario (`flight.airspeed=12m/s,13m/s`: values in any unit of the
field's dimension) or `controller.NAME` for a PARAM of the controller given with --controller
(`controller.KI=0.3m/s,0.6m/s`: converted exactly to the PARAM's declared unit). `--seeds N` flies
every combination with seeds 0..N-1, written to every `seed` field of the scenario (sensor noise,
turbulence), so a flight's randomness comes from its own row, never from the worker that flew it.

The controller is compiled once, here: the Python build travels as its source text, the C build
as its IR and is built through cffi once on each worker. A flight that fails is a row with its
error; the others finish. Rows are identical bit for bit whatever the number of workers, except
the columns named in MEASURED_COLUMNS, which are measurements of time.
"""

import dataclasses
import hashlib
import itertools
import math
import os
import re
import time
import types
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from aerolang.sim.scenario import Scenario, ScenarioError

MEASURED_COLUMNS = ("wall_time_s", "cpu_time_s", "controller_time_us_per_call")
SWEPT_PREFIX = "param:"  # columns of the swept values, as given
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


class SweepError(ValueError):
    """A bad sweep definition; the message names the --param or option at fault."""


@dataclass(frozen=True, slots=True)
class SweptParameter:
    key: str  # section.field or controller.NAME
    values: tuple[str, ...]

    @property
    def is_controller(self) -> bool:
        return self.key.startswith("controller.")


def parse_parameter(text: str) -> SweptParameter:
    key, sep, values = text.partition("=")
    key = key.strip()
    if not sep or not values.strip():
        raise SweepError(f"--param {text!r}: expected KEY=V1,V2,...")
    parts_of_key = key.split(".")
    dotted_ok = len(parts_of_key) == 2 or (
        parts_of_key[0] == "controller" and len(parts_of_key) > 2
    )
    if not dotted_ok or not all(part.strip() for part in parts_of_key):
        raise SweepError(f"--param {text!r}: KEY is section.field (flight.mass) or controller.NAME")
    parts = tuple(v.strip() for v in values.split(","))
    if any(not v for v in parts):
        raise SweepError(f"--param {text!r}: an empty value")
    return SweptParameter(key, parts)


@dataclass(frozen=True, slots=True)
class Flight:
    index: int
    settings: tuple[tuple[str, str], ...]  # (key, value as given), in --param order
    seed: int | None


def plan(parameters: Sequence[SweptParameter], seeds: int | None) -> list[Flight]:
    keys = [p.key for p in parameters]
    if len(set(keys)) != len(keys):
        raise SweepError(f"--param: a key is swept twice ({', '.join(keys)})")
    combos = list(itertools.product(*(p.values for p in parameters)))
    seed_values: list[int | None] = list(range(seeds)) if seeds else [None]
    return [
        Flight(i, tuple(zip(keys, combo)), seed)
        for i, (combo, seed) in enumerate(itertools.product(combos, seed_values))
    ]


def _scalar(value: str) -> Any:
    """A swept scenario value: a number stays a number, a quantity ('12m/s') goes to the
    scenario's own reader, which knows the field's unit; a word is kept as text (a choice)."""
    for kind in (int, float):
        try:
            return kind(value)
        except ValueError:
            pass
    match = _NUMBER.match(value)
    if match and match.group(2):
        return f"{match.group(1)} {match.group(2)}"
    if value in ("true", "false"):
        return value == "true"
    return value


def scenario_for(base: Scenario, flight: Flight) -> Scenario:
    changes: dict[str, dict[str, Any]] = {}
    for key, value in flight.settings:
        if key.startswith("controller."):
            continue
        section, field = key.split(".")
        changes.setdefault(section, {})[field] = _scalar(value)
    if flight.seed is not None:
        for section in (f.name for f in dataclasses.fields(base)):
            current = getattr(base, section)
            if dataclasses.is_dataclass(current) and any(
                f.name == "seed" for f in dataclasses.fields(current)
            ):
                changes.setdefault(section, {})["seed"] = flight.seed
    return base.with_changes(**changes) if changes else base


# --- the controller, compiled once and rebuilt on each worker ----------------------------------


@dataclass(frozen=True, slots=True)
class ControllerParam:
    name: str  # as swept: `KI` of the component, or `span_loop.KI` of a sub-instance
    attributes: tuple[str, ...]  # the Python attribute path on the generated object
    unit: Any  # ir.units.Unit of the declared type (None for I32/BOOL)
    written: str


@dataclass(frozen=True)
class ControllerBuild:
    """What a worker needs to make the controller: the Python source, or the IR for cffi."""

    backend: str  # py, py-exact, c
    component: str
    python_source: str | None
    c_module: Any  # ir.nodes.Module for the C build
    params: tuple[ControllerParam, ...]

    @property
    def key(self) -> str:
        digest = hashlib.sha256(
            (self.backend + self.component + (self.python_source or repr(self.c_module))).encode()
        )
        return digest.hexdigest()[:16]


def compile_controller(path: Path, component: str | None, backend: str) -> ControllerBuild:
    from aerolang.backends.python.emit import ModuleEmitter, module_text
    from aerolang.ir.types import Float

    from aerolang.compiler import compile_source
    from aerolang.diagnostics import render_text

    if backend not in ("py", "py-exact", "c"):
        raise SweepError(f"--backend {backend!r}: expected py, py-exact or c")
    try:
        data = path.read_bytes()
    except OSError as err:
        raise SweepError(f"--controller: cannot read {path}: {err.strerror}") from None
    result = compile_source(data, str(path), "c" if backend == "c" else "py")
    if not result.ok or result.module is None:
        text = "\n".join(render_text(d, result.source) for d in result.diagnostics.sorted())
        raise SweepError(f"--controller {path} does not compile:\n{text}")
    module = result.module
    with_loops = [c for c in module.components if c.loops]
    if component is None:
        if len(with_loops) != 1:
            names = ", ".join(c.name for c in with_loops) or "none"
            raise SweepError(
                f"--controller {path}: name the component (FILE:Component); with LOOPs: {names}"
            )
        comp = with_loops[0]
    else:
        comp = next((c for c in module.components if c.name == component), None)
        if comp is None:
            raise SweepError(f"--controller {path}: no component {component!r}")
    emitter = ModuleEmitter(module, exact=False)
    names = emitter.names[comp.name]
    components = {c.name: c for c in module.components}

    def params_of(c, prefix: tuple[str, ...], attributes: tuple[str, ...]):
        for f in c.fields:
            if f.kind == "PARAM":
                unit = f.type.unit if isinstance(f.type, Float) else None
                yield ControllerParam(
                    ".".join((*prefix, f.name)),
                    (*attributes, emitter.names[c.name][f.name]),
                    unit,
                    f.written,
                )
        for inst in c.instances:
            yield from params_of(
                components[inst.component],
                (*prefix, inst.name),
                (*attributes, emitter.names[c.name][inst.name]),
            )

    params = tuple(params_of(comp, (), ()))
    source = module_text(module, exact=backend == "py-exact") if backend != "c" else None
    return ControllerBuild(
        backend, names.class_name, source, module if backend == "c" else None, params
    )


def param_value(build: ControllerBuild, name: str, text: str) -> float | int | bool:
    """A swept PARAM value in the PARAM's declared unit: the unit read with the compiler's unit
    grammar and table (the one unit system, docs/interface.md), the decimal as written times the
    exact factor, rounded once."""
    from aerolang.ir import interface

    param = next((p for p in build.params if p.name == name), None)
    if param is None:
        known = ", ".join(p.name for p in build.params) or "none"
        raise SweepError(
            f"--param controller.{name}: {build.component} has no PARAM {name!r} (PARAMs: {known})"
        )
    match = _NUMBER.match(text)
    if match is None:
        raise SweepError(f"--param controller.{name}={text}: not a number")
    number, unit_text = Fraction(match.group(1)), match.group(2)
    if param.unit is None:  # I32 or BOOL
        if unit_text or number.denominator != 1:
            raise SweepError(f"--param controller.{name}={text}: {name} is {param.written}")
        return int(number)
    try:
        given = interface.read_unit(unit_text or "1")
    except interface.UnitTextError as error:
        raise SweepError(f"--param controller.{name}={text}: {error}") from None
    if not given.same_dimension(param.unit):
        raise SweepError(
            f"--param controller.{name}={text}: {unit_text or '1'} is not a unit of "
            f"{param.written.partition('@')[2] or '1'} ({name} is declared {param.written})"
        )
    convert = interface.Conversion.between(
        interface.unit_record(given, unit_text or "1"), interface.unit_record(param.unit, "")
    )
    return convert.exact(number)


_BUILT: dict[str, Any] = {}  # per worker process: the controller class of each build


def make_controller(build: ControllerBuild, overrides: dict[str, Any]) -> object:
    cls = _BUILT.get(build.key)
    if cls is None:
        if build.c_module is not None:
            from aerolang.toolchain.loader import load_module

            cache = Path(os.environ.get("TMPDIR", "/tmp")) / f"aerolang-sweep-{os.getuid()}"
            cls = getattr(load_module(build.c_module, opt="-O2", cache_dir=cache), build.component)
        else:
            generated = types.ModuleType(f"aerolang_sweep_{build.key}")
            exec(compile(build.python_source, generated.__name__, "exec"), generated.__dict__)
            cls = getattr(generated, build.component)
        _BUILT[build.key] = cls
    by_name = {p.name: p.attributes for p in build.params}
    own = {by_name[n][0]: v for n, v in overrides.items() if len(by_name[n]) == 1}
    controller = cls(**own)
    # A sub-instance's PARAM is written after construction, before the first step, as an
    # integrator writes a C struct's PARAM fields after init (docs/language.md, "Generated code").
    for name, value in overrides.items():
        *path, last = by_name[name]
        if path:
            owner = controller
            for attribute in path:
                owner = getattr(owner, attribute)
            setattr(owner, last, value)
    return controller


# --- one flight --------------------------------------------------------------------------------


def fly(base: Scenario, build: ControllerBuild | None, flight: Flight) -> dict[str, Any]:
    """The row of one flight: its settings, then the Table 1 metrics (or its error)."""
    from aerolang.sim.run import SimulationError, simulate

    row: dict[str, Any] = {"flight": flight.index}
    row.update({SWEPT_PREFIX + key: value for key, value in flight.settings})
    if flight.seed is not None:
        row["seed"] = flight.seed
    started, cpu_started = time.perf_counter(), time.process_time()
    try:
        scenario = scenario_for(base, flight)
        controller = None
        if build is not None:
            overrides = {
                key.removeprefix("controller."): param_value(
                    build, key.removeprefix("controller."), value
                )
                for key, value in flight.settings
                if key.startswith("controller.")
            }
            controller = make_controller(build, overrides)
        result = simulate(scenario, controller)
    except (ScenarioError, SimulationError, SweepError) as error:
        row.update(status="failed", error=str(error))
        return row
    except Exception as error:  # a controller is user code: the flight fails, the sweep goes on
        row.update(status="failed", error=f"{type(error).__name__}: {error}")
        return row
    m = result.metrics
    row.update(
        status="ok",
        error="",
        mean_lift_to_drag=m.mean_lift_to_drag,
        cl_rmse=m.cl_rmse,
        mean_span_m=m.mean_span,
        mean_camber=m.mean_camber,
        settling_time_max_s=_worst(m.settling_times),
        settled_steps=sum(t is not None for t in m.settling_times),
        invalid_commands=m.invalid_commands,
        unconverged_steps=m.unconverged_steps,
    )
    for k, t in enumerate(m.settling_times, start=1):
        row[f"settling_time_{k}_s"] = math.nan if t is None else t
    row["wall_time_s"] = time.perf_counter() - started
    row["cpu_time_s"] = time.process_time() - cpu_started
    calls = result.controller_calls
    row["controller_time_us_per_call"] = 1e6 * result.controller_time / calls if calls else math.nan
    return row


def _worst(times: tuple[float | None, ...]) -> float:
    """The longest settling time; inf when some step never settles, NaN without steps."""
    if not times:
        return math.nan
    return math.inf if any(t is None for t in times) else max(t for t in times if t is not None)


# --- the sweep ---------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class SweepResult:
    rows: list[dict[str, Any]]
    wall_time: float
    workers: int
    scheduler_overhead_s_per_flight: float  # wall time not spent flying, per flight

    @property
    def failed(self) -> list[dict[str, Any]]:
        return [r for r in self.rows if r["status"] != "ok"]


def run_sweep(
    base: Scenario,
    flights: list[Flight],
    build: ControllerBuild | None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> SweepResult:
    """Fly every flight on Dask; rows come back in flight order whatever finished first."""
    from dask.distributed import Client, LocalCluster, as_completed

    started = time.perf_counter()
    cluster = None
    if scheduler is None:
        n = workers or os.cpu_count() or 1
        # Loopback only, no dashboard: a sweep on one machine needs no open port.
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=":0",
            worker_dashboard_address=None,
        )
        client = Client(cluster)
    else:
        client = Client(scheduler)
    try:
        n_workers = len(client.scheduler_info(n_workers=-1)["workers"])
        base_future = client.scatter(base, broadcast=True)
        build_future = client.scatter(build, broadcast=True) if build is not None else None
        futures = [
            client.submit(
                fly, base_future, build_future, f, key=f"flight-{f.index}-{id(flights)}", pure=False
            )
            for f in flights
        ]
        rows: dict[int, dict[str, Any]] = {}
        for done, future in enumerate(as_completed(futures), start=1):
            row = future.result()
            rows[row["flight"]] = row
            if progress is not None:
                progress(done, len(flights))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    wall = time.perf_counter() - started
    ordered = [rows[f.index] for f in flights]
    flying = sum(r.get("wall_time_s", 0.0) for r in ordered)
    overhead = max(0.0, wall * n_workers - flying) / max(1, len(flights))
    return SweepResult(ordered, wall, n_workers, overhead)


def write_results(
    result: SweepResult, parameters: Sequence[SweptParameter], out: Path
) -> list[Path]:
    """DIR/sweep.parquet (one row per flight) and the plots a person would look at."""
    import pandas as pd

    out.mkdir(parents=True, exist_ok=True)
    frame = pd.DataFrame(result.rows)
    target = out / "sweep.parquet"
    partial = out / ".sweep.parquet.partial"
    frame.to_parquet(partial, index=False)
    partial.replace(target)  # never a half-written table that looks like a result
    return [target, *write_plots(frame, parameters, out)]


PLOTTED = (
    ("mean_lift_to_drag", "mean L/D"),
    ("cl_rmse", "CL RMSE about CL*"),
    ("settling_time_max_s", "longest settling time [s]"),
)


def write_plots(frame: Any, parameters: Sequence[SweptParameter], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = frame[frame["status"] == "ok"]
    written: list[Path] = []
    if ok.empty:
        return written
    columns = [SWEPT_PREFIX + p.key for p in parameters]
    if len(parameters) >= 1:
        fig, axes = plt.subplots(1, len(PLOTTED), figsize=(4.2 * len(PLOTTED), 3.4))
        key = columns[0]
        order = list(parameters[0].values)
        for ax, (metric, label) in zip(axes, PLOTTED):
            groups = [ok[ok[key] == v][metric].to_numpy(dtype=float) for v in order]
            means = [float(g.mean()) if len(g) else math.nan for g in groups]
            ax.plot(range(len(order)), means, "o-")
            if "seed" in ok:
                for i, g in enumerate(groups):
                    ax.plot([i] * len(g), g, ".", color="0.6")
            ax.set_xticks(range(len(order)), order, rotation=30)
            ax.set_xlabel(parameters[0].key)
            ax.set_title(label)
            ax.grid(alpha=0.3)
        fig.tight_layout()
        path = out / "metric_vs_parameter.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    if len(parameters) >= 2:
        import numpy as np

        a, b = parameters[0], parameters[1]
        grid = np.full((len(b.values), len(a.values)), np.nan)
        for i, vb in enumerate(b.values):
            for j, va in enumerate(a.values):
                sel = ok[(ok[columns[0]] == va) & (ok[columns[1]] == vb)]["mean_lift_to_drag"]
                if len(sel):
                    grid[i, j] = sel.mean()
        fig, ax = plt.subplots(figsize=(5.5, 4.2))
        image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(a.values)), a.values, rotation=30)
        ax.set_yticks(range(len(b.values)), b.values)
        ax.set_xlabel(a.key)
        ax.set_ylabel(b.key)
        ax.set_title("mean L/D")
        fig.colorbar(image, ax=ax)
        fig.tight_layout()
        path = out / "heatmap.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    if "seed" in ok and ok["seed"].nunique() > 1:
        fig, axes = plt.subplots(1, 2, figsize=(8.4, 3.4))
        for ax, (metric, label) in zip(axes, PLOTTED[:2]):
            ax.hist(ok[metric].to_numpy(dtype=float), bins=min(30, max(5, len(ok) // 3)))
            ax.set_title(f"{label} over {ok['seed'].nunique()} seeds")
            ax.grid(alpha=0.3)
        fig.tight_layout()
        path = out / "distribution_over_seeds.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


# --- the command line --------------------------------------------------------------------------


def main(argv: list[str]) -> int:
    import argparse
    import sys

    from aerolang.sim.__main__ import ProgressBar

    parser = argparse.ArgumentParser(
        prog="aerolang-sim sweep",
        description="Fly every combination of the swept values (and seeds) on Dask; write "
        "DIR/sweep.parquet and plots.",
    )
    parser.add_argument("scenario", type=Path, help="the scenario TOML file the sweep varies")
    parser.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="KEY=V1,V2,...",
        help="section.field (values with units: flight.airspeed=12m/s,13m/s) or controller.NAME "
        "(a PARAM of --controller, sub-instances as controller.sub.NAME); repeat for a grid",
    )
    parser.add_argument("--seeds", type=int, help="fly each combination with seeds 0..N-1")
    parser.add_argument("-o", "--output", type=Path, required=True, help="output directory")
    parser.add_argument("--controller", help="FILE.aero[:Component] to fly (compiled once)")
    parser.add_argument("--backend", default="py-exact", help="py, py-exact (default) or c")
    parser.add_argument("--workers", type=int, help="local Dask workers (default: the cores)")
    parser.add_argument("--scheduler", help="ADDRESS of an existing Dask scheduler")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        if args.seeds is not None and args.seeds < 1:
            raise SweepError(f"--seeds {args.seeds}: at least 1")
        if args.workers is not None and args.workers < 1:
            raise SweepError(f"--workers {args.workers}: at least 1")
        if args.workers is not None and args.scheduler is not None:
            raise SweepError(
                "--workers and --scheduler: give one (a scheduler has its own workers)"
            )
        parameters = [parse_parameter(p) for p in args.param]
        base = Scenario.from_toml(args.scenario)
        build = None
        if args.controller:
            path, _, component = args.controller.partition(":")
            build = compile_controller(Path(path), component or None, args.backend)
        elif any(p.is_controller for p in parameters):
            raise SweepError(
                "--param controller.*: give the controller with --controller FILE.aero"
            )
        flights = plan(parameters, args.seeds)
        for flight in flights:  # a bad value is found before any flight, not in every row
            scenario_for(base, flight)
            if build is not None:
                for key, value in flight.settings:
                    if key.startswith("controller."):
                        param_value(build, key.removeprefix("controller."), value)
    except (SweepError, ScenarioError) as error:
        print(f"aerolang-sim sweep: error: {error}", file=sys.stderr)
        return 2
    bar = None if args.quiet else ProgressBar("sweep")
    result = run_sweep(
        base,
        flights,
        build,
        args.workers,
        args.scheduler,
        None if bar is None else lambda done, total: bar(done / total),
    )
    written = write_results(result, parameters, args.output)
    print(
        f"{len(flights)} flights on {result.workers} workers in {result.wall_time:.1f} s "
        f"(scheduler overhead {result.scheduler_overhead_s_per_flight:.2f} s per flight)"
    )
    for path in written:
        print(f"wrote {path}")
    for row in result.failed:
        settings = ", ".join(f"{k}={v}" for k, v in row.items() if k.startswith(SWEPT_PREFIX))
        seed = f", seed {row['seed']}" if "seed" in row else ""
        print(
            f"flight {row['flight']} ({settings.replace(SWEPT_PREFIX, '')}{seed}) failed: {row['error']}"
        )
    return 1 if result.failed else 0
