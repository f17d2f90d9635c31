"""The closed-loop simulation: actuators (RK4) -> wing shape -> aeroelastic trim -> sensors -> controller.

Per step n (t = n dt):
1. the airspeed V(t) of the schedule;
2. the aeroelastic solve at the actuator positions (span b, camber eta): angle of attack trimmed
   for L = W on the elastic wing (quasi-steady lattice, or one free-wake step);
3. the wing's drag: induced (lattice, Trefftz plane) + profile (strip theory on the XFOIL polar);
4. every controller period: the sensors (CL and V with optional noise, b, eta) are written to the
   controller, step() is called, the commands are read and held (a non-finite command is not
   passed to the actuators: the previous one is held and counted in `invalid_commands`);
5. the actuator states are advanced to t + dt with one RK4 step under the held commands.
The aero and the beam are quasi-static, so they are solved once per step, not per RK4 stage.

Table 1 metrics are time averages over the whole run (samples at t = 0, dt, ..., T - dt).
Settling time after a step: the time from the step until |CL - CL*| enters, and then stays inside
until the next step (or the end), the band `metrics.settling_band` x CL*; None if it never does.
"""

import itertools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from aerolang.sim.actuators import Actuator, ActuatorPair
from aerolang.sim.aeroelastic import CoupledAero
from aerolang.sim.blas_threads import single_threaded_blas
from aerolang.sim.controller_io import ControllerPort, Sensors, finite_commands
from aerolang.sim.flight import AirspeedSchedule, trim_span
from aerolang.sim.integrator import rk4_step
from aerolang.sim.motion import Motion
from aerolang.sim.polar import naca2412_polar, wing_profile_drag
from aerolang.sim.reference_controller import ReferenceController
from aerolang.sim.scenario import Scenario, ScenarioError

# Column name -> (unit, description) of the recorded time series, in CSV order.
COLUMNS = {
    "t": ("s", "time"),
    "airspeed": ("m/s", "airspeed V"),
    "cl": ("1", "wing lift coefficient"),
    "cl_meas": ("1", "CL as the sensor reads it (with sensors.cl_noise)"),
    "alpha": ("rad", "angle of attack of the root chord (body; trimmed, or flown with dynamics)"),
    "lift": ("N", "wing lift"),
    "induced_drag": ("N", "induced drag (Trefftz plane)"),
    "profile_drag": ("N", "profile drag (strip theory on the section polar)"),
    "lift_to_drag": ("1", "wing L/D"),
    "span": ("m", "span b (actuator position)"),
    "camber": ("1", "camber parameter eta (actuator position)"),
    "span_cmd": ("m", "span command held on the actuator"),
    "camber_cmd": ("1", "camber command held on the actuator"),
    "tip_deflection": ("m", "spar tip deflection, up positive"),
    "tip_twist": ("rad", "spar tip twist, nose-up positive"),
    "max_section_cl": (
        "1",
        "largest strip lift coefficient (stall margin: the section polar's attached range)",
    ),
    "iterations": ("1", "lattice solves in the aeroelastic iteration of this step"),
    "fault": ("1", "controller fault flag (-1: the controller has none)"),
    "mode": ("1", "controller mode (-1: the controller has none)"),
    "altitude": ("m", "altitude above the initial one (0 unless dynamics.enabled)"),
    "pitch": ("rad", "pitch attitude (the angle of attack in trimmed flight)"),
    "elevator": ("rad", "elevator angle, trailing edge down positive (0 unless dynamics.enabled)"),
    "gust": ("m/s", "vertical gust velocity at the wing's root quarter chord"),
    "controller_instructions": (
        "1",
        "instructions of the controller's step() at this row (--backend qemu-m7; -1 otherwise)",
    ),
}


@dataclass(frozen=True, slots=True, eq=False)
class TimeSeries:
    """One array per COLUMNS entry, sampled every dt."""

    data: dict[str, np.ndarray]

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self.data[name]
        except KeyError:
            raise AttributeError(name) from None

    def write_csv(self, path) -> None:
        header = ",".join(f"{name} [{unit}]" for name, (unit, _) in COLUMNS.items())
        table = np.column_stack([self.data[name] for name in COLUMNS])
        np.savetxt(path, table, delimiter=",", header=header, comments="", fmt="%.9g")


