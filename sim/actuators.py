"""Span and camber actuators: first-order servo lag with rate and position limits.

Each actuator is a position servo modelled as x' = sat_r((sat_x(u) - x) / tau): a first-order lag
of time constant tau towards the command u clamped to the travel [x_min, x_max], its speed
saturated at the rate limit r. A state that starts inside the travel stays inside it, so the
position limit needs no extra clipping of the state. The dynamics are smooth (and RK4 fourth-order
accurate) wherever the rate limit is not being entered or left within the step.

Defaults (documented in docs/scenario.md): the span drive is a telescoping lead-screw drive, tau
0.2 s and 0.10 m/s (the full 0.3 m of travel in 3 s); the camber drive is a servo-driven
morphing trailing edge, tau 0.1 s and 0.20 /s in eta (the full 0.12 range in 0.6 s).
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class Actuator:
    """One first-order, rate- and position-limited actuator."""

    time_constant: float  # s
    rate_limit: float  # units of the position per s
    minimum: float  # position units
    maximum: float  # position units

    def __post_init__(self) -> None:
        if not self.time_constant > 0.0 or not self.rate_limit > 0.0:
            raise ValueError("actuator time constant and rate limit must be positive")
        if not self.minimum < self.maximum:
            raise ValueError("actuator minimum must be below its maximum")

    def rate(self, position: float, command: float) -> float:
        """x' for position x and command u (scalars: this runs four times per actuator per step)."""
        target = min(max(command, self.minimum), self.maximum)
        return min(max((target - position) / self.time_constant, -self.rate_limit), self.rate_limit)


@dataclass(frozen=True, slots=True)
class ActuatorPair:
    """The span (state 0, m) and camber (state 1, eta) actuators as one RK4 state vector."""

    span: Actuator
    camber: Actuator

    def derivative(self, commands: np.ndarray):
        """The right-hand side f(t, x) for the commands held over a step."""
        span_command, camber_command = float(commands[0]), float(commands[1])

        def f(_t: float, x: np.ndarray) -> np.ndarray:
            return np.array(
                [
                    self.span.rate(float(x[0]), span_command),
                    self.camber.rate(float(x[1]), camber_command),
                ]
            )

        return f
