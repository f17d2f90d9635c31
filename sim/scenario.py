"""Scenario: every setting of a simulation run, from a TOML file or the Python API (same fields).

Each section is a frozen dataclass whose fields carry their unit and meaning (docs/scenario.md lists
them all). A value may be given as a number in the documented unit or as a string with a unit,
e.g. `airspeed = "43.2 km/h"`, which is converted; a unit of the wrong dimension, an unknown key,
a wrong type or an out-of-range value raises ScenarioError naming the field, e.g.
`scenario field 'flight.airspeed': ...`. The Python API validates identically:
`Scenario(flight=FlightConfig(mass="1300 g"))`.
"""

import difflib
import math
import re
import tomllib
from dataclasses import MISSING, dataclass, field, fields, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from aerolang.ir import interface

AERO_MODELS = ("quasi_steady", "free_wake")
SPACINGS = ("cosine", "uniform")


class ScenarioError(ValueError):
    """A scenario value is invalid; `field` is its dotted path."""

    def __init__(self, field_path: str, problem: str):
        super().__init__(f"scenario field '{field_path}': {problem}")
        self.field = field_path
        self.problem = problem


# --- units -------------------------------------------------------------------------------------
# A quantity is read with the compiler's unit grammar and table (docs/language.md section 3), so a
# scenario accepts exactly the units a program does ("23.3 kt", "43.2 km/h", "2 deg", "17.18 N*m^2")
# and converts them exactly, the exact result rounded once.
_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def _unit(path: str, text: str) -> dict:
    try:
        return interface.unit_record(interface.read_unit(text), text)
    except interface.UnitTextError as error:
        raise ScenarioError(path, str(error)) from None


