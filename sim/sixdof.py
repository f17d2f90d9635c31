"""Fly an AeroLang controller in JSBSim, a 6-DoF flight dynamics model (FlightGear's).

    aerolang-sim jsbsim SCENARIO --controller FILE.aero[:Component] [--backend py|py-exact|c] -o DIR

The scenario (TOML, docs/jsbsim.md) names the aircraft, the initial conditions, the duration, the
commands over time, the turbulence, and the binding of each controller INPUT and OUTPUT to a
JSBSim property. JSBSim's property names carry their units (`position/h-sl-ft`,
`velocities/q-rad_sec`, `fcs/elevator-cmd-norm`): the binding reads the unit from the name and
converts exactly between it and the unit the controller declares (through its interface,
docs/interface.md), refusing a dimension mismatch by name before the flight. The controller's
base tick drives JSBSim: each step() is followed by `substeps` JSBSim steps of tick / substeps.

A flight that diverges (a non-finite state, the aircraft on the ground) stops with what happened
and when; the time series up to there is still written.
"""

import contextlib
import math
import os
import re
import sys
import tempfile
import tomllib
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from aerolang.ir import interface
from aerolang.ir.interface import Conversion, UnitMismatch, UnitTextError

# The unit suffixes of JSBSim's property names (the last '-' part), as AeroLang unit expressions.
PROPERTY_UNITS = {
    "ft": "ft",
    "fps": "ft/s",
    "ft_sec": "ft/s",
    "ft_sec2": "ft/s^2",
    "fps2": "ft/s^2",
    "kts": "kt",
    "mph": "mi/h",
    "mps": "m/s",
    "m": "m",
    "km": "km",
    "rad": "rad",
    "deg": "deg",
    "rad_sec": "rad/s",
    "deg_sec": "deg/s",
    "rad_sec2": "rad/s^2",
    "deg_sec2": "deg/s^2",
    "rpm": "rpm",
    "norm": "1",
    "lbs": "lbf",
    "psf": "lbf/ft^2",
    "psi": "psi",
    "sec": "s",
    "hz": "Hz",
    "K": "K",
}
# A property whose name has no unit suffix is bound with its unit written after it in brackets:
# "velocities/mach [1]".
_EXPLICIT = re.compile(r"^\s*(?P<name>[^\[\]\s]+)\s*(?:\[(?P<unit>[^\[\]]+)\])?\s*$")
_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")
MAX_JSBSIM_DT = 1.0 / 120.0  # JSBSim's own default rate; finer steps are allowed


class JSBSimError(ValueError):
    """A bad scenario or binding (the message names the field or signal), found before flying."""


class FlightStopped(RuntimeError):
    """The flight diverged; the message says what happened and when."""


def property_unit(prop: str) -> tuple[str, str]:
    """(property name, unit text) of a binding: from the name's suffix or from `[unit]`."""
    m = _EXPLICIT.match(prop)
    if m is None:
        raise JSBSimError(f"{prop!r} is not a JSBSim property name")
    name, unit = m["name"], m["unit"]
    if unit is not None:
        return name, unit.strip()
    suffix = name.rsplit("/", 1)[-1].rsplit("-", 1)
    if len(suffix) == 2 and suffix[1] in PROPERTY_UNITS:
        return name, PROPERTY_UNITS[suffix[1]]
    raise JSBSimError(
        f"property {name!r} has no unit suffix this binding knows "
        f"({', '.join('-' + s for s in PROPERTY_UNITS)}): write its unit, '{name} [1]'"
    )


def _record(text: str, where: str) -> dict:
    try:
        return interface.unit_record(interface.read_unit(text), text)
    except UnitTextError as error:
        raise JSBSimError(f"{where}: {error}") from None