@dataclass(frozen=True, slots=True)
class Metrics:
    """The Table 1 figures of one run."""

    mean_lift_to_drag: float
    cl_rmse: float  # about CL*
    mean_span: float  # m
    mean_camber: float
    settling_times: tuple[float | None, ...]  # s, one per airspeed step
    settling_band: float  # absolute CL band used
    max_iterations: int  # most lattice solves of any step's aeroelastic iteration
    unconverged_steps: int
    invalid_commands: int


class SimulationError(RuntimeError):
    """The flight became impossible (e.g. no angle of attack within +-30 deg carries the weight)."""


@dataclass(frozen=True, slots=True, eq=False)
class SimulationResult:
    scenario: Scenario
    series: TimeSeries
    metrics: Metrics
    wall_time: float  # s
    controller_calls: int
    controller_time: float  # s of wall time spent inside the controller's step()


Progress = Callable[[float], None]


def _settling_times(
    t: np.ndarray,
    cl: np.ndarray,
    target: float,
    band: float,
    step_times: tuple[float, ...],
    end: float,
) -> tuple[float | None, ...]:
    times = []
    bounds = list(step_times) + [end]
    for start, stop in itertools.pairwise(bounds):
        window = (t >= start - 1e-9) & (t < stop - 1e-9)
        outside = np.flatnonzero(window & (np.abs(cl - target) > band))
        if outside.size == 0:
            times.append(0.0)
        elif outside[-1] == np.flatnonzero(window)[-1]:
            times.append(None)
        else:
            times.append(float(t[outside[-1] + 1] - start))
    return tuple(times)


def initial_span(scenario: Scenario) -> float:
    """wing.initial_span, or the span that trims CL* at the initial airspeed."""
    wing, flight = scenario.wing, scenario.flight
    if wing.initial_span is not None:
        return wing.initial_span
    span = trim_span(wing, flight.weight, flight.air_density, flight.airspeed, flight.target_cl)
    if not wing.span_min <= span <= wing.span_max:
        raise ScenarioError(
            "wing.initial_span",
            f"the trimmed span {span:.3f} m at {flight.airspeed:g} m/s is "
            f"outside the span limits [{wing.span_min:g}, {wing.span_max:g}] m; give one",
        )
    return span


def simulate(
    scenario: Scenario,
    controller: object | None = None,
    progress: Progress | None = None,
    interface: dict | None = None,
) -> SimulationResult:
    """Fly the scenario; `controller` defaults to the reference controller when control is enabled.
    It is bound through `interface` (a build's interface document), else its `__interface__`."""
    with single_threaded_blas():
        return _fly(scenario, controller, progress, interface)


