"""The closed loop: level-flight trim, aeroelastic coupling, controller interface, metrics, CLI."""

import math
import subprocess
import sys

import numpy as np
import pytest
from aerolang.ir.interface import declared
from aerolang.sim import reference_controller as ref
from aerolang.sim.__main__ import main as cli_main
from aerolang.sim.aeroelastic import CoupledAero
from aerolang.sim.controller_io import ControllerInterfaceError
from aerolang.sim.flight import AirspeedSchedule, level_flight_cl, trim_span
from aerolang.sim.run import COLUMNS, SimulationError, _settling_times, simulate
from aerolang.sim.scenario import Scenario, ScenarioError

SHORT_STEPS = [{"time": 1.0, "airspeed": 13.0}, {"time": 3.0, "airspeed": 11.5}]


def short(duration: float = 4.0, **changes) -> Scenario:
    steps = [step for step in SHORT_STEPS if step["time"] < duration]
    base = {"simulation": {"duration": duration}, "flight": {"steps": steps}}
    for section, values in changes.items():
        base.setdefault(section, {}).update(values)
    return Scenario().with_changes(**base)


def rigid(duration: float = 4.0) -> Scenario:
    return short(
        duration, structure={"rigid": True}, control={"enabled": False}, wing={"initial_span": 0.8}
    )


def test_level_flight_trim_holds_lift_equal_to_weight():
    scenario = rigid()
    result = simulate(scenario)
    s = result.series
    weight = scenario.flight.weight
    assert np.allclose(s.lift, weight, rtol=1e-9)
    area = 0.8 * 0.2  # b c_mean
    expected = [level_flight_cl(weight, 1.225, v, area) for v in s.airspeed]
    assert np.allclose(s.cl, expected, rtol=1e-9)
    assert s.airspeed[0] == 12.0 and s.airspeed[-1] == 11.5
    assert np.all(s.tip_deflection == 0.0) and np.all(s.iterations == 1)
    assert np.all(s.fault == -1) and np.all(s.span == 0.8) and np.all(s.camber == 0.18)


def test_trim_span_and_schedule():
    wing = Scenario().wing
    weight = 1.25 * 9.80665
    span = trim_span(wing, weight, 1.225, 12.0, 0.8)
    assert level_flight_cl(weight, 1.225, 12.0, span * 0.2) == pytest.approx(0.8)
    schedule = AirspeedSchedule.from_config(Scenario().flight)
    assert [schedule(t) for t in (0.0, 29.99, 30.0, 79.99, 80.0, 119.99)] == [
        12.0,
        12.0,
        13.0,
        13.0,
        11.5,
        11.5,
    ]


def test_increasing_stiffness_converges_to_the_rigid_wing():
    """Coupled: EI, GJ x k -> the rigid solution, with the difference falling like 1/k."""
    args = (0.87, 0.196, 12.0)
    rigid_loads = CoupledAero(Scenario().with_changes(structure={"rigid": True})).solve(*args).loads
    differences = []
    for k in (1.0, 10.0, 100.0, 1000.0):
        structure = {"bending_stiffness": 17.18 * k, "torsional_stiffness": 1.374 * k}
        tight = {"deflection_tolerance": 1e-12, "twist_tolerance": 1e-12}
        solution = CoupledAero(
            Scenario().with_changes(structure=structure, aeroelastic=tight)
        ).solve(*args)
        assert solution.converged
        loads = solution.loads
        differences.append(
            max(
                abs(loads.alpha - rigid_loads.alpha) / abs(rigid_loads.alpha),
                abs(loads.CDi - rigid_loads.CDi) / rigid_loads.CDi,
                np.max(np.abs(loads.lift_per_span - rigid_loads.lift_per_span))
                / np.max(rigid_loads.lift_per_span),
            )
        )
        assert solution.tip_deflection == pytest.approx(0.0, abs=0.01 / k)
    ratios = np.array(differences[:-1]) / np.array(differences[1:])
    assert np.all(ratios > 7.0), (differences, ratios)  # ~10 per decade of stiffness
    assert differences[-1] < 1e-4


def test_elastic_wing_bends_up_and_iterates_to_tolerance():
    scenario = Scenario().with_changes(
        aeroelastic={"deflection_tolerance": 1e-9, "twist_tolerance": 1e-9}
    )
    solution = CoupledAero(scenario).solve(0.87, 0.196, 12.0)
    assert solution.converged and solution.iterations >= 2
    q, L, EI = 12.26 / 0.87, 0.435, 17.18
    # Between an elliptic and a uniform load of the same total: 0.6-1.0 of q L^4 / (8 EI).
    assert 0.6 * q * L**4 / (8 * EI) < solution.tip_deflection < q * L**4 / (8 * EI)


