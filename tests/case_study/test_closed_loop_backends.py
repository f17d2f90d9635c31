"""The case study's AeroLang controller in closed loop: the Python (--exact) and C builds fly the
simulator bit for bit alike, the default Python build matches them closely, and the controller
regulates CL after an airspeed step and handles a sensor failure as documented."""

import math

import pytest
from aerolang.sim.run import simulate
from aerolang.sim.scenario import Scenario

from aerolang.case_study import c_controller, identical, python_controller

SHORT = {
    "simulation": {"duration": "6 s", "dt": "0.01 s", "controller_period": "0.01 s"},
    "flight": {
        "mass": "1.25 kg",
        "airspeed": "12 m/s",
        "target_cl": 0.8,
        "steps": [{"time": "2 s", "airspeed": "13 m/s"}],
    },
}


@pytest.fixture(scope="module")
def flights(tmp_path_factory):
    scenario = Scenario.from_dict(SHORT)
    out = tmp_path_factory.mktemp("case")
    return {
        "exact": simulate(scenario, python_controller(exact=True)),
        "c": simulate(scenario, c_controller(out)),
        "default": simulate(scenario, python_controller(exact=False)),
    }


def test_python_exact_and_c_are_bit_identical_in_closed_loop(flights):
    assert identical(flights["exact"], flights["c"])


def test_default_python_is_close_to_exact(flights):
    a, b = flights["default"].series.data, flights["exact"].series.data
    assert max(abs(x - y) for x, y in zip(a["span_cmd"], b["span_cmd"])) < 1e-5


def test_span_moves_the_right_way_after_a_speed_increase(flights):
    data = flights["c"].series.data
    before = data["span_cmd"][199]  # t = 1.99 s, just before the step
    after = data["span_cmd"][-1]
    assert after < before  # faster flight lowers CL; the loop shortens the wing to raise it again


def test_sensor_failure_holds_then_goes_safe():
    ctrl = python_controller(exact=True)
    for name, value in (
        ("cl_meas", 0.8),
        ("airspeed", 12.0),
        ("span_meas", 0.87),
        ("camber_meas", 0.19),
    ):
        setattr(ctrl, name, value)
    for _ in range(100):
        ctrl.step()
    assert (ctrl.mode, ctrl.fault) == (1, False)
    held = ctrl.span_cmd
    ctrl.cl_meas = math.nan
    ctrl.step()
    assert (ctrl.mode, ctrl.fault, ctrl.span_cmd) == (2, True, held)
    for _ in range(60):
        ctrl.step()
    assert (ctrl.mode, ctrl.fault) == (3, True)
    assert abs(ctrl.span_cmd - 0.85) < abs(held - 0.85) or held == pytest.approx(0.85)