def _quantity(path: str, value: Any, unit: str) -> float:
    """A number in the field's unit, from a number or a 'value unit' string."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ScenarioError(
            path, f"expected a number in {unit}, got {type(value).__name__} {value!r}"
        )
    if isinstance(value, str):
        match = _QUANTITY.match(value)
        if not match:
            raise ScenarioError(
                path, f"expected a number or a quantity such as '1.0 {unit}', got {value!r}"
            )
        given = match.group(2) or "1"
        source, target = _unit(path, given), _unit(path, unit)
        try:
            convert = interface.Conversion.between(source, target)
        except interface.UnitMismatch:
            raise ScenarioError(
                path,
                f"unit {given!r} is of dimension {source['canonical']}, not a unit of "
                f"{unit} ({target['canonical']})",
            ) from None
        value = convert.exact(Fraction(match.group(1)))  # "23.3" is the decimal, exactly
    value = float(value)
    if not math.isfinite(value):
        raise ScenarioError(path, f"must be finite, got {value!r}")
    return value


# --- field declarations ------------------------------------------------------------------------
def quantity(
    default: float,
    unit: str,
    doc: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
) -> Any:
    """A real-valued field in `unit`, optionally bounded (low < x if low_open, else low <= x)."""
    return field(
        default=default,
        metadata={
            "kind": "quantity",
            "unit": unit,
            "doc": doc,
            "low": low,
            "high": high,
            "low_open": low_open,
        },
    )


def integer(default: int, doc: str, *, low: int) -> Any:
    return field(default=default, metadata={"kind": "integer", "unit": "1", "doc": doc, "low": low})


def flag(default: bool, doc: str) -> Any:
    return field(default=default, metadata={"kind": "flag", "unit": "", "doc": doc})


def choice(default: str, options: tuple[str, ...], doc: str) -> Any:
    return field(
        default=default, metadata={"kind": "choice", "unit": "", "doc": doc, "options": options}
    )


def _check_field(path: str, value: Any, meta: dict) -> Any:
    kind = meta["kind"]
    if kind == "quantity":
        value = _quantity(path, value, meta["unit"])
        low, high = meta["low"], meta["high"]
        if low is not None and (value <= low if meta["low_open"] else value < low):
            raise ScenarioError(
                path,
                f"must be {'>' if meta['low_open'] else '>='} {low:g} {meta['unit']}, got {value:g}",
            )
        if high is not None and value > high:
            raise ScenarioError(path, f"must be <= {high:g} {meta['unit']}, got {value:g}")
        return value
    if kind == "integer":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ScenarioError(path, f"expected an integer, got {type(value).__name__} {value!r}")
        if value < meta["low"]:
            raise ScenarioError(path, f"must be >= {meta['low']}, got {value}")
        return value
    if kind == "flag":
        if not isinstance(value, bool):
            raise ScenarioError(
                path, f"expected true or false, got {type(value).__name__} {value!r}"
            )
        return value
    if value not in meta["options"]:
        raise ScenarioError(path, f"must be one of {', '.join(meta['options'])}, got {value!r}")
    return value


class _Section:
    """Validates and converts every declared field of a frozen dataclass section."""

    __slots__ = ()
    SECTION = ""

    def _validate(self, prefix: str) -> None:
        for f in fields(self):
            if "kind" in f.metadata:
                value = _check_field(f"{prefix}.{f.name}", getattr(self, f.name), f.metadata)
                object.__setattr__(self, f.name, value)

    def __post_init__(self) -> None:
        self._validate(self.SECTION)


@dataclass(frozen=True, slots=True)
class SimulationConfig(_Section):
    """Time stepping and model choice."""

    SECTION = "simulation"
    duration: float = quantity(120.0, "s", "simulated time", low=0.0, low_open=True)
    dt: float = quantity(
        0.01,
        "s",
        "RK4 step of the actuator states; the aero and the beam are solved once per step",
        low=0.0,
        low_open=True,
    )
    controller_period: float = quantity(
        0.01,
        "s",
        "interval between controller step() calls; a multiple of dt",
        low=0.0,
        low_open=True,
    )
    aero_model: str = choice(
        "quasi_steady",
        AERO_MODELS,
        "quasi_steady: steady vortex lattice each step; free_wake: unsteady lattice with a free wake",
    )


@dataclass(frozen=True, slots=True)
class AirspeedStep(_Section):
    """One step change of the airspeed schedule."""

    SECTION = "flight.steps[]"
    time: float = quantity(30.0, "s", "time of the step", low=0.0, low_open=True)
    airspeed: float = quantity(13.0, "m/s", "airspeed from this time on", low=0.0, low_open=True)


def _default_steps() -> tuple[AirspeedStep, ...]:
    # +1 m/s then -1.5 m/s: both inside what the span travel can re-trim at CL 0.8 (docs/physics.md).
    return (AirspeedStep(30.0, 13.0), AirspeedStep(80.0, 11.5))


@dataclass(frozen=True, slots=True)
class FlightConfig(_Section):
    """Vehicle, air and airspeed schedule (level flight: lift equals weight)."""

    SECTION = "flight"
    mass: float = quantity(
        1.25, "kg", "vehicle mass; the wing carries its whole weight", low=0.0, low_open=True
    )
    gravity: float = quantity(
        9.80665, "m/s^2", "gravitational acceleration", low=0.0, low_open=True
    )
    air_density: float = quantity(
        1.225, "kg/m^3", "air density (ISA sea level)", low=0.0, low_open=True
    )
    dynamic_viscosity: float = quantity(
        1.789e-5,
        "Pa*s",
        "air dynamic viscosity, for the section Reynolds number",
        low=0.0,
        low_open=True,
    )
    airspeed: float = quantity(
        12.0, "m/s", "airspeed from t = 0 until the first step", low=0.0, low_open=True
    )
    steps: tuple[AirspeedStep, ...] = field(
        default_factory=_default_steps,
        metadata={"doc": "airspeed steps, times strictly increasing"},
    )
    target_cl: float = quantity(
        0.8,
        "1",
        "lift coefficient the metrics measure against (CL*)",
        low=0.0,
        low_open=True,
        high=1.5,
    )

    def __post_init__(self) -> None:
        self._validate(self.SECTION)
        if not isinstance(self.steps, (list, tuple)):
            raise ScenarioError(
                "flight.steps", f"expected a list of {{time, airspeed}} tables, got {self.steps!r}"
            )
        steps = tuple(_as_step(f"flight.steps[{i}]", s) for i, s in enumerate(self.steps))
        for i in range(1, len(steps)):
            if steps[i].time <= steps[i - 1].time:
                raise ScenarioError(f"flight.steps[{i}].time", "step times must increase strictly")
        object.__setattr__(self, "steps", steps)

    @property
    def weight(self) -> float:
        """W = m g, N."""
        return self.mass * self.gravity


def _as_step(path: str, value: Any) -> AirspeedStep:
    if isinstance(value, AirspeedStep):
        return value
    if not isinstance(value, dict):
        raise ScenarioError(path, f"expected a table {{time, airspeed}}, got {value!r}")
    return _build(AirspeedStep, value, path)


@dataclass(frozen=True, slots=True)
class WingConfig(_Section):
    """Planform, morphing travel and initial (or, without a controller, fixed) wing shape."""

    SECTION = "wing"
    root_chord: float = quantity(
        0.25, "m", "chord at the plane of symmetry", low=0.0, low_open=True
    )
    taper: float = quantity(0.6, "1", "tip chord / root chord", low=0.0, low_open=True, high=1.0)
    elastic_axis: float = quantity(
        0.30,
        "1",
        "chordwise position of the spar (elastic axis), fraction of chord",
        low=0.0,
        high=1.0,
    )
    span_min: float = quantity(
        0.7, "m", "shortest span of the telescoping mechanism", low=0.0, low_open=True
    )
    span_max: float = quantity(
        1.0, "m", "longest span of the telescoping mechanism", low=0.0, low_open=True
    )
    camber_min: float = quantity(
        0.12, "1", "lowest camber parameter eta of the morphing section", low=0.0
    )
    camber_max: float = quantity(
        0.24, "1", "highest camber parameter eta of the morphing section", low=0.0
    )
    initial_span: float | None = field(
        default=None,
        metadata={
            "doc": "span at t = 0 in m; omitted (the default): the span that trims at target_cl at the initial "
            "airspeed (the aircraft starts in trimmed cruise)",
            "unit": "m",
        },
    )
    initial_camber: float = quantity(0.18, "1", "camber parameter eta at t = 0", low=0.0)

    def __post_init__(self) -> None:
        self._validate(self.SECTION)
        if not self.span_min < self.span_max:
            raise ScenarioError("wing.span_max", f"must exceed wing.span_min = {self.span_min:g} m")
        if not self.camber_min < self.camber_max:
            raise ScenarioError(
                "wing.camber_max", f"must exceed wing.camber_min = {self.camber_min:g}"
            )
        if self.initial_span is not None:
            span = _quantity("wing.initial_span", self.initial_span, "m")
            if not self.span_min <= span <= self.span_max:
                raise ScenarioError(
                    "wing.initial_span",
                    f"{span:g} m is outside the span limits "
                    f"[{self.span_min:g}, {self.span_max:g}] m",
                )
            object.__setattr__(self, "initial_span", span)
        if not self.camber_min <= self.initial_camber <= self.camber_max:
            raise ScenarioError(
                "wing.initial_camber",
                f"{self.initial_camber:g} is outside the camber limits "
                f"[{self.camber_min:g}, {self.camber_max:g}]",
            )


@dataclass(frozen=True, slots=True)
class StructureConfig(_Section):
    """The half-wing spar as a cantilever Euler-Bernoulli beam (defaults: sim/beam.py TubeSpar)."""

    SECTION = "structure"
    rigid: bool = flag(False, "infinitely stiff wing (no beam solve)")
    bending_stiffness: float = quantity(
        17.18,
        "N*m^2",
        "EI of the spar (8/6 mm pultruded carbon tube, E 125 GPa)",
        low=0.0,
        low_open=True,
    )
    torsional_stiffness: float = quantity(
        1.374, "N*m^2", "GJ of the spar (same tube, G12 5 GPa)", low=0.0, low_open=True
    )
    n_elements: int = integer(32, "finite-difference elements along the half span", low=4)


@dataclass(frozen=True, slots=True)
class AeroelasticConfig(_Section):
    """The per-step fixed-point iteration loads -> deflections -> lattice shape."""

    SECTION = "aeroelastic"
    deflection_tolerance: float = quantity(
        1e-5,
        "m",
        "converged when no node's deflection moves more than this",
        low=0.0,
        low_open=True,
    )
    twist_tolerance: float = quantity(
        1e-5, "rad", "... and no node's twist moves more than this", low=0.0, low_open=True
    )
    max_iterations: int = integer(30, "iterations before the step is reported unconverged", low=1)
    relaxation: float = quantity(
        1.0,
        "1",
        "under-relaxation of the shape update (1 = plain fixed point)",
        low=0.0,
        low_open=True,
        high=1.0,
    )


@dataclass(frozen=True, slots=True)
class LatticeConfig(_Section):
    """Vortex-lattice discretisation (sim/mesh.py LatticeSettings)."""

    SECTION = "lattice"
    n_span: int = integer(20, "spanwise panels on the whole wing (even)", low=2)
    n_chord: int = integer(4, "chordwise panels", low=1)
    span_spacing: str = choice(
        "cosine",
        ("cosine", "cosine_tips_root", "uniform"),
        "spanwise panel spacing: cosine (full-span cosine, clustered at the tips), "
        "cosine_tips_root (cosine per half wing, at tip and root) or uniform",
    )
    chord_spacing: str = choice("uniform", SPACINGS, "chordwise panel spacing")
    core_size: float = quantity(
        0.01,
        "1",
        "vortex core radius of the regularised Biot-Savart kernel, as a fraction of the "
        "smallest panel dimension",
        low=0.0,
        low_open=True,
        high=0.5,
    )
    elastic_geometry: str = choice(
        "exact",
        ("exact", "linearised"),
        "exact: the elastic shape moves the lattice; linearised: it turns the normals only",
    )
    wake_legs: str = choice(
        "planar",
        ("planar", "freestream"),
        "steady lattice: trailing legs in the root chord plane (planar) or along the freestream",
    )
    forces: str = choice(
        "freestream",
        ("freestream", "local"),
        "steady lattice: Kutta-Joukowski with the freestream or with the local velocity",
    )

    def __post_init__(self) -> None:
        self._validate(self.SECTION)
        if self.n_span % 2:
            raise ScenarioError(
                "lattice.n_span", f"must be even (a symmetric half-wing), got {self.n_span}"
            )


@dataclass(frozen=True, slots=True)
class WakeConfig(_Section):
    """Free-wake settings (used when simulation.aero_model = free_wake)."""

    SECTION = "wake"
    length: float = quantity(
        4.8,
        "m",
        "wake truncation length; kept as rows of (initial airspeed x dt), "
        "4.8 m = 40 rows = 24 mean chords",
        low=0.0,
        low_open=True,
    )
    core_radius: float = quantity(
        0.01, "m", "Scully core radius of the wake filaments", low=0.0, low_open=True
    )
    free: bool = flag(
        True, "wake nodes move with the local induced velocity (false: with the freestream)"
    )
    far_wake: bool = flag(
        True, "continue the truncated wake to infinity with a horseshoe of its oldest row"
    )
    warmup: float = quantity(
        2.0,
        "s",
        "flown at the initial state before t = 0 so the run starts on a developed wake",
        low=0.0,
    )


@dataclass(frozen=True, slots=True)
class ActuatorConfig(_Section):
    """First-order span and camber servos with rate limits (sim/actuators.py)."""

    SECTION = "actuators"
    span_time_constant: float = quantity(0.2, "s", "span servo lag", low=0.0, low_open=True)
    span_rate_limit: float = quantity(0.1, "m/s", "span rate limit", low=0.0, low_open=True)
    camber_time_constant: float = quantity(0.1, "s", "camber servo lag", low=0.0, low_open=True)
    camber_rate_limit: float = quantity(
        0.2, "1/s", "camber-parameter rate limit", low=0.0, low_open=True
    )


@dataclass(frozen=True, slots=True)
class ControlConfig(_Section):
    """Whether a controller flies the wing; without one the span and camber stay at their initial values."""

    SECTION = "control"
    enabled: bool = flag(True, "run a controller (default the reference controller) in closed loop")


@dataclass(frozen=True, slots=True)
class SensorConfig(_Section):
    """Measurement noise on the controller's inputs (white, Gaussian, one draw per controller step)."""

    SECTION = "sensors"
    cl_noise: float = quantity(0.0, "1", "standard deviation of the CL reading", low=0.0)
    airspeed_noise: float = quantity(
        0.0, "m/s", "standard deviation of the airspeed reading", low=0.0
    )
    seed: int = integer(0, "seed of the noise generator (runs are reproducible)", low=0)