def test_morphing_loop_regulates_cl_with_the_reference_controller():
    result = simulate(short(6.0))
    s, m = result.series, result.metrics
    assert np.all((s.span >= 0.7) & (s.span <= 1.0))
    assert s.cl[0] == pytest.approx(0.8, abs=1e-6)  # starts trimmed at CL*
    after_up = s.span[int(2.99 / 0.01)]
    assert after_up < s.span[0]  # V up -> CL down -> less span
    assert s.span[-1] > after_up  # V down -> more span
    assert abs(s.cl[int(2.99 / 0.01)] - 0.8) < abs(0.8 * (12.0 / 13.0) ** 2 - 0.8)
    assert m.unconverged_steps == 0 and m.invalid_commands == 0
    assert np.all(s.fault == 0) and np.all(s.mode == ref.MODE_NORMAL)
    assert s.camber[-1] == pytest.approx(ref.camber_schedule(11.5), abs=2e-3)
    assert m.cl_rmse < simulate(rigid(6.0)).metrics.cl_rmse


def minimal_interface(period: float = 0.01, **units: str) -> dict:
    """A hand-written controller's interface: the required signals, no fault, no mode."""
    unit = {"cl_meas": "1", "airspeed": "m/s", "span_meas": "m", "camber_meas": "1"}
    unit |= {"span_cmd": "m", "camber_cmd": "1"}
    unit |= units
    return declared(
        "tests",
        "MinimalController",
        period,
        [
            ("OUTPUT" if name.endswith("_cmd") else "INPUT", name, "F64", u, 0.0)
            for name, u in unit.items()
        ],
    )


class MinimalController:
    """Only the required attributes: no fault, no mode."""

    __interface__ = minimal_interface()

    def __init__(self):
        self.cl_meas = self.airspeed = self.span_meas = self.camber_meas = 0.0
        self.span_cmd, self.camber_cmd = 0.9, 0.2
        self.calls = 0

    def step(self):
        self.calls += 1


def test_any_object_with_the_interface_flies_and_the_period_is_honoured():
    controller = MinimalController()
    controller.__interface__ = minimal_interface(0.05)
    result = simulate(short(2.0, simulation={"controller_period": 0.05}), controller)
    assert controller.calls == 200 // 5 == result.controller_calls
    assert 0.0 < result.controller_time < result.wall_time
    assert controller.airspeed == 13.0 and controller.span_meas > 0.7
    assert np.all(result.series.fault == -1) and np.all(result.series.mode == -1)
    assert result.series.span[-1] == pytest.approx(0.9, abs=1e-3)


def test_controller_without_the_interface_is_rejected():
    class NoCommands:
        __interface__ = minimal_interface()

        def step(self):
            pass

    with pytest.raises(ControllerInterfaceError, match="span_cmd"):
        simulate(short(1.0), NoCommands())
    with pytest.raises(ControllerInterfaceError, match="declares no interface"):
        simulate(short(1.0), type("Bare", (), {"step": lambda self: None})())
    with pytest.raises(ScenarioError, match="control.enabled"):
        simulate(rigid(1.0), MinimalController())


def test_nan_command_is_held_off_the_actuators():
    class Broken(MinimalController):
        def step(self):
            super().step()
            self.span_cmd = math.nan if self.calls > 50 else 0.9

    result = simulate(short(1.0), Broken())
    assert result.metrics.invalid_commands == 50
    assert np.all(np.isfinite(result.series.span)) and np.all(result.series.span_cmd == 0.9)


def _feed(controller, cl, airspeed=12.0, span=0.85, camber=0.19):
    controller.cl_meas, controller.airspeed, controller.span_meas, controller.camber_meas = (
        cl,
        airspeed,
        span,
        camber,
    )
    controller.step()
    return controller.span_cmd, controller.camber_cmd


def test_reference_controller_sensor_faults_hold_the_last_command():
    c = ref.ReferenceController()
    assert _feed(c, 0.8, span=0.85) == (
        pytest.approx(0.85),
        pytest.approx(ref.camber_schedule(12.0)),
    )
    for _ in range(20):
        good = _feed(c, 0.9)
    assert not c.fault and c.mode == ref.MODE_NORMAL
    for bad in (
        {"cl": math.nan},
        {"cl": 0.9, "airspeed": math.inf},
        {"cl": 0.9, "span": 3.0},
        {"cl": -7.0},
    ):
        assert _feed(c, **bad) == good
        assert c.fault and c.mode == ref.MODE_FAULT_HOLD
    _feed(c, 0.9)
    assert not c.fault and c.span_cmd > good[0]  # resumes: CL high -> more span


