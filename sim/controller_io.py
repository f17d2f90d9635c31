"""The controller boundary: the simulator binds a controller's signals by name and unit through its
interface (docs/interface.md; docs/language.md section 14), never by attribute name alone.

The simulator's side of the boundary, each signal in its own unit:

    written before each step   cl_meas      measured wing lift coefficient   1
                               airspeed     measured airspeed                m/s
                               span_meas    measured span                    m
                               camber_meas  measured camber parameter eta    1
    called                     step()       once per controller period (one base tick)
    read after each step       span_cmd     commanded span                   m
                               camber_cmd   commanded camber parameter eta   1
    read if declared           fault        BOOL, the controller's fault flag
                               mode         I32, the controller's mode

A controller is any object with a `step()` method and an interface document: its class attribute
`__interface__` (every Python build and the C loader's classes carry one; a hand-written
controller declares one with `aerolang.ir.interface.declared`), or a document given with it (a C
build's `<module>.interface.json`). Binding checks, before the first step, that every signal
above is declared with the right kind and a unit of the right dimension, that the controller
declares no INPUT the simulator does not give, and that its base tick equals the scenario's
`simulation.controller_period`; each failure is a ControllerInterfaceError naming the signal and
both units. A scale difference (kt for m/s, mm for m, a temperature point's offset) is converted
exactly at the boundary, the exact result rounded once.

The simulator holds the commands between steps (zero-order hold).
"""

import time
from dataclasses import dataclass
from fractions import Fraction
from math import isfinite

from aerolang.ir import interface
from aerolang.ir.interface import Conversion, UnitMismatch

# name -> unit, as the simulator gives or takes the value
INPUTS = {"cl_meas": "1", "airspeed": "m/s", "span_meas": "m", "camber_meas": "1"}
OUTPUTS = {"span_cmd": "m", "camber_cmd": "1"}
OPTIONAL_OUTPUTS = {"fault": "BOOL", "mode": "I32"}
# The base tick equals the controller period when they agree to this relative tolerance: the
# scenario's period is a binary64 number of seconds, the tick an exact rational.
PERIOD_TOLERANCE = 1e-9


class ControllerInterfaceError(TypeError):
    """The controller cannot be bound; the message names the signal and both units."""


@dataclass(frozen=True, slots=True)
class Sensors:
    cl_meas: float
    airspeed: float  # m/s
    span_meas: float  # m
    camber_meas: float


@dataclass(frozen=True, slots=True)
class Commands:
    span_cmd: float  # m
    camber_cmd: float
    fault: bool | None  # None when the controller declares no `fault`
    mode: int | None  # None when the controller declares no `mode`


@dataclass(frozen=True, slots=True)
class BoundSignal:
    name: str  # the simulator's name (the same as the controller's source name)
    symbol: str  # the attribute that carries it on the controller object
    convert: Conversion  # simulator unit -> controller unit (inputs), or back (outputs)
    units: str  # "m/s -> kt": from which unit to which
    bits: int  # the precision the converted value is rounded to: the receiver's


@dataclass(frozen=True, slots=True)
class Binding:
    component: str
    inputs: tuple[BoundSignal, ...]
    outputs: tuple[BoundSignal, ...]
    fault: str | None
    mode: str | None

    def describe(self) -> str:
        """The conversions made at the boundary, for the run's report."""
        converted = [
            f"{s.name} {s.units} (x {float(s.convert.ratio):.9g}"
            + (f" + {float(s.convert.shift):.9g})" if s.convert.shift else ")")
            for s in (*self.inputs, *self.outputs)
            if not s.convert.identity
        ]
        return f"controller {self.component} bound by name and unit: " + (
            ", ".join(converted) if converted else "every signal in the simulator's units"
        )


def _sim_unit(text: str) -> dict:
    return interface.unit_record(interface.read_unit(text), text)


def _declared(signal: dict) -> str:
    unit = signal["unit"]
    if unit is None:
        return signal["written"]
    canonical = unit["canonical"]
    return f"{signal['written']} (dimension {canonical})"


def interface_of(controller: object, document: dict | None = None) -> dict:
    """The controller's interface document: the one given, else its `__interface__`."""
    doc = document if document is not None else getattr(controller, "__interface__", None)
    name = type(controller).__name__
    if not isinstance(doc, dict):
        raise ControllerInterfaceError(
            f"controller {name} declares no interface: a generated class carries "
            "__interface__; a hand-written one declares it with aerolang.ir.interface.declared "
            "(docs/interface.md)"
        )
    if doc.get("schema") != interface.SCHEMA_NAME or doc.get("version") != interface.SCHEMA_VERSION:
        raise ControllerInterfaceError(
            f"controller {name}: its interface is not an {interface.SCHEMA_NAME} document of "
            f"version {interface.SCHEMA_VERSION} (schema {doc.get('schema')!r}, "
            f"version {doc.get('version')!r})"
        )
    return doc


def _component(doc: dict, component: str | None, name: str) -> dict:
    comps = doc["components"]
    if component is not None:
        found = [c for c in comps if c["name"] == component]
        if not found:
            known = ", ".join(c["name"] for c in comps) or "none"
            raise ControllerInterfaceError(
                f"module {doc['module']} has no component {component!r} (it has {known})"
            )
        return found[0]
    looped = [c for c in comps if c["loops"]]
    if len(comps) == 1:
        return comps[0]
    if len(looped) == 1:
        return looped[0]
    raise ControllerInterfaceError(
        f"controller {name}: the interface describes {len(comps)} components "
        f"({', '.join(c['name'] for c in comps)}); name one"
    )


