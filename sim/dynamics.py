"""Longitudinal rigid-body dynamics: pitch and heave of the airframe, a tail, an altitude hold.

With `dynamics.enabled` the angle of attack is no longer trimmed every step: it is flown. The
airspeed follows its schedule (a speed hold on the throttle, as in the trimmed mode), and the
vehicle's pitch attitude theta, pitch rate q, flight-path angle gamma and altitude h obey

    m V gamma' = L_wing + L_tail - W cos(gamma)        h' = V sin(gamma)
    I_yy q'    = M_wing,cg - l_t L_tail                theta' = q,   alpha = theta - gamma

Wing: lift and pitching moment come from the lattice (quasi-steady or free wake) at the step's
angle of attack, once per step; within the step they follow the wing's lift slope about that
solve (L + L_alpha (alpha - alpha_solve), the moment with it about the aerodynamic centre), so
the heave damping is not explicit. Gusts reach the wing through the lattice (free wake: at every
panel; quasi-steady: as an angle w_g / V at the root quarter chord).

Tail (the pitch-damping model): a horizontal tail of area S_t at l_t behind the centre of gravity,
lift slope a_t = 2 pi AR_t / (AR_t + 2), dynamic-pressure ratio eta_t, at the angle
    alpha_t = alpha - epsilon + i_t + tau delta_e + q l_t / V + w_g(tail) / V,
with the downwash epsilon = 2 CL_wing / (pi AR) (lifting line: twice the wing's induced angle far
behind it), the elevator effectiveness tau and the gust taken where the tail is, (l_t / V) later
than at the wing. The q l_t / V term is the tail's pitch damping, M_q = -q_dyn eta_t S_t a_t l_t^2
/ V; the wing's own pitch damping and the downwash lag are neglected (c / l_t and l_t / V small).

Centre of gravity: `static_margin` mean aerodynamic chords ahead of the neutral point
x_np = (a_w S x_ac + eta_t a_t S_t (1 - eps_alpha) x_t) / (a_w S + eta_t a_t S_t (1 - eps_alpha)),
with the wing's lift slope a_w and aerodynamic centre x_ac from two lattice solves at the initial
state, and the tail at x_t = x_ac + tail_arm. The tail incidence i_t is rigged so that the
initial state is trimmed with the elevator at zero: L_wing + L_tail = W and M_cg = 0.

Pitch channel: an altitude hold commands the pitch attitude,
    theta_cmd = theta_0 + K_h (h_ref - h) + K_i integral (h_ref - h) dt - K_hdot h',
and a pitch loop drives the elevator, delta_e = -K_theta (theta_cmd - theta) + K_q q (positive
elevator is trailing edge down: more tail lift, nose down), clamped to +-elevator_limit. A
controller that exposes a `pitch_cmd` attribute [rad] replaces theta_cmd with it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from aerolang.sim.loads import AeroLoads
from aerolang.sim.planform import Planform
from aerolang.sim.scenario import DynamicsConfig, FlightConfig

STATE_NAMES = ("altitude", "flight_path", "pitch", "pitch_rate", "altitude_integral")


def wing_pitching_moment(loads: AeroLoads, wing: Planform, x_ref: float) -> float:
    """Nose-up pitching moment of the whole wing about the point x = x_ref on the root chord [N m]:
    each strip's moment about its spar point, plus its lift acting at the spar."""
    arm = wing.spar_x(loads.y) - x_ref
    per_span = loads.moment_per_span - arm * loads.lift_per_span
    halves = loads.lift / float(loads.lift_per_span @ loads.strip_width)
    return float(halves * (per_span @ loads.strip_width))


@dataclass(frozen=True, slots=True)
class WingForces:
    """The wing's lift and moment about the centre of gravity at the step's solve, with slopes."""

    lift: float  # N
    moment: float  # N m about the CG, nose up
    alpha: float  # rad, the body angle of attack they were solved at
    lift_coefficient: float