def test_reference_controller_anti_windup():
    c = ref.ReferenceController()
    _feed(c, 0.8)
    for _ in range(3000):  # 30 s of CL far too high: the span command saturates at 1.0 m
        _feed(c, 1.5)
    assert c.span_cmd == ref.SPAN_MAX
    for _ in range(
        10
    ):  # the error reverses: with a wound-up integrator the command would stay pinned
        _feed(c, 0.5)
    assert c.span_cmd < ref.SPAN_MAX - 0.1


def test_reference_controller_pi_law_and_schedule():
    c = ref.ReferenceController(period=0.01)
    _feed(c, 0.8, span=0.85)
    span, _ = _feed(c, 0.9)  # filter: 0.8 + 0.01 / 0.11 x 0.1; then KP e + KI e dt on top of 0.85
    e = (0.8 + 0.01 / 0.11 * 0.1) - 0.8
    assert span == pytest.approx(0.85 + ref.KP * e + ref.KI * e * 0.01, rel=1e-12)
    assert ref.camber_schedule(12.0) == pytest.approx(0.18 * (1 + 0.1 / 1.1))
    assert ref.camber_schedule(1.0) == ref.CAMBER_MAX and ref.camber_schedule(
        100.0
    ) == pytest.approx(0.18, abs=3e-3)


def test_settling_time_definition():
    t = np.arange(0.0, 20.0, 0.01)
    cl = np.full(t.size, 0.8)
    cl[(t >= 5.0) & (t < 7.5)] = 0.7  # out of band until 7.5 s
    cl[(t >= 10.0)] = 0.9  # never settles before the end
    times = _settling_times(t, cl, 0.8, 0.016, (5.0, 10.0), 20.0)
    assert times[0] == pytest.approx(2.5) and times[1] is None
    assert _settling_times(t, np.full(t.size, 0.8), 0.8, 0.016, (5.0,), 20.0) == (0.0,)


def test_cli_writes_csv_and_plots(tmp_path, capsys):
    scenario = tmp_path / "tiny.toml"
    scenario.write_text(
        rigid(0.5).with_changes(flight={"steps": [{"time": 0.2, "airspeed": 13.0}]}).to_toml()
    )
    assert cli_main([str(scenario), "-o", str(tmp_path / "out"), "--quiet"]) == 0
    header = (tmp_path / "out" / "tiny.csv").read_text().splitlines()[0]
    assert header.split(",") == [f"{name} [{unit}]" for name, (unit, _) in COLUMNS.items()]
    data = np.loadtxt(tmp_path / "out" / "tiny.csv", delimiter=",", skiprows=1)
    assert data.shape == (50, len(COLUMNS))
    for stem in ("cl", "lift_to_drag", "span", "camber", "airspeed", "tip_deflection", "tip_twist"):
        assert (tmp_path / "out" / f"{stem}.png").stat().st_size > 1000
    assert "mean L/D" in capsys.readouterr().out


def test_impossible_flight_stops_with_a_clear_error():
    too_slow = rigid(1.0).with_changes(
        flight={"airspeed": 5.0, "steps": []}, wing={"initial_span": 1.0}
    )
    with pytest.raises(SimulationError, match=r"t = 0.00 s .*V = 5 m/s.*30 deg"):
        simulate(too_slow)


def test_controller_failure_is_reported_with_its_time():
    class Failing(MinimalController):
        def step(self):
            super().step()
            if self.calls == 30:
                raise IndexError("pool index 7 out of range")

    with pytest.raises(
        SimulationError, match=r"t = 0.29 s: the controller's step\(\) raised IndexError"
    ):
        simulate(short(1.0), Failing())