def _fly(
    scenario: Scenario,
    controller: object | None,
    progress: Progress | None,
    interface: dict | None = None,
) -> SimulationResult:
    started = time.perf_counter()
    if scenario.control.enabled and controller is None:
        controller = ReferenceController(scenario.simulation.controller_period)
    if not scenario.control.enabled and controller is not None:
        raise ScenarioError("control.enabled", "is false, but a controller was given")
    port = (
        ControllerPort(controller, scenario.simulation.controller_period, interface)
        if controller is not None
        else None
    )

    flight, wing, act = scenario.flight, scenario.wing, scenario.actuators
    dt, n_steps, stride = scenario.simulation.dt, scenario.n_steps, scenario.controller_stride
    schedule = AirspeedSchedule.from_config(flight)
    actuators = ActuatorPair(
        Actuator(act.span_time_constant, act.span_rate_limit, wing.span_min, wing.span_max),
        Actuator(act.camber_time_constant, act.camber_rate_limit, wing.camber_min, wing.camber_max),
    )
    polar = naca2412_polar()
    aero = CoupledAero(scenario)
    state = np.array([initial_span(scenario), wing.initial_camber])
    motion = Motion(scenario, aero, schedule)
    try:
        motion.start(float(state[0]), float(state[1]))
    except (ValueError, ArithmeticError) as error:
        raise SimulationError(f"in the initial trim and wake warm-up: {error}") from None
    commands = state.copy()
    record = {name: np.empty(n_steps) for name in COLUMNS}
    fault, mode, instructions = -1, -1, -1
    invalid_commands = 0
    report_every = max(1, n_steps // 200)
    noise = np.random.default_rng(scenario.sensors.seed).standard_normal((n_steps, 2))
    noise *= (scenario.sensors.cl_noise, scenario.sensors.airspeed_noise)

    for n in range(n_steps):
        t = n * dt
        airspeed = schedule(t)
        span, camber = float(state[0]), float(state[1])
        try:
            solution, moved = motion.solve(span, camber, airspeed)
        except ValueError as error:
            raise SimulationError(
                f"at t = {t:.2f} s (V = {airspeed:g} m/s, b = {span:.3f} m, "
                f"eta = {camber:.3f}): {error}"
            ) from None
        loads = solution.loads
        profile = wing_profile_drag(loads, camber, flight.dynamic_viscosity, polar)
        cl_meas = loads.CL + noise[n, 0]
        instructions = -1  # recorded on the rows where the controller steps
        if port is not None and n % stride == 0:
            try:
                # Plain Python floats: a generated class or a cffi struct gets the same type either way.
                out = port.exchange(
                    Sensors(float(cl_meas), float(airspeed + noise[n, 1]), span, camber)
                )
            except Exception as error:  # the controller is user code: report where it failed
                raise SimulationError(
                    f"at t = {t:.2f} s: the controller's step() raised "
                    f"{type(error).__name__}: {error}"
                ) from error
            if finite_commands(out):
                commands = np.array([out.span_cmd, out.camber_cmd])
            else:
                invalid_commands += 1
            fault = -1 if out.fault is None else int(out.fault)
            mode = -1 if out.mode is None else out.mode
            instructions = getattr(port.controller, "last_step_instructions", -1)
            pitch_cmd = getattr(port.controller, "pitch_cmd", None)  # the optional pitch channel
            finite = isinstance(pitch_cmd, (int, float)) and math.isfinite(pitch_cmd)
            motion.pitch_override = float(pitch_cmd) if finite else None
        row = (
            t,
            airspeed,
            loads.CL,
            cl_meas,
            moved.alpha,
            loads.lift,
            loads.induced_drag,
            profile,
            loads.lift / (loads.induced_drag + profile),
            span,
            camber,
            commands[0],
            commands[1],
            solution.tip_deflection,
            solution.tip_twist,
            float(np.max(loads.cl_local)),
            solution.iterations,
            fault,
            mode,
            moved.altitude,
            moved.pitch,
            moved.elevator,
            moved.gust,
            instructions,
        )
        for name, value in zip(COLUMNS, row):
            record[name][n] = value
        state = rk4_step(actuators.derivative(commands), t, state, dt)
        motion.advance(dt, airspeed)
        if progress is not None and (n % report_every == 0 or n == n_steps - 1):
            progress((n + 1) / n_steps)

    series = TimeSeries(record)
    target = flight.target_cl
    band = scenario.metrics.settling_band * target
    metrics = Metrics(
        mean_lift_to_drag=float(np.mean(record["lift_to_drag"])),
        cl_rmse=float(np.sqrt(np.mean((record["cl"] - target) ** 2))),
        mean_span=float(np.mean(record["span"])),
        mean_camber=float(np.mean(record["camber"])),
        settling_times=_settling_times(
            record["t"],
            record["cl"],
            target,
            band,
            tuple(s.time for s in flight.steps),
            n_steps * dt,
        ),
        settling_band=band,
        max_iterations=int(np.max(record["iterations"])),
        unconverged_steps=aero.unconverged_steps,
        invalid_commands=invalid_commands,
    )
    return SimulationResult(
        scenario,
        series,
        metrics,
        time.perf_counter() - started,
        0 if port is None else port.calls,
        0.0 if port is None else port.step_time,
    )