@dataclass(frozen=True, slots=True)
class MetricsConfig(_Section):
    SECTION = "metrics"
    settling_band: float = quantity(
        0.02,
        "1",
        "settled when abs(CL - CL*) stays within this fraction of CL*",
        low=0.0,
        low_open=True,
        high=0.5,
    )


# --- longitudinal dynamics and gusts (sim/dynamics.py, sim/gust.py) ----------------------------
@dataclass(frozen=True, slots=True)
class DynamicsConfig(_Section):
    """Pitch and heave of the rigid airframe instead of the instantaneous trim (sim/dynamics.py).

    The airspeed still follows flight.airspeed and flight.steps (a speed hold on the throttle);
    the angle of attack is flown: a horizontal tail with an elevator, and an altitude-hold
    autopilot commanding the pitch attitude (a controller exposing `pitch_cmd` overrides it).
    """

    SECTION = "dynamics"
    enabled: bool = flag(
        False, "fly pitch and heave (false: trim the angle of attack for L = W every step)"
    )
    pitch_inertia: float = quantity(
        0.06, "kg*m^2", "pitch moment of inertia I_yy of the vehicle", low=0.0, low_open=True
    )
    static_margin: float = quantity(
        0.10,
        "1",
        "neutral point minus centre of gravity, fraction of the mean aerodynamic chord",
        low=0.0,
        low_open=True,
        high=0.5,
    )
    tail_area: float = quantity(
        0.029, "m^2", "horizontal tail area (tail volume 0.5 at 0.6 m)", low=0.0, low_open=True
    )
    tail_arm: float = quantity(
        0.6,
        "m",
        "distance from the wing's aerodynamic centre to the tail's",
        low=0.0,
        low_open=True,
    )
    tail_aspect_ratio: float = quantity(
        4.0, "1", "tail aspect ratio (lift slope 2 pi AR / (AR + 2))", low=0.0, low_open=True
    )
    tail_efficiency: float = quantity(
        0.9, "1", "dynamic-pressure ratio at the tail", low=0.0, low_open=True, high=1.0
    )
    elevator_effectiveness: float = quantity(
        0.5, "1", "tail angle-of-attack change per elevator angle", low=0.0, low_open=True
    )
    elevator_limit: float = quantity(
        0.35, "rad", "elevator deflection limit (+-)", low=0.0, low_open=True
    )
    pitch_gain: float = quantity(0.5, "1", "elevator per pitch-attitude error", low=0.0)
    pitch_rate_gain: float = quantity(0.05, "s", "elevator per pitch rate", low=0.0)
    altitude_gain: float = quantity(0.1, "rad/m", "pitch command per altitude error", low=0.0)
    climb_rate_gain: float = quantity(
        0.05, "rad*s/m", "pitch command per climb rate (damping)", low=0.0
    )
    altitude_integral_gain: float = quantity(
        0.02, "rad/m/s", "pitch command per integrated altitude error", low=0.0
    )