def test_cli_bad_scenario_names_the_field_without_a_traceback(tmp_path):
    scenario = tmp_path / "bad.toml"
    scenario.write_text("[wing]\ninitial_span = 1.3\n")
    run = subprocess.run(
        [sys.executable, "-m", "aerolang.sim", str(scenario), "-o", str(tmp_path)],
        check=False,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 2
    assert "scenario field 'wing.initial_span'" in run.stderr and "Traceback" not in run.stderr


def test_free_wake_mode_holds_level_flight_and_matches_the_steady_lattice_in_steady_flight():
    """After the wake warm-up, free-wake trim at constant state agrees with the steady lattice."""
    common = {
        "flight": {"steps": []},
        "control": {"enabled": False},
        "wing": {"initial_span": 0.87, "initial_camber": 0.19},
    }
    free = simulate(
        Scenario().with_changes(
            **common, simulation={"duration": 0.3, "aero_model": "free_wake"}, wake={"warmup": 1.5}
        )
    )
    steady = simulate(Scenario().with_changes(**common, simulation={"duration": 0.3}))
    assert np.allclose(free.series.lift, free.scenario.flight.weight, rtol=1e-6)
    assert free.series.alpha[-1] == pytest.approx(steady.series.alpha[-1], rel=0.02)
    assert free.series.induced_drag[-1] == pytest.approx(steady.series.induced_drag[-1], rel=0.02)
    assert free.series.tip_deflection[-1] == pytest.approx(
        steady.series.tip_deflection[-1], rel=0.02
    )


def test_free_wake_coupling_converges_at_airspeed_steps():
    """The aeroelastic iteration runs within a free-wake step (the wake held): a step the predicted
    shape does not satisfy takes a second trial instead of being left unconverged."""
    result = simulate(short(2.0, simulation={"aero_model": "free_wake"}))
    iterations = result.series.iterations
    assert result.metrics.unconverged_steps == 0
    assert iterations.max() >= 2 and np.mean(iterations) < 1.2


def test_closed_loop_decay_rate_matches_linear_loop_analysis():
    """Small airspeed step: the CL error decays at lambda = KI g / (1 + KP g), g = CL* / b*.

    In level flight CL = K / b, so near the new trim span b* a span change moves CL by -g db; the
    PI law then leaves one slow real pole (the actuator and filter poles are 50-100x faster).
    """
    weight, rho = 1.25 * 9.80665, 1.225
    result = simulate(short(16.0, flight={"steps": [{"time": 1.0, "airspeed": 12.2}]}))
    span_trim = trim_span(Scenario().wing, weight, rho, 12.2, 0.8)
    g = 0.8 / span_trim
    expected = ref.KI * g / (1.0 + ref.KP * g)
    t, error = result.series.t, np.abs(result.series.cl - 0.8)
    window = (t > 5.0) & (t < 16.0)
    slope = np.polyfit(t[window], np.log(error[window]), 1)[0]
    assert -slope == pytest.approx(expected, rel=0.03)


def test_simulate_runs_blas_single_threaded_and_restores_the_setting():
    from aerolang.sim.blas_threads import _controls, single_threaded_blas

    controls = _controls()
    if sys.platform == "linux":
        assert controls, "numpy's and scipy's bundled OpenBLAS were not found"
    before = [get() for get, _ in controls]
    with single_threaded_blas():
        assert all(get() == 1 for get, _ in controls)
    assert [get() for get, _ in controls] == before


def test_sensor_noise_reaches_the_controller_only():
    noisy = simulate(short(2.0, sensors={"cl_noise": 0.02, "airspeed_noise": 0.1, "seed": 3}))
    clean = simulate(short(2.0))
    measured_error = noisy.series.cl_meas - noisy.series.cl
    assert np.std(measured_error) == pytest.approx(0.02, rel=0.15)
    assert np.all(clean.series.cl_meas == clean.series.cl)
    assert not np.array_equal(noisy.series.span, clean.series.span)  # the controller saw the noise
    again = simulate(short(2.0, sensors={"cl_noise": 0.02, "airspeed_noise": 0.1, "seed": 3}))
    assert np.array_equal(again.series.span, noisy.series.span)  # reproducible


def test_cli_loads_a_controller_by_name(tmp_path, capsys):
    scenario = tmp_path / "loop.toml"
    scenario.write_text(short(0.3).to_toml())
    spec = "aerolang.sim.reference_controller:ReferenceController"
    assert (
        cli_main(
            [str(scenario), "-o", str(tmp_path), "--quiet", "--no-plots", "--controller", spec]
        )
        == 0
    )
    assert "controller step() 30 calls" in capsys.readouterr().out
    assert (
        cli_main(
            [str(scenario), "-o", str(tmp_path), "--quiet", "--controller", "no.such.module:X"]
        )
        == 2
    )
    assert "cannot load controller" in capsys.readouterr().err


def test_the_simulation_is_deterministic():
    """Two runs of one scenario agree bit for bit (backends are compared through it)."""
    first, second = simulate(short(1.5)), simulate(short(1.5))
    assert all(np.array_equal(first.series.data[k], second.series.data[k]) for k in COLUMNS)