def quantity(where: str, value: Any, unit: str) -> float:
    """A scenario value in `unit`: a number in it, or a string with its own unit ('3000 ft')."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise JSBSimError(f"{where}: expected a number in {unit} or a quantity, got {value!r}")
    if not isinstance(value, str):
        return float(value)
    m = _QUANTITY.match(value)
    if m is None:
        raise JSBSimError(f"{where}: expected a quantity such as '1.0 {unit}', got {value!r}")
    given = m.group(2) or "1"
    try:
        convert = Conversion.between(_record(given, where), _record(unit, where))
    except UnitMismatch as error:
        raise JSBSimError(f"{where}: {error}") from None
    return convert.exact(Fraction(m.group(1)))


# --- the scenario ------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Command:
    time: float  # s
    values: dict[str, str | float]  # controller INPUT -> value (with its unit, or in the INPUT's)


@dataclass(frozen=True)
class JSBSimScenario:
    aircraft: str = "c172p"
    altitude_ft: float = 3000.0
    airspeed_kt: float = 100.0  # calibrated
    heading_deg: float = 0.0
    trim: bool = True
    duration_s: float = 120.0
    substeps: int | None = (
        None  # JSBSim steps per controller tick; None: the fewest with dt <= 1/120 s
    )
    turbulence: str = "none"  # none | milspec (JSBSim's Tustin model)
    turbulence_wind_kt: float = 0.0  # milspec: wind speed at 20 ft AGL
    turbulence_severity: int = 0  # milspec: probability-of-exceedance index 0-7
    seed: int = 0
    inputs: dict[str, str] = field(default_factory=dict)  # controller INPUT -> property
    outputs: dict[str, str] = field(default_factory=dict)  # controller OUTPUT -> property
    commands: tuple[Command, ...] = ()
    record: tuple[str, ...] = ()  # further JSBSim properties to record

    @staticmethod
    def from_toml(path: Path) -> "JSBSimScenario":
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except OSError as error:
            raise JSBSimError(f"cannot read {path}: {error.strerror}") from None
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
            raise JSBSimError(f"{path} is not TOML: {error}") from None
        return JSBSimScenario.from_dict(data)

    @staticmethod
    def from_dict(data: dict) -> "JSBSimScenario":
        known = {
            "aircraft",
            "initial",
            "simulation",
            "turbulence",
            "inputs",
            "outputs",
            "commands",
            "record",
        }
        for key in data:
            if key not in known:
                raise JSBSimError(
                    f"scenario section '{key}' is not one of {', '.join(sorted(known))}"
                )

        def section(name: str, fields_: dict[str, Any]) -> dict:
            values = data.get(name, {})
            if not isinstance(values, dict):
                raise JSBSimError(f"scenario section '{name}' must be a table")
            for key in values:
                if key not in fields_:
                    raise JSBSimError(
                        f"scenario field '{name}.{key}' is unknown (known: {', '.join(fields_)})"
                    )
            return values

        aircraft = section("aircraft", {"model": str})
        initial = section("initial", {"altitude": 0, "airspeed": 0, "heading": 0, "trim": 0})
        sim = section("simulation", {"duration": 0, "substeps": 0, "seed": 0})
        turb = section("turbulence", {"model": 0, "wind": 0, "severity": 0})
        model = aircraft.get("model", "c172p")
        if not isinstance(model, str) or not re.fullmatch(r"[A-Za-z0-9_.-]+", model):
            raise JSBSimError(f"scenario field 'aircraft.model': {model!r} is not an aircraft name")
        substeps = sim.get("substeps")
        if substeps is not None and (
            not isinstance(substeps, int) or isinstance(substeps, bool) or substeps < 1
        ):
            raise JSBSimError(
                f"scenario field 'simulation.substeps': a positive integer, got {substeps!r}"
            )
        kind = turb.get("model", "none")
        if kind not in ("none", "milspec"):
            raise JSBSimError(
                f"scenario field 'turbulence.model': 'none' or 'milspec', got {kind!r}"
            )
        severity = turb.get("severity", 3 if kind == "milspec" else 0)
        if not isinstance(severity, int) or isinstance(severity, bool) or not 0 <= severity <= 7:
            raise JSBSimError(
                f"scenario field 'turbulence.severity': an integer 0-7, got {severity!r}"
            )
        seed = sim.get("seed", 0)
        if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
            raise JSBSimError(
                f"scenario field 'simulation.seed': a non-negative integer, got {seed!r}"
            )
        trim = initial.get("trim", True)
        if not isinstance(trim, bool):
            raise JSBSimError(f"scenario field 'initial.trim': true or false, got {trim!r}")
        binding = {}
        for name in ("inputs", "outputs"):
            table = data.get(name, {})
            if not isinstance(table, dict) or not all(isinstance(v, str) for v in table.values()):
                raise JSBSimError(
                    f"scenario section '{name}': signal = \"property/name-unit\" lines"
                )
            binding[name] = dict(table)
        commands = []
        raw = data.get("commands", [])
        if not isinstance(raw, list):
            raise JSBSimError(
                "scenario section 'commands' must be an array of tables ([[commands]])"
            )
        for i, entry in enumerate(raw):
            if not isinstance(entry, dict) or "time" not in entry:
                raise JSBSimError(f"scenario field 'commands[{i}]': a table with a time")
            t = quantity(f"commands[{i}].time", entry["time"], "s")
            if commands and t < commands[-1].time:
                raise JSBSimError(
                    f"scenario field 'commands[{i}].time': commands must be in time order"
                )
            commands.append(Command(t, {k: v for k, v in entry.items() if k != "time"}))
        record = (
            data.get("record", {}).get("properties", [])
            if isinstance(data.get("record"), dict)
            else []
        )
        duration = quantity("simulation.duration", sim.get("duration", "120 s"), "s")
        if not duration > 0:
            raise JSBSimError("scenario field 'simulation.duration': must be positive")
        return JSBSimScenario(
            aircraft=model,
            altitude_ft=quantity("initial.altitude", initial.get("altitude", "3000 ft"), "ft"),
            airspeed_kt=quantity("initial.airspeed", initial.get("airspeed", "100 kt"), "kt"),
            heading_deg=quantity("initial.heading", initial.get("heading", "0 deg"), "deg"),
            trim=trim,
            duration_s=duration,
            substeps=substeps,
            turbulence=kind,
            turbulence_wind_kt=quantity("turbulence.wind", turb.get("wind", "0 kt"), "kt"),
            turbulence_severity=severity,
            seed=seed,
            inputs=binding["inputs"],
            outputs=binding["outputs"],
            commands=tuple(commands),
            record=tuple(record),
        )


# --- JSBSim ------------------------------------------------------------------------------------


@contextlib.contextmanager
def _quiet_native_output() -> Iterator[list[str]]:
    """JSBSim's C++ writes its banner and errors to the process's stdout and stderr: capture them
    (to quote in an error) instead of letting them into the user's terminal and CSV pipes."""
    said: list[str] = []
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 1)
        os.dup2(sink.fileno(), 2)
        try:
            yield said
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
            sink.seek(0)
            said.append(sink.read().decode("utf-8", "replace"))