@dataclass(frozen=True, slots=True)
class Airframe:
    """Everything fixed at the initial state: the CG, the tail's rigging and the wing's slopes."""

    config: DynamicsConfig
    mass: float
    weight: float
    rho: float
    area: float
    aspect_ratio: float
    lift_slope: float  # wing dL/dalpha / q [m^2 / rad]
    x_ac: float  # wing aerodynamic centre [m]
    x_cg: float
    x_tail: float
    tail_lift_slope: float  # per rad
    tail_incidence: float  # rad
    trim_alpha: float  # rad
    trim_tail_lift: float  # N

    @property
    def tail_arm(self) -> float:
        """From the CG to the tail [m]."""
        return self.x_tail - self.x_cg

    def tail_lift(
        self,
        airspeed: float,
        alpha: float,
        pitch_rate: float,
        elevator: float,
        wing_cl: float,
        gust_at_tail: float,
    ) -> float:
        cfg = self.config
        downwash = 2.0 * wing_cl / (math.pi * self.aspect_ratio)
        angle = (
            alpha
            - downwash
            + self.tail_incidence
            + cfg.elevator_effectiveness * elevator
            + (pitch_rate * self.tail_arm + gust_at_tail) / airspeed
        )
        q_dyn = 0.5 * self.rho * airspeed * airspeed
        return q_dyn * cfg.tail_efficiency * cfg.tail_area * self.tail_lift_slope * angle

    def pitch_command(self, state: np.ndarray, airspeed: float) -> float:
        """The altitude hold's pitch attitude command [rad]."""
        cfg = self.config
        altitude, gamma, _, _, integral = state
        return (
            self.trim_alpha
            - cfg.altitude_gain * altitude
            + cfg.altitude_integral_gain * integral
            - cfg.climb_rate_gain * airspeed * math.sin(gamma)
        )

    def elevator(self, state: np.ndarray, pitch_cmd: float) -> float:
        cfg = self.config
        _, _, theta, q, _ = state
        command = -cfg.pitch_gain * (pitch_cmd - theta) + cfg.pitch_rate_gain * q
        return float(np.clip(command, -cfg.elevator_limit, cfg.elevator_limit))

    def derivative(
        self,
        wing: WingForces,
        airspeed: float,
        pitch_cmd: float | None,
        gust_at_tail: float,
    ) -> Callable[[float, np.ndarray], np.ndarray]:
        """d(state)/dt with the wing's forces of this step (linear in alpha about its solve)."""
        q_dyn = 0.5 * self.rho * airspeed * airspeed
        lift_alpha = q_dyn * self.lift_slope
        moment_alpha = (self.x_cg - self.x_ac) * lift_alpha

        def f(_t: float, state: np.ndarray) -> np.ndarray:
            _, gamma, theta, q, _ = state
            alpha = theta - gamma
            wing_lift = wing.lift + lift_alpha * (alpha - wing.alpha)
            wing_moment = wing.moment + moment_alpha * (alpha - wing.alpha)
            command = self.pitch_command(state, airspeed) if pitch_cmd is None else pitch_cmd
            elevator = self.elevator(state, command)
            wing_cl = wing_lift / (q_dyn * self.area)
            tail = self.tail_lift(airspeed, alpha, q, elevator, wing_cl, gust_at_tail)
            return np.array(
                [
                    airspeed * math.sin(gamma),
                    (wing_lift + tail - self.weight * math.cos(gamma)) / (self.mass * airspeed),
                    q,
                    (wing_moment - self.tail_arm * tail) / self.config.pitch_inertia,
                    -state[0],
                ]
            )

        return f


def rig_airframe(
    config: DynamicsConfig,
    flight: FlightConfig,
    wing: Planform,
    solve: Callable[[float], AeroLoads],
    trim: Callable[[float], AeroLoads],
) -> Airframe:
    """Place the CG and rig the tail for the initial state. `solve(alpha)` gives the elastic wing's
    loads at an angle of attack, `trim(lift)` at the angle that carries `lift` (quasi-steady)."""
    rho, speed = flight.air_density, flight.airspeed
    q_dyn = 0.5 * rho * speed * speed
    weight = flight.weight
    base = trim(weight)
    delta = math.radians(0.5)
    below, above = solve(base.alpha - delta), solve(base.alpha + delta)
    lift_slope = (above.lift - below.lift) / (2.0 * delta * q_dyn)
    moment_slope = (
        wing_pitching_moment(above, wing, 0.0) - wing_pitching_moment(below, wing, 0.0)
    ) / (2.0 * delta * q_dyn)
    x_ac = -moment_slope / lift_slope
    aspect_ratio = wing.aspect_ratio
    downwash_slope = 2.0 * lift_slope / (wing.area * math.pi * aspect_ratio)
    tail_slope = 2.0 * math.pi * config.tail_aspect_ratio / (config.tail_aspect_ratio + 2.0)
    x_tail = x_ac + config.tail_arm
    tail_share = config.tail_efficiency * config.tail_area * tail_slope * (1.0 - downwash_slope)
    x_np = (lift_slope * x_ac + tail_share * x_tail) / (lift_slope + tail_share)
    x_cg = x_np - config.static_margin * wing.mean_aerodynamic_chord
    # Trim: the tail carries what balances the wing's moment about the CG; the wing the rest.
    tail_lift, loads = 0.0, base
    for _ in range(50):
        loads = trim(weight - tail_lift)
        updated = (wing_pitching_moment(loads, wing, 0.0) + x_cg * loads.lift) / (x_tail - x_cg)
        if abs(updated - tail_lift) <= 1e-12 * weight:
            break
        tail_lift = updated
    else:
        raise ArithmeticError("the airframe's initial trim did not converge")
    downwash = 2.0 * loads.CL / (math.pi * aspect_ratio)
    incidence = (
        tail_lift / (q_dyn * config.tail_efficiency * config.tail_area * tail_slope)
        - loads.alpha
        + downwash
    )
    return Airframe(
        config=config,
        mass=flight.mass,
        weight=weight,
        rho=rho,
        area=wing.area,
        aspect_ratio=aspect_ratio,
        lift_slope=lift_slope,
        x_ac=x_ac,
        x_cg=x_cg,
        x_tail=x_tail,
        tail_lift_slope=tail_slope,
        tail_incidence=incidence,
        trim_alpha=loads.alpha,
        trim_tail_lift=tail_lift,
    )


def initial_state(airframe: Airframe) -> np.ndarray:
    """Level flight at the rigged trim: h = 0, gamma = 0, theta = alpha_trim, q = 0."""
    return np.array([0.0, 0.0, airframe.trim_alpha, 0.0, 0.0])


def wing_forces(
    loads: AeroLoads, wing: Planform, airframe: Airframe, body_alpha: float
) -> WingForces:
    moment = wing_pitching_moment(loads, wing, 0.0) + airframe.x_cg * loads.lift
    return WingForces(loads.lift, moment, body_alpha, loads.CL)
