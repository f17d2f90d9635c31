"""Pitch and heave dynamics: rigging, trim, stability and the response to gusts."""

import math

import numpy as np
import pytest
from aerolang.ir.interface import declared
from aerolang.sim.aeroelastic import CoupledAero
from aerolang.sim.dynamics import initial_state, rig_airframe, wing_forces, wing_pitching_moment
from aerolang.sim.flight import planform
from aerolang.sim.integrator import rk4_step
from aerolang.sim.run import simulate
from aerolang.sim.scenario import Scenario, ScenarioError

SPAN, CAMBER, SPEED = 0.868, 0.18, 12.0


def rigged(**dynamics):
    scenario = Scenario().with_changes(dynamics={"enabled": True, **dynamics})
    aero = CoupledAero(scenario)
    airframe = rig_airframe(
        scenario.dynamics,
        scenario.flight,
        planform(scenario.wing, SPAN),
        lambda alpha: aero.solve_at(SPAN, CAMBER, SPEED, alpha).loads,
        lambda lift: aero.solve(SPAN, CAMBER, SPEED, lift=lift).loads,
    )
    return scenario, aero, airframe


def test_rigged_airframe_is_trimmed_with_the_cg_ahead_of_the_neutral_point():
    scenario, aero, airframe = rigged()
    wing = planform(scenario.wing, SPAN)
    loads = aero.solve(SPAN, CAMBER, SPEED, lift=scenario.flight.weight - airframe.trim_tail_lift)
    forces = wing_forces(loads.loads, wing, airframe, loads.loads.alpha)
    derivative = airframe.derivative(forces, SPEED, None, 0.0)(0.0, initial_state(airframe))
    assert np.allclose(derivative, 0.0, atol=1e-8)  # L = W, M_cg = 0, no climb, no pitch
    # the wing's aerodynamic centre near its quarter MAC chord, the CG 10 % MAC ahead of the
    # neutral point, which the tail moves aft of the wing's centre
    mac = wing.mean_aerodynamic_chord
    assert 0.15 * mac < airframe.x_ac < 0.35 * mac
    x_np = airframe.x_cg + 0.10 * mac
    assert airframe.x_ac < x_np < airframe.x_tail


def test_static_stability_pitch_stiffness_matches_the_static_margin():
    """dM_cg/dalpha = -static margin * MAC * dL/dalpha for the whole airframe (wing and tail),
    checked by perturbing alpha in the equations of motion."""
    for margin in (0.05, 0.2):
        scenario, aero, airframe = rigged(static_margin=margin, pitch_gain=0.0, pitch_rate_gain=0.0)
        loads = aero.solve(
            SPAN, CAMBER, SPEED, lift=scenario.flight.weight - airframe.trim_tail_lift
        ).loads
        forces = wing_forces(loads, planform(scenario.wing, SPAN), airframe, loads.alpha)
        f = airframe.derivative(forces, SPEED, None, 0.0)
        state = initial_state(airframe)
        nudged = state + np.array([0.0, 0.0, 1e-4, 0.0, 0.0])
        inertia, mass = scenario.dynamics.pitch_inertia, scenario.flight.mass
        moment_slope = (f(0.0, nudged)[3] - f(0.0, state)[3]) * inertia / 1e-4
        lift_slope = (f(0.0, nudged)[1] - f(0.0, state)[1]) * mass * SPEED / 1e-4
        mac = planform(scenario.wing, SPAN).mean_aerodynamic_chord
        # the elevator held at trim (no autopilot), downwash included
        assert moment_slope / lift_slope == pytest.approx(-margin * mac, rel=0.02)


def test_short_period_is_stable_and_damped_without_the_autopilot():
    """Free response (elevator fixed at trim): a pitch disturbance decays."""
    scenario, aero, airframe = rigged(pitch_gain=0.0, pitch_rate_gain=0.0)
    loads = aero.solve(SPAN, CAMBER, SPEED, lift=scenario.flight.weight - airframe.trim_tail_lift)
    forces = wing_forces(loads.loads, planform(scenario.wing, SPAN), airframe, loads.loads.alpha)
    f = airframe.derivative(forces, SPEED, None, 0.0)
    state = initial_state(airframe) + np.array([0.0, 0.0, math.radians(1.0), 0.0, 0.0])
    history = []
    for _ in range(300):
        state = rk4_step(f, 0.0, state, 0.01)
        history.append(state[2] - state[1] - airframe.trim_alpha)
    history = np.abs(np.array(history))
    assert history[-50:].max() < 0.1 * math.radians(1.0)