def _jsbsim():
    try:
        import jsbsim
    except ImportError:
        raise JSBSimError(
            "JSBSim is not installed: pip install jsbsim (in the sim extra)"
        ) from None
    return jsbsim


def make_fdm(scenario: JSBSimScenario, dt: float):
    jsbsim = _jsbsim()
    with _quiet_native_output() as said:
        fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
        fdm.set_debug_level(0)
        loaded = fdm.load_model(scenario.aircraft)
    if not loaded:
        known = sorted(
            p.name
            for p in Path(jsbsim.get_default_root_dir(), "aircraft").iterdir()
            if (p / f"{p.name}.xml").exists()
        )
        near = [k for k in known if k.lower().startswith(scenario.aircraft.lower()[:3])]
        hint = f" (did you mean {', '.join(near[:4])}?)" if near else ""
        raise JSBSimError(
            f"scenario field 'aircraft.model': JSBSim has no aircraft {scenario.aircraft!r}{hint}"
        )
    del said
    fdm.set_dt(dt)
    fdm["simulation/randomseed"] = scenario.seed
    fdm["ic/h-sl-ft"] = scenario.altitude_ft
    fdm["ic/vc-kts"] = scenario.airspeed_kt
    fdm["ic/psi-true-deg"] = scenario.heading_deg
    fdm["ic/gamma-deg"] = 0.0
    with _quiet_native_output():
        fdm.run_ic()
        fdm["propulsion/set-running"] = -1
        if fdm.get_property_manager().hasNode("fcs/mixture-cmd-norm"):
            fdm["fcs/mixture-cmd-norm"] = 1.0
        if scenario.trim:
            fdm["simulation/do_simple_trim"] = 1
    if scenario.turbulence == "milspec":
        fdm["atmosphere/turb-type"] = 3
        fdm["atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"] = (
            scenario.turbulence_wind_kt * 1852 / 3600 / 0.3048
        )
        fdm["atmosphere/turbulence/milspec/severity"] = scenario.turbulence_severity
    return fdm


# --- the binding -------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class PropertySignal:
    signal: str  # the controller's INPUT/OUTPUT name
    symbol: str  # its attribute on the controller object
    prop: str  # JSBSim property
    unit: str  # the property's unit
    convert: Callable[[float], float]  # property unit -> controller unit (or back, for outputs)