GUST_KINDS = ("none", "one_minus_cosine", "dryden")


@dataclass(frozen=True, slots=True)
class GustConfig(_Section):
    """Vertical gusts: a frozen field the aircraft flies through (sim/gust.py)."""

    SECTION = "gust"
    kind: str = choice(
        "none",
        GUST_KINDS,
        "none; one_minus_cosine (discrete, the certification shape); dryden (continuous, seeded)",
    )
    time: float = quantity(
        5.0, "s", "one_minus_cosine: when the wing's root leading edge meets the gust", low=0.0
    )
    amplitude: float = quantity(
        1.0, "m/s", "one_minus_cosine: peak vertical gust velocity U (up positive)"
    )
    gradient_distance: float = quantity(
        2.5,
        "m",
        "one_minus_cosine: gradient distance H, edge to peak (12.5 mean chords, FAR 23's gust)",
        low=0.0,
        low_open=True,
    )
    intensity: float = quantity(
        0.5, "m/s", "dryden: root-mean-square vertical gust velocity sigma_w", low=0.0
    )
    scale_length: float = quantity(
        50.0, "m", "dryden: turbulence scale length L_w", low=0.0, low_open=True
    )
    seed: int = integer(0, "dryden: seed of the random phases (runs are reproducible)", low=0)


