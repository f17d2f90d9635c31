"""The vehicle's motion as the run loop sees it: trimmed every step (the default) or flown in pitch
and heave (`dynamics.enabled`), through the scenario's gust field (`gust.kind`)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from aerolang.sim.aeroelastic import CoupledAero, CoupledSolution
from aerolang.sim.dynamics import Airframe, initial_state, rig_airframe, wing_forces
from aerolang.sim.flight import AirspeedSchedule, planform
from aerolang.sim.gust import DrydenTurbulence, GustField, GustSample, OneMinusCosineGust
from aerolang.sim.integrator import rk4_step
from aerolang.sim.scenario import Scenario


def distance_flown(schedule: AirspeedSchedule, dt: float, steps: int) -> float:
    """X after `steps` steps, summed as the run loop advances it (V(t_n) dt per step)."""
    return float(sum(schedule(n * dt) for n in range(steps)) * dt)


def gust_field(scenario: Scenario, schedule: AirspeedSchedule) -> GustField | None:
    gust, dt = scenario.gust, scenario.simulation.dt
    if gust.kind == "one_minus_cosine":
        start = distance_flown(schedule, dt, round(gust.time / dt))
        return OneMinusCosineGust(gust.amplitude, gust.gradient_distance, start)
    if gust.kind == "dryden":
        total = distance_flown(schedule, dt, scenario.n_steps)
        extent = max(1.05 * total + 20.0, 8.0 * gust.scale_length)
        return DrydenTurbulence(gust.intensity, gust.scale_length, gust.seed, extent)
    return None


def path_frame(solution: CoupledSolution, gust: float, airspeed: float) -> CoupledSolution:
    """Quasi-steady loads in a gust are normal and parallel to the gust-tilted relative wind; turn
    lift and induced drag back to the flight path (the free wake's loads already are): the lift
    vector tilted forward by delta = atan(w_g / V) gives a thrust L sin(delta)."""
    if gust == 0.0:
        return solution
    loads = solution.loads
    delta = math.atan(gust / airspeed)
    cos, sin = math.cos(delta), math.sin(delta)
    lift = loads.lift * cos + loads.induced_drag * sin
    drag = loads.induced_drag * cos - loads.lift * sin
    scale = lift / loads.lift
    turned = dataclasses.replace(
        loads,
        lift=lift,
        CL=loads.CL * scale,
        induced_drag=drag,
        CDi=loads.CDi * drag / loads.induced_drag,
    )
    return dataclasses.replace(solution, loads=turned)


@dataclass(frozen=True, slots=True)
class MotionSample:
    """What one step's motion adds to the record."""

    alpha: float  # body angle of attack [rad]
    altitude: float  # m
    pitch: float  # pitch attitude [rad]
    elevator: float  # rad
    gust: float  # vertical gust velocity at the wing's reference point [m/s]


class Motion:
    def __init__(self, scenario: Scenario, aero: CoupledAero, schedule: AirspeedSchedule):
        self.scenario, self.aero, self.schedule = scenario, aero, schedule
        self.field = gust_field(scenario, schedule)
        self.distance = 0.0
        self.airframe: Airframe | None = None
        self.state = np.zeros(5)
        self._forces = None
        self._sample: GustSample | None = None

    @property
    def flown(self) -> bool:
        return self.scenario.dynamics.enabled

    def start(self, span: float, camber: float) -> None:
        """Rig the airframe (with the quasi-steady lattice on the elastic wing) and warm the wake up
        at the initial state."""
        scenario, airspeed = self.scenario, self.schedule(0.0)
        lift = None
        if self.flown:
            analysis = CoupledAero(scenario.with_changes(simulation={"aero_model": "quasi_steady"}))

            def solve(alpha: float):
                return analysis.solve_at(span, camber, airspeed, alpha).loads

            def trim(required: float):
                return analysis.solve(span, camber, airspeed, lift=required).loads

            self.airframe = rig_airframe(
                scenario.dynamics, scenario.flight, planform(scenario.wing, span), solve, trim
            )
            lift = scenario.flight.weight - self.airframe.trim_tail_lift
        self.aero.warm_up(span, camber, airspeed, lift=lift)
        if self.flown and self.aero.free_wake:
            self._retrim_on_the_wake(span, camber, airspeed)
        if self.flown:
            self.state = initial_state(self.airframe)

    def _retrim_on_the_wake(self, span: float, camber: float, airspeed: float) -> None:
        """The free wake carries the weight at a slightly different angle and moment than the
        quasi-steady lattice the airframe was rigged on: re-balance the tail's share on the
        developed wake (a few trimmed steps each) and re-rig its incidence, so t = 0 is in
        equilibrium for the model flown."""
        airframe, weight = self.airframe, self.scenario.flight.weight
        wing = planform(self.scenario.wing, span)
        tail_lift = airframe.trim_tail_lift
        for _ in range(4):
            for _ in range(10):
                loads = self.aero.solve(span, camber, airspeed, lift=weight - tail_lift).loads
            moment = wing_forces(loads, wing, airframe, loads.alpha).moment
            tail_lift = moment / airframe.tail_arm
        self.aero.unconverged_steps = 0
        cfg = airframe.config
        q_dyn = 0.5 * airframe.rho * airspeed * airspeed
        downwash = 2.0 * loads.CL / (math.pi * airframe.aspect_ratio)
        share = q_dyn * cfg.tail_efficiency * cfg.tail_area * airframe.tail_lift_slope
        self.airframe = dataclasses.replace(
            airframe,
            tail_incidence=(weight - loads.lift) / share - loads.alpha + downwash,
            trim_alpha=loads.alpha,
            trim_tail_lift=weight - loads.lift,
        )

    def solve(
        self, span: float, camber: float, airspeed: float
    ) -> tuple[CoupledSolution, MotionSample]:
        aero = self.aero
        sample = None if self.field is None else GustSample(self.field, self.distance)
        self._sample = sample
        gust = 0.0 if sample is None else sample.at(aero.gust_reference_x)
        if not self.flown:
            if aero.free_wake:
                solution = aero.solve(span, camber, airspeed, gust=sample)
                alpha = solution.loads.alpha
            else:
                solution = aero.solve(span, camber, airspeed)
                if gust != 0.0:  # level flight: the lift along the path, not the wind, is W
                    delta = math.atan(gust / airspeed)
                    weight = self.scenario.flight.weight
                    for _ in range(3):
                        drag = solution.loads.induced_drag
                        required = (weight - drag * math.sin(delta)) / math.cos(delta)
                        solution = aero.solve(span, camber, airspeed, lift=required)
                    solution = path_frame(solution, gust, airspeed)
                alpha = solution.loads.alpha - math.atan(gust / airspeed)
            return solution, MotionSample(alpha, 0.0, alpha, 0.0, gust)
        altitude, gamma, theta, _, _ = self.state
        alpha = theta - gamma
        solution = aero.solve_at(span, camber, airspeed, alpha, sample)
        if not aero.free_wake:
            solution = path_frame(solution, gust, airspeed)
        airframe = self.airframe
        self._forces = wing_forces(
            solution.loads, planform(self.scenario.wing, span), airframe, alpha
        )
        command = self.pitch_override
        pitch_cmd = airframe.pitch_command(self.state, airspeed) if command is None else command
        elevator = airframe.elevator(self.state, pitch_cmd)
        return solution, MotionSample(alpha, float(altitude), float(theta), elevator, gust)

    pitch_override: float | None = None  # a controller's pitch_cmd [rad], if it gives one

    def advance(self, dt: float, airspeed: float) -> None:
        """Move the air-relative position on, and the pitch and heave states by one RK4 step with
        this step's wing forces (linear in alpha within the step)."""
        if self.flown:
            sample = self._sample
            tail = 0.0 if sample is None else sample.at(self.airframe.x_tail)
            f = self.airframe.derivative(self._forces, airspeed, self.pitch_override, tail)
            self.state = rk4_step(f, 0.0, self.state, dt)
        self.distance += airspeed * dt