@dataclass(frozen=True, slots=True)
class CommandSignal:
    signal: str
    symbol: str
    unit: str  # the controller's, as written
    schedule: tuple[tuple[float, float], ...]  # (time s, value in the controller's unit), held


@dataclass(frozen=True, slots=True)
class JSBSimBinding:
    component: str
    base_tick_s: Fraction
    inputs: tuple[PropertySignal, ...]
    outputs: tuple[PropertySignal, ...]
    commands: tuple[CommandSignal, ...]


def bind(controller: object, scenario: JSBSimScenario, fdm) -> JSBSimBinding:
    """Every INPUT bound to a property or a command, every bound OUTPUT to a property, units
    converted exactly; anything unbound, unknown or of another dimension refused by name."""
    from aerolang.sim.controller_io import ControllerInterfaceError, interface_of

    try:
        doc = interface_of(controller)
    except ControllerInterfaceError as error:
        raise JSBSimError(str(error)) from None
    mine = [
        c
        for c in doc["components"]
        if c.get("access", {}).get("class") == type(controller).__name__
    ]
    looped = [c for c in doc["components"] if c["loops"]]
    if not mine and len(looped) != 1:
        raise JSBSimError(
            f"the controller's module has {len(looped)} components with LOOPs: name one "
            "(FILE.aero:Component)"
        )
    comp = mine[0] if mine else looped[0]
    who = f"controller {comp['name']}"
    signals = {s["name"]: s for s in comp["signals"]}
    manager = fdm.get_property_manager()

    def real(name: str, kind: str) -> dict:
        s = signals.get(name)
        if s is None:
            kinds = sorted(n for n, x in signals.items() if x["kind"] == kind)
            raise JSBSimError(
                f"{who} declares no {kind} '{name}' (its {kind}s: {', '.join(kinds) or 'none'})"
            )
        if s["kind"] != kind:
            raise JSBSimError(f"{who}: '{name}' is a {s['kind']}, bound here as an {kind}")
        if s["precision"] not in ("F32", "F64") or s["container"] is not None:
            raise JSBSimError(
                f"{who}: {kind} '{name}' is {s['written']}; JSBSim properties are real numbers"
            )
        return s

    def property_signal(name: str, prop_text: str, kind: str) -> PropertySignal:
        s = real(name, kind)
        prop, unit = property_unit(prop_text)
        if not manager.hasNode(prop):
            raise JSBSimError(
                f"{kind} '{name}': JSBSim's {scenario.aircraft} has no property {prop!r}"
            )
        ours = _record(unit, f"{kind} '{name}' = {prop}")
        try:
            convert = (
                Conversion.between(ours, s["unit"])
                if kind == "INPUT"
                else Conversion.between(s["unit"], ours)
            )
        except UnitMismatch:
            raise JSBSimError(
                f"{who}: {kind} '{name}' is declared {s['written']} (dimension {s['unit']['canonical']}), "
                f"but {prop} is in {unit} (dimension {ours['canonical']}): the dimensions differ"
            ) from None
        return PropertySignal(name, s.get("symbol", name), prop, unit, convert)

    inputs = tuple(property_signal(n, p, "INPUT") for n, p in scenario.inputs.items())
    outputs = tuple(property_signal(n, p, "OUTPUT") for n, p in scenario.outputs.items())
    commanded: dict[str, list[tuple[float, float]]] = {}
    for i, command in enumerate(scenario.commands):
        for name, value in command.values.items():
            s = real(name, "INPUT")
            if name in scenario.inputs:
                raise JSBSimError(
                    f"commands[{i}].{name}: '{name}' is bound to {scenario.inputs[name]}; a command cannot also set it"
                )
            unit = s["unit"]["written"]
            commanded.setdefault(name, []).append(
                (command.time, quantity(f"commands[{i}].{name}", value, unit))
            )
    commands = tuple(
        CommandSignal(n, signals[n].get("symbol", n), signals[n]["unit"]["written"], tuple(v))
        for n, v in commanded.items()
    )
    for name, sched in commanded.items():
        if sched[0][0] > 0:
            raise JSBSimError(
                f"commands: '{name}' has no value before t = {sched[0][0]:g} s; give it at time 0"
            )
    unbound = [
        n
        for n, s in signals.items()
        if s["kind"] == "INPUT" and n not in scenario.inputs and n not in commanded
    ]
    if unbound:
        s = signals[unbound[0]]
        raise JSBSimError(
            f"{who}: INPUT '{unbound[0]}' ({s['written']}) is bound to no property and no command"
        )
    if not outputs:
        raise JSBSimError(
            f"{who}: no OUTPUT is bound to a property, so nothing would fly the aircraft"
        )
    if comp["base_tick"] is None:
        raise JSBSimError(f"{who} has no LOOP")
    return JSBSimBinding(
        comp["name"], Fraction(comp["base_tick"]["seconds"]), inputs, outputs, commands
    )