_SECTIONS = {
    "simulation": SimulationConfig,
    "flight": FlightConfig,
    "wing": WingConfig,
    "structure": StructureConfig,
    "aeroelastic": AeroelasticConfig,
    "lattice": LatticeConfig,
    "wake": WakeConfig,
    "actuators": ActuatorConfig,
    "control": ControlConfig,
    "sensors": SensorConfig,
    "metrics": MetricsConfig,
    "dynamics": DynamicsConfig,
    "gust": GustConfig,
}


@dataclass(frozen=True, slots=True)
class Scenario:
    """A complete run; every section has defaults (the morphing case study)."""

    simulation: SimulationConfig = field(default_factory=SimulationConfig)
    flight: FlightConfig = field(default_factory=FlightConfig)
    wing: WingConfig = field(default_factory=WingConfig)
    structure: StructureConfig = field(default_factory=StructureConfig)
    aeroelastic: AeroelasticConfig = field(default_factory=AeroelasticConfig)
    lattice: LatticeConfig = field(default_factory=LatticeConfig)
    wake: WakeConfig = field(default_factory=WakeConfig)
    actuators: ActuatorConfig = field(default_factory=ActuatorConfig)
    control: ControlConfig = field(default_factory=ControlConfig)
    sensors: SensorConfig = field(default_factory=SensorConfig)
    metrics: MetricsConfig = field(default_factory=MetricsConfig)
    dynamics: DynamicsConfig = field(default_factory=DynamicsConfig)
    gust: GustConfig = field(default_factory=GustConfig)

    def __post_init__(self) -> None:
        for name, cls in _SECTIONS.items():
            if not isinstance(getattr(self, name), cls):
                raise ScenarioError(name, f"expected a {cls.__name__}, got {getattr(self, name)!r}")
        sim = self.simulation
        ratio = sim.controller_period / sim.dt
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ScenarioError(
                "simulation.controller_period",
                f"{sim.controller_period:g} s is not a whole multiple of dt = {sim.dt:g} s",
            )
        if sim.duration / sim.dt > 1e8:
            raise ScenarioError("simulation.dt", f"{sim.duration / sim.dt:.3g} steps is too many")
        steps = sim.duration / sim.dt
        if abs(steps - round(steps)) > 1e-6 * steps:
            raise ScenarioError(
                "simulation.duration",
                f"{sim.duration:g} s is not a whole number of steps dt = {sim.dt:g} s",
            )
        for i, step in enumerate(self.flight.steps):
            if step.time >= sim.duration:
                raise ScenarioError(
                    f"flight.steps[{i}].time",
                    f"{step.time:g} s is not before the end of the run ({sim.duration:g} s)",
                )

    @property
    def n_steps(self) -> int:
        return round(self.simulation.duration / self.simulation.dt)

    @property
    def controller_stride(self) -> int:
        """Simulation steps per controller step."""
        return round(self.simulation.controller_period / self.simulation.dt)

    @classmethod
    def from_dict(cls, data: dict, origin: str = "scenario") -> "Scenario":
        if not isinstance(data, dict):
            raise ScenarioError("(top level)", f"{origin} must be a table of sections")
        _reject_unknown(data, _SECTIONS, "")
        sections = {}
        for name, section_cls in _SECTIONS.items():
            values = data.get(name, {})
            if not isinstance(values, dict):
                raise ScenarioError(name, f"expected a [{name}] table, got {values!r}")
            sections[name] = _build(section_cls, values, name)
        return cls(**sections)

    @classmethod
    def from_toml(cls, path: str | Path) -> "Scenario":
        path = Path(path)
        try:
            text = path.read_text()
        except OSError as error:
            raise ScenarioError("(file)", f"cannot read {path}: {error.strerror}") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as error:
            raise ScenarioError("(file)", f"{path} is not valid TOML: {error}") from None
        return cls.from_dict(data, str(path))

    def with_changes(self, **sections: dict) -> "Scenario":
        """A copy with some fields replaced, e.g. with_changes(simulation={"duration": 10.0})."""
        _reject_unknown(sections, _SECTIONS, "")
        updated = {
            name: _build(type(getattr(self, name)), values, name, getattr(self, name))
            for name, values in sections.items()
        }
        return replace(self, **updated)

    def to_toml(self) -> str:
        """The scenario as TOML, every field explicit (written next to a run's results)."""
        lines = []
        for name in _SECTIONS:
            section = getattr(self, name)
            lines.append(f"[{name}]")
            for f in fields(section):
                value = getattr(section, f.name)
                if f.name == "steps" or value is None:
                    continue
                lines.append(f"{f.name} = {_toml_value(value)}")
            if name == "flight" and not section.steps:
                lines.append("steps = []")
            if name == "flight":
                for step in section.steps:
                    lines += [
                        "",
                        "[[flight.steps]]",
                        f"time = {_toml_value(step.time)}",
                        f"airspeed = {_toml_value(step.airspeed)}",
                    ]
            lines.append("")
        return "\n".join(lines)


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    return repr(value)