def bind(
    controller: object,
    period: float | None = None,
    document: dict | None = None,
    component: str | None = None,
) -> Binding:
    """Bind the simulator's signals to the controller's (see the module docstring); `period` is
    the scenario's controller period in seconds (None: not checked)."""
    doc = interface_of(controller, document)
    comp = _component(doc, component, type(controller).__name__)
    who = f"controller {comp['name']}"
    signals = {s["name"]: s for s in comp["signals"]}

    def bound(name: str, sim_unit: str, kind: str) -> BoundSignal:
        given = "gives" if kind == "INPUT" else "reads"
        s = signals.get(name)
        if s is None:
            raise ControllerInterfaceError(
                f"{who} declares no {kind} '{name}'; the simulator {given} {name} in {sim_unit}"
            )
        if s["kind"] != kind:
            raise ControllerInterfaceError(
                f"{who}: '{name}' is a {s['kind']}, but the simulator {given} it as an {kind} "
                f"(in {sim_unit})"
            )
        if s["precision"] not in ("F32", "F64") or s["container"] is not None:
            raise ControllerInterfaceError(
                f"{who}: {kind} '{name}' is declared {s['written']}, but the simulator {given} "
                f"a real quantity in {sim_unit}"
            )
        ours = _sim_unit(sim_unit)
        try:
            convert = (
                Conversion.between(ours, s["unit"])
                if kind == "INPUT"
                else Conversion.between(s["unit"], ours)
            )
        except UnitMismatch:
            raise ControllerInterfaceError(
                f"{who}: {kind} '{name}' is declared {_declared(s)}, but the simulator {given} "
                f"{name} in {sim_unit} (dimension {ours['canonical']}): the dimensions differ"
            ) from None
        theirs = s["unit"]["written"]
        units = f"{sim_unit} -> {theirs}" if kind == "INPUT" else f"{theirs} -> {sim_unit}"
        bits = 32 if kind == "INPUT" and s["precision"] == "F32" else 64
        return BoundSignal(name, s.get("symbol", name), convert, units, bits)

    inputs = tuple(bound(n, u, "INPUT") for n, u in INPUTS.items())
    outputs = tuple(bound(n, u, "OUTPUT") for n, u in OUTPUTS.items())
    extra = [s for s in comp["signals"] if s["kind"] == "INPUT" and s["name"] not in INPUTS]
    if extra:
        s = extra[0]
        gives = ", ".join(f"{n} [{u}]" for n, u in INPUTS.items())
        raise ControllerInterfaceError(
            f"{who}: INPUT '{s['name']}' ({_declared(s)}) is not a signal the simulator gives "
            f"(it gives {gives}), so nothing would write it"
        )
    optional: dict[str, str | None] = {}
    for name, precision in OPTIONAL_OUTPUTS.items():
        s = signals.get(name)
        if s is None or s["kind"] != "OUTPUT":
            optional[name] = None
        elif s["precision"] != precision or s["container"] is not None:
            raise ControllerInterfaceError(
                f"{who}: '{name}' is declared {s['written']}, but the simulator reads it as "
                f"{precision}"
            )
        else:
            optional[name] = s.get("symbol", name)
    _check_tick(who, comp, period)
    return Binding(comp["name"], inputs, outputs, optional["fault"], optional["mode"])


def _check_tick(who: str, comp: dict, period: float | None) -> None:
    if period is None:
        return
    if comp["base_tick"] is None:
        raise ControllerInterfaceError(
            f"{who} has no LOOP: nothing would run when the simulator steps it every {period:g} s"
        )
    tick = Fraction(comp["base_tick"]["seconds"])
    if abs(float(tick) - period) > PERIOD_TOLERANCE * period:
        raise ControllerInterfaceError(
            f"{who} has a base tick of {float(tick):g} s, but simulation.controller_period is "
            f"{period:g} s: each step() would advance the controller's time by a different "
            "amount than the simulator's; make them equal"
        )


class ControllerPort:
    """Drives one bound controller: writes the sensors, calls step(), reads the commands."""

    __slots__ = ("binding", "calls", "controller", "step_time")

    def __init__(
        self,
        controller: object,
        period: float | None = None,
        document: dict | None = None,
        component: str | None = None,
    ):
        if not callable(getattr(controller, "step", None)):
            raise ControllerInterfaceError(
                f"controller {type(controller).__name__} has no step() method"
            )
        self.binding = bind(controller, period, document, component)
        missing = [
            s.symbol
            for s in (*self.binding.inputs, *self.binding.outputs)
            if not hasattr(controller, s.symbol)
        ]
        if missing:
            raise ControllerInterfaceError(
                f"controller {type(controller).__name__} declares {', '.join(missing)} in its "
                "interface but has no such attribute"
            )
        self.controller = controller
        self.step_time = 0.0  # s of wall time inside the controller's step() (its cost)
        self.calls = 0

    def exchange(self, sensors: Sensors) -> Commands:
        controller, b = self.controller, self.binding
        for s in b.inputs:
            setattr(controller, s.symbol, s.convert(getattr(sensors, s.name), s.bits))
        started = time.perf_counter()
        controller.step()
        self.step_time += time.perf_counter() - started
        self.calls += 1
        span_cmd, camber_cmd = (s.convert(float(getattr(controller, s.symbol))) for s in b.outputs)
        return Commands(
            span_cmd,
            camber_cmd,
            None if b.fault is None else bool(getattr(controller, b.fault)),
            None if b.mode is None else int(getattr(controller, b.mode)),
        )


def finite_commands(commands: Commands) -> bool:
    """Both commands are finite numbers (a NaN command is held off the actuators by the simulator)."""
    return isfinite(commands.span_cmd) and isfinite(commands.camber_cmd)