def substeps_for(tick: Fraction, wanted: int | None) -> int:
    return wanted if wanted is not None else max(1, math.ceil(float(tick) / MAX_JSBSIM_DT))


# --- the flight ----------------------------------------------------------------------------------

STATE = (
    ("position/h-sl-ft", "ft"),
    ("attitude/theta-deg", "deg"),
    ("attitude/phi-deg", "deg"),
    ("attitude/psi-deg", "deg"),
    ("velocities/vc-kts", "kt"),
    ("velocities/h-dot-fps", "ft/s"),
    ("fcs/elevator-pos-norm", "1"),
    ("fcs/left-aileron-pos-norm", "1"),
    ("fcs/throttle-pos-norm", "1"),
)


@dataclass
class JSBSimResult:
    columns: list[tuple[str, str]]  # (name, unit)
    rows: list[tuple[float, ...]]
    stopped: str | None  # why the flight ended early, or None
    steps: int

    def column(self, name: str) -> list[float]:
        i = [c for c, _ in self.columns].index(name)
        return [r[i] for r in self.rows]

    def write_csv(self, path: Path) -> None:
        header = ",".join(f"{name} [{unit}]" for name, unit in self.columns)
        lines = [header] + [",".join(repr(float(v)) for v in row) for row in self.rows]
        tmp = path.with_name(path.name + ".partial")
        tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
        tmp.replace(path)