def _reject_unknown(values: dict, known: Any, prefix: str) -> None:
    for key in values:
        if key not in known:
            path = f"{prefix}{key}"
            hint = difflib.get_close_matches(str(key), list(known), n=1)
            suggestion = f" (did you mean '{prefix}{hint[0]}'?)" if hint else ""
            raise ScenarioError(path, f"unknown key{suggestion}; known: {', '.join(known)}")


def _build(cls: type, values: dict, path: str, base: Any = None) -> Any:
    names = [f.name for f in fields(cls)]
    _reject_unknown(values, names, path + ".")
    try:
        if base is not None:
            return replace(base, **values)
        return cls(**values)
    except ScenarioError as error:
        # A step validates itself as "flight.steps[]"; name the element that failed.
        if cls is AirspeedStep and error.field.startswith(AirspeedStep.SECTION):
            raise ScenarioError(
                error.field.replace(AirspeedStep.SECTION, path), error.problem
            ) from None
        raise


def field_reference() -> list[tuple[str, str, str, str]]:
    """(path, unit, default, meaning) of every field, in file order, for docs/scenario.md."""
    rows = []
    for name, cls in _SECTIONS.items():
        for f in fields(cls):
            default = f.default if f.default is not MISSING else "see below"
            rows.append(
                (
                    f"{name}.{f.name}",
                    f.metadata.get("unit", ""),
                    str(default),
                    f.metadata.get("doc", ""),
                )
            )
            if f.name == "steps":
                rows += [
                    (
                        f"flight.steps[].{g.name}",
                        g.metadata["unit"],
                        str(g.default),
                        g.metadata["doc"],
                    )
                    for g in fields(AirspeedStep)
                ]
    return rows
