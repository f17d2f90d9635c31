"""Actuator dynamics and the RK4 integrator against exact solutions."""

import math

import numpy as np
import pytest
from aerolang.sim.actuators import Actuator, ActuatorPair
from aerolang.sim.integrator import rk4_step

SPAN = Actuator(time_constant=0.2, rate_limit=0.1, minimum=0.7, maximum=1.0)
CAMBER = Actuator(time_constant=0.1, rate_limit=0.2, minimum=0.12, maximum=0.24)


def _fly(pair: ActuatorPair, x0, commands, duration: float, dt: float) -> np.ndarray:
    x = np.array(x0, dtype=float)
    f = pair.derivative(np.array(commands))
    for n in range(round(duration / dt)):
        x = rk4_step(f, n * dt, x, dt)
    return x


def test_rk4_is_fourth_order_on_the_actuator_lag():
    """Small commands stay below the rate limits: x' = (u - x) / tau, x(t) = u + (x0 - u) e^(-t/tau)."""
    pair = ActuatorPair(SPAN, CAMBER)
    x0, u, duration = (0.85, 0.18), (0.86, 0.185), 1.0
    exact = np.array(
        [
            u[i] + (x0[i] - u[i]) * math.exp(-duration / a.time_constant)
            for i, a in enumerate((SPAN, CAMBER))
        ]
    )
    steps = (0.04, 0.02, 0.01, 0.005)
    errors = [np.max(np.abs(_fly(pair, x0, u, duration, dt) - exact)) for dt in steps]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 4.0) < 0.15), orders
    assert errors[2] < 1e-9  # the simulator's dt = 0.01 s


def test_rk4_order_on_a_time_dependent_ode():
    """x' = cos t x (exact x = e^(sin t)): the stage times are exercised too."""

    def f(t, x):
        return np.cos(t) * x

    errors = []
    for dt in (0.1, 0.05, 0.025):
        x = np.array([1.0])
        for n in range(round(2.0 / dt)):
            x = rk4_step(f, n * dt, x, dt)
        errors.append(abs(x[0] - math.exp(math.sin(2.0))))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 4.0) < 0.2), orders


def test_large_command_moves_at_the_rate_limit():
    pair = ActuatorPair(SPAN, CAMBER)
    x = _fly(pair, (0.75, 0.13), (0.95, 0.23), 1.0, 0.01)
    # Far from the target the lag asks for more than the limit: exactly rate x time.
    assert x[0] == pytest.approx(0.75 + 0.1 * 1.0, abs=1e-12)
    assert x[1] == pytest.approx(0.23, abs=1e-3)  # 0.1 / 0.2 = 0.5 s at the limit, then the lag


def test_position_limits_hold():
    pair = ActuatorPair(SPAN, CAMBER)
    x = np.array([0.98, 0.23])
    f = pair.derivative(np.array([1.5, 0.5]))  # commands beyond the travel
    trajectory = []
    for n in range(1000):
        x = rk4_step(f, n * 0.01, x, 0.01)
        trajectory.append(x.copy())
    trajectory = np.array(trajectory)
    assert trajectory[:, 0].max() <= 1.0 + 1e-12 and trajectory[:, 1].max() <= 0.24 + 1e-12
    assert x[0] == pytest.approx(1.0, abs=1e-9) and x[1] == pytest.approx(0.24, abs=1e-9)
    low = _fly(pair, (0.72, 0.13), (0.0, 0.0), 10.0, 0.01)
    assert low[0] == pytest.approx(0.7, abs=1e-9) and low[1] == pytest.approx(0.12, abs=1e-9)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"time_constant": 0.0, "rate_limit": 1.0, "minimum": 0.0, "maximum": 1.0},
        {"time_constant": 0.1, "rate_limit": -1.0, "minimum": 0.0, "maximum": 1.0},
        {"time_constant": 0.1, "rate_limit": 1.0, "minimum": 1.0, "maximum": 1.0},
    ],
)
def test_bad_actuator_parameters_are_rejected(kwargs):
    with pytest.raises(ValueError):
        Actuator(**kwargs)