def short(duration: float, **changes) -> Scenario:
    base = {"simulation": {"duration": duration}, "flight": {"steps": []}}
    base.update(changes)
    return Scenario().with_changes(**base)


def test_flown_level_flight_holds_altitude_and_matches_the_trimmed_run():
    """Without disturbances the flown vehicle stays in level flight: the altitude hold keeps it
    within millimetres, and CL stays within 1.5 % of the trimmed run's (the tail carries 1.1 %
    of the weight)."""
    flown = simulate(short(3.0, dynamics={"enabled": True}, control={"enabled": False}))
    trimmed = simulate(short(3.0, control={"enabled": False}))
    assert np.max(np.abs(flown.series.altitude)) < 0.005
    assert np.max(np.abs(flown.series.cl - trimmed.series.cl)) < 0.015 * 0.8
    assert np.all(trimmed.series.altitude == 0.0)


def test_one_minus_cosine_gust_lifts_the_flown_vehicle_and_not_the_trimmed_one():
    gust = {"kind": "one_minus_cosine", "time": 0.5, "amplitude": 1.0, "gradient_distance": 1.0}
    flown = simulate(short(2.0, dynamics={"enabled": True}, control={"enabled": False}, gust=gust))
    trimmed = simulate(short(2.0, control={"enabled": False}, gust=gust))
    s = flown.series
    assert s.gust.max() == pytest.approx(1.0, abs=0.02)
    assert s.cl.max() > 0.9  # about 0.8 + CL_alpha w / V before the vehicle responds
    assert s.altitude.max() > 0.02  # it is thrown up
    # trimmed: the angle of attack absorbs the gust at once, CL stays at level flight
    assert np.ptp(trimmed.series.cl) < 1e-6
    assert np.min(trimmed.series.alpha) < np.max(trimmed.series.alpha) - math.radians(3.0)


def test_pitch_channel_from_the_controller_overrides_the_altitude_hold():
    units = {"cl_meas": "1", "airspeed": "m/s", "span_meas": "m", "camber_meas": "1"}
    units |= {"span_cmd": "m", "camber_cmd": "1"}

    class PitchUp:
        __interface__ = declared(
            "tests",
            "PitchUp",
            0.01,
            [
                ("OUTPUT" if name.endswith("_cmd") else "INPUT", name, "F64", unit, 0.0)
                for name, unit in units.items()
            ],
        )
        cl_meas = airspeed = span_meas = camber_meas = 0.0
        span_cmd, camber_cmd = 0.868, 0.18
        pitch_cmd = 0.0

        def step(self):
            self.pitch_cmd = 0.2  # rad, well above the trim attitude

    result = simulate(short(1.5, dynamics={"enabled": True}), PitchUp())
    assert result.series.pitch[-1] > 0.18
    assert result.series.altitude[-1] > 0.05


@pytest.mark.parametrize(
    "section, values, field",
    [
        ("dynamics", {"pitch_inertia": 0.0}, "dynamics.pitch_inertia"),
        ("dynamics", {"static_margin": "ten"}, "dynamics.static_margin"),
        ("dynamics", {"elevator_limit": "1 m"}, "dynamics.elevator_limit"),
        ("gust", {"kind": "gusty"}, "gust.kind"),
        ("gust", {"gradient_distance": -1.0}, "gust.gradient_distance"),
        ("gust", {"scale": 3.0}, "gust.scale"),
    ],
)
def test_bad_dynamics_and_gust_sections_name_the_field(section, values, field):
    with pytest.raises(ScenarioError) as error:
        Scenario.from_dict({section: values})
    assert error.value.field == field


def test_wing_pitching_moment_about_any_point():
    loads = CoupledAero(Scenario()).solve(SPAN, CAMBER, SPEED).loads
    wing = planform(Scenario().wing, SPAN)
    m0, m1 = wing_pitching_moment(loads, wing, 0.0), wing_pitching_moment(loads, wing, 0.1)
    assert m1 - m0 == pytest.approx(0.1 * loads.lift, rel=1e-9)