def fly(
    controller: object,
    scenario: JSBSimScenario,
    progress: Callable[[float], None] | None = None,
) -> JSBSimResult:
    # The binding needs the aircraft's properties, so a first model is loaded to check it; the
    # flight uses one built with the final dt.
    probe = make_fdm(replace(scenario, trim=False), MAX_JSBSIM_DT)
    binding = bind(controller, scenario, probe)
    del probe
    substeps = substeps_for(binding.base_tick_s, scenario.substeps)
    tick = float(binding.base_tick_s)
    fdm = make_fdm(scenario, tick / substeps)
    recorded = [p for p in scenario.record]
    for prop in recorded:
        if not fdm.get_property_manager().hasNode(property_unit(prop)[0]):
            raise JSBSimError(f"record.properties: no property {prop!r}")
    columns = [("t", "s")]
    columns += [(f"{s.signal}", s.unit) for s in binding.inputs]
    columns += [(c.signal, c.unit) for c in binding.commands]
    columns += [(f"{s.signal}", s.unit) for s in binding.outputs]
    columns += [(p, u) for p, u in STATE if fdm.get_property_manager().hasNode(p)]
    columns += [(property_unit(p)[0], property_unit(p)[1]) for p in recorded]
    state_props = [p for p, _ in STATE if fdm.get_property_manager().hasNode(p)]
    rows: list[tuple[float, ...]] = []
    n_steps = max(1, round(scenario.duration_s / tick))
    cursor = {c.signal: 0 for c in binding.commands}
    stopped = None
    # Weight on wheels: set by any gear's contact, the first sign of meeting the ground.
    has_wow = fdm.get_property_manager().hasNode("gear/wow")
    for n in range(n_steps):
        t = n * tick
        row: list[float] = [t]
        for s in binding.inputs:
            value = fdm[s.prop]
            setattr(controller, s.symbol, s.convert(value))
            row.append(value)
        for c in binding.commands:
            k = cursor[c.signal]
            while k + 1 < len(c.schedule) and c.schedule[k + 1][0] <= t:
                k += 1
            cursor[c.signal] = k
            setattr(controller, c.symbol, c.schedule[k][1])
            row.append(c.schedule[k][1])
        controller.step()
        for s in binding.outputs:
            value = s.convert(float(getattr(controller, s.symbol)))
            if not math.isfinite(value):
                stopped = f"at t = {t:.2f} s the controller's OUTPUT '{s.signal}' is {value}; the flight is stopped"
                break
            fdm[s.prop] = value
            row.append(value)
        if stopped:
            break
        for _ in range(substeps):
            if not fdm.run():
                stopped = f"at t = {t:.2f} s JSBSim stopped the run"
                break
        row += [fdm[p] for p in state_props] + [fdm[property_unit(p)[0]] for p in recorded]
        rows.append(tuple(row))
        if stopped:
            break
        touched = has_wow and fdm["gear/wow"] > 0.0
        if touched or fdm["position/h-agl-ft"] <= 0.0:
            stopped = (
                f"at t = {t + tick:.2f} s the aircraft reached the ground, descending at "
                f"{-fdm['velocities/h-dot-fps']:.0f} ft/s"
            )
            break
        if not all(math.isfinite(v) for v in row):
            bad = next(name for (name, _), v in zip(columns, row) if not math.isfinite(v))
            stopped = f"at t = {t + tick:.2f} s the aircraft's state is no longer finite ({bad})"
            break
        if progress is not None and n % max(1, n_steps // 100) == 0:
            progress(n / n_steps)
    if progress is not None:
        progress(1.0)
    return JSBSimResult(columns, rows, stopped, len(rows))


# --- plots and the command line ------------------------------------------------------------------


def write_plots(result: JSBSimResult, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = result.column("t")
    panels = [
        ("altitude [ft]", ["position/h-sl-ft", "altitude_cmd"]),
        ("attitude [deg]", ["attitude/theta-deg", "attitude/phi-deg"]),
        ("heading [deg, -180..180]", ["attitude/psi-deg", "heading_cmd"]),
        ("airspeed [kt]", ["velocities/vc-kts", "airspeed_cmd"]),
        (
            "surfaces, throttle [-]",
            ["fcs/elevator-pos-norm", "fcs/left-aileron-pos-norm", "fcs/throttle-pos-norm"],
        ),
    ]
    names = {c for c, _ in result.columns}
    panels = [(title, [c for c in cols if c in names]) for title, cols in panels]
    panels = [p for p in panels if p[1]]
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.2 * len(panels)), sharex=True)
    for ax, (title, cols) in zip(axes, panels):
        for c in cols:
            values = result.column(c)
            if c == "heading_cmd" and dict(result.columns)[c] == "rad":
                values = [math.degrees(v) for v in values]
            if title.startswith("heading"):  # shown in (-180, 180], so north does not jump
                values = [(v + 180.0) % 360.0 - 180.0 for v in values]
            ax.plot(t, values, label=c, lw=1.2, ls="--" if c.endswith("_cmd") else "-")
        ax.set_ylabel(title)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv: list[str]) -> int:
    import argparse

    from aerolang.sim.__main__ import ProgressBar, controller_factory
    from aerolang.sim.controller_io import ControllerInterfaceError

    parser = argparse.ArgumentParser(
        prog="aerolang-sim jsbsim",
        description="Fly an AeroLang controller in JSBSim (docs/jsbsim.md).",
    )
    parser.add_argument("scenario", type=Path, help="the JSBSim scenario TOML file")
    parser.add_argument("--controller", required=True, help="FILE.aero[:Component]")
    parser.add_argument("--backend", default="py", help="py (default), py-exact or c")
    parser.add_argument("-o", "--output", type=Path, default=Path("out/jsbsim"))
    parser.add_argument("--no-plots", action="store_true")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.backend not in ("py", "py-exact", "c"):
        print(
            f"aerolang-sim jsbsim: error: --backend {args.backend!r}: py, py-exact or c",
            file=sys.stderr,
        )
        return 2
    try:
        scenario = JSBSimScenario.from_toml(args.scenario)
        controller = controller_factory(args.controller, args.backend)()
        result = fly(controller, scenario, None if args.quiet else ProgressBar(args.scenario.stem))
    except (JSBSimError, ControllerInterfaceError) as error:
        print(f"aerolang-sim jsbsim: error: {error}", file=sys.stderr)
        return 2
    except Exception as error:
        if type(error).__name__ != "ControllerSourceError":
            raise
        print(f"aerolang-sim jsbsim: the controller does not compile:\n{error}", file=sys.stderr)
        return 1
    args.output.mkdir(parents=True, exist_ok=True)
    csv = args.output / f"{args.scenario.stem}.csv"
    result.write_csv(csv)
    print(f"wrote {csv}")
    if not args.no_plots and result.rows:
        print(f"wrote {write_plots(result, args.output / f'{args.scenario.stem}.png')}")
    if result.stopped:
        print(
            f"aerolang-sim jsbsim: the flight stopped {result.stopped.removeprefix('at ')}",
            file=sys.stderr,
        )
        return 1
    return 0
